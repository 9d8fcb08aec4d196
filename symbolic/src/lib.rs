//! # symbolic — exact Poisson-series algebra for planar-chain mechanics
//!
//! Every quantity of a planar revolute chain — the inertia tensor H, the Coriolis
//! coefficients h_ijk, torques, and the linear elongated-body matrices — is a finite
//! sum of `rational × monomial in parameters and rates × cos or sin(k·q)`. [`Series`]
//! keeps exactly that form, canonically, so equal expressions are structurally equal,
//! zero is recognized exactly and no heuristic simplifier exists.
//!
//! ```
//! use symbolic::{Rational, Series};
//! // cos q2 cos q3 − sin q2 sin q3 is cos(q2 + q3) by construction:
//! let lhs = &Series::<Rational>::cos(&[0, 1]) * &Series::cos(&[0, 0, 1])
//!     - &Series::sin(&[0, 1]) * &Series::sin(&[0, 0, 1]);
//! assert_eq!(lhs, Series::cos(&[0, 1, 1]));
//! // sin² + cos² = 1
//! let one = &Series::<Rational>::sin(&[1]).pow(2) + &Series::cos(&[1]).pow(2);
//! assert_eq!(one, Series::one());
//! ```
//!
//! On this core, [`mechanics`] derives the Lagrangian dynamics of an N-link chain:
//!
//! ```
//! use symbolic::mechanics::{chain::Chain, lagrange::Dynamics};
//! let dynamics = Dynamics::derive(&Chain::new(2).unwrap());
//! assert_eq!(
//!     dynamics.inertia[(1, 1)].to_string(),
//!     "Ic2 + Lc2^2*m2"
//! );
//! ```

mod atom;
mod coeff;
pub mod expr;
mod matrix;
pub mod mechanics;
pub mod print;
mod rational;
mod series;
mod store;

pub use atom::{Harmonic, Monomial, Symbol, Trig};
pub use coeff::Coeff;
pub use matrix::Matrix;
pub use rational::Rational;
pub use series::{Series, Term};
