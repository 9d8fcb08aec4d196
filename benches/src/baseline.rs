//! The numeric baseline: a generic composite-rigid-body algorithm (CRBA) for H(q) and
//! recursive Newton–Euler (RNEA) for τ = H q̈ + c, written with planar spatial algebra
//! (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §2.16 planar vectors; ch. 5
//! RNEA; ch. 6 CRBA) on nalgebra's fixed-size types, with the link count a const generic
//! so that nothing touches the heap.
//!
//! It is the honest competitor of the generated code: what a reasonably optimized
//! general-purpose rigid-body library does for this chain. It knows nothing of the chain's
//! structure beyond the tree (each link's parent is the previous one) and the revolute
//! joint axis; the only specializations are the ones such libraries make too:
//!
//! - planar motion and force vectors are 3-vectors (ω, vₓ, v_y) and (n, fₓ, f_y), and a
//!   joint transform is stored as (cos, sin, translation), applied in closed form instead
//!   of as a 3 × 3 matrix;
//! - rigid-body inertias are kept in compact form (mass, first moment, rotational inertia
//!   about the frame origin), so the CRBA's congruence XᵀIX is a few multiplications;
//! - the joint motion subspace S = (1, 0, 0) is used by selecting components, not by
//!   multiplying by S;
//! - [`Baseline::mass_and_bias`] computes the joint transforms once for both H and c.
//!
//! Sines and cosines come from the standard library (`f64::sin_cos`), once per joint.
//! Forward dynamics factors H (or H + Λ) with nalgebra's fixed-size Cholesky.
//!
//! Frames: link i's frame has its origin at joint i and its x axis along the link; joint i
//! sits at (L_(i−1), 0) in link i−1's frame (at the origin for the first joint) and turns
//! link i by q_i relative to link i−1. Link i's centroid is at (Lc_i, 0) in its own frame.
//! Everything is SI: kg, m, kg·m², rad, rad/s, rad/s², N·m.

use nalgebra::{SMatrix, SVector, Vector3};
use thiserror::Error;

/// Why a baseline model could not be built or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BaselineError {
    /// The number of links given does not match the model's link count N.
    #[error("expected {expected} links, got {got}")]
    LinkCount {
        /// The model's link count N.
        expected: usize,
        /// How many links were given.
        got: usize,
    },
    /// A link parameter is not finite or out of its range (`link` is 0-based).
    #[error("link {}: {field} = {value} is not a valid value", link + 1)]
    Link {
        /// 0-based link index.
        link: usize,
        /// Name of the offending parameter.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A hydrodynamic matrix entry is not finite.
    #[error("hydrodynamic matrix entry is not finite")]
    Hydrodynamics,
    /// The system matrix H (or H + Λ) was not numerically positive definite, which happens
    /// only for non-finite inputs.
    #[error("the inertia matrix is not positive definite at this state")]
    NotPositiveDefinite,
}

/// A planar rigid-body inertia about a frame origin, in that frame: mass m (kg), first
/// moment h = m·c with c the centroid position (kg·m), and rotational inertia about the
/// origin I_o = Ic + m|c|² (kg·m²). As a 3 × 3 spatial matrix it is
/// `[[I_o, −h_y, h_x], [−h_y, m, 0], [h_x, 0, m]]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlanarInertia {
    mass: f64,
    first_moment: [f64; 2],
    rotational: f64,
}

impl PlanarInertia {
    /// The spatial force (momentum) I·v of motion v = (ω, vₓ, v_y).
    #[inline(always)]
    fn apply(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let [hx, hy] = self.first_moment;
        Vector3::new(
            self.rotational * v.x - hy * v.y + hx * v.z,
            -hy * v.x + self.mass * v.y,
            hx * v.x + self.mass * v.z,
        )
    }

    /// I·S for the revolute joint subspace S = (1, 0, 0): the first column.
    #[inline(always)]
    fn column_s(&self) -> Vector3<f64> {
        let [hx, hy] = self.first_moment;
        Vector3::new(self.rotational, -hy, hx)
    }

