//! Kinetic energy of the chain, straight from forward kinematics (docs/model.md §4).
//!
//! T(q, q̇) = Σ_i ½ m_i |ṗ_i|² + ½ Ic_i ω_i², with the centroid velocities ṗ_i and the
//! absolute rates ω_i of [`Chain`]. No mass matrix is formed: this is the definition the
//! other algorithms ([`crate::reference::crba`], [`crate::reference::rnea`]) are checked
//! against. Because ṗ_i and ω_i are linear in q̇, T is exactly a quadratic form in q̇.

use nalgebra::DVector;

use crate::error::{Result, VerifyError};
use crate::reference::chain::Chain;

/// Kinetic energy T of the chain, J, at joint angles q (rad) and joint rates q̇ (rad/s).
pub fn kinetic_energy(chain: &Chain, q: &DVector<f64>, qd: &DVector<f64>) -> Result<f64> {
    let velocities = chain.centroid_velocities(q, qd)?;
    let omega = chain.angular_velocities(qd)?;
    let t: f64 = chain
        .links()
        .iter()
        .zip(velocities.iter())
        .zip(omega.iter())
        .map(|((link, v), &w)| 0.5 * link.mass * v.norm_squared() + 0.5 * link.inertia * w * w)
        .sum();
    if t.is_finite() {
        Ok(t)
    } else {
        Err(VerifyError::Overflow {
            what: "kinetic energy",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::chain::LinkParams;

    /// One link spinning about joint 1: T = ½ (Ic + m Lc²) ω² (parallel-axis theorem).
    #[test]
    fn single_link_is_a_pendulum() {
        let (m, ic, l, lc, w) = (2.0, 0.3, 1.5, 0.6, 1.7);
        let chain = Chain::new(vec![LinkParams {
            mass: m,
            inertia: ic,
            length: l,
            centroid: lc,
        }])
        .unwrap();
        let t = kinetic_energy(
            &chain,
            &DVector::from_vec(vec![0.4]),
            &DVector::from_vec(vec![w]),
        )
        .unwrap();
        let expected = 0.5 * (ic + m * lc * lc) * w * w;
        // Tolerance: a handful of roundings on values of order 1.
        assert!((t - expected).abs() < 1e-14 * expected, "{t} vs {expected}");
    }

    /// Two links, straight (q = 0), second joint locked (q̇_2 = 0): the pair rotates as one
    /// rigid body about joint 1, so T = ½ (Ic_1 + m_1 Lc_1² + Ic_2 + m_2 (L_1 + Lc_2)²) q̇_1².
    #[test]
    fn locked_pair_is_one_rigid_body() {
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
        let t =
            kinetic_energy(&chain, &DVector::zeros(2), &DVector::from_vec(vec![w, 0.0])).unwrap();
        let inertia = a.inertia
            + a.mass * a.centroid * a.centroid
            + b.inertia
            + b.mass * (a.length + b.centroid).powi(2);
        let expected = 0.5 * inertia * w * w;
        // Tolerance: a handful of roundings on values of order 10.
        assert!((t - expected).abs() < 1e-14 * expected, "{t} vs {expected}");
    }
}
