//! The direct-integration elongated-body model against hand-derived closed forms, against a
//! Lighthill's momentum balance integrated by parts over the whole tail (which holds the
//! joint terms without naming them, docs/model.md §5.4), and
//! against the structural properties of Λ, Ω and E that follow from the theory.

use std::f64::consts::FRAC_PI_4;

use nalgebra::{DMatrix, DVector, linalg::Cholesky};
use proptest::prelude::*;
use verify::reference::vcuuv;
use verify::strategies;
use verify::{Chain, Depth, LinkParams, ebt_matrices, ebt_torque, mass_matrix};

/// Machine epsilon, the unit of every rounding tolerance below.
const EPS: f64 = f64::EPSILON;

/// A chain with the given link lengths (m); the inertial parameters do not enter EBT.
fn chain_of(lengths: &[f64]) -> Chain {
    Chain::new(
        lengths
            .iter()
            .map(|&length| LinkParams {
                mass: 1.0,
                inertia: 0.1,
                length,
                centroid: 0.5 * length,
            })
            .collect(),
    )
    .unwrap()
}

fn vector(v: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(v)
}

/// N = 1, uniform depth s (m_a = (π/4) ρ s² constant): m_a' = 0 on the link, so the direct
/// integral of the U m_a' term vanishes and f = m_a (θ̈ x + 2U θ̇). Then
/// τ = ∫_0^l x f dx = m_a (l³/3 θ̈ + 2U l²/2 θ̇): Λ = m_a l³/3, Ω = m_a U l², E = 0.
///
/// (In the by-parts form the U m_a' term becomes the boundary term U l m_a (θ̇ l + U θ) minus
/// U m_a ∫_0^l (2θ̇ x + U θ) dx = U m_a (θ̇ l² + U θ l); the two cancel exactly.)
#[test]
fn uniform_single_link_closed_form() {
    let (l, s, rho, u) = (0.38, 0.31, 1025.0, 1.42);
    let m = ebt_matrices(&chain_of(&[l]), &Depth::uniform(l, s).unwrap(), rho, u).unwrap();
    let ma = FRAC_PI_4 * rho * s * s;
    // Tolerance: a dozen roundings on values of order 1–10.
    let tol = 1e-13;
    assert!((m.added_mass[(0, 0)] - ma * l.powi(3) / 3.0).abs() < tol);
    assert!((m.damping[(0, 0)] - ma * u * l * l).abs() < tol);
    // m_a' is exactly 0.0 on a constant segment, so E is exactly zero, not just small.
    assert_eq!(m.stiffness[(0, 0)], 0.0);
}

/// N = 1, linear taper s(x) = s0 + σ x, σ = (s_l − s0)/l, c = πρ/4. With the moments
/// A_n = ∫_0^l xⁿ s² dx = s0² lⁿ⁺¹/(n+1) + 2 s0 σ lⁿ⁺²/(n+2) + σ² lⁿ⁺³/(n+3) and
/// B_n = ∫_0^l xⁿ s dx = s0 lⁿ⁺¹/(n+1) + σ lⁿ⁺²/(n+2), and m_a' = 2cσ s, the block-D formula
/// integrated directly gives
///
///   Λ = c A_2,  Ω = 2cU (A_1 + σ B_2),  E = 2cσU² B_1.
///
/// By parts (∫ xᵏ (s²)' = lᵏ s_l² − k ∫ xᵏ⁻¹ s²) the same entries are
///
///   Ω = c U l² s_l²,  E = c U² (l s_l² − A_0),
///
/// which shows the trailing-edge value m_a(l) and, for a body that narrows aft
/// (l s_l² < A_0), the negative Munk stiffness. Both forms are checked.
#[test]
fn tapered_single_link_closed_form() {
    let (l, s0, sl, rho, u) = (0.4, 0.3, 0.1, 1025.0, 1.2);
    let m = ebt_matrices(
        &chain_of(&[l]),
        &Depth::new(vec![0.0, l], vec![s0, sl]).unwrap(),
        rho,
        u,
    )
    .unwrap();
    let c = FRAC_PI_4 * rho;
    let sigma = (sl - s0) / l;
    let a = |n: i32| {
        let n1 = f64::from(n + 1);
        s0 * s0 * l.powi(n + 1) / n1
            + 2.0 * s0 * sigma * l.powi(n + 2) / (n1 + 1.0)
            + sigma * sigma * l.powi(n + 3) / (n1 + 2.0)
    };
    let b = |n: i32| {
        let n1 = f64::from(n + 1);
        s0 * l.powi(n + 1) / n1 + sigma * l.powi(n + 2) / (n1 + 1.0)
    };
    let direct = [
        c * a(2),
        2.0 * c * u * (a(1) + sigma * b(2)),
        2.0 * c * sigma * u * u * b(1),
    ];
    let by_parts = [
        c * a(2),
        c * u * l * l * sl * sl,
        c * u * u * (l * sl * sl - a(0)),
    ];
    let got = [m.added_mass[(0, 0)], m.damping[(0, 0)], m.stiffness[(0, 0)]];
    eprintln!("tapered link: Λ, Ω, E = {got:?}; direct {direct:?}; by parts {by_parts:?}");
    for k in 0..3 {
        // Tolerance: rounding on values of order 1–10 (the closed forms themselves differ by
        // cancellation in A_1 + σ B_2, a few ε of A_1).
        assert!(
            (got[k] - direct[k]).abs() < 1e-12,
            "{k}: {} vs {}",
            got[k],
            direct[k]
        );
        assert!(
            (got[k] - by_parts[k]).abs() < 1e-12,
            "{k}: {} vs {}",
            got[k],
            by_parts[k]
        );
    }
    assert!(
        m.stiffness[(0, 0)] < 0.0,
        "a narrowing body has negative stiffness"
    );
}

