//! Computed-torque feedforward (docs/model.md §8, thesis eq 3.17 and §4.1).
//!
//! From the known desired state, `B u_ff = ẋ_d − A x_d`, i.e.
//!
//! ```text
//! τ_ff(t) = M q̈_d(t) + Ω q̇_d(t) + E q_d(t)      (N·m)
//! ```
//!
//! with `M`, `Ω`, `E` the *controller's* model (which may differ from the plant's).
//!
//! Two ways to produce it:
//!
//! - [`Feedforward::Direct`]: evaluate the desired trajectory's Fourier series and the product
//!   above at every call.
//! - [`FeedforwardTable`] ([`Feedforward::Table`]): the thesis's §4.1 look-up table, one period
//!   of `q_d`, `q̇_d` and `τ_ff` precomputed at `K` equally spaced instants together with their
//!   exact time derivatives (`q̇_d`, `q̈_d` and `dτ_ff/dt = M q⃛_d + Ω q̈_d + E q̇_d`, the jerk
//!   `q⃛_d` from the series), and read back by periodic cubic Hermite interpolation. The
//!   interpolation error of cubic Hermite on a step `h = T/K` is at most
//!   `h⁴/384 · max|f⁗|` (e.g. de Boor, *A Practical Guide to Splines*, ch. II);
//!   [`FeedforwardTable::error_bound`] evaluates that bound from the series coefficients.
//!   With the default [`DEFAULT_TABLE_SAMPLES`] = 256 per period the VCUUV's bound is
//!   5.0e-10 rad in position (3.1e-10 rad, 2.4e-9 rad/s and 2.6e-6 N·m, ≈ 3e-9 rad through `K_p`, as printed) — six or more orders
//!   of magnitude under the 1 % tracking specification (0.003 rad, 0.019 rad/s).

use swim::gait::{GaitError, JointTrajectory};

use crate::plant::LinearModel;

/// Default number of look-up-table samples per period (3.9 ms apart at 1 Hz).
pub const DEFAULT_TABLE_SAMPLES: usize = 256;

/// Fewest table samples accepted: below 8 per period the table cannot follow the fundamental.
pub const MIN_TABLE_SAMPLES: usize = 8;

/// Why a feedforward could not be built or evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FeedforwardError {
    /// The trajectory was rejected (e.g. a non-finite time).
    #[error("desired trajectory: {0}")]
    Gait(#[from] GaitError),
    /// Trajectory and model have different joint counts.
    #[error("the trajectory has {trajectory} joints but the model {model}")]
    JointMismatch {
        /// Joints of the trajectory.
        trajectory: usize,
        /// Joints of the model.
        model: usize,
    },
    /// Too few table samples.
    #[error("a feedforward table needs at least {MIN_TABLE_SAMPLES} samples per period, got {0}")]
    TooFewSamples(usize),
}

/// Desired joint jerk `q⃛_d` (rad/s³) at time `t` (s) from the trajectory's Fourier series,
/// written into `jerk` (length N). The series is
/// `q(t) = A_0 + Σ_h A_h cos(hωt) + B_h sin(hωt)`, so
/// `q⃛(t) = −Σ_h (hω)³ (B_h cos(hωt) − A_h sin(hωt))`.
///
/// # Errors
///
/// [`FeedforwardError::Gait`] for a non-finite `t`.
pub fn desired_jerk_into(
    trajectory: &JointTrajectory,
    t: f64,
    jerk: &mut [f64],
) -> Result<(), FeedforwardError> {
    if !t.is_finite() {
        return Err(GaitError::InvalidTime(t).into());
    }
    let f = trajectory.spine().frequency();
    let omega = trajectory.spine().angular_frequency();
    // The same phase reduction as the series evaluation (2π·frac(f·t)).
    let phase = std::f64::consts::TAU * (f * t).rem_euclid(1.0);
    for (i, j) in jerk.iter_mut().enumerate() {
        let c = trajectory.coefficients(i)?;
        let mut s = 0.0;
        for h in 1..=trajectory.harmonics() {
            let (sn, cs) = (h as f64 * phase).sin_cos();
            let rate = h as f64 * omega;
            s -= rate.powi(3) * (c[2 * h] * cs - c[2 * h - 1] * sn);
        }
        *j = s;
    }
    Ok(())
}

