//! The water's forces on the free body (docs/model.md §11.3–§11.4).
//!
//! **Reactive (Lighthill's large-amplitude elongated-body theory).** Every cross-section of
//! the body, nose to tail tip, carries the fluid momentum `m_a w n` per unit length, with
//! `m_a = (π/4) ρ s²` the sway added mass of a section of depth s, `n` the section's normal
//! and `w = v·n` its lateral velocity through the water. The fluid's kinetic energy
//! `T_f = ½ ∫ m_a w² dx` joins the bodies' in Lagrange's equations, which for the base rows
//! are the fluid-momentum balance `−d/dt ∫ m_a w n dx` of Lighthill (1971). Its generalized
//! inertial force is, per unit length (`u = v·τ` the tangential velocity, `τ` the forward
//! tangent, `b = Jᵀ n`, `t = Jᵀ τ`, `a` the section's angle Jacobian):
//! `m_a [(n·r̈ − φ̇ u) b − w φ̇ t + w u a]` with `r̈ = J Q̈ + J̇ Q̇`. At the trailing edge the
//! body sheds its fluid momentum into the wake; the force on the body there is
//! `F_TE = −[m_a w u n − ½ m_a w² τ]` at the tip (Lighthill 1971, eq. 9), applied at the tip
//! point. In the small-amplitude limit at a fixed speed U its mean is Lighthill's (1970)
//! thrust `[½ m_a (ẏ² − U² y'²)]` at the tail.
//!
//! **The joints.** Where the tail kinks at joint j the lateral velocity w jumps
//! (`θ = ∂y/∂x` is piecewise constant, `∂θ/∂x = Σ q_j δ(x − x_j)`), and Lighthill's convective
//! derivative `U ∂(m_a w)/∂x` of the fluid momentum carries the smooth body's curvature term
//! `U² m_a ∂²y/∂x²` concentrated there. The section terms above contain it: at small
//! amplitude, towed at U, their `U ∫ m_a w a dx` is the whole convective derivative integrated
//! by parts along the body, jumps included (docs/model.md §11.3). Its large-amplitude form is
//! a point force at each joint, the change of lateral momentum of the fluid carried across
//! the kink at the tangential velocity u, `F_j = −ū m_a(x_j) (w⁺ n⁺ − w⁻ n⁻)` (± the link
//! aft and forward of the joint, ū their mean tangential speed). fishdyn's block D carries the
//! same terms (docs/model.md §5.4, §14.7). [`JointTerms::Dropped`] removes them, which is the
//! thesis's own block D (eqs 2.24–2.25 differentiate w within each link only).
//!
//! **Resistive.** An axial friction drag `−½ ρ C_D S u₀|u₀| τ₀` at joint 1 on the forebody's
//! axial speed `u₀`, and a cross-flow drag `−½ ρ C_Dc s |w| w n` per unit length on every
//! section (the coefficients of `[drag]` or [`geometry::estimate::default_drag`]).

use geometry::added_mass::{added_mass, weighted_added_mass};
use geometry::{Drag, Vehicle};

use crate::FreeSwimError;
use crate::body::{Frame, FreeBody};

/// Widest quadrature panel along the body, m: the cross-flow drag `|w| w` is not a
/// polynomial; everything else is integrated exactly by the 4-point rule on each piece
/// between depth knots and joints (degree ≤ 4 in the distance along a rigid link).
const MAX_PANEL: f64 = 0.02;
/// Gauss–Legendre points per panel.
const POINTS: usize = 4;

/// One quadrature node: a cross-section of the body.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section {
    body: usize,
    d: f64,
    /// Quadrature weight times the added mass per unit length, kg.
    added_mass: f64,
    /// Quadrature weight times the depth, m².
    area: f64,
}

/// The sections of one rigid body, summed: along a rigid body the section terms are
/// polynomials in the distance d (module documentation of [`Water::add`]), so their integrals
/// need only these moments; the cross-flow drag, which is not, loops over the sections.
#[derive(Debug, Clone, PartialEq)]
struct BodyWater {
    /// Σ m_a, Σ m_a d, Σ m_a d² over the body's sections (quadrature weights included).
    moments: [f64; 3],
    /// The body's sections, `sections[range]`.
    range: std::ops::Range<usize>,
}