    #[inline(always)]
    fn add(&mut self, other: &PlanarInertia) {
        self.mass += other.mass;
        self.first_moment[0] += other.first_moment[0];
        self.first_moment[1] += other.first_moment[1];
        self.rotational += other.rotational;
    }
}

/// A planar coordinate transform from a parent frame to a child frame whose origin is at
/// `r` (m, parent coordinates) and whose axes are turned by an angle with cosine `c` and
/// sine `s` (Featherstone's `plnr(θ, r)`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct PlanarTransform {
    c: f64,
    s: f64,
    r: [f64; 2],
}

impl PlanarTransform {
    /// X·v: a motion vector at the parent origin in parent coordinates, re-expressed at the
    /// child origin in child coordinates.
    #[inline(always)]
    fn motion(&self, v: &Vector3<f64>) -> Vector3<f64> {
        let (c, s, [rx, ry]) = (self.c, self.s, self.r);
        Vector3::new(
            v.x,
            c * v.y + s * v.z + v.x * (s * rx - c * ry),
            -s * v.y + c * v.z + v.x * (c * rx + s * ry),
        )
    }

    /// Xᵀ·f: a force at the child origin in child coordinates, re-expressed at the parent
    /// origin in parent coordinates.
    #[inline(always)]
    fn force_to_parent(&self, f: &Vector3<f64>) -> Vector3<f64> {
        let (c, s, [rx, ry]) = (self.c, self.s, self.r);
        Vector3::new(
            f.x + f.y * (s * rx - c * ry) + f.z * (c * rx + s * ry),
            c * f.y - s * f.z,
            s * f.y + c * f.z,
        )
    }

    /// Xᵀ·I·X: a child-frame inertia re-expressed about the parent origin in parent
    /// coordinates.
    #[inline(always)]
    fn inertia_to_parent(&self, i: &PlanarInertia) -> PlanarInertia {
        let (c, s, [rx, ry]) = (self.c, self.s, self.r);
        let [hx, hy] = i.first_moment;
        let (rhx, rhy) = (c * hx - s * hy, s * hx + c * hy);
        PlanarInertia {
            mass: i.mass,
            first_moment: [rhx + i.mass * rx, rhy + i.mass * ry],
            rotational: i.rotational + i.mass * (rx * rx + ry * ry) + 2.0 * (rx * rhx + ry * rhy),
        }
    }
}

/// v ×* f: the spatial force cross product for motion v and force f.
#[inline(always)]
fn cross_force(v: &Vector3<f64>, f: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.z * f.y + v.y * f.z, -v.x * f.z, v.x * f.y)
}

/// A planar serial chain of N revolute links for the numeric CRBA/RNEA baseline,
/// optionally with the constant discrete-EBT hydrodynamic matrices Λ (kg·m²),
/// Ω (kg·m²/s) and E (kg·m²/s², i.e. N·m/rad) of docs/model.md §5, τ_hd = Λq̈ + Ωq̇ + Eq.
#[derive(Debug, Clone, PartialEq)]
pub struct Baseline<const N: usize> {
    inertia: [PlanarInertia; N],
    offset: [f64; N],
    added_mass: SMatrix<f64, N, N>,
    damping: SMatrix<f64, N, N>,
    stiffness: SMatrix<f64, N, N>,
}

impl<const N: usize> Baseline<N> {
    /// The chain in vacuo from exactly N links (SI), checked: mass, inertia and length
    /// finite and positive, centroid finite and within the link.
    ///
    /// # Errors
    ///
    /// [`BaselineError::LinkCount`] or [`BaselineError::Link`].
    pub fn new(links: &[geometry::Link]) -> Result<Self, BaselineError> {
        if links.len() != N || N == 0 {
            return Err(BaselineError::LinkCount {
                expected: N,
                got: links.len(),
            });
        }
        for (i, l) in links.iter().enumerate() {
            let checks = [
                ("mass", l.mass, l.mass > 0.0),
                ("inertia", l.inertia, l.inertia > 0.0),
                ("length", l.length, l.length > 0.0),
                (
                    "centroid",
                    l.centroid,
                    (0.0..=l.length).contains(&l.centroid),
                ),
            ];
            for (field, value, ok) in checks {
                if !value.is_finite() || !ok {
                    return Err(BaselineError::Link {
                        link: i,
                        field,
                        value,
                    });
                }
            }
        }
        let inertia = core::array::from_fn(|i| {
            let l = &links[i];
            PlanarInertia {
                mass: l.mass,
                first_moment: [l.mass * l.centroid, 0.0],
                rotational: l.inertia + l.mass * l.centroid * l.centroid,
            }
        });
        let offset = core::array::from_fn(|i| if i == 0 { 0.0 } else { links[i - 1].length });
        Ok(Baseline {
            inertia,
            offset,
            added_mass: SMatrix::zeros(),
            damping: SMatrix::zeros(),
            stiffness: SMatrix::zeros(),
        })
    }

