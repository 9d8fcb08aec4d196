//! The symbolic tables every model of an N-link chain is built from.
//!
//! Everything the hot functions need that depends on parameters alone — μ_ll' and the
//! diagonal of M^θ (docs/generator.md §2), Λ, Ω, E of the discrete EBT, also carried to
//! the absolute angles — is derived here once, as series in the parameters. The code
//! generator folds them into literals (baked) or emits them into `Params::new` (run
//! time); [`crate::Constants`] evaluates them for the loop model.

use crate::{Bindings, ModelError, Parameters};
use symbolic::mechanics::absolute::AbsoluteForm;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::{Matrix, Series};

/// The symbolic side of a module: everything as series in the parameters.
pub struct Derivation {
    /// Link count N.
    pub n: usize,
    /// μ and the M^θ diagonal in absolute angles.
    pub absolute: AbsoluteForm,
    /// Λ, Ω, E (relative coordinates).
    pub hydro: Hydrodynamics,
    /// The relative-coordinate chain (its symbols name the link parameters).
    pub chain: Chain,
    /// Λ, Ω, E carried to the absolute angles for forward dynamics, which solves
    /// M^θ θ̈ = T⁻ᵀ(τ − …) − c^θ instead of H q̈ = τ − c (H = Tᵀ M^θ T, θ = T q):
    /// Λ^θ = T⁻ᵀ Λ T⁻¹, Ω^θ = T⁻ᵀ Ω, E^θ = T⁻ᵀ E (T⁻¹ differences consecutive entries).
    pub hydro_theta: HydroTheta,
}

/// The EBT matrices in the absolute-angle form of forward dynamics (see
/// [`Derivation::hydro_theta`]).
pub struct HydroTheta {
    /// Λ^θ = T⁻ᵀ Λ T⁻¹ (symmetric).
    pub lambda: Matrix<Series>,
    /// Ω^θ = T⁻ᵀ Ω (acts on q̇).
    pub omega: Matrix<Series>,
    /// E^θ = T⁻ᵀ E (acts on q).
    pub stiffness: Matrix<Series>,
}

/// T⁻ᵀ X: row l minus row l + 1 (the last row unchanged).
fn difference_rows(x: &Matrix<Series>) -> Matrix<Series> {
    let n = x.rows();
    Matrix::from_fn(n, x.cols(), |l, k| {
        if l + 1 < n {
            &x[(l, k)] - &x[(l + 1, k)]
        } else {
            x[(l, k)].clone()
        }
    })
}

/// X T⁻¹: column k minus column k + 1 (the last column unchanged).
fn difference_columns(x: &Matrix<Series>) -> Matrix<Series> {
    let n = x.cols();
    Matrix::from_fn(x.rows(), n, |l, k| {
        if k + 1 < n {
            &x[(l, k)] - &x[(l, k + 1)]
        } else {
            x[(l, k)].clone()
        }
    })
}

impl HydroTheta {
    fn derive(h: &Hydrodynamics) -> HydroTheta {
        HydroTheta {
            lambda: difference_columns(&difference_rows(&h.lambda)),
            omega: difference_rows(&h.omega),
            stiffness: difference_rows(&h.stiffness),
        }
    }
}

impl Derivation {
    /// Derives everything for N links.
    ///
    /// # Errors
    ///
    /// [`ModelError::Derivation`] for a link count the symbolic chain does not support
    /// (0, or beyond [`Chain::MAX_LINKS`]).
    pub fn new(n: usize) -> Result<Derivation, ModelError> {
        let failed = |e: &dyn std::fmt::Display| ModelError::Derivation {
            links: n,
            reason: e.to_string(),
        };
        let absolute = AbsoluteForm::derive(n).map_err(|e| failed(&e))?;
        let chain = Chain::new(n).map_err(|e| failed(&e))?;
        let hydro = Hydrodynamics::derive(&chain);
        let hydro_theta = HydroTheta::derive(&hydro);
        Ok(Derivation {
            n,
            absolute,
            hydro,
            chain,
            hydro_theta,
        })
    }

    /// Values of every parameter symbol of the derivation (both chains and the
    /// hydrodynamics) for `params`, whose link count must be N.
    ///
    /// # Errors
    ///
    /// [`ModelError::Params`] with [`dynamics::ParamsError::Shape`] if the link counts differ.
    pub fn bindings(&self, params: &Parameters) -> Result<Bindings, ModelError> {
        if params.links().len() != self.n {
            return Err(dynamics::ParamsError::Shape {
                links: self.n,
                moments: params.links().len(),
            }
            .into());
        }
        Ok(Bindings::new()
            .with_chain(&self.chain, params.links())
            .with_chain(&self.absolute.chain, params.links())
            .with_hydro(&self.hydro, params.moments(), params.speed()))
    }
}
