//! An independent numeric reference model of planar revolute chains and their
//! elongated-body hydrodynamics, used to check the code the `symbolic` crate generates.
//!
//! Nothing here shares code with `symbolic`: the mechanics are computed by three different
//! routes (kinetic energy from forward kinematics, Newton–Euler, composite rigid bodies) and
//! the hydrodynamic integrals are evaluated directly instead of by parts. The crate's own
//! tests check these routes against each other and against hand-derived closed forms.
//!
//! # Model (docs/model.md §4, §5)
//!
//! N links (1 to [`MAX_LINKS`]) in a horizontal plane (no gravity), joint 1 fixed at the
//! origin, relative joint angles q with absolute link angles θ_i = q_1 + … + q_i. Link i has
//! mass m, centroidal inertia Ic about the vertical axis, length L and centroid Lc from its
//! proximal joint. Everything is SI: m, kg, kg·m², s, rad, N·m.
//!
//! # Public API
//!
//! Parameters and geometry ([`reference::chain`], [`reference::depth`]):
//! - [`LinkParams`] `{ mass, inertia, length, centroid }` and [`Chain::new`]`(Vec<LinkParams>)
//!   -> Result<Chain>`, with [`Chain::links`], [`Chain::joints`], [`Chain::tail_length`],
//!   [`Chain::joint_offsets`], [`Chain::absolute_angles`], [`Chain::angular_velocities`],
//!   [`Chain::joint_positions`], [`Chain::centroid_positions`], [`Chain::centroid_velocities`];
//! - [`Depth::new`]`(x, s) -> Result<Depth>` (piecewise-linear depth s(x), x aft of joint 1),
//!   [`Depth::uniform`], [`Depth::depth_at`], [`Depth::added_mass_at`].
//!
//! Mechanics in vacuo:
//! - [`kinetic_energy`]`(chain, q, q̇) -> Result<f64>`: T = Σ ½ m |ṗ|² + ½ Ic ω²;
//! - [`inverse_dynamics`]`(chain, q, q̇, q̈) -> Result<DVector>` (recursive Newton–Euler) and
//!   [`bias_torque`]`(chain, q, q̇)` = ID(q, q̇, 0);
//! - [`mass_matrix`]`(chain, q) -> Result<DMatrix>` (composite-rigid-body algorithm);
//! - [`forward_dynamics`]`(chain, q, q̇, τ) -> Result<DVector>` (CRBA + Cholesky) and
//!   [`simulate`]`(chain, q0, q̇0, step, steps, torque) -> Result<Vec<Sample>>` (RK4 that also
//!   integrates the actuator work W = ∫ q̇·τ dt).
//!
//! Floating base (docs/model.md §11.1, §11.3): [`FloatingChain`] (forebody + links) with
//! `mass_matrix(Q)` (CRBA) and `inverse_dynamics(Q, Q̇, Q̈)` (RNEA) in planar spatial vectors.
//!
//! Hydrodynamics (linear elongated-body theory, block D):
//! - [`ebt_torque`]`(chain, depth, ρ, U, q, q̇, q̈) -> Result<DVector>`;
//! - [`ebt_matrices`]`(chain, depth, ρ, U) -> Result<EbtMatrices>` with Λ
//!   ([`EbtMatrices::added_mass`]), Ω ([`EbtMatrices::damping`]) and E
//!   ([`EbtMatrices::stiffness`]) recovered by probing with unit inputs.
//!
//! Fixtures and test support:
//! - [`reference::vcuuv`]: the thesis's Table 2.2 chain and docs/model.md §2's estimated depth
//!   profile in SI;
//! - [`strategies`]: proptest strategies for random chains, depth profiles, states,
//!   densities and speeds.
//!
//! All fallible functions return [`VerifyError`]; finite, valid input never panics and
//! never yields NaN (overflow is reported as [`VerifyError::Overflow`]).

#![warn(missing_docs)]

pub mod error;
pub mod reference;
pub mod strategies;

pub use error::{Result, VerifyError};
pub use reference::chain::{Chain, LinkParams, MAX_LINKS};
pub use reference::crba::mass_matrix;
pub use reference::depth::Depth;
pub use reference::ebt::{EbtMatrices, ebt_matrices, ebt_torque};
pub use reference::energy::kinetic_energy;
pub use reference::floating::FloatingChain;
pub use reference::integrate::{Sample, forward_dynamics, simulate};
pub use reference::rnea::{bias_torque, inverse_dynamics};
