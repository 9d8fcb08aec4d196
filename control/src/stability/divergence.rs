//! Why a run diverged.
//!
//! [`Divergence`] tells a physical divergence (the closed loop is unstable, the sampled loop
//! is unstable, saturation lost control of an unstable plant, the nonlinear loop left its
//! region of attraction) from a numerical one (the step lies beyond RK4's stability region),
//! each with what to do about it. A numerical failure is never reported as the closed loop
//! diverging.

use nalgebra::Complex;

use super::format::{complex, duration};

/// Why a simulation's state ran away: physical (a property of the closed loop) or numerical
/// (a property of the integration), with what to do about it. Displayed as one sentence that
/// starts with which kind it is.
#[derive(Debug, Clone, PartialEq)]
pub enum Divergence {
    /// Physical: the loop being integrated, linearized at rest, has a growing eigenvalue.
    Unstable {
        /// The eigenvalue with the largest real part, rad/s.
        eigenvalue: Complex<f64>,
        /// Whether the controller's model differs from the plant (a model-error study).
        model_error: bool,
    },
    /// Physical: the sampled loop of the digital controller has `|z| > 1`.
    SampledUnstable {
        /// Its eigenvalue of largest modulus (dimensionless).
        eigenvalue: Complex<f64>,
        /// Sample rate, Hz.
        rate: f64,
        /// The continuous-time poles (rad/s) beyond the Nyquist frequency `π·rate`.
        beyond_nyquist: Vec<Complex<f64>>,
        /// Lowest rate (Hz) at which the sampled loop is stable, if any up to 10⁷ Hz.
        stable_from: Option<f64>,
    },
    /// Physical: the actuators were clamped at their limits and the uncontrolled plant is
    /// unstable, so saturation lost control.
    SaturationLostControl {
        /// Per joint, the fraction of the steps before the divergence at which it was clamped.
        clamped: Vec<f64>,
        /// The open-loop plant's growing eigenvalue, rad/s.
        open_loop: Complex<f64>,
    },
    /// Physical: the nonlinear closed loop ran away at this step and at a quarter of it
    /// alike, although its linearization at rest is stable.
    Nonlinear {
        /// The finer step that confirmed it, s.
        confirmed_at: f64,
    },
    /// Numerical: the step puts a decaying closed-loop pole outside RK4's stability region.
    StepBeyondRegion {
        /// The step, s.
        step: f64,
        /// The pole, rad/s.
        eigenvalue: Complex<f64>,
        /// `|R(hλ)|` of that pole at this step (> 1).
        amplification: f64,
        /// RK4's stability boundary for that pole, s.
        stable_step: f64,
    },
    /// Numerical, found by experiment: the same run at a quarter of the step completed.
    StepTooCoarse {
        /// The step that diverged, s.
        step: f64,
        /// The finer step that completed, s.
        finer: f64,
    },
}

