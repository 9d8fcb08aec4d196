//! Controller design for planar fish-like linkages (docs/model.md §6–§7).
//!
//! - [`riccati`]: the continuous algebraic Riccati equation, solved by the scaled matrix sign
//!   function of the Hamiltonian with Newton refinement, and independently by Newton–Kleinman.
//! - [`lyapunov`]: the continuous Lyapunov equation (Bartels–Stewart), used by both.
//! - [`lqr`]: Bryson's-rule weights and LQR designs on the joint-space state `x = [q; q̇]`,
//!   with or without the integrator states `q_I = ∫(q_r − q) dt` of the thesis's eqs 3.15–3.16.
//! - [`plant`]: the linear model F (`M`, `Ω`, `E`, `A`, `B`) from the generated dynamics, and
//!   the choice of linear or nonlinear plant for simulation.
//! - [`actuator`]: actuator torque limits `u_max` (docs/model.md §7) from `[actuators]` or the
//!   `[hydraulics]` cylinders, their source, the actuators' bandwidths, and saturation.
//! - [`feedforward`]: the computed-torque feedforward `τ_ff = M q̈_d + Ω q̇_d + E q_d`, directly
//!   or from a periodic cubic-Hermite look-up table (thesis §4.1).
//! - [`computed_torque`]: the controller of docs/model.md §8, `u = τ_ff + K_p e + K_d ė`.
//! - [`simulation`]: RK4 closed-loop runs with sensor noise, quantization, a digital
//!   controller, disturbances, saturation and model error, and their tracking metrics.
//! - [`stability`]: the RK4 step the closed loop can bear (chosen from its eigenvalues), the
//!   sampled and actuator-lagged loops, and why a run diverged (physical or numerical).
//! - [`exact_loop`]: the fast path of the exact linear loop, for many controllers on one
//!   plant and motion (a sweep of model error).
//! - [`response`]: step and sinusoidal responses of the integrator LQR the thesis rejected.
//!
//! Everything is in SI: joint angles in rad, rates in rad/s, torques in N·m. Matrices are
//! nalgebra `DMatrix<f64>` because the state dimension depends on the linkage (2N or 3N states
//! for N links).
//!
//! ```
//! use control::actuator::ActuatorLimits;
//! use control::simulation::{SimulationConfig, simulate};
//! use swim::gait::JointTrajectory;
//!
//! // The thesis's computed-torque loop on the VCUUV's generated dynamics, one second of
//! // swimming: the nominal case tracks within the 1 % specification (docs/model.md §8.3).
//! let vcuuv = geometry::Vehicle::vcuuv();
//! let q_d = JointTrajectory::from_gait(&vcuuv.links, &vcuuv.gait).unwrap();
//! let limits = ActuatorLimits::of_vehicle(&vcuuv).unwrap();
//! let mut config = SimulationConfig::nominal();
//! config.duration = 1.0;
//! let run = simulate(&generated::vcuuv::Model, &q_d, &limits, &config).unwrap();
//! assert!(run.metrics.meets_spec());
//! ```

#![warn(missing_docs)]

pub mod actuator;
pub mod computed_torque;
pub mod exact_loop;
pub mod feedforward;
pub mod lqr;
pub mod lyapunov;
pub mod plant;
pub mod response;
pub mod riccati;
pub mod simulation;
mod spectrum;
pub mod stability;
