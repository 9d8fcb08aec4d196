//! The inertia tensor in absolute link angles, where it is smallest (docs/generator.md §2):
//!
//! M^θ_ll' = μ_ll' cos(θ_l − θ_l') + δ_ll' Ic_l,  μ_ll' = Σ_(k ≥ max(l,l')) m_k r_kl r_kl',
//!
//! with lever r_kl = L_l for l < k and r_kk = Lc_k. Its Christoffel Coriolis matrix is
//! C^θ_ll' = μ_ll' sin(θ_l − θ_l') ω_l' (zero on the diagonal), c^θ = C^θ ω, and in
//! relative coordinates (θ = T q, T lower-triangular ones) H = Tᵀ M^θ T, C = Tᵀ C^θ T,
//! c = Tᵀ c^θ. This module extracts μ from the symbolic derivation in absolute angles
//! and checks that the derivation really has this form, so a code generator can rely
//! on it; the tests prove the transformed results equal the relative-coordinate
//! derivation exactly.

use super::chain::{Chain, ChainError, Coordinates};
use super::lagrange::inertia_tensor;
use crate::atom::{Harmonic, Trig};
use crate::matrix::Matrix;
use crate::series::{Series, Term};
use thiserror::Error;

/// Why the absolute-angle form could not be extracted.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum FormError {
    /// The chain could not be built.
    #[error(transparent)]
    Chain(#[from] ChainError),
    /// An entry of M^θ is not of the form μ cos(θ_l − θ_l') (an internal invariant).
    #[error("M^θ[{0},{1}] is not a single relative-angle cosine: {2}")]
    Shape(usize, usize, String),
}

/// μ and the diagonal of M^θ for an N-link chain, as series in the link parameters.
#[derive(Clone, Debug)]
pub struct AbsoluteForm {
    /// The chain (absolute coordinates) whose symbols the series use.
    pub chain: Chain,
    /// μ_ll', symmetric; kg·m². The diagonal holds μ_ll.
    pub mu: Matrix<Series>,
    /// M^θ_ll = μ_ll + Ic_l, kg·m².
    pub diagonal: Vec<Series>,
}

impl AbsoluteForm {
    /// Derives M^θ symbolically in absolute angles and extracts μ.
    pub fn derive(n: usize) -> Result<AbsoluteForm, FormError> {
        let chain = Chain::with_coordinates(n, Coordinates::Absolute)?;
        let m = inertia_tensor(&chain);
        let mut mu = Matrix::from_fn(n, n, |_, _| Series::zero());
        let mut diagonal = Vec::with_capacity(n);
        for l in 0..n {
            let d = &m[(l, l)];
            if d.terms().iter().any(|t| t.trig != Trig::One) {
                return Err(FormError::Shape(l + 1, l + 1, d.to_string()));
            }
            mu[(l, l)] = d - &Series::symbol(chain.inertia[l]);
            diagonal.push(d.clone());
            for lp in 0..l {
                let e = &m[(l, lp)];
                let mut k = vec![0; n];
                k[l] = 1;
                k[lp] = -1;
                let (h, _) = Harmonic::canonical(&k);
                if e.terms().iter().any(|t| t.trig != Trig::Cos(h)) {
                    return Err(FormError::Shape(l + 1, lp + 1, e.to_string()));
                }
                let coeff = Series::from_terms(
                    e.terms()
                        .iter()
                        .map(|t| Term {
                            trig: Trig::One,
                            ..*t
                        })
                        .collect(),
                );
                mu[(l, lp)] = coeff.clone();
                mu[(lp, l)] = coeff;
            }
        }
        Ok(AbsoluteForm {
            chain,
            mu,
            diagonal,
        })
    }
}

