//! Property 7: forward dynamics inverts inverse dynamics, for the rigid chain
//! (τ = H q̈ + c) and for the chain with the linear EBT load
//! (τ = (H + Λ) q̈ + c + Ω q̇ + E q), to 1e-10 relative.
//!
//! "Relative" is made precise both ways round:
//! - backward: τ → q̈ = FD(τ) → ID(q̈) reproduces τ to 1e-10 of the size of the terms
//!   |H + Λ||q̈| + |c| + |Ω||q̇| + |E||q| + |τ| (componentwise), independent of conditioning;
//! - forward: q̈ → τ = ID(q̈) → FD(τ) reproduces q̈ to max(1e-10, 64 n ε κ) of |q̈|∞, κ the
//!   2-norm condition number of the solved matrix (H or H + Λ): no solver can do better
//!   than ε κ, and random chains reach κ ≈ 1e8 (a 50 kg link next to a 1e-4 kg·m² fin).
//!
//! The same round trips hold the loop model (`models::AnyChain`) at 1 to 16 links and
//! the committed snapshot `generated/snapshots/vcuuv.rs`; with the inverse dynamics held
//! to Newton–Euler and the EBT integration (`generated_reference.rs`,
//! `generated_hydro.rs`), they pin the forward dynamics to the references.

mod common;

use common::{Case, Dynamics, EPS, Mutant, Mutation, State, compare_vectors};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

/// The committed snapshot of the baked VCUUV module, compiled from its text.
#[allow(dead_code, clippy::all)] // only the `Dynamics` value is exercised here
mod snapshot {
    include!("../../generated/snapshots/vcuuv.rs");
}

/// Required relative accuracy of the round trips.
const REL: f64 = 1e-10;

fn condition(m: &DMatrix<f64>) -> f64 {
    let eig = m.clone().symmetric_eigenvalues();
    eig.max() / eig.min()
}

/// Which pair of functions is checked.
#[derive(Debug, Clone, Copy)]
enum Plant {
    /// forward_dynamics / inverse_dynamics.
    Rigid,
    /// forward_dynamics_hydro / inverse_dynamics_hydro.
    Hydro,
}

/// Checks both round trips at `state` for the chosen plant; `tau` seeds the backward trip.
fn check_inversion(
    model: &dyn Dynamics,
    plant: Plant,
    state: &State,
    tau: &DVector<f64>,
) -> Result<(), String> {
    let n = model.links();
    let (q, qd, qdd) = (state.q(), state.qd(), state.qdd());
    let (lambda, omega, stiffness) = match plant {
        Plant::Rigid => (
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
            DMatrix::zeros(n, n),
        ),
        Plant::Hydro => model.hydro(),
    };
    let inverse = |a: &DVector<f64>| match plant {
        Plant::Rigid => model.inverse_dynamics(&q, &qd, a),
        Plant::Hydro => model.inverse_dynamics_hydro(&q, &qd, a),
    };
    let forward = |t: &DVector<f64>| match plant {
        Plant::Rigid => model.forward_dynamics(&q, &qd, t),
        Plant::Hydro => model.forward_dynamics_hydro(&q, &qd, t),
    };
    let matrix = model.inertia(&q) + &lambda;
    let fixed = model.coriolis(&q, &qd).abs() + omega.abs() * qd.abs() + stiffness.abs() * q.abs();
    let name = format!("{plant:?}");

    // Backward: ID(FD(τ)) = τ.
    let a = forward(tau);
    let back = inverse(&a);
    let size = matrix.abs() * a.abs() + &fixed + tau.abs();
    compare_vectors(
        &format!("{name}: ID(FD(τ)) − τ (backward)"),
        &back,
        tau,
        &(REL * size),
    )?;

    // Forward: FD(ID(q̈)) = q̈.
    let again = forward(&inverse(&qdd));
    let rel = REL.max(64.0 * n as f64 * EPS * condition(&matrix));
    let tol = DVector::from_element(n, rel * qdd.abs().max());
    compare_vectors(
        &format!("{name}: FD(ID(q̈)) − q̈ (forward)"),
        &again,
        &qdd,
        &tol,
    )
}

fn case_state_torque() -> impl Strategy<Value = (Case, State, Vec<f64>)> {
    cases_states_torques(1..=8)
}

