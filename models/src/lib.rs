//! # models — numeric models of a planar chain for any link count
//!
//! The `generated` crate holds precompiled modules for the link counts it was built with.
//! This crate evaluates any chain at run time, behind the same [`dynamics::Dynamics`]
//! interface:
//!
//! - [`Derivation`]: the symbolic tables of an N-link chain (μ and the M^θ diagonal of the
//!   absolute-angle form, Λ, Ω, E of the discrete EBT and their absolute-angle forms), the
//!   one source the code generator and the loop model share;
//! - [`Bindings`]: the one bind-and-evaluate path from symbolic series to numbers, in which
//!   an unbound symbol is an error, never a silent 0 or NaN;
//! - [`Constants`]: the parameter-only tables evaluated for one [`Parameters`] set;
//! - [`AnyChain`]: the loop model, O(N²) loops over the μ tables for H, c, C and inverse
//!   dynamics and an O(N³) LDLᵀ for forward dynamics, with no compile-time module;
//! - [`SymbolicChain`]: the reference evaluator, every quantity evaluated from its Poisson
//!   series at each call (slow, and independent of the absolute-angle form).
//!
//! ```
//! use dynamics::Dynamics;
//! use models::{AnyChain, Parameters};
//!
//! let vehicle = geometry::Vehicle::vcuuv();
//! let chain = AnyChain::new(&Parameters::from_vehicle(&vehicle)).unwrap();
//! let (q, qd) = ([0.1, -0.2, 0.3, 0.1], [0.5, 0.0, -0.4, 1.0]);
//! let (mut h, mut c) = ([0.0; 16], [0.0; 4]);
//! chain.inertia_and_coriolis(&q, &qd, &mut h, &mut c);
//! assert!(h[0] > 0.0 && (h[1] - h[4]).abs() < 1e-15); // H is symmetric positive definite
//! ```

#![warn(missing_docs)]

mod any_chain;
mod bindings;
mod constants;
mod derivation;
mod loaded;
mod parameters;
mod reference;
pub mod sin_cos;

pub use any_chain::AnyChain;
pub use bindings::Bindings;
pub use constants::{Constants, LoadConstants, inertia_at_zero};
pub use derivation::{Derivation, HydroTheta};
pub use loaded::{Loaded, Loads};
pub use parameters::Parameters;
pub use reference::SymbolicChain;

use dynamics::ParamsError;

/// Why a model could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The parameters were rejected (names the link, field and value).
    #[error("{0}")]
    Params(#[from] ParamsError),
    /// The symbolic derivation could not be made for this link count.
    #[error("the symbolic derivation of a {links}-link chain failed: {reason}")]
    Derivation {
        /// The link count asked for.
        links: usize,
        /// The symbolic engine's reason.
        reason: String,
    },
    /// A symbol of an expression has no value (an expression used outside the model it
    /// was derived for).
    #[error("symbol `{0}` has no value")]
    Unbound(String),
    /// A derived constant is NaN or infinite (names the table).
    #[error("the derived constant {0} is not finite")]
    NonFinite(&'static str),
}