    /// The same chain with the hydrodynamic matrices Λ, Ω, E (row-major N × N, SI).
    ///
    /// # Errors
    ///
    /// [`BaselineError::Hydrodynamics`] if an entry is not finite.
    pub fn with_hydrodynamics(
        mut self,
        added_mass: &[[f64; N]; N],
        damping: &[[f64; N]; N],
        stiffness: &[[f64; N]; N],
    ) -> Result<Self, BaselineError> {
        let all = [added_mass, damping, stiffness];
        if !all
            .iter()
            .flat_map(|m| m.iter().flatten())
            .all(|x| x.is_finite())
        {
            return Err(BaselineError::Hydrodynamics);
        }
        let mat = |m: &[[f64; N]; N]| SMatrix::<f64, N, N>::from_fn(|i, j| m[i][j]);
        self.added_mass = mat(added_mass);
        self.damping = mat(damping);
        self.stiffness = mat(stiffness);
        Ok(self)
    }

    /// Joint transforms X_i (parent link to link i) at joint angles `q` (rad).
    #[inline(always)]
    fn transforms(&self, q: &SVector<f64, N>) -> [PlanarTransform; N] {
        core::array::from_fn(|i| {
            let (s, c) = q[i].sin_cos();
            PlanarTransform {
                c,
                s,
                r: [self.offset[i], 0.0],
            }
        })
    }

    /// CRBA on given transforms.
    #[inline(always)]
    fn crba(&self, x: &[PlanarTransform; N]) -> SMatrix<f64, N, N> {
        let mut composite = self.inertia;
        for i in (1..N).rev() {
            let child = x[i].inertia_to_parent(&composite[i]);
            composite[i - 1].add(&child);
        }
        let mut h = SMatrix::<f64, N, N>::zeros();
        for i in 0..N {
            let mut f = composite[i].column_s();
            h[(i, i)] = f.x;
            for j in (0..i).rev() {
                f = x[j + 1].force_to_parent(&f);
                h[(i, j)] = f.x;
                h[(j, i)] = f.x;
            }
        }
        h
    }

    /// RNEA on given transforms: τ = H q̈ + c.
    #[inline(always)]
    fn rnea(
        &self,
        x: &[PlanarTransform; N],
        qd: &SVector<f64, N>,
        qdd: Option<&SVector<f64, N>>,
    ) -> SVector<f64, N> {
        let mut f = [Vector3::zeros(); N];
        let mut v = Vector3::zeros();
        let mut a = Vector3::zeros();
        for i in 0..N {
            let mut vi = x[i].motion(&v);
            vi.x += qd[i];
            let mut ai = x[i].motion(&a);
            // v_i ×m S q̇_i with S = (1, 0, 0).
            ai.y += vi.z * qd[i];
            ai.z -= vi.y * qd[i];
            if let Some(qdd) = qdd {
                ai.x += qdd[i];
            }
            f[i] = self.inertia[i].apply(&ai) + cross_force(&vi, &self.inertia[i].apply(&vi));
            v = vi;
            a = ai;
        }
        let mut tau = SVector::<f64, N>::zeros();
        for i in (0..N).rev() {
            tau[i] = f[i].x;
            if i > 0 {
                let up = x[i].force_to_parent(&f[i]);
                f[i - 1] += up;
            }
        }
        tau
    }

    /// Inertia tensor H(q), kg·m², by the CRBA.
    pub fn mass_matrix(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.crba(&self.transforms(q))
    }