/// Bounds on `max_t |d^k q_i/dt^k|` over all joints, from the series:
/// `Σ_h (hω)^k |c_(i,h)|` (rad/s^k), maximised over `i`; also returned per joint.
fn derivative_bound(trajectory: &JointTrajectory, order: i32) -> Vec<f64> {
    let omega = trajectory.spine().angular_frequency();
    (0..trajectory.joints())
        .map(|i| {
            let c = trajectory.coefficients(i).unwrap_or(&[]);
            (1..=trajectory.harmonics())
                .map(|h| (h as f64 * omega).powi(order) * c[2 * h - 1].hypot(c[2 * h]))
                .sum()
        })
        .collect()
}

/// A priori bounds on the look-up table's interpolation error (cubic Hermite, step `h`):
/// `h⁴/384 · max|f⁗|` for each tabulated signal, maximised over joints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InterpolationBound {
    /// Bound on `|q_d,table − q_d|`, rad.
    pub position: f64,
    /// Bound on `|q̇_d,table − q̇_d|`, rad/s.
    pub velocity: f64,
    /// Bound on `|τ_ff,table − τ_ff|`, N·m.
    pub torque: f64,
}

/// One period of `q_d`, `q̇_d`, `τ_ff` and their derivatives, interpolated by periodic cubic
/// Hermite (thesis §4.1: "placed into a look-up table that allows periodic and indefinite
/// access to the trajectory data").
#[derive(Debug, Clone, PartialEq)]
pub struct FeedforwardTable {
    joints: usize,
    period: f64,
    samples: usize,
    /// Per sample, `3N` values `[q_d; q̇_d; τ_ff]`.
    values: Vec<f64>,
    /// Per sample, `3N` time derivatives `[q̇_d; q̈_d; dτ_ff/dt]`.
    slopes: Vec<f64>,
    bound: InterpolationBound,
}

impl FeedforwardTable {
    /// Tabulates `samples` instants `kT/samples` of one period of `trajectory` with the
    /// feedforward of `model`.
    ///
    /// # Errors
    ///
    /// [`FeedforwardError::JointMismatch`], [`FeedforwardError::TooFewSamples`].
    pub fn build(
        trajectory: &JointTrajectory,
        model: &LinearModel,
        samples: usize,
    ) -> Result<Self, FeedforwardError> {
        let n = check_joints(trajectory, model)?;
        if samples < MIN_TABLE_SAMPLES {
            return Err(FeedforwardError::TooFewSamples(samples));
        }
        let period = trajectory.period();
        let mut values = vec![0.0; samples * 3 * n];
        let mut slopes = vec![0.0; samples * 3 * n];
        let (mut q, mut qd, mut qdd, mut jerk) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in 0..samples {
            let t = k as f64 * period / samples as f64;
            trajectory.eval_into(t, &mut q, &mut qd, &mut qdd)?;
            desired_jerk_into(trajectory, t, &mut jerk)?;
            let v = &mut values[k * 3 * n..(k + 1) * 3 * n];
            v[..n].copy_from_slice(&q);
            v[n..2 * n].copy_from_slice(&qd);
            model.torque_into(&q, &qd, &qdd, &mut v[2 * n..]);
            let s = &mut slopes[k * 3 * n..(k + 1) * 3 * n];
            s[..n].copy_from_slice(&qd);
            s[n..2 * n].copy_from_slice(&qdd);
            // d/dt (M q̈ + Ω q̇ + E q) = M q⃛ + Ω q̈ + E q̇ (the model is time-invariant).
            model.torque_into(&qd, &qdd, &jerk, &mut s[2 * n..]);
        }
        let h = period / samples as f64;
        let factor = h.powi(4) / 384.0;
        let d4 = derivative_bound(trajectory, 4);
        let d5 = derivative_bound(trajectory, 5);
        let d6 = derivative_bound(trajectory, 6);
        let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        let torque = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        model.mass()[(i, j)].abs() * d6[j]
                            + model.damping()[(i, j)].abs() * d5[j]
                            + model.stiffness()[(i, j)].abs() * d4[j]
                    })
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        Ok(Self {
            joints: n,
            period,
            samples,
            values,
            slopes,
            bound: InterpolationBound {
                position: factor * max(&d4),
                velocity: factor * max(&d5),
                torque: factor * torque,
            },
        })
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// Samples per period.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Period of the table, s.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The a priori interpolation error bound (see the module docs).
    pub fn error_bound(&self) -> InterpolationBound {
        self.bound
    }

    /// Interpolated `q_d` (rad), `q̇_d` (rad/s) and `τ_ff` (N·m) at time `t` (s), any `t`
    /// (the table is periodic); each buffer of length N. Does not allocate.
    ///
    /// # Errors
    ///
    /// [`FeedforwardError::Gait`] for a non-finite `t`.
    pub fn eval_into(
        &self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), FeedforwardError> {
        if !t.is_finite() {
            return Err(GaitError::InvalidTime(t).into());
        }
        let n = self.joints;
        let s = (t / self.period).rem_euclid(1.0) * self.samples as f64;
        // rem_euclid can round up to exactly 1.0 for tiny negative t.
        let k = (s.floor() as usize).min(self.samples - 1);
        let x = s - k as f64;
        let k1 = (k + 1) % self.samples;
        let h = self.period / self.samples as f64;
        let (x2, x3) = (x * x, x * x * x);
        let h00 = 2.0 * x3 - 3.0 * x2 + 1.0;
        let h10 = x3 - 2.0 * x2 + x;
        let h01 = -2.0 * x3 + 3.0 * x2;
        let h11 = x3 - x2;
        let (v0, v1) = (
            &self.values[k * 3 * n..(k + 1) * 3 * n],
            &self.values[k1 * 3 * n..(k1 + 1) * 3 * n],
        );
        let (m0, m1) = (
            &self.slopes[k * 3 * n..(k + 1) * 3 * n],
            &self.slopes[k1 * 3 * n..(k1 + 1) * 3 * n],
        );
        let interp = |j: usize| h00 * v0[j] + h * h10 * m0[j] + h01 * v1[j] + h * h11 * m1[j];
        for i in 0..n {
            q[i] = interp(i);
            qd[i] = interp(n + i);
            tau[i] = interp(2 * n + i);
        }
        Ok(())
    }
}

