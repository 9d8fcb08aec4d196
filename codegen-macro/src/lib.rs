//! `planar_chain!` — dynamics of a planar serial chain, derived and emitted at compile
//! time. A thin shim: all the work, including error reporting with spans and the stub
//! that stops follow-on errors, is in [`codegen::expand`].
//!
//! ```
//! codegen_macro::planar_chain! { name = two_link, links = 2, functions = [inertia, forward_dynamics] }
//!
//! let links = [two_link::Link { mass: 1.0, inertia: 0.1, length: 0.5, centroid: 0.25 }; 2];
//! let hydro = two_link::Hydro { moments: [[0.0; 5]; 2], speed: 0.0 };
//! let p = two_link::Params::new(&links, &hydro).unwrap();
//! let h = p.inertia(&[0.0, 0.3]);
//! assert_eq!(h[0][1], h[1][0]);
//! ```
//!
//! Keys: `name` (module name), `geometry = "file.toml"` (relative to the invoking
//! crate's `CARGO_MANIFEST_DIR`; the crate rebuilds when it changes) or `links = N`,
//! `params = baked | runtime` (default: baked with a geometry, runtime with `links`),
//! `functions = [...]` (default: all; see the `codegen` crate docs).
//!
//! The emitted code uses only `core`: to use it in a `no_std` controller, invoke the
//! macro in the `#![no_std]` crate itself, or copy the file written by
//! `fishdyn codegen` into it.

use proc_macro::TokenStream;

/// Generates a module with the dynamics of a planar chain; see the crate docs.
#[proc_macro]
pub fn planar_chain(input: TokenStream) -> TokenStream {
    codegen::expand(input.into()).into()
}
