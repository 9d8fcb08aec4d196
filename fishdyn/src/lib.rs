//! The analyses behind the `fishdyn` command line, as a library: each module is one analysis
//! of a vehicle read from a geometry file, shared by the command that prints it and by the
//! report that collects them all.
//!
//! | module | analysis | thesis |
//! |---|---|---|
//! | [`vehicle`] | which vehicle ([`GeometryArgs`]: `--geometry FILE` or the embedded VCUUV) and the evaluator of its dynamics | Table 2.1 |
//! | [`kinematics`] | the gait's desired joint trajectories, sampled, tabulated and drawn | §2.2, Figs. 2-2, 2-14 |
//! | [`torques`] | the torques of the model blocks A–F along the gait | §2.3, Figs. 2-15 to 2-18 |
//! | [`design`] | the LQR designs on the linear model F, the actuator limits, realism | §3.5, eqs 3.15–3.16 |
//! | [`tracking`] | closed-loop computed-torque runs of the robustness scenarios | §3.6, Figs. 3-8 to 3-27 |
//! | [`plant`] | the hydraulic plant along the gait | Appendix C, Figs. C-1 to C-6 |
//! | [`thesis_scale`] | the VCUUV at the thesis's own load scale: the added-mass scale fitted to Table C.2 and Fig. 2-17 | Table C.2, Fig. 2-17 |
//! | [`thesis`] | every number the thesis publishes that fishdyn computes, calibrated against as-printed | docs/model.md §14 |
//! | [`swimming`] | the vehicle swimming free: speed, turning, recoil, heading control, the clamped forebody checked | beyond the thesis (§2.5, §4.3) |
//! | [`operations`] | operation counts of the generated code against the term-by-term expansion | Appendices A, B |
//! | [`report`] | all of them in one folder, `report.md` and `report.html` | the whole thesis |
//! | [`output`] | the files and the stream the analyses write | |
//!
//! Every failure is a [`CliError`]: one readable line, which the binary prints before exiting
//! with status 2.
//!
//! ```
//! let vehicle = fishdyn::GeometryArgs::default().load()?;
//! let (_, linear) = fishdyn::design::linear_model(&vehicle)?;
//! assert_eq!(linear.joints(), 4);
//! # Ok::<(), fishdyn::CliError>(())
//! ```

pub mod design;
pub mod error;
pub mod kinematics;
pub mod operations;
pub mod output;
pub mod plant;
pub mod report;
pub mod swimming;
pub mod thesis;
pub mod thesis_scale;
pub mod torques;
pub mod tracking;
pub mod vehicle;

pub use error::CliError;
pub use vehicle::GeometryArgs;
