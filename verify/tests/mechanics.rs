//! Self-consistency of the in-vacuo mechanics: the kinetic energy from forward kinematics,
//! recursive Newton–Euler and the composite-rigid-body algorithm are three independent
//! routes to the same dynamics, checked against each other on random chains and states.

use nalgebra::{DMatrix, DVector, linalg::Cholesky};
use proptest::prelude::*;
use verify::strategies::{self, JointState};
use verify::{Chain, bias_torque, forward_dynamics, inverse_dynamics, kinetic_energy, mass_matrix};

/// Machine epsilon, the unit of every rounding tolerance below.
const EPS: f64 = f64::EPSILON;

fn unit(n: usize, i: usize) -> DVector<f64> {
    let mut e = DVector::zeros(n);
    e[i] = 1.0;
    e
}

/// Five-point central difference of a scalar function: f'(0) with truncation error
/// h⁴ f⁽⁵⁾/30 and rounding error about 1.5 ε max|f| / h.
fn derivative(h: f64, f: impl Fn(f64) -> f64) -> f64 {
    (f(-2.0 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2.0 * h)) / (12.0 * h)
}

fn energy(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
    kinetic_energy(chain, q, qd).unwrap()
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// H from CRBA equals ∂²T/∂q̇² with T from forward kinematics.
    ///
    /// T is exactly quadratic in q̇, so the central second difference
    /// [T(+δe_i+δe_j) − T(+δe_i−δe_j) − T(−δe_i+δe_j) + T(−δe_i−δe_j)] / 4δ² around any q̇
    /// equals H_ij with no truncation error, for any δ. Only rounding remains: each T is a
    /// sum of positive terms, each with a relative error of a few tens of ε for N ≤ 8, so
    /// the difference is off by at most ~4 · 50 ε · T_max / 4δ². We take δ = 1 rad/s and
    /// allow 200 ε T_max / δ² (T_max the largest energy evaluated; measured: at most 0.9 ε T_max).
    #[test]
    fn crba_is_the_hessian_of_kinetic_energy((chain, s) in strategies::chain_and_state(1..=8)) {
        let n = chain.joints();
        let h = mass_matrix(&chain, &s.q).unwrap();
        let delta = 1.0;
        let mut t_max: f64 = 0.0;
        let mut t = |v: DVector<f64>| {
            let e = energy(&chain, &s.q, &v);
            t_max = t_max.max(e);
            e
        };
        let mut hessian = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                let (ei, ej) = (delta * unit(n, i), delta * unit(n, j));
                hessian[(i, j)] = (t(&s.qd + &ei + &ej) - t(&s.qd + &ei - &ej)
                    - t(&s.qd - &ei + &ej)
                    + t(&s.qd - &ei - &ej))
                    / (4.0 * delta * delta);
            }
        }
        let tol = 200.0 * EPS * t_max / (delta * delta);
        let err = (&h - &hessian).abs().max();
        prop_assert!(err <= tol, "max |H − ∂²T/∂q̇²| = {err:e} > {tol:e}\nH = {h}\nhessian = {hessian}");
    }

    /// RNEA is affine in q̈ with slope H: ID(q, q̇, q̈) = H q̈ + c, c = ID(q, q̇, 0), and the
    /// columns ID(q, 0, e_j) reproduce the CRBA matrix (so RNEA's H is symmetric).
    ///
    /// Both sides are computed in O(N) or O(N²) roundings of terms bounded by
    /// |H| |q̈| + |c|; 1000 ε of that scale covers them.
    #[test]
    fn rnea_is_affine_in_acceleration((chain, s) in strategies::chain_and_state(1..=8)) {
        let n = chain.joints();
        let h = mass_matrix(&chain, &s.q).unwrap();
        let c = bias_torque(&chain, &s.q, &s.qd).unwrap();
        let tau = inverse_dynamics(&chain, &s.q, &s.qd, &s.qdd).unwrap();
        let scale = h.abs().max() * s.qdd.abs().sum() + c.abs().max();
        let err = (&tau - (&h * &s.qdd + &c)).abs().max();
        prop_assert!(err <= 1000.0 * EPS * scale, "|ID − (H q̈ + c)| = {err:e}, scale {scale:e}");

        let zero = DVector::zeros(n);
        let mut from_rnea = DMatrix::zeros(n, n);
        for j in 0..n {
            from_rnea.set_column(j, &inverse_dynamics(&chain, &s.q, &zero, &unit(n, j)).unwrap());
        }
        let tol = 1000.0 * EPS * h.abs().max();
        let err = (&from_rnea - &h).abs().max();
        prop_assert!(err <= tol, "RNEA columns differ from CRBA by {err:e}");
        let asym = (&from_rnea - from_rnea.transpose()).abs().max();
        prop_assert!(asym <= tol, "RNEA mass matrix asymmetric by {asym:e}");
    }

    /// H(q) is symmetric positive definite, with a proven lower bound on its spectrum.
    ///
    /// q̇ᵀ H q̇ = 2T ≥ Σ Ic_i ω_i² ≥ Ic_min |ω|², and q̇ = D ω with D the difference matrix
    /// (ones on the diagonal, −1 below it), ‖D‖₂ ≤ 2, so |q̇| ≤ 2|ω| and
    /// λ_min(H) ≥ Ic_min / 4. The eigenvalues of a symmetric matrix are computed to within
    /// about N ε ‖H‖, which we subtract from the bound.
    #[test]
    fn mass_matrix_is_symmetric_positive_definite((chain, s) in strategies::chain_and_state(1..=8)) {
        let h = mass_matrix(&chain, &s.q).unwrap();
        prop_assert_eq!(&h, &h.transpose());
        prop_assert!(Cholesky::new(h.clone()).is_some());
        let ic_min = chain.links().iter().map(|l| l.inertia).fold(f64::INFINITY, f64::min);
        let lambda_min = h.clone().symmetric_eigenvalues().min();
        let slack = 100.0 * EPS * h.abs().max();
        prop_assert!(lambda_min >= ic_min / 4.0 - slack, "λ_min = {lambda_min:e} < Ic_min/4 = {:e}", ic_min / 4.0);
    }

    /// Lagrange's equations: ID(q, q̇, q̈) = d/dt ∂T/∂q̇ − ∂T/∂q along a smooth trajectory
    /// q(t) = a + b sin(Ω t + φ) (|b| ≤ 0.3 rad, Ω ≤ 2 rad/s), with every derivative of T
    /// taken by finite differences of the forward-kinematics energy.
    ///
    /// - ∂T/∂q̇ by a central first difference in q̇ with δ = 1 rad/s: exact for a quadratic
    ///   (no truncation), rounding ε T / δ.
    /// - d/dt of it and ∂T/∂q by five-point stencils with h = 1e-3 (s, rad). Truncation is
    ///   h⁴/30 times a fifth derivative. T is a trigonometric polynomial of frequency 1 in
    ///   each q_i, so ∂⁵T/∂q_i⁵ is bounded by the torque scale; along the trajectory each
    ///   time derivative brings at most Σ|b|Ω ≤ 8 · 0.3 · 2 ≈ 5, so the fifth is within
    ///   ~3000 times the torque scale: truncation ≲ 1e-10 of it. Rounding is about
    ///   2 ε T_max / (δ h) ≈ 5e-13 of the energy scale per unit time.
    ///
    /// We allow 1e-8 of the scale |H|(|q̈| + |q̇|²) + |T-scale|, comfortably above both.
    #[test]
    fn rnea_satisfies_lagranges_equations(
        (chain, offset, amplitude, phase, frequency, t0) in strategies::chain(1..=8).prop_flat_map(|c| {
            let n = c.joints();
            (
                Just(c),
                strategies::angles(n),
                proptest::collection::vec(-0.3..=0.3_f64, n).prop_map(DVector::from_vec),
                strategies::angles(n),
                0.5..=2.0_f64,
                0.0..=2.0_f64,
            )
        })
    ) {
        let n = chain.joints();
        let at = |t: f64| -> JointState {
            let arg = phase.map(|p| p + frequency * t);
            JointState {
                q: &offset + amplitude.component_mul(&arg.map(f64::sin)),
                qd: frequency * amplitude.component_mul(&arg.map(f64::cos)),
                qdd: -frequency * frequency * amplitude.component_mul(&arg.map(f64::sin)),
            }
        };
        let delta = 1.0;
        let momentum = |q: &DVector<f64>, qd: &DVector<f64>, i: usize| {
            let e = delta * unit(n, i);
            (energy(&chain, q, &(qd + &e)) - energy(&chain, q, &(qd - &e))) / (2.0 * delta)
        };
        let h = 1e-3;
        let s = at(t0);
        let mut lagrange = DVector::zeros(n);
        for i in 0..n {
            let dp_dt = derivative(h, |dt| {
                let st = at(t0 + dt);
                momentum(&st.q, &st.qd, i)
            });
            let dt_dq = derivative(h, |dq| energy(&chain, &(&s.q + dq * unit(n, i)), &s.qd));
            lagrange[i] = dp_dt - dt_dq;
        }
        let tau = inverse_dynamics(&chain, &s.q, &s.qd, &s.qdd).unwrap();
        let hm = mass_matrix(&chain, &s.q).unwrap();
        let t_scale = energy(&chain, &s.q, &(s.qd.abs().add_scalar(delta)));
        let scale = hm.abs().max() * (s.qdd.abs().sum() + s.qd.norm_squared()) + t_scale;
        let err = (&tau - &lagrange).abs().max();
        prop_assert!(err <= 1e-8 * scale, "|ID − Lagrange| = {err:e}, scale {scale:e}\nID = {tau}\nLagrange = {lagrange}");
    }

    /// Power balance: dT/dt = q̇ · τ with τ = ID(q, q̇, q̈), dT/dt taken as the derivative
    /// of T(q + ε q̇, q̇ + ε q̈) at ε = 0 by a five-point stencil (h = 1e-3 s).
    ///
    /// Truncation h⁴/30 · d⁵T/dε⁵: T is quadratic in its second argument and a frequency-1
    /// trigonometric polynomial in each angle, so the fifth derivative is bounded by about
    /// (N|q̇|)⁵ ≲ 1e7 times the energy scale for N ≤ 8, |q̇_i| ≤ 3: truncation ≲ 3e-7 of
    /// it in the worst corner and far less typically. Rounding ≈ 1.5 ε T / h ≈ 3e-13 of it.
    /// We allow 1e-6 of the scale.
    #[test]
    fn power_balance((chain, s) in strategies::chain_and_state(1..=8)) {
        let tau = inverse_dynamics(&chain, &s.q, &s.qd, &s.qdd).unwrap();
        let power = s.qd.dot(&tau);
        let h = 1e-3;
        let dtdt = derivative(h, |e| energy(&chain, &(&s.q + e * &s.qd), &(&s.qd + e * &s.qdd)));
        let hm = mass_matrix(&chain, &s.q).unwrap();
        let scale = hm.abs().max() * (s.qd.abs().sum() * (s.qdd.abs().sum() + s.qd.norm_squared()) + 1.0);
        prop_assert!((power - dtdt).abs() <= 1e-6 * scale, "q̇·τ = {power:e}, dT/dt = {dtdt:e}, scale {scale:e}");
    }

    /// Forward dynamics inverts inverse dynamics: ID(q, q̇, FD(q, q̇, τ)) = τ. Cholesky is
    /// backward stable, so the residual is a modest multiple of ε |H| |q̈| + ε |τ| whatever
    /// the conditioning of H.
    #[test]
    fn forward_dynamics_inverts_inverse_dynamics((chain, s) in strategies::chain_and_state(1..=8)) {
        let tau = inverse_dynamics(&chain, &s.q, &s.qd, &s.qdd).unwrap();
        let qdd = forward_dynamics(&chain, &s.q, &s.qd, &tau).unwrap();
        let back = inverse_dynamics(&chain, &s.q, &s.qd, &qdd).unwrap();
        let hm = mass_matrix(&chain, &s.q).unwrap();
        let c = bias_torque(&chain, &s.q, &s.qd).unwrap();
        let scale = hm.abs().max() * qdd.abs().sum() + tau.abs().max() + c.abs().max();
        let err = (&back - &tau).abs().max();
        prop_assert!(err <= 1000.0 * EPS * scale, "residual {err:e}, scale {scale:e}");
    }

    /// The centroid velocities are the time derivatives of the centroid positions along
    /// q(t) = q + t q̇ (five-point stencil, h = 1e-3 s). Positions are sums of N terms
    /// L cos/sin of frequency ≤ N|q̇|, so truncation ≤ h⁴/30 · Σ L (N|q̇|)⁵ ≲ 3e-7 · Σ L in
    /// the worst corner; rounding ≈ ε Σ L / h. We allow 1e-6 · Σ L per second.
    #[test]
    fn centroid_velocities_differentiate_positions((chain, s) in strategies::chain_and_state(1..=8)) {
        let v = chain.centroid_velocities(&s.q, &s.qd).unwrap();
        let tol = 1e-6 * chain.tail_length();
        for (i, vi) in v.iter().enumerate() {
            for axis in 0..2 {
                let fd = derivative(1e-3, |t| chain.centroid_positions(&(&s.q + t * &s.qd)).unwrap()[i][axis]);
                prop_assert!((fd - vi[axis]).abs() <= tol, "link {i} axis {axis}: {fd} vs {}", vi[axis]);
            }
        }
    }
}