/// How the water's momentum flux across the joints' kinks enters the free model
/// (docs/model.md §11.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JointTerms {
    /// Lighthill's whole convective derivative, the kinks included: the body's curvature
    /// term, concentrated at the joints, the limit of a smooth body as the link count grows.
    #[default]
    Kept,
    /// The kinks' flux `F_j` removed (the thesis's own block D, which differentiates the
    /// lateral velocity within each link only): towed at U and at small amplitude the joint
    /// torques are fishdyn's block D less the joint terms K. For comparison with the thesis's
    /// treatment.
    Dropped,
}

/// The water around the free body: its added mass along the body, the trailing edge and the
/// resistive drag.
#[derive(Debug, Clone, PartialEq)]
pub struct Water {
    /// The sections, in body order (forebody first).
    sections: Vec<Section>,
    /// Per body (forebody, links 1..N): the added-mass moments Σ w m_a dⁿ, n = 0, 1, 2, of its
    /// sections (kg, kg·m, kg·m²), and the range of its sections in `sections`.
    bodies: Vec<BodyWater>,
    /// Added mass per unit length at joints 1..N, kg/m (joint 1's 0 when the profile starts
    /// there: no fluid crosses it from the forebody).
    joint_added_mass: Vec<f64>,
    joint_terms: JointTerms,
    tip_added_mass: f64,
    tip_length: f64,
    rho: f64,
    drag: Drag,
}

