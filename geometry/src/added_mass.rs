//! Lighthill's added mass per unit length along the tail, and its per-link moments
//! (docs/model.md §5).
//!
//! The water a slice of the body carries with it, per unit length, is
//! m_a(x) = (π/4) ρ s(x)², s the dorso-ventral depth (the fin's span on the last link).
//! The discrete elongated-body model (block D) needs, for each link k with local
//! coordinate ξ ∈ [0, l_k] from its proximal joint, the moments ∫ ξⁿ m_a dξ (n = 0, 1, 2)
//! and the end values m_a(0), m_a(l_k).
//!
//! The depth is piecewise linear, so on each sub-interval between consecutive breakpoints
//! (the knots of the depth table and the link's two ends) ξⁿ m_a(ξ) is a polynomial of
//! degree ≤ 4. Each sub-interval is integrated with 3-point Gauss–Legendre quadrature,
//! which is exact for polynomials of degree ≤ 5: the moments are exact up to floating-point
//! rounding, with no discretization error.

use std::f64::consts::PI;

use crate::model::{DepthProfile, Vehicle};

pub use dynamics::Moments;

/// Abscissae of 3-point Gauss–Legendre quadrature on [−1, 1]: 0 and ±√(3/5).
const GAUSS_NODES: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
/// Weights of 3-point Gauss–Legendre quadrature on [−1, 1]: 5/9, 8/9, 5/9.
const GAUSS_WEIGHTS: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

/// What [`DepthProfile::depth`] does outside the knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outside {
    /// Hold the end depth ([`DepthProfile::depth_at`]): the added-mass moments of the links,
    /// the forebody and the free swimmer's sections.
    Clamp,
    /// Continue the end interval's line ([`DepthProfile::line_at`]): Lighthill's continuous
    /// EBT (`swim::lighthill`), whose body ends exactly at the knots it was validated
    /// against, so it differs from [`Outside::Clamp`] only at rounding-level overshoots.
    Extrapolate,
}

impl DepthProfile {
    /// Depth s(x), m, at `x` metres aft of joint 1, by linear interpolation between knots,
    /// held or continued outside them as `outside` says.
    ///
    /// The two are written in two rounding orders, each bit for bit what its callers have
    /// always computed: [`Outside::Clamp`] interpolates `s₀ + (s₁ − s₀)(x − x₀)/(x₁ − x₀)`,
    /// [`Outside::Extrapolate`] forms the interval's slope first, `s₀ + s'(x − x₀)`, because
    /// its caller needs that slope as well (the gradient of the added mass).
    #[must_use]
    pub fn depth(&self, x: f64, outside: Outside) -> f64 {
        match outside {
            Outside::Clamp => self.depth_at(x),
            Outside::Extrapolate => self.line_at(x).0,
        }
    }

    /// Index `i` of the knot interval `[x_i, x_(i+1)]` whose line gives the depth at `x`:
    /// the one with `x_i ≤ x < x_(i+1)`, the first before the knots and the last from the last
    /// knot on. Needs at least two knots (a validated profile has them).
    #[must_use]
    pub fn interval(&self, x: f64) -> usize {
        self.x
            .partition_point(|&knot| knot <= x)
            .saturating_sub(1)
            .min(self.x.len() - 2)
    }

    /// Depth `s(x)` (m) and its slope `s'(x)` (dimensionless) on the line of the knot interval
    /// [`DepthProfile::interval`] picks: linear interpolation inside the knots, the end
    /// intervals continued outside ([`Outside::Extrapolate`]). At a knot, the interval aft of
    /// it. Needs at least two knots.
    #[must_use]
    pub fn line_at(&self, x: f64) -> (f64, f64) {
        self.line_on(self.interval(x), x)
    }

