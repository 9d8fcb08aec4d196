//! Dorso-ventral depth profile s(x) of the tail and the added mass per unit length it
//! implies (docs/model.md §2 and §5).
//!
//! s(x) is piecewise linear through knots (x_i, s_i), x measured aft of joint 1 along the
//! straight (q = 0) tail. Lighthill's slender-body added mass per unit length is
//! m_a(x) = (π/4) ρ s(x)², a continuous piecewise quadratic. Its derivative
//! m_a'(x) = (π/2) ρ s(x) s'(x) is piecewise linear with jumps at the knots (s' jumps
//! there); because m_a itself is continuous, m_a' carries no delta function at interior
//! knots.

use crate::error::{Result, VerifyError};

/// A validated piecewise-linear depth profile, SI (m).
///
/// Invariants: at least two knots, knot positions finite and strictly increasing, depths
/// finite and ≥ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Depth {
    x: Vec<f64>,
    s: Vec<f64>,
}

/// One linear piece of the profile: s(x) = depth + slope · (x − start) on its segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Left knot position, m.
    pub start: f64,
    /// Depth at the left knot, m.
    pub depth: f64,
    /// ds/dx on the segment, dimensionless.
    pub slope: f64,
}

impl Segment {
    /// Depth s(x), m, on the straight line of this segment (also used for the tiny
    /// extrapolation allowed beyond the end knots).
    pub fn depth_at(&self, x: f64) -> f64 {
        self.depth + self.slope * (x - self.start)
    }
}

impl Depth {
    /// Builds a profile from knot positions `x` (m aft of joint 1) and depths `s` (m).
    pub fn new(x: Vec<f64>, s: Vec<f64>) -> Result<Self> {
        let invalid = |reason: String| Err(VerifyError::InvalidDepth { reason });
        if x.len() != s.len() {
            return invalid(format!("{} positions but {} depths", x.len(), s.len()));
        }
        if x.len() < 2 {
            return invalid(format!("needs at least 2 knots, got {}", x.len()));
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return invalid(format!("knot position {i} is not finite"));
        }
        if let Some(i) = s.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return invalid(format!("depth {i} = {} is not finite and ≥ 0", s[i]));
        }
        if let Some(i) = x.windows(2).position(|w| w[1] <= w[0]) {
            return invalid(format!(
                "knot positions must increase strictly, but x[{}] = {} ≥ x[{}] = {}",
                i,
                x[i],
                i + 1,
                x[i + 1]
            ));
        }
        Ok(Self { x, s })
    }

    /// A constant depth `s` (m) over `[0, length]` (m).
    pub fn uniform(length: f64, s: f64) -> Result<Self> {
        Self::new(vec![0.0, length], vec![s, s])
    }

    /// Knot positions aft of joint 1, m (strictly increasing).
    pub fn positions(&self) -> &[f64] {
        &self.x
    }

    /// Depths at the knots, m (≥ 0).
    pub fn depths(&self) -> &[f64] {
        &self.s
    }

    /// Depth s(x), m, at `x` m aft of joint 1, interpolated linearly between knots.
    /// Errors outside the knot range.
    pub fn depth_at(&self, x: f64) -> Result<f64> {
        let (first, last) = (self.x[0], self.x[self.x.len() - 1]);
        if !(x.is_finite() && (first..=last).contains(&x)) {
            return Err(VerifyError::OutsideProfile { x, first, last });
        }
        Ok(self.segment_containing(x).depth_at(x))
    }

    /// Added mass per unit length m_a(x) = (π/4) ρ s(x)², kg/m, at `x` m aft of joint 1 in
    /// water of density `rho` (kg/m³). Errors outside the knot range or for a bad density.
    pub fn added_mass_at(&self, x: f64, rho: f64) -> Result<f64> {
        check_density(rho)?;
        let s = self.depth_at(x)?;
        Ok(std::f64::consts::FRAC_PI_4 * rho * s * s)
    }

    /// Checks that the profile covers the straight tail [0, `tail`] (m). The end knots may
    /// miss the ends by a relative 1e-9 (rounding in Σ L or in unit conversion); the end
    /// segments are then extended linearly over that sliver.
    pub(crate) fn check_covers(&self, tail: f64) -> Result<()> {
        let slack = 1e-9 * tail;
        let (first, last) = (self.x[0], self.x[self.x.len() - 1]);
        if first > slack || last < tail - slack {
            return Err(VerifyError::DepthCoverage { first, last, tail });
        }
        Ok(())
    }

    /// The segment whose interior contains `x` (the first or last segment beyond the ends).
    /// At a knot the segment to its right is returned (the left one for the last knot).
    pub(crate) fn segment_containing(&self, x: f64) -> Segment {
        let i = self
            .x
            .partition_point(|&k| k <= x)
            .saturating_sub(1)
            .min(self.x.len() - 2);
        Segment {
            start: self.x[i],
            depth: self.s[i],
            slope: (self.s[i + 1] - self.s[i]) / (self.x[i + 1] - self.x[i]),
        }
    }
}

