//! Swimming free under a prescribed joint motion: the gait plus a tail bias, set by hand or
//! by a heading controller, integrated with the body's floating base (docs/model.md §11.5).
//!
//! **Joint motion.** The gait's joint trajectories `q_d(t)` ([`swim::gait::JointTrajectory`],
//! at the run's frequency) plus the tail bias `b(t)` shared equally by the joints,
//! `q_i = q_d,i + b/N`: the fin's angle to the forebody is offset by `b`. The joints are
//! taken to track this exactly (perfect computed-torque tracking, docs/model.md §8); the
//! torques that takes are reported. `b` follows its command through a critically damped
//! second-order filter of [`BIAS_BANDWIDTH_HZ`] so that `q̈` stays bounded.
//!
//! **Heading control.** `b_cmd = −(K_p e + K_i ∫ e)` (a positive bias turns clockwise), `e = ψ_ref − ψ`, clamped to
//! ±[`BIAS_LIMIT_DEG`] with the integral held while the command is clamped.
//!
//! **Integration.** Fourth-order Runge–Kutta at a fixed step on the state
//! `(x, y, ψ, ẋ, ẏ, ψ̇, b, ḃ, ∫e)`.

use std::f64::consts::PI;

use dynamics::integrate::{RK4_WORK, rk4_step};
use geometry::Vehicle;
use swim::gait::JointTrajectory;

use crate::{FreeSwimError, JointTerms, Medium, Swimmer};

/// Bandwidth of the tail-bias filter, Hz.
pub const BIAS_BANDWIDTH_HZ: f64 = 0.5;
/// Largest tail bias the heading controller commands, degrees.
pub const BIAS_LIMIT_DEG: f64 = 15.0;
/// Heading controller's proportional gain, degrees of bias per degree of heading error.
/// A positive bias turns the vehicle clockwise (ψ decreasing), so the law's sign is negative:
/// `b_cmd = −(K_p e + K_i ∫e)`.
pub const HEADING_KP: f64 = 1.5;
/// Heading controller's integral gain, degrees of bias per degree-second of error.
pub const HEADING_KI: f64 = 0.3;
/// Below this mean turn rate, rad/s (0.057 °/s, a radius beyond 1 km at 1 m/s), the path
/// is reported straight (no radius).
pub const NOT_TURNING: f64 = 1e-3;
/// Default run length, s: long enough for the forward speed to settle from the gait's U.
/// The surge settles with the time constant M U / (2 D) of the drag D ∝ U² on the whole mass
/// M (about 18 s for the calibrated VCUUV, 173 kg at 0.99 m/s against 4.65 N), so from the
/// gait's 1.57 m/s the second half of a 120 s run is within 0.1 % of the speed a 240 s run
/// reaches; a 20 s run was still 16 % fast (docs/model.md §11.5, tested by Lighthill's
/// thrust–drag balance in `freeswim/tests/thrust_balance.rs`).
pub const DEFAULT_DURATION: f64 = 120.0;
/// RK4 steps per gait period.
pub const STEPS_PER_PERIOD: usize = 400;
/// Recorded samples per gait period.
pub const SAMPLES_PER_PERIOD: usize = 50;

/// How the tail is steered.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steering {
    /// A constant tail bias, rad (reached through the bias filter from 0).
    Bias(f64),
    /// A heading step of `step` rad commanded at `at` s, tracked by the controller.
    HeadingStep {
        /// Step, rad.
        step: f64,
        /// Time of the step, s.
        at: f64,
    },
}

/// One run's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Tail-beat frequency, Hz (> 0); the gait's shape is the file's.
    pub frequency: f64,
    /// Steering.
    pub steering: Steering,
    /// Duration, s (> 0).
    pub duration: f64,
    /// Vacuum or water.
    pub medium: Medium,
    /// Initial forward speed of the base, m/s (≥ 0): the file's gait speed in water (the
    /// thesis's U, a fast start; the steady state does not depend on it), 0 in vacuum.
    pub initial_speed: f64,
    /// How the water's momentum flux across the joints' kinks enters (docs/model.md §11.3):
    /// [`JointTerms::Kept`] by default; [`JointTerms::Dropped`] is the thesis's treatment.
    pub joint_terms: JointTerms,
}

