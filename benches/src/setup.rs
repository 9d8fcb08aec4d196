//! The VCUUV benchmark scenario: the three models of the same vehicle (generated, numeric
//! baseline, symbolic evaluator), the tracking controller and the state ring.
//!
//! The controller tracks a travelling-wave tail motion q_d,j(t) = A_j sin(2πft − jφ) at the
//! gait frequency f of the geometry (amplitudes 0.05, 0.10, 0.20, 0.35 rad, φ = 0.6 rad
//! per joint: a representative carangiform motion, not the thesis's fitted gait, which does
//! not change what a step costs). The feedforward torque is the generated hydrodynamic
//! inverse dynamics of that motion, sampled 64 times per period. The PD gains are the
//! position and rate blocks of the LQR of the linear model F (`control::lqr::Lqr`, Bryson
//! weights: 0.1 rad, 0.1 rad/s, 10 N·m per joint).

use std::f64::consts::TAU;

use control::lqr::{JointErrorBounds, Lqr, bryson_weight};
use nalgebra::DMatrix;
use thiserror::Error;

use crate::baseline::{Baseline, BaselineError};
use crate::controller::{Controller, ControllerError, FeedforwardTable, Setpoint};
use crate::fixtures::{self, StateRing};
use crate::symbolic_model::{SymbolicModel, SymbolicModelError};