/// N = 2, uniform m_a over [0, L], L = l1 + l2. φ_1 = x, φ_2 = (x − l1)₊ (displacement per
/// unit q_i), m_a' = 0, so Λ_ij = m_a ∫ φ_i φ_j and Ω_ij = 2U m_a ∫ φ_i φ_j' by hand:
///
///   Λ = m_a [[L³/3, l2³/3 + l1 l2²/2], [l2³/3 + l1 l2²/2, l2³/3]],
///   Ω = U m_a [[L², L² − l1²], [l2², l2²]],
///   E = U² m_a [[0, l1], [0, 0]]: only the joint term, the point force U² m_a q_2 at joint 2
///   (where w jumps by U q_2) on the lever l1 about joint 1.
#[test]
fn uniform_two_links_closed_form() {
    let (l1, l2, s, rho, u) = (0.3, 0.45, 0.2, 1000.0, 0.8);
    let big = l1 + l2;
    let m = ebt_matrices(
        &chain_of(&[l1, l2]),
        &Depth::uniform(big, s).unwrap(),
        rho,
        u,
    )
    .unwrap();
    let ma = FRAC_PI_4 * rho * s * s;
    let off = l2.powi(3) / 3.0 + l1 * l2 * l2 / 2.0;
    let lambda =
        ma * DMatrix::from_row_slice(2, 2, &[big.powi(3) / 3.0, off, off, l2.powi(3) / 3.0]);
    let omega =
        u * ma * DMatrix::from_row_slice(2, 2, &[big * big, big * big - l1 * l1, l2 * l2, l2 * l2]);
    // Tolerance: rounding on entries of order 1–10.
    assert!(
        (&m.added_mass - &lambda).abs().max() < 1e-13,
        "{}",
        m.added_mass
    );
    assert!((&m.damping - &omega).abs().max() < 1e-13, "{}", m.damping);
    let stiffness = u * u * ma * DMatrix::from_row_slice(2, 2, &[0.0, l1, 0.0, 0.0]);
    assert!(
        (&m.stiffness - &stiffness).abs().max() < 1e-13,
        "{}",
        m.stiffness
    );
}

/// The three right-half-plane eigenvalues of the linear open loop
/// ẋ = [[0, I], [−M⁻¹E, −M⁻¹Ω]] x, M = Λ + H(0), for stiffness `e`.
fn unstable_poles(
    m: &verify::EbtMatrices,
    chain: &Chain,
    e: &DMatrix<f64>,
) -> Vec<nalgebra::Complex<f64>> {
    let inertia = &m.added_mass + mass_matrix(chain, &DVector::zeros(4)).unwrap();
    let inv = inertia.try_inverse().unwrap();
    let mut a = DMatrix::zeros(8, 8);
    a.view_mut((0, 4), (4, 4)).fill_with_identity();
    a.view_mut((4, 0), (4, 4)).copy_from(&(-&inv * e));
    a.view_mut((4, 4), (4, 4)).copy_from(&(-&inv * &m.damping));
    let eigen = a.complex_eigenvalues();
    eprintln!("VCUUV open-loop eigenvalues: {}", eigen.transpose());
    eigen.iter().copied().filter(|z| z.re > 0.0).collect()
}

