//! # ident — identifying a planar chain in water from measurements
//!
//! The torque of the rigid chain with the discrete elongated-body load is linear in the
//! *standard parameters* π (per link: mass, first moment, inertia about the joint, and
//! the added-mass moments): τ = Y(q, q̇, q̈; U) π. The torques determine only the *base
//! parameters* β = K π, found exactly in the symbolic canonical form
//! ([`symbolic::mechanics::base_parameters`]). This crate evaluates Y and Y_B with known
//! link lengths ([`NumericRegressor`]), reads measurement files ([`data`]), differentiates
//! sampled angles without phase lag ([`filter`]), fits β by weighted least squares with
//! standard deviations ([`fit`]), checks the fit for physical consistency
//! ([`consistency`]), chooses the consistent standard parameters nearest a prior
//! ([`nearest`]) and designs periodic excitation trajectories ([`trajectory`],
//! [`excite`]). When all that is known is a peak torque per joint, [`load_scale`] fits one
//! scale on the hydrodynamic load to it. docs/model.md §12 states the formulas.
//!
//! ```
//! use ident::{NumericRegressor, data::Sample, fit};
//! // One link, L = 0.4 m: τ = β_J q̈ + … ; fit noise-free data from known β.
//! let y = NumericRegressor::new(&[0.4]).unwrap();
//! let beta: Vec<f64> = (0..y.base_count()).map(|b| 1.0 + b as f64).collect();
//! let samples: Vec<Sample> = (0..50)
//!     .map(|k| {
//!         let t = k as f64 * 0.05;
//!         let (q, qd, qdd) = ((2.0 * t).sin(), 2.0 * (2.0 * t).cos(), -4.0 * (2.0 * t).sin() + 0.3 * t);
//!         let tau = y.torque(&beta, &[q], &[qd], &[qdd], 1.0);
//!         Sample { t, q: vec![q], qd: vec![qd], qdd: vec![qdd], u: 1.0, tau }
//!     })
//!     .collect();
//! let f = fit::fit(&y, &samples).unwrap();
//! assert!((f.beta[0] - beta[0]).abs() < 1e-9);
//! ```

#![warn(missing_docs)]

pub mod consistency;
pub mod data;
pub mod excite;
pub mod filter;
pub mod fit;
pub mod fitted;
pub mod identification;
pub mod load_scale;
pub mod nearest;
pub mod regressor;
pub mod trajectory;

pub use regressor::{ModelError, Named, NumericRegressor};