/// Why the scenario could not be built.
#[derive(Debug, Error)]
pub enum SetupError {
    /// The baseline rejected the VCUUV.
    #[error(transparent)]
    Baseline(#[from] BaselineError),
    /// The symbolic model could not be built.
    #[error(transparent)]
    Symbolic(#[from] SymbolicModelError),
    /// The controller could not be built.
    #[error(transparent)]
    Controller(#[from] ControllerError),
    /// The LQR design failed.
    #[error("LQR design: {0}")]
    Lqr(String),
}

/// Joint amplitudes of the tracked tail motion, rad.
pub const AMPLITUDES: [f64; 4] = [0.05, 0.10, 0.20, 0.35];
/// Phase lag per joint of the tracked tail motion, rad.
pub const PHASE_LAG: f64 = 0.6;
/// Samples of the feedforward table per period.
pub const TABLE_SAMPLES: usize = 64;
/// Largest acceptable joint torque in the LQR input weight, N·m: small enough that the
/// closed loop's fastest pole on the VCUUV (about 840 rad/s with its calibrated added mass)
/// keeps the 1 kHz RK4 step inside RK4's stability region (h|λ| ≈ 0.84 < 2.79).
pub const TORQUE_BOUND: f64 = 1.0;
/// RK4 step of the closed-loop simulation, s (a 1 kHz control rate).
pub const STEP: f64 = 1e-3;
/// Seed of the 64-state benchmark ring (the per-call and the batched benchmarks share it).
pub const RING_SEED: u64 = 0x5EED;

/// The VCUUV scenario.
#[derive(Debug, Clone)]
pub struct Vcuuv {
    /// The vehicle (SI).
    pub vehicle: geometry::Vehicle,
    /// The CRBA/RNEA baseline with the generated module's EBT matrices Λ, Ω, E.
    pub baseline: Baseline<4>,
    /// The symbolic evaluator.
    pub symbolic: SymbolicModel,
    /// Feedforward-plus-PD tracking controller.
    pub controller: Controller<4>,
    /// Benchmark inputs.
    pub ring: StateRing<4>,
}

/// Desired angles, rates and accelerations of the tracked motion at time `t` (s) for tail
/// beat frequency `f` (Hz): rad, rad/s, rad/s².
pub fn desired_motion(t: f64, f: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let w = TAU * f;
    let phase = |j: usize| w * t - j as f64 * PHASE_LAG;
    (
        core::array::from_fn(|j| AMPLITUDES[j] * phase(j).sin()),
        core::array::from_fn(|j| AMPLITUDES[j] * w * phase(j).cos()),
        core::array::from_fn(|j| -AMPLITUDES[j] * w * w * phase(j).sin()),
    )
}

impl Vcuuv {
    /// Builds the scenario (derives the symbolic model and designs the LQR: about a second
    /// in a debug build).
    ///
    /// # Errors
    ///
    /// [`SetupError`] if any part rejects the VCUUV data.
    pub fn new() -> Result<Self, SetupError> {
        let vehicle = fixtures::vcuuv();
        let (lambda, omega, stiffness) = generated::vcuuv::hydro();
        let baseline =
            Baseline::<4>::new(&vehicle.links)?.with_hydrodynamics(&lambda, &omega, &stiffness)?;
        let symbolic =
            SymbolicModel::new(&vehicle.links, &vehicle.link_moments(), vehicle.gait.speed)?;
        let f = vehicle.gait.frequency;
        let table = FeedforwardTable::sample(1.0 / f, TABLE_SAMPLES, |t| {
            let (q, qd, qdd) = desired_motion(t, f);
            Setpoint {
                q,
                qd,
                tau: generated::vcuuv::inverse_dynamics_hydro(&q, &qd, &qdd),
            }
        })?;
        let (kp, kd) = lqr_gains()?;
        let controller = Controller::new(table, kp, kd)?;
        Ok(Vcuuv {
            vehicle,
            baseline,
            symbolic,
            controller,
            ring: StateRing::new(64, RING_SEED),
        })
    }
}

/// A 4 × 4 gain matrix, row-major.
type Gains = [[f64; 4]; 4];

/// K_p (N·m/rad) and K_d (N·m·s/rad) from the LQR of the generated linear model.
fn lqr_gains() -> Result<(Gains, Gains), SetupError> {
    let (a, b) = generated::vcuuv::state_space();
    let a = DMatrix::from_fn(8, 8, |i, j| a[i][j]);
    let b = DMatrix::from_fn(8, 4, |i, j| b[i][j]);
    let lqr_err = |e: control::lqr::LqrError| SetupError::Lqr(e.to_string());
    let q = JointErrorBounds {
        position: 0.1,
        velocity: 0.1,
        integral: 0.1,
    }
    .state_weight(4)
    .map_err(lqr_err)?;
    let r = bryson_weight(&[TORQUE_BOUND; 4]).map_err(lqr_err)?;
    let lqr = Lqr::design(&a, &b, &q, &r).map_err(lqr_err)?;
    let (kp, kd) = (lqr.position_gain(), lqr.velocity_gain());
    Ok((
        core::array::from_fn(|i| core::array::from_fn(|j| kp[(i, j)])),
        core::array::from_fn(|i| core::array::from_fn(|j| kd[(i, j)])),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::rk4_step;
    use nalgebra::SVector;

    #[test]
    fn desired_rates_and_accelerations_are_derivatives_of_the_angles() {
        // Central differences with h = 1e-5 s: truncation O(h²·|q'''|) ≈ 1e-10·(2πf)³A,
        // round-off O(ε|q|/h) ≈ 1e-11; 1e-6 relative to the peak rate is well above both.
        let (f, h, t) = (1.0, 1e-5, 0.3);
        let (qm, qdm, _) = desired_motion(t - h, f);
        let (qp, qdp, _) = desired_motion(t + h, f);
        let (_, qd, qdd) = desired_motion(t, f);
        for j in 0..4 {
            let peak = AMPLITUDES[j] * TAU * f;
            assert!(((qp[j] - qm[j]) / (2.0 * h) - qd[j]).abs() < 1e-6 * peak);
            assert!(((qdp[j] - qdm[j]) / (2.0 * h) - qdd[j]).abs() < 1e-6 * peak * TAU * f);
        }
    }

    #[test]
    fn closed_loop_tracks_and_all_three_plants_agree() {
        let s = Vcuuv::new().unwrap();
        let c = &s.controller;
        let generated = |q: &[f64; 4], qd: &[f64; 4], u: &[f64; 4]| {
            generated::vcuuv::forward_dynamics_hydro(q, qd, u)
        };
        let baseline = |q: &[f64; 4], qd: &[f64; 4], u: &[f64; 4]| -> [f64; 4] {
            let (q, qd, u) = (SVector::from(*q), SVector::from(*qd), SVector::from(*u));
            s.baseline
                .forward_dynamics_hydro(&q, &qd, &u)
                .unwrap()
                .into()
        };
        let symbolic = |q: &[f64; 4], qd: &[f64; 4], u: &[f64; 4]| -> [f64; 4] {
            let v = s.symbolic.forward_dynamics_hydro(q, qd, u).unwrap();
            core::array::from_fn(|j| v[j])
        };
        // Start on the reference and run 200 steps (0.2 s) with each plant.
        let f = s.vehicle.gait.frequency;
        let (q0, qd0, _) = desired_motion(0.0, f);
        let run = |plant: &crate::controller::Plant4| {
            let (mut q, mut qd) = (q0, qd0);
            for k in 0..200 {
                (q, qd) = rk4_step(c, plant, k as f64 * STEP, STEP, &q, &qd);
            }
            q
        };
        let (qg, qb, qs) = (run(&generated), run(&baseline), run(&symbolic));
        let (qref, _, _) = desired_motion(200.0 * STEP, f);
        for j in 0..4 {
            // The feedforward is exact up to the table's interpolation error
            // (A(2πf/64)²/8 ≈ 1e-3 of the amplitude for f ≈ 1 Hz), so with the LQR
            // feedback the tracking error stays within a few per cent of the amplitude.
            assert!(
                (qg[j] - qref[j]).abs() < 0.05 * AMPLITUDES[j],
                "joint {j}: {qg:?} vs {qref:?}"
            );
            // The three plants are the same model; over 200 steps their round-off
            // differences (≈1e-14 per step) stay far below 1e-9 rad.
            assert!((qg[j] - qb[j]).abs() < 1e-9 && (qg[j] - qs[j]).abs() < 1e-9);
        }
    }
}
