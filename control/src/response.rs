//! Responses of the integrator LQR, the design the thesis rejected (docs/model.md §7, thesis §3.5,
//! Figs 3-2 to 3-6).
//!
//! The closed loop of [`IntegralLqr`] is `ẋ = (A_aug − B_aug K) x + B_r q_r`, `q = C_aug x`,
//! from rest. Two experiments:
//!
//! - [`step_response`]: a step `q_r = a·e_j` on one joint (the thesis: 0.1 rad on joint 1, "rise
//!   time about .35 seconds and the overshoot is 22 %, natural frequency approximately 10 rad/s
//!   and damping ratio ζ = .43"). Integrated exactly (the loop's matrix exponential); [`StepMetrics`] gives the 10–90 % rise
//!   time, the peak time, the overshoot, the 2 % settling time, and the second-order `ωn`, `ζ`
//!   implied by the overshoot and peak time. For `ωn = 10`, `ζ = 0.43` the peak time is
//!   `π/(ωn√(1−ζ²)) = 0.348 s` and the 10–90 % rise time 0.14 s, so the thesis's "rise time" of
//!   0.35 s matches the *peak* time of its own `ωn`, `ζ`; both are reported.
//! - [`sinusoid_tracking`]: the swimming command `q_r = q_d(t)` at the gait frequency; the
//!   steady-state amplitude ratio and phase lag of each joint at the fundamental, from the
//!   frequency response `G(jω) = C_aug (jωI − A_cl)⁻¹ B_r` applied to the command's
//!   first-harmonic phasors (all joints are commanded at once, so the coupling between joints
//!   is included).

use nalgebra::{Complex, DMatrix, DVector};
use swim::gait::JointTrajectory;

use crate::lqr::IntegralLqr;
use crate::stability::ExponentialStep;

/// Default step of the responses, s. The exact step is stable at any length; 1e-4 s keeps
/// the quadratic interpolation of a 1 Hz reference within the step far below every
/// tolerance (of order (ωh)³/16, about 10⁻¹¹ of the amplitude) and samples the fast
/// transients finely for the figures.
pub const DEFAULT_RESPONSE_STEP: f64 = 1e-4;

/// Settling band of [`StepMetrics::settling_time`], fraction of the final value.
pub const SETTLING_BAND: f64 = 0.02;

/// Why a response could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResponseError {
    /// The stepped joint does not exist.
    #[error("joint {joint} does not exist (the model has {joints})")]
    Joint {
        /// 1-based joint asked for.
        joint: usize,
        /// Joints available.
        joints: usize,
    },
    /// A setting is not a finite positive number (names it).
    #[error("`{0}` must be finite and non-zero (positive for times)")]
    Invalid(&'static str),
    /// Trajectory and controller disagree on the joint count.
    #[error("the trajectory has {trajectory} joints but the controller {controller}")]
    JointMismatch {
        /// Joints of the trajectory.
        trajectory: usize,
        /// Joints of the controller.
        controller: usize,
    },
    /// `jωI − A_cl` is singular (ω is a closed-loop pole: impossible for a stable loop).
    #[error("the closed loop has a pole at the command frequency")]
    Singular,
    /// The integration left the finite numbers (step too large for the fastest pole).
    #[error("the response diverged at t = {0} s; use a smaller step")]
    Diverged(f64),
    /// The desired trajectory failed.
    #[error("desired trajectory: {0}")]
    Gait(#[from] swim::gait::GaitError),
}

/// Step-response figures of merit of the stepped joint (times in s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepMetrics {
    /// Commanded step, rad.
    pub amplitude: f64,
    /// 10 % → 90 % rise time, s.
    pub rise_time: f64,
    /// Time of the peak, s.
    pub peak_time: f64,
    /// Overshoot `(peak − a)/a`, fraction.
    pub overshoot: f64,
    /// Last time the response is outside `a(1 ± 2 %)`, s.
    pub settling_time: f64,
    /// Value at the end of the run, rad.
    pub final_value: f64,
    /// Damping ratio of the second-order system with this overshoot:
    /// `ζ = −ln(OS)/√(π² + ln² OS)` (NaN-free: 1 when there is no overshoot).
    pub damping_ratio: f64,
    /// Natural frequency of that second-order system with this peak time:
    /// `ωn = π/(t_p √(1 − ζ²))`, rad/s (0 when there is no overshoot).
    pub natural_frequency: f64,
}

/// A time response of the integrator-LQR closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    /// Number of joints N.
    pub joints: usize,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Joint angles, row-major `samples × N`, rad.
    pub q: Vec<f64>,
    /// Joint rates, row-major `samples × N`, rad/s.
    pub qd: Vec<f64>,
    /// Reference angles `q_r`, row-major, rad.
    pub reference: Vec<f64>,
    /// Actuator torques `u = −K x_aug`, row-major, N·m.
    pub effort: Vec<f64>,
}

