//! The gait's two calibrated unknowns read off the thesis's Fig. 2-14 (docs/model.md §14.2):
//! the envelope's scale κ from the peak relative angles of the chord-fitted joints, and the
//! fin's pitch amplitude θ0 from the fin joint's peak.

use geometry::{Gait, Link};

use super::trajectory::JointTrajectory;
use super::{GaitError, check};

/// Most fixed-point steps [`amplitude_scale_for_joint_peaks`] takes before it gives up.
const SCALE_ITERATIONS: usize = 60;
/// Step of the scan of [`theta0_for_fin_peak`], rad (0.25°).
const FIN_SCAN_STEP: f64 = 0.25 * std::f64::consts::PI / 180.0;
/// Largest fin amplitude [`theta0_for_fin_peak`] scans, rad (60°).
const FIN_SCAN_MAX: f64 = 60.0 * std::f64::consts::PI / 180.0;

/// The envelope scale κ (`gait.amplitude_scale`, dimensionless) for which the mean of the
/// peak relative angles of the chord-fitted joints 1 … N−1 is `target` (rad); every other
/// field of `gait` is used as given.
///
/// The peaks are proportional to κ to first order in the slope, so the fixed-point step
/// κ ← κ · target / mean converges quadratically-fast in practice; it stops when a step
/// changes κ by less than 4 ulp, or reports [`GaitError::CalibrationFailed`] after 60 steps.
/// For the VCUUV read from the nose, a target of 8.5° (the middle of §2.5's "7–10°") gives
/// κ ≈ 0.387.
pub fn amplitude_scale_for_joint_peaks(
    links: &[Link],
    gait: &Gait,
    target: f64,
) -> Result<f64, GaitError> {
    let target = check("target", target, "positive (rad)", |v| v > 0.0)?;
    let chord = links.len().saturating_sub(1);
    if chord == 0 {
        return Err(GaitError::CalibrationFailed {
            what: "amplitude_scale",
            why: "a single link has no chord-fitted joint".into(),
        });
    }
    let mut g = gait.clone();
    for _ in 0..SCALE_ITERATIONS {
        let trajectory = JointTrajectory::from_gait(links, &g)?;
        let mean = trajectory.amplitudes()[..chord].iter().sum::<f64>() / chord as f64;
        let next = g.amplitude_scale * target / mean;
        if !next.is_finite() || next <= 0.0 {
            break;
        }
        let done = (next - g.amplitude_scale).abs() <= 4.0 * f64::EPSILON * next;
        g.amplitude_scale = next;
        if done {
            return Ok(next);
        }
    }
    Err(GaitError::CalibrationFailed {
        what: "amplitude_scale",
        why: format!("the fixed point did not settle in {SCALE_ITERATIONS} steps"),
    })
}

/// The fin amplitude θ0 (rad) on the feathering branch (`θ0·sin ψ < 0`, docs/model.md §3.3)
/// for which the peak relative angle of the last joint (the fin's, on link N−1) is `target`
/// (rad); `gait.theta0` is ignored, every other field is used.
///
/// `|θ0|` is scanned in 0.25° steps from 0 to 60° and the first upward crossing of `target`
/// is refined by bisection to machine precision; [`GaitError::CalibrationFailed`] if the
/// branch never reaches it. For the calibrated VCUUV gait, §2.5's "16°" gives θ0 ≈ −15.0°.
pub fn theta0_for_fin_peak(links: &[Link], gait: &Gait, target: f64) -> Result<f64, GaitError> {
    let target = check("target", target, "positive (rad)", |v| v > 0.0)?;
    let sign = if gait.psi.sin() > 0.0 { -1.0 } else { 1.0 };
    let peak = |u: f64| -> Result<f64, GaitError> {
        let mut g = gait.clone();
        g.theta0 = sign * u;
        let trajectory = JointTrajectory::from_gait(links, &g)?;
        Ok(*trajectory.amplitudes().last().unwrap_or(&0.0))
    };
    let steps = (FIN_SCAN_MAX / FIN_SCAN_STEP).round() as usize;
    let mut previous = peak(0.0)?;
    for j in 1..=steps {
        let u = j as f64 * FIN_SCAN_STEP;
        let current = peak(u)?;
        if previous < target && current >= target {
            let (mut lo, mut hi) = (u - FIN_SCAN_STEP, u);
            while hi - lo > 2.0 * f64::EPSILON * hi {
                let mid = 0.5 * (lo + hi);
                if peak(mid)? < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Ok(sign * 0.5 * (lo + hi));
        }
        previous = current;
    }
    Err(GaitError::CalibrationFailed {
        what: "theta0",
        why: format!(
            "the fin joint's peak does not reach {target} rad for |θ0| ≤ {FIN_SCAN_MAX} rad"
        ),
    })
}