/// Harmonic change from absolute to relative angles: k_q[j] = Σ_(l≥j) k_θ[l].
pub fn absolute_to_relative(k: &[i32]) -> Vec<i32> {
    let mut out = vec![0; k.len()];
    let mut acc = 0;
    for j in (0..k.len()).rev() {
        acc += k[j];
        out[j] = acc;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atom::Symbol;
    use crate::mechanics::lagrange::Dynamics;

    /// Tᵀ X T for a matrix in absolute angles, with harmonics and rates mapped to
    /// relative coordinates: (Tᵀ X T)_ij = Σ_(l≥i) Σ_(l'≥j) X_ll'.
    fn congruence(x: &Matrix<Series>, to_rel: &dyn Fn(&Series) -> Series) -> Matrix<Series> {
        let n = x.rows();
        Matrix::from_fn(n, n, |i, j| {
            let parts: Vec<Series> = (i..n)
                .flat_map(|l| (j..n).map(move |lp| (l, lp)))
                .map(|(l, lp)| to_rel(&x[(l, lp)]))
                .collect();
            Series::sum(&parts)
        })
    }

    #[test]
    fn absolute_form_reproduces_the_relative_derivation_exactly() {
        for n in 1..=5 {
            let abs = AbsoluteForm::derive(n).unwrap();
            let rel = Dynamics::derive(&Chain::new(n).unwrap());
            // ω_l = q̇_1 + … + q̇_l.
            let omega: Vec<Series> = (0..n)
                .map(|l| {
                    Series::sum(
                        &rel.chain.rate[..=l]
                            .iter()
                            .map(|&s| Series::symbol(s))
                            .collect::<Vec<_>>(),
                    )
                })
                .collect();
            let to_rel = |s: &Series| {
                let mut r = s.map_harmonics(&absolute_to_relative);
                for (&rate, w) in abs.chain.rate.iter().zip(&omega) {
                    r = r.substitute(rate, w);
                }
                r
            };
            // M^θ rebuilt from μ.
            let cos_rel = |l: usize, lp: usize| {
                let mut k = vec![0; n];
                k[l] += 1;
                k[lp] -= 1;
                Series::cos(&k)
            };
            let sin_rel = |l: usize, lp: usize| {
                let mut k = vec![0; n];
                k[l] += 1;
                k[lp] -= 1;
                Series::sin(&k)
            };
            let m = Matrix::from_fn(n, n, |l, lp| {
                if l == lp {
                    abs.diagonal[l].clone()
                } else {
                    &abs.mu[(l, lp)] * &cos_rel(l, lp)
                }
            });
            assert_eq!(congruence(&m, &to_rel), rel.inertia, "H, n = {n}");
            // C^θ_ll' = μ_ll' sin(θ_l − θ_l') ω_l'.
            let cth = Matrix::from_fn(n, n, |l, lp| {
                if l == lp {
                    Series::zero()
                } else {
                    &(&abs.mu[(l, lp)] * &sin_rel(l, lp)) * &Series::symbol(abs.chain.rate[lp])
                }
            });
            assert_eq!(congruence(&cth, &to_rel), rel.coriolis_matrix, "C, n = {n}");
            // c = Tᵀ c^θ, c^θ_l = Σ_l' C^θ_ll' ω_l'.
            for i in 0..n {
                let parts: Vec<Series> = (i..n)
                    .flat_map(|l| (0..n).map(move |lp| (l, lp)))
                    .map(|(l, lp)| to_rel(&(&cth[(l, lp)] * &Series::symbol(abs.chain.rate[lp]))))
                    .collect();
                assert_eq!(Series::sum(&parts), rel.coriolis[i], "c[{i}], n = {n}");
            }
        }
    }

    #[test]
    fn mu_matches_the_lever_formula() {
        // μ_ll' = Σ_(k ≥ max(l,l')) m_k r_kl r_kl' for N = 3, e.g. μ_12 = m2 L1 Lc2 + m3 L1 L2.
        let abs = AbsoluteForm::derive(3).unwrap();
        let s = |x: &str| Series::symbol(Symbol::new(x));
        let mu12 = &(&s("m2") * &s("L1")) * &s("Lc2") + &(&s("m3") * &s("L1")) * &s("L2");
        assert_eq!(abs.mu[(0, 1)], mu12);
        let mu11 = &(&s("m1") * &s("Lc1").pow(2)) + &(&(&s("m2") + &s("m3")) * &s("L1").pow(2));
        assert_eq!(abs.mu[(0, 0)], mu11);
    }
}
