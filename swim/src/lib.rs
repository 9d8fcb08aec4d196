//! Swimming kinematics and continuous elongated-body hydrodynamics for planar fish-like
//! linkages (docs/model.md §3 and §5, block C).
//!
//! * [`gait`]: Barrett's carangiform gait (spine wave plus pitching caudal fin) turned into
//!   exact, periodic desired joint trajectories `q_d(t)`, `q̇_d(t)`, `q̈_d(t)` of an N-link chain
//!   by chord fitting and a spectral fit, with the fin's angle-of-attack and tip-excursion
//!   diagnostics.
//! * [`lighthill`]: Lighthill's elongated-body theory evaluated along the prescribed continuous
//!   body motion, integrated numerically into the joint torques the actuators supply against
//!   the water.
//!
//! Everything is SI. The frame is the forebody's: `x` aft along the straight tail from joint 1,
//! `y` lateral, angles from `+x` towards `+y`, torques positive in the same sense.

#![warn(missing_docs)]

pub mod gait;
pub mod lighthill;
mod periodic;
pub mod quadrature;