    /// Depth (m) and slope at `x` on the line through knots `i` and `i + 1` (continued beyond
    /// them): `s_i + s'(x − x_i)`, `s' = (s_(i+1) − s_i)/(x_(i+1) − x_i)`. Needs `i + 1` to be
    /// a knot.
    #[must_use]
    pub fn line_on(&self, i: usize, x: f64) -> (f64, f64) {
        let slope = (self.s[i + 1] - self.s[i]) / (self.x[i + 1] - self.x[i]);
        (self.s[i] + slope * (x - self.x[i]), slope)
    }

    /// Depth s(x), m, at `x` metres aft of joint 1, by linear interpolation between knots
    /// ([`Outside::Clamp`]).
    ///
    /// Outside the table the end depth is held constant; a validated profile covers the
    /// whole tail, so this only matters for rounding-level overshoots at the tip. A NaN `x`
    /// gives NaN. A profile with no knots (which validation never produces) gives 0.
    #[must_use]
    pub fn depth_at(&self, x: f64) -> f64 {
        let n = self.x.len().min(self.s.len());
        if n == 0 || x.is_nan() {
            return if n == 0 { 0.0 } else { f64::NAN };
        }
        if x <= self.x[0] {
            return self.s[0];
        }
        if x >= self.x[n - 1] {
            return self.s[n - 1];
        }
        // x[0] < x < x[n-1], so 1 ≤ i ≤ n-1 and [x[i-1], x[i]] contains x.
        let i = self.x[..n].partition_point(|&k| k <= x);
        let (x0, x1, s0, s1) = (self.x[i - 1], self.x[i], self.s[i - 1], self.s[i]);
        s0 + (s1 - s0) * (x - x0) / (x1 - x0)
    }
}

impl Vehicle {
    /// Added mass per unit length m_a(x) = C_a (π/4) ρ s(x)², kg/m, at `x` metres aft of
    /// joint 1.
    #[must_use]
    pub fn added_mass_at(&self, x: f64) -> f64 {
        added_mass(self.added_mass_density(), self.depth.depth_at(x))
    }

    /// The density that strip theory's added mass is formed with, C_a ρ, kg/m³: the water's
    /// density times the added-mass coefficient (docs/model.md §14.3). Every added mass of
    /// the body (the links' moments, Lighthill's continuous model, the free swimmer's
    /// sections) is `(π/4) (C_a ρ) s²`; buoyancy and drag use the water's ρ.
    #[must_use]
    pub fn added_mass_density(&self) -> f64 {
        self.added_mass_coefficient * self.rho
    }

    /// Added-mass moments of every link, in link order, each in the link's own coordinate
    /// (see [`Moments`]): the file's stated `added_mass` moments when it has them, else
    /// computed exactly for the piecewise-linear depth profile.
    #[must_use]
    pub fn link_moments(&self) -> Vec<Moments> {
        if let Some(stated) = &self.added_mass {
            return stated.clone();
        }
        let mut joint = 0.0; // position of the link's proximal joint aft of joint 1, m
        self.links
            .iter()
            .map(|link| {
                let moments = self.moments_over(joint, joint + link.length);
                joint += link.length;
                moments
            })
            .collect()
    }

    /// Added-mass moments of the forebody, the part of the profile forward of joint 1 (from
    /// the nose, the first knot, to joint 1), in the coordinate ξ = −x measured *forward*
    /// from joint 1 (docs/model.md §11.2): m0 = ∫ m_a, m1 = ∫ ξ m_a, m2 = ∫ ξ² m_a over
    /// 0 ≤ ξ ≤ −x[0], `start` = m_a at joint 1 and `end` = m_a at the nose. `None` when the
    /// profile does not reach forward of joint 1. Exact for the piecewise-linear profile, as
    /// the link moments are.
    #[must_use]
    pub fn forebody_moments(&self) -> Option<Moments> {
        let nose = *self.depth.x.first()?;
        if nose >= 0.0 {
            return None;
        }
        let m = self.moments_over(nose, 0.0);
        // Over [nose, 0] in ξ' = x − nose: with ξ = −x = −nose − ξ' and l = −nose,
        // ∫ ξ m_a = l m0 − m1', ∫ ξ² m_a = l² m0 − 2 l m1' + m2'.
        let l = -nose;
        Some(Moments {
            m0: m.m0,
            m1: l * m.m0 - m.m1,
            m2: l * l * m.m0 - 2.0 * l * m.m1 + m.m2,
            start: m.end,
            end: m.start,
        })
    }

