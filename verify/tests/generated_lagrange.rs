//! Property 3: the generated inverse dynamics satisfies Lagrange's equations,
//! τ = d/dt ∂L/∂q̇ − ∂L/∂q with L = T (no potential energy in the horizontal plane), T from
//! the forward kinematics of the link centroids (`verify::kinetic_energy`), and both
//! derivatives taken by finite differences along random smooth trajectories
//! q_i(t) = c_i + a_i sin(ω_i t + φ_i).

mod common;

use common::{
    Case, Dynamics, Mutant, Mutation, ROUND, Scales, Trajectory, compare_vectors, derivative,
    derivative_error, unit,
};
use nalgebra::DVector;
use proptest::prelude::*;
use verify::{Chain, kinetic_energy};

/// Step for ∂T/∂q_i, rad: T(q + s e_i, q̇) = ½ q̇ᵀ H(q + s e_i) q̇ has every s-derivative
/// bounded by E = ½ |q̇|ᵀ S |q̇| ([`Scales`]) and values correct to ROUND · E, so the error is
/// E (h⁴/30 + 1.5 ROUND/h), about 3.2e-10 E at h = 5e-3.
const ANGLE_STEP: f64 = 5e-3;

/// Generalized momentum p = ∂T/∂q̇ at (q, q̇): T is exactly quadratic in q̇, so the central
/// difference [T(q̇ + e_i) − T(q̇ − e_i)] / 2 is exact up to rounding.
fn momentum(
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
) -> Result<DVector<f64>, verify::VerifyError> {
    let n = q.len();
    let mut p = DVector::zeros(n);
    for i in 0..n {
        let e = unit(n, i);
        let plus = kinetic_energy(chain, q, &(qd + &e))?;
        let minus = kinetic_energy(chain, q, &(qd - &e))?;
        p[i] = 0.5 * (plus - minus);
    }
    Ok(p)
}

/// Bound on |p_i⁽⁵⁾(t)| for p(t) = ∂T/∂q̇ (q(t), q̇(t)) = H(q(t)) q̇(t), from Cauchy's
/// estimate |p⁽⁵⁾| ≤ 5! max|p| / r⁵ over the strip |Im t| ≤ r, where p is analytic. There
/// |Im q_c| ≤ a_c sinh(ω_c r), so every cos(θ_a − θ_b) in H is at most cosh β with
/// β = Σ_c a_c sinh(ω_c r), |H_ij| ≤ s_ij cosh β, and |q̇_j| ≤ a_j ω_j cosh(ω_j r). The
/// radius r is chosen from a few multiples of 1/max ω to make the bound smallest.
fn momentum_fifth_derivative_bound(traj: &Trajectory, s: &nalgebra::DMatrix<f64>) -> DVector<f64> {
    let n = traj.offset.len();
    let top = traj.frequency.iter().copied().fold(0.0, f64::max);
    let mut best = DVector::from_element(n, f64::INFINITY);
    for multiple in [0.25, 0.5, 1.0, 2.0] {
        let r = multiple / top;
        let beta: f64 = (0..n)
            .map(|c| traj.amplitude[c] * (traj.frequency[c] * r).sinh())
            .sum();
        for i in 0..n {
            let max_p: f64 = beta.cosh()
                * (0..n)
                    .map(|j| {
                        let w = traj.frequency[j];
                        s[(i, j)] * traj.amplitude[j] * w * (w * r).cosh()
                    })
                    .sum::<f64>();
            best[i] = best[i].min(120.0 * max_p / r.powi(5));
        }
    }
    best
}

