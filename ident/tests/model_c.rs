//! The model-C round trip (docs/model.md §12.11): the VCUUV's torques from Lighthill's
//! continuous elongated-body theory along eight swimming gaits, 1 % noise, identified with
//! the discrete-EBT regressor and validated on the vehicle's own gait; the same pipeline on
//! model-D data is the control. `cargo run --release -p ident --example model_c` prints
//! the numbers.

mod common;

use common::model_c::{Outcome, Water, noise_draws, round_trip};
use common::{chi_square_quantile, sidak_z, three_sigma_level};
use ident::NumericRegressor;
use ident::data::Sample;
use ident::fit;

/// The seed of the noise (the example's).
const SEED: u64 = 0x00c0_ffee;

/// The bounds, each from what the two data sets share and where they differ:
///
/// - Model-D data (the control) hold only noise: the prior (the depth profile's β) is the
///   truth, so it predicts the noise-free torques to rounding, and every fitted base
///   parameter is within 3σ of it.
/// - Model-C data come from a body the discrete model does not describe, so the fitted
///   model's error on noise-free validation torques is larger than the control's (which is
///   only the noise propagated through the fit): the mismatch is structural.
/// - The acceptance criterion for identified models (docs/model.md §12.11): the fitted
///   model predicts the measured validation torques within 2 % RMS relative.
/// - The prior is one member of the discrete model's family, and the fit minimizes the
///   error over the family on the training gaits, so on a gait between them identification
///   must predict model C better than the unfitted depth-profile model does.
#[test]
fn continuous_ebt_data_fitted_with_the_discrete_regressor() {
    let v = geometry::Vehicle::vcuuv_as_printed(); // the reading its thresholds were set on (docs/model.md §14.4)
    let d = round_trip(&v, Water::Discrete, SEED);
    assert!(d.prior < 1e-12, "the prior is model D itself: {}", d.prior);
    assert!(
        d.shifted.is_empty(),
        "model-D parameters outside 3σ: {:?}",
        d.shifted
    );
    let c = round_trip(&v, Water::Continuous, SEED);
    assert!(
        c.validation_model > d.validation_model,
        "model C {} against the control {}",
        c.validation_model,
        d.validation_model
    );
    assert!(c.validation < 0.02, "validation {}", c.validation);
    assert!(
        c.validation_model < c.prior,
        "the fit {} does not improve on the prior {}",
        c.validation_model,
        c.prior
    );
    let lengths: Vec<f64> = v.links.iter().map(|l| l.length).collect();
    let y = NumericRegressor::new(&lengths).unwrap();
    documented_numbers_hold(&y, &c, &d);
    a_model_error_of_1_7_percent_is_caught(&y, &c);
}

/// The documented model error, 0.22 % (docs/model.md §12.11), as printed: two figures.
const DOCUMENTED_MODEL_ERROR: f64 = 0.0022;
/// Half a unit of its last printed digit.
const PRINTED_HALF_DIGIT: f64 = 0.00005;

