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

#[cfg(test)]
mod tests {
    use super::*;

    /// Work buffers of 2 joints with the desired state `q_d`, `qd_d` and torque `u`.
    fn work(q_d: [f64; 2], qd_d: [f64; 2], u: [f64; 2]) -> Work {
        let mut w = Work::new(2);
        w.q_d.copy_from_slice(&q_d);
        w.qd_d.copy_from_slice(&qd_d);
        w.u.copy_from_slice(&u);
        w
    }

    #[test]
    fn metrics_average_over_their_window_only() {
        // Samples every 2 steps from t = 1 s, at h = 0.5 s: steps 2, 4, 6 (t = 1, 2, 3 s).
        let mut r = Recorder::new(2, 2, 1.0, 1, 6);
        let x = [0.0, 0.0, 0.0, 0.0];
        for s in 0..=6 {
            let t = s as f64 * 0.5;
            let e = t; // the position error grows with time on joint 1
            r.metrics(s, t, 0.5, &x, &work([e, -0.5], [2.0 * e, 0.0], [t, -3.0]));
        }
        let (m, _, _) = r.finish(3.0, 6);
        assert_eq!((m.window_start, m.window_end), (1.0, 3.0));
        assert_eq!(m.mean_pos_err, vec![2.0, 0.5]); // (1 + 2 + 3) / 3
        assert_eq!(m.max_pos_err, vec![3.0, 0.5]);
        assert_eq!(m.mean_vel_err, vec![4.0, 0.0]);
        assert_eq!(m.max_vel_err, vec![6.0, 0.0]);
        assert_eq!(m.peak_effort, vec![3.0, 3.0]);
    }

    #[test]
    fn clamped_steps_are_counted_per_joint() {
        let mut r = Recorder::new(2, 1, 0.0, 1, 3);
        for mask in [0b01, 0b11, 0b00, 0b01] {
            r.clamped(mask);
        }
        // Joint 1 clamped at 3 of the 4 steps, joint 2 at 1.
        assert_eq!(r.clamped_share(4), vec![0.75, 0.25]);
        let (_, share, _) = r.finish(1.0, 3);
        assert_eq!(share, vec![0.75, 0.25]);
    }

    #[test]
    fn records_are_row_major_per_sample() {
        let mut r = Recorder::new(2, 1, 0.0, 2, 4);
        assert!(r.records(0) && !r.records(1) && r.records(2));
        let x = [0.1, 0.2, 0.3, 0.4];
        let w = work([1.0, 2.0], [3.0, 4.0], [5.0, 6.0]);
        r.record_state(0.0, &x, &w);
        r.record_parts(
            [&[7.0, 8.0], &[9.0, 10.0], &[11.0, 12.0]],
            [&[0.0, 0.5], &[1.0, 1.5]],
        );
        let (_, _, trace) = r.finish(1.0, 4);
        assert_eq!(trace.len(), 1);
        assert_eq!(trace.q, vec![0.1, 0.2]);
        assert_eq!(trace.qd, vec![0.3, 0.4]);
        assert_eq!(trace.q_desired, vec![1.0, 2.0]);
        assert_eq!(trace.effort, vec![5.0, 6.0]);
        assert_eq!(trace.derivative, vec![11.0, 12.0]);
        assert_eq!(trace.velocity_noise, vec![1.0, 1.5]);
        assert_eq!(trace.column(&trace.proportional, 1), vec![10.0]);
    }
}
