//! Forward dynamics and classical fourth-order Runge–Kutta simulation of the torque-driven
//! chain in vacuo, for energy checks.
//!
//! Forward dynamics solves H(q) q̈ = τ − c(q, q̇) with H from the composite-rigid-body
//! algorithm ([`crate::reference::crba`]), c from Newton–Euler
//! ([`crate::reference::rnea`]) and a Cholesky factorisation (H is symmetric positive
//! definite).
//!
//! The simulator integrates the augmented state (q, q̇, W), where W is the work done on the
//! chain by the actuators, Ẇ = q̇ · τ. Integrating W with the same RK4 stages as the motion
//! makes the energy balance T(t) − T(0) = W(t) a like-for-like check: both sides carry only
//! the O(h⁴) global error of the method. With τ = 0 the balance is energy conservation.

use nalgebra::{DVector, linalg::Cholesky};

use crate::error::{Result, VerifyError};
use crate::reference::chain::{Chain, finite};
use crate::reference::crba::mass_matrix;
use crate::reference::rnea::bias_torque;

/// Joint accelerations q̈ = H(q)⁻¹ (τ − c(q, q̇)), rad/s², produced by joint torques τ (N·m)
/// at joint angles q (rad) and rates q̇ (rad/s), in vacuo.
pub fn forward_dynamics(
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    tau: &DVector<f64>,
) -> Result<DVector<f64>> {
    chain.check_vector("tau", tau)?;
    let h = mass_matrix(chain, q)?;
    let c = bias_torque(chain, q, qd)?;
    let cholesky = Cholesky::new(h).ok_or(VerifyError::NotPositiveDefinite)?;
    finite("forward-dynamics acceleration", cholesky.solve(&(tau - c)))
}

/// One sample of a simulated trajectory, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time since the start of the simulation, s.
    pub time: f64,
    /// Joint angles q, rad.
    pub q: DVector<f64>,
    /// Joint rates q̇, rad/s.
    pub qd: DVector<f64>,
    /// Work done on the chain by the joint torques since the start, ∫ q̇ · τ dt, J.
    pub work: f64,
}

/// Time derivative of the augmented state (q, q̇, W).
struct Rate {
    dq: DVector<f64>,
    dqd: DVector<f64>,
    dwork: f64,
}

