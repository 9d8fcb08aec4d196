//! Property 6: hydrodynamics.
//!
//! - Λ, Ω, E of the generated model (derived symbolically, m_a' terms integrated by parts,
//!   fed with per-link moments of m_a) equal the linear map obtained by integrating the EBT
//!   force density of docs/model.md §5 block D directly over the links
//!   (`verify::ebt_matrices`), for random depth tables, densities and speeds; the
//!   hydrodynamic torque at random states equals `verify::ebt_torque`; M = Λ + H(0).
//! - The linear forward dynamics solves M q̈ + Ω q̇ + E q = τ with the reference matrices,
//!   and A, B equal its numerical Jacobian.
//!
//! Both hold the loop model (`models::AnyChain`) at 1 to 16 links and the committed
//! snapshot `generated/snapshots/vcuuv.rs`, compiled here from its text, too.

mod common;

use common::{
    Case, Dynamics, EPS, Mutant, Mutation, ROUND, Scales, State, compare, compare_vectors, unit,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use std::f64::consts::FRAC_PI_4;
use verify::{Chain, LinkParams, ebt_matrices, ebt_torque, mass_matrix};

/// The committed snapshot of the baked VCUUV module, compiled from its text.
#[allow(dead_code, clippy::all)] // only the `Dynamics` value is exercised here
mod snapshot {
    include!("../../generated/snapshots/vcuuv.rs");
}

/// Relative rounding allowed for one evaluation of an EBT quantity against its bound
/// ([`HydroBounds`]). tests/ebt.rs shows the direct integral and an independent by-parts
/// evaluation agree to 1e-12 of these bounds (the m_a and m_a' terms can cancel, so the
/// bound, not the result, sets the rounding); the generated code and the reference are
/// each within that, so comparisons use twice it.
const EBT_ROUND: f64 = 1e-12;

/// Bounds on the hydrodynamic terms: with S = max m_a + TV(m_a) over the profile (kg/m;
/// TV the total variation ∫ |m_a'|, from the knot values since m_a is monotone between
/// knots) and the tail length X, |Λ_ij| ≤ S X³, |Ω_ij| ≤ 2U S X², |E_ij| ≤ U² S X, because
/// the displacement per unit q_i is at most X and its slope at most 1.
struct HydroBounds {
    lambda: f64,
    omega: f64,
    stiffness: f64,
}

impl HydroBounds {
    fn new(case: &Case) -> HydroBounds {
        let ma: Vec<f64> = case
            .depth
            .depths()
            .iter()
            .map(|s| FRAC_PI_4 * case.rho * s * s)
            .collect();
        let max = ma.iter().copied().fold(0.0, f64::max);
        let variation: f64 = ma.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
        let s = max + variation;
        let x = case.chain.tail_length();
        let u = case.speed;
        HydroBounds {
            lambda: s * x.powi(3),
            omega: 2.0 * u * s * x * x,
            stiffness: u * u * s * x,
        }
    }

    /// Bound on the terms of the hydrodynamic torque at a state, N·m, per joint.
    fn torque(&self, s: &State) -> f64 {
        let l1 = |v: &[f64]| v.iter().map(|x| x.abs()).sum::<f64>();
        self.lambda * l1(&s.qdd) + self.omega * l1(&s.qd) + self.stiffness * l1(&s.q)
    }
}

/// Checks Λ, Ω, E and M against direct integration, and the hydrodynamic torque
/// τ_hydro − τ_rigid against `ebt_torque` at `state`. Tolerances: 2 · EBT_ROUND of the
/// [`HydroBounds`] (both sides' rounding), plus for quantities that include rigid terms
/// 2 · ROUND of their [`Scales`].
fn check_hydro(model: &dyn Dynamics, case: &Case, state: &State) -> Result<(), String> {
    let n = case.joints();
    let fail = |e: verify::VerifyError| e.to_string();
    let reference = ebt_matrices(&case.chain, &case.depth, case.rho, case.speed).map_err(fail)?;
    let bounds = HydroBounds::new(case);
    let scales = Scales::new(&case.chain);
    let tol = |b: f64| DMatrix::from_element(n, n, 2.0 * EBT_ROUND * b);
    let (lambda, omega, stiffness) = model.hydro();
    compare(
        "Λ − direct EBT",
        &lambda,
        &reference.added_mass,
        &tol(bounds.lambda),
    )?;
    compare(
        "Ω − direct EBT",
        &omega,
        &reference.damping,
        &tol(bounds.omega),
    )?;
    compare(
        "E − direct EBT",
        &stiffness,
        &reference.stiffness,
        &tol(bounds.stiffness),
    )?;
    let h0 = mass_matrix(&case.chain, &DVector::zeros(n)).map_err(fail)?;
    compare(
        "M − (Λ + H(0))",
        &model.mass_linear(),
        &(&reference.added_mass + h0),
        &(tol(bounds.lambda) + 2.0 * ROUND * &scales.inertia),
    )?;
    let (q, qd, qdd) = (state.q(), state.qd(), state.qdd());
    let hydro = model.inverse_dynamics_hydro(&q, &qd, &qdd) - model.inverse_dynamics(&q, &qd, &qdd);
    let expected = ebt_torque(
        &case.chain,
        &case.depth,
        case.rho,
        case.speed,
        &q,
        &qd,
        &qdd,
    )
    .map_err(fail)?;
    let tol =
        (4.0 * ROUND * scales.torque(&qd, &qdd)).add_scalar(2.0 * EBT_ROUND * bounds.torque(state));
    compare_vectors("τ_hydro − direct EBT torque", &hydro, &expected, &tol)
}

/// 2-norm condition number of a symmetric positive definite matrix.
fn condition(m: &DMatrix<f64>) -> f64 {
    let eig = m.clone().symmetric_eigenvalues();
    eig.max() / eig.min()
}

/// Checks the linear model F against the reference matrices, then A and B against the
/// numerical Jacobian of the generated forward_dynamics_linear.
///
/// 1. Residual: q̈ = F(q, q̇, τ) must satisfy M q̈ + Ω q̇ + E q = τ with the reference M, Ω,
///    E. A backward-stable solve leaves a residual of a few ε of |M||q̈| with its own M,
///    and the generated matrices differ from the reference by the rounding of
///    [`check_hydro`], so the tolerance is 4 · (EBT_ROUND bounds + ROUND s_ij) · |q̈| and
///    alike for the Ω, E terms, plus 4 · EBT_ROUND |τ|.
/// 2. Jacobian: F is affine, so the central difference [F(x + e_j) − F(x − e_j)] / 2 about
///    x = 0 with unit step has no truncation error; it is −M⁻¹E e_j, −M⁻¹Ω e_j and M⁻¹ e_j
///    for the q, q̇ and τ columns. The upper blocks [0 I] of A and [0] of B are then exact.
///    Both the difference and the generated A, B come from backward-stable solves with M,
///    whose forward error is at most a small multiple of n ε κ(M) ‖M⁻¹‖ ‖b‖ for right-hand
///    side b; the tolerance on each column (2-norm) is 64 n ε κ(M) ‖M⁻¹‖ ‖b‖ with b the
///    reference E e_j, Ω e_j or e_j.
fn check_state_space(
    model: &dyn Dynamics,
    case: &Case,
    state: &State,
    tau: &DVector<f64>,
) -> Result<(), String> {
    let n = case.joints();
    let fail = |e: verify::VerifyError| e.to_string();
    let reference = ebt_matrices(&case.chain, &case.depth, case.rho, case.speed).map_err(fail)?;
    let bounds = HydroBounds::new(case);
    let scales = Scales::new(&case.chain);
    let m = &reference.added_mass + mass_matrix(&case.chain, &DVector::zeros(n)).map_err(fail)?;

    let (q, qd) = (state.q(), state.qd());
    let qdd = model.forward_dynamics_linear(&q, &qd, tau);
    let residual = &m * &qdd + &reference.damping * &qd + &reference.stiffness * &q - tau;
    let m_bound = scales.inertia.add_scalar(bounds.lambda);
    let term_bound = &m_bound * qdd.abs()
        + DVector::from_element(
            n,
            bounds.omega * qd.abs().sum() + bounds.stiffness * q.abs().sum(),
        );
    let tol = 4.0 * (EBT_ROUND + ROUND) * term_bound + 4.0 * EBT_ROUND * tau.abs();
    compare_vectors(
        "M q̈ + Ω q̇ + E q − τ (linear residual)",
        &residual,
        &DVector::zeros(n),
        &tol,
    )?;

    let zero = DVector::zeros(n);
    let f = |q: &DVector<f64>, qd: &DVector<f64>, tau: &DVector<f64>| {
        model.forward_dynamics_linear(q, qd, tau)
    };
    let mut a_fd = DMatrix::zeros(2 * n, 2 * n);
    let mut b_fd = DMatrix::zeros(2 * n, n);
    let kappa = condition(&m);
    let m_inv_norm = 1.0 / m.clone().symmetric_eigenvalues().min();
    let unit_tol = 64.0 * n as f64 * EPS * kappa * m_inv_norm;
    let mut a_tol = DMatrix::zeros(2 * n, 2 * n);
    let mut b_tol = DMatrix::zeros(2 * n, n);
    for j in 0..n {
        let e = unit(n, j);
        // Rows of the state derivative [q̇; q̈] with respect to q_j, q̇_j and τ_j.
        let dq = 0.5 * (f(&e, &zero, &zero) - f(&(-&e), &zero, &zero));
        let dqd = 0.5 * (f(&zero, &e, &zero) - f(&zero, &(-&e), &zero));
        let dtau = 0.5 * (f(&zero, &zero, &e) - f(&zero, &zero, &(-&e)));
        a_fd[(j, n + j)] = 1.0;
        a_fd.view_mut((n, j), (n, 1)).copy_from(&dq);
        a_fd.view_mut((n, n + j), (n, 1)).copy_from(&dqd);
        b_fd.view_mut((n, j), (n, 1)).copy_from(&dtau);
        a_tol
            .view_mut((n, j), (n, 1))
            .fill(unit_tol * reference.stiffness.column(j).norm());
        a_tol
            .view_mut((n, n + j), (n, 1))
            .fill(unit_tol * reference.damping.column(j).norm());
        b_tol.view_mut((n, j), (n, 1)).fill(unit_tol);
    }
    let (a, b) = model.state_space();
    compare("A − ∂(q̇, F)/∂(q, q̇) (state matrix)", &a, &a_fd, &a_tol)?;
    compare("B − ∂(q̇, F)/∂τ (input matrix)", &b, &b_fd, &b_tol)
}

fn hydro_case_and_state() -> impl Strategy<Value = (Case, State)> {
    common::with_state(common::hydro_case(1..=8))
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// Random chains, depth tables, densities, speeds and states.
    #[test]
    fn generated_hydrodynamics_equal_direct_ebt_integration((case, s) in hydro_case_and_state()) {
        let result = check_hydro(&case.model(), &case, &s);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// A, B equal the Jacobian of the linear forward dynamics, which solves model F. The
    /// torque is τ = M q̈ + Ω q̇ + E q of the state's q̈, computed from the generated terms.
    #[test]
    fn generated_state_space_is_the_jacobian_of_model_f((case, s) in hydro_case_and_state()) {
        let model = case.model();
        let tau = Dynamics::inverse_dynamics_hydro(&model, &s.q(), &s.qd(), &s.qdd());
        let result = check_state_space(&model, &case, &s, &tau);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The baked VCUUV with the docs/model.md §2 estimated depth profile.
    #[test]
    fn baked_vcuuv_hydrodynamics(s in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_hydro(&common::VCUUV, &case, &s);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        let tau = DVector::from_column_slice(&s.qdd);
        let result = check_state_space(&common::VCUUV, &case, &s, &tau);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The loop model: random chains of 1 to 16 links, depth tables, densities, speeds
    /// and states; Λ, Ω, E, M, the hydrodynamic torque and model F with A, B.
    #[test]
    fn loop_model_hydrodynamics_equal_direct_ebt_integration(
        (case, s) in common::with_state(common::hydro_case(1..=16))
    ) {
        let model = case.loop_model();
        let result = check_hydro(&model, &case, &s);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        let tau = Dynamics::inverse_dynamics_hydro(&model, &s.q(), &s.qd(), &s.qdd());
        let result = check_state_space(&model, &case, &s, &tau);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The committed snapshot with the docs/model.md §2 estimated depth profile.
    #[test]
    fn committed_snapshot_hydrodynamics(s in common::state(4)) {
        let case = Case::vcuuv();
        let result = check_hydro(&snapshot::vcuuv::Model, &case, &s);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
        let tau = DVector::from_column_slice(&s.qdd);
        let result = check_state_space(&snapshot::vcuuv::Model, &case, &s, &tau);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// A 12-link tail (beyond the precompiled modules) in sea water at 1.4 m/s, its depth
/// growing linearly from 0.05 m to 0.3 m.
fn twelve_link_tail() -> Case {
    let links: Vec<LinkParams> = (0..12)
        .map(|i| {
            let x = i as f64;
            LinkParams {
                mass: 1.5 + 0.5 * (x * 0.7).cos(),
                inertia: 0.01 + 0.004 * (x * 0.9).sin(),
                length: 0.12,
                centroid: 0.05,
            }
        })
        .collect();
    let chain = Chain::new(links).expect("valid chain");
    let tail = chain.tail_length();
    let depth = verify::Depth::new(vec![0.0, 0.5 * tail, tail], vec![0.05, 0.2, 0.3])
        .expect("valid profile");
    Case {
        chain,
        depth,
        rho: 1025.0,
        speed: 1.4,
    }
}

/// The hydrodynamics checks have teeth on the loop model: a 12-link loop model built with
/// link 12's first moment ∫x m_a 1 % off, or with its trailing-edge m_a(l) dropped, or at a
/// speed 1 % off, is rejected by the direct EBT integration or by model F.
#[test]
fn hydro_checks_reject_wrong_loop_models() {
    let case = twelve_link_tail();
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
    let right = case.loop_model();
    assert_eq!(check_hydro(&right, &case, &s), Ok(()));
    assert_eq!(check_state_space(&right, &case, &s, &tau), Ok(()));
    // A loop model built from given moments and speed, everything else as `case`.
    let built = |moments: Vec<[f64; 5]>, speed: f64| {
        let moments = moments
            .into_iter()
            .map(dynamics::Moments::from_array)
            .collect();
        let p = models::Parameters::try_new(case.links(), moments, speed).expect("valid");
        models::AnyChain::from_constants(
            &models::Constants::evaluate(common::derivation(n), &p).expect("tables"),
        )
    };
    let mut moments = case.moments();
    moments[11][1] *= 1.01;
    let shifted = built(moments, case.speed);
    common::assert_rejects(
        "link 12 ∫x m_a 1 % off",
        check_hydro(&shifted, &case, &s),
        "direct EBT",
    );
    common::assert_rejects(
        "link 12 ∫x m_a 1 % off (model F)",
        check_state_space(&shifted, &case, &s, &tau),
        "linear residual",
    );
    let mut moments = case.moments();
    moments[11][4] = 0.0;
    common::assert_rejects(
        "link 12 m_a(l) dropped",
        check_hydro(&built(moments, case.speed), &case, &s),
        "direct EBT",
    );
    common::assert_rejects(
        "speed 1 % off",
        check_hydro(&built(case.moments(), 1.01 * case.speed), &case, &s),
        "direct EBT",
    );
}

fn vcuuv_state() -> State {
    State::new(
        &[0.3, -0.2, 0.4, -0.5],
        &[1.0, -2.0, 3.0, -4.0],
        &[5.0, -3.0, 8.0, 2.0],
    )
}

/// The hydrodynamics check has teeth: Λ, Ω 1 % off in one entry, one entry of E with its
/// sign flipped, the hydrodynamic torque without Ω q̇, and models generated from wrong
/// moments (the trailing-edge value m_a(l) of the fin dropped — the by-parts boundary
/// term — or the fin's first moment 1 % off) are rejected.
#[test]
fn hydro_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    assert!(check_hydro(&case.model(), &case, &s).is_ok());
    for (mutation, part) in [
        (Mutation::AddedMassEntry(1, 2), "Λ"),
        (Mutation::DampingEntry(0, 3), "Ω"),
        (Mutation::StiffnessSignFlipped(2, 1), "E"),
        (Mutation::InverseHydroWithoutDamping, "τ_hydro"),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_hydro(&mutant, &case, &s),
            part,
        );
    }
    let mut moments = case.moments();
    moments[3][4] = 0.0;
    let dropped = common::runtime(&case.links(), &moments, case.speed);
    common::assert_rejects(
        "fin m_a(l) dropped",
        check_hydro(&dropped, &case, &s),
        "direct EBT",
    );
    let mut moments = case.moments();
    moments[3][1] *= 1.01;
    let shifted = common::runtime(&case.links(), &moments, case.speed);
    common::assert_rejects(
        "fin ∫x m_a 1 % off",
        check_hydro(&shifted, &case, &s),
        "direct EBT",
    );
}

/// The state-space check has teeth: A, B 1 % off in one entry of their lower blocks, a
/// linear forward dynamics 1 % off in one acceleration, and a model built from wrong
/// moments (so that its F is consistent with its own A, B but not with the physics) are
/// rejected.
#[test]
fn state_space_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    let tau = DVector::from_vec(vec![20.0, -10.0, 5.0, 2.0]);
    assert!(check_state_space(&case.model(), &case, &s, &tau).is_ok());
    for (mutation, part) in [
        (Mutation::StateMatrixEntry(5, 1), "state matrix"),
        (Mutation::StateMatrixEntry(7, 6), "state matrix"),
        (Mutation::InputMatrixEntry(6, 2), "input matrix"),
        (Mutation::ForwardLinearEntry(1), "linear residual"),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_state_space(&mutant, &case, &s, &tau),
            part,
        );
    }
    let mut moments = case.moments();
    moments[2][2] *= 1.01;
    let wrong = common::runtime(&case.links(), &moments, case.speed);
    common::assert_rejects(
        "link 3 ∫x² m_a 1 % off",
        check_state_space(&wrong, &case, &s, &tau),
        "linear residual",
    );
}

/// M = Λ + H(0) has teeth: an M with one entry 1 % off (a coupling and the fin's diagonal),
/// without its added mass (M = H(0)), or with the added mass's sign flipped (M = H(0) − Λ)
/// is rejected, and by the M part of the check: Λ, Ω and E, which the mutant leaves alone,
/// pass before it.
#[test]
fn mass_linear_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    assert!(check_hydro(&case.model(), &case, &s).is_ok());
    for mutation in [
        Mutation::MassLinearEntry(0, 1),
        Mutation::MassLinearEntry(3, 3),
        Mutation::MassLinearWithoutAddedMass,
        Mutation::MassLinearAddedMassSignFlipped,
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_hydro(&mutant, &case, &s),
            "M − (Λ + H(0))",
        );
    }
}
