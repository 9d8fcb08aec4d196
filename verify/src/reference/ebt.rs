//! Lighthill elongated-body theory, discrete and linear in the state (docs/model.md §5, block D),
//! integrated directly.
//!
//! # The model
//!
//! Link k spans [X_(k−1), X_k] of the straight tail, X_k = l_1 + … + l_k, and carries a
//! local coordinate x ∈ [0, l_k] from joint k. Its linearized lateral displacement is
//! y_k = Y_(k−1) + θ_k x, with the absolute angles θ_k = q_1 + … + q_k and
//! Y_(k−1) = Σ_(j<k) l_j θ_j the displacement of joint k. The water pushes back on the body
//! with the force per unit length (eq 2.24 with eq 2.23)
//!
//! f_k(x) = m_a(x) (Ÿ_(k−1) + θ̈_k x + 2U θ̇_k) + U m_a'(x) (Ẏ_(k−1) + θ̇_k x + U θ_k),
//!
//! where m_a is evaluated at the tail position X_(k−1) + x. At each joint k ≥ 2 the slope
//! jumps by q_k, so w = ẏ + U y' jumps by U q_k, and the convective derivative U ∂(m_a w)/∂x
//! of Lighthill's momentum carries the point force K_k = U² m_a(X_(k−1)) q_k at the joint
//! (the joint terms, docs/model.md §5.4). The actuator at joint i supplies
//! τ_i = Σ_(k≥i) [∫_0^(l_k) (x + d_ik) f_k(x) dx + d_ik K_k], d_ik = l_i + … + l_(k−1).
//! Here the point force is added as it stands, at the joint; the symbolic derivation writes
//! it as a term of E, so the two meet only through the numbers.
//!
//! # Direct integration
//!
//! The m_a' term is integrated as it stands, *not* by parts. On every piece between
//! consecutive breakpoints (link ends and depth knots) s is linear, so m_a is quadratic and
//! m_a' linear; the integrands (x + d) m_a (a + b x) and (x + d) m_a' (c + e x) are
//! polynomials of degree ≤ 4 and ≤ 3. Three-point Gauss–Legendre quadrature is exact for
//! degree ≤ 5, so each piece is integrated exactly and only rounding error remains. The
//! jumps of m_a' at the knots are honoured by splitting there.
//!
//! This is a genuinely independent check of a by-parts derivation (docs/model.md §5 asks the
//! symbolic crate to integrate the m_a' terms by parts): by parts,
//! ∫_0^l g m_a' dx = [g m_a]_0^l − ∫_0^l g' m_a dx, which introduces boundary terms with the
//! end values m_a(l_k) and m_a(0) of every link. A by-parts formula that drops or mis-signs a
//! boundary term disagrees with this direct integral. For example, for one link of uniform
//! depth m_a' ≡ 0, so the direct integral of the U m_a' term is zero; in the by-parts form
//! the boundary term U l m_a (θ̇ l + U θ) and the integral −U m_a ∫ (2θ̇ x + U θ) dx are each
//! non-zero and cancel exactly.
//!
//! # The linear map
//!
//! τ is linear in (q̈, q̇, q) jointly: τ = Λ q̈ + Ω q̇ + E q (eq 3.10, the thesis's 𝒜, Ω, E).
//! [`ebt_matrices`] recovers the three matrices column by column from unit inputs. Writing
//! φ_i(x) = ∂y/∂q_i = (x_tail − X_(i−1))₊ for the lateral displacement per unit q_i:
//!
//! - Λ_ij = ∫ m_a φ_i φ_j dx over the tail: symmetric, and positive definite whenever the
//!   depth is positive on part of every link (the hinge functions φ_i are then linearly
//!   independent in the m_a-weighted inner product);
//! - Ω_ij = U ∫ φ_i (2 m_a φ_j' + m_a' φ_j) dx: not symmetric; its symmetric part is the
//!   rank-one trailing-edge term Ω + Ωᵀ = 2U m_a(tip) φ(tip) φ(tip)ᵀ, because
//!   m_a (φ_i φ_j)' + m_a' φ_i φ_j = (m_a φ_i φ_j)' and φ(0) = 0;
//! - E_ij = U² ∫ φ_i (m_a φ_j')' dx with the derivative taken across the jump of φ_j' at
//!   X_(j−1): U² ∫ φ_i m_a' φ_j' dx + U² m_a(X_(j−1)) φ_i(X_(j−1)), the second the joint term
//!   (zero for j ≤ i). Not symmetric (E_ij = E_ii for j ≤ i); the U² terms act as the
//!   destabilizing Munk stiffness of a slender body.
//!
//! Λ is independent of U, Ω proportional to U and E to U². Units: Λ kg·m² (N·m per rad/s²),
//! Ω kg·m²/s (N·m per rad/s), E N·m/rad.

