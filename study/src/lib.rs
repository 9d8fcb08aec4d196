//! The thesis study as a library: the analyses of a vehicle read from a geometry file (by
//! default the VCUUV of the thesis, Table 2.1) that the `fishdyn` command line prints and its
//! report collects. Each analysis returns data (SI units inside) and a typed [`StudyError`];
//! text, CSV tables and figures are the command line's.
//!
//! | module | analysis | thesis |
//! |---|---|---|
//! | [`vehicle`] | the vehicle (a geometry file or the embedded VCUUV) and the evaluator of its dynamics | Table 2.1 |
//! | [`kinematics`] | the published joint amplitudes of the gait | §2.2, Table 2.1 |
//! | [`torques`] | the torques of the model blocks A–F along the gait | §2.3, Figs. 2-15 to 2-18 |
//! | [`design`] | the LQR designs on the linear model F, the actuator limits, realism | §3.5, eqs 3.15–3.16 |
//! | [`tracking`] | the settings of the closed-loop computed-torque runs and the thesis's claims | §3.6, Figs. 3-8 to 3-27 |
//! | [`plant`] | the feedforward history that drives the hydraulic plant | Appendix C |
//! | [`sample_rate`] | the digital controller's errors against its sample rate | beyond the thesis (§3.6.1) |
//! | [`thesis_scale`] | the added-mass scale fitted to Table C.2 and Fig. 2-17, the robustness scenarios at each scale | Table C.2, Fig. 2-17 |
//! | [`swimming`] | the report's free-swimming runs, their torques checked, and the published speeds | beyond the thesis (§2.5, §4.3) |
//!
//! ```
//! // The linear model F of the embedded VCUUV: four joints, M = Λ + H(0) in kg·m².
//! let vehicle = study::vehicle::load(None)?;
//! let (_, linear) = study::design::linear_model(&vehicle)?;
//! assert_eq!(linear.joints(), 4);
//! // Its actuator limits, N·m per joint, are positive.
//! let limits = study::design::limits(&vehicle)?;
//! assert!(limits.u_max().iter().all(|u| *u > 0.0));
//! # Ok::<(), study::StudyError>(())
//! ```

#![warn(missing_docs)]

pub mod design;
pub mod error;
pub mod kinematics;
pub mod plant;
pub mod sample_rate;
pub mod swimming;
pub mod thesis;
pub mod thesis_scale;
pub mod torques;
pub mod tracking;
pub mod vehicle;

pub use error::StudyError;
