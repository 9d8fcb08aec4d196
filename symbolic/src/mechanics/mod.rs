//! Symbolic mechanics of a planar serial chain of N revolute links (docs/model.md §4–§5):
//! kinematics and Jacobians ([`chain`]), the Lagrangian dynamics ([`lagrange`]),
//! Lighthill's elongated-body hydrodynamics ([`ebt`]), the rigid dynamics of the chain on a
//! floating forebody (docs/model.md §11.3, [`floating`]), the exact derivatives of the inverse
//! dynamics ([`derivatives`]), and for identification the torque
//! regressor in the standard parameters ([`regressor`]) and its exact base parameters
//! ([`base_parameters`]).

pub mod absolute;
pub mod base_parameters;
pub mod chain;
pub mod derivation;
pub mod derivatives;
pub mod ebt;
pub mod floating;
pub mod lagrange;
pub mod regressor;
