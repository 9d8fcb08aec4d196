//! Property 2: the generated Coriolis terms follow from the generated H alone.
//!
//! - c(q, q̇) equals the Christoffel formula c_i = Σ_jk (∂H_ij/∂q_k − ½ ∂H_jk/∂q_i) q̇_j q̇_k
//!   (docs/model.md §4.3, eq 2.15–2.16), with ∂H/∂q_k from central finite differences of the
//!   generated H;
//! - Ḣ − 2C is skew-symmetric, with Ḣ = d/dt H(q + t q̇) from finite differences along q̇;
//! - C q̇ = c (C is a factorization of the Coriolis vector).
//!
//! Skew symmetry alone does not pin C down (C + K passes for any skew K) and C q̇ = c alone
//! does not either (Cᵀ fails skew symmetry only through the C q̇ check, see the mutation
//! test), so both are checked.

mod common;

use common::{
    Case, Dynamics, Mutant, Mutation, ROUND, Scales, State, compare, compare_vectors, derivative,
    derivative_error, unit,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use verify::Chain;

/// Finite-difference step for ∂H/∂q, rad. The error of the five-point derivative of an
/// entry H_ij is at most s_ij (h⁴/30 + 1.5 ROUND/h) ([`Scales`]: every q-derivative of H_ij
/// along a unit direction is bounded by s_ij, and values carry ROUND · s_ij of rounding);
/// h = 5e-3 nearly minimizes it: 2.1e-11 + 3.0e-10 ≈ 3.2e-10 of s_ij.
const STEP: f64 = 5e-3;

/// Checks the three Coriolis identities at (q, q̇) using only the model's own outputs; the
/// chain supplies the magnitude bounds of [`Scales`] for the tolerances.
fn check_coriolis(
    model: &dyn Dynamics,
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
) -> Result<(), String> {
    let n = q.len();
    let scales = Scales::new(chain);
    // Relative error bound of one finite-difference derivative of H (see STEP).
    let fd = derivative_error(STEP, 1.0, ROUND);

    // Christoffel: the error of each ∂_k H_ij is fd · s_ij, so the formula's error is
    // fd · Σ_jk (s_ij + ½ s_jk) |q̇_j||q̇_k| = fd · (the bound on |c_i|); the generated c
    // adds ROUND of the same bound. Tolerance: twice the sum, for the rounding of the sums.
    let dh: Vec<DMatrix<f64>> = (0..n)
        .map(|k| derivative(STEP, |t| model.inertia(&(q + t * unit(n, k)))))
        .collect();
    let christoffel = DVector::from_fn(n, |i, _| {
        let mut sum = 0.0;
        for j in 0..n {
            for k in 0..n {
                sum += (dh[k][(i, j)] - 0.5 * dh[i][(j, k)]) * qd[j] * qd[k];
            }
        }
        sum
    });
    let c = model.coriolis(q, qd);
    let c_bound = scales.coriolis(qd);
    compare_vectors(
        "c − Christoffel formula",
        &c,
        &christoffel,
        &(2.0 * (fd + ROUND) * &c_bound),
    )?;

    // Skew symmetry: Ḣ along q̇ with step STEP/|q̇|₁ in t, so that the step along the unit
    // direction q̇/|q̇|₁ is STEP; the error of Ḣ_ij is then |q̇|₁ · fd · s_ij. The generated
    // C_ij carries ROUND of its bound ([`Scales::coriolis_matrix`]).
    let speed = qd.abs().sum();
    let h_dot = if speed > 0.0 {
        derivative(STEP / speed, |t| model.inertia(&(q + t * qd)))
    } else {
        DMatrix::zeros(n, n)
    };
    let cm = model.coriolis_matrix(q, qd);
    let cm_bound = scales.coriolis_matrix(qd);
    let n_mat = &h_dot - 2.0 * &cm;
    let skew_tol = DMatrix::from_fn(n, n, |i, j| {
        2.0 * (2.0 * speed * fd * scales.inertia[(i, j)]
            + 2.0 * ROUND * (cm_bound[(i, j)] + cm_bound[(j, i)]))
    });
    compare(
        "(Ḣ − 2C) + (Ḣ − 2C)ᵀ (skew symmetry)",
        &(&n_mat + n_mat.transpose()),
        &DMatrix::zeros(n, n),
        &skew_tol,
    )?;

    // C q̇ = c, to the rounding of both sides.
    let row_bound = cm_bound.clone() * qd.abs() + &c_bound;
    compare_vectors(
        "C q̇ − c (factorization)",
        &(&cm * qd),
        &c,
        &(2.0 * ROUND * row_bound),
    )
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// Random chains of 1 to 8 links at random states.
    #[test]
    fn generated_coriolis_terms_follow_from_h(
        (case, state) in common::with_state(common::vacuum_case(1..=8))
    ) {
        let result = check_coriolis(&case.model(), &case.chain, &state.q(), &state.qd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The baked VCUUV.
    #[test]
    fn baked_vcuuv_coriolis_terms_follow_from_h(state in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_coriolis(&common::VCUUV, &case.chain, &state.q(), &state.qd());
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// A bent, fast VCUUV state with sizeable Coriolis terms in every joint.
fn vcuuv_state() -> State {
    State::new(&[0.3, -0.2, 0.4, -0.5], &[1.0, -2.0, 3.0, -4.0], &[0.0; 4])
}

/// The check has teeth, and each of its three parts fires on its own kind of error:
/// c 1 % off (Christoffel), one entry of C 1 % off (skew symmetry, checked before the
/// factorization), and C transposed, which keeps Ḣ − 2Cᵀ = C − Cᵀ skew and is caught only
/// by C q̇ = c.
#[test]
fn coriolis_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    assert!(check_coriolis(&case.model(), &case.chain, &s.q(), &s.qd()).is_ok());
    for (mutation, part) in [
        (Mutation::CoriolisEntry(1), "Christoffel"),
        (Mutation::CoriolisEntry(3), "Christoffel"),
        (Mutation::CoriolisMatrixEntry(1, 2), "skew"),
        (Mutation::CoriolisMatrixEntry(3, 0), "skew"),
        (Mutation::CoriolisMatrixTransposed, "factorization"),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_coriolis(&mutant, &case.chain, &s.q(), &s.qd()),
            part,
        );
    }
}
