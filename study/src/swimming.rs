//! The vehicle swimming free (docs/model.md §11): a run's joint torques set beside the
//! actuator limits and beside the clamped forebody's, and the published comparisons of
//! docs/model.md §11.5 (Dewar and Graham's speed, the VCUUV's trials). The run itself is
//! [`freeswim::swimming::swim`].

use crate::StudyError;
use freeswim::swimming::{Outcome, Settings, Steering, Summary, swim};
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

/// Tail bias of the two turning runs, degrees (positive turns clockwise).
pub const BIAS_DEG: f64 = 10.0;
/// The commanded heading step, degrees.
pub const HEADING_STEP_DEG: f64 = 30.0;

/// One free-swimming run of the report's section 8.
pub struct FreeRun {
    /// File stem of its CSV.
    pub stem: &'static str,
    /// Short description.
    pub label: String,
    /// How the tail is steered.
    pub steering: Steering,
}

/// The report's four runs: the gait alone, a tail bias each way, a heading step.
pub fn report_runs() -> [FreeRun; 4] {
    [
        FreeRun {
            stem: "free_gait",
            label: "gait, no bias".into(),
            steering: Steering::Bias(0.0),
        },
        FreeRun {
            stem: "free_bias_plus10",
            label: format!("tail bias +{BIAS_DEG}°"),
            steering: Steering::Bias(BIAS_DEG.to_radians()),
        },
        FreeRun {
            stem: "free_bias_minus10",
            label: format!("tail bias −{BIAS_DEG}°"),
            steering: Steering::Bias(-BIAS_DEG.to_radians()),
        },
        FreeRun {
            stem: "free_heading_step",
            label: format!("heading step {HEADING_STEP_DEG}° at {HEADING_STEP_AT_S} s"),
            steering: Steering::HeadingStep {
                step: HEADING_STEP_DEG.to_radians(),
                at: HEADING_STEP_AT_S,
            },
        },
    ]
}

/// Swims `vehicle` in every run of `runs` with the settings `base` and the run's steering,
/// each on its own thread (they are independent).
pub fn swim_all(
    vehicle: &Vehicle,
    base: &Settings,
    runs: &[FreeRun],
) -> Result<Vec<Outcome>, StudyError> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = runs
            .iter()
            .map(|r| {
                let settings = Settings {
                    steering: r.steering,
                    ..*base
                };
                scope.spawn(move || swim(vehicle, &settings))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| match h.join() {
                Ok(r) => r.map_err(StudyError::from),
                Err(_) => Err(StudyError::RunStopped("free-swimming")),
            })
            .collect()
    })
}