/// Checks τ(q, q̇, q̈) = d/dt ∂T/∂q̇ − ∂T/∂q at t = 0 on `traj`.
///
/// Tolerance, per joint, twice the sum of three bounds:
/// - d/dt p by the five-point rule in t, error h⁴ d5/30 + 1.5 δ_p/h with d5 from
///   [`momentum_fifth_derivative_bound`] and δ_p = ROUND · ½ vᵀ S v, v_j = a_j ω_j + 1
///   (the largest rates the momentum difference evaluates); the step h is the one of
///   1e-4 … 1e-2 s that minimizes this bound;
/// - ∂T/∂q_i as in [`ANGLE_STEP`];
/// - the generated τ's own rounding, ROUND of [`Scales::torque`].
fn check_lagrange(model: &dyn Dynamics, chain: &Chain, traj: &Trajectory) -> Result<(), String> {
    let n = chain.joints();
    let scales = Scales::new(chain);
    let (q, qd, qdd) = (traj.q(0.0), traj.qd(0.0), traj.qdd(0.0));

    let d5 = momentum_fifth_derivative_bound(traj, &scales.inertia);
    let reach = DVector::from_fn(n, |j, _| traj.amplitude[j] * traj.frequency[j] + 1.0);
    let delta_p = ROUND * scales.energy(&reach);
    let (step, time_error) = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2]
        .iter()
        .map(|&h| {
            let err = d5.map(|d| derivative_error(h, d, delta_p));
            (h, err)
        })
        .min_by(|a, b| a.1.max().total_cmp(&b.1.max()))
        .expect("non-empty list of steps");

    // A failing energy evaluation (overflow) becomes NaN, which the comparison reports.
    let p_dot = derivative(step, |t| {
        momentum(chain, &traj.q(t), &traj.qd(t))
            .unwrap_or_else(|_| DVector::from_element(n, f64::NAN))
    });
    let energy = scales.energy(&qd);
    let mut t_q = DVector::zeros(n);
    for i in 0..n {
        t_q[i] = derivative(ANGLE_STEP, |s| {
            kinetic_energy(chain, &(&q + s * unit(n, i)), &qd).unwrap_or(f64::NAN)
        });
    }
    let angle_error = derivative_error(ANGLE_STEP, energy, ROUND * energy);
    let lagrange = p_dot - t_q;
    let tol = 2.0 * (time_error.add_scalar(angle_error) + ROUND * scales.torque(&qd, &qdd));
    compare_vectors(
        "τ − (d/dt ∂L/∂q̇ − ∂L/∂q) (Lagrange)",
        &model.inverse_dynamics(&q, &qd, &qdd),
        &lagrange,
        &tol,
    )
}

fn case_and_trajectory() -> impl Strategy<Value = (Case, Trajectory)> {
    common::vacuum_case(1..=8).prop_flat_map(|c| {
        let n = c.joints();
        (Just(c), common::trajectory(n))
    })
}

proptest! {
    #![proptest_config(verify::strategies::config(48))]

    /// Random chains of 1 to 8 links on random trajectories.
    #[test]
    fn generated_inverse_dynamics_satisfies_lagrange((case, traj) in case_and_trajectory()) {
        let result = check_lagrange(&case.model(), &case.chain, &traj);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// The baked VCUUV.
    #[test]
    fn baked_vcuuv_satisfies_lagrange(traj in common::trajectory(4)) {
        let case = Case::vcuuv();
        let result = check_lagrange(&common::VCUUV, &case.chain, &traj);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// A fast VCUUV trajectory: every joint moving at 2–3 rad/s.
fn vcuuv_trajectory() -> Trajectory {
    Trajectory {
        offset: vec![0.3, -0.2, 0.4, -0.5],
        amplitude: vec![0.4, 0.5, 0.5, 0.5],
        frequency: vec![2.0, 2.5, 3.0, 2.2],
        phase: vec![0.3, 1.1, 2.0, 4.0],
    }
}

/// The check has teeth: inverse dynamics without its Coriolis term, one torque 1 % off,
/// and a model generated with a centroid 1 % off are rejected.
#[test]
fn lagrange_check_rejects_wrong_models() {
    let case = Case::vcuuv();
    let traj = vcuuv_trajectory();
    assert!(check_lagrange(&case.model(), &case.chain, &traj).is_ok());
    for mutation in [
        Mutation::InverseDynamicsWithoutCoriolis,
        Mutation::InverseDynamicsEntry(0),
        Mutation::InverseDynamicsEntry(3),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}"),
            check_lagrange(&mutant, &case.chain, &traj),
            "Lagrange",
        );
    }
    let shifted = case.with_link(1, |l| l.centroid *= 1.01);
    common::assert_rejects(
        "link 2 centroid 1 % off",
        check_lagrange(&shifted.model(), &case.chain, &traj),
        "Lagrange",
    );
}
