//! Sample quantiles.
//!
//! The quantile of probability `p` of `n` sorted values `x₀ ≤ … ≤ x_{n−1}` is the linear
//! interpolation at rank `h = (n − 1) p`: `x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋)` (Hyndman and
//! Fan's definition 7, the default of R and NumPy). It is non-decreasing in `p`, its `p = 1`
//! value is the maximum, and it depends only on the multiset of values, so a sweep merged
//! from shards has exactly the quantiles of the same sweep run at once.

use serde::{Deserialize, Serialize};

/// The probabilities reported, with their JSON keys.
pub const PROBABILITIES: [(&str, f64); 4] =
    [("p50", 0.5), ("p90", 0.9), ("p99", 0.99), ("max", 1.0)];

/// Quantile `p` (0 ≤ p ≤ 1) of `sorted` (ascending, finite, non-empty).
///
/// ```
/// assert_eq!(sweep::quantile::quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.5);
/// assert_eq!(sweep::quantile::quantile(&[1.0, 2.0, 3.0, 4.0], 1.0), 4.0);
/// ```
#[track_caller]
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    assert!(!sorted.is_empty(), "quantile of no values");
    assert!((0.0..=1.0).contains(&p), "probability {p} outside [0, 1]");
    let h = (sorted.len() - 1) as f64 * p;
    let lo = h.floor() as usize;
    match sorted.get(lo + 1) {
        Some(&next) => sorted[lo] + (h - lo as f64) * (next - sorted[lo]),
        None => sorted[lo],
    }
}

/// The reported quantiles of one metric, each a vector over joints (the metric's unit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Quantiles {
    /// Median.
    pub p50: Vec<f64>,
    /// 90th percentile.
    pub p90: Vec<f64>,
    /// 99th percentile.
    pub p99: Vec<f64>,
    /// Largest value.
    pub max: Vec<f64>,
}

impl Quantiles {
    /// Per-joint quantiles of `values[sample][joint]` (`None` when there are no samples).
    pub fn of(values: &[&[f64]], joints: usize) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let mut per: [Vec<f64>; 4] = Default::default();
        for j in 0..joints {
            let mut column: Vec<f64> = values.iter().map(|v| v[j]).collect();
            column.sort_by(f64::total_cmp);
            for (out, (_, p)) in per.iter_mut().zip(PROBABILITIES) {
                out.push(quantile(&column, p));
            }
        }
        let [p50, p90, p99, max] = per;
        Some(Self { p50, p90, p99, max })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn definition_seven() {
        // R: quantile(c(3, 1, 4, 1, 5), c(.5, .9, .99, 1), type = 7) = 3, 4.6, 4.96, 5.
        let mut v = vec![3.0, 1.0, 4.0, 1.0, 5.0];
        v.sort_by(f64::total_cmp);
        let q: Vec<f64> = PROBABILITIES
            .iter()
            .map(|(_, p)| quantile(&v, *p))
            .collect();
        let expected = [3.0, 4.6, 4.96, 5.0];
        for (a, b) in q.iter().zip(expected) {
            assert!((a - b).abs() < 1e-12, "{q:?}");
        }
        assert_eq!(quantile(&[2.0], 0.99), 2.0);
    }

    #[test]
    fn per_joint_and_ordered() {
        let rows: Vec<Vec<f64>> = (0..101).map(|i| vec![i as f64, -(i as f64)]).collect();
        let refs: Vec<&[f64]> = rows.iter().map(Vec::as_slice).collect();
        let q = Quantiles::of(&refs, 2).unwrap();
        assert_eq!(q.p50, [50.0, -50.0]);
        assert_eq!(q.p90, [90.0, -10.0]);
        assert_eq!(q.max, [100.0, 0.0]);
        assert!(Quantiles::of(&[], 2).is_none());
    }
}
