//! The symbolic engine used as a numeric model: [`models::SymbolicChain`], the workspace's
//! one reference evaluator (every quantity evaluated from its Poisson series at each call,
//! as `fishdyn eval --evaluator symbolic` and the agreement tests of the `generated` crate
//! use it), behind the matrix-returning calls the benchmarks and the baseline's tests make.

use dynamics::{Dynamics, Moments};
use models::{ModelError, Parameters, SymbolicChain};
use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// Why the symbolic model could not be built or solved.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SymbolicModelError {
    /// The parameters or the derivation were rejected.
    #[error(transparent)]
    Model(#[from] ModelError),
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
/// c (N·m) and matrix C (kg·m²/s), inverse dynamics τ (N·m), forward dynamics (rad/s²).
#[derive(Debug, Clone)]
pub struct SymbolicModel {
    chain: SymbolicChain,
}

impl SymbolicModel {
    /// Derives the dynamics of `links.len()` links and binds the link parameters (SI), the
    /// per-link added-mass moments and the speed U (m/s).
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Model`] for an unsupported link count or invalid parameters.
    pub fn new(
        links: &[dynamics::Link],
        moments: &[Moments],
        speed: f64,
    ) -> Result<Self, SymbolicModelError> {
        let params = Parameters::try_new(links.to_vec(), moments.to_vec(), speed)
            .map_err(ModelError::from)?;
        Ok(SymbolicModel {
            chain: SymbolicChain::new(&params)?,
        })
    }

    /// The link count N.
    pub fn links(&self) -> usize {
        self.chain.links()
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

    fn vector(&self, f: impl FnOnce(&mut [f64])) -> DVector<f64> {
        let mut v = DVector::zeros(self.links());
        f(v.as_mut_slice());
        v
    }

    fn matrix(&self, f: impl FnOnce(&mut [f64])) -> DMatrix<f64> {
        let n = self.links();
        let mut buf = vec![0.0; n * n];
        f(&mut buf);
        DMatrix::from_row_slice(n, n, &buf)
    }

    /// Inertia tensor H(q), kg·m², for angles `q` (rad).
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] if `q` does not have N entries.
    pub fn inertia(&self, q: &[f64]) -> Result<DMatrix<f64>, SymbolicModelError> {
        self.check(&[q])?;
        Ok(self.matrix(|h| self.chain.inertia(q, h)))
    }

    /// Coriolis/centrifugal torques c(q, q̇), N·m.
    ///
    /// # Errors
    ///
    /// [`SymbolicModelError::Shape`] on wrong lengths.
    pub fn coriolis(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, SymbolicModelError> {
        self.check(&[q, qd])?;
        Ok(self.vector(|c| self.chain.coriolis(q, qd, c)))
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
        Ok(self.matrix(|c| self.chain.coriolis_matrix(q, qd, c)))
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
        Ok(self.vector(|t| self.chain.inverse_dynamics(q, qd, qdd, t)))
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
        self.check(&[q, qd, qdd])?;
        Ok(self.vector(|t| self.chain.inverse_dynamics_hydro(q, qd, qdd, t)))
    }

    fn solved(&self, v: DVector<f64>) -> Result<DVector<f64>, SymbolicModelError> {
        if v.iter().all(|x| x.is_finite()) {
            Ok(v)
        } else {
            Err(SymbolicModelError::NotPositiveDefinite)
        }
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
        self.solved(self.vector(|a| self.chain.forward_dynamics(q, qd, tau, a)))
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
        self.solved(self.vector(|a| self.chain.forward_dynamics_hydro(q, qd, tau, a)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures;

    fn vcuuv() -> SymbolicModel {
        let v = fixtures::vcuuv();
        SymbolicModel::new(&v.links, &v.link_moments(), v.gait.speed).unwrap()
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
        let ebt =
            verify::ebt_matrices(&chain, &depth, v.added_mass_density(), v.gait.speed).unwrap();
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
        assert!(SymbolicModel::new(&v.links, &[Moments::default(); 3], 1.0).is_err());
    }
}
