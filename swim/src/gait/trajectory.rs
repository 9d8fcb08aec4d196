//! Spectral fit of the exact chord-fit joint angles: exact, periodic `q_d`, `q̇_d`, `q̈_d`.

use geometry::{Gait, Link};

use super::chord::{ChainShape, ChordFit};
use super::fourier::{Twiddles, real_dft};
use super::spine::{FinMotion, Spine};
use super::{GaitError, check};
use crate::periodic;

/// Default bound on the spectral fit's error in the joint angles, rad.
pub const DEFAULT_TOLERANCE: f64 = 1e-12;

/// Smallest number of samples per period tried (doubled until the spectrum is resolved).
const MIN_SAMPLES: usize = 16;
/// Largest number of samples per period tried before giving up.
const MAX_SAMPLES: usize = 4096;
/// Grid points per kept harmonic (and at least [`MIN_GRID`]) for the extreme-value searches.
const GRID_PER_HARMONIC: usize = 16;
/// Smallest grid for the extreme-value searches.
const MIN_GRID: usize = 64;
/// Step of the scan for [`theta0_for_tip_excursion`], rad (1°).
const THETA0_SCAN_STEP: f64 = std::f64::consts::PI / 180.0;
/// Largest fin amplitude scanned by [`theta0_for_tip_excursion`], rad (89°).
const THETA0_SCAN_MAX: f64 = 89.0 * std::f64::consts::PI / 180.0;

/// Error bounds of the truncated Fourier series against the exact chord-fit solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruncationBound {
    /// Bound on `|q_series − q_exact|` over all joints and times, rad: the larger of
    /// [`spectral_tail`](Self::spectral_tail) and [`measured`](Self::measured).
    pub position: f64,
    /// Bound on the joint-rate error, rad/s: `max_i Σ_(n>H) nω |c_(i,n)|`.
    pub velocity: f64,
    /// Bound on the joint-acceleration error, rad/s²: `max_i Σ_(n>H) (nω)² |c_(i,n)|`.
    pub acceleration: f64,
    /// Sum of the discarded coefficient magnitudes `max_i Σ_(H<n≤M/2) |c_(i,n)|`, rad
    /// (includes the rounding floor of the samples, so it over-estimates the true tail).
    pub spectral_tail: f64,
    /// Largest error measured against exact solutions at the `M` mid-sample instants
    /// `(j + ½)T/M`, where a trigonometric interpolant is least accurate, rad.
    pub measured: f64,
}

/// Desired joint state at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Relative joint angles `q_1..q_N`, rad.
    pub q: Vec<f64>,
    /// Joint rates `q̇`, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations `q̈`, rad/s².
    pub qdd: Vec<f64>,
}

/// Desired relative joint trajectories of the chain swimming Barrett's gait, as truncated
/// Fourier series fitted to the exact chord-fit solution.
///
/// **Method.** The exact relative angles `q_i(t)` ([`ChordFit`]) are sampled at `M` equally
/// spaced instants of one period; their real DFT gives the Fourier coefficients
/// `q_i(t) = A_0 + Σ_n [A_n cos(nωt) + B_n sin(nωt)]`. `M` is doubled (16 … 4096) until the
/// upper quarter of the spectrum (`M/4 < n ≤ M/2`) sums to at most `tolerance/8` on every joint:
/// the angles are analytic and periodic, so their coefficients decay geometrically and aliasing
/// onto the kept harmonics is then negligible. The series is truncated at the smallest `H`
/// whose discarded tail sums to at most `tolerance/4`, and validated against exact solutions at
/// the `M` mid-sample instants. `q`, `q̇`, `q̈` are then evaluated analytically from the series,
/// so they are exactly consistent, smooth and `T`-periodic. By the symmetry
/// `y(x, t+T/2) = −y(x,t)`, `θ_tail(t+T/2) = −θ_tail(t)` only odd harmonics are non-zero.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTrajectory {
    fit: ChordFit,
    speed: f64,
    body_length: f64,
    harmonics: usize,
    samples: usize,
    /// Per joint, `2H + 1` numbers: `[A_0, A_1, B_1, …, A_H, B_H]` (rad).
    coefficients: Vec<f64>,
    bound: TruncationBound,
    amplitudes: Vec<f64>,
}

