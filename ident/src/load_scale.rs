//! One scale on a chain's hydrodynamic load, fitted to published peak joint torques
//! (docs/model.md §12.10).
//!
//! Along a prescribed motion the joint torque of model D is τ(t) = τ_R(t) + τ_H(t), the rigid
//! chain's (§4) plus the discrete elongated-body load's (§5.4). τ_H is linear in the added-mass
//! moments (§12.1), so multiplying every moment by k (every depth of the profile by √k) gives
//! τ_R + k τ_H exactly. When all a source states is the peak |τ_i| per joint, T_i, that one
//! number per joint is what can be fitted: k minimizes
//!
//! ```text
//!     J(k) = Σ_i (P_i(k) / T_i − 1)²,   P_i(k) = max_t |τ_R,i(t) + k τ_H,i(t)|,
//! ```
//!
//! relative errors, so that the fin's 150 in·lbf counts as much as the hip's 950. Each P_i is
//! a maximum of absolute values of affine functions of k, hence convex; J is searched on a
//! logarithmic grid over [`SCALE_RANGE`] and the best grid interval refined by golden section
//! ([`dynamics::golden_section`]).
//!
//! ```
//! // Two joints, torques in phase: P_i(k) = r_i + k h_i, so targets made with k = 0.2 give 0.2.
//! let t: Vec<f64> = (0..100).map(|s| (s as f64 * 0.0628).sin()).collect();
//! let (r, h) = ([1.0, 0.5], [10.0, 4.0]);
//! let rigid: Vec<f64> = t.iter().flat_map(|s| [r[0] * s, r[1] * s]).collect();
//! let hydro: Vec<f64> = t.iter().flat_map(|s| [h[0] * s, h[1] * s]).collect();
//! let peak = t.iter().fold(0.0_f64, |m, s| m.max(s.abs()));
//! let targets = [(r[0] + 0.2 * h[0]) * peak, (r[1] + 0.2 * h[1]) * peak];
//! let fit = ident::load_scale::fit(&rigid, &hydro, 2, &targets).unwrap();
//! assert!((fit.scale - 0.2).abs() < 1e-9);
//! ```

use dynamics::golden_section::{Extremum, Stop, golden_section};

/// The range of scales searched, dimensionless.
pub const SCALE_RANGE: (f64, f64) = (1e-4, 1e4);
/// Grid points per decade of the search.
const PER_DECADE: usize = 40;

/// The fitted scale and how well the peaks then agree.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadScaleFit {
    /// The scale k on every added-mass moment (dimensionless); the depth profile's scale is
    /// √k.
    pub scale: f64,
    /// P_i(k) at the fitted scale, per joint (the torques' unit, e.g. N·m).
    pub peaks: Vec<f64>,
    /// P_i(k) / T_i − 1 per joint.
    pub relative_errors: Vec<f64>,
    /// √(J(k) / N): the RMS relative error of the peaks.
    pub rms_relative: f64,
}

/// Why a scale cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadScaleError {
    /// The arrays do not fit together.
    #[error("{what}: {found} values, expected {expected} (samples × {joints} joints, row-major)")]
    Shape {
        /// Which array.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The length it must have.
        expected: usize,
        /// Joints.
        joints: usize,
    },
    /// A target peak is not a positive finite number.
    #[error("target peak torque of joint {joint} is {value}: must be positive and finite")]
    Target {
        /// Joint, 1-based.
        joint: usize,
        /// The value given.
        value: f64,
    },
    /// A torque sample is not finite.
    #[error("a torque sample is not finite")]
    NotFinite,
    /// The hydrodynamic torque is zero on every joint: no scale changes the peaks.
    #[error("the hydrodynamic torque is zero everywhere: its scale cannot be fitted")]
    NoLoad,
}

/// P_i(k) per joint of row-major `samples × joints` torques.
#[must_use]
pub fn peaks(rigid: &[f64], hydro: &[f64], joints: usize, scale: f64) -> Vec<f64> {
    let mut p = vec![0.0_f64; joints];
    for (r, h) in rigid.chunks(joints).zip(hydro.chunks(joints)) {
        for ((p, r), h) in p.iter_mut().zip(r).zip(h) {
            *p = p.max((r + scale * h).abs());
        }
    }
    p
}

fn objective(rigid: &[f64], hydro: &[f64], joints: usize, targets: &[f64], k: f64) -> f64 {
    peaks(rigid, hydro, joints, k)
        .iter()
        .zip(targets)
        .map(|(p, t)| (p / t - 1.0).powi(2))
        .sum()
}

