//! The control step whose cost the benchmarks measure: a periodic feedforward table
//! (desired angles, rates and torques over one swimming period, linearly interpolated)
//! plus PD feedback with full N × N gains,
//!
//! ```text
//! u = τ_ff(t) + K_p (q_d(t) − q) + K_d (q̇_d(t) − q̇),
//! ```
//!
//! and one classical fourth-order Runge–Kutta step of the closed-loop plant
//! q̈ = f(q, q̇, u(t, q, q̇)) with any forward-dynamics function f.
//!
//! The hot functions take finite inputs (a time in seconds, states in rad and rad/s) and
//! neither allocate nor branch on data; like the generated dynamics they do not re-check
//! finiteness on every call.

use thiserror::Error;

/// Why a feedforward table or gain set was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControllerError {
    /// The period is not finite and positive.
    #[error("period {0} s must be finite and positive")]
    Period(f64),
    /// The table has fewer than two samples.
    #[error("a periodic table needs at least 2 samples, got {0}")]
    Samples(usize),
    /// A table entry or gain is not finite.
    #[error("{0} contains a non-finite value")]
    NonFinite(&'static str),
}

/// The desired motion and feedforward torque at one instant: angles q_d (rad), rates q̇_d
/// (rad/s) and torques τ_ff (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint<const N: usize> {
    /// Desired joint angles, rad.
    pub q: [f64; N],
    /// Desired joint rates, rad/s.
    pub qd: [f64; N],
    /// Feedforward joint torques, N·m.
    pub tau: [f64; N],
}

/// Setpoints sampled uniformly over one period T (s), sample k at t = kT/K, read back by
/// periodic linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct FeedforwardTable<const N: usize> {
    samples: Vec<Setpoint<N>>,
    /// Samples per second, K/T (1/s).
    rate: f64,
}

impl<const N: usize> FeedforwardTable<N> {
    /// A table of `count` samples over `period` seconds, sample k being `setpoint(kT/K)`.
    ///
    /// # Errors
    ///
    /// [`ControllerError::Period`], [`ControllerError::Samples`] or
    /// [`ControllerError::NonFinite`] if a setpoint is not finite.
    pub fn sample(
        period: f64,
        count: usize,
        setpoint: impl Fn(f64) -> Setpoint<N>,
    ) -> Result<Self, ControllerError> {
        if !period.is_finite() || period <= 0.0 {
            return Err(ControllerError::Period(period));
        }
        if count < 2 {
            return Err(ControllerError::Samples(count));
        }
        let samples: Vec<Setpoint<N>> = (0..count)
            .map(|k| setpoint(period * k as f64 / count as f64))
            .collect();
        let finite = samples
            .iter()
            .flat_map(|s| s.q.iter().chain(&s.qd).chain(&s.tau))
            .all(|x| x.is_finite());
        if !finite {
            return Err(ControllerError::NonFinite("the feedforward table"));
        }
        Ok(FeedforwardTable {
            rate: count as f64 / period,
            samples,
        })
    }

    /// The setpoint at time `t` (s, any finite value; the table repeats with its period).
    #[inline]
    pub fn at(&self, t: f64) -> Setpoint<N> {
        let x = t * self.rate;
        let k = x.floor();
        let w = x - k;
        let len = self.samples.len();
        // rem_euclid keeps negative times in range; the float-to-int cast saturates.
        let i = (k as i64).rem_euclid(len as i64) as usize;
        let j = if i + 1 == len { 0 } else { i + 1 };
        let (a, b) = (&self.samples[i], &self.samples[j]);
        let lerp = |u: &[f64; N], v: &[f64; N]| -> [f64; N] {
            core::array::from_fn(|n| u[n] + w * (v[n] - u[n]))
        };
        Setpoint {
            q: lerp(&a.q, &b.q),
            qd: lerp(&a.qd, &b.qd),
            tau: lerp(&a.tau, &b.tau),
        }
    }
}

/// Feedforward plus PD feedback: gains K_p (N·m/rad) and K_d (N·m·s/rad), row-major N × N.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller<const N: usize> {
    table: FeedforwardTable<N>,
    kp: [[f64; N]; N],
    kd: [[f64; N]; N],
}

impl<const N: usize> Controller<N> {
    /// The controller of `table` with position gain `kp` and rate gain `kd`.
    ///
    /// # Errors
    ///
    /// [`ControllerError::NonFinite`] if a gain is not finite.
    pub fn new(
        table: FeedforwardTable<N>,
        kp: [[f64; N]; N],
        kd: [[f64; N]; N],
    ) -> Result<Self, ControllerError> {
        if !kp.iter().chain(&kd).flatten().all(|x| x.is_finite()) {
            return Err(ControllerError::NonFinite("a gain matrix"));
        }
        Ok(Controller { table, kp, kd })
    }

    /// The feedforward table.
    pub fn table(&self) -> &FeedforwardTable<N> {
        &self.table
    }