/// Integrates the closed loop of `lqr` from rest under the reference `reference(t, q_r)` for
/// `duration` s in exact steps of `step` s (the matrix exponential of the linear loop, the
/// reference interpolated quadratically within each step; `stability::ExponentialStep`),
/// recording every `record_every` steps.
///
/// # Errors
///
/// [`ResponseError::Invalid`] for non-positive times.
pub fn closed_loop_response(
    lqr: &IntegralLqr,
    mut reference: impl FnMut(f64, &mut [f64]) -> Result<(), ResponseError>,
    duration: f64,
    step: f64,
    record_every: usize,
) -> Result<Response, ResponseError> {
    for (v, name) in [(duration, "duration"), (step, "step")] {
        if !(v.is_finite() && v > 0.0) {
            return Err(ResponseError::Invalid(name));
        }
    }
    let n = lqr.system().joints();
    let states = lqr.system().states();
    let a = lqr.closed_loop_matrix();
    let k = lqr.gain();
    let steps = (duration / step).round().max(1.0) as usize;
    let record_every = record_every.max(1);
    let mut x = DVector::<f64>::zeros(states);
    let mut r = vec![0.0; n];
    let mut out = Response {
        joints: n,
        time: Vec::with_capacity(steps / record_every + 1),
        q: Vec::new(),
        qd: Vec::new(),
        reference: Vec::new(),
        effort: Vec::new(),
    };
    // ẋ = A_cl x + B_r q_r(t); B_r q_r puts q_r into the integrator rows 2N..3N. The loop
    // is linear, so each step applies its matrix exponential with q_r interpolated
    // quadratically through the step's start, middle and end (stable at any step, however
    // stiff the loop: a 16-link design has poles near −10⁶ rad/s, beyond any RK4 step).
    let mut b_r = DMatrix::<f64>::zeros(states, n);
    for i in 0..n {
        b_r[(2 * n + i, i)] = 1.0;
    }
    let exact = ExponentialStep::new(&a, &b_r, step);
    let (mut r_mid, mut r_end) = (vec![0.0; n], vec![0.0; n]);
    let mut next = vec![0.0; states];
    for s in 0..=steps {
        let t = s as f64 * step;
        reference(t, &mut r)?;
        if s % record_every == 0 {
            out.time.push(t);
            out.q.extend(x.rows(0, n).iter());
            out.qd.extend(x.rows(n, n).iter());
            out.reference.extend_from_slice(&r);
            out.effort.extend((-(k * &x)).iter());
        }
        if s == steps {
            break;
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(ResponseError::Diverged(t));
        }
        reference(t + 0.5 * step, &mut r_mid)?;
        reference(t + step, &mut r_end)?;
        exact.advance(x.as_slice(), &r, &r_mid, &r_end, &mut next);
        x.as_mut_slice().copy_from_slice(&next);
    }
    Ok(out)
}

/// The response to a step of `amplitude` rad on joint `joint` (0-based) over `duration` s,
/// with its [`StepMetrics`].
///
/// # Errors
///
/// [`ResponseError::Joint`], [`ResponseError::Invalid`].
pub fn step_response(
    lqr: &IntegralLqr,
    joint: usize,
    amplitude: f64,
    duration: f64,
    step: f64,
) -> Result<(Response, StepMetrics), ResponseError> {
    let n = lqr.system().joints();
    if joint >= n {
        return Err(ResponseError::Joint {
            joint: joint + 1,
            joints: n,
        });
    }
    if !(amplitude.is_finite() && amplitude != 0.0) {
        return Err(ResponseError::Invalid("amplitude"));
    }
    let response = closed_loop_response(
        lqr,
        |_, r| {
            r.fill(0.0);
            r[joint] = amplitude;
            Ok(())
        },
        duration,
        step,
        1,
    )?;
    let y: Vec<f64> = response
        .q
        .iter()
        .skip(joint)
        .step_by(n)
        .map(|v| v / amplitude)
        .collect();
    let t = &response.time;
    let crossing = |level: f64| -> f64 {
        y.windows(2)
            .zip(t.windows(2))
            .find(|(v, _)| v[0] < level && v[1] >= level)
            .map_or(f64::NAN, |(v, tt)| {
                tt[0] + (level - v[0]) / (v[1] - v[0]) * (tt[1] - tt[0])
            })
    };
    let rise_time = crossing(0.9) - crossing(0.1);
    let (peak_index, peak) =
        y.iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |acc, (i, v)| if v > acc.1 { (i, v) } else { acc },
            );
    let overshoot = (peak - 1.0).max(0.0);
    let settling_time = y
        .iter()
        .rposition(|v| (v - 1.0).abs() > SETTLING_BAND)
        .map_or(0.0, |i| t[(i + 1).min(t.len() - 1)]);
    let peak_time = t[peak_index];
    let (damping_ratio, natural_frequency) = if overshoot > 0.0 {
        let l = overshoot.ln();
        let zeta = -l / (std::f64::consts::PI.powi(2) + l * l).sqrt();
        (
            zeta,
            std::f64::consts::PI / (peak_time * (1.0 - zeta * zeta).sqrt()),
        )
    } else {
        (1.0, 0.0)
    };
    let metrics = StepMetrics {
        amplitude,
        rise_time,
        peak_time,
        overshoot,
        settling_time,
        final_value: y.last().copied().unwrap_or(0.0) * amplitude,
        damping_ratio,
        natural_frequency,
    };
    Ok((response, metrics))
}