impl Divergence {
    /// Whether the closed loop itself diverged (not its numerical integration).
    pub fn is_physical(&self) -> bool {
        !matches!(
            self,
            Divergence::StepBeyondRegion { .. } | Divergence::StepTooCoarse { .. }
        )
    }
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |values: &[Complex<f64>]| {
            values
                .iter()
                .map(|v| complex(*v))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            Divergence::Unstable {
                eigenvalue,
                model_error,
            } => write!(
                f,
                "physical: the closed loop is unstable, its linearization has the eigenvalue \
                 {} rad/s{}; redesign the gains (slower poles, a better controller model)",
                complex(*eigenvalue),
                if *model_error {
                    " (the gains were designed on a model that differs from the plant)"
                } else {
                    ""
                }
            ),
            Divergence::SampledUnstable {
                eigenvalue,
                rate,
                beyond_nyquist,
                stable_from,
            } => {
                let s = eigenvalue.ln() * *rate;
                write!(
                    f,
                    "physical: the {rate} Hz sampled loop is unstable, its eigenvalue z = {} \
                     has |z| = {:.3} > 1 (equivalent continuous pole {} rad/s)",
                    complex(*eigenvalue),
                    eigenvalue.norm(),
                    complex(s)
                )?;
                if !beyond_nyquist.is_empty() {
                    write!(
                        f,
                        ", because the closed-loop poles {} rad/s lie beyond its Nyquist \
                         frequency π·{rate} = {:.0} rad/s",
                        list(beyond_nyquist),
                        std::f64::consts::PI * rate
                    )?;
                }
                match stable_from {
                    Some(r) => write!(
                        f,
                        "; sample at {r:.0} Hz or faster, or design gains whose poles are \
                         well inside the Nyquist frequency"
                    ),
                    None => write!(
                        f,
                        "; design gains whose poles are well inside the Nyquist frequency"
                    ),
                }
            }
            Divergence::SaturationLostControl { clamped, open_loop } => {
                let joints: Vec<String> = clamped
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0.0)
                    .map(|(i, c)| format!("{} ({:.0} %)", i + 1, 100.0 * c))
                    .collect();
                write!(
                    f,
                    "physical: saturation lost control, the torques of joints {} were clamped \
                     at ±u_max (share of the steps before the divergence) and the \
                     uncontrolled plant is unstable (eigenvalue {} rad/s), so the clamped \
                     actuators could not hold it; raise the torque limits, or ask for less \
                     (a slower or smaller gait)",
                    joints.join(", "),
                    complex(*open_loop)
                )
            }
            Divergence::Nonlinear { confirmed_at } => write!(
                f,
                "physical: the nonlinear closed loop runs away at this step and at a quarter \
                 of it ({}) alike, although its linearization at rest is stable, so the motion \
                 takes it out of its region of attraction; ask for a smaller or slower gait, \
                 or redesign the gains",
                duration(*confirmed_at)
            ),
            Divergence::StepBeyondRegion {
                step,
                eigenvalue,
                amplification,
                stable_step,
            } => write!(
                f,
                "numerical, not the closed loop: the step {} puts h·λ = {} outside RK4's \
                 stability region (|R(hλ)| = {:.3} > 1) for the stable closed-loop pole \
                 λ = {} rad/s; use a step of at most {} (RK4's boundary for that pole), or \
                 let the simulator choose it",
                duration(*step),
                complex(*eigenvalue * *step),
                amplification,
                complex(*eigenvalue),
                duration(*stable_step)
            ),
            Divergence::StepTooCoarse { step, finer } => write!(
                f,
                "numerical, not the closed loop: at the step {} the run runs away, at {} the \
                 same run completes; use a step of at most {}, or let the simulator choose it",
                duration(*step),
                duration(*finer),
                duration(*finer)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::rk4::{RK4_REAL_BOUNDARY, rk4_amplification};

    #[test]
    fn messages_say_which_kind() {
        let numerical = Divergence::StepBeyondRegion {
            step: 1e-3,
            eigenvalue: Complex::new(-6604.0, 0.0),
            amplification: rk4_amplification(Complex::new(-6.604, 0.0)),
            stable_step: RK4_REAL_BOUNDARY / 6604.0,
        };
        assert!(!numerical.is_physical());
        let text = numerical.to_string();
        assert!(text.starts_with("numerical, not the closed loop"), "{text}");
        assert!(text.contains("421.8 µs"), "{text}");
        assert_eq!(duration(2.5e-4), "250.0 µs");
        assert_eq!(duration(1e-3), "1.000 ms");
        let physical = Divergence::SaturationLostControl {
            clamped: vec![0.5, 0.0, 0.93],
            open_loop: Complex::new(3.21, 0.0),
        };
        assert!(physical.is_physical());
        let text = physical.to_string();
        assert!(
            text.starts_with("physical: saturation lost control"),
            "{text}"
        );
        assert!(text.contains("joints 1 (50 %), 3 (93 %)"), "{text}");
    }
}
