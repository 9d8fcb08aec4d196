//! Exact chord fit of the links to the spine wave.

use geometry::{Gait, Link};

use super::spine::{FinMotion, Spine};
use super::{GaitError, link_lengths};

/// Largest number of safeguarded Newton steps per chord (the iteration converges
/// quadratically in a handful; the cap only turns a numerical surprise into an error).
const MAX_NEWTON_STEPS: usize = 100;

/// The shape of the chain at one instant: joint positions and absolute link angles.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainShape {
    /// Positions `(x, y)` in m of joints 1..N followed by the fin tip (N + 1 points), in the
    /// forebody frame (`x` aft of joint 1, `y` lateral). Joints 2..N lie on the spine.
    pub points: Vec<[f64; 2]>,
    /// Absolute link angles `θ_1..θ_N`, rad, from `+x` towards `+y`; `θ_N = θ_tail(t)`.
    pub angles: Vec<f64>,
}

impl ChainShape {
    /// Relative joint angles `q_i = θ_i − θ_(i−1)` (`θ_0 = 0`), rad.
    pub fn relative_angles(&self) -> Vec<f64> {
        let mut previous = 0.0;
        self.angles
            .iter()
            .map(|&theta| {
                let q = theta - previous;
                previous = theta;
                q
            })
            .collect()
    }
}

/// The exact (non-spectral) chord fit of an N-link chain to the gait at any instant.
///
/// Joint 1 is at the origin. For `k = 1..N−1`, joint `k+1` is the point `(X, y(X,t))` of the
/// spine at distance `l_k` from joint `k`, found by safeguarded Newton iteration on
/// `g(X) = (X − X_k)² + (y(X,t) − Y_k)² − l_k²` to machine precision. The fin (link N) is set
/// at the prescribed absolute angle `θ_tail(t)`.
///
/// **Existence and uniqueness.** `g(X_k) = −l_k² < 0` and `g(X_k + l_k) ≥ 0`, so a root always
/// exists in `(X_k, X_k + l_k]`: on a graph curve there is always a point at distance `l_k`.
/// What can fail is uniqueness (the chord could cut the curve several times). If the slope
/// bound `S = max |∂y/∂x|` over `0 ≤ x ≤ x_p` is below 1, the mean value theorem gives
/// `|y(X) − Y_k| ≤ S (X − X_k)` and hence `g'(X) = 2[(X − X_k) + (y − Y_k)∂y/∂x] ≥
/// 2(X − X_k)(1 − S²) > 0`: `g` is strictly increasing and the root is unique. The constructor
/// rejects gaits with `S ≥ 1` ([`GaitError::SpineTooSteep`]); since every joint then lies in
/// `[0, x_p]`, the bound covers all solves at all times, and the angles are analytic in `t`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChordFit {
    spine: Spine,
    fin: FinMotion,
    lengths: Vec<f64>,
    pivot: f64,
}

impl ChordFit {
    /// The chord fit of a chain of `links` (only their lengths are used) to `gait`.
    pub fn new(links: &[Link], gait: &Gait) -> Result<Self, GaitError> {
        let lengths = link_lengths(links)?;
        let spine = Spine::new(gait)?;
        let pivot: f64 = lengths[..lengths.len() - 1].iter().sum();
        if lengths.len() > 1 {
            let slope_bound = spine.slope_bound(pivot);
            if slope_bound >= 1.0 {
                return Err(GaitError::SpineTooSteep { slope_bound });
            }
        }
        let fin = FinMotion::new(gait, pivot)?;
        Ok(Self {
            spine,
            fin,
            lengths,
            pivot,
        })
    }

    /// The spine wave the links are fitted to.
    pub fn spine(&self) -> &Spine {
        &self.spine
    }

    /// The prescribed fin motion.
    pub fn fin(&self) -> &FinMotion {
        &self.fin
    }

    /// Link lengths `l_1..l_N`, m.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Number of joints (= links) N.
    pub fn joints(&self) -> usize {
        self.lengths.len()
    }

    /// Fin pivot station `x_p = l_1 + … + l_(N−1)` along the straight tail, m.
    pub fn pivot(&self) -> f64 {
        self.pivot
    }

    /// Straight-tail length `l_1 + … + l_N` (the tip station), m.
    pub fn tip(&self) -> f64 {
        self.pivot + self.lengths[self.lengths.len() - 1]
    }

    /// The exact chain shape at time `t` (s).
    pub fn shape(&self, t: f64) -> Result<ChainShape, GaitError> {
        let n = self.joints();
        let mut angles = vec![0.0; n];
        let mut points = Vec::with_capacity(n + 1);
        points.push([0.0, 0.0]);
        let (mut x, mut y) = (0.0, 0.0);
        for (k, angle) in angles.iter_mut().enumerate().take(n - 1) {
            let (nx, ny) = self.solve_chord(k, x, y, t)?;
            *angle = (ny - y).atan2(nx - x);
            (x, y) = (nx, ny);
            points.push([x, y]);
        }
        angles[n - 1] = self.fin.angle(t);
        let l = self.lengths[n - 1];
        let (s, c) = angles[n - 1].sin_cos();
        points.push([x + l * c, y + l * s]);
        Ok(ChainShape { points, angles })
    }

    /// Absolute angles `θ_1..θ_N` at time `t` (s), rad, written into `out` (length N).
    pub(crate) fn angles_into(&self, t: f64, out: &mut [f64]) -> Result<(), GaitError> {
        let n = self.joints();
        let (mut x, mut y) = (0.0, 0.0);
        for (k, angle) in out.iter_mut().enumerate().take(n - 1) {
            let (nx, ny) = self.solve_chord(k, x, y, t)?;
            *angle = (ny - y).atan2(nx - x);
            (x, y) = (nx, ny);
        }
        out[n - 1] = self.fin.angle(t);
        Ok(())
    }

