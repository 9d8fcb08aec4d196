//! The fast path of [`crate::simulation`]'s exact linear loop, for thousands of runs of the
//! same plant and desired motion with different controllers (a Monte-Carlo sweep of model
//! error, `sweep`).
//!
//! A model-error loop is linear (linear plant F, continuous controller, no noise, disturbance
//! or saturation), so the simulation integrates it exactly per step:
//! `ẋ = (A − BK) x + B g(t)` with `g = τ_ff + K x_d` from the look-up table, interpolated
//! quadratically through each step's start, middle and end ([`ExponentialStep`]). This module
//! runs the same arithmetic with what does not change between samples done once:
//!
//! - the exact desired state `x_d(t_k)` at every metrics instant (the same for every run:
//!   it is the true gait) is tabulated once per [`ExactLoop`];
//! - `g` depends on the sample (its gains and feedforward) but is periodic with the gait:
//!   when a period holds a whole number of half steps, `g` is evaluated over one period only
//!   and read back for the others.
//!
//! Everything else (the LQR design, the table, the step's matrix exponential) is the
//! simulation's own code. The test `the_fast_loop_equals_control_s_simulation`
//! (`sweep/tests/sweep.rs`) holds the metrics to [`simulation::simulate_designed_on`] to
//! 1e-9 relative. A run that leaves the desired motion by more than
//! [`simulation::RUNAWAY_ERROR`] is [`Failure::RanAway`]: hand it to the simulation, which
//! diagnoses it.

use crate::actuator::ActuatorLimits;
use crate::computed_torque::ComputedTorque;
use crate::feedforward::FeedforwardTable;
use crate::plant::LinearModel;
use crate::simulation::{self, FeedforwardSource, SimulationConfig};
use crate::stability::ExponentialStep;
use swim::gait::JointTrajectory;

/// Relative tolerance for "a period is a whole number of half steps".
const PERIOD_TOLERANCE: f64 = 1e-9;

/// The run-independent part of the loop: the true plant's model F, the step and the exact
/// desired state at every step.
pub struct ExactLoop {
    plant: LinearModel,
    step: f64,
    steps: usize,
    /// `x_d(k h) = [q_d; q̇_d]`, `2N` values per step `k = 0..=steps`.
    desired: Vec<f64>,
    /// Half steps per gait period, when whole.
    period_halves: Option<usize>,
    table_samples: usize,
}

/// The tracking errors of one run over every step instant `t = 0, h, …, duration`.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopErrors {
    /// Mean `|q_d − q|` per joint, rad.
    pub mean_pos_err: Vec<f64>,
    /// Max `|q_d − q|` per joint, rad.
    pub max_pos_err: Vec<f64>,
    /// Mean `|q̇_d − q̇|` per joint, rad/s.
    pub mean_vel_err: Vec<f64>,
    /// Max `|q̇_d − q̇|` per joint, rad/s.
    pub max_vel_err: Vec<f64>,
}

/// Why the fast loop has no errors for a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The design failed (message).
    Design(String),
    /// The state left the desired motion: control's simulation must diagnose it.
    RanAway,
}

impl ExactLoop {
    /// The loop of `config` (a linear scenario with the look-up-table feedforward, such as
    /// the nominal one with its run length; the caller checks it by one ordinary simulation)
    /// for `plant` tracking `trajectory`.
    ///
    /// # Errors
    ///
    /// The trajectory's error at a step instant, or a configuration with the direct
    /// feedforward, in words.
    pub fn new(
        plant: LinearModel,
        trajectory: &JointTrajectory,
        config: &SimulationConfig,
    ) -> Result<Self, String> {
        let n = plant.joints();
        let h = config.step;
        let steps = (config.duration / h).round() as usize;
        let mut desired = vec![0.0; (steps + 1) * 2 * n];
        let mut qdd = vec![0.0; n];
        for (s, x) in desired.chunks_exact_mut(2 * n).enumerate() {
            let (q, qd) = x.split_at_mut(n);
            trajectory
                .eval_into(s as f64 * h, q, qd, &mut qdd)
                .map_err(|e| e.to_string())?;
        }
        let halves = trajectory.period() / (0.5 * h);
        let period_halves = (halves.round() >= 1.0
            && (halves - halves.round()).abs() <= PERIOD_TOLERANCE * halves)
            .then_some(halves.round() as usize);
        let table_samples = match config.feedforward {
            FeedforwardSource::Table { samples } => samples,
            FeedforwardSource::Direct => return Err("the sweep uses the look-up table".into()),
        };
        Ok(Self {
            plant,
            step: h,
            steps,
            desired,
            period_halves,
            table_samples,
        })
    }

