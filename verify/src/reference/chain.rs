//! The planar revolute chain (docs/model.md §4): parameters, forward kinematics of joints and
//! centroids, and centroid velocities.
//!
//! Conventions. The chain moves in a horizontal plane with fixed axes (x forward-aft,
//! y lateral). Joint 1 sits at the origin and does not move. Joint angles q are
//! *relative*: link i has the absolute angle θ_i = q_1 + … + q_i, measured from the x axis,
//! and its unit vector is e_i = (cos θ_i, sin θ_i). With e⊥_i = (−sin θ_i, cos θ_i):
//!
//! - joint k+1: J_(k+1) = J_k + L_k e_k, J_1 = 0 (J_(N+1) is the tail tip);
//! - centroid of link i: p_i = J_i + Lc_i e_i = Σ_(j<i) L_j e_j + Lc_i e_i;
//! - absolute rate ω_i = q̇_1 + … + q̇_i, and because ė_j = ω_j e⊥_j,
//!   ṗ_i = Σ_(j<i) L_j ω_j e⊥_j + Lc_i ω_i e⊥_i.
//!
//! All quantities are SI: m, kg, kg·m², rad, rad/s.

use nalgebra::{DVector, Vector2};

use crate::error::{Result, VerifyError};

/// Largest number of links the reference model accepts (docs/model.md §2.6: chains of 1 to 16 links).
pub const MAX_LINKS: usize = 16;

/// Physical parameters of one rigid link, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkParams {
    /// Mass m of the link (including entrained free-flood water), kg; finite, > 0.
    pub mass: f64,
    /// Moment of inertia Ic about the vertical axis through the centroid, kg·m²; finite, > 0.
    pub inertia: f64,
    /// Joint-to-joint length L, m; finite, > 0.
    pub length: f64,
    /// Distance Lc from the proximal joint to the centroid along the link, m; 0 ≤ Lc ≤ L.
    pub centroid: f64,
}

impl LinkParams {
    fn validate(&self, link: usize) -> Result<()> {
        let bad = |field: &'static str, value: f64, requirement: &'static str| {
            Err(VerifyError::InvalidLink {
                link,
                field,
                value,
                requirement,
            })
        };
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return bad("mass", self.mass, "finite and > 0 kg");
        }
        if !(self.inertia.is_finite() && self.inertia > 0.0) {
            return bad("inertia", self.inertia, "finite and > 0 kg·m²");
        }
        if !(self.length.is_finite() && self.length > 0.0) {
            return bad("length", self.length, "finite and > 0 m");
        }
        if !(self.centroid.is_finite() && (0.0..=self.length).contains(&self.centroid)) {
            return bad("centroid", self.centroid, "finite and within [0, length] m");
        }
        Ok(())
    }
}

/// A validated planar serial chain of 1 to [`MAX_LINKS`] revolute links, joint 1 fixed at
/// the origin, no gravity (horizontal plane). Link order is from joint 1 aft.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    links: Vec<LinkParams>,
}

impl Chain {
    /// Builds a chain after checking the link count and every link's invariants
    /// (see [`LinkParams`]).
    pub fn new(links: Vec<LinkParams>) -> Result<Self> {
        if links.is_empty() || links.len() > MAX_LINKS {
            return Err(VerifyError::LinkCount {
                found: links.len(),
                max: MAX_LINKS,
            });
        }
        for (i, link) in links.iter().enumerate() {
            link.validate(i)?;
        }
        Ok(Self { links })
    }

    /// The links, from joint 1 aft.
    pub fn links(&self) -> &[LinkParams] {
        &self.links
    }

    /// Number of joints N (equal to the number of links; the length of q, q̇, q̈, τ).
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// Length of the straight tail Σ L_k, m: the distance from joint 1 to the tip when all
    /// joint angles are zero.
    pub fn tail_length(&self) -> f64 {
        self.links.iter().map(|l| l.length).sum()
    }

