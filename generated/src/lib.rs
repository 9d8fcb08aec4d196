//! Generated dynamics, produced at compile time by [`codegen_macro::planar_chain!`]:
//! the VCUUV with its geometry baked into constants, generic chains of 1 to 8
//! links whose parameters are supplied at run time, and 12- and 16-link chains with H, c
//! and forward dynamics only.

#![no_std]

codegen_macro::planar_chain! { name = vcuuv, geometry = "../geometry/vcuuv.toml", params = baked }

codegen_macro::planar_chain! { name = chain1, links = 1 }
codegen_macro::planar_chain! { name = chain2, links = 2 }
codegen_macro::planar_chain! { name = chain3, links = 3 }
codegen_macro::planar_chain! { name = chain4, links = 4 }
codegen_macro::planar_chain! { name = chain5, links = 5 }
codegen_macro::planar_chain! { name = chain6, links = 6 }
codegen_macro::planar_chain! { name = chain7, links = 7 }
codegen_macro::planar_chain! { name = chain8, links = 8 }

// Longer chains for the growth benchmarks (`benches`), with only what they measure.
codegen_macro::planar_chain! { name = chain12, links = 12, functions = [inertia, coriolis, inertia_and_coriolis, forward_dynamics] }
codegen_macro::planar_chain! { name = chain16, links = 16, functions = [inertia, coriolis, inertia_and_coriolis, forward_dynamics] }

mod dispatch;
pub use dispatch::{LinkParams, MAX_RUNTIME_LINKS, Model, ModelError};
