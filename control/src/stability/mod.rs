//! Stability of the simulated closed loop and of its numerical integration, one idea per
//! file:
//!
//! - [`exponential`]: the exact step of a linear loop ([`ExponentialStep`], stable at any step)
//!   and the zero-order hold ([`zero_order_hold`]).
//! - [`rk4`]: RK4's stability region and the step a nonlinear or saturated loop can bear,
//!   chosen from the loop's eigenvalues ([`StepChoice`]).
//! - [`eigenvalues`]: the eigenvalues that decide it: the loop with clamped joints and every
//!   saturation pattern, the Jacobian of a nonlinear loop, the sampled loop of a digital
//!   controller, the loop with actuator lags.
//! - [`realism`]: how a design compares with the hardware that must run it ([`Realism`], in
//!   sentences).
//! - [`divergence`]: why a run diverged, physical or numerical ([`Divergence`]).
//! - [`format`]: the numbers in their messages ([`complex`], [`duration`]).
//!
//! Every item is re-exported here, so `control::stability::StepChoice` and the like name it.

pub mod divergence;
pub mod eigenvalues;
pub mod exponential;
pub mod format;
pub mod realism;
pub mod rk4;

pub use divergence::Divergence;
pub use eigenvalues::{
    EXHAUSTIVE_PATTERNS, clamped_loop_eigenvalues, jacobian_eigenvalues, lagged_loop_eigenvalues,
    lowest_stable_rate, rightmost, sampled_loop_eigenvalues, saturation_eigenvalues,
    spectral_radius, step_eigenvalues,
};
pub use exponential::{ExponentialStep, zero_order_hold};
pub use format::{complex, complex_with, duration};
pub use realism::{Realism, SampledLoop};
pub use rk4::{
    Integrator, RK4_REAL_BOUNDARY, STEP_MARGIN, StepChoice, StepRule, rk4_amplification,
    rk4_stability_function, rk4_stable_step,
};
