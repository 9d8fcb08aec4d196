//! Symbolic mechanics of a planar serial chain of N revolute links (docs/model.md §4–§5):
//! kinematics and Jacobians ([`chain`]), the Lagrangian dynamics ([`lagrange`]), the same
//! chain in absolute angles with its μ tables ([`absolute`]), Lighthill's elongated-body
//! hydrodynamics ([`ebt`]), the rigid dynamics of the chain on a floating forebody
//! (docs/model.md §11.3, [`floating`]), the exact derivatives of the inverse dynamics
//! ([`derivatives`]), for identification the torque regressor in the standard parameters
//! ([`regressor`]) and its exact base parameters ([`base_parameters`]), and the complete
//! derivation with its listing as text, LaTeX or JSON ([`derivation`]).

pub mod absolute;
pub mod base_parameters;
pub mod chain;
pub mod derivation;
pub mod derivatives;
pub mod ebt;
pub mod floating;
pub mod lagrange;
pub mod regressor;
