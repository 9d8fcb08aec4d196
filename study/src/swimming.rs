//! The vehicle swimming free (docs/model.md §11): a run's joint torques set beside the
//! actuator limits and beside the clamped forebody's, and the published comparisons of
//! docs/model.md §11.5 (Dewar and Graham's speed, the VCUUV's trials). The run itself is
//! [`freeswim::swimming::swim`].

use freeswim::swimming::Summary;
use geometry::Vehicle;

/// Time of a commanded heading step, s.
pub const HEADING_STEP_AT_S: f64 = 2.0;
/// Dewar and Graham's speed of the yellowfin tuna at 1 Hz, body lengths/s (thesis ref. [5],
/// the thesis's assumed U; docs/model.md §11.5).
pub const DEWAR_GRAHAM_BL_S: f64 = 0.656;
/// The tail-beat frequency of Dewar and Graham's speed, Hz.
pub const DEWAR_GRAHAM_HZ: f64 = 1.0;
/// The VCUUV's top speed in trials, m/s (Anderson and Chhabra 2002, docs/model.md §11).
pub const VCUUV_SPEED_M_S: f64 = 1.2;
/// The VCUUV's top turn rate in trials, °/s (Anderson and Chhabra 2002, docs/model.md §11).
pub const VCUUV_TURN_DEG_S: f64 = 75.0;
/// A run's joint torques against the actuator limits and against the clamped forebody.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueCheck {
    /// The actuator limits, N·m per joint (`None` when the vehicle states none).
    pub limits: Option<Vec<f64>>,
    /// Joints (1-based) whose peak |τ| over the run exceeds the limit.
    pub over_limit: Vec<usize>,
    /// Per joint, the free body's steady-window peak |τ| relative to the clamped forebody's,
    /// `100 (free − clamped) / clamped`, %; `None` when the run has no clamped comparison
    /// (steering by heading).
    pub change_clamped_to_free_pct: Option<Vec<f64>>,
}

impl TorqueCheck {
    /// The check of `summary`, a run of `vehicle`.
    #[must_use]
    pub fn of(vehicle: &Vehicle, summary: &Summary) -> Self {
        let limits = control::actuator::ActuatorLimits::of_vehicle(vehicle)
            .ok()
            .map(|l| l.u_max().to_vec());
        let over_limit = match &limits {
            Some(l) => (0..l.len())
                .filter(|&i| summary.peak_torque[i] > l[i])
                .map(|i| i + 1)
                .collect(),
            None => Vec::new(),
        };
        let change_clamped_to_free_pct = summary.clamped_peak_torque.as_ref().map(|c| {
            c.iter()
                .zip(&summary.window_peak_torque)
                .map(|(c, f)| 100.0 * (f - c) / c)
                .collect()
        });
        Self {
            limits,
            over_limit,
            change_clamped_to_free_pct,
        }
    }
}
