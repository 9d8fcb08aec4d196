//! Periodic joint trajectories as finite Fourier series (docs/model.md §12.4):
//! q_i(t) = q0_i + Σ_{l=1..H} (a_il sin(l ω t) + b_il cos(l ω t)), ω = 2π f,
//! with q̇ and q̈ by exact differentiation. Periodic, so a record of whole periods has
//! no start-up transient and averaging over periods reduces noise.

use std::f64::consts::PI;

/// A finite Fourier trajectory of N joints with H harmonics of a base frequency.
#[derive(Clone, Debug, PartialEq)]
pub struct Fourier {
    /// Base frequency f, Hz (period 1/f).
    pub frequency: f64,
    /// Offsets q0 (rad), one per joint.
    pub offset: Vec<f64>,
    /// Sine amplitudes a (rad), N × H row-major: joint i, harmonic l at `i * H + l - 1`.
    pub sine: Vec<f64>,
    /// Cosine amplitudes b (rad), same layout.
    pub cosine: Vec<f64>,
    /// H.
    pub harmonics: usize,
}

impl Fourier {
    /// Joint count N.
    pub fn joints(&self) -> usize {
        self.offset.len()
    }

    /// q, q̇, q̈ at time `t` (s).
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let (n, h) = (self.joints(), self.harmonics);
        let w = 2.0 * PI * self.frequency;
        let (mut q, mut qd, mut qdd) = (self.offset.clone(), vec![0.0; n], vec![0.0; n]);
        for l in 1..=h {
            let wl = w * l as f64;
            let (s, c) = (wl * t).sin_cos();
            for i in 0..n {
                let (a, b) = (self.sine[i * h + l - 1], self.cosine[i * h + l - 1]);
                q[i] += a * s + b * c;
                qd[i] += wl * (a * c - b * s);
                qdd[i] -= wl * wl * (a * s + b * c);
            }
        }
        (q, qd, qdd)
    }

    /// Samples at `rate` Hz over `periods` whole periods: times and states.
    pub fn sample(&self, rate: f64, periods: usize) -> Vec<(f64, [Vec<f64>; 3])> {
        let count = (periods as f64 * rate / self.frequency).round() as usize;
        (0..count)
            .map(|k| {
                let t = k as f64 / rate;
                let (q, qd, qdd) = self.state(t);
                (t, [q, qd, qdd])
            })
            .collect()
    }

    /// Upper bounds of |q_i − q0_i|, |q̇_i| and |q̈_i| over a period (sums of the
    /// harmonics' magnitudes; exact bounds, attained when the phases align).
    pub fn bounds(&self, joint: usize) -> (f64, f64, f64) {
        let h = self.harmonics;
        let w = 2.0 * PI * self.frequency;
        let mut out = (0.0, 0.0, 0.0);
        for l in 1..=h {
            let r = self.sine[joint * h + l - 1].hypot(self.cosine[joint * h + l - 1]);
            let wl = w * l as f64;
            out.0 += r;
            out.1 += wl * r;
            out.2 += wl * wl * r;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q̇ and q̈ agree with central differences of q.
    #[test]
    fn derivatives_are_those_of_the_series() {
        let f = Fourier {
            frequency: 0.7,
            offset: vec![0.1, -0.2],
            sine: vec![0.3, 0.05, -0.1, 0.2],
            cosine: vec![0.0, -0.1, 0.15, 0.02],
            harmonics: 2,
        };
        let (t, dt) = (0.37, 1e-5);
        let (q0, qd0, qdd0) = f.state(t);
        let (qp, qdp, _) = f.state(t + dt);
        let (qm, qdm, _) = f.state(t - dt);
        for i in 0..2 {
            assert!(((qp[i] - qm[i]) / (2.0 * dt) - qd0[i]).abs() < 1e-8);
            assert!(((qdp[i] - qdm[i]) / (2.0 * dt) - qdd0[i]).abs() < 1e-7);
        }
        // Periodic: one period later the state repeats.
        let (q1, _, _) = f.state(t + 1.0 / 0.7);
        assert!((q1[0] - q0[0]).abs() < 1e-12);
    }
}