impl Water {
    /// The water of a vehicle: its depth profile from the nose (the first knot; a profile
    /// starting at joint 1 gives the forebody no added mass) to the tail tip, its density and
    /// its `[drag]` table, or the documented default when the file has none.
    ///
    /// # Errors
    ///
    /// [`FreeSwimError::NoDrag`] when the file has no `[drag]` and no default can be formed.
    pub fn new(vehicle: &Vehicle) -> Result<Self, FreeSwimError> {
        let drag = match vehicle.drag {
            Some(d) => d,
            None => {
                geometry::estimate::default_drag(vehicle).ok_or_else(|| FreeSwimError::NoDrag {
                    vehicle: vehicle.name.clone(),
                })?
            }
        };
        let rho = vehicle.rho;
        let added_mass_density = vehicle.added_mass_density();
        let depth = &vehicle.depth;
        let mut stations = vec![0.0];
        for l in &vehicle.links {
            stations.push(stations.last().copied().unwrap_or(0.0) + l.length);
        }
        let tip = *stations.last().unwrap_or(&0.0);
        let nose = depth.x.first().copied().unwrap_or(0.0).min(0.0);
        let mut cuts: Vec<f64> = depth
            .x
            .iter()
            .copied()
            .chain(stations.iter().copied())
            .filter(|&x| (nose..=tip).contains(&x))
            .collect();
        cuts.push(nose);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let rule = swim::quadrature::gauss_legendre(POINTS);
        let mut sections = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let panels = ((b - a) / MAX_PANEL).ceil().max(1.0) as usize;
            let h = (b - a) / panels as f64;
            for p in 0..panels {
                let mid = a + (p as f64 + 0.5) * h;
                for &(t, wt) in &rule {
                    let x = mid + 0.5 * h * t;
                    let weight = 0.5 * h * wt;
                    let s = depth.depth_at(x);
                    let (body, d) = if x < 0.0 {
                        (0, x)
                    } else {
                        let k = stations[1..]
                            .iter()
                            .position(|&end| x < end)
                            .unwrap_or(vehicle.links.len() - 1);
                        (k + 1, x - stations[k])
                    };
                    sections.push(Section {
                        body,
                        d,
                        added_mass: weighted_added_mass(weight, added_mass_density, s),
                        area: weight * s,
                    });
                }
            }
        }
        // The cuts include every joint, so the sections come in body order.
        let mut bodies = Vec::with_capacity(vehicle.links.len() + 1);
        for body in 0..=vehicle.links.len() {
            let start = sections.partition_point(|s| s.body < body);
            let end = sections.partition_point(|s| s.body <= body);
            let mut moments = [0.0; 3];
            for s in &sections[start..end] {
                moments[0] += s.added_mass;
                moments[1] += s.added_mass * s.d;
                moments[2] += s.added_mass * s.d * s.d;
            }
            bodies.push(BodyWater {
                moments,
                range: start..end,
            });
        }
        debug_assert!(sections.windows(2).all(|w| w[0].body <= w[1].body));
        let s_tip = depth.depth_at(tip);
        let joint_added_mass = stations[..vehicle.links.len()]
            .iter()
            .map(|&x| {
                if x <= 0.0 && nose >= 0.0 {
                    0.0
                } else {
                    added_mass(added_mass_density, depth.depth_at(x))
                }
            })
            .collect();
        Ok(Self {
            sections,
            bodies,
            joint_added_mass,
            joint_terms: JointTerms::Kept,
            tip_added_mass: added_mass(added_mass_density, s_tip),
            tip_length: vehicle.links.last().map_or(0.0, |l| l.length),
            rho,
            drag,
        })
    }

    /// The same water with the joints' kink flux treated as `terms` says.
    #[must_use]
    pub fn with_joint_terms(mut self, terms: JointTerms) -> Self {
        self.joint_terms = terms;
        self
    }

    /// How the joints' kink flux enters.
    #[must_use]
    pub fn joint_terms(&self) -> JointTerms {
        self.joint_terms
    }

    /// The fluid's momentum flux across joint j's kink (1-based, 1 ..= N) at one state,
    /// `F_j = −ū m_a(x_j) (w⁺ n⁺ − w⁻ n⁻)`, N, in the world frame: the force on the body at the
    /// joint that the sections' terms contain ([`JointTerms`]).
    #[track_caller]
    #[must_use]
    pub fn kink_force(&self, frame: &Frame, joint: usize) -> [f64; 2] {
        let ma = self.joint_added_mass[joint - 1];
        let v = frame.point(joint, 0.0).velocity;
        let side = |phi: f64| {
            let (tau, nor) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
            let w = v[0] * nor[0] + v[1] * nor[1];
            let u = v[0] * tau[0] + v[1] * tau[1];
            (u, [w * nor[0], w * nor[1]])
        };
        let (u_fore, wn_fore) = side(frame.phi[joint - 1]);
        let (u_aft, wn_aft) = side(frame.phi[joint]);
        let u = 0.5 * (u_fore + u_aft);
        [
            -u * ma * (wn_aft[0] - wn_fore[0]),
            -u * ma * (wn_aft[1] - wn_fore[1]),
        ]
    }

    /// The drag coefficients in use.
    #[must_use]
    pub fn drag(&self) -> &Drag {
        &self.drag
    }

    /// Total added mass of the body's sections, ∫ m_a dx, kg.
    #[must_use]
    pub fn added_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.moments[0]).sum()
    }

    /// Adds the fluid's generalized mass to `m` ((3+N)², row-major) and its velocity-product
    /// inertial forces to `c` (3+N), N and N·m; `external` (3+N) gains the trailing-edge
    /// force and the drag.
    ///
    /// Along a rigid body at the distance d aft of its origin, with φ, φ̇ the body's angle and
    /// rate, n and τ its normal and forward tangent, g_j the origin's Jacobian columns and a_j
    /// the angle Jacobian, a section's b_j = β_j − d a_j (β_j = g_j·n), t_j = g_j·τ, its
    /// lateral velocity w = w₀ − d φ̇, its tangential velocity u and n·J̇Q̇ do not depend
    /// on d. So the section terms summed over the body are, with the moments M_k = Σ m_a dᵏ,
    /// Σ m_a b_i b_j = M0 β_iβ_j − M1 (β_i a_j + a_i β_j) + M2 a_i a_j and
    /// Σ m_a [(n·J̇Q̇ − φ̇u) b_i − w φ̇ t_i + w u a_i] =
    /// (n·J̇Q̇ − φ̇u)(M0 β_i − M1 a_i) + (u a_i − φ̇ t_i)(M0 w₀ − M1 φ̇): the same sums as
    /// section by section, in O(N²) per body instead of per section.
    #[track_caller]
    pub fn add(
        &self,
        body: &FreeBody,
        frame: &Frame,
        m: &mut [f64],
        c: &mut [f64],
        external: &mut [f64],
    ) {
        let n = body.dof();
        let mut beta = vec![0.0; n];
        let mut t = vec![0.0; n];
        let mut a = vec![0.0; n];
        let crossflow = 0.5 * self.rho * self.drag.crossflow_coefficient;
        for (k, water) in self.bodies.iter().enumerate() {
            if water.range.is_empty() {
                continue;
            }
            let origin = frame.point(k, 0.0);
            let phi = frame.phi[k];
            let phid = frame.phid[k];
            let (sin, cos) = phi.sin_cos();
            let (tau, nor) = ([cos, sin], [-sin, cos]);
            let w0 = origin.velocity[0] * nor[0] + origin.velocity[1] * nor[1];
            let u = origin.velocity[0] * tau[0] + origin.velocity[1] * tau[1];
            let nb = origin.bias[0] * nor[0] + origin.bias[1] * nor[1];
            for j in 0..n {
                let col = origin.column(frame, j);
                beta[j] = col[0] * nor[0] + col[1] * nor[1];
                t[j] = col[0] * tau[0] + col[1] * tau[1];
                a[j] = frame.angle_jacobian(k, j);
            }
            let [m0, m1, m2] = water.moments;
            let sum_w = m0 * w0 - m1 * phid;
            // The cross-flow drag −½ρC_Dc s|w|w on each section, summed as Σ D and Σ D d.
            let (mut drag, mut drag_d) = (0.0, 0.0);
            for s in &self.sections[water.range.clone()] {
                let w = w0 - s.d * phid;
                let f = -crossflow * s.area * w.abs() * w;
                drag += f;
                drag_d += f * s.d;
            }
            for i in 0..n {
                let sum_b = m0 * beta[i] - m1 * a[i];
                c[i] += (nb - phid * u) * sum_b + (u * a[i] - phid * t[i]) * sum_w;
                external[i] += beta[i] * drag - a[i] * drag_d;
                for j in 0..n {
                    m[i * n + j] += m0 * beta[i] * beta[j] - m1 * (beta[i] * a[j] + a[i] * beta[j])
                        + m2 * a[i] * a[j];
                }
            }
        }
        // Trailing edge: the fluid momentum shed into the wake.
        let last = body.joints();
        let p = frame.point(last, self.tip_length);
        let phi = frame.phi[last];
        let (tau, nor) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
        let w = p.velocity[0] * nor[0] + p.velocity[1] * nor[1];
        let u = p.velocity[0] * tau[0] + p.velocity[1] * tau[1];
        let ma = self.tip_added_mass;
        let force = [
            -(ma * w * u * nor[0] - 0.5 * ma * w * w * tau[0]),
            -(ma * w * u * nor[1] - 0.5 * ma * w * w * tau[1]),
        ];
        for (j, e) in external.iter_mut().enumerate() {
            let col = p.column(frame, j);
            *e += col[0] * force[0] + col[1] * force[1];
        }
        // Block D's treatment: the kinks' momentum flux, which the sections carry, removed.
        if self.joint_terms == JointTerms::Dropped {
            for joint in 1..=last {
                let f = self.kink_force(frame, joint);
                let p = frame.point(joint, 0.0);
                for (j, e) in external.iter_mut().enumerate() {
                    let col = p.column(frame, j);
                    *e -= col[0] * f[0] + col[1] * f[1];
                }
            }
        }
        // Axial friction drag on the forebody's axial speed, at joint 1.
        let psi = frame.phi[0];
        let tau = [psi.cos(), psi.sin()];
        let v = frame.origin_velocity[0];
        let u0 = v[0] * tau[0] + v[1] * tau[1];
        let axial =
            -0.5 * self.rho * self.drag.axial_coefficient * self.drag.wetted_area * u0 * u0.abs();
        external[0] += axial * tau[0];
        external[1] += axial * tau[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The section terms and drag evaluated section by section at each node's own point, as
    /// the module documentation writes them, without the per-body moments.
    fn by_sections(
        water: &Water,
        body: &FreeBody,
        frame: &Frame,
    ) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = body.dof();
        let (mut m, mut c, mut external) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n]);
        let crossflow = 0.5 * water.rho * water.drag.crossflow_coefficient;
        for s in &water.sections {
            let p = frame.point(s.body, s.d);
            let (phi, phid) = (frame.phi[s.body], frame.phid[s.body]);
            let (tau, nor) = ([phi.cos(), phi.sin()], [-phi.sin(), phi.cos()]);
            let w = p.velocity[0] * nor[0] + p.velocity[1] * nor[1];
            let u = p.velocity[0] * tau[0] + p.velocity[1] * tau[1];
            let nb = p.bias[0] * nor[0] + p.bias[1] * nor[1];
            let drag = -crossflow * s.area * w.abs() * w;
            let col: Vec<[f64; 2]> = (0..n).map(|j| p.column(frame, j)).collect();
            let b: Vec<f64> = col.iter().map(|g| g[0] * nor[0] + g[1] * nor[1]).collect();
            let t: Vec<f64> = col.iter().map(|g| g[0] * tau[0] + g[1] * tau[1]).collect();
            for i in 0..n {
                let a = frame.angle_jacobian(s.body, i);
                c[i] += s.added_mass * ((nb - phid * u) * b[i] - w * phid * t[i] + w * u * a);
                external[i] += drag * b[i];
                for j in 0..n {
                    m[i * n + j] += s.added_mass * b[i] * b[j];
                }
            }
        }
        (m, c, external)
    }

    /// The per-body moment sums of [`Water::add`] equal the section-by-section sums at
    /// swimming states of the VCUUV, to round-off. Fails if any term's dependence on the
    /// distance along a body were mis-stated (a sign of d, a missing M2, u or n·J̇Q̇ taken as
    /// varying) or a body's sections were attributed to another.
    #[test]
    fn body_moments_equal_the_section_sums() {
        let vehicle = Vehicle::vcuuv();
        let body = FreeBody::new(&vehicle).unwrap();
        let water = Water::new(&vehicle).unwrap();
        assert!(water.sections.len() > 10 * water.bodies.len());
        let states = [
            (
                [0.3, -0.2, 0.4, 0.12, -0.3, 0.45, -0.7],
                [1.4, 0.3, -0.5, 0.8, -1.2, 2.0, -3.1],
            ),
            (
                [-1.0, 2.0, -2.5, -0.5, 0.25, -0.1, 1.1],
                [-0.2, 1.1, 0.9, -1.5, 0.4, 1.7, 2.2],
            ),
        ];
        for (q, qd) in states {
            let frame = body.frame(&q, &qd);
            let n = body.dof();
            let (mut m, mut c, mut external) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n]);
            water.add(&body, &frame, &mut m, &mut c, &mut external);
            let (m_ref, c_ref, mut e_ref) = by_sections(&water, &body, &frame);
            // The reference lacks the trailing edge and the axial drag, which `add` also
            // applies: add them by the same code path with zero sections' contribution.
            let empty = Water {
                sections: Vec::new(),
                bodies: water
                    .bodies
                    .iter()
                    .map(|_| BodyWater {
                        moments: [0.0; 3],
                        range: 0..0,
                    })
                    .collect(),
                ..water.clone()
            };
            let (mut m0, mut c0) = (vec![0.0; n * n], vec![0.0; n]);
            empty.add(&body, &frame, &mut m0, &mut c0, &mut e_ref);
            assert!(m0.iter().chain(&c0).all(|v| *v == 0.0));
            let close = |x: &[f64], y: &[f64], what: &str| {
                let scale = y.iter().fold(1e-300_f64, |a, v| a.max(v.abs()));
                for (i, (a, b)) in x.iter().zip(y).enumerate() {
                    assert!((a - b).abs() <= 1e-12 * scale, "{what}[{i}]: {a} vs {b}");
                }
            };
            close(&m, &m_ref, "M");
            close(&c, &c_ref, "c");
            close(&external, &e_ref, "external");
        }
    }
}
