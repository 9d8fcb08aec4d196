//! Geometry files for planar fish-like serial linkages.
mod model;
pub use model::*;
