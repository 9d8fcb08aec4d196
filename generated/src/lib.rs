//! Generated dynamics, produced at compile time by [`planar_chain::planar_chain!`]:
//! the VCUUV with its geometry baked into constants ([`vcuuv`]), generic chains of 1 to 8
//! links whose parameters are supplied at run time (`chain1` … `chain8`), and 12- and
//! 16-link chains with H, c and forward dynamics only (for the growth benchmarks).
//!
//! Every module with `inertia_and_coriolis`, `forward_dynamics` or `forward_dynamics_hydro`
//! also has its eight-state variant (`vcuuv::inertia_and_coriolis_x8` and so on;
//! structure of arrays, `q[i][k]` = joint i of state k, lane k bit for bit the scalar
//! result; docs/generator.md §16):
//!
//! ```
//! use generated::vcuuv;
//!
//! // Eight states: joint 2 at 0.1 rad · k in state k, all at rest.
//! let mut q = [[0.0; 8]; 4];
//! q[1] = core::array::from_fn(|k| 0.1 * k as f64);
//! let (h, c) = vcuuv::inertia_and_coriolis_x8(&q, &[[0.0; 8]; 4]);
//! let (h5, c5) = vcuuv::inertia_and_coriolis(&[0.0, 0.5, 0.0, 0.0], &[0.0; 4]);
//! assert_eq!(h[0][1][5], h5[0][1]);
//! assert_eq!(c[3][5], c5[3]);
//! ```
//!
//! [`vcuuv_regressor`] holds the VCUUV's identification regressors (docs/model.md §12):
//! `regressor(q, qd, qdd, u)`, the N × 8N matrix Y of τ = Y π in the standard parameters
//! named by `REGRESSOR_PARAMETERS`, and `base_regressor`, the N × (5N − 2) matrix Y_B of
//! τ = Y_B β in the exact base parameters (`BASE_PARAMETERS`, `BASE_FORMULAS`); `u` is the
//! swimming speed, m/s. With the geometry's own values both give model D's torque:
//!
//! ```
//! use generated::vcuuv_regressor as v;
//!
//! let (q, qd, qdd) = ([0.1, -0.2, 0.3, -0.4], [0.5, 0.1, -0.3, 0.8], [1.0, -2.0, 0.5, 3.0]);
//! let y = v::regressor(&q, &qd, &qdd, v::SPEED);
//! let yb = v::base_regressor(&q, &qd, &qdd, v::SPEED);
//! let tau = v::inverse_dynamics_hydro(&q, &qd, &qdd);
//! for i in 0..4 {
//!     let y_pi: f64 = (0..32).map(|p| y[i][p] * v::STANDARD_VALUES[p]).sum();
//!     let yb_beta: f64 = (0..v::BASE_PARAMETERS.len()).map(|b| yb[i][b] * v::BASE_VALUES[b]).sum();
//!     assert!((y_pi - tau[i]).abs() < 1e-9 * tau[i].abs().max(1.0));
//!     assert!((yb_beta - tau[i]).abs() < 1e-9 * tau[i].abs().max(1.0));
//! }
//! assert_eq!(v::BASE_PARAMETERS[0], "J1R");
//! ```
//!
//! Every complete module implements the [`dynamics::Dynamics`] interface: the baked one
//! on its unit struct `Model`, a run-time one on its `Params`. [`Precompiled`] picks the
//! module for a link count at run time; with the feature `choose`, [`dynamics_for`] picks
//! the fastest evaluator of a vehicle (this crate's modules, else `models`' loop model). One explicit-Euler step of the VCUUV's nonlinear
//! plant (rigid chain plus discrete EBT) under zero torque, through the interface:
//!
//! ```
//! use dynamics::Dynamics;
//!
//! fn step<D: Dynamics>(model: &D, q: &mut [f64], qd: &mut [f64], dt: f64) {
//!     let n = model.links();
//!     let (tau, mut qdd) = (vec![0.0; n], vec![0.0; n]);
//!     model.forward_dynamics_hydro(q, qd, &tau, &mut qdd);
//!     for i in 0..n {
//!         q[i] += dt * qd[i];
//!         qd[i] += dt * qdd[i];
//!     }
//! }
//!
//! let (mut q, mut qd) = ([0.0, 0.1, 0.0, -0.1], [0.0; 4]);
//! step(&generated::vcuuv::Model, &mut q, &mut qd, 1e-3);
//! assert!(qd.iter().all(|v| v.is_finite()));
//! assert_eq!(generated::vcuuv::Model.links(), 4);
//! ```

#![no_std]

planar_chain::planar_chain! { name = vcuuv, geometry = "../geometry/vcuuv.toml", params = baked, general = [derivatives] }

// The VCUUV of the as-printed reading (docs/model.md §14.4), baked the same way: the fixture of
// the tests whose expected values were derived on that reading.
planar_chain::planar_chain! { name = vcuuv_as_printed, geometry = "../geometry/vcuuv-as-printed.toml", params = baked }

planar_chain::planar_chain! { name = chain1, links = 1, general = [derivatives] }
planar_chain::planar_chain! { name = chain2, links = 2, general = [derivatives] }
planar_chain::planar_chain! { name = chain3, links = 3, general = [derivatives] }
planar_chain::planar_chain! { name = chain4, links = 4, general = [derivatives] }
planar_chain::planar_chain! { name = chain5, links = 5, general = [derivatives] }
planar_chain::planar_chain! { name = chain6, links = 6, general = [derivatives] }
planar_chain::planar_chain! { name = chain7, links = 7, general = [derivatives] }
planar_chain::planar_chain! { name = chain8, links = 8, general = [derivatives] }

// The VCUUV's identification regressors (docs/model.md §12), through the general emission
// path: Y and Y_B with the lengths baked in, beside the model-D torque they reproduce.
planar_chain::planar_chain! {
    name = vcuuv_regressor, geometry = "../geometry/vcuuv.toml", params = baked,
    functions = [inverse_dynamics_hydro], general = [regressor, base_regressor],
}

// Longer chains for the growth benchmarks (`benches`), with only what they measure.
planar_chain::planar_chain! { name = chain12, links = 12, functions = [inertia, coriolis, inertia_and_coriolis, forward_dynamics] }
planar_chain::planar_chain! { name = chain16, links = 16, functions = [inertia, coriolis, inertia_and_coriolis, forward_dynamics] }

mod dispatch;
pub use dispatch::{MAX_RUNTIME_LINKS, Precompiled, PrecompiledError};

#[cfg(feature = "choose")]
extern crate std;
#[cfg(feature = "choose")]
mod choose;
#[cfg(feature = "choose")]
pub use choose::{ChooseError, dynamics_for, dynamics_of, with_loads};
