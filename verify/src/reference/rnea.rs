//! Recursive Newton–Euler inverse dynamics of the planar chain: τ = ID(q, q̇, q̈).
//!
//! # Derivation (direct vector mechanics in the plane)
//!
//! Notation as in [`crate::reference::chain`]: e_i = (cos θ_i, sin θ_i),
//! e⊥_i = (−sin θ_i, cos θ_i), J_i the position of joint i, ω_i = q̇_1 + … + q̇_i and
//! α_i = q̈_1 + … + q̈_i the absolute angular velocity and acceleration of link i, and
//! a × b = a_x b_y − a_y b_x.
//!
//! **Forward pass (accelerations).** A point fixed on link i at distance r from joint i is
//! P = J_i + r e_i. Since ė_i = ω_i e⊥_i and ė⊥_i = −ω_i e_i,
//! P̈ = J̈_i + r (α_i e⊥_i − ω_i² e_i). Hence, with J̈_1 = 0 (joint 1 is fixed),
//!
//! - centroid: a_i = J̈_i + Lc_i (α_i e⊥_i − ω_i² e_i),
//! - next joint: J̈_(i+1) = J̈_i + L_i (α_i e⊥_i − ω_i² e_i).
//!
//! **Backward pass (forces).** Let f_i be the force and n_i the moment (about the vertical
//! axis) that body i−1 (the fixed bridge for i = 1) exerts on link i through joint i. By
//! Newton's third law link i receives −f_(i+1) and −n_(i+1) from link i+1, and
//! f_(N+1) = 0, n_(N+1) = 0. The joint is a frictionless pin, so its constraint carries f_i
//! but no moment: all of n_i is supplied by the actuator, τ_i = n_i.
//!
//! - Newton for link i: f_i − f_(i+1) = m_i a_i, so f_i = f_(i+1) + m_i a_i.
//! - Euler about the centroid p_i (planar angular momentum about the centroid is Ic_i ω_i):
//!   n_i − n_(i+1) + (J_i − p_i) × f_i − (J_(i+1) − p_i) × f_(i+1) = Ic_i α_i. With
//!   J_i − p_i = −Lc_i e_i and J_(i+1) − p_i = (L_i − Lc_i) e_i this gives
//!   n_i = n_(i+1) + Ic_i α_i + Lc_i e_i × f_i + (L_i − Lc_i) e_i × f_(i+1).
//!
//! There is no gravity (horizontal plane). The cost is O(N). ID is affine in q̈:
//! ID(q, q̇, q̈) = H(q) q̈ + c(q, q̇), with the bias c(q, q̇) = ID(q, q̇, 0) holding the
//! Coriolis and centrifugal torques (docs/model.md §4.3, eq 2.16's Σ h_ijk q̇_j q̇_k).

use nalgebra::{DVector, Vector2};

use crate::error::Result;
use crate::reference::chain::{Chain, cross, finite, normal, prefix_sums, unit};

