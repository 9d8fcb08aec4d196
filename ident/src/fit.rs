//! Weighted least squares on the base parameters (docs/model.md §12.6).
//!
//! The base regressor of every sample is stacked into A (N·S × B) and the torques into
//! y. A first ordinary fit gives per-joint residuals, whose mean squares (corrected for
//! the B fitted parameters) estimate each joint's noise variance σ_i². Each joint's rows
//! are then divided by σ_i and the fit repeated; with white noise of those variances the
//! covariance of β̂ is (Aᵀ W A)⁻¹, W = diag(1/σ_i²), whose diagonal gives the standard
//! deviations. Both solves use the singular value decomposition of A with its columns
//! scaled to unit norm, which makes the condition number independent of the parameters'
//! units and exposes a rank-deficient excitation as a tiny singular value.

use crate::data::Sample;
use crate::regressor::NumericRegressor;
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Relative singular value below which the scaled stacked regressor counts as rank
/// deficient: the excitation does not separate the base parameters.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Why a fit failed.
#[derive(Debug, Error, PartialEq)]
pub enum FitError {
    /// Too few samples for B parameters and per-joint noise estimates.
    #[error(
        "{samples} samples are too few: identifying {parameters} base parameters needs at least {needed}"
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// B.
        parameters: usize,
        /// Samples needed (B + 1).
        needed: usize,
    },
    /// A sample holds a NaN or infinite value.
    #[error("sample {sample} (t = {t} s) holds a value that is not finite")]
    NonFinite {
        /// 1-based sample.
        sample: usize,
        /// Its time, s.
        t: f64,
    },
    /// The excitation leaves combinations of base parameters undetermined.
    #[error("the excitation is rank deficient: it does not determine {}", .combinations.join("; "))]
    RankDeficient {
        /// Each undetermined direction, as a combination of base-parameter names.
        combinations: Vec<String>,
    },
}

/// A fitted model.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// β̂, SI, β order.
    pub beta: Vec<f64>,
    /// Standard deviations of β̂, SI.
    pub std: Vec<f64>,
    /// Per-joint noise estimates σ_i, N·m.
    pub noise: Vec<f64>,
    /// RMS of τ − Y_B β̂ over all joints and samples, N·m.
    pub rms_residual: f64,
    /// Condition number of the weighted stacked base regressor with unit-norm columns.
    pub condition_number: f64,
    /// Samples used.
    pub samples: usize,
}

/// Stacks Y_B and τ over the samples: A (N·S × B) and y.
pub fn stack(model: &NumericRegressor, samples: &[Sample]) -> (DMatrix<f64>, DVector<f64>) {
    let (n, b) = (model.links(), model.base_count());
    let mut a = DMatrix::zeros(n * samples.len(), b);
    let mut y = DVector::zeros(n * samples.len());
    let mut yb = vec![0.0; n * b];
    for (s, x) in samples.iter().enumerate() {
        model.base(&x.q, &x.qd, &x.qdd, x.u, &mut yb);
        for i in 0..n {
            for c in 0..b {
                a[(s * n + i, c)] = yb[i * b + c];
            }
            y[s * n + i] = x.tau[i];
        }
    }
    (a, y)
}

/// A solved, column-scaled least-squares problem.
struct Solved {
    x: DVector<f64>,
    cov_scaled: DMatrix<f64>,
    scale: Vec<f64>,
    condition: f64,
}

fn solve(a: &DMatrix<f64>, y: &DVector<f64>, names: &[String]) -> Result<Solved, FitError> {
    let b = a.ncols();
    let scale: Vec<f64> = (0..b).map(|c| a.column(c).norm()).collect();
    let zero: Vec<String> = (0..b)
        .filter(|&c| scale[c] == 0.0)
        .map(|c| names[c].clone())
        .collect();
    if !zero.is_empty() {
        return Err(FitError::RankDeficient { combinations: zero });
    }
    let mut s = a.clone();
    for (c, k) in scale.iter().enumerate() {
        s.column_mut(c).scale_mut(1.0 / k);
    }
    let svd = s.svd(true, true);
    let v_t = svd.v_t.as_ref().expect("V requested");
    let u = svd.u.as_ref().expect("U requested");
    let sv = &svd.singular_values;
    let max = sv.max();
    let min = sv.min();
    if min <= RANK_TOLERANCE * max {
        let combinations = (0..sv.len())
            .filter(|&k| sv[k] <= RANK_TOLERANCE * max)
            .map(|k| describe(&v_t.row(k).transpose(), &scale, names))
            .collect();
        return Err(FitError::RankDeficient { combinations });
    }
    let uty = u.transpose() * y;
    let mut x = DVector::zeros(b);
    let mut cov = DMatrix::zeros(b, b);
    for k in 0..sv.len() {
        let vk = v_t.row(k).transpose();
        x += &vk * (uty[k] / sv[k]);
        cov += &vk * vk.transpose() / (sv[k] * sv[k]);
    }
    Ok(Solved {
        x,
        cov_scaled: cov,
        scale,
        condition: max / min,
    })
}

