//! Geometry files for planar fish-like serial linkages.
//!
//! A geometry file (TOML; the format is documented in [`mod@format`] and `FORMAT.md`)
//! describes a vehicle's links, water, gait, depth profile, hydraulics and actuator ratings
//! in the units it declares. The reader ([`Vehicle::from_toml_str`], [`Vehicle::from_path`]) validates it
//! and converts it to the SI [`Vehicle`], reporting problems as located [`GeometryError`]s.
//! The VCUUV of the thesis is built in ([`VCUUV_TOML`], [`Vehicle::vcuuv`]), and so is a
//! small electric-servo robot ([`SERVO_ROBOT_TOML`]).
//! [`added_mass`] gives Lighthill's added mass along the tail and its exact per-link
//! moments; [`units`] holds the conversion factors of the thesis's units.
#![warn(missing_docs)]

pub mod added_mass;
mod error;
pub mod format;
mod model;
pub mod units;

pub use added_mass::Moments;
pub use error::{GeometryError, Problem};
pub use format::{SERVO_ROBOT_TOML, VCUUV_SOURCE_NAME, VCUUV_TOML};
pub use model::*;
