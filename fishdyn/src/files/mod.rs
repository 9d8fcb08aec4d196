//! The files the analyses write: CSV tables and PNG figures, one module per analysis of
//! [`study`] whose results they hold.
//!
//! | module | files | thesis |
//! |---|---|---|
//! | [`kinematics`] | `kinematics.csv`, `tail_shape.csv`, Figs. 2-2 and 2-14 | §2.2 |
//! | [`torques`] | `compare.csv`, Figs. 2-15 to 2-18 | §2.3 |
//! | [`lqr`] | `lqr_step.csv`, `lqr_tracking.csv`, Figs. 3-2 to 3-6 | §3.5 |
//! | [`tracking`] | a closed-loop run's CSV and figures | §3.6, Figs. 3-8 to 3-27 |
//! | [`plant`] | a hydraulic plant run's instants and Figs. C-1 to C-6 | Appendix C |
//! | [`swimming`] | a free-swimming run's CSV and figures | beyond the thesis |

pub mod kinematics;
pub mod lqr;
pub mod plant;
pub mod swimming;
pub mod torques;
pub mod tracking;
