//! Composite-rigid-body algorithm for the joint-space inertia matrix H(q) of the planar
//! chain (docs/model.md §4.3, eq 2.14).
//!
//! # Derivation (planar spatial algebra, everything in the fixed frame at the origin O)
//!
//! A planar rigid-body motion is the 3-vector v̂ = (ω, v_O): the angular velocity ω and the
//! velocity v_O of the body-fixed point momentarily at O. A body point P then moves with
//! v_P = v_O + ω ẑ × P, ẑ × (a_x, a_y) = (−a_y, a_x).
//!
//! **Joint motion subspaces.** Joint j rotates everything aft of it about J_j, so at unit
//! rate it gives ω = 1 and v_O = ẑ × (O − J_j) = (J_j,y, −J_j,x):
//! S_j = (1, J_j,y, −J_j,x). Link k's motion is the sum over the joints it hangs from,
//! v̂_k = Σ_(j≤k) S_j q̇_j.
//!
//! **Spatial inertia.** For a link of mass m, centroid c and centroidal inertia Ic,
//! ½ ∫ |v_P|² dm = ½ v̂ᵀ I v̂ with (using ∫ P dm = m c and ∫ |P|² dm = Ic + m |c|²)
//!
//! ```text
//!       ⎡ Ic + m|c|²   −m c_y   m c_x ⎤
//!   I = ⎢   −m c_y       m        0   ⎥
//!       ⎣   m c_x        0        m   ⎦
//! ```
//!
//! **Composite bodies.** T = ½ Σ_k v̂_kᵀ I_k v̂_k = ½ Σ_(i,j) q̇_i q̇_j Σ_(k ≥ max(i,j)) S_iᵀ I_k S_j,
//! so H_ij = S_iᵀ I^C_(max(i,j)) S_j with the composite inertia I^C_j = Σ_(k≥j) I_k of links
//! j..N. Because all inertias are expressed at the same point O, composites add without
//! transformation: I^C_j = I_j + I^C_(j+1). Physically, S_iᵀ I^C_j S_j is the moment about
//! joint i needed to give the composite body j..N a unit angular acceleration about joint j
//! from rest. The cost is O(N²). H is symmetric by construction; it is positive definite
//! because T > 0 whenever q̇ ≠ 0 (every link has positive mass and inertia).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::error::{Result, VerifyError};
use crate::reference::chain::Chain;

/// Joint-space inertia matrix H(q), kg·m² (N·m per rad/s²), at joint angles q (rad):
/// T = ½ q̇ᵀ H q̇ and ID(q, q̇, q̈) = H q̈ + c(q, q̇).
pub fn mass_matrix(chain: &Chain, q: &DVector<f64>) -> Result<DMatrix<f64>> {
    let n = chain.joints();
    let joints = chain.joint_positions(q)?;
    let centroids = chain.centroid_positions(q)?;

    // `joints` also holds the tip as its last entry; only the N joints have a subspace.
    let subspaces: Vec<Vector3<f64>> = joints[..n]
        .iter()
        .map(|j| motion_subspace(j.x, j.y))
        .collect();

    // Backward sweep: composite inertias I^C_j and the "forces" F_j = I^C_j S_j.
    let mut composite = Matrix3::zeros();
    let mut forces = vec![Vector3::zeros(); n];
    for j in (0..n).rev() {
        let link = &chain.links()[j];
        composite += spatial_inertia(link.mass, link.inertia, centroids[j].x, centroids[j].y);
        forces[j] = composite * subspaces[j];
    }

    let mut h = DMatrix::zeros(n, n);
    for j in 0..n {
        for i in 0..=j {
            let value = subspaces[i].dot(&forces[j]);
            h[(i, j)] = value;
            h[(j, i)] = value;
        }
    }
    if h.iter().all(|x| x.is_finite()) {
        Ok(h)
    } else {
        Err(VerifyError::Overflow {
            what: "mass matrix",
        })
    }
}

/// Motion subspace S = (1, J_y, −J_x) of a revolute joint at (J_x, J_y), m.
fn motion_subspace(jx: f64, jy: f64) -> Vector3<f64> {
    Vector3::new(1.0, jy, -jx)
}

/// Planar spatial inertia about the origin of a body with mass m (kg), centroidal inertia
/// Ic (kg·m²) and centroid (cx, cy) (m).
fn spatial_inertia(m: f64, ic: f64, cx: f64, cy: f64) -> Matrix3<f64> {
    Matrix3::new(
        ic + m * (cx * cx + cy * cy),
        -m * cy,
        m * cx,
        -m * cy,
        m,
        0.0,
        m * cx,
        0.0,
        m,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::chain::LinkParams;

    /// Two links at q = 0 (straight along x), by hand from eq 2.14: J_L(1) = Lc_1 (0,1)ᵀ[1 0],
    /// J_L(2) = (0,1)ᵀ[L_1 + Lc_2, Lc_2], so
    /// H_11 = Ic_1 + m_1 Lc_1² + Ic_2 + m_2 (L_1 + Lc_2)²,
    /// H_12 = Ic_2 + m_2 Lc_2 (L_1 + Lc_2), H_22 = Ic_2 + m_2 Lc_2².
    #[test]
    fn two_links_straight() {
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
        let h = mass_matrix(&chain, &DVector::zeros(2)).unwrap();
        let r = a.length + b.centroid;
        let h11 = a.inertia + a.mass * a.centroid.powi(2) + b.inertia + b.mass * r * r;
        let h12 = b.inertia + b.mass * b.centroid * r;
        let h22 = b.inertia + b.mass * b.centroid.powi(2);
        // Tolerance: a few roundings on values of order 1.
        let tol = 1e-14;
        assert!((h[(0, 0)] - h11).abs() < tol);
        assert!((h[(0, 1)] - h12).abs() < tol);
        assert!((h[(1, 0)] - h12).abs() < tol);
        assert!((h[(1, 1)] - h22).abs() < tol);
    }

    /// Two links with joint 2 bent by q_2: eq 2.14 gives
    /// H_12 = Ic_2 + m_2 (Lc_2² + L_1 Lc_2 cos q_2), independent of q_1 (rotating the whole
    /// chain about the fixed joint 1 changes nothing).
    #[test]
    fn two_links_bent() {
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
        let q2 = 0.7_f64;
        let h = mass_matrix(&chain, &DVector::from_vec(vec![-1.3, q2])).unwrap();
        let h12 = b.inertia + b.mass * (b.centroid.powi(2) + a.length * b.centroid * q2.cos());
        let h11 = a.inertia
            + a.mass * a.centroid.powi(2)
            + b.inertia
            + b.mass
                * (a.length.powi(2) + b.centroid.powi(2) + 2.0 * a.length * b.centroid * q2.cos());
        // Tolerance: the spatial form subtracts terms of order m |J|² ≈ 3 that cancel to the
        // q_1-independent result; rounding stays below 1e-14 of that.
        let tol = 1e-13;
        assert!((h[(0, 1)] - h12).abs() < tol, "{} vs {h12}", h[(0, 1)]);
        assert!((h[(0, 0)] - h11).abs() < tol, "{} vs {h11}", h[(0, 0)]);
    }
}
