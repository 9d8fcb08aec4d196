//! The parameter-only tables of one chain, evaluated.

use crate::{Derivation, ModelError, Parameters};
use dynamics::ParamsError;
use nalgebra::DMatrix;
use symbolic::{Matrix, Series};

/// Every parameter-only table of a chain at one parameter set, SI: what the baked code
/// folds into literals and the loop model ([`crate::AnyChain`]) loops over.
#[derive(Debug, Clone, PartialEq)]
pub struct Constants {
    /// μ_ll' (symmetric, kg·m²; the diagonal is unused by the hot code).
    pub mu: DMatrix<f64>,
    /// M^θ_ll = μ_ll + Ic_l (+ m_l b_l² for a centroid b_l off the line), kg·m².
    pub diagonal: Vec<f64>,
    /// ν_ll' of the off-line centroids (antisymmetric, kg·m²): M^θ_ll' gains
    /// ν_ll' sin(θ_l − θ_l'), with ν_lk = l_l m_k b_k for l < k (docs/model.md §13.3); all
    /// zero when every centroid is on its link's line.
    pub nu: DMatrix<f64>,
    /// Λ, kg·m².
    pub lambda: DMatrix<f64>,
    /// Ω, kg·m²/s.
    pub omega: DMatrix<f64>,
    /// E, N·m/rad.
    pub stiffness: DMatrix<f64>,
    /// Λ^θ = T⁻ᵀ Λ T⁻¹.
    pub lambda_theta: DMatrix<f64>,
    /// Ω^θ = T⁻ᵀ Ω.
    pub omega_theta: DMatrix<f64>,
    /// E^θ = T⁻ᵀ E.
    pub stiffness_theta: DMatrix<f64>,
    /// M = Λ + H(0), kg·m².
    pub mass_linear: DMatrix<f64>,
    /// A (2N × 2N) of model F.
    pub a: DMatrix<f64>,
    /// B (2N × N) of model F.
    pub b: DMatrix<f64>,
}

/// H(0) = Tᵀ M^θ(0) T with M^θ(0) = μ + diag(Ic): H_ij = Σ_(l≥i) Σ_(l'≥j) M^θ_ll'(0).
#[must_use]
pub fn inertia_at_zero(mu: &DMatrix<f64>, diagonal: &[f64]) -> DMatrix<f64> {
    let n = diagonal.len();
    let m = DMatrix::from_fn(
        n,
        n,
        |l, lp| if l == lp { diagonal[l] } else { mu[(l, lp)] },
    );
    DMatrix::from_fn(n, n, |i, j| {
        (i..n)
            .flat_map(|l| (j..n).map(move |lp| (l, lp)))
            .map(|(l, lp)| m[(l, lp)])
            .sum()
    })
}

/// The symbolic diagonal of M^θ (centroids on the line) with m_l b_l² added for each
/// centroid b_l off its link's line, and the antisymmetric ν table (ν_lk = l_l m_k b_k for
/// l < k). With every b_l = 0 the diagonal is returned bit for bit and ν is zero.
#[must_use]
pub fn off_line(links: &[dynamics::Link], mut diagonal: Vec<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let n = links.len();
    let mut nu = DMatrix::zeros(n, n);
    for (k, link) in links.iter().enumerate() {
        let b = link.lateral_centroid;
        if b == 0.0 {
            continue;
        }
        diagonal[k] += link.mass * b * b;
        for l in 0..k {
            let v = links[l].length * link.mass * b;
            nu[(l, k)] = v;
            nu[(k, l)] = -v;
        }
    }
    (diagonal, nu)
}

impl Constants {
    /// Evaluates every table of `d` at `params`, checking that the results are finite and
    /// that M is positive definite.
    ///
    /// # Errors
    ///
    /// [`ModelError::Params`] for a link-count mismatch or a mass matrix that is not
    /// positive definite ([`ParamsError::MassNotPositiveDefinite`]),
    /// [`ModelError::NonFinite`] naming the table, [`ModelError::Unbound`] if the
    /// derivation uses a symbol the parameters do not bind (an internal invariant).
    pub fn evaluate(d: &Derivation, params: &Parameters) -> Result<Constants, ModelError> {
        let n = d.n;
        let b = d.bindings(params)?;
        let mat = |m: &Matrix<Series>, name: &'static str| -> Result<DMatrix<f64>, ModelError> {
            let mut out = DMatrix::zeros(n, n);
            for i in 0..n {
                for j in 0..n {
                    let v = b.value(&m[(i, j)])?;
                    if !v.is_finite() {
                        return Err(ModelError::NonFinite(name));
                    }
                    out[(i, j)] = v;
                }
            }
            Ok(out)
        };
        let mu = mat(&d.absolute.mu, "μ")?;
        let diagonal = d
            .absolute
            .diagonal
            .iter()
            .map(|s| b.value(s))
            .collect::<Result<Vec<_>, _>>()?;
        if diagonal.iter().any(|v| !v.is_finite()) {
            return Err(ModelError::NonFinite("diag M^θ"));
        }
        let (diagonal, nu) = off_line(params.links(), diagonal);
        let lambda = mat(&d.hydro.lambda, "Λ")?;
        let omega = mat(&d.hydro.omega, "Ω")?;
        let stiffness = mat(&d.hydro.stiffness, "E")?;
        let lambda_theta = mat(&d.hydro_theta.lambda, "Λ^θ")?;
        let omega_theta = mat(&d.hydro_theta.omega, "Ω^θ")?;
        let stiffness_theta = mat(&d.hydro_theta.stiffness, "E^θ")?;
        let mass_linear = &lambda + inertia_at_zero(&mu, &diagonal);
        let chol = mass_linear
            .clone()
            .cholesky()
            .ok_or(ParamsError::MassNotPositiveDefinite)?;
        let minv = chol.inverse();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut bm = DMatrix::zeros(2 * n, n);
        let me = chol.solve(&stiffness);
        let mo = chol.solve(&omega);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -me[(i, j)];
                a[(n + i, n + j)] = -mo[(i, j)];
                bm[(n + i, j)] = minv[(i, j)];
            }
        }
        if a.iter().chain(bm.iter()).any(|x| !x.is_finite()) {
            return Err(ModelError::NonFinite("A, B"));
        }
        Ok(Constants {
            mu,
            diagonal,
            nu,
            lambda,
            omega,
            stiffness,
            lambda_theta,
            omega_theta,
            stiffness_theta,
            mass_linear,
            a,
            b: bm,
        })
    }
}
