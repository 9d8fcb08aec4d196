//! Beyond the thesis: the sample rate the digital computed-torque controller needs
//! (docs/model.md §8, thesis §3.6.1), with the thesis's 12-bit converter and with an ideal
//! one, saturation off so that only the sampling is measured.

use crate::StudyError;
use crate::tracking::{SPEC_POSITION, SPEC_VELOCITY};
use control::actuator::ActuatorLimits;
use control::plant::LinearModel;
use control::simulation::{self, ControllerTiming, Quantizer, Scenario, SimulationError};
use control::stability::{self, Divergence};
use dynamics::Dynamics;
use nalgebra::DMatrix;
use swim::gait::JointTrajectory;

/// Sample rates of the study, Hz (each a whole number of 0.25 ms steps).
pub const DIGITAL_RATES: [f64; 6] = [100.0, 200.0, 400.0, 1000.0, 2000.0, 4000.0];

/// One run of the digital controller at one rate with one converter.
#[derive(Debug, Clone, PartialEq)]
pub enum RateOutcome {
    /// The run completed.
    Completed {
        /// The worst joint's mean |e_q|, rad.
        position: f64,
        /// The worst joint's mean |e_v|, rad/s.
        velocity: f64,
        /// Spectral radius of the sampled linear loop at this rate (≥ 1: unstable, the run
        /// held bounded only by the converter's clip); `None` when it could not be computed.
        sampled_radius: Option<f64>,
    },
    /// The run diverged at `time` s, for `cause`.
    Diverged {
        /// Time the run-away was detected, s.
        time: f64,
        /// Physical or numerical, and why.
        cause: Divergence,
    },
}

impl RateOutcome {
    /// Whether the run meets docs/model.md §8.3's 1 % specification on every joint.
    #[must_use]
    pub fn meets_spec(&self) -> bool {
        match self {
            RateOutcome::Completed {
                position, velocity, ..
            } => *position <= SPEC_POSITION && *velocity <= SPEC_VELOCITY,
            RateOutcome::Diverged { .. } => false,
        }
    }
}

/// The runs at one sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct RateRuns {
    /// Sample rate, Hz.
    pub rate: f64,
    /// With the thesis's 12-bit converter (±0.5 rad).
    pub twelve_bit: RateOutcome,
    /// With an ideal converter.
    pub ideal: RateOutcome,
}

/// The lowest rate of `runs` whose run with the converter `pick` selects meets the 1 %
/// specification, Hz.
pub fn lowest_meeting(runs: &[RateRuns], pick: impl Fn(&RateRuns) -> &RateOutcome) -> Option<f64> {
    runs.iter().find(|r| pick(r).meets_spec()).map(|r| r.rate)
}

/// Runs the digital scenario without saturation at every rate of [`DIGITAL_RATES`], with the
/// 12-bit and the ideal converter, on `model` along `trajectory` with the limits `u`; `linear`
/// and `gain` (the computed-torque controller's LQR gain) give the sampled loop's spectral
/// radius.
pub fn sweep(
    model: &dyn Dynamics,
    trajectory: &JointTrajectory,
    u: &ActuatorLimits,
    linear: &LinearModel,
    gain: &DMatrix<f64>,
) -> Result<Vec<RateRuns>, StudyError> {
    let run = |rate: f64, quantizer: Option<Quantizer>| -> Result<RateOutcome, StudyError> {
        let mut config = Scenario::Digital.config();
        config.saturation = false;
        config.timing = ControllerTiming::Digital { rate, quantizer };
        match simulation::simulate(model, trajectory, u, &config) {
            Ok(sim) => {
                let m = &sim.metrics;
                let worst = |v: &[f64]| v.iter().fold(0.0, |a: f64, &b| a.max(b));
                let sampled_radius =
                    stability::sampled_loop_eigenvalues(linear.a(), linear.b(), gain, rate)
                        .and_then(|z| stability::spectral_radius(&z))
                        .map(|(_, r)| r);
                Ok(RateOutcome::Completed {
                    position: worst(&m.mean_pos_err),
                    velocity: worst(&m.mean_vel_err),
                    sampled_radius,
                })
            }
            Err(SimulationError::Diverged { time, cause }) => {
                Ok(RateOutcome::Diverged { time, cause })
            }
            Err(e) => Err(e.into()),
        }
    };
    DIGITAL_RATES
        .iter()
        .map(|&rate| {
            Ok(RateRuns {
                rate,
                twelve_bit: run(rate, Some(Quantizer::TWELVE_BIT))?,
                ideal: run(rate, None)?,
            })
        })
        .collect()
}