    /// Distance X_(k−1) = L_1 + … + L_(k−1) of each joint k = 1..N from joint 1 along the
    /// straight tail, m (the first entry is 0).
    pub fn joint_offsets(&self) -> Vec<f64> {
        let mut acc = 0.0;
        self.links
            .iter()
            .map(|l| {
                let here = acc;
                acc += l.length;
                here
            })
            .collect()
    }

    /// Checks that `v` has one finite entry per joint.
    pub(crate) fn check_vector(&self, what: &'static str, v: &DVector<f64>) -> Result<()> {
        if v.len() != self.joints() {
            return Err(VerifyError::Dimension {
                what,
                expected: self.joints(),
                found: v.len(),
            });
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(VerifyError::NonFinite { what });
        }
        Ok(())
    }

    /// Absolute link angles θ_i = q_1 + … + q_i, rad, from relative joint angles q (rad).
    pub fn absolute_angles(&self, q: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_vector("q", q)?;
        finite("absolute angles", prefix_sums(q))
    }

    /// Absolute link angular velocities ω_i = q̇_1 + … + q̇_i, rad/s, from joint rates q̇ (rad/s).
    pub fn angular_velocities(&self, qd: &DVector<f64>) -> Result<DVector<f64>> {
        self.check_vector("qd", qd)?;
        finite("angular velocities", prefix_sums(qd))
    }

    /// Positions of joints 1..N followed by the tail tip (N + 1 points), m, in the fixed
    /// frame with joint 1 at the origin.
    pub fn joint_positions(&self, q: &DVector<f64>) -> Result<Vec<Vector2<f64>>> {
        let theta = self.absolute_angles(q)?;
        let mut points = Vec::with_capacity(self.joints() + 1);
        let mut j = Vector2::zeros();
        points.push(j);
        for (link, &t) in self.links.iter().zip(theta.iter()) {
            j += link.length * unit(t);
            points.push(j);
        }
        Ok(points)
    }

    /// Centroid positions p_i = J_i + Lc_i e_i of links 1..N, m.
    pub fn centroid_positions(&self, q: &DVector<f64>) -> Result<Vec<Vector2<f64>>> {
        let theta = self.absolute_angles(q)?;
        let joints = self.joint_positions(q)?;
        Ok(self
            .links
            .iter()
            .zip(theta.iter())
            .zip(joints.iter())
            .map(|((link, &t), j)| j + link.centroid * unit(t))
            .collect())
    }

    /// Centroid velocities ṗ_i = Σ_(j<i) L_j ω_j e⊥_j + Lc_i ω_i e⊥_i of links 1..N, m/s,
    /// at joint angles q (rad) and joint rates q̇ (rad/s).
    pub fn centroid_velocities(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
    ) -> Result<Vec<Vector2<f64>>> {
        let theta = self.absolute_angles(q)?;
        let omega = self.angular_velocities(qd)?;
        let mut joint_velocity = Vector2::zeros();
        let mut out = Vec::with_capacity(self.joints());
        for ((link, &t), &w) in self.links.iter().zip(theta.iter()).zip(omega.iter()) {
            let perp = normal(t);
            out.push(joint_velocity + link.centroid * w * perp);
            joint_velocity += link.length * w * perp;
        }
        if out.iter().any(|v| !(v.x.is_finite() && v.y.is_finite())) {
            return Err(VerifyError::Overflow {
                what: "centroid velocities",
            });
        }
        Ok(out)
    }
}

/// Unit vector e = (cos θ, sin θ) along a link at absolute angle θ.
pub(crate) fn unit(theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c, s)
}

/// Unit normal e⊥ = ẑ × e = (−sin θ, cos θ) of a link at absolute angle θ.
pub(crate) fn normal(theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(-s, c)
}