/// docs/model.md §6.4: the VCUUV as printed (the §2 estimated depth profile, strip theory's
/// added mass, the 86 in body of §2, sea water) at U = 0.656 body lengths/s, with the joint
/// terms, has three real unstable eigenvalues 7.97, 6.33 and 2.89 rad/s; without them
/// 3.24 ± 0.56j and 1.11 rad/s. Both sets were computed outside fishdyn when the treatment
/// was chosen (docs/model.md §14.7) and are given there to three figures, so ±0.01 rad/s.
/// The twin removes the joint terms, K_ij = U² m_a(X_(j−1)) (X_(j−1) − X_(i−1)) for i < j,
/// from E and must land on the other set.
#[test]
fn vcuuv_open_loop_eigenvalues_match_the_spec() {
    let chain = vcuuv::chain().unwrap();
    let u = 0.656 * 86.0 * vcuuv::INCH;
    let depth = vcuuv::depth().unwrap();
    let m = ebt_matrices(&chain, &depth, vcuuv::SEA_WATER, u).unwrap();
    let near = |poles: &[nalgebra::Complex<f64>], re: f64, im: f64| {
        poles
            .iter()
            .any(|z| (z.re - re).abs() < 0.01 && (z.im - im).abs() < 0.01)
    };
    let with = unstable_poles(&m, &chain, &m.stiffness);
    assert_eq!(with.len(), 3, "{with:?}");
    assert!(
        near(&with, 7.97, 0.0) && near(&with, 6.33, 0.0) && near(&with, 2.89, 0.0),
        "{with:?}"
    );
    let x = stations(&chain);
    let mut without = m.stiffness.clone();
    for j in 1..4 {
        let ma = added_mass(&depth, vcuuv::SEA_WATER, x[j]);
        for i in 0..j {
            without[(i, j)] -= u * u * ma * (x[j] - x[i]);
        }
    }
    let dropped = unstable_poles(&m, &chain, &without);
    assert_eq!(dropped.len(), 3, "{dropped:?}");
    assert!(
        near(&dropped, 3.24, 0.56) && near(&dropped, 3.24, -0.56) && near(&dropped, 1.11, 0.0),
        "{dropped:?}"
    );

    // Ω and E are genuinely not symmetric (docs/model.md §5): their antisymmetric parts are a
    // sizeable fraction of the matrices.
    for (name, x) in [("Ω", &m.damping), ("E", &m.stiffness)] {
        let asym = (x - x.transpose()).norm() / x.norm();
        assert!(asym > 0.1, "{name} asymmetry only {asym}");
    }
}

// ---------------------------------------------------------------------------------------
// An independent by-parts evaluation of block D, for random chains and profiles.
// ---------------------------------------------------------------------------------------

/// Integrates g over [a, b] (m) with composite Boole's rule on the pieces between the
/// depth knots. Boole's 5-point rule is exact for degree ≤ 5, and every integrand used
/// below is m_a (quadratic on a piece) times a polynomial of degree ≤ 2.
fn boole(depth: &Depth, a: f64, b: f64, g: impl Fn(f64) -> f64) -> f64 {
    let mut breaks = vec![a];
    breaks.extend(
        depth
            .positions()
            .iter()
            .copied()
            .filter(|&k| k > a && k < b),
    );
    breaks.push(b);
    breaks
        .windows(2)
        .map(|w| {
            let (lo, hi) = (w[0], w[1]);
            let h = (hi - lo) / 4.0;
            let f = |k: f64| g(lo + k * h);
            (hi - lo) / 90.0
                * (7.0 * f(0.0) + 32.0 * f(1.0) + 12.0 * f(2.0) + 32.0 * f(3.0) + 7.0 * f(4.0))
        })
        .sum()
}

/// m_a(x) = (π/4) ρ s(x)² from the profile's own interpolation, with x clamped to the last
/// knot (the strategies put the last knot at or beyond the tip, which Σ L reproduces to
/// the bit).
fn added_mass(depth: &Depth, rho: f64, x: f64) -> f64 {
    let last = *depth.positions().last().unwrap();
    depth.added_mass_at(x.min(last), rho).unwrap()
}

/// Joint positions X_0 = 0, …, X_N along the straight tail, accumulated like `Chain`.
fn stations(chain: &Chain) -> Vec<f64> {
    let mut x = vec![0.0];
    for link in chain.links() {
        x.push(x.last().unwrap() + link.length);
    }
    x
}

