//! Controller design for planar fish-like linkages (MODEL.md §6–§7).
//!
//! - [`riccati`]: the continuous algebraic Riccati equation, solved by the scaled matrix sign
//!   function of the Hamiltonian with Newton refinement, and independently by Newton–Kleinman.
//! - [`lyapunov`]: the continuous Lyapunov equation (Bartels–Stewart), used by both.
//! - [`lqr`]: Bryson's-rule weights and LQR designs on the joint-space state `x = [q; q̇]`,
//!   with or without the integrator states `q_I = ∫(q_r − q) dt` of the thesis's eqs 3.15–3.16.
//!
//! Everything is in SI: joint angles in rad, rates in rad/s, torques in N·m. Matrices are
//! nalgebra `DMatrix<f64>` because the state dimension depends on the linkage (2N or 3N states
//! for N links).

pub mod lqr;
pub mod lyapunov;
pub mod riccati;
mod spectrum;