impl JointTrajectory {
    /// Fits the trajectories of a chain of `links` swimming `gait`, to [`DEFAULT_TOLERANCE`].
    pub fn from_gait(links: &[Link], gait: &Gait) -> Result<Self, GaitError> {
        Self::with_tolerance(links, gait, DEFAULT_TOLERANCE)
    }

    /// Fits the trajectories with the joint-angle error bound `tolerance` (rad, ≥ 1e-15 or so:
    /// below the rounding floor of the exact solution the fit reports
    /// [`GaitError::SpectralFit`]).
    pub fn with_tolerance(links: &[Link], gait: &Gait, tolerance: f64) -> Result<Self, GaitError> {
        let tolerance = check("tolerance", tolerance, "positive (rad)", |v| v > 0.0)?;
        let speed = check("speed", gait.speed, "non-negative (m/s)", |v| v >= 0.0)?;
        let body_length = check("body_length", gait.body_length, "positive (m)", |v| v > 0.0)?;
        let fit = ChordFit::new(links, gait)?;
        let n = fit.joints();
        let period = fit.spine().period();
        let omega = fit.spine().angular_frequency();

        let mut m = MIN_SAMPLES;
        let (spectra, magnitudes) = loop {
            let twiddles = Twiddles::new(m);
            let mut columns = vec![vec![0.0; m]; n];
            let mut q = vec![0.0; n];
            for j in 0..m {
                fit.relative_into(j as f64 * period / m as f64, &mut q)?;
                for (column, &value) in columns.iter_mut().zip(&q) {
                    column[j] = value;
                }
            }
            let spectra: Vec<(Vec<f64>, Vec<f64>)> =
                columns.iter().map(|c| real_dft(c, &twiddles)).collect();
            let magnitudes: Vec<Vec<f64>> = spectra
                .iter()
                .map(|(a, b)| a.iter().zip(b).map(|(a, b)| a.hypot(*b)).collect())
                .collect();
            let upper = magnitudes
                .iter()
                .map(|c| c[m / 4 + 1..].iter().sum::<f64>())
                .fold(0.0, f64::max);
            if upper <= tolerance / 8.0 {
                break (spectra, magnitudes);
            }
            if m >= MAX_SAMPLES {
                return Err(GaitError::SpectralFit {
                    achieved: upper,
                    tolerance,
                    samples: m,
                });
            }
            m *= 2;
        };
        let tail_from = |h: usize, weight: &dyn Fn(usize) -> f64| {
            magnitudes
                .iter()
                .map(|c| {
                    c.iter()
                        .enumerate()
                        .skip(h + 1)
                        .map(|(k, v)| weight(k) * v)
                        .sum::<f64>()
                })
                .fold(0.0, f64::max)
        };
        let harmonics = (0..=m / 4)
            .find(|&h| tail_from(h, &|_| 1.0) <= tolerance / 4.0)
            .unwrap_or(m / 4);
        let mut coefficients = Vec::with_capacity(n * (2 * harmonics + 1));
        for (a, b) in &spectra {
            coefficients.push(a[0]);
            for k in 1..=harmonics {
                coefficients.push(a[k]);
                coefficients.push(b[k]);
            }
        }
        let mut trajectory = Self {
            fit,
            speed,
            body_length,
            harmonics,
            samples: m,
            coefficients,
            bound: TruncationBound {
                position: 0.0,
                velocity: tail_from(harmonics, &|k| k as f64 * omega),
                acceleration: tail_from(harmonics, &|k| (k as f64 * omega).powi(2)),
                spectral_tail: tail_from(harmonics, &|_| 1.0),
                measured: 0.0,
            },
            amplitudes: Vec::new(),
        };

        let mut exact = vec![0.0; n];
        let mut measured: f64 = 0.0;
        for j in 0..m {
            let t = (j as f64 + 0.5) * period / m as f64;
            trajectory.fit.relative_into(t, &mut exact)?;
            for (i, &e) in exact.iter().enumerate() {
                measured = measured.max((trajectory.angle(i, t) - e).abs());
            }
        }
        trajectory.bound.measured = measured;
        trajectory.bound.position = measured.max(trajectory.bound.spectral_tail);
        if trajectory.bound.position > tolerance {
            return Err(GaitError::SpectralFit {
                achieved: trajectory.bound.position,
                tolerance,
                samples: m,
            });
        }
        trajectory.amplitudes = (0..n)
            .map(|i| {
                let (lo, hi) =
                    periodic::range(period, trajectory.grid(), |t| trajectory.angle(i, t));
                hi.max(-lo)
            })
            .collect();
        Ok(trajectory)
    }