impl Settings {
    /// The default run of `vehicle`: its gait frequency, no bias, [`DEFAULT_DURATION`]
    /// (120 s), initial speed U in
    /// water and 0 in vacuum, the joints' kink flux kept.
    #[must_use]
    pub fn of_vehicle(vehicle: &Vehicle, medium: Medium) -> Self {
        Self {
            frequency: vehicle.gait.frequency,
            steering: Steering::Bias(0.0),
            duration: DEFAULT_DURATION,
            medium,
            initial_speed: match medium {
                Medium::Vacuum => 0.0,
                Medium::Water => vehicle.gait.speed,
            },
            joint_terms: JointTerms::Kept,
        }
    }
}

/// The recorded run, one entry per sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Time, s.
    pub time: Vec<f64>,
    /// Joint 1's world position X, m.
    pub x: Vec<f64>,
    /// Joint 1's world position Y, m.
    pub y: Vec<f64>,
    /// Heading ψ, rad.
    pub heading: Vec<f64>,
    /// Forward (surge) speed of joint 1 along the forebody's axis, m/s.
    pub surge: Vec<f64>,
    /// Lateral (sway) speed of joint 1 across the forebody's axis, m/s.
    pub sway: Vec<f64>,
    /// Yaw rate ψ̇, rad/s.
    pub yaw_rate: Vec<f64>,
    /// Tail bias b, rad.
    pub bias: Vec<f64>,
    /// Heading reference, rad (the initial heading without a heading step).
    pub reference: Vec<f64>,
    /// Joint torques, N per sample (row-major), N·m.
    pub torque: Vec<f64>,
    /// Rigid-body momentum `[P_X, P_Y, L_Z]` (kg·m/s, kg·m²/s about the world origin).
    pub momentum: Vec<[f64; 3]>,
    /// Momentum the parts carry, Σ m_k |v_k| (kg·m/s): the scale of the drift.
    pub momentum_scale: Vec<f64>,
}

/// The steady-state figures of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Mean forward speed over the steady window, m/s.
    pub speed: f64,
    /// The same, body lengths per second.
    pub speed_body_lengths: f64,
    /// Yaw recoil, peak-to-peak heading about its trend over the window, rad.
    pub yaw_recoil: f64,
    /// Sway recoil, peak-to-peak lateral excursion of joint 1 about its one-period mean path, m.
    pub sway_recoil: f64,
    /// Mean turn rate over the window, rad/s (positive towards +Y, counter-clockwise).
    pub turn_rate: f64,
    /// Radius of the mean path, speed / |turn rate|, m; `None` when not turning (|turn rate| ≤
    /// [`NOT_TURNING`]).
    pub path_radius: Option<f64>,
    /// Largest relative momentum drift (vacuum), `max |ΔP| / scale, |ΔL| / (scale · body
    /// length)` with scale the largest Σ m_k |v_k|.
    pub momentum_drift: f64,
    /// Peak |τ_i| over the whole run, N·m per joint.
    pub peak_torque: Vec<f64>,
    /// Peak |τ_i| over the steady window with the forebody clamped instead (the thesis's
    /// model): towed straight at the run's mean speed, the same joint motion (gait plus the
    /// constant bias), N·m per joint. `None` when steering by heading.
    pub clamped_peak_torque: Option<Vec<f64>>,
    /// The peak |τ_i| of the free body over the steady window, N·m per joint (to compare
    /// with `clamped_peak_torque`).
    pub window_peak_torque: Vec<f64>,
    /// Start of the steady window, s.
    pub window_start: f64,
    /// Heading step response, when steering by heading.
    pub heading: Option<HeadingMetrics>,
}

/// Figures of a heading step response, on the heading averaged over one period.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadingMetrics {
    /// 10 %–90 % rise time, s (`None` if 90 % is never reached).
    pub rise: Option<f64>,
    /// Overshoot beyond the step, % of the step (≥ 0).
    pub overshoot_pct: f64,
    /// Steady-state error |mean ψ over the last two periods − ψ_ref|, rad.
    pub error: f64,
}

/// A run: its trace and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The recorded samples.
    pub trace: Trace,
    /// The steady-state figures.
    pub summary: Summary,
    /// The gait period, s.
    pub period: f64,
}

/// The state: base pose, base rates, bias, bias rate, heading-error integral.
const STATE: usize = 9;

struct Run<'a> {
    swimmer: &'a Swimmer,
    gait: JointTrajectory,
    steering: Steering,
    joints: usize,
}

/// Everything evaluated at one state.
struct Evaluation {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    torque: Vec<f64>,
    bias_command: f64,
    reference: f64,
    integrating: bool,
}