    /// Relative angles `q_1..q_N` at time `t` (s), rad, written into `out` (length N).
    pub(crate) fn relative_into(&self, t: f64, out: &mut [f64]) -> Result<(), GaitError> {
        self.angles_into(t, out)?;
        for i in (1..out.len()).rev() {
            out[i] -= out[i - 1];
        }
        Ok(())
    }

    /// Joint `k+2` (0-based link `k`) on the spine at distance `l_k` from `(xk, yk)` at time `t`.
    fn solve_chord(&self, k: usize, xk: f64, yk: f64, t: f64) -> Result<(f64, f64), GaitError> {
        if !t.is_finite() {
            return Err(GaitError::InvalidTime(t));
        }
        let l = self.lengths[k];
        let g = |x: f64| {
            let p = self.spine.kinematics(x, t);
            let dx = x - xk;
            let dy = p.y - yk;
            // (dx² + dy² − l²) written as (dx − l)(dx + l) + dy² to keep its relative accuracy
            // when dy is small (dx ≈ l).
            ((dx - l) * (dx + l) + dy * dy, 2.0 * (dx + dy * p.dy_dx))
        };
        let (mut lo, mut hi) = (xk, xk + l);
        let mut x = hi;
        let (mut gx, mut dgx) = g(x);
        if gx == 0.0 {
            return Ok((x, self.spine.displacement(x, t)));
        }
        for _ in 0..MAX_NEWTON_STEPS {
            if gx > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let newton = x - gx / dgx;
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            let step = next - x;
            x = next;
            (gx, dgx) = g(x);
            if step.abs() <= 4.0 * f64::EPSILON * x.abs().max(l) || gx == 0.0 {
                return Ok((x, self.spine.displacement(x, t)));
            }
        }
        Err(GaitError::ChordFitDiverged {
            link: k + 1,
            time: t,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::fixtures::{IN, THETA0, gait, links};

    #[test]
    fn joints_lie_on_the_spine_at_link_length_spacing() {
        // The defining property of the chord fit, checked directly. Tolerances: positions are
        // O(1 m) so a few ulps (1e-15 m) is machine precision for both residuals.
        let fit = ChordFit::new(&links(), &gait(THETA0)).unwrap();
        for j in 0..37 {
            let t = 0.0271 * j as f64;
            let shape = fit.shape(t).unwrap();
            assert_eq!(shape.points.len(), 5);
            assert_eq!(shape.points[0], [0.0, 0.0]);
            for k in 0..4 {
                let [x0, y0] = shape.points[k];
                let [x1, y1] = shape.points[k + 1];
                let d = (x1 - x0).hypot(y1 - y0);
                assert!((d - fit.lengths()[k]).abs() < 2e-15, "link {k}: {d}");
                assert!(((y1 - y0).atan2(x1 - x0) - shape.angles[k]).abs() < 1e-15);
                if k < 3 {
                    assert!((y1 - fit.spine().displacement(x1, t)).abs() < 1e-15);
                    assert!(x1 > x0 && x1 <= x0 + fit.lengths()[k]);
                }
            }
            assert_eq!(shape.angles[3], fit.fin().angle(t));
        }
        assert!((fit.pivot() - 32.98 * IN).abs() < 1e-12);
        assert!((fit.tip() - 48.48 * IN).abs() < 1e-12);
    }

    #[test]
    fn relative_angles_difference_the_absolute_ones() {
        let fit = ChordFit::new(&links(), &gait(THETA0)).unwrap();
        let shape = fit.shape(0.3).unwrap();
        let q = shape.relative_angles();
        assert_eq!(q[0], shape.angles[0]);
        for (i, qi) in q.iter().enumerate().skip(1) {
            assert_eq!(*qi, shape.angles[i] - shape.angles[i - 1]);
        }
        let mut buffer = [0.0; 4];
        fit.relative_into(0.3, &mut buffer).unwrap();
        assert_eq!(buffer.to_vec(), q);
    }

    #[test]
    fn steep_spine_is_rejected() {
        // c2 ten times Table 2.1's: slope ≈ 2 at the pivot, the chord fit may be ambiguous.
        let mut g = gait(THETA0);
        g.c2 *= 10.0;
        assert!(matches!(
            ChordFit::new(&links(), &g),
            Err(GaitError::SpineTooSteep { slope_bound }) if slope_bound > 1.0
        ));
    }

    #[test]
    fn single_link_chain_is_the_fin_alone() {
        let fin_only = vec![links()[3]];
        let fit = ChordFit::new(&fin_only, &gait(THETA0)).unwrap();
        assert_eq!(fit.pivot(), 0.0);
        let shape = fit.shape(0.2).unwrap();
        assert_eq!(shape.angles, vec![fit.fin().angle(0.2)]);
    }

    #[test]
    fn bad_links_and_times_are_rejected() {
        assert_eq!(ChordFit::new(&[], &gait(THETA0)), Err(GaitError::NoLinks));
        let mut l = links();
        l[2].length = -1.0;
        assert!(matches!(
            ChordFit::new(&l, &gait(THETA0)),
            Err(GaitError::InvalidLinkLength { index: 3, .. })
        ));
        let fit = ChordFit::new(&links(), &gait(THETA0)).unwrap();
        assert!(matches!(
            fit.shape(f64::NAN),
            Err(GaitError::InvalidTime(_))
        ));
    }
}