    fn grid(&self) -> usize {
        (GRID_PER_HARMONIC * self.harmonics).max(MIN_GRID)
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.fit.joints()
    }

    /// Period of the gait `T = 1/f`, s.
    pub fn period(&self) -> f64 {
        self.fit.spine().period()
    }

    /// Number of harmonics `H` kept in every joint's series.
    pub fn harmonics(&self) -> usize {
        self.harmonics
    }

    /// Number of samples per period `M` the series was fitted to.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Error bounds of the series against the exact chord fit (rad, rad/s, rad/s²).
    pub fn truncation_error_bound(&self) -> TruncationBound {
        self.bound
    }

    /// Fourier coefficients of joint `joint` (0-based), rad:
    /// `[A_0, A_1, B_1, …, A_H, B_H]` with `q(t) = A_0 + Σ_n A_n cos(nωt) + B_n sin(nωt)`.
    pub fn coefficients(&self, joint: usize) -> Result<&[f64], GaitError> {
        let n = self.joints();
        if joint >= n {
            return Err(GaitError::JointIndex {
                index: joint,
                joints: n,
            });
        }
        let width = 2 * self.harmonics + 1;
        Ok(&self.coefficients[joint * width..(joint + 1) * width])
    }

    /// Peak `|q_i|` over a period for each joint, rad (from the series, to its bound).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// Forward swimming speed `U`, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Body length used to express excursions in body lengths, m.
    pub fn body_length(&self) -> f64 {
        self.body_length
    }

    /// The exact chord fit the series approximates.
    pub fn chord_fit(&self) -> &ChordFit {
        &self.fit
    }

    /// The spine wave.
    pub fn spine(&self) -> &Spine {
        self.fit.spine()
    }

    /// The fin's prescribed motion.
    pub fn fin(&self) -> &FinMotion {
        self.fit.fin()
    }

    /// Exact joint positions and absolute angles at time `t` (s) (for plotting the tail's shape,
    /// thesis Fig. 2-2).
    pub fn shape(&self, t: f64) -> Result<ChainShape, GaitError> {
        self.fit.shape(t)
    }

    /// Desired `q`, `q̇`, `q̈` at time `t` (s), rad, rad/s, rad/s².
    pub fn eval(&self, t: f64) -> Result<JointState, GaitError> {
        let n = self.joints();
        let mut state = JointState {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        };
        self.eval_into(t, &mut state.q, &mut state.qd, &mut state.qdd)?;
        Ok(state)
    }

    /// Desired `q` (rad), `q̇` (rad/s), `q̈` (rad/s²) at time `t` (s) written into the
    /// caller's buffers (each of length N); does not allocate.
    pub fn eval_into(
        &self,
        t: f64,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), GaitError> {
        if !t.is_finite() {
            return Err(GaitError::InvalidTime(t));
        }
        let n = self.joints();
        for len in [q.len(), qd.len(), qdd.len()] {
            if len != n {
                return Err(GaitError::BufferLength {
                    expected: n,
                    found: len,
                });
            }
        }
        let width = 2 * self.harmonics + 1;
        let phase = self.fit.spine().time_phase(t);
        let omega = self.fit.spine().angular_frequency();
        for i in 0..n {
            q[i] = self.coefficients[i * width];
            qd[i] = 0.0;
            qdd[i] = 0.0;
        }
        for h in 1..=self.harmonics {
            let (s, c) = (h as f64 * phase).sin_cos();
            let rate = h as f64 * omega;
            for i in 0..n {
                let a = self.coefficients[i * width + 2 * h - 1];
                let b = self.coefficients[i * width + 2 * h];
                let v = a * c + b * s;
                q[i] += v;
                qd[i] += rate * (b * c - a * s);
                qdd[i] -= rate * rate * v;
            }
        }
        Ok(())
    }