impl Run<'_> {
    fn evaluate(&self, t: f64, y: &[f64]) -> Result<Evaluation, FreeSwimError> {
        let n = self.joints;
        let dof = n + 3;
        let (mut q, mut qd, mut qdd) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
        self.gait
            .eval_into(t, &mut q[3..], &mut qd[3..], &mut qdd[3..])?;
        let (b, bd) = (y[6], y[7]);
        let omega = 2.0 * PI * BIAS_BANDWIDTH_HZ;
        let (reference, command, integrating) = match self.steering {
            Steering::Bias(b) => (0.0, b, false),
            Steering::HeadingStep { step, at } => {
                let reference = if t >= at { step } else { 0.0 };
                let e = reference - y[2];
                let raw = -(HEADING_KP * e + HEADING_KI * y[8]);
                let limit = BIAS_LIMIT_DEG.to_radians();
                (reference, raw.clamp(-limit, limit), raw.abs() < limit)
            }
        };
        let bdd = omega * omega * (command - b) - 2.0 * omega * bd;
        for i in 0..n {
            q[3 + i] += b / n as f64;
            qd[3 + i] += bd / n as f64;
            qdd[3 + i] += bdd / n as f64;
        }
        q[..3].copy_from_slice(&y[..3]);
        qd[..3].copy_from_slice(&y[3..6]);
        let torque = self.swimmer.prescribed(&q, &qd, &mut qdd, t)?;
        Ok(Evaluation {
            q,
            qd,
            qdd,
            torque,
            bias_command: bdd,
            reference,
            integrating,
        })
    }

    /// Peak joint torques over the samples from `start` with the base clamped: towed along
    /// ψ = 0 at `speed`, joints on the gait plus the constant `bias`.
    fn clamped_peaks(
        &self,
        trace: &Trace,
        start: f64,
        speed: f64,
        bias: f64,
    ) -> Result<Vec<f64>, FreeSwimError> {
        let n = self.joints;
        let dof = n + 3;
        let mut peaks = vec![0.0_f64; n];
        for &t in trace.time.iter().filter(|&&t| t >= start) {
            let (mut q, mut qd, mut qdd) = (vec![0.0; dof], vec![0.0; dof], vec![0.0; dof]);
            self.gait
                .eval_into(t, &mut q[3..], &mut qd[3..], &mut qdd[3..])?;
            for v in &mut q[3..] {
                *v += bias / n as f64;
            }
            qd[0] = speed;
            let e = self.swimmer.equations(&q, &qd);
            for (i, p) in peaks.iter_mut().enumerate() {
                let tau =
                    (0..dof).map(|j| e.mass[(3 + i, j)] * qdd[j]).sum::<f64>() - e.force[3 + i];
                *p = p.max(tau.abs());
            }
        }
        Ok(peaks)
    }

    fn derivative(&self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), FreeSwimError> {
        let e = self.evaluate(t, y)?;
        dy[..3].copy_from_slice(&y[3..6]);
        dy[3..6].copy_from_slice(&e.qdd[..3]);
        dy[6] = y[7];
        dy[7] = e.bias_command;
        dy[8] = if e.integrating {
            e.reference - y[2]
        } else {
            0.0
        };
        Ok(())
    }
}

fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    expected: &'static str,
) -> Result<f64, FreeSwimError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(FreeSwimError::Setting {
            name,
            value,
            expected,
        })
    }
}