fn cases_states_torques(
    links: std::ops::RangeInclusive<usize>,
) -> impl Strategy<Value = (Case, State, Vec<f64>)> {
    common::with_state(common::hydro_case(links)).prop_flat_map(|(c, s)| {
        let n = c.joints();
        (
            Just(c),
            Just(s),
            proptest::collection::vec(-50.0..=50.0_f64, n),
        )
    })
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// The loop model: random chains of 1 to 16 links, depth tables, speeds, states and
    /// torques (N·m).
    #[test]
    fn loop_model_forward_dynamics_inverts_inverse_dynamics(
        (case, s, tau) in cases_states_torques(1..=16)
    ) {
        let model = case.loop_model();
        let tau = DVector::from_vec(tau);
        for plant in [Plant::Rigid, Plant::Hydro] {
            let result = check_inversion(&model, plant, &s, &tau);
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }
    }

    /// The committed snapshot.
    #[test]
    fn committed_snapshot_forward_dynamics_inverts_inverse_dynamics(
        s in common::state(4),
        tau in proptest::collection::vec(-50.0..=50.0_f64, 4),
    ) {
        let tau = DVector::from_vec(tau);
        for plant in [Plant::Rigid, Plant::Hydro] {
            let result = check_inversion(&snapshot::vcuuv::Model, plant, &s, &tau);
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }
    }

    /// Random chains (with random depth tables and speeds), states and torques (N·m).
    #[test]
    fn generated_forward_dynamics_inverts_inverse_dynamics((case, s, tau) in case_state_torque()) {
        let model = case.model();
        let tau = DVector::from_vec(tau);
        for plant in [Plant::Rigid, Plant::Hydro] {
            let result = check_inversion(&model, plant, &s, &tau);
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }
    }

    /// The baked VCUUV.
    #[test]
    fn baked_vcuuv_forward_dynamics_inverts_inverse_dynamics(
        s in common::state(4),
        tau in proptest::collection::vec(-50.0..=50.0_f64, 4),
    ) {
        let tau = DVector::from_vec(tau);
        for plant in [Plant::Rigid, Plant::Hydro] {
            let result = check_inversion(&common::VCUUV, plant, &s, &tau);
            prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        }
    }
}

/// The check has teeth: one acceleration 1 % off, the Coriolis term dropped from the
/// rigid forward dynamics, one hydrodynamic acceleration 1 % off, and Ω q̇ dropped from
/// the hydrodynamic inverse dynamics are rejected, each for the intended plant.
#[test]
fn inversion_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = State::new(
        &[0.3, -0.2, 0.4, -0.5],
        &[1.0, -2.0, 3.0, -4.0],
        &[5.0, -3.0, 8.0, 2.0],
    );
    let tau = DVector::from_vec(vec![20.0, -10.0, 5.0, 2.0]);
    for plant in [Plant::Rigid, Plant::Hydro] {
        assert!(check_inversion(&case.model(), plant, &s, &tau).is_ok());
    }
    for (mutation, plant) in [
        (Mutation::ForwardDynamicsEntry(0), Plant::Rigid),
        (Mutation::ForwardDynamicsWithoutCoriolis, Plant::Rigid),
        (Mutation::InverseDynamicsEntry(2), Plant::Rigid),
        (Mutation::ForwardHydroEntry(3), Plant::Hydro),
        (Mutation::InverseHydroWithoutDamping, Plant::Hydro),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_inversion(&mutant, plant, &s, &tau),
            &format!("{plant:?}"),
        );
    }
}

/// The round trips have teeth on the loop model: a 12-link loop model with one
/// acceleration 1 % off, the Coriolis term dropped from its rigid forward dynamics, or
/// Ω q̇ dropped from its hydrodynamic inverse dynamics is rejected.
#[test]
fn inversion_check_rejects_wrong_loop_models() {
    let links = (0..12)
        .map(|i| {
            let x = i as f64;
            verify::LinkParams {
                mass: 1.5 + 0.5 * (x * 0.7).cos(),
                inertia: 0.01 + 0.004 * (x * 0.9).sin(),
                length: 0.12,
                centroid: 0.05,
            }
        })
        .collect();
    let chain = verify::Chain::new(links).expect("valid chain");
    let tail = chain.tail_length();
    let case = Case {
        depth: verify::Depth::new(vec![0.0, tail], vec![0.05, 0.3]).expect("valid profile"),
        chain,
        rho: 1025.0,
        speed: 1.4,
    };
    let n = case.joints();
    let s = State::new(
        &(0..n).map(|i| 0.2 * (i as f64).sin()).collect::<Vec<_>>(),
        &(0..n)
            .map(|i| 1.5 * (i as f64 * 0.5).cos())
            .collect::<Vec<_>>(),
        &(0..n)
            .map(|i| 4.0 * (i as f64 * 0.3).sin())
            .collect::<Vec<_>>(),
    );
    let tau = DVector::from_fn(n, |i, _| 10.0 * (i as f64 * 0.8).cos());
    for plant in [Plant::Rigid, Plant::Hydro] {
        assert_eq!(check_inversion(&case.loop_model(), plant, &s, &tau), Ok(()));
    }
    for (mutation, plant) in [
        (Mutation::ForwardDynamicsEntry(7), Plant::Rigid),
        (Mutation::ForwardDynamicsWithoutCoriolis, Plant::Rigid),
        (Mutation::ForwardHydroEntry(11), Plant::Hydro),
        (Mutation::InverseHydroWithoutDamping, Plant::Hydro),
    ] {
        let mutant = Mutant {
            model: case.loop_model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_inversion(&mutant, plant, &s, &tau),
            &format!("{plant:?}"),
        );
    }
}
