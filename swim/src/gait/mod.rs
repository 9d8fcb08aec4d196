//! Barrett's carangiform gait turned into desired joint trajectories for an N-link chain.
//!
//! # Frame and conventions
//!
//! All quantities are SI. The frame is fixed to the forebody (which does not yaw): `x` points
//! aft along the straight tail, measured from joint 1 (the "bridge"), `y` is lateral. Angles are
//! measured from `+x` towards `+y`. Joint `J` sits at `x_J = l_1 + … + l_(J−1)` along the
//! straight tail; the fin pivot is joint `N`, at `x_p = x_N`.
//!
//! # The gait (docs/model.md §3, thesis eqs 2.1–2.3, Table 2.1)
//!
//! * Spine: `y(x,t) = a(x) sin(kx − ωt)`, `a(x) = c1·x + c2·x²`, `k = 2π/λ`, `ω = 2πf`
//!   ([`Spine`]). docs/model.md §3.2: the thesis's `x` and `a` are
//!   inches aft of joint 1 and `c2` is in 1/in; [`geometry::Gait`] stores `c2` in 1/m.
//! * Caudal fin: absolute angle `θ_tail(t) = θ0 sin(ωt + φ)` with `φ = (π − k·x_p) + ψ`
//!   ([`FinMotion`]). The pivot's heave `y(x_p,t) = a(x_p) sin(ωt + π − k·x_p)`, so the fin
//!   angle leads the heave by `ψ` (docs/model.md §3.3).
//! * Links 1..N−1 are chord-fitted to the spine: joint 1 at the origin, joint `k+1` is the point
//!   of the curve at distance `l_k` from joint `k` ([`ChordFit`]). Relative joint angles are
//!   `q_i = θ_i − θ_(i−1)`, `θ_0 = 0`.
//! * [`JointTrajectory`] is a spectral (truncated Fourier) fit of the exact `q(t)`, from which
//!   `q`, `q̇`, `q̈` are evaluated analytically.
//!
//! # Sign of θ0 and of the angle of attack
//!
//! `θ_tail` here is the fin link's *absolute angle* (same convention as every other link).
//! With `ψ` in 75°–95°, a fin that continues the body wave (tip lagging behind the pivot's heave,
//! "feathering") has `θ0 < 0`. The flapping-foil literature (and docs/model.md's formula
//! `α = atan(ḣ/U) − θ`) uses the nose-up pitch `θ_pitch = −θ_tail`; this crate therefore writes
//! the same physical angle of attack as `α(t) = atan(ḣ/U) + θ_tail(t)`
//! (see [`JointTrajectory::angle_of_attack`]).

mod calibration;
mod chord;
mod fourier;
mod spine;
mod trajectory;

pub use calibration::{amplitude_scale_for_joint_peaks, theta0_for_fin_peak};
pub use chord::{ChainShape, ChordFit};
pub use spine::{FinMotion, LateralKinematics, Spine};
pub use trajectory::{
    DEFAULT_TOLERANCE, JointState, JointTrajectory, TruncationBound, theta0_for_tip_excursion,
};

use thiserror::Error;

