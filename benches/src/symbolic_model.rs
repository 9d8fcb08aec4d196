//! The symbolic engine used as a numeric model: every quantity evaluated from its Poisson
//! series ([`symbolic::Series::eval`]) at each call, as the engine's own evaluator does
//! (the agreement tests of the `generated` crate and `fishdyn eval` use the same route).
//! Parameter-only constants (Λ, Ω, E) are evaluated once at construction; forward dynamics
//! solves with nalgebra's Cholesky.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector};
use symbolic::mechanics::chain::{Chain, LinkValues};
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::lagrange::Dynamics;
use symbolic::{Matrix, Series, Symbol};
use thiserror::Error;

/// Why the symbolic model could not be built or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SymbolicModelError {
    /// The chain could not be built (the message of the symbolic engine).
    #[error("chain: {0}")]
    Chain(String),
    /// The inputs' lengths disagree with the link count.
    #[error("expected {expected} values, got {got}")]
    Shape {
        /// The link count N.
        expected: usize,
        /// What was given.
        got: usize,
    },
    /// H (or H + Λ) is not numerically positive definite (non-finite input).
    #[error("the inertia matrix is not positive definite at this state")]
    NotPositiveDefinite,
}

/// A chain's symbolic dynamics bound to numbers: inertia tensor H (kg·m²), Coriolis vector
/// c (N·m) and matrix C (kg·m²/s), inverse dynamics τ (N·m), and the constant EBT matrices
/// Λ (kg·m²), Ω (kg·m²/s), E (N·m/rad).
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    dynamics: Dynamics,
    values: HashMap<Symbol, f64>,
    added_mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
}

