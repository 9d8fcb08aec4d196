//! Property 4: the generated H, c and τ match the independent numeric reference of this
//! crate — composite-rigid-body H (`verify::mass_matrix`) and recursive Newton–Euler c and
//! τ (`verify::bias_torque`, `verify::inverse_dynamics`) — which share no code with the
//! symbolic derivation.

mod common;

use common::{Case, Dynamics, Mutant, Mutation, ROUND, Scales, State, compare, compare_vectors};
use nalgebra::DVector;
use proptest::prelude::*;
use verify::{Chain, bias_torque, inverse_dynamics, mass_matrix};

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
    #![proptest_config(ProptestConfig::with_cases(64))]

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