    /// `q_i(t)` from the series (no validation; `i < N`, `t` finite).
    fn angle(&self, i: usize, t: f64) -> f64 {
        let width = 2 * self.harmonics + 1;
        let c = &self.coefficients[i * width..(i + 1) * width];
        let phase = self.fit.spine().time_phase(t);
        (1..=self.harmonics).fold(c[0], |acc, h| {
            let (s, co) = (h as f64 * phase).sin_cos();
            acc + c[2 * h - 1] * co + c[2 * h] * s
        })
    }

    /// Lateral position of the fin pivot (joint N) from the series, m:
    /// `Σ_(k<N) l_k sin θ_k(t)`.
    fn pivot_lateral(&self, t: f64) -> f64 {
        let lengths = self.fit.lengths();
        let mut theta = 0.0;
        let mut y = 0.0;
        for (i, l) in lengths[..lengths.len() - 1].iter().enumerate() {
            theta += self.angle(i, t);
            y += l * theta.sin();
        }
        y
    }

    /// Peak-to-peak lateral excursion of the fin tip, body lengths, for the fin amplitude
    /// `theta0` (rad) with this gait's fin phase.
    fn tip_excursion_for(&self, theta0: f64) -> f64 {
        let phase = self.fit.fin().phase();
        let l = self.fit.lengths()[self.joints() - 1];
        let (lo, hi) = periodic::range(self.period(), self.grid(), |t| {
            let fin_angle = theta0 * (self.fit.spine().time_phase(t) + phase).sin();
            self.pivot_lateral(t) + l * fin_angle.sin()
        });
        (hi - lo) / self.body_length
    }

    /// Peak-to-peak lateral excursion of the linkage's fin tip over a period (pivot from the
    /// chord fit, rigid fin at `θ_tail`), body lengths. Table 2.1's `A_tip` is 0.115.
    pub fn tip_excursion(&self) -> f64 {
        self.tip_excursion_for(self.fit.fin().amplitude())
    }

    /// Peak-to-peak excursion `2|a(x_tip)|` of the *spine wave* at the straight-tail tip station
    /// `x_tip = l_1 + … + l_N`, body lengths (docs/model.md §3: 0.1135 for the VCUUV).
    pub fn spine_tip_excursion(&self) -> f64 {
        self.fit.spine().peak_to_peak(self.fit.tip()) / self.body_length
    }

    /// Angle of attack of the caudal fin at its pivot at time `t` (s), rad:
    /// `α(t) = atan(ḣ/U) + θ_tail(t)`, with `ḣ = ∂y/∂t(x_p, t)` the heave rate of the spine at
    /// the pivot station (the reference docs/model.md uses for the fin phase; the chord-fit pivot
    /// differs from it by O(slope²)).
    ///
    /// **Signs.** The water meets the pivot at the angle `−atan(ḣ/U)` from `+x` (it streams
    /// aft at `U` and laterally at `−ḣ` relative to the pivot); `α` is the fin's absolute angle
    /// minus that inflow angle. This is docs/model.md's `atan(ḣ/U) − θ` with `θ = −θ_tail` the
    /// flapping-foil nose-up pitch. `α` has the sign of `ḣ` when the fin feathers less than
    /// the inflow (the fin does work on the water at its pivot); the opposite sign means the
    /// fin is over-feathered there. With `U = 0`, `atan(ḣ/U)` is taken as `±π/2` (`atan2`).
    pub fn angle_of_attack(&self, t: f64) -> Result<f64, GaitError> {
        if !t.is_finite() {
            return Err(GaitError::InvalidTime(t));
        }
        Ok(self.alpha(t))
    }

    fn alpha(&self, t: f64) -> f64 {
        let heave_rate = self.fit.spine().kinematics(self.fit.pivot(), t).dy_dt;
        heave_rate.atan2(self.speed) + self.fit.fin().angle(t)
    }

    /// Largest `|α(t)|` over a period, rad (Table 2.1 lists `α_max = 16.2°`).
    pub fn max_angle_of_attack(&self) -> f64 {
        let (lo, hi) = periodic::range(self.period(), self.grid(), |t| self.alpha(t));
        hi.max(-lo)
    }
}

