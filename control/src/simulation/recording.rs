//! What a run keeps: the tracking metrics over their window, the share of clamped steps, and
//! the recorded time histories (see the module docs of [`super`], "Metrics").

use super::law::Work;
use super::{Trace, TrackingMetrics};

/// The metrics accumulators and the trace of one run on `n` joints.
pub(super) struct Recorder {
    /// Integration steps between metrics samples.
    metrics_every: usize,
    /// Start of the metrics window, s.
    metrics_start: f64,
    /// Integration steps between recorded samples.
    record_every: usize,
    /// Metrics samples taken.
    count: usize,
    /// Per joint, Σ|q_d − q| (rad) and Σ|q̇_d − q̇| (rad/s) over the metrics samples.
    sum_pos: Vec<f64>,
    sum_vel: Vec<f64>,
    /// Per joint, max |q_d − q| (rad), max |q̇_d − q̇| (rad/s) and peak |u| (N·m).
    max_pos: Vec<f64>,
    max_vel: Vec<f64>,
    peak: Vec<f64>,
    /// Per joint, the integration steps at which the torque was clamped.
    saturated: Vec<usize>,
    /// The recorded histories.
    trace: Trace,
}

impl Recorder {
    /// A recorder of `n` joints that samples the metrics every `metrics_every` steps from
    /// `metrics_start` (s) and records every `record_every` of `steps` steps.
    pub fn new(
        n: usize,
        metrics_every: usize,
        metrics_start: f64,
        record_every: usize,
        steps: usize,
    ) -> Self {
        let samples = steps / record_every + 1;
        let mut trace = Trace {
            joints: n,
            ..Trace::default()
        };
        for signal in [
            &mut trace.q,
            &mut trace.qd,
            &mut trace.q_desired,
            &mut trace.qd_desired,
            &mut trace.effort,
            &mut trace.feedforward,
            &mut trace.proportional,
            &mut trace.derivative,
            &mut trace.position_noise,
            &mut trace.velocity_noise,
            &mut trace.disturbance,
        ] {
            signal.reserve(samples * n);
        }
        trace.time.reserve(samples);
        Recorder {
            metrics_every,
            metrics_start,
            record_every,
            count: 0,
            sum_pos: vec![0.0; n],
            sum_vel: vec![0.0; n],
            max_pos: vec![0.0; n],
            max_vel: vec![0.0; n],
            peak: vec![0.0; n],
            saturated: vec![0; n],
            trace,
        }
    }

    /// Counts the joints clamped at this step (bit i of `mask` for joint i < 64).
    pub fn clamped(&mut self, mask: u64) {
        for (i, c) in self.saturated.iter_mut().enumerate() {
            if i < 64 && mask & (1 << i) != 0 {
                *c += 1;
            }
        }
    }

    /// Per joint, the share of the first `steps` steps at which the torque was clamped.
    pub fn clamped_share(&self, steps: usize) -> Vec<f64> {
        self.saturated
            .iter()
            .map(|&c| c as f64 / (steps.max(1)) as f64)
            .collect()
    }

    /// Samples the metrics at step `s` (time `t`, s; step `h`, s) when it is one of theirs:
    /// the errors of the state `x` against the exact desired state in `w.q_d`, `w.qd_d`, and
    /// the torque `w.u`.
    pub fn metrics(&mut self, s: usize, t: f64, h: f64, x: &[f64], w: &Work) {
        if !s.is_multiple_of(self.metrics_every) || t < self.metrics_start - 0.5 * h {
            return;
        }
        let n = self.sum_pos.len();
        self.count += 1;
        for i in 0..n {
            let ep = (w.q_d[i] - x[i]).abs();
            let ev = (w.qd_d[i] - x[n + i]).abs();
            self.sum_pos[i] += ep;
            self.sum_vel[i] += ev;
            self.max_pos[i] = self.max_pos[i].max(ep);
            self.max_vel[i] = self.max_vel[i].max(ev);
            self.peak[i] = self.peak[i].max(w.u[i].abs());
        }
    }

    /// Whether step `s` is recorded.
    pub fn records(&self, s: usize) -> bool {
        s.is_multiple_of(self.record_every)
    }

    /// Records the state `x`, the exact desired state and the torque and load of `w` at `t`.
    pub fn record_state(&mut self, t: f64, x: &[f64], w: &Work) {
        let n = self.sum_pos.len();
        let trace = &mut self.trace;
        trace.time.push(t);
        trace.q.extend_from_slice(&x[..n]);
        trace.qd.extend_from_slice(&x[n..]);
        trace.q_desired.extend_from_slice(&w.q_d);
        trace.qd_desired.extend_from_slice(&w.qd_d);
        trace.effort.extend_from_slice(&w.u);
        trace.disturbance.extend_from_slice(&w.load);
    }

    /// Records the torque's parts (feedforward, proportional, derivative; N·m) and the
    /// measurement errors (rad, rad/s) of the sample [`Self::record_state`] began.
    pub fn record_parts(&mut self, parts: [&[f64]; 3], error: [&[f64]; 2]) {
        let trace = &mut self.trace;
        trace.feedforward.extend_from_slice(parts[0]);
        trace.proportional.extend_from_slice(parts[1]);
        trace.derivative.extend_from_slice(parts[2]);
        trace.position_noise.extend_from_slice(error[0]);
        trace.velocity_noise.extend_from_slice(error[1]);
    }

    /// The metrics over the window `[metrics_start, window_end]` (s), the clamped share of the
    /// `steps + 1` steps, and the trace.
    pub fn finish(self, window_end: f64, steps: usize) -> (TrackingMetrics, Vec<f64>, Trace) {
        let c = self.count.max(1) as f64;
        let metrics = TrackingMetrics {
            window_start: self.metrics_start,
            window_end,
            mean_pos_err: self.sum_pos.iter().map(|v| v / c).collect(),
            max_pos_err: self.max_pos,
            mean_vel_err: self.sum_vel.iter().map(|v| v / c).collect(),
            max_vel_err: self.max_vel,
            peak_effort: self.peak,
        };
        let share = self
            .saturated
            .iter()
            .map(|&k| k as f64 / (steps + 1) as f64)
            .collect();
        (metrics, share, self.trace)
    }
}