/// Simulates the chain with classical RK4 from joint angles `q0` (rad) and rates `qd0`
/// (rad/s) for `steps` steps of `step` seconds, driven by joint torques
/// `torque(t, q, q̇)` (N·m; t in s). Returns `steps + 1` samples, the first being the
/// initial state with zero work.
///
/// Errors: invalid initial state, a non-positive or non-finite step, more steps than memory
/// can hold, a torque of the wrong length or non-finite, and numerical failures (overflow,
/// loss of definiteness).
pub fn simulate<F>(
    chain: &Chain,
    q0: &DVector<f64>,
    qd0: &DVector<f64>,
    step: f64,
    steps: usize,
    mut torque: F,
) -> Result<Vec<Sample>>
where
    F: FnMut(f64, &DVector<f64>, &DVector<f64>) -> DVector<f64>,
{
    chain.check_vector("q0", q0)?;
    chain.check_vector("qd0", qd0)?;
    if !(step.is_finite() && step > 0.0) {
        return Err(VerifyError::InvalidIntegration {
            reason: format!("step must be finite and > 0 s, got {step}"),
        });
    }

    let mut rate = |t: f64, q: &DVector<f64>, qd: &DVector<f64>| -> Result<Rate> {
        let tau = torque(t, q, qd);
        chain.check_vector("torque", &tau)?;
        let qdd = forward_dynamics(chain, q, qd, &tau)?;
        Ok(Rate {
            dq: qd.clone(),
            dqd: qdd,
            dwork: qd.dot(&tau),
        })
    };

    let mut samples = Vec::new();
    samples
        .try_reserve(steps.saturating_add(1))
        .map_err(|_| VerifyError::InvalidIntegration {
            reason: format!("cannot store {steps} steps of samples"),
        })?;
    let mut state = Sample {
        time: 0.0,
        q: q0.clone(),
        qd: qd0.clone(),
        work: 0.0,
    };
    samples.push(state.clone());
    let half = 0.5 * step;
    for k in 0..steps {
        let t = k as f64 * step;
        let k1 = rate(t, &state.q, &state.qd)?;
        let k2 = rate(
            t + half,
            &(&state.q + half * &k1.dq),
            &(&state.qd + half * &k1.dqd),
        )?;
        let k3 = rate(
            t + half,
            &(&state.q + half * &k2.dq),
            &(&state.qd + half * &k2.dqd),
        )?;
        let k4 = rate(
            t + step,
            &(&state.q + step * &k3.dq),
            &(&state.qd + step * &k3.dqd),
        )?;
        let sixth = step / 6.0;
        state.q += sixth * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
        state.qd += sixth * (k1.dqd + 2.0 * k2.dqd + 2.0 * k3.dqd + k4.dqd);
        state.work += sixth * (k1.dwork + 2.0 * k2.dwork + 2.0 * k3.dwork + k4.dwork);
        state.time = (k + 1) as f64 * step;
        if !(state.work.is_finite()
            && state.q.iter().all(|x| x.is_finite())
            && state.qd.iter().all(|x| x.is_finite()))
        {
            return Err(VerifyError::Overflow {
                what: "simulated state",
            });
        }
        samples.push(state.clone());
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::chain::LinkParams;

    fn pendulum() -> (Chain, f64) {
        let link = LinkParams {
            mass: 2.0,
            inertia: 0.1,
            length: 1.0,
            centroid: 0.5,
        };
        let inertia_about_pin = link.inertia + link.mass * link.centroid * link.centroid;
        (Chain::new(vec![link]).unwrap(), inertia_about_pin)
    }

    /// A single link under a constant torque τ0 from rest is a uniformly accelerated rotor:
    /// q(t) = ½ (τ0 / I) t², q̇ = (τ0 / I) t, W = τ0 q. RK4 integrates this quadratic
    /// exactly, so only rounding remains.
    #[test]
    fn constant_torque_rotor() {
        let (chain, inertia) = pendulum();
        let tau0 = 3.0;
        let samples = simulate(
            &chain,
            &DVector::zeros(1),
            &DVector::zeros(1),
            0.01,
            100,
            |_, _, _| DVector::from_vec(vec![tau0]),
        )
        .unwrap();
        let last = samples.last().unwrap();
        let t = last.time;
        let acc = tau0 / inertia;
        // Tolerance: 100 steps of rounding on order-10 values.
        assert!((t - 1.0).abs() < 1e-12);
        assert!(
            (last.q[0] - 0.5 * acc * t * t).abs() < 1e-11,
            "{}",
            last.q[0]
        );
        assert!((last.qd[0] - acc * t).abs() < 1e-11, "{}", last.qd[0]);
        assert!(
            (last.work - tau0 * last.q[0]).abs() < 1e-11,
            "{}",
            last.work
        );
    }

    #[test]
    fn rejects_bad_settings() {
        let (chain, _) = pendulum();
        let z = DVector::zeros(1);
        for step in [0.0, -1.0, f64::NAN] {
            assert!(matches!(
                simulate(&chain, &z, &z, step, 1, |_, _, _| DVector::zeros(1)),
                Err(VerifyError::InvalidIntegration { .. })
            ));
        }
        assert!(matches!(
            simulate(&chain, &z, &z, 0.1, 1, |_, _, _| DVector::zeros(2)),
            Err(VerifyError::Dimension { what: "torque", .. })
        ));
        assert!(matches!(
            simulate(&chain, &z, &z, 0.1, 1, |_, _, _| DVector::from_vec(vec![
                f64::NAN
            ])),
            Err(VerifyError::NonFinite { what: "torque" })
        ));
        assert!(matches!(
            simulate(&chain, &z, &z, 0.1, usize::MAX, |_, _, _| DVector::zeros(1)),
            Err(VerifyError::InvalidIntegration { .. })
        ));
    }
}