/// The fin amplitude `θ0` (rad) on the *feathering branch* (`θ0·sin ψ < 0`: the fin angle is
/// anti-correlated with the pivot's heave rate, as the body wave's own slope is) for which the
/// rigid fin's tip has the peak-to-peak excursion `target` (body lengths); `gait.theta0` is
/// ignored, every other field is used.
///
/// The excursion is found on a 1° scan of `|θ0|` in `[0°, 89°]` and refined by bisection at
/// the first upward crossing of `target`, to machine precision. For the VCUUV at 1.0 Hz,
/// Table 2.1's `A_tip = 0.115` gives `θ0 ≈ −0.300 rad` (−17.19°).
pub fn theta0_for_tip_excursion(
    links: &[Link],
    gait: &Gait,
    target: f64,
) -> Result<f64, GaitError> {
    let target = check("target", target, "positive (body lengths)", |v| v > 0.0)?;
    let mut base = gait.clone();
    base.theta0 = 0.0;
    let trajectory = JointTrajectory::from_gait(links, &base)?;
    let sign = if gait.psi.sin() > 0.0 { -1.0 } else { 1.0 };
    let excursion = |u: f64| trajectory.tip_excursion_for(sign * u);
    let steps = (THETA0_SCAN_MAX / THETA0_SCAN_STEP).round() as usize;
    let mut previous = excursion(0.0);
    let (mut reachable_min, mut reachable_max) = (previous, previous);
    for j in 1..=steps {
        let u = j as f64 * THETA0_SCAN_STEP;
        let current = excursion(u);
        reachable_min = reachable_min.min(current);
        reachable_max = reachable_max.max(current);
        if previous < target && current >= target {
            let (mut lo, mut hi) = (u - THETA0_SCAN_STEP, u);
            while hi - lo > 2.0 * f64::EPSILON * hi {
                let mid = 0.5 * (lo + hi);
                if excursion(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok(sign * 0.5 * (lo + hi));
        }
        previous = current;
    }
    Err(GaitError::TipExcursionUnreachable {
        target,
        max_amplitude: THETA0_SCAN_MAX,
        reachable_min,
        reachable_max,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::fixtures::{IN, THETA0, gait, links};
    use std::f64::consts::{PI, TAU};

    fn vcuuv() -> JointTrajectory {
        JointTrajectory::from_gait(&links(), &gait(THETA0)).unwrap()
    }

    /// Exact relative angles from the chord fit.
    fn exact(trajectory: &JointTrajectory, t: f64) -> Vec<f64> {
        trajectory.shape(t).unwrap().relative_angles()
    }

    /// Instants spread irrationally over several periods, none on the sample grid.
    fn off_grid_instants(count: usize) -> impl Iterator<Item = f64> {
        let golden = 0.5 * (5f64.sqrt() - 1.0);
        (0..count).map(move |j| 0.0123 + 2.7 * (j as f64 * golden).fract())
    }

    #[test]
    fn series_matches_exact_chord_fit_at_off_grid_instants() {
        let trajectory = vcuuv();
        let bound = trajectory.truncation_error_bound();
        assert!(bound.position <= DEFAULT_TOLERANCE);
        assert!(bound.position >= bound.measured && bound.position >= bound.spectral_tail);
        assert!(trajectory.harmonics() <= trajectory.samples() / 4);
        let mut worst: f64 = 0.0;
        for t in off_grid_instants(203) {
            let q = trajectory.eval(t).unwrap().q;
            for (a, b) in q.iter().zip(exact(&trajectory, t)) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst <= bound.position, "{worst} > {}", bound.position);
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // the stencils index five sample vectors per joint
    fn rates_and_accelerations_match_finite_differences() {
        // Five-point stencils: f' ≈ [f(t−2h) − 8f(t−h) + 8f(t+h) − f(t+2h)]/(12h), error
        // h⁴|f⁽⁵⁾|/30 + 1.5δ/h; f'' ≈ [−f(t−2h) + 16f(t−h) − 30f + 16f(t+h) − f(t+2h)]/(12h²),
        // error h⁴|f⁽⁶⁾|/90 + 5.3δ/h². δ is the evaluation noise: 1e-16 rad for both the series
        // and the exact chord fit (Newton to machine precision). The derivative sizes are
        // bounded by Σ_n (nω)^m |c_n| over the fitted spectrum; with h = 2e-3 s the truncation
        // terms dominate and are computed below, and the tolerances are twice the sum.
        let trajectory = vcuuv();
        let omega = trajectory.spine().angular_frequency();
        let derivative_bound = |joint: usize, order: i32| {
            let c = trajectory.coefficients(joint).unwrap();
            (1..=trajectory.harmonics())
                .map(|h| (h as f64 * omega).powi(order) * c[2 * h - 1].hypot(c[2 * h]))
                .sum::<f64>()
        };
        let h: f64 = 2e-3;
        let delta = 1e-16;
        for t in off_grid_instants(23) {
            let state = trajectory.eval(t).unwrap();
            let series = |s: f64| trajectory.eval(s).unwrap().q;
            let exact = |s: f64| exact(&trajectory, s);
            for f in [&series as &dyn Fn(f64) -> Vec<f64>, &exact] {
                let v: Vec<Vec<f64>> = (-2..=2).map(|k| f(t + k as f64 * h)).collect();
                for i in 0..trajectory.joints() {
                    let d1 = (v[0][i] - 8.0 * v[1][i] + 8.0 * v[3][i] - v[4][i]) / (12.0 * h);
                    let d2 = (-v[0][i] + 16.0 * v[1][i] - 30.0 * v[2][i] + 16.0 * v[3][i]
                        - v[4][i])
                        / (12.0 * h * h);
                    let tol1 = 2.0 * (h.powi(4) * derivative_bound(i, 5) / 30.0 + 1.5 * delta / h);
                    let tol2 =
                        2.0 * (h.powi(4) * derivative_bound(i, 6) / 90.0 + 5.3 * delta / (h * h));
                    let b = trajectory.truncation_error_bound();
                    assert!(
                        (state.qd[i] - d1).abs() <= tol1 + b.velocity,
                        "joint {i} t {t}: {} vs {d1} (tol {tol1})",
                        state.qd[i]
                    );
                    assert!(
                        (state.qdd[i] - d2).abs() <= tol2 + b.acceleration,
                        "joint {i} t {t}: {} vs {d2} (tol {tol2})",
                        state.qdd[i]
                    );
                }
            }
        }
    }

    #[test]
    fn trajectory_is_periodic_and_odd_under_half_period_shift() {
        // Periodicity: the phase 2π·frac(f·t) of t + 5T differs from that of t by rounding of
        // t + 5 (1e-15 s), i.e. ≲ 1e-14 in q̈. Half-period antisymmetry follows from
        // y(x, t + T/2) = −y(x, t) and θ_tail(t + T/2) = −θ_tail(t); the series inherits it
        // to twice its bound.
        let trajectory = vcuuv();
        let period = trajectory.period();
        let b = trajectory.truncation_error_bound();
        for t in off_grid_instants(17) {
            let s0 = trajectory.eval(t).unwrap();
            let s1 = trajectory.eval(t + 5.0 * period).unwrap();
            let s2 = trajectory.eval(t + 0.5 * period).unwrap();
            for i in 0..trajectory.joints() {
                assert!((s0.q[i] - s1.q[i]).abs() < 1e-14);
                assert!((s0.qd[i] - s1.qd[i]).abs() < 1e-13);
                assert!((s0.qdd[i] - s1.qdd[i]).abs() < 1e-12);
                assert!((s0.q[i] + s2.q[i]).abs() <= 2.0 * b.position);
                assert!((s0.qd[i] + s2.qd[i]).abs() <= 2.0 * b.velocity + 1e-14);
            }
        }
        // Hence the even harmonics vanish (to the DFT's rounding, ~1e-17 per coefficient).
        for i in 0..trajectory.joints() {
            let c = trajectory.coefficients(i).unwrap();
            assert!(c[0].abs() < 1e-15);
            for h in (2..=trajectory.harmonics()).step_by(2) {
                assert!(c[2 * h - 1].abs() < 1e-15 && c[2 * h].abs() < 1e-15);
            }
        }
    }

    #[test]
    fn vcuuv_joint_amplitudes_match_model() {
        // docs/model.md §3: "chord-fitting links to this wave gives relative joint amplitudes of
        // roughly 1.5°, 3.7°, 6.2°" for joints 1–3 (quoted to 0.1° as "roughly": ±0.1°).
        let trajectory = vcuuv();
        let amplitudes: Vec<f64> = trajectory
            .amplitudes()
            .iter()
            .map(|a| a.to_degrees())
            .collect();
        for (a, expected) in amplitudes.iter().zip([1.5, 3.7, 6.2]) {
            assert!((a - expected).abs() <= 0.1, "{amplitudes:?}");
        }
        // Independent small-angle estimate: straight-tail stations x_k, chord angles
        // θ_k ≈ (y(x_(k+1)) − y(x_k))/l_k as phasors, q_k = θ_k − θ_(k−1). The exact fit differs
        // by O(S²) relative, S the slope bound: allow S²/2.
        let spine = trajectory.spine();
        let k = spine.wavenumber();
        let stations = [0.0, 11.45 * IN, 22.65 * IN, 32.98 * IN];
        let phasor = |x: f64| {
            (
                spine.amplitude(x) * (k * x).cos(),
                spine.amplitude(x) * (k * x).sin(),
            )
        };
        let mut previous = (0.0, 0.0);
        let s = spine.slope_bound(32.98 * IN);
        for j in 0..3 {
            let (a, b) = (phasor(stations[j]), phasor(stations[j + 1]));
            let l = stations[j + 1] - stations[j];
            let theta = ((b.0 - a.0) / l, (b.1 - a.1) / l);
            let q = (theta.0 - previous.0).hypot(theta.1 - previous.1);
            previous = theta;
            let exact = trajectory.amplitudes()[j];
            assert!(
                (exact - q).abs() <= 0.5 * s * s * q,
                "joint {j}: {exact} vs {q}"
            );
        }
    }

    #[test]
    fn amplitudes_are_the_peaks_of_the_exact_solution() {
        // Dense sampling (4000 instants) of the exact fit approaches the peak from below by at
        // most ½|q̈|δt² ≤ ½·(ω²·0.3)·(1.25e-4)² ≈ 1e-7 rad.
        let trajectory = vcuuv();
        let mut peaks = vec![0.0f64; 4];
        for j in 0..4000 {
            for (p, q) in peaks.iter_mut().zip(exact(&trajectory, j as f64 / 4000.0)) {
                *p = p.max(q.abs());
            }
        }
        for (a, p) in trajectory.amplitudes().iter().zip(&peaks) {
            assert!(*a >= p - 1e-12 && a - p < 1e-6, "{a} {p}");
        }
    }

    #[test]
    fn angle_of_attack_closed_forms() {
        let l = links();
        let pivot = 32.98 * IN;
        // θ0 = 0: α = atan(ḣ/U), ḣ = ω a(x_p) cos(…), so α_max = atan(ω a(x_p)/U) and α has
        // the sign of ḣ.
        let g = gait(0.0);
        let trajectory = JointTrajectory::from_gait(&l, &g).unwrap();
        let spine = trajectory.spine();
        let heave_rate = spine.angular_frequency() * spine.amplitude(pivot);
        let expected = (heave_rate / g.speed).atan();
        assert!((trajectory.max_angle_of_attack() - expected).abs() < 1e-13);
        for t in off_grid_instants(11) {
            let hdot = spine.kinematics(pivot, t).dy_dt;
            assert!(trajectory.angle_of_attack(t).unwrap() * hdot >= 0.0);
        }
        // ψ = 90°: when the heave rate peaks the fin is at +θ0, so α = atan(ω a(x_p)/U) + θ0.
        let mut g = gait(0.1);
        g.psi = PI / 2.0;
        let trajectory = JointTrajectory::from_gait(&l, &g).unwrap();
        let k = trajectory.spine().wavenumber();
        // ḣ = ω a(x_p) cos(ωt + π − k x_p) peaks where ωt = k x_p − π (mod 2π).
        let t_peak = (k * pivot - PI).rem_euclid(TAU) / trajectory.spine().angular_frequency();
        let alpha = trajectory.angle_of_attack(t_peak).unwrap();
        assert!((alpha - (expected + 0.1)).abs() < 1e-12, "{alpha}");
    }

    #[test]
    fn recommended_theta0_reproduces_table_2_1_tip() {
        // Table 2.1: peak-to-peak caudal fin tip amplitude A_tip = 0.115 body lengths. The
        // excursion is checked by brute force on the exact linkage: 20000 instants resolve the
        // extremes to ½|ÿ_tip|δt² ≈ ½·(ω²·0.063 m)·(5e-5 s)² ≈ 3e-9 m, i.e. 1.5e-9 body lengths.
        let l = links();
        let theta0 = theta0_for_tip_excursion(&l, &gait(0.0), 0.115).unwrap();
        assert!(theta0 < 0.0, "feathering branch for ψ = 85°");
        let trajectory = JointTrajectory::from_gait(&l, &gait(theta0)).unwrap();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..20000 {
            let y = trajectory.shape(j as f64 / 20000.0).unwrap().points[4][1];
            lo = lo.min(y);
            hi = hi.max(y);
        }
        let excursion = (hi - lo) / trajectory.body_length();
        assert!((excursion - 0.115).abs() < 1e-8, "{excursion}");
        assert!((trajectory.tip_excursion() - 0.115).abs() < 1e-12);
        // The test fixture is this value rounded to 4 decimals.
        assert!((theta0 - THETA0).abs() < 5e-5, "{theta0}");
        println!(
            "theta0 = {theta0} rad ({:.3}°), amplitudes = {:?}°, alpha_max = {:.3}°, \
             harmonics = {}, samples = {}, bound = {:?}",
            theta0.to_degrees(),
            trajectory
                .amplitudes()
                .iter()
                .map(|a| a.to_degrees())
                .collect::<Vec<_>>(),
            trajectory.max_angle_of_attack().to_degrees(),
            trajectory.harmonics(),
            trajectory.samples(),
            trajectory.truncation_error_bound(),
        );
    }

    #[test]
    fn spine_tip_excursion_is_two_amplitudes() {
        let trajectory = vcuuv();
        let expected = 2.0 * trajectory.spine().amplitude(48.48 * IN) / (86.0 * IN);
        assert!((trajectory.spine_tip_excursion() - expected).abs() < 1e-15);
    }

    #[test]
    fn bad_queries_are_errors_not_panics() {
        let trajectory = vcuuv();
        assert!(matches!(
            trajectory.eval(f64::NAN),
            Err(GaitError::InvalidTime(_))
        ));
        assert!(matches!(
            trajectory.angle_of_attack(f64::INFINITY),
            Err(GaitError::InvalidTime(_))
        ));
        let (mut q, mut qd, mut qdd) = ([0.0; 4], [0.0; 3], [0.0; 4]);
        assert_eq!(
            trajectory.eval_into(0.0, &mut q, &mut qd, &mut qdd),
            Err(GaitError::BufferLength {
                expected: 4,
                found: 3
            })
        );
        assert!(matches!(
            trajectory.coefficients(4),
            Err(GaitError::JointIndex {
                index: 4,
                joints: 4
            })
        ));
        assert!(JointTrajectory::with_tolerance(&links(), &gait(THETA0), 0.0).is_err());
        let mut g = gait(THETA0);
        g.speed = -1.0;
        assert!(JointTrajectory::from_gait(&links(), &g).is_err());
        assert!(matches!(
            theta0_for_tip_excursion(&links(), &gait(0.0), 5.0),
            Err(GaitError::TipExcursionUnreachable { .. })
        ));
        // Below the rounding floor of the exact solution the fit refuses rather than lies.
        assert!(matches!(
            JointTrajectory::with_tolerance(&links(), &gait(THETA0), 1e-19),
            Err(GaitError::SpectralFit { .. })
        ));
    }

    #[test]
    fn still_gait_gives_zero_trajectory() {
        let mut g = gait(0.0);
        g.c1 = 0.0;
        g.c2 = 0.0;
        let trajectory = JointTrajectory::from_gait(&links(), &g).unwrap();
        assert_eq!(trajectory.harmonics(), 0);
        assert!(trajectory.amplitudes().iter().all(|&a| a == 0.0));
        assert_eq!(trajectory.eval(0.3).unwrap().qdd, vec![0.0; 4]);
    }
}