    /// The closed loop with the controller designed on `design`, on the true plant.
    ///
    /// # Errors
    ///
    /// [`Failure::Design`] if the controller or its table cannot be designed,
    /// [`Failure::RanAway`] if the state leaves the desired motion.
    pub fn run(
        &self,
        design: &LinearModel,
        trajectory: &JointTrajectory,
        limits: &ActuatorLimits,
        config: &SimulationConfig,
    ) -> Result<LoopErrors, Failure> {
        let n = self.plant.joints();
        let h = self.step;
        let design_error = |e: &dyn std::fmt::Display| Failure::Design(e.to_string());
        let controller =
            ComputedTorque::design(design, limits, &config.bounds).map_err(|e| design_error(&e))?;
        let table = FeedforwardTable::build(trajectory, design, self.table_samples)
            .map_err(|e| design_error(&e))?;
        let gain = controller.lqr().gain();
        let a_cl = self.plant.a() - self.plant.b() * gain;
        let exact = ExponentialStep::new(&a_cl, self.plant.b(), h);

        // g = τ_ff + K (x_d,table − 0) at every half step (over one period when it repeats).
        let halves = 2 * self.steps + 1;
        let distinct = self.period_halves.map_or(halves, |p| p.min(halves));
        let mut g = vec![0.0; distinct * n];
        let (mut q_d, mut qd_d, mut tau) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut up, mut ud, zero) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (m, gm) in g.chunks_exact_mut(n).enumerate() {
            let t = m as f64 * 0.5 * h;
            table
                .eval_into(t, &mut q_d, &mut qd_d, &mut tau)
                .map_err(|e| design_error(&e))?;
            controller.feedback_into(&q_d, &qd_d, &zero, &zero, &mut up, &mut ud);
            for i in 0..n {
                gm[i] = tau[i] + up[i] + ud[i];
            }
        }
        let g_at = |m: usize| {
            let m = m % distinct;
            &g[m * n..(m + 1) * n]
        };

        let mut x = self.desired[..2 * n].to_vec();
        let mut next = vec![0.0; 2 * n];
        let (mut sum_pos, mut sum_vel) = (vec![0.0; n], vec![0.0; n]);
        let (mut max_pos, mut max_vel) = (vec![0.0f64; n], vec![0.0f64; n]);
        for s in 0..=self.steps {
            let x_d = &self.desired[s * 2 * n..(s + 1) * 2 * n];
            for i in 0..n {
                let ep = (x_d[i] - x[i]).abs();
                let ev = (x_d[n + i] - x[n + i]).abs();
                // Also false for NaN: a non-finite state is a run-away.
                if ep.is_nan() || ep > simulation::RUNAWAY_ERROR || !ev.is_finite() {
                    return Err(Failure::RanAway);
                }
                sum_pos[i] += ep;
                sum_vel[i] += ev;
                max_pos[i] = max_pos[i].max(ep);
                max_vel[i] = max_vel[i].max(ev);
            }
            if s == self.steps {
                break;
            }
            exact.advance(&x, g_at(2 * s), g_at(2 * s + 1), g_at(2 * s + 2), &mut next);
            std::mem::swap(&mut x, &mut next);
        }
        let count = (self.steps + 1) as f64;
        Ok(LoopErrors {
            mean_pos_err: sum_pos.iter().map(|v| v / count).collect(),
            max_pos_err: max_pos,
            mean_vel_err: sum_vel.iter().map(|v| v / count).collect(),
            max_vel_err: max_vel,
        })
    }
}
