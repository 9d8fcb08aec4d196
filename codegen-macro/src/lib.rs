//! `planar_chain!` — dynamics of a planar serial chain, derived and emitted at compile
//! time. A thin shim: all the work, including error reporting with spans and the stub
//! that stops follow-on errors, is in [`codegen::expand`].
//!
//! ```
//! codegen_macro::planar_chain! { name = two_link, links = 2 }
//!
//! use planar_chain::{Dynamics, Link, Moments};
//! let links = [Link { mass: 1.0, inertia: 0.1, length: 0.5, centroid: 0.25, lateral_centroid: 0.0 }; 2];
//! let p = two_link::Params::new(&links, &[Moments::default(); 2], 0.0).unwrap();
//! let h = p.inertia(&[0.0, 0.3]);
//! assert_eq!(h[0][1], h[1][0]);
//! // The same module through the dynamics interface, as generic code sees it:
//! let mut flat = [0.0; 4];
//! Dynamics::inertia(&p, &[0.0, 0.3], &mut flat);
//! assert_eq!(flat, [h[0][0], h[0][1], h[1][0], h[1][1]]);
//! ```
//!
//! Keys: `name` (module name), `geometry = "file.toml"` (relative to the invoking
//! crate's `CARGO_MANIFEST_DIR`; the crate rebuilds when it changes) or `links = N`,
//! `params = baked | runtime` (default: baked with a geometry, runtime with `links`),
//! `functions = [...]` (default: all; see the `codegen` crate docs), `general = [...]`
//! (matrices also emitted through the general emission path, as `<name>_general`).
//!
//! A module with every function implements the `dynamics::Dynamics` interface (a baked one
//! on its unit struct `Model`, a run-time one on `Params`) and takes `dynamics::Link` and
//! `dynamics::Moments`, which it names through the `planar-chain` crate
//! (`::planar_chain::…`): a user's crate depends on `planar-chain` alone, which re-exports
//! this macro beside the interface (`no_std`, no run-time dependencies).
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
