//! The hydraulic plant of a fish-like linkage (docs/model.md §9; thesis §2.4 and Appendix C).
//!
//! Each joint of the tail is driven by a servovalve-controlled hydraulic cylinder whose
//! ends are fixed to the two bodies meeting at the joint. This crate turns the geometry
//! file's `[hydraulics]` table and a torque and motion history into what the hydraulics
//! must deliver:
//!
//! * [`piston`]: exact piston extension, rate (chain rule) and moment arm `∂s/∂q` from the
//!   joint state;
//! * [`plant`]: piston force, chamber pressure (bore or annulus side by direction of motion
//!   and orientation), flow, valve pressure drop, servovalve current by Darcy's orifice law,
//!   input and output power and efficiency, with over-pressure and over-current flags, and
//!   peak/mean summaries;
//! * [`limits`]: the actuator torque limits of docs/model.md §7 from the geometry;
//! * [`study`]: the thesis's Appendix C sizing study, a self-contained model with its stated
//!   inputs, compared with Table C.2;
//! * [`history`]: a CSV reader for `t, q, q̇, τ` histories.
//!
//! Everything is SI inside; the thesis's units (psi, gpm, mA, in·lbf) belong at the edges,
//! through [`geometry::units`].
//!
//! ```
//! use hydraulics::study::AppendixC;
//!
//! // Appendix C's sizing study at the default gait's joint amplitudes (1.52°, 3.70°, 6.14°,
//! // 16.47°): the mean efficiency comes out near the thesis's 39 % (Table C.2).
//! let amplitudes = [1.52f64, 3.70, 6.14, 16.47].map(f64::to_radians);
//! let run = AppendixC::thesis(&amplitudes).unwrap().run().unwrap();
//! assert!((run.table.efficiency_avg - 0.39).abs() < 0.01);
//! ```
#![warn(missing_docs)]

mod error;
pub mod history;
pub mod limits;
pub mod piston;
pub mod plant;
pub mod study;

pub use error::HydraulicsError;
pub use limits::{ActuatorLimit, actuator_limits};
pub use piston::Piston;
pub use plant::{Actuator, Chamber, CylinderState, History, Instant, Plant, Run, Summary, Supply};