/// The validation error of `beta` on the measured torques beyond their noise floor,
/// against the documented model error.
///
/// With r = τ_clean − Y_B β (the model error), n the noise and τ_m = τ_clean + n, the
/// measured relative error v satisfies v² |τ_m|² = |r|² + 2 r·n + |n|², so the excess over
/// the noise floor f = |n|/|τ_m| is e² = v² − f² = |r|²/|τ_m|² + 2 r·n/|τ_m|². The noise is
/// independent of r (the validation gait is not fitted), so r·n has standard deviation at
/// most |r| σ_max: e² lies within 6 |r| σ_max/|τ_m|² of |r|²/|τ_m|² at 3σ. `excess` holds
/// e to the documented 0.22 % within that and the printed rounding; a model error of 1.7 %,
/// which `validation < 2 %` let through on the 1 % noise floor, fails it.
fn excess_check(
    y: &NumericRegressor,
    beta: &[f64],
    measured: &[Sample],
    clean: &[Sample],
    sigma: &[f64],
) -> Result<f64, String> {
    let (mut rr, mut nn, mut mm, mut vv) = (0.0, 0.0, 0.0, 0.0);
    for (m, c) in measured.iter().zip(clean) {
        let p = y.torque(beta, &c.q, &c.qd, &c.qdd, c.u);
        for ((pred, clean), meas) in p.iter().zip(&c.tau).zip(&m.tau) {
            rr += (clean - pred).powi(2);
            nn += (meas - clean).powi(2);
            mm += meas.powi(2);
            vv += (meas - pred).powi(2);
        }
    }
    let sigma_max = sigma.iter().copied().fold(0.0, f64::max);
    let excess2 = (vv - nn) / mm;
    let excess = excess2.max(0.0).sqrt();
    let cross = 6.0 * rr.sqrt() * sigma_max / mm;
    let doc = DOCUMENTED_MODEL_ERROR;
    let slack = cross + 2.0 * doc * PRINTED_HALF_DIGIT + PRINTED_HALF_DIGIT.powi(2);
    if (excess2 - doc * doc).abs() <= slack {
        Ok(excess)
    } else {
        Err(format!(
            "validation {:.4} % on a noise floor of {:.4} %: excess {:.4} % against the \
             documented {:.2} % (e² off by {:.3e}, allowed {slack:.3e})",
            100.0 * (vv / mm).sqrt(),
            100.0 * (nn / mm).sqrt(),
            100.0 * excess,
            100.0 * doc,
            (excess2 - doc * doc).abs()
        ))
    }
}

/// The model-C fit's numbers as docs/model.md §12.11 states them: validation on measured
/// torques is the noise floor plus the documented 0.22 % model error (`excess_check`),
/// the noise-free model error is 0.22 % as printed, 15 of the 18 base parameters lie
/// more than 3σ from the depth profile's values (|z| from 4.6 to 24), and two
/// physical-consistency rules break (the added mass's first moment beyond l·M0 on links 2
/// and 3). The control's parameters are held at the family level: Šidák's 3.79σ for 18
/// tests at a family-wise 0.27 %.
fn documented_numbers_hold(y: &NumericRegressor, c: &Outcome, d: &Outcome) {
    eprintln!(
        "model C fit: noise-free model error {:.4} %, base {}, shifted {:?}, violations {:?}, \
         Šidák z {:.3}",
        100.0 * c.validation_model,
        y.base_count(),
        c.shifted,
        c.violations,
        sidak_z(three_sigma_level(), y.base_count())
    );
    let excess = excess_check(y, &c.fit.beta, &c.measured, &c.clean, &c.sigma);
    assert!(excess.is_ok(), "{}", excess.unwrap_err());
    assert!(
        (c.validation_model - DOCUMENTED_MODEL_ERROR).abs() <= PRINTED_HALF_DIGIT,
        "noise-free model error {} % against the documented 0.22 %",
        100.0 * c.validation_model
    );
    assert_eq!(y.base_count(), 18);
    assert_eq!(c.shifted.len(), 15, "shifted: {:?}", c.shifted);
    let (lo, hi) = c
        .shifted
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), (_, z)| {
            (lo.min(z.abs()), hi.max(z.abs()))
        });
    assert!(
        (lo * 10.0).round() == 46.0 && hi.round() == 24.0,
        "|z| from {lo} to {hi}, documented 4.6 to 24"
    );
    // Two rules break; the regrouped first moments mLc2R and mLc3R come out negative too,
    // but a first moment may be negative now that a centroid may lie behind its joint
    // (docs/model.md §12.11, §13).
    assert_eq!(c.violations.len(), 2, "violations: {:?}", c.violations);
    for name in ["Ma1_2, Ma0_2", "Ma1_3, Ma0_3"] {
        assert!(
            c.violations
                .iter()
                .any(|v| v.starts_with(&format!("{name}:"))),
            "{name} not among {:?}",
            c.violations
        );
    }

    let z = sidak_z(three_sigma_level(), y.base_count());
    assert!((z - 3.79).abs() < 0.01, "Šidák threshold for 18 tests: {z}");
    for (b, t) in d.prior_beta.iter().enumerate() {
        let zb = (d.fit.beta[b] - t) / d.fit.std[b];
        assert!(
            zb.abs() <= z,
            "control: {} at z = {zb}",
            y.base_parameters()[b].name
        );
    }
}