/// A null direction of the scaled problem in the base parameters' own units: the
/// combination Σ v_c β_c that the data do not determine, largest component 1.
fn describe(v: &DVector<f64>, scale: &[f64], names: &[String]) -> String {
    let comp: Vec<f64> = (0..v.len()).map(|c| v[c] / scale[c]).collect();
    let big = comp.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let mut parts = Vec::new();
    for (c, x) in comp.iter().enumerate() {
        let r = x / big;
        if r.abs() > 1e-3 {
            parts.push(format!("{r:+.3}·{}", names[c]));
        }
    }
    parts.join(" ")
}

/// Fits the base parameters to `samples` by weighted least squares.
///
/// # Errors
///
/// [`FitError::TooFewSamples`] for fewer than B + 1 samples, [`FitError::NonFinite`],
/// [`FitError::RankDeficient`] naming the undetermined combinations.
pub fn fit(model: &NumericRegressor, samples: &[Sample]) -> Result<Fit, FitError> {
    let (n, b) = (model.links(), model.base_count());
    if samples.len() <= b {
        return Err(FitError::TooFewSamples {
            samples: samples.len(),
            parameters: b,
            needed: b + 1,
        });
    }
    for (k, s) in samples.iter().enumerate() {
        let finite = [&s.q, &s.qd, &s.qdd, &s.tau]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()))
            && s.u.is_finite()
            && s.t.is_finite();
        if !finite {
            return Err(FitError::NonFinite {
                sample: k + 1,
                t: s.t,
            });
        }
    }
    let names: Vec<String> = model
        .base_parameters()
        .iter()
        .map(|p| p.name.clone())
        .collect();
    let (a, y) = stack(model, samples);
    let ordinary = solve(&a, &y, &names)?;
    let beta0 = unscale(&ordinary.x, &ordinary.scale);
    let r = &y - &a * &beta0;
    let rows = samples.len() as f64;
    let dof = rows - b as f64 / n as f64;
    let rms_tau: Vec<f64> = (0..n)
        .map(|i| (samples.iter().map(|s| s.tau[i] * s.tau[i]).sum::<f64>() / rows).sqrt())
        .collect();
    let noise: Vec<f64> = (0..n)
        .map(|i| {
            let ss: f64 = (0..samples.len()).map(|s| r[s * n + i].powi(2)).sum();
            // Floor: noise-free data would give a zero weight divisor.
            (ss / dof).sqrt().max(1e-12 * rms_tau[i].max(1e-300))
        })
        .collect();
    let mut aw = a.clone();
    let mut yw = y.clone();
    for s in 0..samples.len() {
        for i in 0..n {
            aw.row_mut(s * n + i).scale_mut(1.0 / noise[i]);
            yw[s * n + i] /= noise[i];
        }
    }
    let weighted = solve(&aw, &yw, &names)?;
    let beta = unscale(&weighted.x, &weighted.scale);
    let std = (0..b)
        .map(|c| weighted.cov_scaled[(c, c)].sqrt() / weighted.scale[c])
        .collect();
    let r = &y - &a * &beta;
    Ok(Fit {
        beta: beta.iter().copied().collect(),
        std,
        noise,
        rms_residual: (r.norm_squared() / r.len() as f64).sqrt(),
        condition_number: weighted.condition,
        samples: samples.len(),
    })
}

fn unscale(x: &DVector<f64>, scale: &[f64]) -> DVector<f64> {
    DVector::from_fn(x.len(), |c, _| x[c] / scale[c])
}

/// How well β predicts measured torques.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// RMS of τ − Y_B β over all joints and samples, N·m.
    pub rms: f64,
    /// That RMS divided by the RMS of τ.
    pub relative: f64,
}

/// The torque prediction error of `beta` on `samples`.
pub fn predict(model: &NumericRegressor, beta: &[f64], samples: &[Sample]) -> Prediction {
    let (a, y) = stack(model, samples);
    let r = &y - &a * DVector::from_column_slice(beta);
    let rms = (r.norm_squared() / r.len().max(1) as f64).sqrt();
    let scale = (y.norm_squared() / y.len().max(1) as f64).sqrt();
    Prediction {
        rms,
        relative: rms / scale,
    }
}

/// The condition number of the stacked base regressor of `samples` with unit-norm
/// columns (the criterion the excitation design minimizes); infinite when a column
/// vanishes or the matrix is rank deficient.
pub fn condition_number(model: &NumericRegressor, samples: &[Sample]) -> f64 {
    let (a, _) = stack(model, samples);
    let b = a.ncols();
    let mut s = a;
    for c in 0..b {
        let norm = s.column(c).norm();
        if norm == 0.0 {
            return f64::INFINITY;
        }
        s.column_mut(c).scale_mut(1.0 / norm);
    }
    let sv = s.singular_values();
    let min = sv.min();
    if min <= 0.0 {
        f64::INFINITY
    } else {
        sv.max() / min
    }
}