    /// Moments of m_a over [a, b] (m aft of joint 1), in the coordinate ξ = x − a.
    fn moments_over(&self, a: f64, b: f64) -> Moments {
        let mut breakpoints = vec![a];
        breakpoints.extend(self.depth.x.iter().copied().filter(|&k| a < k && k < b));
        breakpoints.push(b);
        let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
        for pair in breakpoints.windows(2) {
            let (p, q) = (pair[0], pair[1]);
            // s is linear on [p, q]: its values at the ends determine it.
            let (sp, sq) = (self.depth.depth_at(p), self.depth.depth_at(q));
            let (mid, half) = (0.5 * (p + q), 0.5 * (q - p));
            for (t, w) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
                let xi = mid + half * t - a;
                let s = 0.5 * (sp + sq) + 0.5 * (sq - sp) * t;
                let weighted = w * half * added_mass(self.added_mass_density(), s);
                m0 += weighted;
                m1 += weighted * xi;
                m2 += weighted * xi * xi;
            }
        }
        Moments {
            m0,
            m1,
            m2,
            start: self.added_mass_at(a),
            end: self.added_mass_at(b),
        }
    }
}

/// Two-dimensional added mass per unit length of a section, `m_a = (π/4) ρ s²`, kg/m, for
/// water density ρ (kg/m³) and section depth s (m): the one place this formula is written
/// (the link moments here, Lighthill's continuous EBT in `swim`, the free swimmer's sections
/// in `freeswim`).
#[must_use]
pub fn added_mass(rho: f64, s: f64) -> f64 {
    weighted_added_mass(1.0, rho, s)
}

/// `w · (π/4) ρ s²`: the added mass [`added_mass`] of a section of depth s (m) in water of
/// density ρ (kg/m³) times a quadrature weight `w` (m for a section's length, so kg),
/// multiplied in the order written (`w` first), so that a weight of 1 gives [`added_mass`]'s
/// bits exactly.
#[must_use]
pub fn weighted_added_mass(w: f64, rho: f64, s: f64) -> f64 {
    w * 0.25 * PI * rho * s * s
}

