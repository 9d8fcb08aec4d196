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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::{DEFAULT_STEP, DIGITAL_RATE, Quantizer, TorqueDisturbance};

    fn field_of(e: SimulationError) -> &'static str {
        match e {
            SimulationError::InvalidSetting { field, .. } => field,
            other => panic!("not an invalid setting: {other}"),
        }
    }

    #[test]
    fn the_nominal_run_counts_its_steps_on_the_grid() {
        let config = SimulationConfig::nominal();
        let s = Schedule::of(&config, 4).unwrap();
        assert_eq!(s.grid, DEFAULT_STEP);
        // 5 s at 0.25 ms, a record every 2.5 ms.
        assert_eq!(s.grid_steps, 20_000);
        assert_eq!(s.record_every, 10);
        assert_eq!(s.duration, 5.0);
        assert_eq!((s.sample_every, s.noise_every), (None, None));
        // Refined into 3 integration steps per grid step: every count triples, times stay.
        let r = s.refined(3);
        assert_eq!((r.grid_steps, r.record_every), (60_000, 30));
        assert_eq!(
            (r.grid, r.duration, r.metrics_start),
            (s.grid, s.duration, 0.0)
        );
    }

    #[test]
    fn a_digital_controller_samples_and_draws_noise_at_its_rate() {
        let mut config = SimulationConfig::nominal();
        config.timing = ControllerTiming::Digital {
            rate: DIGITAL_RATE,
            quantizer: Some(Quantizer::TWELVE_BIT),
        };
        config.noise = Some(crate::simulation::SensorNoise::QUANTIZATION_LEVELS);
        let s = Schedule::of(&config, 4).unwrap();
        // 100 Hz on the 0.25 ms grid: every 40 steps, and the noise with it.
        assert_eq!((s.sample_every, s.noise_every), (Some(40), Some(40)));
        assert_eq!(s.refined(2).sample_every, Some(80));
    }

    #[test]
    fn settings_off_the_grid_or_out_of_range_name_their_field() {
        let base = SimulationConfig::nominal;
        let mut c = base();
        c.duration = 1.0001e-4; // not a whole number of 0.25 ms steps
        assert_eq!(field_of(Schedule::of(&c, 4).unwrap_err()), "duration");
        let mut c = base();
        c.step = -1.0;
        assert_eq!(field_of(Schedule::of(&c, 4).unwrap_err()), "step");
        let mut c = base();
        c.metrics_start = c.duration;
        assert_eq!(field_of(Schedule::of(&c, 4).unwrap_err()), "metrics_start");
        let mut c = base();
        c.timing = ControllerTiming::Digital {
            rate: 300.0, // a 3.33 ms period is not on the grid
            quantizer: None,
        };
        assert_eq!(
            field_of(Schedule::of(&c, 4).unwrap_err()),
            "timing.rate (its period)"
        );
        let mut c = base();
        c.timing = ControllerTiming::Digital {
            rate: DIGITAL_RATE,
            quantizer: Some(Quantizer {
                bits: 0,
                range: 0.5,
            }),
        };
        assert_eq!(
            field_of(Schedule::of(&c, 4).unwrap_err()),
            "timing.quantizer.bits"
        );
    }

    #[test]
    fn a_disturbance_must_act_on_a_joint_on_the_grid() {
        let mut c = SimulationConfig::nominal();
        let pulse = TorqueDisturbance {
            joint: 3,
            torque: 10.0,
            onset: 2.5,
            duration: 0.1,
        };
        c.disturbance = Some(pulse);
        assert!(Schedule::of(&c, 4).is_ok());
        assert_eq!(
            Schedule::of(&c, 3).unwrap_err(),
            SimulationError::DisturbanceJoint {
                joint: 4,
                joints: 3
            }
        );
        c.disturbance = Some(TorqueDisturbance {
            onset: 2.50001,
            ..pulse
        });
        assert_eq!(
            field_of(Schedule::of(&c, 4).unwrap_err()),
            "disturbance.onset"
        );
        c.disturbance = Some(TorqueDisturbance {
            duration: 0.0,
            ..pulse
        });
        assert_eq!(
            field_of(Schedule::of(&c, 4).unwrap_err()),
            "disturbance.duration"
        );
        c.disturbance = Some(TorqueDisturbance {
            duration: f64::INFINITY,
            ..pulse
        });
        assert!(Schedule::of(&c, 4).is_ok(), "a sustained step");
    }
}
