//! Golden-section search for the extremum of a unimodal function of one variable, the one
//! written in the workspace: `swim` refines the extremes of periodic joint trajectories with
//! it, `ident` the load scale fitted to peak torques. It lives here, beside the one
//! integrator, because both crates already depend on this one (`swim` through `geometry`).
//!
//! Each step keeps the part of the bracket `[a, b]` that holds the better of the two interior
//! points `c = b − g(b − a)` and `d = a + g(b − a)`, `g = (√5 − 1)/2`, and reuses the other
//! point, so every step costs one evaluation and shrinks the bracket by `g ≈ 0.618`.
//!
//! ```
//! use dynamics::golden_section::{Extremum, Stop, golden_section};
//!
//! // The minimum of (x − 1)² on [0, 3], to a bracket of 1e-12 relative.
//! let b = golden_section(0.0, 3.0, Extremum::Minimum, Stop::RelativeWidth(1e-12), |x| {
//!     (x - 1.0) * (x - 1.0)
//! });
//! assert!((0.5 * (b.a + b.b) - 1.0).abs() < 1e-9);
//! ```

/// `g = (√5 − 1)/2 = 1/φ`, the fraction of the bracket kept per step: the double nearest
/// `0.5 · (√5 − 1)` as computed in `f64` (tested).
pub const GOLDEN_FRACTION: f64 = 0.618_033_988_749_894_9;

/// Which extremum is sought, and so which interior point counts as better.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extremum {
    /// The smallest value: `[a, d]` is kept when `f(c) < f(d)`, `[c, b]` otherwise (a tie
    /// keeps the right part).
    Minimum,
    /// The largest value: `[a, d]` is kept when `f(c) ≥ f(d)`, `[c, b]` otherwise (a tie
    /// keeps the left part).
    Maximum,
}

/// When the search stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stop {
    /// After this many steps.
    Steps(usize),
    /// Once the bracket's width `b − a` is no more than this fraction of `b` (or is NaN).
    RelativeWidth(f64),
}

/// The final bracket `a ≤ c ≤ d ≤ b` with the function's values at the two interior points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    /// Left end.
    pub a: f64,
    /// Right end.
    pub b: f64,
    /// Left interior point.
    pub c: f64,
    /// Right interior point.
    pub d: f64,
    /// `f(c)`.
    pub fc: f64,
    /// `f(d)`.
    pub fd: f64,
}

/// Golden-section search for the `seek` extremum of a unimodal `f` on `[a, b]` until `stop`;
/// the final bracket with `f` at its interior points.
pub fn golden_section(
    mut a: f64,
    mut b: f64,
    seek: Extremum,
    stop: Stop,
    mut f: impl FnMut(f64) -> f64,
) -> Bracket {
    let g = GOLDEN_FRACTION;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut steps = 0;
    loop {
        let done = match stop {
            Stop::Steps(n) => steps >= n,
            // Also done when the width is NaN: `partial_cmp` is then `None`.
            Stop::RelativeWidth(tolerance) => {
                (b - a).partial_cmp(&(tolerance * b)) != Some(core::cmp::Ordering::Greater)
            }
        };
        if done {
            return Bracket { a, b, c, d, fc, fd };
        }
        let keep_left = match seek {
            Extremum::Minimum => fc < fd,
            Extremum::Maximum => fc >= fd,
        };
        if keep_left {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
        steps += 1;
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;

    #[test]
    fn the_fraction_is_the_computed_golden_ratio() {
        assert_eq!(GOLDEN_FRACTION, 0.5 * (5.0_f64.sqrt() - 1.0));
    }

    #[test]
    fn finds_a_maximum_and_a_minimum_and_stops_when_told() {
        // −(x − 0.3)² peaks at 0.3; cos x has its minimum at π on [2, 4].
        let max = golden_section(0.0, 1.0, Extremum::Maximum, Stop::Steps(80), |x| {
            -(x - 0.3) * (x - 0.3)
        });
        assert!((max.c - 0.3).abs() < 1e-7 && max.fc.max(max.fd) <= 0.0);
        let min = golden_section(
            2.0,
            4.0,
            Extremum::Minimum,
            Stop::RelativeWidth(1e-12),
            |x| x.cos(),
        );
        assert!((0.5 * (min.a + min.b) - core::f64::consts::PI).abs() < 1e-7);
        assert!(min.b - min.a <= 1e-12 * min.b);
        // Each step shrinks the bracket by g: 10 steps leave g¹⁰ of it.
        let ten = golden_section(0.0, 1.0, Extremum::Minimum, Stop::Steps(10), |x| x);
        assert!(((ten.b - ten.a) / GOLDEN_FRACTION.powi(10) - 1.0).abs() < 1e-9);
    }

    /// Twin: seeking the wrong extremum lands at the other end of a monotone function.
    #[test]
    fn the_wrong_extremum_is_found_at_the_other_end() {
        let up = |x: f64| x;
        let max = golden_section(0.0, 1.0, Extremum::Maximum, Stop::Steps(60), up);
        let min = golden_section(0.0, 1.0, Extremum::Minimum, Stop::Steps(60), up);
        assert!(max.a > 1.0 - 1e-9 && min.b < 1e-9);
    }
}
