//! The floating-base chain in vacuo (docs/model.md §11.1, §11.3) by the spatial-vector
//! algorithms: the composite-rigid-body algorithm for M(Q) and the recursive Newton–Euler
//! algorithm for M Q̈ + c(Q, Q̇), in planar spatial vectors expressed in the world frame at the
//! world origin (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2, 5 and 6,
//! reduced to the plane).
//!
//! A planar motion vector is `(ω, v_x, v_y)`, with `v` the velocity of the body-fixed point
//! momentarily at the origin; a force vector is `(n, f_x, f_y)`, `n` the moment about the
//! origin. The base is reached from the world by three joints, X and Y prismatic and a
//! revolute ψ at joint 1; the links by the revolute joints q_1..q_N. Coordinates as in
//! docs/model.md §11.1: link directions aft `−(cos φ, sin φ)`, the forebody's centroid
//! `c_0` forward of joint 1 along `(cos ψ, sin ψ)`. Nothing here is shared with `freeswim`.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::reference::chain::LinkParams;

/// The floating-base model: a forebody (mass kg, centroidal inertia kg·m², centroid m
/// forward of joint 1) and the tail links.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingChain {
    /// Forebody mass, kg.
    pub base_mass: f64,
    /// Forebody centroidal yaw inertia, kg·m².
    pub base_inertia: f64,
    /// Forebody centroid forward of joint 1, m.
    pub base_centroid: f64,
    /// The tail links.
    pub links: Vec<LinkParams>,
}

/// Spatial inertia at the origin of a body of mass `m`, centroidal inertia `ic` and world
/// centroid `c`.
fn inertia(m: f64, ic: f64, c: [f64; 2]) -> Matrix3<f64> {
    Matrix3::new(
        ic + m * (c[0] * c[0] + c[1] * c[1]),
        -m * c[1],
        m * c[0],
        -m * c[1],
        m,
        0.0,
        m * c[0],
        0.0,
        m,
    )
}

/// Motion cross product `a ×_m b`.
fn cross_motion(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(0.0, -a[0] * b[2] + b[0] * a[2], a[0] * b[1] - b[0] * a[1])
}

/// Force cross product `v ×_f f`.
fn cross_force(v: &Vector3<f64>, f: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v[1] * f[2] - v[2] * f[1], -v[0] * f[2], v[0] * f[1])
}

/// Motion subspace of a revolute joint at the world point `p`.
fn revolute(p: [f64; 2]) -> Vector3<f64> {
    Vector3::new(1.0, p[1], -p[0])
}

impl FloatingChain {
    /// Degrees of freedom 3 + N.
    #[must_use]
    pub fn dof(&self) -> usize {
        3 + self.links.len()
    }

    /// Joint axes (motion subspaces, one per coordinate) and the bodies' spatial inertias
    /// (forebody first) at the pose `q`.
    fn geometry(&self, q: &[f64]) -> (Vec<Vector3<f64>>, Vec<Matrix3<f64>>) {
        let n = self.links.len();
        assert_eq!(q.len(), n + 3, "Q has 3 + N entries");
        let mut axes = vec![
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(0.0, 0.0, 1.0),
            revolute([q[0], q[1]]),
        ];
        let psi = q[2];
        let c0 = [
            q[0] + self.base_centroid * psi.cos(),
            q[1] + self.base_centroid * psi.sin(),
        ];
        let mut bodies = vec![inertia(self.base_mass, self.base_inertia, c0)];
        let mut joint = [q[0], q[1]];
        let mut phi = psi;
        for (i, l) in self.links.iter().enumerate() {
            phi += q[3 + i];
            let dir = [-phi.cos(), -phi.sin()];
            if i > 0 {
                axes.push(revolute(joint));
            }
            let c = [
                joint[0] + l.centroid * dir[0],
                joint[1] + l.centroid * dir[1],
            ];
            bodies.push(inertia(l.mass, l.inertia, c));
            if i == 0 {
                // Joint 1 sits where the base's ψ joint does.
                axes.push(revolute([q[0], q[1]]));
            }
            joint = [joint[0] + l.length * dir[0], joint[1] + l.length * dir[1]];
        }
        (axes, bodies)
    }

    /// The body each coordinate first moves: coordinates 0..=2 move the forebody (body 0),
    /// q_i moves link i (body i).
    fn body_of(coordinate: usize) -> usize {
        coordinate.saturating_sub(2)
    }

    /// The mass matrix M(Q) by the composite-rigid-body algorithm, kg, kg·m, kg·m².
    #[must_use]
    pub fn mass_matrix(&self, q: &[f64]) -> DMatrix<f64> {
        let dof = self.dof();
        let (axes, bodies) = self.geometry(q);
        // Composite inertia of the subtree from body k on.
        let mut composite = bodies.clone();
        for k in (0..bodies.len() - 1).rev() {
            composite[k] = composite[k] + composite[k + 1];
        }
        DMatrix::from_fn(dof, dof, |i, j| {
            let later = Self::body_of(i.max(j));
            (axes[i].transpose() * composite[later] * axes[j])[0]
        })
    }

    /// Inverse dynamics M Q̈ + c by the recursive Newton–Euler algorithm, N and N·m.
    #[must_use]
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        let dof = self.dof();
        let (axes, bodies) = self.geometry(q);
        let nb = bodies.len();
        // Velocity and acceleration after each joint, in coordinate order.
        let mut v = Vector3::zeros();
        let mut a = Vector3::zeros();
        let mut body_v = vec![Vector3::zeros(); nb];
        let mut body_a = vec![Vector3::zeros(); nb];
        for k in 0..dof {
            let vj = axes[k] * qd[k];
            let v_new = v + vj;
            a += axes[k] * qdd[k] + cross_motion(&v_new, &vj);
            v = v_new;
            let b = Self::body_of(k);
            if k >= 2 {
                body_v[b] = v;
                body_a[b] = a;
            }
        }
        let forces: Vec<Vector3<f64>> = (0..nb)
            .map(|b| bodies[b] * body_a[b] + cross_force(&body_v[b], &(bodies[b] * body_v[b])))
            .collect();
        let mut subtree = vec![Vector3::zeros(); nb + 1];
        for b in (0..nb).rev() {
            subtree[b] = subtree[b + 1] + forces[b];
        }
        DVector::from_fn(dof, |k, _| {
            (axes[k].transpose() * subtree[Self::body_of(k)])[0]
        })
    }
}