/// Swims `vehicle` as `settings` says.
///
/// # Errors
///
/// A [`FreeSwimError`]: the vehicle lacks a forebody or drag, a setting is out of range, the
/// gait cannot be fitted, or the run diverges.
pub fn swim(vehicle: &Vehicle, settings: &Settings) -> Result<Outcome, FreeSwimError> {
    let frequency = check(
        "frequency",
        settings.frequency,
        settings.frequency > 0.0,
        "positive (Hz)",
    )?;
    let duration = check(
        "duration",
        settings.duration,
        settings.duration > 0.0 && settings.duration <= 3600.0,
        "positive and at most 3600 (s)",
    )?;
    check(
        "initial speed",
        settings.initial_speed,
        settings.initial_speed >= 0.0,
        "non-negative (m/s)",
    )?;
    match settings.steering {
        Steering::Bias(b) => {
            check("bias", b, b.abs() < 0.5 * PI, "within ±90° (rad)")?;
        }
        Steering::HeadingStep { step, at } => {
            check("heading step", step, step.abs() <= PI, "within ±180° (rad)")?;
            check("heading step time", at, at >= 0.0, "non-negative (s)")?;
        }
    }
    let swimmer = Swimmer::new(vehicle, settings.medium)?.with_joint_terms(settings.joint_terms);
    let mut gait_params = vehicle.gait.clone();
    gait_params.frequency = frequency;
    let gait = JointTrajectory::from_gait(&vehicle.links, &gait_params)?;
    let period = 1.0 / frequency;
    let n = vehicle.links.len();
    let run = Run {
        swimmer: &swimmer,
        gait,
        steering: settings.steering,
        joints: n,
    };
    let h = period / STEPS_PER_PERIOD as f64;
    let steps = (duration / h).round().max(1.0) as usize;
    let record_every = STEPS_PER_PERIOD / SAMPLES_PER_PERIOD;
    let mut y = [0.0; STATE];
    y[3] = settings.initial_speed;
    let mut trace = Trace::default();
    let body = swimmer.body();
    let record = |t: f64, y: &[f64], trace: &mut Trace| -> Result<(), FreeSwimError> {
        let e = run.evaluate(t, y)?;
        let frame = body.frame(&e.q, &e.qd);
        let psi = y[2];
        let (tau, nor) = ([psi.cos(), psi.sin()], [-psi.sin(), psi.cos()]);
        trace.time.push(t);
        trace.x.push(y[0]);
        trace.y.push(y[1]);
        trace.heading.push(psi);
        trace.surge.push(y[3] * tau[0] + y[4] * tau[1]);
        trace.sway.push(y[3] * nor[0] + y[4] * nor[1]);
        trace.yaw_rate.push(y[5]);
        trace.bias.push(y[6]);
        trace.reference.push(e.reference);
        trace.torque.extend_from_slice(&e.torque);
        trace.momentum.push(body.momentum(&frame));
        trace.momentum_scale.push(momentum_scale(body, &frame));
        Ok(())
    };
    let mut f = |t: f64, y: &[f64], dy: &mut [f64]| run.derivative(t, y, dy);
    let mut work = [0.0; STATE * RK4_WORK];
    for s in 0..steps {
        let t = s as f64 * h;
        if s % record_every == 0 {
            record(t, &y, &mut trace)?;
        }
        rk4_step(&mut f, t, h, &mut y, &mut work)?;
        if y.iter().any(|v| !v.is_finite()) {
            return Err(FreeSwimError::Diverged { time: t + h });
        }
    }
    record(steps as f64 * h, &y, &mut trace)?;
    let mut summary = summarize(
        &trace,
        period,
        vehicle.gait.body_length,
        n,
        settings.steering,
    );
    if let Steering::Bias(b) = settings.steering {
        summary.clamped_peak_torque =
            Some(run.clamped_peaks(&trace, summary.window_start, summary.speed, b)?);
    }
    Ok(Outcome {
        trace,
        summary,
        period,
    })
}

/// Σ m_k |v_k| over the bodies' centroids, kg·m/s.
fn momentum_scale(body: &crate::FreeBody, frame: &crate::Frame) -> f64 {
    let speed = |p: crate::body::Point| p.velocity[0].hypot(p.velocity[1]);
    let f = body.forebody();
    let mut s = f.mass * speed(frame.point(0, -f.centroid));
    for (k, l) in body.links().iter().enumerate() {
        s += l.mass * speed(frame.point(k + 1, l.centroid));
    }
    s
}

/// Mean of `v` over samples `range`.
fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Peak-to-peak of `v` about its least-squares line in `t`.
fn detrended_peak_to_peak(t: &[f64], v: &[f64]) -> f64 {
    let (tm, vm) = (mean(t), mean(v));
    let num: f64 = t.iter().zip(v).map(|(a, b)| (a - tm) * (b - vm)).sum();
    let den: f64 = t.iter().map(|a| (a - tm) * (a - tm)).sum();
    let slope = if den > 0.0 { num / den } else { 0.0 };
    let r = t.iter().zip(v).map(|(a, b)| b - vm - slope * (a - tm));
    let (lo, hi) = r.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    if hi >= lo { hi - lo } else { 0.0 }
}

/// Centred one-period moving average of `v` (samples `per` per period), where defined.
fn period_average(v: &[f64], per: usize, i: usize) -> Option<f64> {
    let half = per / 2;
    if i < half || i + half >= v.len() {
        return None;
    }
    // Trapezoid over exactly one period: end samples weighted ½.
    let w = &v[i - half..=i + half];
    Some((w.iter().sum::<f64>() - 0.5 * (w[0] + w[w.len() - 1])) / per as f64)
}