/// Joint torques τ, N·m, that produce joint accelerations q̈ (rad/s²) at joint angles q (rad)
/// and rates q̇ (rad/s), in vacuo (no hydrodynamic load, no gravity).
pub fn inverse_dynamics(
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> Result<DVector<f64>> {
    chain.check_vector("q", q)?;
    chain.check_vector("qd", qd)?;
    chain.check_vector("qdd", qdd)?;
    let n = chain.joints();
    let theta = prefix_sums(q);
    let omega = prefix_sums(qd);
    let alpha = prefix_sums(qdd);

    // Forward pass: centroid accelerations.
    let mut joint_acc = Vector2::zeros();
    let mut centroid_acc = Vec::with_capacity(n);
    for (i, link) in chain.links().iter().enumerate() {
        let along = unit(theta[i]);
        let across = normal(theta[i]);
        let per_length = alpha[i] * across - omega[i] * omega[i] * along;
        centroid_acc.push(joint_acc + link.centroid * per_length);
        joint_acc += link.length * per_length;
    }

    // Backward pass: joint forces and moments.
    let mut tau = DVector::zeros(n);
    let mut f_next = Vector2::zeros();
    let mut n_next = 0.0;
    for (i, link) in chain.links().iter().enumerate().rev() {
        let along = unit(theta[i]);
        let f = f_next + link.mass * centroid_acc[i];
        let moment = n_next
            + link.inertia * alpha[i]
            + link.centroid * cross(&along, &f)
            + (link.length - link.centroid) * cross(&along, &f_next);
        tau[i] = moment;
        f_next = f;
        n_next = moment;
    }
    finite("inverse-dynamics torque", tau)
}

/// Bias torque c(q, q̇) = ID(q, q̇, 0), N·m: the Coriolis and centrifugal joint torques at
/// joint angles q (rad) and rates q̇ (rad/s).
pub fn bias_torque(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>) -> Result<DVector<f64>> {
    inverse_dynamics(chain, q, qd, &DVector::zeros(chain.joints()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::chain::LinkParams;

    /// One link about a fixed pin: τ = (Ic + m Lc²) q̈ and no velocity term (the centripetal
    /// force points through the pin).
    #[test]
    fn single_link_pendulum() {
        let link = LinkParams {
            mass: 2.5,
            inertia: 0.4,
            length: 1.2,
            centroid: 0.7,
        };
        let chain = Chain::new(vec![link]).unwrap();
        let tau = inverse_dynamics(
            &chain,
            &DVector::from_vec(vec![0.9]),
            &DVector::from_vec(vec![3.0]),
            &DVector::from_vec(vec![-2.0]),
        )
        .unwrap();
        let expected = (link.inertia + link.mass * link.centroid * link.centroid) * -2.0;
        // Tolerance: a few roundings of order-1 values; the centripetal term cancels exactly
        // in exact arithmetic and to rounding (≈ m Lc ω² ε ≈ 1e-14) in floating point.
        assert!(
            (tau[0] - expected).abs() < 1e-13,
            "{} vs {expected}",
            tau[0]
        );
    }

    /// Two links, straight, spinning at constant rate with joint 2 locked (q̇ = (ω, 0),
    /// q̈ = 0). Link 2's centroid moves on a circle of radius L_1 + Lc_2, so it needs the
    /// centripetal force −m_2 (L_1 + Lc_2) ω² e from link 1, which points along the link and
    /// has no moment arm about joint 2: τ_2 = 0. For τ_1, the whole pair spins uniformly
    /// about joint 1, so its angular momentum is constant: τ_1 = 0. Now bend joint 2 by
    /// 90° (q = (0, π/2)): link 2's centroid at J_2 + Lc_2 ŷ needs the force
    /// −m_2 ω² (L_1 x̂ + Lc_2 ŷ), whose moment about joint 2 is
    /// Lc_2 ŷ × (−m_2 ω² L_1 x̂) = m_2 ω² L_1 Lc_2, so τ_2 = m_2 L_1 Lc_2 ω², and τ_1 = 0
    /// (uniform rotation of a rigid configuration).
    #[test]
    fn locked_pair_centripetal_moments() {
        let a = LinkParams {
            mass: 3.0,
            inertia: 0.2,
            length: 1.0,
            centroid: 0.4,
        };
        let b = LinkParams {
            mass: 1.5,
            inertia: 0.05,
            length: 0.8,
            centroid: 0.3,
        };
        let chain = Chain::new(vec![a, b]).unwrap();
        let w = 2.0;
        let qd = DVector::from_vec(vec![w, 0.0]);
        let zero = DVector::zeros(2);
        // Tolerance: rounding of terms of order m ω² L² ≈ 10, and cos(π/2) ≈ 6e-17.
        let tol = 1e-13;
        let straight = inverse_dynamics(&chain, &zero, &qd, &zero).unwrap();
        assert!(straight.norm() < tol, "{straight}");
        let bent = DVector::from_vec(vec![0.0, std::f64::consts::FRAC_PI_2]);
        let tau = inverse_dynamics(&chain, &bent, &qd, &zero).unwrap();
        assert!(tau[0].abs() < tol, "{tau}");
        let expected = b.mass * a.length * b.centroid * w * w;
        assert!((tau[1] - expected).abs() < tol, "{} vs {expected}", tau[1]);
    }
}
