//! The reference model: a planar revolute chain in vacuo (docs/model.md §4) and its linear
//! elongated-body hydrodynamics (docs/model.md §5, block D), each computed from first principles
//! and independently of the `symbolic` crate.

pub mod chain;
pub mod crba;
pub mod depth;
pub mod ebt;
pub mod energy;
pub mod floating;
pub mod integrate;
pub mod loaded;
pub mod rnea;
pub mod vcuuv;
