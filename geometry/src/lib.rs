//! Geometry files for planar fish-like serial linkages.
//!
//! A geometry file (TOML; the format is documented in [`mod@format`] and `FORMAT.md`)
//! describes a vehicle's links, water, gait, depth profile, hydraulics and actuator ratings
//! in the units it declares. The reader ([`Vehicle::from_toml_str`], [`Vehicle::from_path`]) validates it
//! and converts it to the SI [`Vehicle`], reporting problems as located [`GeometryError`]s.
//! The VCUUV of the thesis is built in ([`VCUUV_TOML`], [`Vehicle::vcuuv`]), and so is a
//! small electric-servo robot ([`SERVO_ROBOT_TOML`]).
//! [`added_mass`] gives Lighthill's added mass along the body and its exact per-link (and
//! forebody) moments; [`estimate`] the documented estimates of the forebody and the drag;
//! [`units`] holds the conversion factors of the thesis's units.
//!
//! ```
//! use geometry::Vehicle;
//!
//! // The embedded VCUUV: four links, SI inside (Table 2.2's links and §1.3's 2.4 m body in metres).
//! let vcuuv = Vehicle::vcuuv();
//! assert_eq!(vcuuv.links.len(), 4);
//! assert!((vcuuv.gait.body_length - 94.5 * geometry::units::INCH).abs() < 1e-12); // 2.4 m
//!
//! // A bad value is refused with the file, the line and the field.
//! let text = geometry::SERVO_ROBOT_TOML.replacen("mass = 0.35", "mass = -0.35", 1);
//! let err = Vehicle::from_toml_str(&text, "robot.toml").unwrap_err().to_string();
//! assert!(err.starts_with("robot.toml:") && err.contains("mass"), "{err}");
//! ```
#![warn(missing_docs)]

pub mod added_mass;
mod error;
pub mod estimate;
pub mod format;
mod model;
pub mod units;

pub use added_mass::{Moments, Outside};
pub use error::{GeometryError, Problem};
pub use format::{SERVO_ROBOT_TOML, VCUUV_AS_PRINTED_TOML, VCUUV_SOURCE_NAME, VCUUV_TOML};
pub use model::*;