/// Block D written as Lighthill's momentum balance, f = ∂(m_a w)/∂t + U ∂(m_a w)/∂x with
/// w = ẏ + U y' (on link k: w = Ẏ_(k−1) + θ̇_k x + U θ_k), and the convective derivative
/// integrated by parts over the whole tail aft of joint i at once:
///
///   τ_i = ∫ (s − X_(i−1)) m_a ∂w/∂t ds + U (X_N − X_(i−1)) m_a(tip) w(tip) − U ∫ m_a w ds,
///
/// the integrals over [X_(i−1), X_N]. Taken over the whole tail, the by-parts needs no
/// boundary terms at the interior joints or knots, where w jumps (by U q_j) and m_a' is
/// discontinuous: the jumps' point forces, the joint terms, are inside it. The direct
/// integral of `verify::reference::ebt` works link by link and adds them as point forces,
/// so the two share neither the split nor the treatment of the joints. Only the moments of
/// m_a on each link and the tip value appear.
fn by_parts_torque(
    chain: &Chain,
    depth: &Depth,
    rho: f64,
    u: f64,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> DVector<f64> {
    let n = chain.joints();
    let x = stations(chain);
    let cumsum = |v: &DVector<f64>| {
        let mut acc = 0.0;
        v.map(|e| {
            acc += e;
            acc
        })
    };
    let (th, thd, thdd) = (cumsum(q), cumsum(qd), cumsum(qdd));
    let mut tau = DVector::zeros(n);
    for i in 0..n {
        let (mut yd, mut ydd) = (0.0, 0.0);
        for k in 0..n {
            let l = chain.links()[k].length;
            if k >= i {
                let d = x[k] - x[i];
                let moment = |p: i32| {
                    boole(depth, x[k], x[k + 1], |g| {
                        (g - x[k]).powi(p) * added_mass(depth, rho, g)
                    })
                };
                let (m0, m1, m2) = (moment(0), moment(1), moment(2));
                // ∂w/∂t = (Ÿ + U θ̇_k) + θ̈_k x; w = (Ẏ + U θ_k) + θ̇_k x.
                let (wt0, wt1) = (ydd + u * thd[k], thdd[k]);
                let (w0, w1) = (yd + u * th[k], thd[k]);
                let unsteady = wt0 * (m1 + d * m0) + wt1 * (m2 + d * m1);
                let convective = -u * (w0 * m0 + w1 * m1);
                tau[i] += unsteady + convective;
                if k + 1 == n {
                    let tip = (x[n] - x[i]) * added_mass(depth, rho, x[n]) * (w0 + w1 * l);
                    tau[i] += u * tip;
                }
            }
            yd += l * thd[k];
            ydd += l * thdd[k];
        }
    }
    tau
}

/// Magnitude bounds for rounding tolerances. The integrands contain m_a and m_a' with
/// opposite signs that may cancel (a steep profile makes both terms large and their sum
/// small), so rounding scales with the size of the terms, not of the result. With
/// S = max m_a + TV(m_a) (kg/m; TV the total variation, ∫ |m_a'| dx, from the knot values
/// since m_a is monotone between knots) and the tail length X (m), every entry obeys
/// |Λ| ≤ S X³, |Ω| ≤ 2U S X², |E| ≤ U² S X, since |φ| ≤ X and |φ'| ≤ 1.
struct Bounds {
    /// max m_a + TV(m_a) over the profile, kg/m.
    added_mass: f64,
    /// Tail length X_N, m.
    tail: f64,
}

impl Bounds {
    fn new(chain: &Chain, depth: &Depth, rho: f64) -> Self {
        let ma: Vec<f64> = depth
            .depths()
            .iter()
            .map(|s| FRAC_PI_4 * rho * s * s)
            .collect();
        let max = ma.iter().copied().fold(0.0, f64::max);
        let variation: f64 = ma.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
        Self {
            added_mass: max + variation,
            tail: chain.tail_length(),
        }
    }

    /// Bound on the terms of any τ_i, N·m: with Θ̈ = |q̈|₁ ≥ |θ̈_k|, |Ÿ| ≤ X Θ̈ (and alike
    /// for the rates and angles), the m_a part is ≤ S X · X (2X Θ̈ + 2U Θ̇) and the U m_a'
    /// part ≤ S X · U (2X Θ̇ + U Θ).
    fn torque(&self, u: f64, s: &strategies::JointState) -> f64 {
        let (x, sm) = (self.tail, self.added_mass);
        let (a, v, p) = (s.qdd.abs().sum(), s.qd.abs().sum(), s.q.abs().sum());
        sm * x * (x * (2.0 * x * a + 2.0 * u * v) + u * (2.0 * x * v + u * p)) + f64::MIN_POSITIVE
    }
}

fn hydro_case() -> impl Strategy<Value = (Chain, Depth, f64, f64, strategies::JointState)> {
    strategies::chain_with_depth(1..=8).prop_flat_map(|(c, d)| {
        let n = c.joints();
        (
            Just(c),
            Just(d),
            strategies::density(),
            strategies::speed(),
            strategies::state(n),
        )
    })
}

proptest! {
    #![proptest_config(verify::strategies::config(64))]

    /// The direct integral (link by link, the joint terms as point forces) equals the
    /// momentum balance integrated by parts over the whole tail, for random chains, profiles
    /// and states. Both sides are exact quadratures (Gauss 3-point vs Boole 5-point, each
    /// exact for the polynomial degrees involved), so the difference is rounding only: a
    /// few hundred roundings on terms bounded by [`Bounds::torque`] (the by-parts side also
    /// cancels boundary terms against interior integrals); 1e-12 (≈ 4500 ε) of it covers them.
    #[test]
    fn direct_integration_equals_by_parts((chain, depth, rho, u, s) in hydro_case()) {
        let tau = ebt_torque(&chain, &depth, rho, u, &s.q, &s.qd, &s.qdd).unwrap();
        let reference = by_parts_torque(&chain, &depth, rho, u, &s.q, &s.qd, &s.qdd);
        let scale = Bounds::new(&chain, &depth, rho).torque(u, &s);
        let err = (&tau - &reference).abs().max();
        prop_assert!(err <= 1e-12 * scale, "|direct − by parts| = {err:e}, scale {scale:e}\n{tau}\n{reference}");
    }

    /// τ is linear in (q̈, q̇, q) jointly, so the probed matrices reproduce it for any state.
    /// Rounding only: 1000 ε of [`Bounds::torque`].
    #[test]
    fn probed_matrices_reproduce_the_torque((chain, depth, rho, u, s) in hydro_case()) {
        let tau = ebt_torque(&chain, &depth, rho, u, &s.q, &s.qd, &s.qdd).unwrap();
        let m = ebt_matrices(&chain, &depth, rho, u).unwrap();
        let linear = m.torque(&s.q, &s.qd, &s.qdd).unwrap();
        let scale = Bounds::new(&chain, &depth, rho).torque(u, &s);
        let err = (&tau - &linear).abs().max();
        prop_assert!(err <= 1000.0 * EPS * scale, "{err:e} vs scale {scale:e}");
    }

    /// Λ_ij = ∫ m_a φ_i φ_j is symmetric and, with positive depth everywhere (as the
    /// strategy draws it), positive definite. Symmetry holds to rounding (1000 ε of the
    /// largest entry); definiteness is checked by Cholesky and by the smallest eigenvalue.
    #[test]
    fn added_mass_is_symmetric_positive_definite((chain, depth, rho, u, _s) in hydro_case()) {
        let m = ebt_matrices(&chain, &depth, rho, u).unwrap();
        let lambda = &m.added_mass;
        let asym = (lambda - lambda.transpose()).abs().max();
        prop_assert!(asym <= 1000.0 * EPS * lambda.abs().max(), "asymmetry {asym:e}");
        prop_assert!(Cholesky::new(lambda.clone()).is_some(), "{lambda}");
        prop_assert!(lambda.clone().symmetric_eigenvalues().min() > 0.0);
    }

    /// Ω + Ωᵀ is the rank-one trailing-edge term 2U m_a(tip) φ(tip) φ(tip)ᵀ with
    /// φ_i(tip) = X_N − X_(i−1): from Ω_ij = U ∫ φ_i (2 m_a φ_j' + m_a' φ_j) and
    /// m_a (φ_iφ_j)' + m_a' φ_iφ_j = (m_a φ_iφ_j)', whose integral over the tail is its value
    /// at the tip (φ(0) = 0; m_a and φ are continuous). This holds only if no boundary term
    /// at an interior joint or knot is lost. Rounding tolerance: 1e-12 of the entry bound
    /// 2U S X² of [`Bounds`] (the m_a and m_a' terms may cancel, so the result itself is no
    /// measure of the rounding).
    #[test]
    fn damping_symmetric_part_is_the_trailing_edge_term((chain, depth, rho, u, _s) in hydro_case()) {
        let m = ebt_matrices(&chain, &depth, rho, u).unwrap();
        let x = stations(&chain);
        let tip = *x.last().unwrap();
        let phi = DVector::from_fn(chain.joints(), |i, _| tip - x[i]);
        let expected = 2.0 * u * added_mass(&depth, rho, tip) * &phi * phi.transpose();
        let sym = &m.damping + m.damping.transpose();
        let err = (&sym - &expected).abs().max();
        let b = Bounds::new(&chain, &depth, rho);
        let tol = 1e-12 * 2.0 * u * b.added_mass * b.tail * b.tail;
        prop_assert!(err <= tol, "{err:e} > {tol:e}\n{sym}\n{expected}");
    }

    /// Structure of E_ij = U² ∫ φ_i (m_a φ_j')' dx, φ_j' = 1 aft of joint j (the derivative
    /// taken across its jump at X_(j−1), the joint term): for j ≤ i, E_ij = E_ii (φ_j' = 1
    /// wherever φ_i ≠ 0, no jump there); for j > i, by the fundamental theorem of calculus,
    /// E_ij − E_jj = U² (X_(j−1) − X_(i−1)) m_a(tip): the joint term U² m_a(X_(j−1)) (X_(j−1) −
    /// X_(i−1)) cancels the part of ∫ m_a' from the joint, and only the trailing edge remains.
    /// Rounding tolerance: 1e-12 of the entry bound U² S X of [`Bounds`].
    #[test]
    fn stiffness_structure((chain, depth, rho, u, _s) in hydro_case()) {
        let m = ebt_matrices(&chain, &depth, rho, u).unwrap();
        let e = &m.stiffness;
        let x = stations(&chain);
        let n = chain.joints();
        let tip_ma = added_mass(&depth, rho, x[n]);
        let bounds = Bounds::new(&chain, &depth, rho);
        for i in 0..n {
            for j in 0..n {
                let expected = if j <= i {
                    e[(i, i)]
                } else {
                    e[(j, j)] + u * u * (x[j] - x[i]) * tip_ma
                };
                let tol = 1e-12 * u * u * bounds.added_mass * bounds.tail;
                prop_assert!((e[(i, j)] - expected).abs() <= tol, "E[{i},{j}] = {} vs {expected}", e[(i, j)]);
            }
        }
    }

    /// Λ does not depend on U, Ω is proportional to U and E to U² (every U-dependent term
    /// of f carries U once or twice). Doubling U is exact in binary, so agreement is to a
    /// few roundings: 100 ε of each matrix's largest entry.
    #[test]
    fn speed_scaling((chain, depth, rho, u, _s) in hydro_case()) {
        let one = ebt_matrices(&chain, &depth, rho, u).unwrap();
        let two = ebt_matrices(&chain, &depth, rho, 2.0 * u).unwrap();
        let close = |a: &DMatrix<f64>, b: &DMatrix<f64>| (a - b).abs().max() <= 100.0 * EPS * (b.abs().max() + f64::MIN_POSITIVE);
        prop_assert!(close(&two.added_mass, &one.added_mass));
        prop_assert!(close(&two.damping, &(2.0 * &one.damping)));
        prop_assert!(close(&two.stiffness, &(4.0 * &one.stiffness)));
    }
}

/// The direct form and the by-parts form also agree on the VCUUV with its default profile,
/// where depth knots sit exactly at the joints and the tip knot equals Σ L only to
/// rounding (the 1e-9 coverage slack is then exercised).
#[test]
fn vcuuv_direct_equals_by_parts() {
    let chain = vcuuv::chain().unwrap();
    let depth = vcuuv::depth().unwrap();
    let u = 1.42;
    let (q, qd, qdd) = (
        vector(&[0.05, -0.1, 0.15, 0.2]),
        vector(&[0.3, -0.5, 0.8, -1.2]),
        vector(&[2.0, -3.0, 5.0, -9.0]),
    );
    let tau = ebt_torque(&chain, &depth, vcuuv::SEA_WATER, u, &q, &qd, &qdd).unwrap();
    let reference = by_parts_torque(&chain, &depth, vcuuv::SEA_WATER, u, &q, &qd, &qdd);
    // Tolerance: rounding, 1e-12 of torques of order 100 N·m.
    let err = (&tau - &reference).abs().max();
    assert!(
        err < 1e-12 * tau.abs().max() * 10.0,
        "{err:e}\n{tau}\n{reference}"
    );
}