use nalgebra::{DMatrix, DVector};

use crate::error::{Result, VerifyError};
use crate::reference::chain::{Chain, finite, prefix_sums};
use crate::reference::depth::{Depth, check_density};

/// Gauss–Legendre nodes on [−1, 1] for three points: 0 and ±√(3/5).
const GAUSS_NODES: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
/// Gauss–Legendre weights for three points: 5/9, 8/9, 5/9.
const GAUSS_WEIGHTS: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

/// Hydrodynamic joint torques τ, N·m, of the linear elongated-body model (docs/model.md §5,
/// block D) at joint angles q (rad), rates q̇ (rad/s) and accelerations q̈ (rad/s²), for a
/// tail with depth profile `depth` in water of density `rho` (kg/m³) swimming forward at
/// `speed` U (m/s, ≥ 0). The torques are loads the actuators supply.
///
/// The profile must cover the straight tail [0, Σ L] (see [`Depth`]); only the link
/// lengths of `chain` are used.
pub fn ebt_torque(
    chain: &Chain,
    depth: &Depth,
    rho: f64,
    speed: f64,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> Result<DVector<f64>> {
    chain.check_vector("q", q)?;
    chain.check_vector("qd", qd)?;
    chain.check_vector("qdd", qdd)?;
    check_fluid(chain, depth, rho, speed)?;

    let n = chain.joints();
    let lengths: Vec<f64> = chain.links().iter().map(|l| l.length).collect();
    let offsets = chain.joint_offsets();
    let theta = prefix_sums(q);
    let theta_d = prefix_sums(qd);
    let theta_dd = prefix_sums(qdd);
    let u = speed;

    // Per-link force and first moment about its own joint: F0_k = ∫ f_k, F1_k = ∫ x f_k.
    let mut force = vec![0.0; n];
    let mut moment = vec![0.0; n];
    // Rates Ẏ_(k−1), Ÿ_(k−1) of the displacement of joint k. Y itself never enters f: the
    // lateral position of a water slice does not matter, only its velocity and acceleration.
    let (mut y_d, mut y_dd) = (0.0, 0.0);
    for k in 0..n {
        // f_k = m_a (a0 + a1 x) + U m_a' (b0 + b1 x).
        let a0 = y_dd + 2.0 * u * theta_d[k];
        let a1 = theta_dd[k];
        let b0 = y_d + u * theta[k];
        let b1 = theta_d[k];
        let (f0, f1) = link_integrals(depth, rho, offsets[k], lengths[k], |x, ma, ma_d| {
            ma * (a0 + a1 * x) + u * ma_d * (b0 + b1 * x)
        });
        force[k] = f0;
        moment[k] = f1;
        y_d += lengths[k] * theta_d[k];
        y_dd += lengths[k] * theta_dd[k];
    }

    // The joint terms: the slope jumps by q_k at joint k (k ≥ 2), so w jumps by U q_k and
    // the convective derivative U ∂(m_a w)/∂x is the point force U² m_a(X_(k−1)) q_k there.
    // Joint 1 is left out: its force has no lever about any joint.
    let mut kink = vec![0.0; n];
    for k in 1..n {
        kink[k] = u * u * depth.added_mass_at(offsets[k], rho)? * q[k];
    }

    // τ_i = Σ_(k≥i) (F1_k + d_ik (F0_k + K_k)), accumulating d_ik = l_i + … + l_(k−1).
    let mut tau = DVector::zeros(n);
    for i in 0..n {
        let mut d = 0.0;
        let mut sum = 0.0;
        for k in i..n {
            sum += moment[k] + d * (force[k] + kink[k]);
            d += lengths[k];
        }
        tau[i] = sum;
    }
    finite("hydrodynamic torque", tau)
}

/// The matrices of the linear hydrodynamic load τ = Λ q̈ + Ω q̇ + E q (docs/model.md §5.4, eq 3.10).
#[derive(Debug, Clone, PartialEq)]
pub struct EbtMatrices {
    /// Added-mass matrix Λ (the thesis's 𝒜), kg·m² = N·m per rad/s². Symmetric positive
    /// definite for a profile with depth on every link.
    pub added_mass: DMatrix<f64>,
    /// Velocity matrix Ω, kg·m²/s = N·m per rad/s; proportional to U, not symmetric.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix E, N·m/rad; proportional to U², not symmetric.
    pub stiffness: DMatrix<f64>,
}

impl EbtMatrices {
    /// Evaluates Λ q̈ + Ω q̇ + E q, N·m, for joint angles q (rad), rates q̇ (rad/s) and
    /// accelerations q̈ (rad/s²).
    pub fn torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> Result<DVector<f64>> {
        let n = self.added_mass.nrows();
        for (what, v) in [("q", q), ("qd", qd), ("qdd", qdd)] {
            if v.len() != n {
                return Err(VerifyError::Dimension {
                    what,
                    expected: n,
                    found: v.len(),
                });
            }
            if v.iter().any(|x| !x.is_finite()) {
                return Err(VerifyError::NonFinite { what });
            }
        }
        finite(
            "hydrodynamic torque",
            &self.added_mass * qdd + &self.damping * qd + &self.stiffness * q,
        )
    }
}

/// Recovers Λ, Ω and E of the linear model by probing [`ebt_torque`] with unit inputs:
/// column j of Λ is τ(q = 0, q̇ = 0, q̈ = e_j), of Ω is τ(0, e_j, 0), of E is τ(e_j, 0, 0).
/// Exact (to rounding) because τ is linear and vanishes at zero input. Arguments as for
/// [`ebt_torque`].
///
/// Expect Λ symmetric positive definite (it is ∫ m_a φ φᵀ), and Ω and E not symmetric:
/// Ω + Ωᵀ is only the rank-one trailing-edge term and E_ij = E_ii for j ≤ i (module docs).
pub fn ebt_matrices(chain: &Chain, depth: &Depth, rho: f64, speed: f64) -> Result<EbtMatrices> {
    check_fluid(chain, depth, rho, speed)?;
    let n = chain.joints();
    let zero = DVector::zeros(n);
    let mut added_mass = DMatrix::zeros(n, n);
    let mut damping = DMatrix::zeros(n, n);
    let mut stiffness = DMatrix::zeros(n, n);
    for j in 0..n {
        let mut unit = DVector::zeros(n);
        unit[j] = 1.0;
        added_mass.set_column(
            j,
            &ebt_torque(chain, depth, rho, speed, &zero, &zero, &unit)?,
        );
        damping.set_column(
            j,
            &ebt_torque(chain, depth, rho, speed, &zero, &unit, &zero)?,
        );
        stiffness.set_column(
            j,
            &ebt_torque(chain, depth, rho, speed, &unit, &zero, &zero)?,
        );
    }
    Ok(EbtMatrices {
        added_mass,
        damping,
        stiffness,
    })
}

/// Validates density, speed and the profile's coverage of the tail.
fn check_fluid(chain: &Chain, depth: &Depth, rho: f64, speed: f64) -> Result<()> {
    check_density(rho)?;
    if !(speed.is_finite() && speed >= 0.0) {
        return Err(VerifyError::InvalidFluid {
            what: "forward speed",
            value: speed,
            requirement: "finite and ≥ 0 m/s",
        });
    }
    depth.check_covers(chain.tail_length())
}

/// Exact integrals (∫ g, ∫ x g) over a link of `length` m starting `start` m aft of joint 1,
/// of g(x) = `integrand(x, m_a, m_a')` with x local to the link, m_a (kg/m) and m_a' (kg/m²)
/// evaluated at the tail position start + x. Exact for integrands polynomial of degree ≤ 4
/// in x on each piece between depth knots (3-point Gauss–Legendre is exact to degree 5 and
/// the extra factor x adds one).
fn link_integrals<G>(depth: &Depth, rho: f64, start: f64, length: f64, integrand: G) -> (f64, f64)
where
    G: Fn(f64, f64, f64) -> f64,
{
    let c = std::f64::consts::FRAC_PI_4 * rho;
    let end = start + length;
    // Breakpoints in local coordinates: link ends and the knots strictly inside the link.
    let mut breaks = vec![0.0];
    breaks.extend(
        depth
            .positions()
            .iter()
            .filter(|&&k| k > start && k < end)
            .map(|&k| k - start),
    );
    breaks.push(length);

    let (mut f0, mut f1) = (0.0, 0.0);
    for piece in breaks.windows(2) {
        let (a, b) = (piece[0], piece[1]);
        let mid = 0.5 * (a + b);
        let half = 0.5 * (b - a);
        let segment = depth.segment_containing(start + mid);
        for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS.iter()) {
            let x = mid + half * node;
            let s = segment.depth_at(start + x);
            let ma = c * s * s;
            let ma_d = 2.0 * c * s * segment.slope;
            let g = integrand(x, ma, ma_d);
            f0 += weight * half * g;
            f1 += weight * half * x * g;
        }
    }
    (f0, f1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::chain::LinkParams;

    fn single_link(length: f64) -> Chain {
        Chain::new(vec![LinkParams {
            mass: 1.0,
            inertia: 0.1,
            length,
            centroid: 0.5 * length,
        }])
        .unwrap()
    }

    /// The quadrature is exact for quartics: ∫_0^2 x·x³ dx = 32/5 and ∫_0^2 x³ dx = 4, with a
    /// knot at 0.7 splitting the interval (constant depth, so m_a plays no role here).
    #[test]
    fn quadrature_is_exact_for_quartics() {
        let depth = Depth::new(vec![0.0, 0.7, 2.0], vec![1.0, 1.0, 1.0]).unwrap();
        let (f0, f1) = link_integrals(&depth, 1.0, 0.0, 2.0, |x, _, _| x * x * x);
        // Tolerance: rounding of a dozen terms of order 10.
        assert!((f0 - 4.0).abs() < 1e-14, "{f0}");
        assert!((f1 - 6.4).abs() < 1e-14, "{f1}");
    }

    /// N = 1, uniform depth: m_a' = 0 on the link and Y_0 = 0, so f = m_a (θ̈ x + 2U θ̇) and
    /// τ = ∫_0^l x f dx = m_a (l³/3 θ̈ + U l² θ̇); no stiffness. (Derived by hand from the
    /// block-D formula.)
    #[test]
    fn uniform_single_link() {
        let (l, s, rho, u) = (0.4, 0.25, 1025.0, 1.3);
        let chain = single_link(l);
        let depth = Depth::uniform(l, s).unwrap();
        let ma = std::f64::consts::FRAC_PI_4 * rho * s * s;
        let (q, qd, qdd) = (0.2, -0.7, 3.1);
        let tau = ebt_torque(
            &chain,
            &depth,
            rho,
            u,
            &DVector::from_vec(vec![q]),
            &DVector::from_vec(vec![qd]),
            &DVector::from_vec(vec![qdd]),
        )
        .unwrap();
        let expected = ma * (l.powi(3) / 3.0 * qdd + 2.0 * u * l * l / 2.0 * qd);
        // Tolerance: rounding, relative 1e-14 of the largest term (≈ 1.4 N·m).
        assert!(
            (tau[0] - expected).abs() < 1e-13,
            "{} vs {expected}",
            tau[0]
        );
    }

    /// N = 2, uniform depth: m_a' = 0, so the only stiffness is the joint term. A static q_2
    /// puts the point force U² m_a q_2 at joint 2 (w jumps by U q_2 there), whose lever about
    /// joint 1 is l_1; nothing holds joint 2 itself. (By hand from f = D(m_a w)/Dt.)
    #[test]
    fn uniform_two_links_stiffness_is_the_joint_term() {
        let (l1, l2, s, rho, u) = (0.3, 0.2, 0.25, 1025.0, 1.3);
        let chain = Chain::new(vec![
            LinkParams {
                mass: 1.0,
                inertia: 0.1,
                length: l1,
                centroid: 0.15,
            },
            LinkParams {
                mass: 1.0,
                inertia: 0.1,
                length: l2,
                centroid: 0.1,
            },
        ])
        .unwrap();
        let depth = Depth::uniform(l1 + l2, s).unwrap();
        let ma = std::f64::consts::FRAC_PI_4 * rho * s * s;
        let e = ebt_matrices(&chain, &depth, rho, u).unwrap().stiffness;
        let expected = u * u * ma * l1;
        assert!((e[(0, 1)] - expected).abs() < 1e-12 * expected, "{e}");
        for (i, j) in [(0, 0), (1, 0), (1, 1)] {
            assert!(e[(i, j)].abs() < 1e-12, "E[{i},{j}] in {e}");
        }
    }

    #[test]
    fn rejects_bad_fluid_and_coverage() {
        let chain = single_link(1.0);
        let depth = Depth::uniform(1.0, 0.1).unwrap();
        let z = DVector::zeros(1);
        for (rho, u) in [
            (0.0, 1.0),
            (f64::NAN, 1.0),
            (1000.0, -1.0),
            (1000.0, f64::INFINITY),
        ] {
            assert!(matches!(
                ebt_torque(&chain, &depth, rho, u, &z, &z, &z),
                Err(VerifyError::InvalidFluid { .. })
            ));
        }
        let short = Depth::uniform(0.9, 0.1).unwrap();
        assert!(matches!(
            ebt_matrices(&chain, &short, 1000.0, 1.0),
            Err(VerifyError::DepthCoverage { .. })
        ));
    }
}
