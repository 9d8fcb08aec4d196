//! A computed-torque controller for a three-link robot fish, on the dynamics that
//! `planar_chain!` generates from this crate's own geometry file: `#![no_std]`, no
//! allocation, nothing but `core`, so it runs on a microcontroller as it is.
//!
//! The controller is written against the `planar_chain::Dynamics` interface (the `dynamics` crate's, re-exported), so the same code
//! drives the baked module below, a run-time-parameter module, or any other model.
//!
//! ```
//! use fish_controller::{ComputedTorque, robot};
//! let ct = ComputedTorque::new([[40.0, 0.0, 0.0], [0.0, 30.0, 0.0], [0.0, 0.0, 20.0]],
//!                              [[4.0, 0.0, 0.0], [0.0, 3.0, 0.0], [0.0, 0.0, 2.0]]);
//! let mut tau = [0.0; 3];
//! ct.torque(&robot::Model, &[0.0; 3], &[0.0; 3], &[0.1, 0.0, 0.0], &[0.0; 3], &[0.0; 3], &mut tau);
//! assert!(tau[0] > 0.0); // pushes joint 1 towards its set point
//! ```

#![no_std]

planar_chain::planar_chain! { name = robot, geometry = "robot.toml", params = baked }

use planar_chain::Dynamics;

/// Joints of the robot.
pub const JOINTS: usize = robot::LINKS;

/// Computed torque (docs/model.md §8 of fishdyn): τ = M(q) (q̈_d + K_p e + K_d ė) + n(q, q̇),
/// here with the nonlinear plant's inverse dynamics including the discrete EBT load, so
/// that on the exact model the error obeys ë + K_d ė + K_p e = 0.
pub struct ComputedTorque {
    /// Position gain K_p, 1/s² (rows: joints).
    pub kp: [[f64; JOINTS]; JOINTS],
    /// Velocity gain K_d, 1/s.
    pub kd: [[f64; JOINTS]; JOINTS],
}

impl ComputedTorque {
    /// The controller with gains `kp` (1/s²) and `kd` (1/s).
    pub const fn new(kp: [[f64; JOINTS]; JOINTS], kd: [[f64; JOINTS]; JOINTS]) -> Self {
        ComputedTorque { kp, kd }
    }

    /// The joint torques (N·m) that track (q_d, q̇_d, q̈_d) from the measured (q, q̇), on
    /// `model`: the inverse dynamics at the commanded acceleration
    /// q̈_c = q̈_d + K_p (q_d − q) + K_d (q̇_d − q̇).
    #[allow(clippy::too_many_arguments)]
    pub fn torque<D: Dynamics>(
        &self,
        model: &D,
        q: &[f64; JOINTS],
        qd: &[f64; JOINTS],
        q_desired: &[f64; JOINTS],
        qd_desired: &[f64; JOINTS],
        qdd_desired: &[f64; JOINTS],
        tau: &mut [f64; JOINTS],
    ) {
        let mut command = *qdd_desired;
        for (i, c) in command.iter_mut().enumerate() {
            for j in 0..JOINTS {
                *c +=
                    self.kp[i][j] * (q_desired[j] - q[j]) + self.kd[i][j] * (qd_desired[j] - qd[j]);
            }
        }
        model.inverse_dynamics_hydro(q, qd, &command, tau);
    }
}
