//! Property 4: the generated H, c and τ match the independent numeric reference of this
//! crate — composite-rigid-body H (`verify::mass_matrix`) and recursive Newton–Euler c and
//! τ (`verify::bias_torque`, `verify::inverse_dynamics`) — which share no code with the
//! symbolic derivation.
//!
//! The same check holds the loop model (`models::AnyChain`, the evaluator of every link
//! count beyond the precompiled 8) at 1 to 16 links, and the committed snapshot
//! `generated/snapshots/vcuuv.rs`, compiled here as it is written, at random states: a
//! snapshot regenerated from a wrong generator fails here even though the stale-snapshot
//! test in `generated/` accepts it.

mod common;

use common::{Case, Dynamics, Mutant, Mutation, ROUND, Scales, State, compare, compare_vectors};
use nalgebra::DVector;
use proptest::prelude::*;
use verify::{Chain, LinkParams, bias_torque, inverse_dynamics, mass_matrix};

/// The committed snapshot of the baked VCUUV module, compiled from its text.
#[allow(dead_code, clippy::all)] // only the `Dynamics` value is exercised here
mod snapshot {
    include!("../../generated/snapshots/vcuuv.rs");
}

/// Checks H, c and τ against CRBA and RNEA at (q, q̇, q̈).
///
/// Both sides are exact formulas evaluated in floating point, so they differ by rounding
/// only: each side is within ROUND of the magnitude bound of its quantity ([`Scales`]:
/// s_ij for H_ij, [`Scales::coriolis`] for c, [`Scales::torque`] for τ), and the
/// tolerance is the sum of the two, 2 · ROUND · bound.
fn check_against_reference(
    model: &dyn Dynamics,
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> Result<(), String> {
    let scales = Scales::new(chain);
    let fail = |e: verify::VerifyError| e.to_string();
    compare(
        "H − CRBA",
        &model.inertia(q),
        &mass_matrix(chain, q).map_err(fail)?,
        &(2.0 * ROUND * &scales.inertia),
    )?;
    compare_vectors(
        "c − RNEA bias",
        &model.coriolis(q, qd),
        &bias_torque(chain, q, qd).map_err(fail)?,
        &(2.0 * ROUND * scales.coriolis(qd)),
    )?;
    compare_vectors(
        "τ − RNEA",
        &model.inverse_dynamics(q, qd, qdd),
        &inverse_dynamics(chain, q, qd, qdd).map_err(fail)?,
        &(2.0 * ROUND * scales.torque(qd, qdd)),
    )
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// Random chains of 1 to 8 links at random states.
    #[test]
    fn generated_mechanics_match_newton_euler_and_crba(
        (case, s) in common::with_state(common::vacuum_case(1..=8))
    ) {
        let result = check_against_reference(&case.model(), &case.chain, &s.q(), &s.qd(), &s.qdd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The baked VCUUV against Table 2.2.
    #[test]
    fn baked_vcuuv_matches_newton_euler_and_crba(s in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_against_reference(&common::VCUUV, &case.chain, &s.q(), &s.qd(), &s.qdd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The loop model, random chains of 1 to 16 links at random states.
    #[test]
    fn loop_model_mechanics_match_newton_euler_and_crba(
        (case, s) in common::with_state(common::vacuum_case(1..=16))
    ) {
        let result = check_against_reference(&case.loop_model(), &case.chain, &s.q(), &s.qd(), &s.qdd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The committed snapshot against Table 2.2.
    #[test]
    fn committed_snapshot_matches_newton_euler_and_crba(s in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_against_reference(&snapshot::vcuuv::Model, &case.chain, &s.q(), &s.qd(), &s.qdd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// A 12-link chain (beyond the precompiled modules) with links of different sizes.
fn twelve_links() -> Case {
    let links = (0..12)
        .map(|i| {
            let x = i as f64;
            let length = 0.1 + 0.02 * (x * 1.3).sin().abs();
            LinkParams {
                mass: 2.0 + (x * 0.7).cos(),
                inertia: 0.01 + 0.005 * (x * 0.9).sin(),
                length,
                centroid: length * (0.3 + 0.04 * x),
            }
        })
        .collect();
    Case::vacuum(Chain::new(links).expect("valid chain"))
}

/// The check has teeth on the loop model too: a 12-link loop model built with link 11's
/// inertia 1 % off or link 10's mass 1 % off, held to the true chain, is rejected.
#[test]
fn reference_check_rejects_wrong_loop_models() {
    let case = twelve_links();
    let n = case.joints();
    let s = State::new(
        &(0..n).map(|i| 0.3 * (i as f64).sin()).collect::<Vec<_>>(),
        &(0..n)
            .map(|i| 2.0 * (i as f64 * 0.5).cos())
            .collect::<Vec<_>>(),
        &(0..n)
            .map(|i| 5.0 * (i as f64 * 0.3).sin())
            .collect::<Vec<_>>(),
    );
    let check = |model: &dyn Dynamics| {
        check_against_reference(model, &case.chain, &s.q(), &s.qd(), &s.qdd())
    };
    assert_eq!(check(&case.loop_model()), Ok(()));
    let spun = case.with_link(10, |l| l.inertia *= 1.01);
    common::assert_rejects("link 11 inertia 1 % off", check(&spun.loop_model()), "CRBA");
    let heavy = case.with_link(9, |l| l.mass *= 1.01);
    common::assert_rejects("link 10 mass 1 % off", check(&heavy.loop_model()), "CRBA");
}

/// The snapshot check resolves a baked constant a billionth off: held to Table 2.2 with
/// link 4's inertia 1e-9 relative off (as if the snapshot had baked that value), the
/// committed snapshot is rejected.
#[test]
fn snapshot_check_rejects_a_constant_a_billionth_off() {
    let case = Case::vcuuv();
    let s = State::new(
        &[0.3, -0.2, 0.4, -0.5],
        &[1.0, -2.0, 3.0, -4.0],
        &[5.0, -3.0, 8.0, 2.0],
    );
    let model = snapshot::vcuuv::Model;
    assert_eq!(
        check_against_reference(&model, &case.chain, &s.q(), &s.qd(), &s.qdd()),
        Ok(())
    );
    let off = case.with_link(3, |l| l.inertia *= 1.0 + 1e-9);
    common::assert_rejects(
        "Table 2.2 link 4 inertia 1e-9 off",
        check_against_reference(&model, &off.chain, &s.q(), &s.qd(), &s.qdd()),
        "CRBA",
    );
}

/// The check has teeth: H, c or τ 1 % off in one entry, τ without the Coriolis term, and a
/// model generated with one link's inertia 1 % off are rejected, each by the intended part.
#[test]
fn reference_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = State::new(
        &[0.3, -0.2, 0.4, -0.5],
        &[1.0, -2.0, 3.0, -4.0],
        &[5.0, -3.0, 8.0, 2.0],
    );
    assert!(check_against_reference(&case.model(), &case.chain, &s.q(), &s.qd(), &s.qdd()).is_ok());
    for (mutation, part) in [
        (Mutation::InertiaEntry(0, 2), "CRBA"),
        (Mutation::CoriolisEntry(2), "bias"),
        (Mutation::InverseDynamicsEntry(1), "τ − RNEA"),
        (Mutation::InverseDynamicsWithoutCoriolis, "τ − RNEA"),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_against_reference(&mutant, &case.chain, &s.q(), &s.qd(), &s.qdd()),
            part,
        );
    }
    let spun = case.with_link(3, |l| l.inertia *= 1.01);
    common::assert_rejects(
        "link 4 inertia 1 % off",
        check_against_reference(&spun.model(), &case.chain, &s.q(), &s.qd(), &s.qdd()),
        "CRBA",
    );
}