/// Why a gait could not be turned into joint trajectories, or a query on it was rejected.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GaitError {
    /// A scalar gait or fit parameter is non-finite or out of its physical range.
    #[error("gait parameter `{name}` = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// Name of the parameter (the field of [`geometry::Gait`] or the argument).
        name: &'static str,
        /// The offending value, in the parameter's SI unit.
        value: f64,
        /// The admissible range, in words.
        requirement: &'static str,
    },
    /// The chain has no links.
    #[error("the chain has no links")]
    NoLinks,
    /// A link length is not a positive finite number of metres.
    #[error("link {index} has length {value} m; it must be positive and finite")]
    InvalidLinkLength {
        /// 1-based link number.
        index: usize,
        /// The offending length, m.
        value: f64,
    },
    /// The spine is too steep for the chord fit to be unique.
    #[error(
        "the spine's slope bound over the chord-fitted links is {slope_bound:.4} (≥ 1): the joint \
         at distance l_k from the previous one is not guaranteed unique; reduce the amplitude"
    )]
    SpineTooSteep {
        /// Upper bound of |∂y/∂x| over `0 ≤ x ≤ x_p` (dimensionless).
        slope_bound: f64,
    },
    /// Newton's method did not converge on a chord (cannot happen for a validated gait; kept so
    /// that a numerical surprise is reported instead of returned as a wrong angle).
    #[error("chord fit of link {link} did not converge at t = {time} s")]
    ChordFitDiverged {
        /// 1-based link number.
        link: usize,
        /// Time of the failed solve, s.
        time: f64,
    },
    /// The Fourier fit could not reach the requested accuracy within the sample budget.
    #[error(
        "spectral fit reached {achieved:.3e} rad with {samples} samples per period, above the \
         requested {tolerance:.3e} rad"
    )]
    SpectralFit {
        /// Best error estimate reached, rad.
        achieved: f64,
        /// Requested bound, rad.
        tolerance: f64,
        /// Samples per period used in the last attempt.
        samples: usize,
    },
    /// A time argument is not finite.
    #[error("time {0} s is not finite")]
    InvalidTime(f64),
    /// An output buffer has the wrong number of entries.
    #[error("output buffer has {found} entries, the chain has {expected} joints")]
    BufferLength {
        /// Number of joints.
        expected: usize,
        /// Length of the buffer passed in.
        found: usize,
    },
    /// A joint index is out of range.
    #[error("joint {index} does not exist (the chain has {joints} joints, numbered from 0)")]
    JointIndex {
        /// 0-based index passed in.
        index: usize,
        /// Number of joints.
        joints: usize,
    },
    /// No fin amplitude on the feathering branch gives the requested tip excursion.
    #[error(
        "tip excursion {target} body lengths is not reachable on the feathering branch \
         (|θ0| < {max_amplitude} rad reaches {reachable_min}..{reachable_max} body lengths)"
    )]
    TipExcursionUnreachable {
        /// Requested peak-to-peak tip excursion, body lengths.
        target: f64,
        /// Largest fin amplitude searched, rad.
        max_amplitude: f64,
        /// Smallest excursion found on the branch, body lengths.
        reachable_min: f64,
        /// Largest excursion found on the branch, body lengths.
        reachable_max: f64,
    },
    /// A calibration of a gait parameter to a thesis figure found no value.
    #[error("cannot calibrate gait.{what}: {why}")]
    CalibrationFailed {
        /// The parameter calibrated.
        what: &'static str,
        /// Why no value was found.
        why: String,
    },
}

/// Checks that a parameter is finite and satisfies `ok`; builds the error otherwise.
pub(crate) fn check(
    name: &'static str,
    value: f64,
    requirement: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, GaitError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(GaitError::InvalidParameter {
            name,
            value,
            requirement,
        })
    }
}

/// Validates link lengths (m): at least one, each positive and finite.
pub(crate) fn link_lengths(links: &[geometry::Link]) -> Result<Vec<f64>, GaitError> {
    if links.is_empty() {
        return Err(GaitError::NoLinks);
    }
    links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if l.length.is_finite() && l.length > 0.0 {
                Ok(l.length)
            } else {
                Err(GaitError::InvalidLinkLength {
                    index: i + 1,
                    value: l.length,
                })
            }
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod fixtures {
    //! VCUUV values in SI for the tests (docs/model.md §2, §3; thesis Tables 2.1, 2.2).
    use geometry::{Gait, Link};

    /// Inch in metres (docs/model.md §1).
    pub const IN: f64 = 0.0254;
    /// Body length, 86 in (docs/model.md §2: λ = 1.27 body lengths = 109.2 in).
    pub const BODY_LENGTH: f64 = 86.0 * IN;
    /// Fin amplitude used by the tests: the recommended default (rounded to 4 decimals), the
    /// value for which the rigid fin reproduces Table 2.1's peak-to-peak tip amplitude of
    /// 0.115 body lengths; see `trajectory::tests::recommended_theta0_reproduces_table_2_1_tip`.
    pub const THETA0: f64 = -0.3000;

    /// The four VCUUV links (Table 2.2 lengths; masses and inertias are irrelevant here but
    /// are filled in with Table 2.2's values for realism).
    pub fn links() -> Vec<Link> {
        let lbm = 0.45359237;
        let lbm_in2 = 2.926397e-4;
        let table = [
            (58.6, 787.0, 11.45, 5.01),
            (18.2, 185.0, 11.20, 4.18),
            (4.32, 44.0, 10.33, 4.47),
            (1.69, 8.00, 15.50, 4.72),
        ];
        table
            .iter()
            .map(|&(m, i, l, lc)| Link {
                mass: m * lbm,
                inertia: i * lbm_in2,
                length: l * IN,
                centroid: lc * IN,
                lateral_centroid: 0.0,
            })
            .collect()
    }

    /// The gait at 1.0 Hz (Table 2.1 with Dewar and Graham's U = 0.656 body lengths/s).
    pub fn gait(theta0: f64) -> Gait {
        Gait {
            frequency: 1.0,
            speed: 0.656 * BODY_LENGTH,
            c1: 0.00372,
            c2: 0.002 / IN,
            wavelength: 109.2 * IN,
            body_length: BODY_LENGTH,
            theta0,
            psi: 85f64.to_radians(),
            envelope_origin: 0.0,
            amplitude_scale: 1.0,
        }
    }
}