fn check_joints(
    trajectory: &JointTrajectory,
    model: &LinearModel,
) -> Result<usize, FeedforwardError> {
    if trajectory.joints() != model.joints() {
        return Err(FeedforwardError::JointMismatch {
            trajectory: trajectory.joints(),
            model: model.joints(),
        });
    }
    Ok(model.joints())
}

/// The source of the desired state and feedforward torque a computed-torque controller reads.
#[derive(Debug, Clone, PartialEq)]
pub enum Feedforward {
    /// Direct evaluation of the series and of `M q̈_d + Ω q̇_d + E q_d` at every call.
    Direct {
        /// The desired trajectory.
        trajectory: Box<JointTrajectory>,
        /// The controller's model.
        model: LinearModel,
        /// Scratch for `q̈_d` (rad/s²).
        qdd: Vec<f64>,
    },
    /// The periodic look-up table.
    Table(FeedforwardTable),
}

impl Feedforward {
    /// Direct evaluation of `trajectory` with `model`.
    ///
    /// # Errors
    ///
    /// [`FeedforwardError::JointMismatch`].
    pub fn direct(
        trajectory: &JointTrajectory,
        model: &LinearModel,
    ) -> Result<Self, FeedforwardError> {
        let n = check_joints(trajectory, model)?;
        Ok(Self::Direct {
            trajectory: Box::new(trajectory.clone()),
            model: model.clone(),
            qdd: vec![0.0; n],
        })
    }