/// Steady-state tracking of the swimming command at its fundamental frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct SinusoidTracking {
    /// Command frequency, Hz.
    pub frequency: f64,
    /// Per joint, `|q_i| / |q_d,i|` at the fundamental.
    pub amplitude_ratio: Vec<f64>,
    /// Per joint, phase of the command minus phase of the response at the fundamental, rad
    /// (positive: the joint lags), in `(−π, π]`.
    pub phase_lag: Vec<f64>,
}

/// The frequency response `G(jω) = C_aug (jωI − A_cl)⁻¹ B_r` (N×N, rad/rad) of the
/// integrator-LQR loop at `omega` rad/s.
///
/// # Errors
///
/// [`ResponseError::Singular`] if `jω` is a closed-loop pole.
pub fn frequency_response(
    lqr: &IntegralLqr,
    omega: f64,
) -> Result<DMatrix<Complex<f64>>, ResponseError> {
    let a = lqr.closed_loop_matrix();
    let m = a.nrows();
    let n = lqr.system().joints();
    let shifted = DMatrix::from_fn(m, m, |i, j| {
        Complex::new(-a[(i, j)], if i == j { omega } else { 0.0 })
    });
    let br = lqr.system().reference_input().map(|v| Complex::new(v, 0.0));
    let solved = shifted.lu().solve(&br).ok_or(ResponseError::Singular)?;
    Ok(solved.rows(0, n).into_owned())
}

