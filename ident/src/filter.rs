//! The zero-phase differentiating filter (docs/model.md §12.5): q̇ and q̈ from sampled q
//! by a centred local polynomial fit (Savitzky–Golay).
//!
//! At each sample k the quartic that best fits q over the 2h + 1 samples k − h … k + h in
//! least squares is found; its value, slope and curvature at t_k are the filtered q, q̇
//! and q̈. For uniform sampling this is a convolution with fixed symmetric (value,
//! curvature) and antisymmetric (slope) kernels, whose frequency responses are real or
//! purely imaginary: no phase lag, so the regressor and the torque stay aligned in time.
//! A quartic is reproduced exactly; a sinusoid of frequency f is differentiated with a
//! relative error of order (2π f h Δt)⁴. The first and last h samples have no centred
//! window and are dropped.

use nalgebra::DMatrix;
use thiserror::Error;

/// Why the filter cannot run.
#[derive(Debug, Error, PartialEq)]
pub enum FilterError {
    /// Fewer samples than one window.
    #[error("{samples} samples are fewer than one filter window of {window}")]
    TooShort {
        /// Samples given.
        samples: usize,
        /// 2h + 1.
        window: usize,
    },
    /// The half-width is too small for the quartic fit.
    #[error("the filter half-width {0} is too small: a quartic fit needs at least 2 (5 samples)")]
    HalfWidth(usize),
    /// The sampling is not uniform (the kernels assume a constant step).
    #[error(
        "the time step is not constant: {step} s at sample {sample} against a mean of {mean} s \
         (the differentiating filter needs uniform sampling; give qd and qdd columns instead)"
    )]
    NonUniform {
        /// 1-based sample where the step deviates.
        sample: usize,
        /// That step, s.
        step: f64,
        /// Mean step, s.
        mean: f64,
    },
}

/// Filtered (q, q̇, q̈) of one joint at the kept samples (rad, rad/s, rad/s²).
pub type Filtered = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The polynomial degree of the local fit.
pub const DEGREE: usize = 4;

/// The filter's half-width h for sampling step `dt` (s): the window spans about 20 ms,
/// and at least h = 3 (a quartic needs five points; two more average noise).
pub fn default_half_width(dt: f64) -> usize {
    ((0.01 / dt).round() as usize).max(3)
}

/// Value, first and second derivative kernels for half-width h and step dt.
fn kernels(h: usize, dt: f64) -> [Vec<f64>; 3] {
    let w = 2 * h + 1;
    // Vandermonde in the dimensionless offset j (then scaled by dt).
    let v = DMatrix::from_fn(w, DEGREE + 1, |r, c| (r as f64 - h as f64).powi(c as i32));
    let pinv = (v.transpose() * &v)
        .try_inverse()
        .expect("the Vandermonde normal matrix of distinct points is invertible")
        * v.transpose();
    let row = |c: usize, scale: f64| (0..w).map(|r| pinv[(c, r)] * scale).collect::<Vec<_>>();
    [row(0, 1.0), row(1, 1.0 / dt), row(2, 2.0 / (dt * dt))]
}

/// Filters one joint's angles: (q, q̇, q̈) at the samples h … len − h − 1.
///
/// # Errors
///
/// [`FilterError::TooShort`], [`FilterError::NonUniform`] (step deviating by more than
/// 1 % from the mean).
pub fn differentiate(t: &[f64], q: &[f64], h: usize) -> Result<Filtered, FilterError> {
    if h < 2 {
        return Err(FilterError::HalfWidth(h));
    }
    let w = 2 * h + 1;
    if t.len() < w || q.len() != t.len() {
        return Err(FilterError::TooShort {
            samples: t.len().min(q.len()),
            window: w,
        });
    }
    let mean = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for k in 1..t.len() {
        let step = t[k] - t[k - 1];
        if (step - mean).abs() > 0.01 * mean {
            return Err(FilterError::NonUniform {
                sample: k + 1,
                step,
                mean,
            });
        }
    }
    let [k0, k1, k2] = kernels(h, mean);
    let apply = |kern: &[f64], c: usize| -> f64 {
        kern.iter().zip(&q[c - h..=c + h]).map(|(a, b)| a * b).sum()
    };
    let centres = h..t.len() - h;
    Ok((
        centres.clone().map(|c| apply(&k0, c)).collect(),
        centres.clone().map(|c| apply(&k1, c)).collect(),
        centres.map(|c| apply(&k2, c)).collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_quartic_is_differentiated_exactly() {
        let dt = 0.01;
        let t: Vec<f64> = (0..50).map(|k| k as f64 * dt).collect();
        let p = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 3.0 * x.powi(3) - x.powi(4);
        let dp = |x: f64| -2.0 + x + 9.0 * x * x - 4.0 * x.powi(3);
        let ddp = |x: f64| 1.0 + 18.0 * x - 12.0 * x * x;
        let q: Vec<f64> = t.iter().map(|&x| p(x)).collect();
        let (v, d, dd) = differentiate(&t, &q, 4).unwrap();
        assert_eq!(v.len(), 50 - 8);
        for (k, c) in (4..46).enumerate() {
            assert!((v[k] - p(t[c])).abs() < 1e-10);
            assert!((d[k] - dp(t[c])).abs() < 1e-8);
            assert!((dd[k] - ddp(t[c])).abs() < 1e-6);
        }
    }

    /// A 1 Hz sinusoid at 1 kHz with the default window: q̈ within 1e-4 relative.
    #[test]
    fn a_sinusoid_has_no_lag() {
        let dt = 1e-3;
        let w = 2.0 * std::f64::consts::PI;
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * dt).collect();
        let q: Vec<f64> = t.iter().map(|&x| (w * x).sin()).collect();
        let h = default_half_width(dt);
        let (_, d, dd) = differentiate(&t, &q, h).unwrap();
        for (k, c) in (h..2000 - h).enumerate() {
            assert!((d[k] - w * (w * t[c]).cos()).abs() < 1e-4 * w);
            assert!((dd[k] + w * w * (w * t[c]).sin()).abs() < 1e-4 * w * w);
        }
    }

    #[test]
    fn uneven_sampling_is_refused() {
        let t = [0.0, 0.1, 0.2, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8];
        let q = [0.0; 9];
        assert!(matches!(
            differentiate(&t, &q, 3),
            Err(FilterError::NonUniform { sample: 4, .. })
        ));
        assert!(matches!(
            differentiate(&t[..5], &q[..5], 3),
            Err(FilterError::TooShort { .. })
        ));
        assert_eq!(differentiate(&t, &q, 1), Err(FilterError::HalfWidth(1)));
    }
}