    /// Desired `q_d` (rad), `q̇_d` (rad/s) and `τ_ff` (N·m) at `t` (s) into the buffers
    /// (length N each); does not allocate.
    ///
    /// # Errors
    ///
    /// [`FeedforwardError::Gait`] for a non-finite `t` or wrong buffer lengths.
    pub fn eval_into(
        &mut self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        tau: &mut [f64],
    ) -> Result<(), FeedforwardError> {
        match self {
            Feedforward::Direct {
                trajectory,
                model,
                qdd,
            } => {
                trajectory.eval_into(t, q, qd, qdd)?;
                model.torque_into(q, qd, qdd, tau);
                Ok(())
            }
            Feedforward::Table(table) => table.eval_into(t, q, qd, tau),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::Vehicle;

    fn setup() -> (JointTrajectory, LinearModel) {
        let v = Vehicle::vcuuv_as_printed();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let model = LinearModel::from_dynamics(&generated::vcuuv_as_printed::Model).unwrap();
        (trajectory, model)
    }

    #[test]
    fn jerk_is_the_derivative_of_the_acceleration() {
        // Central difference of q̈_d with step δ: error (δ²/6)|q⁽⁵⁾| ≈ (1e-8/6)·(2π)⁵·0.3·(few)
        // ≈ 1e-6 rad/s³; rounding ≈ ε·|q̈|/δ ≈ 1e-16·12/1e-4 ≈ 1e-11. Against jerks of
        // order 70 rad/s³, 1e-5 absolute is a sharp test.
        let (trajectory, _) = setup();
        let n = trajectory.joints();
        let delta = 1e-4;
        let (mut q, mut qd, mut a_plus, mut a_minus, mut jerk) = (
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
            vec![0.0; n],
        );
        for k in 0..20 {
            let t = 0.037 + 0.0513 * k as f64;
            trajectory
                .eval_into(t + delta, &mut q, &mut qd, &mut a_plus)
                .unwrap();
            trajectory
                .eval_into(t - delta, &mut q, &mut qd, &mut a_minus)
                .unwrap();
            desired_jerk_into(&trajectory, t, &mut jerk).unwrap();
            for i in 0..n {
                let fd = (a_plus[i] - a_minus[i]) / (2.0 * delta);
                assert!(
                    (fd - jerk[i]).abs() < 1e-5,
                    "joint {i} t {t}: {fd} vs {}",
                    jerk[i]
                );
            }
        }
    }

    #[test]
    fn table_interpolation_error_is_within_its_bound_and_far_below_the_spec() {
        let (trajectory, model) = setup();
        let n = trajectory.joints();
        let table = FeedforwardTable::build(&trajectory, &model, DEFAULT_TABLE_SAMPLES).unwrap();
        let mut direct = Feedforward::direct(&trajectory, &model).unwrap();
        let bound = table.error_bound();
        let (mut qt, mut qdt, mut tt) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut qe, mut qde, mut te) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut eq, mut eqd, mut et) = (0.0f64, 0.0f64, 0.0f64);
        // 7919 instants (a prime, so they fall at every phase within the table's intervals)
        // over two periods, including t < 0 and t beyond one period.
        for k in 0..7919 {
            let t = -0.5 + 2.0 * k as f64 / 7919.0;
            table.eval_into(t, &mut qt, &mut qdt, &mut tt).unwrap();
            direct.eval_into(t, &mut qe, &mut qde, &mut te).unwrap();
            for i in 0..n {
                eq = eq.max((qt[i] - qe[i]).abs());
                eqd = eqd.max((qdt[i] - qde[i]).abs());
                et = et.max((tt[i] - te[i]).abs());
            }
        }
        // The measured errors must respect the a priori Hermite bound h⁴/384·max|f⁗| (plus
        // rounding, ≈ 1e-15 of the values).
        assert!(eq <= bound.position + 1e-14, "{eq} > {}", bound.position);
        assert!(eqd <= bound.velocity + 1e-13, "{eqd} > {}", bound.velocity);
        assert!(et <= bound.torque + 1e-11, "{et} > {}", bound.torque);
        // And the bound itself is negligible against the 1 % specification of docs/model.md §8
        // (0.003 rad, 0.019 rad/s): below 1e-6 of it. A torque error δτ moves the closed loop
        // by about δτ/K_p, K_p ≈ 1e3 N·m/rad, so 1e-5 N·m is ≈ 1e-8 rad.
        assert!(bound.position < 0.003e-6, "{bound:?}");
        assert!(bound.velocity < 0.019e-6, "{bound:?}");
        assert!(bound.torque < 1e-5, "{bound:?}");
        eprintln!(
            "table error: measured {eq:.3e} rad, {eqd:.3e} rad/s, {et:.3e} N·m; bound {bound:?}"
        );
    }

    #[test]
    fn table_reproduces_its_samples_exactly() {
        // At the knots the Hermite basis is (1, 0, 0, 0): the tabulated values come back.
        let (trajectory, model) = setup();
        let n = trajectory.joints();
        let table = FeedforwardTable::build(&trajectory, &model, 64).unwrap();
        let mut direct = Feedforward::direct(&trajectory, &model).unwrap();
        let (mut a, mut b, mut c) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut x, mut y, mut z) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for k in [0usize, 1, 17, 63] {
            let t = k as f64 * trajectory.period() / 64.0;
            table.eval_into(t, &mut a, &mut b, &mut c).unwrap();
            direct.eval_into(t, &mut x, &mut y, &mut z).unwrap();
            for i in 0..n {
                assert!((a[i] - x[i]).abs() < 1e-14 && (b[i] - y[i]).abs() < 1e-13);
                assert!((c[i] - z[i]).abs() < 1e-11 * z[i].abs().max(1.0));
            }
        }
    }

    #[test]
    fn bad_inputs_are_rejected() {
        let (trajectory, model) = setup();
        assert_eq!(
            FeedforwardTable::build(&trajectory, &model, 4),
            Err(FeedforwardError::TooFewSamples(4))
        );
        let table = FeedforwardTable::build(&trajectory, &model, 16).unwrap();
        let mut b = [0.0; 4];
        let (mut c, mut d) = ([0.0; 4], [0.0; 4]);
        assert!(table.eval_into(f64::NAN, &mut b, &mut c, &mut d).is_err());
    }
}
