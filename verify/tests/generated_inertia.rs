//! Property 1: the generated H(q) is the Hessian in q̇ of the kinetic energy, with T
//! computed numerically from the forward kinematics of the link centroids
//! (`verify::kinetic_energy`: T = Σ ½ m |ṗ|² + ½ Ic ω², no symbolic code and no mass
//! matrix involved).

mod common;

use common::{Case, Dynamics, Mutant, Mutation, ROUND, Scales, State, compare, unit};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use verify::{Chain, kinetic_energy};

/// Checks H(q) = ∂²T/∂q̇² at joint angles `q` (rad) for the chain `chain`.
///
/// T is exactly quadratic in q̇, so the central second difference with step δ,
/// [T(δe_i + δe_j) − T(δe_i − δe_j) − T(−δe_i + δe_j) + T(−δe_i − δe_j)] / 4δ², equals
/// H_ij with no truncation error for any δ (for i = j it reads [T(2δe_i) + T(−2δe_i)] / 4δ²);
/// we take δ = 1 rad/s. Only rounding remains: each T at v = ±e_i ± e_j is at most
/// ½ |v|ᵀ S |v| = ½ (s_ii + 2 s_ij + s_jj) ([`Scales`]) and is computed to a relative
/// [`ROUND`] of that, and the generated H_ij to [`ROUND`] of s_ij, so
/// tol_ij = ROUND · (s_ii + 3 s_ij + s_jj).
fn check_inertia_is_energy_hessian(
    model: &dyn Dynamics,
    chain: &Chain,
    q: &DVector<f64>,
) -> Result<(), String> {
    let n = chain.joints();
    let energy = |v: DVector<f64>| kinetic_energy(chain, q, &v).map_err(|e| e.to_string());
    let mut hessian = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            let (ei, ej) = (unit(n, i), unit(n, j));
            hessian[(i, j)] = (energy(&ei + &ej)? - energy(&ei - &ej)? - energy(-&ei + &ej)?
                + energy(-&ei - &ej)?)
                / 4.0;
        }
    }
    let s = Scales::new(chain).inertia;
    let tol = DMatrix::from_fn(n, n, |i, j| {
        ROUND * (s[(i, i)] + 3.0 * s[(i, j)] + s[(j, j)])
    });
    compare("H − ∂²T/∂q̇² (Hessian)", &model.inertia(q), &hessian, &tol)
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// Random chains of 1 to 8 links at random angles.
    #[test]
    fn generated_inertia_is_the_hessian_of_kinetic_energy(
        (case, state) in common::with_state(common::vacuum_case(1..=8))
    ) {
        let result = check_inertia_is_energy_hessian(&case.model(), &case.chain, &state.q());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The baked VCUUV against Table 2.2's kinematics.
    #[test]
    fn baked_vcuuv_inertia_is_the_hessian_of_kinetic_energy(state in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_inertia_is_energy_hessian(&common::VCUUV, &case.chain, &state.q());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// A bent VCUUV pose: every entry of H is well away from zero.
fn vcuuv_pose() -> State {
    State::new(&[0.3, -0.2, 0.4, -0.5], &[0.0; 4], &[0.0; 4])
}

/// The check has teeth: a diagonal and an off-diagonal entry 1 % off, and a model
/// generated with one link's mass 1 % off, are all rejected.
#[test]
fn inertia_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let q = vcuuv_pose().q();
    assert!(check_inertia_is_energy_hessian(&case.model(), &case.chain, &q).is_ok());
    for mutation in [Mutation::InertiaEntry(3, 3), Mutation::InertiaEntry(1, 3)] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_inertia_is_energy_hessian(&mutant, &case.chain, &q),
            "Hessian",
        );
    }
    let heavy = case.with_link(2, |l| l.mass *= 1.01);
    common::assert_rejects(
        "link 3 mass 1 % off",
        check_inertia_is_energy_hessian(&heavy.model(), &case.chain, &q),
        "Hessian",
    );
    let shifted = case.with_link(3, |l| l.centroid *= 1.01);
    common::assert_rejects(
        "link 4 centroid 1 % off",
        check_inertia_is_energy_hessian(&shifted.model(), &case.chain, &q),
        "Hessian",
    );
}