/// Peak |τ_i| over rows of `joints` torques.
fn peaks(torque: &[f64], joints: usize) -> Vec<f64> {
    let mut peak = vec![0.0_f64; joints];
    for row in torque.chunks(joints) {
        for (p, v) in peak.iter_mut().zip(row) {
            *p = p.max(v.abs());
        }
    }
    peak
}

fn summarize(
    trace: &Trace,
    period: f64,
    body_length: f64,
    joints: usize,
    steering: Steering,
) -> Summary {
    let samples = trace.time.len();
    let per = SAMPLES_PER_PERIOD;
    let duration = trace.time.last().copied().unwrap_or(0.0);
    // The steady window: the whole periods of the run's second half (after the heading step
    // when steering by heading), at least one.
    let start_time = match steering {
        Steering::HeadingStep { at, .. } => (0.5 * duration).max(at),
        Steering::Bias(_) => 0.5 * duration,
    };
    let periods = (((duration - start_time) / period).floor() as usize).max(1);
    let first = samples.saturating_sub(periods * per + 1);
    let w = first..samples;
    let t = &trace.time[w.clone()];
    let speed = mean(&trace.surge[w.clone()]);
    let window = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    let turn_rate = if window > 0.0 {
        (trace.heading[samples - 1] - trace.heading[first]) / window
    } else {
        0.0
    };
    let yaw_recoil = detrended_peak_to_peak(t, &trace.heading[w.clone()]);
    let mut sway = Vec::new();
    let mut sway_t = Vec::new();
    for i in w.clone() {
        if let (Some(x), Some(y), Some(psi)) = (
            period_average(&trace.x, per, i),
            period_average(&trace.y, per, i),
            period_average(&trace.heading, per, i),
        ) {
            sway.push((trace.y[i] - y) * psi.cos() - (trace.x[i] - x) * psi.sin());
            sway_t.push(trace.time[i]);
        }
    }
    let sway_recoil = if sway.is_empty() {
        0.0
    } else {
        detrended_peak_to_peak(&sway_t, &sway)
    };
    let scale = trace.momentum_scale.iter().fold(0.0_f64, |m, v| m.max(*v));
    let p0 = trace.momentum[0];
    let momentum_drift = if scale > 0.0 {
        trace.momentum.iter().fold(0.0_f64, |m, p| {
            let dp = (p[0] - p0[0]).hypot(p[1] - p0[1]) / scale;
            let dl = (p[2] - p0[2]).abs() / (scale * body_length);
            m.max(dp).max(dl)
        })
    } else {
        0.0
    };
    let heading = match steering {
        Steering::HeadingStep { step, at } => Some(heading_metrics(trace, step, at, per)),
        Steering::Bias(_) => None,
    };
    Summary {
        speed,
        speed_body_lengths: speed / body_length,
        yaw_recoil,
        sway_recoil,
        turn_rate,
        path_radius: (turn_rate.abs() > NOT_TURNING).then(|| speed.abs() / turn_rate.abs()),
        momentum_drift,
        window_peak_torque: peaks(&trace.torque[first * joints..], joints),
        peak_torque: peaks(&trace.torque, joints),
        clamped_peak_torque: None,
        window_start: trace.time[first],
        heading,
    }
}

fn heading_metrics(trace: &Trace, step: f64, at: f64, per: usize) -> HeadingMetrics {
    let avg: Vec<(f64, f64)> = (0..trace.time.len())
        .filter_map(|i| period_average(&trace.heading, per, i).map(|h| (trace.time[i], h)))
        .collect();
    let after: Vec<(f64, f64)> = avg.iter().copied().filter(|(t, _)| *t >= at).collect();
    let frac = |(_, h): (f64, f64)| h / step;
    let t10 = after.iter().find(|p| frac(**p) >= 0.1).map(|p| p.0);
    let t90 = after.iter().find(|p| frac(**p) >= 0.9).map(|p| p.0);
    let rise = t10.zip(t90).map(|(a, b)| b - a);
    let peak = after.iter().map(|p| frac(*p)).fold(0.0_f64, f64::max);
    let n = trace.heading.len();
    let last = n.saturating_sub(2 * per + 1);
    let error = (mean(&trace.heading[last..]) - step).abs();
    HeadingMetrics {
        rise,
        overshoot_pct: 100.0 * (peak - 1.0).max(0.0),
        error,
    }
}
