//! Extremes of smooth periodic functions.

use dynamics::golden_section::{Extremum, Stop, golden_section};

/// Golden-section iterations per bracket: the bracket `2T/grid` shrinks by 0.618 per step,
/// 80 steps reach `1e-16·T`, below the resolution of `t` itself; the extreme *value* is then
/// exact to rounding because the function is flat (quadratic) at its extremum.
const GOLDEN_STEPS: usize = 80;

/// Smallest and largest value `(min, max)` of a smooth `period`-periodic function `f`.
///
/// `f` is sampled at `grid` equally spaced instants; every discrete local extremum is refined
/// by golden-section search over its two neighbouring intervals. `grid` must exceed the number
/// of extrema per period several times over (callers use ≥ 16 per harmonic kept).
pub(crate) fn range(period: f64, grid: usize, mut f: impl FnMut(f64) -> f64) -> (f64, f64) {
    let dt = period / grid as f64;
    let values: Vec<f64> = (0..grid).map(|j| f(j as f64 * dt)).collect();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for j in 0..grid {
        let v = values[j];
        let before = values[(j + grid - 1) % grid];
        let after = values[(j + 1) % grid];
        lo = lo.min(v);
        hi = hi.max(v);
        let centre = j as f64 * dt;
        if v >= before && v >= after {
            hi = hi.max(golden(centre - dt, centre + dt, &mut f));
        }
        if v <= before && v <= after {
            lo = lo.min(-golden(centre - dt, centre + dt, |t| -f(t)));
        }
    }
    (lo, hi)
}

/// Maximum of a unimodal `f` on `[a, b]` by golden-section search
/// ([`dynamics::golden_section`]).
fn golden(a: f64, b: f64, f: impl FnMut(f64) -> f64) -> f64 {
    let bracket = golden_section(a, b, Extremum::Maximum, Stop::Steps(GOLDEN_STEPS), f);
    bracket.fc.max(bracket.fd)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_extremes_of_a_two_harmonic_signal() {
        // f = sin(2πt) + 0.3 sin(6πt + 0.4): extremes found by a dense 1e6-point scan agree to
        // O((π·1e-6)²) ≈ 1e-11; the refined values must be at least as extreme and within that.
        let f = |t: f64| {
            (std::f64::consts::TAU * t).sin() + 0.3 * (3.0 * std::f64::consts::TAU * t + 0.4).sin()
        };
        let (lo, hi) = range(1.0, 64, f);
        let (mut dlo, mut dhi) = (f64::INFINITY, f64::NEG_INFINITY);
        for j in 0..1_000_000 {
            let v = f(j as f64 * 1e-6);
            dlo = dlo.min(v);
            dhi = dhi.max(v);
        }
        assert!(hi >= dhi - 1e-15 && hi - dhi < 1e-10, "{hi} {dhi}");
        assert!(lo <= dlo + 1e-15 && dlo - lo < 1e-10, "{lo} {dlo}");
    }
}
