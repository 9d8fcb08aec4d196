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
//!
//! ```
//! use swim::gait::JointTrajectory;
//!
//! // The VCUUV's gait as joint trajectories: periodic, one period of 1/f s.
//! let vcuuv = geometry::Vehicle::vcuuv();
//! let q_d = JointTrajectory::from_gait(&vcuuv.links, &vcuuv.gait).unwrap();
//! assert!((q_d.period() - 1.0 / vcuuv.gait.frequency).abs() < 1e-12);
//! let (now, later) = (q_d.eval(0.3).unwrap(), q_d.eval(0.3 + q_d.period()).unwrap());
//! assert!((now.q[3] - later.q[3]).abs() < 1e-12);
//! // The caudal joint swings farthest.
//! let a = q_d.amplitudes();
//! assert!(a[3] > a[0]);
//! ```

#![warn(missing_docs)]

pub mod gait;
pub mod lighthill;
mod periodic;
pub mod quadrature;
