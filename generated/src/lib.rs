//! Generated dynamics, produced at compile time by [`codegen_macro::planar_chain!`]:
//! the VCUUV with its geometry baked into constants, and generic chains of 1 to 8
//! links whose parameters are supplied at run time.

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

mod dispatch;
pub use dispatch::{LinkParams, MAX_RUNTIME_LINKS, Model, ModelError};
