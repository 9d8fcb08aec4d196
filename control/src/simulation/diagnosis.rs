//! Why a run ran away: the physical or numerical cause, from the loop's eigenvalues and, when
//! nothing linear explains it, a second run at a quarter of the step (see the module docs of
//! [`super`], "Divergence").

use dynamics::Dynamics;
use nalgebra::Complex;
use swim::gait::JointTrajectory;

use super::integration::{Outcome, RunAway, integrate};
use super::{ControllerTiming, SimulationConfig, SimulationError, StepRule};
use crate::actuator::ActuatorLimits;
use crate::plant::LinearModel;
use crate::stability::{self, Divergence};

/// The physical or numerical cause of a run-away (see the module docs, "Divergence").
pub(super) fn diagnose<D: Dynamics + ?Sized>(
    plant: &D,
    design: Option<&LinearModel>,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
    r: &RunAway,
) -> Result<Divergence, SimulationError> {
    // An eigenvalue problem that does not converge answers nothing here; the checks that
    // follow, and in the end the run at a quarter of the step, still decide.
    let (a, b, k) = (r.plant_linear.a(), r.plant_linear.b(), &r.gain);
    let free =
        stability::clamped_loop_eigenvalues(a, b, k, &vec![true; b.ncols()]).unwrap_or_default();
    match config.timing {
        ControllerTiming::Digital { rate, .. } => {
            let z = stability::sampled_loop_eigenvalues(a, b, k, rate).unwrap_or_default();
            if let Some((eigenvalue, radius)) = stability::spectral_radius(&z)
                && radius >= 1.0
            {
                let nyquist = std::f64::consts::PI * rate;
                let mut beyond: Vec<Complex<f64>> = free
                    .iter()
                    .filter(|l| l.norm() > nyquist && l.im >= 0.0)
                    .copied()
                    .collect();
                beyond.sort_by(|x, y| y.re.total_cmp(&x.re));
                return Ok(Divergence::SampledUnstable {
                    eigenvalue,
                    rate,
                    beyond_nyquist: beyond,
                    stable_from: stability::lowest_stable_rate(a, b, k, rate),
                });
            }
        }
        ControllerTiming::Continuous => {
            if let Some(l) = stability::rightmost(&free)
                && l.re > 0.0
            {
                return Ok(Divergence::Unstable {
                    eigenvalue: l,
                    model_error: config.model_scale != 1.0 || design.is_some(),
                });
            }
        }
    }
    if !r.step.within_region()
        && let Some(eigenvalue) = r.step.limiting
    {
        return Ok(Divergence::StepBeyondRegion {
            step: r.step.step,
            eigenvalue,
            amplification: stability::rk4_amplification(eigenvalue * r.step.step),
            stable_step: r.step.stable_step,
        });
    }
    if config.saturation && r.clamped.iter().any(|&c| c > 0.0) {
        let open = stability::clamped_loop_eigenvalues(a, b, k, &vec![false; b.ncols()])
            .unwrap_or_default();
        if let Some(l) = stability::rightmost(&open)
            && l.re > 0.0
        {
            return Ok(Divergence::SaturationLostControl {
                clamped: r.clamped.clone(),
                open_loop: l,
            });
        }
    }
    // Nothing linear explains it: the same run at a quarter of the step decides.
    let finer = r.step.step / 4.0;
    let mut fine = config.clone();
    fine.step = finer;
    fine.step_rule = StepRule::Fixed;
    Ok(match integrate(plant, design, trajectory, limits, &fine)? {
        Outcome::Completed(_) => Divergence::StepTooCoarse {
            step: r.step.step,
            finer,
        },
        Outcome::RanAway(_) => Divergence::Nonlinear {
            confirmed_at: finer,
        },
    })
}