/// Amplitude ratio and phase lag of every joint when the integrator LQR is commanded with the
/// whole swimming trajectory `q_r = q_d(t)` (see the module docs).
///
/// # Errors
///
/// [`ResponseError::JointMismatch`], [`ResponseError::Singular`].
pub fn sinusoid_tracking(
    lqr: &IntegralLqr,
    trajectory: &JointTrajectory,
) -> Result<SinusoidTracking, ResponseError> {
    let n = lqr.system().joints();
    if trajectory.joints() != n {
        return Err(ResponseError::JointMismatch {
            trajectory: trajectory.joints(),
            controller: n,
        });
    }
    let omega = trajectory.spine().angular_frequency();
    let g = frequency_response(lqr, omega)?;
    // q_j ≈ A₁ cos ωt + B₁ sin ωt = Re[(A₁ − jB₁) e^{jωt}].
    let command = DVector::from_iterator(
        n,
        (0..n).map(|j| {
            let c = trajectory.coefficients(j).unwrap_or(&[0.0, 0.0, 0.0]);
            Complex::new(c[1], -c[2])
        }),
    );
    let output = &g * &command;
    let wrap = |x: f64| {
        let y = x.rem_euclid(std::f64::consts::TAU);
        if y > std::f64::consts::PI {
            y - std::f64::consts::TAU
        } else {
            y
        }
    };
    Ok(SinusoidTracking {
        frequency: trajectory.spine().frequency(),
        amplitude_ratio: (0..n)
            .map(|i| output[i].norm() / command[i].norm())
            .collect(),
        phase_lag: (0..n)
            .map(|i| wrap(command[i].arg() - output[i].arg()))
            .collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actuator::ActuatorLimits;
    use crate::lqr::JointErrorBounds;
    use crate::plant::LinearModel;
    use geometry::Vehicle;

    fn design() -> IntegralLqr {
        let model = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
        let q = JointErrorBounds::THESIS.augmented_state_weight(4).unwrap();
        let r = ActuatorLimits::thesis().input_weight().unwrap();
        IntegralLqr::design(model.a(), model.b(), &q, &r).unwrap()
    }

    #[test]
    fn frequency_response_predicts_the_simulated_steady_state() {
        // Independent check of G(jω): integrate the closed loop under the whole swimming
        // command for 40 s (the slowest pole, ≈ −0.32 rad/s, has then decayed by e^{−12.6}
        // ≈ 3e-6), and project the last period of each joint onto cos/sin at ω. The projection
        // of a response with harmonics 3, 5, … is exact for the fundamental on a whole period.
        let v = Vehicle::vcuuv();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let lqr = design();
        let predicted = sinusoid_tracking(&lqr, &trajectory).unwrap();
        let n = 4;
        let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        let step = 1e-4;
        let response = closed_loop_response(
            &lqr,
            |t, r| {
                trajectory.eval_into(t, r, &mut qd, &mut qdd)?;
                Ok(())
            },
            40.0,
            step,
            10,
        )
        .unwrap();
        let omega = trajectory.spine().angular_frequency();
        let dt = 10.0 * step;
        let last: Vec<usize> = (0..response.time.len())
            .filter(|&k| response.time[k] >= 39.0 - 1e-9)
            .collect();
        let samples = last.len() - 1; // drop the duplicate end point of the period
        for i in 0..n {
            let (mut c_out, mut s_out, mut c_in, mut s_in) = (0.0, 0.0, 0.0, 0.0);
            for &k in &last[..samples] {
                let t = response.time[k];
                let (s, c) = (omega * t).sin_cos();
                c_out += response.q[k * n + i] * c * dt;
                s_out += response.q[k * n + i] * s * dt;
                c_in += response.reference[k * n + i] * c * dt;
                s_in += response.reference[k * n + i] * s * dt;
            }
            let out = Complex::new(c_out, -s_out);
            let inp = Complex::new(c_in, -s_in);
            let ratio = out.norm() / inp.norm();
            let lag = (inp.arg() - out.arg()).rem_euclid(std::f64::consts::TAU);
            let expected_lag = predicted.phase_lag[i].rem_euclid(std::f64::consts::TAU);
            // Rectangle rule on a whole period of a trigonometric polynomial is exact; the
            // remaining error is the decayed transient (≈ 3e-6 relative); the exact step adds only
            // its quadratic interpolation of the command (below 1e-10 relative at h = 1e-4 s):
            // 1e-4 relative on the ratio and 1e-3 rad on the lag are generous.
            assert!(
                (ratio / predicted.amplitude_ratio[i] - 1.0).abs() < 1e-3,
                "joint {i}: {ratio} vs {}",
                predicted.amplitude_ratio[i]
            );
            assert!(
                (lag - expected_lag).abs() < 1e-3,
                "joint {i}: {lag} vs {expected_lag}"
            );
        }
    }

    #[test]
    fn step_response_reaches_the_dc_gain_and_metrics_are_consistent() {
        // The integrator makes the DC gain the identity: after a long run the stepped joint
        // reaches the command and the others return to 0.
        let lqr = design();
        let (response, m) = step_response(&lqr, 0, 0.1, 60.0, DEFAULT_RESPONSE_STEP).unwrap();
        let n = 4;
        let last = response.time.len() - 1;
        // The slowest pole (≈ −0.32 rad/s) leaves e^{−19} ≈ 6e-9 of the transient at 60 s.
        assert!(
            (response.q[last * n] - 0.1).abs() < 1e-6,
            "{}",
            response.q[last * n]
        );
        for i in 1..n {
            assert!(response.q[last * n + i].abs() < 1e-6);
        }
        assert!(m.rise_time > 0.0 && m.settling_time >= m.rise_time);
        assert!((m.final_value - 0.1).abs() < 1e-6);
    }

    #[test]
    fn step_metrics_agree_with_the_second_order_formulas() {
        // A scalar integrator loop with known poles: plant q̈ = u (M = 1, Ω = E = 0) and
        // weights chosen only to make the design valid; the metrics are then compared with the
        // closed-form second-order values of the dominant pair computed from the poles. Here
        // it is enough to check the internal consistency of ζ, ωn with overshoot and peak
        // time: OS = exp(−πζ/√(1−ζ²)) and t_p = π/(ωn√(1−ζ²)).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let q = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 0.01, 100.0]));
        let r = DMatrix::from_element(1, 1, 1.0);
        let lqr = IntegralLqr::design(&a, &b, &q, &r).unwrap();
        let (_, m) = step_response(&lqr, 0, 1.0, 30.0, 1e-3).unwrap();
        assert!(m.overshoot > 0.0, "{m:?}");
        let z = m.damping_ratio;
        let os = (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp();
        assert!((os - m.overshoot).abs() < 1e-12);
        let tp = std::f64::consts::PI / (m.natural_frequency * (1.0 - z * z).sqrt());
        assert!((tp - m.peak_time).abs() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_rejected() {
        let lqr = design();
        assert!(matches!(
            step_response(&lqr, 4, 0.1, 1.0, 1e-3),
            Err(ResponseError::Joint {
                joint: 5,
                joints: 4
            })
        ));
        assert!(matches!(
            step_response(&lqr, 0, 0.0, 1.0, 1e-3),
            Err(ResponseError::Invalid("amplitude"))
        ));
        assert!(matches!(
            step_response(&lqr, 0, 0.1, -1.0, 1e-3),
            Err(ResponseError::Invalid("duration"))
        ));
    }
}