/// Fits k to the target peaks `targets` (one per joint, the torques' unit) from the rigid and
/// hydrodynamic torques `rigid` and `hydro` at k = 1 (row-major, `samples × joints`).
///
/// # Errors
///
/// [`LoadScaleError`]: arrays of mismatched lengths, a target that is not positive, a sample
/// that is not finite, or a hydrodynamic torque that is zero everywhere.
pub fn fit(
    rigid: &[f64],
    hydro: &[f64],
    joints: usize,
    targets: &[f64],
) -> Result<LoadScaleFit, LoadScaleError> {
    let samples = rigid.len() / joints.max(1);
    for (what, found, expected) in [
        ("targets", targets.len(), joints),
        ("rigid torques", rigid.len(), samples * joints),
        ("hydrodynamic torques", hydro.len(), samples * joints),
    ] {
        if found != expected || joints == 0 || samples == 0 {
            return Err(LoadScaleError::Shape {
                what,
                found,
                expected: expected.max(1),
                joints,
            });
        }
    }
    if let Some((i, &t)) = targets
        .iter()
        .enumerate()
        .find(|(_, t)| !(t.is_finite() && **t > 0.0))
    {
        return Err(LoadScaleError::Target {
            joint: i + 1,
            value: t,
        });
    }
    if rigid.iter().chain(hydro).any(|v| !v.is_finite()) {
        return Err(LoadScaleError::NotFinite);
    }
    if hydro.iter().all(|v| *v == 0.0) {
        return Err(LoadScaleError::NoLoad);
    }
    let j = |k: f64| objective(rigid, hydro, joints, targets, k);
    let (lo, hi) = (SCALE_RANGE.0.log10(), SCALE_RANGE.1.log10());
    let points = ((hi - lo) as usize) * PER_DECADE + 1;
    let grid: Vec<f64> = (0..points)
        .map(|p| 10f64.powf(lo + (hi - lo) * p as f64 / (points - 1) as f64))
        .collect();
    let best = (0..points)
        .map(|p| (p, j(grid[p])))
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
        .0;
    // Golden section on the grid interval either side of the best point.
    let bracket = golden_section(
        grid[best.saturating_sub(1)],
        grid[(best + 1).min(points - 1)],
        Extremum::Minimum,
        Stop::RelativeWidth(1e-12),
        j,
    );
    let scale = 0.5 * (bracket.a + bracket.b);
    let p = peaks(rigid, hydro, joints, scale);
    let relative_errors: Vec<f64> = p.iter().zip(targets).map(|(p, t)| p / t - 1.0).collect();
    let rms_relative = (relative_errors.iter().map(|e| e * e).sum::<f64>() / joints as f64).sqrt();
    Ok(LoadScaleFit {
        scale,
        peaks: p,
        relative_errors,
        rms_relative,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `samples` values of sin(2π s / samples + phase).
    fn wave(samples: usize, phase: f64) -> Vec<f64> {
        (0..samples)
            .map(|s| (2.0 * std::f64::consts::PI * s as f64 / samples as f64 + phase).sin())
            .collect()
    }

    #[test]
    fn a_pure_load_gives_the_closed_form_least_squares_scale() {
        // τ_R = 0, τ_H,i = a_i sin: P_i(k) = k a_i, and Σ (k a_i/T_i − 1)² is least at
        // k = Σ x_i / Σ x_i² with x_i = a_i / T_i, for inconsistent targets too.
        let w = wave(400, 0.0);
        let a = [300.0, 230.0, 150.0, 80.0];
        let targets = [107.0, 56.0, 23.0, 17.0];
        let hydro: Vec<f64> = w.iter().flat_map(|s| a.map(|a| a * s)).collect();
        let rigid = vec![0.0; hydro.len()];
        let fit = fit(&rigid, &hydro, 4, &targets).unwrap();
        let x: Vec<f64> = a.iter().zip(&targets).map(|(a, t)| a / t).collect();
        let expected = x.iter().sum::<f64>() / x.iter().map(|x| x * x).sum::<f64>();
        // A search that compares values of J locates a smooth minimum to about √ε relative.
        assert!(
            (fit.scale - expected).abs() < 1e-7 * expected,
            "{fit:?} vs {expected}"
        );
        assert!(fit.rms_relative > 0.1, "the targets are inconsistent");
    }

    #[test]
    fn consistent_targets_are_met_exactly_with_a_rigid_part_out_of_phase() {
        // Joint 1: rigid and load in quadrature, P = √(r² + k² h²) over 4000 samples (to the
        // grid's resolution of the phase); joint 2 in phase, P = r + k h.
        let (s, c) = (wave(4000, 0.0), wave(4000, std::f64::consts::FRAC_PI_2));
        let k0 = 0.15;
        let rigid: Vec<f64> = s.iter().flat_map(|s| [20.0 * s, 5.0 * s]).collect();
        let hydro: Vec<f64> = s
            .iter()
            .zip(&c)
            .flat_map(|(s, c)| [300.0 * c, 100.0 * s])
            .collect();
        let targets = [
            (20.0f64.powi(2) + (k0 * 300.0f64).powi(2)).sqrt(),
            5.0 + k0 * 100.0,
        ];
        let fit = fit(&rigid, &hydro, 2, &targets).unwrap();
        assert!((fit.scale - k0).abs() < 1e-5, "{fit:?}");
        assert!(fit.rms_relative < 1e-5, "{fit:?}");
        // The twin: targets twice as large need a larger scale, and are then not both met.
        let doubled = [2.0 * targets[0], 2.0 * targets[1]];
        let other = super::fit(&rigid, &hydro, 2, &doubled).unwrap();
        assert!(other.scale > 2.0 * k0, "{other:?}");
        // Not both: joint 2 alone would need k = (40 − 5)/100 = 0.35, at which joint 1's
        // peak is √(20² + (0.35·300)²) = 106.9 against its target 98.6 (8 % over), so no
        // scale meets both and the fit's residual stays far above the exact fit's 1e-5.
        assert!(other.rms_relative > 1e-2, "{other:?}");
    }

    #[test]
    fn bad_input_is_refused_with_its_reason() {
        let w = wave(10, 0.0);
        assert!(matches!(
            fit(&w, &w[..9], 1, &[1.0]),
            Err(LoadScaleError::Shape {
                what: "hydrodynamic torques",
                ..
            })
        ));
        assert!(matches!(
            fit(&w, &w, 1, &[0.0]),
            Err(LoadScaleError::Target { joint: 1, .. })
        ));
        assert_eq!(fit(&w, &[0.0; 10], 1, &[1.0]), Err(LoadScaleError::NoLoad));
        let mut bad = w.clone();
        bad[3] = f64::NAN;
        assert_eq!(fit(&w, &bad, 1, &[1.0]), Err(LoadScaleError::NotFinite));
    }
}