/// Checks a water density ρ, kg/m³: finite and > 0.
pub(crate) fn check_density(rho: f64) -> Result<()> {
    if rho.is_finite() && rho > 0.0 {
        Ok(())
    } else {
        Err(VerifyError::InvalidFluid {
            what: "density",
            value: rho,
            requirement: "finite and > 0 kg/m³",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_profiles() {
        let bad = [
            (vec![0.0], vec![1.0]),
            (vec![0.0, 1.0], vec![1.0]),
            (vec![0.0, 0.0], vec![1.0, 1.0]),
            (vec![0.0, 1.0, 0.5], vec![1.0, 1.0, 1.0]),
            (vec![0.0, 1.0], vec![1.0, -0.1]),
            (vec![0.0, f64::NAN], vec![1.0, 1.0]),
            (vec![0.0, 1.0], vec![f64::INFINITY, 1.0]),
        ];
        for (x, s) in bad {
            assert!(matches!(
                Depth::new(x, s),
                Err(VerifyError::InvalidDepth { .. })
            ));
        }
    }

    /// Interpolation by hand: knots (0, 1), (2, 3), (3, 0): s(1) = 2, s(2.5) = 1.5, and the
    /// knots themselves are reproduced exactly.
    #[test]
    fn interpolates_linearly() {
        let d = Depth::new(vec![0.0, 2.0, 3.0], vec![1.0, 3.0, 0.0]).unwrap();
        assert_eq!(d.depth_at(0.0).unwrap(), 1.0);
        assert_eq!(d.depth_at(1.0).unwrap(), 2.0);
        assert_eq!(d.depth_at(2.0).unwrap(), 3.0);
        assert_eq!(d.depth_at(2.5).unwrap(), 1.5);
        assert_eq!(d.depth_at(3.0).unwrap(), 0.0);
        assert!(matches!(
            d.depth_at(3.5),
            Err(VerifyError::OutsideProfile { .. })
        ));
        // m_a = (π/4) ρ s² with ρ = 1000, s = 2.
        let ma = d.added_mass_at(1.0, 1000.0).unwrap();
        assert!((ma - std::f64::consts::PI * 1000.0).abs() < 1e-9);
        assert!(matches!(
            d.added_mass_at(1.0, 0.0),
            Err(VerifyError::InvalidFluid { .. })
        ));
    }

    #[test]
    fn coverage() {
        let d = Depth::new(vec![0.0, 1.0], vec![1.0, 1.0]).unwrap();
        assert!(d.check_covers(1.0).is_ok());
        assert!(d.check_covers(1.0 + 1e-12).is_ok());
        assert!(d.check_covers(1.1).is_err());
        let late = Depth::new(vec![0.1, 1.0], vec![1.0, 1.0]).unwrap();
        assert!(late.check_covers(0.5).is_err());
    }
}
