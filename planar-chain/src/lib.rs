//! The one crate a user's controller depends on: the `planar_chain!` macro, which derives a
//! planar chain's dynamics and emits them as straight-line Rust at compile time, and the
//! [`Dynamics`] interface (with [`Link`], [`Moments`], [`Forebody`] and the one RK4 step,
//! [`integrate::rk4_step`]) that the emitted modules implement and take. The emitted code
//! names that interface through this crate (`::planar_chain::…`), so a crate that calls the
//! macro needs no other fishdyn dependency. `no_std`, no allocation: the emitted code uses
//! only `core`.
//!
//! ```
//! planar_chain::planar_chain! { name = two_link, links = 2 }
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
//! The macro's keys are documented on [`planar_chain!`] (the `codegen-macro` crate) and in
//! the repository's docs/generator.md.

#![no_std]

pub use codegen_macro::planar_chain;
pub use dynamics::*;