impl SymbolicModel {
    /// Derives the dynamics of `links.len()` links and binds the link parameters (SI), the
    /// per-link added-mass moments `[∫m_a, ∫x m_a, ∫x² m_a, m_a(0), m_a(l)]` and the speed U
    /// (m/s).
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Chain`] for an unsupported link count,
    /// [`SymbolicModelError::Shape`] if `moments` has the wrong length.
    pub fn new(
        links: &[geometry::Link],
        moments: &[[f64; 5]],
        speed: f64,
    ) -> Result<Self, SymbolicModelError> {
        let n = links.len();
        if moments.len() != n {
            return Err(SymbolicModelError::Shape {
                expected: n,
                got: moments.len(),
            });
        }
        let chain = Chain::new(n).map_err(|e| SymbolicModelError::Chain(e.to_string()))?;
        let dynamics = Dynamics::derive(&chain);
        let hydro = Hydrodynamics::derive(&chain);
        let lv: Vec<LinkValues> = links
            .iter()
            .map(|l| LinkValues {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
            })
            .collect();
        let mut values = chain.bindings(&lv);
        values.extend(hydro.bindings(moments, speed));
        let constant = |m: &Matrix<Series>| {
            DMatrix::from_fn(n, n, |i, j| {
                m[(i, j)].eval(&[], &|s| values.get(&s).copied().unwrap_or(f64::NAN))
            })
        };
        let (added_mass, damping, stiffness) = (
            constant(&hydro.lambda),
            constant(&hydro.omega),
            constant(&hydro.stiffness),
        );
        Ok(SymbolicModel {
            dynamics,
            values,
            added_mass,
            damping,
            stiffness,
        })
    }

    /// The link count N.
    pub fn links(&self) -> usize {
        self.dynamics.chain.links()
    }

    fn check(&self, xs: &[&[f64]]) -> Result<(), SymbolicModelError> {
        let n = self.links();
        match xs.iter().find(|x| x.len() != n) {
            Some(x) => Err(SymbolicModelError::Shape {
                expected: n,
                got: x.len(),
            }),
            None => Ok(()),
        }
    }

    /// Evaluates `s` at angles `q`, rates `qd` and accelerations `qdd`.
    fn eval(&self, s: &Series, q: &[f64], qd: &[f64], qdd: &[f64]) -> f64 {
        let chain = &self.dynamics.chain;
        s.eval(q, &|x| {
            if let Some(j) = chain.rate.iter().position(|&r| r == x) {
                qd[j]
            } else if let Some(j) = chain.accel.iter().position(|&r| r == x) {
                qdd[j]
            } else {
                // Every other symbol of the derivation is a bound parameter (tested).
                self.values.get(&x).copied().unwrap_or(f64::NAN)
            }
        })
    }

    fn matrix(&self, m: &Matrix<Series>, q: &[f64], qd: &[f64]) -> DMatrix<f64> {
        let n = self.links();
        DMatrix::from_fn(n, n, |i, j| self.eval(&m[(i, j)], q, qd, &[]))
    }

    fn vector(&self, v: &[Series], q: &[f64], qd: &[f64], qdd: &[f64]) -> DVector<f64> {
        DVector::from_iterator(v.len(), v.iter().map(|s| self.eval(s, q, qd, qdd)))
    }

    /// Inertia tensor H(q), kg·m², for angles `q` (rad).
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] if `q` does not have N entries.
    pub fn inertia(&self, q: &[f64]) -> Result<DMatrix<f64>, SymbolicModelError> {
        self.check(&[q])?;
        Ok(self.matrix(&self.dynamics.inertia, q, &[]))
    }

    /// Coriolis/centrifugal torques c(q, q̇), N·m.
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] on wrong lengths.
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, SymbolicModelError> {
        self.check(&[q, qd])?;
        Ok(self.vector(&self.dynamics.coriolis, q, qd, &[]))
    }

    /// Coriolis matrix C(q, q̇), kg·m²/s.
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] on wrong lengths.
    pub fn coriolis_matrix(
        &self,
        q: &[f64],
        qd: &[f64],
    ) -> Result<DMatrix<f64>, SymbolicModelError> {
        self.check(&[q, qd])?;
        Ok(self.matrix(&self.dynamics.coriolis_matrix, q, qd))
    }

    /// Inverse dynamics τ = H q̈ + c, N·m, from the derived torque series.
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] on wrong lengths.
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<DVector<f64>, SymbolicModelError> {
        self.check(&[q, qd, qdd])?;
        Ok(self.vector(&self.dynamics.torque, q, qd, qdd))
    }

    /// Inverse dynamics with the EBT loads, τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m.
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] on wrong lengths.
    pub fn inverse_dynamics_hydro(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<DVector<f64>, SymbolicModelError> {
        let tau = self.inverse_dynamics(q, qd, qdd)?;
        let v = DVector::from_column_slice;
        Ok(tau + &self.added_mass * v(qdd) + &self.damping * v(qd) + &self.stiffness * v(q))
    }

    /// Forward dynamics in vacuo q̈ = H⁻¹(τ − c), rad/s².
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] or [`SymbolicModelError::NotPositiveDefinite`].
    pub fn forward_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<DVector<f64>, SymbolicModelError> {
        self.check(&[q, qd, tau])?;
        let h = self.inertia(q)?;
        let rhs = DVector::from_column_slice(tau) - self.coriolis(q, qd)?;
        let chol = h
            .cholesky()
            .ok_or(SymbolicModelError::NotPositiveDefinite)?;
        Ok(chol.solve(&rhs))
    }

    /// Forward dynamics with the EBT loads, q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), rad/s².
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] or [`SymbolicModelError::NotPositiveDefinite`].
    pub fn forward_dynamics_hydro(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
    ) -> Result<DVector<f64>, SymbolicModelError> {
        self.check(&[q, qd, tau])?;
        let h = self.inertia(q)? + &self.added_mass;
        let (qv, qdv) = (
            DVector::from_column_slice(q),
            DVector::from_column_slice(qd),
        );
        let rhs = DVector::from_column_slice(tau)
            - self.coriolis(q, qd)?
            - &self.damping * qdv
            - &self.stiffness * qv;
        let chol = h
            .cholesky()
            .ok_or(SymbolicModelError::NotPositiveDefinite)?;
        Ok(chol.solve(&rhs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;

    fn vcuuv() -> SymbolicModel {
        let v = fixtures::vcuuv();
        let moments: Vec<[f64; 5]> = v
            .link_moments()
            .iter()
            .map(|m| [m.m0, m.m1, m.m2, m.start, m.end])
            .collect();
        SymbolicModel::new(&v.links, &moments, v.gait.speed).unwrap()
    }

    /// Relative max-norm difference.
    fn rel(got: &[f64], want: &[f64]) -> f64 {
        let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        got.iter()
            .zip(want)
            .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()))
            / scale
    }

    #[test]
    fn agrees_with_the_independent_reference() {
        // verify's Newton–Euler/CRBA share no code with the series evaluator; both are
        // backward stable sums of O(10) terms, so 1e-12 relative (see baseline.rs) holds.
        let model = vcuuv();
        let v = fixtures::vcuuv();
        let chain = verify::Chain::new(
            v.links
                .iter()
                .map(|l| verify::LinkParams {
                    mass: l.mass,
                    inertia: l.inertia,
                    length: l.length,
                    centroid: l.centroid,
                })
                .collect(),
        )
        .unwrap();
        let depth = verify::Depth::new(v.depth.x.clone(), v.depth.s.clone()).unwrap();
        let ebt = verify::ebt_matrices(&chain, &depth, v.rho, v.gait.speed).unwrap();
        for s in fixtures::StateRing::<4>::new(8, 11).states() {
            let q = DVector::from_column_slice(&s.q);
            let qd = DVector::from_column_slice(&s.qd);
            let qdd = DVector::from_column_slice(&s.qdd);
            let h = model.inertia(&s.q).unwrap();
            assert!(
                rel(
                    h.as_slice(),
                    verify::mass_matrix(&chain, &q).unwrap().as_slice()
                ) < 1e-12
            );
            let tau = model.inverse_dynamics(&s.q, &s.qd, &s.qdd).unwrap();
            let tau_ref = verify::inverse_dynamics(&chain, &q, &qd, &qdd).unwrap();
            assert!(rel(tau.as_slice(), tau_ref.as_slice()) < 1e-12);
            let c = model.coriolis(&s.q, &s.qd).unwrap();
            let cm = model.coriolis_matrix(&s.q, &s.qd).unwrap();
            assert!(rel((cm * &qd).as_slice(), c.as_slice()) < 1e-12, "C q̇ = c");
            // FD inverts ID up to cond(H) ≈ 1e2 times the above.
            let fd = model.forward_dynamics(&s.q, &s.qd, tau.as_slice()).unwrap();
            assert!(rel(fd.as_slice(), &s.qdd) < 1e-10);
            // With hydrodynamics: feed (H + Λ)q̈ + c + Ωq̇ + Eq from the reference's EBT
            // matrices (probed from its own strip integrals; agreement with the symbolic
            // Λ, Ω, E to 1e-9 relative is what the depth quadrature gives).
            let tau_h =
                &tau_ref + &ebt.added_mass * &qdd + &ebt.damping * &qd + &ebt.stiffness * &q;
            let tau_sym = model.inverse_dynamics_hydro(&s.q, &s.qd, &s.qdd).unwrap();
            assert!(rel(tau_sym.as_slice(), tau_h.as_slice()) < 1e-7);
            let fdh = model
                .forward_dynamics_hydro(&s.q, &s.qd, tau_h.as_slice())
                .unwrap();
            assert!(rel(fdh.as_slice(), &s.qdd) < 1e-7, "{fdh} vs {:?}", s.qdd);
        }
    }

    #[test]
    fn wrong_lengths_are_errors() {
        let model = vcuuv();
        assert_eq!(
            model.inertia(&[0.0; 3]).unwrap_err(),
            SymbolicModelError::Shape {
                expected: 4,
                got: 3
            }
        );
        assert!(
            model
                .forward_dynamics(&[0.0; 4], &[0.0; 5], &[0.0; 4])
                .is_err()
        );
        let v = fixtures::vcuuv();
        assert!(SymbolicModel::new(&v.links, &[[0.0; 5]; 3], 1.0).is_err());
    }
}