/// Planar cross product a × b = a_x b_y − a_y b_x (the z component of the 3-D product).
pub(crate) fn cross(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Running sums (v_1, v_1 + v_2, …): relative joint quantities to absolute link quantities.
pub(crate) fn prefix_sums(v: &DVector<f64>) -> DVector<f64> {
    let mut acc = 0.0;
    v.map(|x| {
        acc += x;
        acc
    })
}

/// Returns `v` if every entry is finite, an [`VerifyError::Overflow`] otherwise.
pub(crate) fn finite(what: &'static str, v: DVector<f64>) -> Result<DVector<f64>> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(VerifyError::Overflow { what })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(mass: f64, inertia: f64, length: f64, centroid: f64) -> LinkParams {
        LinkParams {
            mass,
            inertia,
            length,
            centroid,
        }
    }

    #[test]
    fn rejects_bad_chains() {
        assert!(matches!(
            Chain::new(vec![]),
            Err(VerifyError::LinkCount { found: 0, .. })
        ));
        assert!(matches!(
            Chain::new(vec![link(1.0, 1.0, 1.0, 0.5); MAX_LINKS + 1]),
            Err(VerifyError::LinkCount { found: 17, .. })
        ));
        let cases = [
            (link(0.0, 1.0, 1.0, 0.5), "mass"),
            (link(1.0, f64::NAN, 1.0, 0.5), "inertia"),
            (link(1.0, 1.0, -1.0, 0.5), "length"),
            (link(1.0, 1.0, 1.0, 1.5), "centroid"),
        ];
        for (bad, name) in cases {
            let err = Chain::new(vec![link(1.0, 1.0, 1.0, 0.5), bad]).unwrap_err();
            assert!(
                matches!(err, VerifyError::InvalidLink { link: 1, field, .. } if field == name),
                "{err}"
            );
        }
    }

    #[test]
    fn rejects_bad_vectors() {
        let chain = Chain::new(vec![link(1.0, 1.0, 1.0, 0.5); 2]).unwrap();
        assert!(matches!(
            chain.joint_positions(&DVector::zeros(3)),
            Err(VerifyError::Dimension {
                expected: 2,
                found: 3,
                ..
            })
        ));
        assert!(matches!(
            chain.absolute_angles(&DVector::from_vec(vec![0.0, f64::INFINITY])),
            Err(VerifyError::NonFinite { what: "q" })
        ));
    }

    /// A right-angle configuration computed by hand: link 1 along x (θ_1 = 0), link 2 turned
    /// by q_2 = π/2 so it points along +y. Joint 2 at (L_1, 0), tip at (L_1, L_2), centroid 2
    /// at (L_1, Lc_2). With q̇ = (1, 0): ω = (1, 1), ṗ_1 = Lc_1·(0, 1),
    /// ṗ_2 = L_1·(0, 1) + Lc_2·(−1, 0).
    #[test]
    fn right_angle_configuration() {
        let chain = Chain::new(vec![link(1.0, 1.0, 2.0, 0.5), link(1.0, 1.0, 3.0, 1.0)]).unwrap();
        let q = DVector::from_vec(vec![0.0, std::f64::consts::FRAC_PI_2]);
        let qd = DVector::from_vec(vec![1.0, 0.0]);
        // Tolerance: cos(π/2) evaluates to 6.1e-17, times lengths of order 1.
        let tol = 1e-15;
        let joints = chain.joint_positions(&q).unwrap();
        assert!((joints[1] - Vector2::new(2.0, 0.0)).norm() < tol);
        assert!((joints[2] - Vector2::new(2.0, 3.0)).norm() < tol);
        let centroids = chain.centroid_positions(&q).unwrap();
        assert!((centroids[0] - Vector2::new(0.5, 0.0)).norm() < tol);
        assert!((centroids[1] - Vector2::new(2.0, 1.0)).norm() < tol);
        let v = chain.centroid_velocities(&q, &qd).unwrap();
        assert!((v[0] - Vector2::new(0.0, 0.5)).norm() < tol);
        assert!((v[1] - Vector2::new(-1.0, 2.0)).norm() < tol);
        assert_eq!(chain.joint_offsets(), vec![0.0, 2.0]);
        assert_eq!(chain.tail_length(), 5.0);
    }
}
