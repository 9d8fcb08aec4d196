//! The timing of one run, validated: the grid of switching instants and how many grid steps
//! lie between records, controller samples and noise samples (see the module docs of
//! [`super`], "Integration").

use super::{ControllerTiming, SimulationConfig, SimulationError};

/// Relative tolerance on "a whole multiple of the step".
const GRID_TOLERANCE: f64 = 1e-9;

/// The validated timing of one run. Counts are in steps of the grid [`Schedule::grid`];
/// [`Schedule::refined`] turns them into steps of the integrator once it divides the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Schedule {
    /// The grid step, s: every switching instant is a multiple of it.
    pub grid: f64,
    /// Grid steps in the run.
    pub grid_steps: usize,
    /// Grid steps between recorded samples.
    pub record_every: usize,
    /// Start of the metrics window, s.
    pub metrics_start: f64,
    /// Length of the run, s (a whole number of grid steps).
    pub duration: f64,
    /// Grid steps between a digital controller's samples; `None` for a continuous one.
    pub sample_every: Option<usize>,
    /// Grid steps between noise samples; `None` without noise.
    pub noise_every: Option<usize>,
}

impl Schedule {
    /// The timing of `config` for a chain of `joints` joints, every interval checked to be a
    /// positive whole multiple of the grid step and every setting in range.
    pub fn of(config: &SimulationConfig, joints: usize) -> Result<Schedule, SimulationError> {
        let grid = positive(config.step, "step")?;
        let grid_steps = steps_in(config.duration, grid, "duration")?;
        let record_every = steps_in(config.record_interval, grid, "record_interval")?;
        let metrics_start = non_negative(config.metrics_start, "metrics_start")?;
        let duration = grid_steps as f64 * grid;
        if metrics_start >= duration {
            return Err(SimulationError::InvalidSetting {
                field: "metrics_start",
                value: metrics_start,
                requirement: "must be before the end of the run",
            });
        }
        let sample_every = sample_every(config, grid)?;
        let noise_every = match (&config.noise, sample_every) {
            (None, _) => None,
            (Some(noise), every) => {
                non_negative(noise.position, "noise.position")?;
                non_negative(noise.velocity, "noise.velocity")?;
                Some(match every {
                    Some(e) => e,
                    None => steps_in(noise.interval, grid, "noise.interval")?,
                })
            }
        };
        check_disturbance(config, joints, grid)?;
        Ok(Schedule {
            grid,
            grid_steps,
            record_every,
            metrics_start,
            duration,
            sample_every,
            noise_every,
        })
    }

    /// The same timing counted in steps of an integrator that divides the grid step into
    /// `divisions` equal parts: every count is multiplied by `divisions` (`grid`, `duration`
    /// and `metrics_start` stay as they are).
    pub fn refined(&self, divisions: usize) -> Schedule {
        Schedule {
            grid_steps: self.grid_steps * divisions,
            record_every: self.record_every * divisions,
            sample_every: self.sample_every.map(|e| e * divisions),
            noise_every: self.noise_every.map(|e| e * divisions),
            ..*self
        }
    }
}

/// Grid steps between a digital controller's samples (its rate and quantizer checked);
/// `None` for a continuous controller.
fn sample_every(config: &SimulationConfig, grid: f64) -> Result<Option<usize>, SimulationError> {
    let ControllerTiming::Digital { rate, quantizer } = config.timing else {
        return Ok(None);
    };
    let rate = positive(rate, "timing.rate")?;
    if let Some(qz) = quantizer {
        positive(qz.range, "timing.quantizer.range")?;
        if !(1..=31).contains(&qz.bits) {
            return Err(SimulationError::InvalidSetting {
                field: "timing.quantizer.bits",
                value: f64::from(qz.bits),
                requirement: "must be 1 to 31",
            });
        }
    }
    Ok(Some(steps_in(
        1.0 / rate,
        grid,
        "timing.rate (its period)",
    )?))
}

/// Checks the disturbance of `config`: an existing joint, a finite torque, and an onset and a
/// duration on the grid.
fn check_disturbance(
    config: &SimulationConfig,
    joints: usize,
    grid: f64,
) -> Result<(), SimulationError> {
    let Some(d) = &config.disturbance else {
        return Ok(());
    };
    if d.joint >= joints {
        return Err(SimulationError::DisturbanceJoint {
            joint: d.joint + 1,
            joints,
        });
    }
    if !d.torque.is_finite() {
        return Err(SimulationError::InvalidSetting {
            field: "disturbance.torque",
            value: d.torque,
            requirement: "must be finite",
        });
    }
    if d.onset != 0.0 {
        steps_in(d.onset, grid, "disturbance.onset")?;
    }
    if d.duration.is_nan() || d.duration <= 0.0 {
        return Err(SimulationError::InvalidSetting {
            field: "disturbance.duration",
            value: d.duration,
            requirement: "must be positive (s; infinite for a sustained step)",
        });
    }
    if d.duration.is_finite() {
        steps_in(d.duration, grid, "disturbance.duration")?;
    }
    Ok(())
}

/// Number of whole steps in `interval`, or an error naming `field` if it is not a positive
/// multiple of `step`.
pub(super) fn steps_in(
    interval: f64,
    step: f64,
    field: &'static str,
) -> Result<usize, SimulationError> {
    let ratio = interval / step;
    let rounded = ratio.round();
    if !(interval.is_finite()
        && rounded >= 1.0
        && (ratio - rounded).abs() <= GRID_TOLERANCE * ratio)
    {
        return Err(SimulationError::InvalidSetting {
            field,
            value: interval,
            requirement: "must be a positive whole multiple of the integration step",
        });
    }
    Ok(rounded as usize)
}

pub(super) fn positive(value: f64, field: &'static str) -> Result<f64, SimulationError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimulationError::InvalidSetting {
            field,
            value,
            requirement: "must be finite and > 0",
        })
    }
}

fn non_negative(value: f64, field: &'static str) -> Result<f64, SimulationError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(SimulationError::InvalidSetting {
            field,
            value,
            requirement: "must be finite and ≥ 0",
        })
    }
}
