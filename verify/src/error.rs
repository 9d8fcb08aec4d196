//! Typed errors of the reference model. Every public function validates its input and
//! reports a problem through [`VerifyError`] instead of panicking or returning NaN.

use thiserror::Error;

/// Everything that can be wrong with the input of a reference computation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VerifyError {
    /// The chain must have between 1 and [`crate::MAX_LINKS`] links.
    #[error("a chain needs 1 to {max} links, got {found}")]
    LinkCount {
        /// Number of links supplied.
        found: usize,
        /// Largest supported number of links.
        max: usize,
    },

    /// A link parameter is non-finite or outside its physical range.
    #[error("link {link}: {field} = {value} is invalid ({requirement})")]
    InvalidLink {
        /// Zero-based index of the offending link.
        link: usize,
        /// Name of the offending field.
        field: &'static str,
        /// The rejected value (SI).
        value: f64,
        /// What the field must satisfy.
        requirement: &'static str,
    },

    /// A vector argument has the wrong length for the chain.
    #[error("{what} has {found} entries, the chain has {expected} joints")]
    Dimension {
        /// Which argument.
        what: &'static str,
        /// Required length (number of joints).
        expected: usize,
        /// Supplied length.
        found: usize,
    },

    /// An input contains NaN or an infinity.
    #[error("{what} contains a non-finite value")]
    NonFinite {
        /// Which argument.
        what: &'static str,
    },

    /// The computation overflowed: the inputs are finite but too large for `f64`.
    #[error("{what} overflowed to a non-finite value; the inputs are too large")]
    Overflow {
        /// Which result.
        what: &'static str,
    },

    /// The depth profile violates its invariants.
    #[error("invalid depth profile: {reason}")]
    InvalidDepth {
        /// What is wrong with it.
        reason: String,
    },

    /// The depth profile does not cover the tail `[0, Σ L]`.
    #[error("depth profile covers [{first}, {last}] m but the tail spans [0, {tail}] m")]
    DepthCoverage {
        /// First knot position, m.
        first: f64,
        /// Last knot position, m.
        last: f64,
        /// Length of the straight tail Σ L_k, m.
        tail: f64,
    },

    /// A depth was requested outside the knot range of the profile.
    #[error("x = {x} m lies outside the depth profile [{first}, {last}] m")]
    OutsideProfile {
        /// Requested position aft of joint 1, m.
        x: f64,
        /// First knot position, m.
        first: f64,
        /// Last knot position, m.
        last: f64,
    },

    /// A fluid parameter (density or forward speed) is non-finite or out of range.
    #[error("{what} = {value} is invalid ({requirement})")]
    InvalidFluid {
        /// Which parameter.
        what: &'static str,
        /// The rejected value (SI).
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },

    /// The joint-space inertia matrix could not be factorised. For a valid chain H(q) is
    /// positive definite, so this only happens when rounding destroys definiteness
    /// (extreme parameter ratios).
    #[error("the joint-space inertia matrix is not numerically positive definite")]
    NotPositiveDefinite,

    /// An integration step size or step count is unusable.
    #[error("invalid integration setting: {reason}")]
    InvalidIntegration {
        /// What is wrong.
        reason: String,
    },
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, VerifyError>;
