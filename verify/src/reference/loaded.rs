//! Recursive Newton–Euler inverse dynamics of a planar chain in a vertical (or any) plane:
//! gravity, buoyancy, centroids anywhere in each link's plane, and joints with viscous
//! damping, Coulomb friction and armature. Written from the free-body diagrams with
//! nalgebra vectors only, sharing no code with the models it checks.
//!
//! # Derivation
//!
//! e_i = (cos θ_i, sin θ_i), θ_i = q_1 + … + q_i; a point of link i with link-frame
//! coordinates (α, β) sits at d = α e_i + β e⊥_i from joint i, e⊥_i = (−sin θ_i, cos θ_i).
//! A vector d fixed in link i has d̈ = α_i d⊥ − ω_i² d (d⊥ is d turned by +90°), with ω_i,
//! α_i the link's absolute angular velocity and acceleration. So, with J̈_1 = 0,
//!
//! - centroid: a_i = J̈_i + α_i d_c⊥ − ω_i² d_c,
//! - next joint: J̈_(i+1) = J̈_i + α_i (L_i e_i)⊥ − ω_i² L_i e_i.
//!
//! Forces on link i: f_i from body i−1 at joint i, −f_(i+1) from link i+1 at joint i+1,
//! its weight m_i g at its centroid and the buoyancy −ρ V_i g at its centre of buoyancy
//! d_b. Newton: f_i = f_(i+1) + m_i a_i − m_i g + ρ V_i g. Euler about the centroid
//! (J_i − p_i = −d_c, J_(i+1) − p_i = L_i e_i − d_c, b_i − p_i = d_b − d_c):
//!
//! n_i = n_(i+1) + Ic_i α_i + d_c × f_i + (L_i e_i − d_c) × f_(i+1) + (d_b − d_c) × (ρ V_i g).
//!
//! The joint's actuator supplies n_i plus what the joint itself takes: the rotor's reflected
//! inertia I_a q̈_i, the viscous torque d q̇_i and the Coulomb torque f sign(q̇_i):
//! τ_i = n_i + I_a q̈_i + d q̇_i + f sign(q̇_i), sign(0) = 0.

use nalgebra::{DVector, Vector2};

/// One link with everything this reference models, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadedLink {
    /// Mass, kg.
    pub mass: f64,
    /// Moment of inertia about the centroid, kg·m².
    pub inertia: f64,
    /// Joint-to-joint length, m.
    pub length: f64,
    /// Centroid in the link frame [along, across], m.
    pub centroid: [f64; 2],
    /// Viscous damping of the proximal joint, N·m·s/rad.
    pub damping: f64,
    /// Coulomb friction torque of the proximal joint, N·m.
    pub friction: f64,
    /// Reflected rotor inertia at the proximal joint, kg·m².
    pub armature: f64,
    /// Displaced volume, m³.
    pub volume: f64,
    /// Centre of buoyancy in the link frame [along, across], m.
    pub buoyancy: [f64; 2],
}

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn cross(a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

fn in_link(theta: f64, p: [f64; 2]) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(p[0] * c - p[1] * s, p[0] * s + p[1] * c)
}

fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Joint torques τ (N·m) for accelerations q̈ at angles q and rates q̇ of `links` under
/// gravity `gravity` (m/s², base frame) in water of density `rho` (kg/m³).
///
/// # Panics
///
/// If `q`, `qd` or `qdd` is not one value per link.
#[must_use]
pub fn inverse_dynamics(
    links: &[LoadedLink],
    gravity: [f64; 2],
    rho: f64,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    qdd: &DVector<f64>,
) -> DVector<f64> {
    let n = links.len();
    assert!(q.len() == n && qd.len() == n && qdd.len() == n);
    let g = Vector2::new(gravity[0], gravity[1]);
    let (mut theta, mut omega, mut alpha) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut t, mut w, mut a) = (0.0, 0.0, 0.0);
    for i in 0..n {
        t += q[i];
        w += qd[i];
        a += qdd[i];
        theta[i] = t;
        omega[i] = w;
        alpha[i] = a;
    }
    let mut joint_acc = Vector2::zeros();
    let mut centroid_acc = Vec::with_capacity(n);
    for (i, l) in links.iter().enumerate() {
        let dc = in_link(theta[i], l.centroid);
        let span = in_link(theta[i], [l.length, 0.0]);
        centroid_acc.push(joint_acc + alpha[i] * perp(dc) - omega[i] * omega[i] * dc);
        joint_acc += alpha[i] * perp(span) - omega[i] * omega[i] * span;
    }
    let mut tau = DVector::zeros(n);
    let (mut f_next, mut n_next) = (Vector2::zeros(), 0.0);
    for (i, l) in links.iter().enumerate().rev() {
        let dc = in_link(theta[i], l.centroid);
        let db = in_link(theta[i], l.buoyancy);
        let span = in_link(theta[i], [l.length, 0.0]);
        let lift = rho * l.volume * g;
        let f = f_next + l.mass * centroid_acc[i] - l.mass * g + lift;
        let moment = n_next
            + l.inertia * alpha[i]
            + cross(dc, f)
            + cross(span - dc, f_next)
            + cross(db - dc, lift);
        tau[i] = moment + l.armature * qdd[i] + l.damping * qd[i] + l.friction * sign(qd[i]);
        f_next = f;
        n_next = moment;
    }
    tau
}