    /// The joint torques u (N·m) at time `t` (s) for measured angles `q` (rad) and rates
    /// `qd` (rad/s).
    #[inline]
    pub fn torque(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> [f64; N] {
        let r = self.table.at(t);
        let ep: [f64; N] = core::array::from_fn(|j| r.q[j] - q[j]);
        let ed: [f64; N] = core::array::from_fn(|j| r.qd[j] - qd[j]);
        core::array::from_fn(|i| {
            let mut u = r.tau[i];
            for j in 0..N {
                u += self.kp[i][j] * ep[j] + self.kd[i][j] * ed[j];
            }
            u
        })
    }
}

/// A plant of the closed loop: q̈ = f(q, q̇, τ) for the 4-link VCUUV, as a trait object.
pub type Plant4<'a> = dyn Fn(&[f64; 4], &[f64; 4], &[f64; 4]) -> [f64; 4] + 'a;

/// One classical RK4 step of length `h` (s) from time `t` (s) and state (q, q̇) of the
/// plant q̈ = `plant`(q, q̇, u) under `controller`, returning the new (q, q̇).
#[inline]
pub fn rk4_step<const N: usize>(
    controller: &Controller<N>,
    plant: impl Fn(&[f64; N], &[f64; N], &[f64; N]) -> [f64; N],
    t: f64,
    h: f64,
    q: &[f64; N],
    qd: &[f64; N],
) -> ([f64; N], [f64; N]) {
    let accel = |t: f64, q: &[f64; N], qd: &[f64; N]| plant(q, qd, &controller.torque(t, q, qd));
    let step = |x: &[f64; N], dx: &[f64; N], s: f64| -> [f64; N] {
        core::array::from_fn(|j| x[j] + s * dx[j])
    };
    let a1 = accel(t, q, qd);
    let (q2, qd2) = (step(q, qd, 0.5 * h), step(qd, &a1, 0.5 * h));
    let a2 = accel(t + 0.5 * h, &q2, &qd2);
    let (q3, qd3) = (step(q, &qd2, 0.5 * h), step(qd, &a2, 0.5 * h));
    let a3 = accel(t + 0.5 * h, &q3, &qd3);
    let (q4, qd4) = (step(q, &qd3, h), step(qd, &a3, h));
    let a4 = accel(t + h, &q4, &qd4);
    let q_next =
        core::array::from_fn(|j| q[j] + h / 6.0 * (qd[j] + 2.0 * qd2[j] + 2.0 * qd3[j] + qd4[j]));
    let qd_next =
        core::array::from_fn(|j| qd[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]));
    (q_next, qd_next)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp_table() -> FeedforwardTable<1> {
        // q_d(t) = t over one 2 s period: samples 0, 0.5, 1.0, 1.5.
        FeedforwardTable::sample(2.0, 4, |t| Setpoint {
            q: [t],
            qd: [1.0],
            tau: [10.0 * t],
        })
        .unwrap()
    }

    #[test]
    fn table_interpolates_linearly_and_wraps() {
        let table = ramp_table();
        // Linear interpolation of exact binary fractions is exact.
        assert_eq!(table.at(0.25).q, [0.25]);
        assert_eq!(table.at(1.25).tau, [12.5]);
        // Between the last sample (1.5) and the first (0, one period later).
        assert_eq!(table.at(1.75).q, [0.75]);
        // Periodic in both directions.
        assert_eq!(table.at(2.25), table.at(0.25));
        assert_eq!(table.at(-1.75), table.at(0.25));
    }

    #[test]
    fn bad_tables_and_gains_are_rejected() {
        let sp = |_| Setpoint {
            q: [0.0],
            qd: [0.0],
            tau: [0.0],
        };
        assert_eq!(
            FeedforwardTable::<1>::sample(0.0, 4, sp),
            Err(ControllerError::Period(0.0))
        );
        assert_eq!(
            FeedforwardTable::<1>::sample(1.0, 1, sp),
            Err(ControllerError::Samples(1))
        );
        let nan = |_| Setpoint {
            q: [f64::NAN],
            qd: [0.0],
            tau: [0.0],
        };
        assert!(FeedforwardTable::<1>::sample(1.0, 4, nan).is_err());
        assert!(Controller::new(ramp_table(), [[f64::INFINITY]], [[0.0]]).is_err());
    }

    #[test]
    fn pd_law_is_feedforward_plus_gain_times_error() {
        let c = Controller::new(ramp_table(), [[3.0]], [[0.5]]).unwrap();
        // At t = 0.5: q_d = 0.5, q̇_d = 1, τ_ff = 5; u = 5 + 3(0.5 − 0.25) + 0.5(1 − 3).
        assert_eq!(c.torque(0.5, &[0.25], &[3.0]), [5.0 + 0.75 - 1.0]);
    }

    #[test]
    fn rk4_integrates_a_damped_oscillator_to_fourth_order() {
        // Plant q̈ = u with zero feedforward and PD gains k_p = 4, k_d = 0.4 tracking q_d = 0:
        // q̈ + 0.4 q̇ + 4 q = 0, solved exactly from q(0) = 1, q̇(0) = 0:
        // q(t) = e^(−0.2t)(cos ω t + 0.2/ω sin ω t) with ω = √(4 − 0.04).
        let zero = FeedforwardTable::sample(1.0, 2, |_| Setpoint {
            q: [0.0],
            qd: [0.0],
            tau: [0.0],
        })
        .unwrap();
        let c = Controller::new(zero, [[4.0]], [[0.4]]).unwrap();
        let w = (4.0_f64 - 0.04).sqrt();
        let exact = |t: f64| (-0.2 * t).exp() * ((w * t).cos() + 0.2 / w * (w * t).sin());
        let run = |h: f64| {
            let (mut q, mut qd) = ([1.0], [0.0]);
            let steps = (2.0 / h).round() as usize;
            for k in 0..steps {
                (q, qd) = rk4_step(&c, |_, _, u| *u, k as f64 * h, h, &q, &qd);
            }
            (q[0] - exact(2.0)).abs()
        };
        let (coarse, fine) = (run(0.02), run(0.01));
        // Global error O(h⁴): halving h divides it by about 16 (14–18 allows for the
        // higher-order terms at these step sizes).
        let ratio = coarse / fine;
        assert!((14.0..18.0).contains(&ratio), "error ratio {ratio}");
        assert!(fine < 1e-8);
    }
}
