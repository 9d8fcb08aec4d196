//! The floating-base planar chain: a rigid forebody with the N-link tail hanging from it
//! (docs/model.md §11.1–§11.3).
//!
//! # Coordinates
//!
//! `Q = (x, y, ψ, q_1, …, q_N)`: `(x, y)` is joint 1's position in the world (m), `ψ` the
//! heading, the angle of the nose direction from the world's `+X` axis (rad), `q` the
//! relative joint angles of the fixed-base model (rad). Body `k` (0 the forebody, 1..N the
//! links) has the world angle `φ_k = ψ + q_1 + … + q_k`; its points lie along
//! `u(φ) = −(cos φ, sin φ)` (aft) from its proximal point, joint 1 for the forebody (whose
//! points forward of joint 1 have negative distance) and joint k for link k. The body frame
//! of the fixed-base model (x aft, y lateral) is the world frame rotated by `ψ + π`, a proper
//! rotation: with the base clamped the joint rows are the fixed-base model's H and c exactly.
//!
//! # Dynamics
//!
//! Kane's form of Newton–Euler: for bodies of mass `m_k` and centroidal inertia `I_k`, with
//! centroid velocity `v_k = J_k Q̇` and angular rate `φ̇_k = a_kᵀ Q̇`,
//! `M(Q) = Σ m_k J_kᵀ J_k + I_k a_k a_kᵀ` and `c(Q, Q̇) = Σ m_k J_kᵀ (J̇_k Q̇)` (the angle
//! Jacobians `a_k` are constant). The water adds its strip kinetic energy and Lighthill's
//! trailing-edge terms ([`crate::hydro`]).

use geometry::{Forebody, Link, Vehicle};

use crate::FreeSwimError;

/// Aft unit vector of a body at world angle φ, `u(φ) = −(cos φ, sin φ)`.
#[inline]
pub(crate) fn aft(phi: f64) -> [f64; 2] {
    [-phi.cos(), -phi.sin()]
}

/// `du/dφ = (sin φ, −cos φ)`.
#[inline]
pub(crate) fn aft_rate(phi: f64) -> [f64; 2] {
    [phi.sin(), -phi.cos()]
}

/// The rigid free-swimming vehicle: forebody and tail links, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeBody {
    pub(crate) forebody: Forebody,
    pub(crate) links: Vec<Link>,
}

impl FreeBody {
    /// The vehicle's forebody and tail.
    ///
    /// # Errors
    ///
    /// [`FreeSwimError::NoForebody`] when the file has no `[forebody]` table.
    pub fn new(vehicle: &Vehicle) -> Result<Self, FreeSwimError> {
        let forebody = vehicle.forebody.ok_or_else(|| FreeSwimError::NoForebody {
            vehicle: vehicle.name.clone(),
        })?;
        Ok(Self::from_parts(forebody, vehicle.links.clone()))
    }

    /// A vehicle from its forebody and links (both already validated).
    #[must_use]
    pub fn from_parts(forebody: Forebody, links: Vec<Link>) -> Self {
        Self { forebody, links }
    }

    /// Tail link count N.
    #[must_use]
    pub fn joints(&self) -> usize {
        self.links.len()
    }

    /// Degrees of freedom, 3 + N.
    #[must_use]
    pub fn dof(&self) -> usize {
        3 + self.links.len()
    }

    /// The forebody.
    #[must_use]
    pub fn forebody(&self) -> &Forebody {
        &self.forebody
    }

    /// The tail links.
    #[must_use]
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Total mass, kg.
    #[must_use]
    pub fn mass(&self) -> f64 {
        self.forebody.mass + self.links.iter().map(|l| l.mass).sum::<f64>()
    }

    /// The kinematics of every body at `(Q, Q̇)`.
    #[track_caller]
    #[must_use]
    pub fn frame(&self, q: &[f64], qd: &[f64]) -> Frame {
        Frame::new(self, q, qd)
    }

    /// Rigid-body mass matrix M(Q) into `m` ((3+N)², row-major) and the velocity-product
    /// forces c(Q, Q̇) into `c` (3+N): the equations `M Q̈ + c = Q_ext`, in N and N·m.
    #[track_caller]
    pub fn rigid(&self, frame: &Frame, m: &mut [f64], c: &mut [f64]) {
        let n = self.dof();
        assert_eq!(m.len(), n * n, "mass matrix buffer");
        assert_eq!(c.len(), n, "force buffer");
        m.fill(0.0);
        c.fill(0.0);
        let mut add = |body: usize, d: f64, mass: f64, inertia: f64| {
            let p = frame.point(body, d);
            for i in 0..n {
                let ji = p.column(frame, i);
                c[i] += mass * (ji[0] * p.bias[0] + ji[1] * p.bias[1]);
                for j in 0..n {
                    let jj = p.column(frame, j);
                    m[i * n + j] += mass * (ji[0] * jj[0] + ji[1] * jj[1])
                        + inertia * frame.angle_jacobian(body, i) * frame.angle_jacobian(body, j);
                }
            }
        };
        add(
            0,
            -self.forebody.centroid,
            self.forebody.mass,
            self.forebody.inertia,
        );
        for (k, link) in self.links.iter().enumerate() {
            add(k + 1, link.centroid, link.mass, link.inertia);
        }
    }