/// Gradient of [`added_mass`] along the body, `m_a' = (π/2) ρ s s'`, kg/m², for density ρ
/// (kg/m³), depth s (m) and depth slope s' (dimensionless).
#[must_use]
pub fn added_mass_gradient(rho: f64, s: f64, slope: f64) -> f64 {
    0.5 * PI * rho * s * slope
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Link;

    /// Relative difference |a − b| / |b|.
    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// A vehicle with the given link lengths, water density and depth table; the other
    /// fields are the VCUUV's and play no part in the added mass.
    fn vehicle(lengths: &[f64], rho: f64, x: Vec<f64>, s: Vec<f64>) -> Vehicle {
        let mut v = Vehicle::vcuuv();
        v.links = lengths
            .iter()
            .map(|&length| Link {
                mass: 1.0,
                inertia: 1.0,
                length,
                centroid: 0.5 * length,
                lateral_centroid: 0.0,
            })
            .collect();
        v.rho = rho;
        v.depth = DepthProfile { x, s };
        v.added_mass_coefficient = 1.0; // strip theory
        v.hydraulics = None;
        v.forebody = None;
        v
    }

    /// A forebody of constant depth s0 over [−l, 0]: m_a = c s0² constant, so in ξ = −x
    /// forward of joint 1, m0 = c s0² l, m1 = c s0² l²/2, m2 = c s0² l³/3 (as for a link);
    /// a profile that starts at joint 1 has no forebody.
    #[test]
    fn forebody_moments_are_taken_forward_of_joint_1() {
        let (rho, s0, l) = (1000.0, 0.2, 0.6);
        let v = vehicle(&[0.3], rho, vec![-l, 0.0, 0.3], vec![s0, s0, 0.1]);
        let ma = 0.25 * PI * rho * s0 * s0;
        let m = v.forebody_moments().unwrap();
        assert!(rel(m.m0, ma * l) < 1e-13);
        assert!(rel(m.m1, ma * l * l / 2.0) < 1e-13);
        assert!(rel(m.m2, ma * l.powi(3) / 3.0) < 1e-13);
        assert!(rel(m.start, ma) < 1e-13 && rel(m.end, ma) < 1e-13);
        // A linear taper to a point at the nose, s = s0 (1 − ξ/l): with t = ξ/l,
        // m_a = c s0² (1 − t)², so m0 = c s0² l/3, m1 = c s0² l² ∫ t(1 − t)² dt = c s0² l²/12,
        // m2 = c s0² l³ ∫ t²(1 − t)² dt = c s0² l³/30, and end (the nose) = 0.
        let v = vehicle(&[0.3], rho, vec![-l, 0.0, 0.3], vec![0.0, s0, 0.1]);
        let m = v.forebody_moments().unwrap();
        assert!(rel(m.m0, ma * l / 3.0) < 1e-13);
        assert!(rel(m.m1, ma * l * l / 12.0) < 1e-13);
        assert!(rel(m.m2, ma * l.powi(3) / 30.0) < 1e-13);
        assert_eq!(m.end, 0.0);
        let v = vehicle(&[0.3], rho, vec![0.0, 0.3], vec![s0, s0]);
        assert_eq!(v.forebody_moments(), None);
    }

    /// Linear interpolation, clamping outside, on a hand-checkable table.
    #[test]
    fn depth_at_interpolates_and_clamps() {
        let d = DepthProfile {
            x: vec![-1.0, 0.0, 2.0],
            s: vec![5.0, 1.0, 3.0],
        };
        assert_eq!(d.depth_at(-2.0), 5.0);
        assert_eq!(d.depth_at(-0.5), 3.0);
        assert_eq!(d.depth_at(0.0), 1.0);
        assert_eq!(d.depth_at(1.0), 2.0);
        assert_eq!(d.depth_at(1.5), 2.5);
        assert_eq!(d.depth_at(2.0), 3.0);
        assert_eq!(d.depth_at(7.0), 3.0);
        assert!(d.depth_at(f64::NAN).is_nan());
    }

    /// Constant depth s0 on a link of length l: m_a = c·s0² with c = πρ/4 is constant, so
    /// m0 = c s0² l, m1 = c s0² l²/2, m2 = c s0² l³/3. Only rounding separates the
    /// quadrature from these (a dozen operations of ≈1e-16 each): tolerance 1e-13.
    #[test]
    fn constant_depth_matches_closed_form() {
        let (rho, s0, l) = (1025.0, 0.3, 0.4);
        // Knots inside the second link and beyond the tip exercise the splitting.
        let v = vehicle(&[0.25, l], rho, vec![-0.1, 0.4, 2.0], vec![s0, s0, s0]);
        let ma = 0.25 * PI * rho * s0 * s0;
        let m = v.link_moments()[1];
        assert!(rel(m.m0, ma * l) < 1e-13);
        assert!(rel(m.m1, ma * l * l / 2.0) < 1e-13);
        assert!(rel(m.m2, ma * l.powi(3) / 3.0) < 1e-13);
        assert!(rel(m.start, ma) < 1e-13 && rel(m.end, ma) < 1e-13);
    }

    /// Linearly tapering depth s(ξ) = s0 + d·ξ/l, d = s1 − s0, on a link of length l.
    /// With t = ξ/l and c = πρ/4, ∫ ξⁿ c s² dξ = c lⁿ⁺¹ ∫₀¹ tⁿ (s0 + d t)² dt, so by hand
    ///   m0 = c l  (s0² + s0 d + d²/3)        = c l (s0² + s0 s1 + s1²)/3,
    ///   m1 = c l² (s0²/2 + 2 s0 d/3 + d²/4),
    ///   m2 = c l³ (s0²/3 + s0 d/2 + d²/5).
    /// The profile is one straight line over both links, so the second link's s0 is the
    /// depth at its joint: this also checks that ξ is local to the link. Tolerance as above.
    #[test]
    fn linear_taper_matches_closed_form() {
        let rho = 1000.0;
        let (l1, l2) = (0.3, 0.5);
        let (s_root, s_tip) = (0.45, 0.05);
        let v = vehicle(&[l1, l2], rho, vec![0.0, l1 + l2], vec![s_root, s_tip]);
        let c = 0.25 * PI * rho;
        let check = |m: Moments, l: f64, s0: f64, s1: f64| {
            let d = s1 - s0;
            assert!(rel(m.m0, c * l * (s0 * s0 + s0 * s1 + s1 * s1) / 3.0) < 1e-13);
            assert!(
                rel(
                    m.m1,
                    c * l * l * (s0 * s0 / 2.0 + 2.0 * s0 * d / 3.0 + d * d / 4.0)
                ) < 1e-13
            );
            assert!(
                rel(
                    m.m2,
                    c * l.powi(3) * (s0 * s0 / 3.0 + s0 * d / 2.0 + d * d / 5.0)
                ) < 1e-13
            );
            assert!(rel(m.start, c * s0 * s0) < 1e-13);
            assert!(rel(m.end, c * s1 * s1) < 1e-13);
        };
        let s_joint = s_root + (s_tip - s_root) * l1 / (l1 + l2);
        let m = v.link_moments();
        check(m[0], l1, s_root, s_joint);
        check(m[1], l2, s_joint, s_tip);
    }

    /// A small deterministic generator (64-bit LCG, Knuth's MMIX constants) for test data,
    /// returning uniform numbers in [0, 1).
    struct Lcg(u64);

    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Composite Simpson's rule for ∫ₐᵇ f with `n` (even) panels.
    fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let inner: f64 = (1..n)
            .map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (f(a) + inner + f(b)) * h / 3.0
    }

    /// Random profiles (random knot spacing and depths, knots not aligned with link ends)
    /// against composite Simpson over each whole link, ignoring the knots.
    ///
    /// Tolerance, derived per link from the data rather than guessed. With panel width h:
    /// - between knots the integrand f = ξⁿ m_a is a polynomial of degree ≤ 4, for which
    ///   composite Simpson errs by at most (l/180) h⁴ max|f⁗|; f⁗ = 24 c σ² (σ the largest
    ///   |s′|) for n = 2 and 0 for n < 2;
    /// - at a knot ξ_k, f′ jumps by J_k = ξ_kⁿ · 2c s_k |Δs′_k|. For f = J (x − k)₊ on the
    ///   panel pair [x₀, x₀ + 2h] containing k, with u = (k − x₀)/h, Simpson's error is
    ///   J h² e(u) where, by hand, e = (6 − 5u)/3 − (2 − u)²/2 for u ≤ 1 and
    ///   e = (2 − u)/3 − (2 − u)²/2 for u ≥ 1; |e| ≤ 1/6 (reached at u = 1). The jumps of
    ///   f″ at the knot add O(h³) ≈ 1e-16 × |Δf″|, below the rounding allowance;
    /// - rounding of the 2¹⁶-term sum: 1e-12 relative.
    ///
    /// The bound is tight (the worst case observed is 0.88 of it) yet a missed knot or a
    /// wrong local origin would err at the 1e-3 level, far beyond it.
    #[test]
    fn random_profile_matches_fine_simpson() {
        let mut rng = Lcg(0x5EED_F15D);
        let rho = 1025.0;
        let c = 0.25 * PI * rho;
        for _ in 0..20 {
            let nlinks = 1 + (rng.next() * 4.0) as usize;
            let lengths: Vec<f64> = (0..nlinks).map(|_| 0.1 + 0.3 * rng.next()).collect();
            let tip: f64 = lengths.iter().sum();
            let mut x = vec![-0.1 * rng.next()];
            while *x.last().unwrap() < tip {
                let step = 0.02 + 0.15 * rng.next();
                x.push(x.last().unwrap() + step);
            }
            let s: Vec<f64> = x.iter().map(|_| 0.5 * rng.next()).collect();
            let slopes: Vec<f64> = (1..x.len())
                .map(|i| (s[i] - s[i - 1]) / (x[i] - x[i - 1]))
                .collect();
            let sigma = slopes.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
            let v = vehicle(&lengths, rho, x.clone(), s.clone());
            let mut joint = 0.0;
            for (link, m) in v.links.iter().zip(v.link_moments()) {
                let (a, l) = (joint, link.length);
                let n = 1 << 16;
                let h = l / f64::from(n);
                for (p, got) in [(0, m.m0), (1, m.m1), (2, m.m2)] {
                    let expected = simpson(
                        |x| (x - a).powi(p) * v.added_mass_at(x),
                        a,
                        a + l,
                        n as usize,
                    );
                    let kinks: f64 = (1..x.len() - 1)
                        .filter(|&k| a < x[k] && x[k] < a + l)
                        .map(|k| {
                            let jump = 2.0 * c * s[k] * (slopes[k] - slopes[k - 1]).abs();
                            (x[k] - a).powi(p) * jump * h * h / 6.0
                        })
                        .sum();
                    let smooth = if p == 2 {
                        l / 180.0 * h.powi(4) * 24.0 * c * sigma * sigma
                    } else {
                        0.0
                    };
                    let bound = kinks + smooth + 1e-12 * expected.abs();
                    assert!(
                        (got - expected).abs() <= bound,
                        "moment {p}: {got} vs Simpson {expected}, bound {bound}"
                    );
                }
                assert_eq!(m.start, v.added_mass_at(a));
                assert_eq!(m.end, v.added_mass_at(a + l));
                joint += l;
            }
        }
    }

    /// m_a = C_a (π/4) ρ s²: at joint 1 of the VCUUV, s = 18.5 in (docs/model.md §2 table),
    /// ρ = 1025 kg/m³ and the calibrated C_a = 0.134 (§14.3), so m_a = 0.134 · 0.785398… · 1025 ·
    /// (0.4699 m)² = 23.8 kg/m, computed here from the documents' numbers, not from the
    /// code's profile.
    #[test]
    fn vcuuv_added_mass_at_joint_1() {
        let v = Vehicle::vcuuv();
        let s = 18.5 * 0.0254;
        let expected = 0.134 * (PI / 4.0 * 1025.0 * s * s);
        assert!(rel(v.added_mass_at(0.0), expected) < 1e-14);
    }

    /// Link 1 of the VCUUV spans the knots 0, 5.5, 11.45 in with depths 18.5, 17.2, 15.1 in
    /// (docs/model.md §2); on each straight piece m0 = c·Δx·(s_a² + s_a s_b + s_b²)/3 (see
    /// `linear_taper_matches_closed_form`), c = C_a (π/4) ρ with the calibrated C_a = 0.134
    /// (§14.3). Tolerance: rounding only, 1e-13.
    #[test]
    fn vcuuv_link_1_total_added_mass() {
        let inch = 0.0254;
        let c = 0.134 * (PI / 4.0 * 1025.0);
        let piece = |xa: f64, xb: f64, sa: f64, sb: f64| {
            let (sa, sb) = (sa * inch, sb * inch);
            c * (xb - xa) * inch * (sa * sa + sa * sb + sb * sb) / 3.0
        };
        let expected = piece(0.0, 5.5, 18.5, 17.2) + piece(5.5, 11.45, 17.2, 15.1);
        let m = Vehicle::vcuuv().link_moments()[0];
        assert!(rel(m.m0, expected) < 1e-13, "{} vs {}", m.m0, expected);
    }
}