/// The twin of the excess check: predictions with a 1.7 % model error (the fitted β moved
/// along its own prediction error's direction until the noise-free error is 1.7 %) pass the
/// old `validation < 2 %` on the 1 % noise floor and fail `excess_check`.
fn a_model_error_of_1_7_percent_is_caught(y: &NumericRegressor, c: &Outcome) {
    // β(s) = β̂ + s (β_prior − β̂): its error grows from the fit's to the prior's at s = 1.
    let at = |s: f64| -> Vec<f64> {
        c.fit
            .beta
            .iter()
            .zip(&c.prior_beta)
            .map(|(b, p)| b + s * (p - b))
            .collect()
    };
    let error = |s: f64| fit::predict(y, &at(s), &c.clean).relative;
    // The prior's own error is below 1.7 % (0.69 %, docs/model.md §12.11): go on beyond it
    // (the error is the norm of an affine function of s, so it grows without bound).
    let (mut lo, mut hi) = (0.0, 1.0);
    while error(hi) <= 0.017 {
        lo = hi;
        hi *= 2.0;
        assert!(hi < 1e3, "no 1.7 % error along the line");
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if error(mid) < 0.017 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let wrong = at(hi);
    assert!((error(hi) - 0.017).abs() < 1e-4);
    let measured = fit::predict(y, &wrong, &c.measured).relative;
    assert!(measured < 0.02, "the old bound accepts it: {measured}");
    let result = excess_check(y, &wrong, &c.measured, &c.clean, &c.sigma);
    assert!(
        result.is_err(),
        "excess check accepted a 1.7 % model error: {result:?}"
    );
}

/// Number of noise draws for the σ check.
const DRAWS: usize = 30;

/// Checks the fit's σ against the scatter of β̂ over noise draws: for each base parameter,
/// r = s²/σ̄² (s² the sample variance of β̂ over the K draws, σ̄² the mean of the fit's
/// σ²) is distributed as χ²_(K−1)/(K−1) when σ is right (the noise level is estimated from
/// over 15 000 residuals, so σ̄ varies by well under 1 %). Each of the 18 ratios must lie
/// within the two-sided chi-square quantiles at Šidák's level for a family-wise 0.27 %
/// (Wilson–Hilferty, `common::chi_square_quantile`). `scale` multiplies the fit's σ (1 for
/// the check; 2 and ½ for its twins).
fn sigma_check(fits: &[ident::fit::Fit], scale: f64) -> Result<(), String> {
    let k = fits.len();
    let b = fits[0].beta.len();
    let z = sidak_z(three_sigma_level(), b);
    let lower = chi_square_quantile(k - 1, -z) / (k - 1) as f64;
    let upper = chi_square_quantile(k - 1, z) / (k - 1) as f64;
    let mut bad = Vec::new();
    for p in 0..b {
        let mean = fits.iter().map(|f| f.beta[p]).sum::<f64>() / k as f64;
        let s2 = fits.iter().map(|f| (f.beta[p] - mean).powi(2)).sum::<f64>() / (k - 1) as f64;
        let sigma2 = fits.iter().map(|f| (scale * f.std[p]).powi(2)).sum::<f64>() / k as f64;
        let r = s2 / sigma2;
        if !(lower..=upper).contains(&r) {
            bad.push(format!("β{}: s²/σ² = {r:.3}", p + 1));
        }
    }
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "outside [{lower:.3}, {upper:.3}] (K = {k}): {}",
            bad.join(", ")
        ))
    }
}

/// The fit's own σ is the scatter of β̂ over repeated noise draws (model-D data of the
/// same gaits, where the model is right), and the check fails when σ is inflated or
/// deflated by 2×.
#[test]
fn the_fits_sigma_is_the_scatter_over_noise_draws() {
    let v = geometry::Vehicle::vcuuv();
    let fits = noise_draws(&v, Water::Discrete, DRAWS, SEED);
    let result = sigma_check(&fits, 1.0);
    assert!(result.is_ok(), "{}", result.unwrap_err());
    for scale in [2.0, 0.5] {
        assert!(
            sigma_check(&fits, scale).is_err(),
            "σ × {scale} passed the scatter check"
        );
    }
}