    /// Linear momentum (kg·m/s) and angular momentum about the world origin (kg·m²/s) of the
    /// rigid bodies, `[P_X, P_Y, L_Z]`, from each body's centroid velocity and spin.
    #[track_caller]
    #[must_use]
    pub fn momentum(&self, frame: &Frame) -> [f64; 3] {
        let mut out = [0.0; 3];
        let mut add = |body: usize, d: f64, mass: f64, inertia: f64| {
            let p = frame.point(body, d);
            out[0] += mass * p.velocity[0];
            out[1] += mass * p.velocity[1];
            out[2] += mass * (p.position[0] * p.velocity[1] - p.position[1] * p.velocity[0])
                + inertia * frame.phid[body];
        };
        add(
            0,
            -self.forebody.centroid,
            self.forebody.mass,
            self.forebody.inertia,
        );
        for (k, link) in self.links.iter().enumerate() {
            add(k + 1, link.centroid, link.mass, link.inertia);
        }
        out
    }
}

/// Kinematics of every body at one state: angles, rates, proximal points, their velocities,
/// velocity-product accelerations and position Jacobians.
#[derive(Debug, Clone)]
pub struct Frame {
    n: usize,
    /// World angle φ_k of body k (0 the forebody), rad.
    pub phi: Vec<f64>,
    /// Angular rate φ̇_k, rad/s.
    pub phid: Vec<f64>,
    /// Proximal point of body k (joint 1 for bodies 0 and 1), m.
    pub origin: Vec<[f64; 2]>,
    /// Its velocity, m/s.
    pub origin_velocity: Vec<[f64; 2]>,
    /// Its acceleration at Q̈ = 0 (J̇ Q̇), m/s².
    pub origin_bias: Vec<[f64; 2]>,
    /// ∂(proximal point of body k)/∂Q_j, `jacobian[k * (3+N) + j]`.
    jacobian: Vec<[f64; 2]>,
}

/// A point fixed to one body, at one state.
#[derive(Debug, Clone, Copy)]
pub struct Point {
    /// Body index (0 the forebody).
    pub body: usize,
    /// Distance aft from the body's proximal point, m.
    pub d: f64,
    /// World position, m.
    pub position: [f64; 2],
    /// Velocity, m/s.
    pub velocity: [f64; 2],
    /// Acceleration at Q̈ = 0, m/s².
    pub bias: [f64; 2],
    /// `du/dφ` of the body.
    rate: [f64; 2],
}

impl Point {
    /// Column j of the point's position Jacobian ∂r/∂Q_j.
    #[inline]
    #[must_use]
    pub fn column(&self, frame: &Frame, j: usize) -> [f64; 2] {
        let g = frame.jacobian[self.body * (frame.n + 3) + j];
        let a = frame.angle_jacobian(self.body, j);
        [
            g[0] + self.d * self.rate[0] * a,
            g[1] + self.d * self.rate[1] * a,
        ]
    }
}

impl Frame {
    #[track_caller]
    fn new(body: &FreeBody, q: &[f64], qd: &[f64]) -> Self {
        let n = body.joints();
        let dof = n + 3;
        assert_eq!(q.len(), dof, "state Q has 3 + N entries");
        assert_eq!(qd.len(), dof, "rates Q̇ have 3 + N entries");
        let mut phi = vec![q[2]; n + 1];
        let mut phid = vec![qd[2]; n + 1];
        for k in 1..=n {
            phi[k] = phi[k - 1] + q[2 + k];
            phid[k] = phid[k - 1] + qd[2 + k];
        }
        let origin = vec![[q[0], q[1]]; n + 1];
        let origin_velocity = vec![[qd[0], qd[1]]; n + 1];
        let origin_bias = vec![[0.0, 0.0]; n + 1];
        let mut jacobian = vec![[0.0, 0.0]; (n + 1) * dof];
        for k in 0..=1.min(n) {
            jacobian[k * dof] = [1.0, 0.0];
            jacobian[k * dof + 1] = [0.0, 1.0];
        }
        let mut frame = Self {
            n,
            phi,
            phid,
            origin,
            origin_velocity,
            origin_bias,
            jacobian,
        };
        for k in 1..n {
            let l = body.links[k - 1].length;
            let (u, du) = (aft(frame.phi[k]), aft_rate(frame.phi[k]));
            let w = frame.phid[k];
            for i in 0..2 {
                frame.origin[k + 1][i] = frame.origin[k][i] + l * u[i];
                frame.origin_velocity[k + 1][i] = frame.origin_velocity[k][i] + l * du[i] * w;
                frame.origin_bias[k + 1][i] = frame.origin_bias[k][i] - l * u[i] * w * w;
            }
            for j in 0..dof {
                let a = frame.angle_jacobian(k, j);
                let g = frame.jacobian[k * dof + j];
                frame.jacobian[(k + 1) * dof + j] = [g[0] + l * du[0] * a, g[1] + l * du[1] * a];
            }
        }
        frame
    }

    /// ∂φ_body/∂Q_j: 1 for the heading and for the joints at or before the body, else 0.
    #[inline]
    #[must_use]
    pub fn angle_jacobian(&self, body: usize, j: usize) -> f64 {
        match j {
            0 | 1 => 0.0,
            2 => 1.0,
            _ => f64::from(u8::from(j - 2 <= body)),
        }
    }

    /// The point `d` aft of body `body`'s proximal point (negative on the forebody: forward
    /// of joint 1).
    #[inline]
    #[must_use]
    pub fn point(&self, body: usize, d: f64) -> Point {
        let (phi, w) = (self.phi[body], self.phid[body]);
        let (u, du) = (aft(phi), aft_rate(phi));
        let (o, v, b) = (
            self.origin[body],
            self.origin_velocity[body],
            self.origin_bias[body],
        );
        Point {
            body,
            d,
            position: [o[0] + d * u[0], o[1] + d * u[1]],
            velocity: [v[0] + d * du[0] * w, v[1] + d * du[1] * w],
            bias: [b[0] - d * u[0] * w * w, b[1] - d * u[1] * w * w],
            rate: du,
        }
    }
}