    /// Coriolis/centrifugal torques c(q, q̇), N·m, by the RNEA with q̈ = 0.
    pub fn bias(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N> {
        self.rnea(&self.transforms(q), qd, None)
    }

    /// H(q) (kg·m²) and c(q, q̇) (N·m) together, the joint transforms computed once.
    pub fn mass_and_bias(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
        let x = self.transforms(q);
        (self.crba(&x), self.rnea(&x, qd, None))
    }

    /// Inverse dynamics τ = H q̈ + c, N·m, by the RNEA.
    pub fn inverse_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.rnea(&self.transforms(q), qd, Some(qdd))
    }

    /// Inverse dynamics with the hydrodynamic loads, τ = (H + Λ) q̈ + c + Ω q̇ + E q, N·m.
    pub fn inverse_dynamics_hydro(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.inverse_dynamics(q, qd, qdd)
            + self.added_mass * qdd
            + self.damping * qd
            + self.stiffness * q
    }

    /// Forward dynamics in vacuo q̈ = H⁻¹(τ − c), rad/s²: CRBA, RNEA bias, Cholesky.
    ///
    /// # Errors
    ///
    /// [`BaselineError::NotPositiveDefinite`] if the factorization fails (non-finite input).
    pub fn forward_dynamics(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, BaselineError> {
        let (h, c) = self.mass_and_bias(q, qd);
        let chol = h.cholesky().ok_or(BaselineError::NotPositiveDefinite)?;
        Ok(chol.solve(&(tau - c)))
    }

    /// Forward dynamics with the hydrodynamic loads,
    /// q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), rad/s².
    ///
    /// # Errors
    ///
    /// [`BaselineError::NotPositiveDefinite`] if the factorization fails (non-finite input).
    pub fn forward_dynamics_hydro(
        &self,
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
    ) -> Result<SVector<f64, N>, BaselineError> {
        let (h, c) = self.mass_and_bias(q, qd);
        let chol = (h + self.added_mass)
            .cholesky()
            .ok_or(BaselineError::NotPositiveDefinite)?;
        Ok(chol.solve(&(tau - c - self.damping * qd - self.stiffness * q)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;
    use nalgebra::{DMatrix, DVector};

    /// The independent reference of the `verify` crate (kinematics-based CRBA and
    /// Newton–Euler in world coordinates, no spatial algebra) for the same links.
    fn reference(links: &[geometry::Link]) -> verify::Chain {
        verify::Chain::new(
            links
                .iter()
                .map(|l| verify::LinkParams {
                    mass: l.mass,
                    inertia: l.inertia,
                    length: l.length,
                    centroid: l.centroid,
                })
                .collect(),
        )
        .expect("valid links")
    }

    /// Largest entry-wise difference relative to the largest entry of `want`.
    fn relative(got: &[f64], want: &[f64]) -> f64 {
        let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        got.iter()
            .zip(want)
            .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()))
            / scale
    }

    // Both sides are backward-stable O(N) or O(N²) recurrences over a handful of terms of
    // similar size; they round differently, so agreement to 1e-12 relative (about 5000 ulp)
    // is what two correct implementations give, while any modelling error (a wrong lever,
    // sign or frame) shows up at order 1e-2 or larger.
    const REL: f64 = 1e-12;

    fn check<const N: usize>(links: &[geometry::Link]) {
        let model = Baseline::<N>::new(links).unwrap();
        let chain = reference(links);
        for s in fixtures::StateRing::<N>::new(16, 7).states() {
            let q = SVector::<f64, N>::from(s.q);
            let qd = SVector::<f64, N>::from(s.qd);
            let qdd = SVector::<f64, N>::from(s.qdd);
            let (dq, dqd, dqdd) = (
                DVector::from_column_slice(&s.q),
                DVector::from_column_slice(&s.qd),
                DVector::from_column_slice(&s.qdd),
            );
            let h_ref: DMatrix<f64> = verify::mass_matrix(&chain, &dq).unwrap();
            let h = model.mass_matrix(&q);
            assert!(relative(h.as_slice(), h_ref.as_slice()) < REL, "H");
            let c_ref = verify::bias_torque(&chain, &dq, &dqd).unwrap();
            assert!(
                relative(model.bias(&q, &qd).as_slice(), c_ref.as_slice()) < REL,
                "c"
            );
            let (h2, c2) = model.mass_and_bias(&q, &qd);
            assert_eq!(h2, h);
            assert_eq!(c2, model.bias(&q, &qd));
            let tau_ref = verify::inverse_dynamics(&chain, &dq, &dqd, &dqdd).unwrap();
            let tau = model.inverse_dynamics(&q, &qd, &qdd);
            assert!(relative(tau.as_slice(), tau_ref.as_slice()) < REL, "ID");
            let fd_ref = verify::forward_dynamics(&chain, &dq, &dqd, &tau_ref).unwrap();
            let fd = model.forward_dynamics(&q, &qd, &tau).unwrap();
            // FD loses a factor cond(H) (≈ 1e2 for these chains) against ID.
            assert!(relative(fd.as_slice(), fd_ref.as_slice()) < 1e2 * REL, "FD");
            assert!(relative(fd.as_slice(), qdd.as_slice()) < 1e2 * REL, "FD∘ID");
        }
    }

    #[test]
    fn vcuuv_matches_the_independent_reference() {
        check::<4>(&fixtures::vcuuv().links);
    }

    #[test]
    fn long_chains_match_the_independent_reference() {
        check::<2>(&fixtures::tapered_chain(2));
        check::<8>(&fixtures::tapered_chain(8));
        check::<16>(&fixtures::tapered_chain(16));
    }

    #[test]
    fn hydrodynamic_forward_dynamics_inverts_hydrodynamic_inverse_dynamics() {
        let v = fixtures::vcuuv();
        let (lambda, omega, stiffness) = generated::vcuuv::hydro();
        let model = Baseline::<4>::new(&v.links)
            .unwrap()
            .with_hydrodynamics(&lambda, &omega, &stiffness)
            .unwrap();
        for s in fixtures::StateRing::<4>::new(8, 3).states() {
            let (q, qd, qdd) = (s.q.into(), s.qd.into(), s.qdd.into());
            let tau = model.inverse_dynamics_hydro(&q, &qd, &qdd);
            let back = model.forward_dynamics_hydro(&q, &qd, &tau).unwrap();
            // cond(H + Λ) ≈ 1e2 as above.
            assert!(relative(back.as_slice(), qdd.as_slice()) < 1e2 * REL);
        }
    }

    #[test]
    fn bad_links_and_counts_are_rejected() {
        let mut links = fixtures::vcuuv().links;
        assert_eq!(
            Baseline::<3>::new(&links),
            Err(BaselineError::LinkCount {
                expected: 3,
                got: 4
            })
        );
        links[2].centroid = links[2].length * 1.5;
        assert!(matches!(
            Baseline::<4>::new(&links),
            Err(BaselineError::Link {
                link: 2,
                field: "centroid",
                ..
            })
        ));
        links[2].centroid = 0.0;
        links[1].mass = f64::NAN;
        assert!(matches!(
            Baseline::<4>::new(&links),
            Err(BaselineError::Link {
                link: 1,
                field: "mass",
                ..
            })
        ));
        let ok = Baseline::<4>::new(&fixtures::vcuuv().links).unwrap();
        let mut bad = [[0.0; 4]; 4];
        bad[1][2] = f64::INFINITY;
        assert_eq!(
            ok.with_hydrodynamics(&bad, &[[0.0; 4]; 4], &[[0.0; 4]; 4]),
            Err(BaselineError::Hydrodynamics)
        );
    }

    #[test]
    fn non_finite_state_is_an_error_not_nan() {
        let model = Baseline::<4>::new(&fixtures::vcuuv().links).unwrap();
        let q = SVector::<f64, 4>::new(0.1, f64::NAN, 0.0, 0.0);
        let z = SVector::<f64, 4>::zeros();
        assert_eq!(
            model.forward_dynamics(&q, &z, &z),
            Err(BaselineError::NotPositiveDefinite)
        );
    }
}
