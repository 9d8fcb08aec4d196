//! The regressor with the link lengths bound to numbers, ready to evaluate at states
//! (docs/model.md §12.1–§12.3): Y (N × P, standard parameters) and the base regressor
//! Y_B (N × B), with Y π = Y_B β and β = K π.
//!
//! The symbolic derivation ([`symbolic::mechanics::regressor`],
//! [`symbolic::mechanics::base_parameters`]) is done once; its series are compiled into
//! flat term lists over the state z = (q̇, q̈, q, U) and a table of the distinct
//! trigonometric factors, so one evaluation costs one sin or cos per distinct harmonic
//! and one product per term.

use symbolic::mechanics::base_parameters::{BaseError, BaseParameters};
use symbolic::mechanics::chain::{Chain, ChainError};
use symbolic::mechanics::regressor::{Regressor, RegressorError};
use symbolic::print::{Syntax, render};
use symbolic::{Series, Symbol, Trig};
use thiserror::Error;

/// Why the numeric regressor could not be built.
#[derive(Debug, Error, PartialEq)]
pub enum ModelError {
    /// The link count is not supported by the symbolic chain.
    #[error("{0}")]
    Chain(#[from] ChainError),
    /// The symbolic regressor could not be derived (an internal invariant).
    #[error("{0}")]
    Regressor(#[from] RegressorError),
    /// The base parameters could not be found (an internal invariant).
    #[error("{0}")]
    Base(#[from] BaseError),
    /// A link length is not finite and positive (m).
    #[error("link {link}: length {value} m must be finite and > 0")]
    Length {
        /// 1-based link.
        link: usize,
        /// The value given.
        value: f64,
    },
}

/// One term of a compiled entry: coefficient × Π z_i^e × trig.
#[derive(Clone, Debug)]
struct Term {
    coeff: f64,
    factors: Vec<(usize, i32)>,
    /// Index into the trigonometric table; `None` for the constant 1.
    trig: Option<usize>,
}

/// One standard or base parameter as the identification reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    /// Symbol, e.g. `J1R` or `mLc2`.
    pub name: String,
    /// β = K π as text in the standard parameters and the symbolic lengths.
    pub formula: String,
    /// The same in LaTeX.
    pub latex: String,
}

/// The regressor of an N-link chain with known lengths.
#[derive(Clone, Debug)]
pub struct NumericRegressor {
    n: usize,
    lengths: Vec<f64>,
    /// Standard parameter names, π order.
    standard: Vec<String>,
    /// Base parameters, β order.
    base: Vec<Named>,
    /// Indices of the standard parameters whose columns make the base regressor.
    kept: Vec<usize>,
    /// K (B × P) at the lengths, row-major.
    k: Vec<f64>,
    /// The N × P entries of Y, row-major.
    entries: Vec<Vec<Term>>,
    trig: Vec<Trig>,
    /// The symbolic analysis, for printing and exact questions.
    symbolic: BaseParameters,
}

impl NumericRegressor {
    /// Derives the regressor of `lengths.len()` links and binds the lengths (m).
    ///
    /// # Errors
    ///
    /// [`ModelError::Length`] for a non-finite or non-positive length,
    /// [`ModelError::Chain`] for an unsupported link count, and the derivation's
    /// invariant errors.
    ///
    /// ```
    /// let y = ident::NumericRegressor::new(&[0.3, 0.2]).unwrap();
    /// assert_eq!((y.standard_count(), y.base_count()), (16, 8));
    /// ```
    pub fn new(lengths: &[f64]) -> Result<NumericRegressor, ModelError> {
        for (k, &l) in lengths.iter().enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(ModelError::Length {
                    link: k + 1,
                    value: l,
                });
            }
        }
        let chain = Chain::new(lengths.len())?;
        let y = Regressor::derive(&chain)?;
        let base = BaseParameters::of(&y)?;
        Ok(Self::compile(&y, base, lengths))
    }

    fn compile(y: &Regressor, base: BaseParameters, lengths: &[f64]) -> NumericRegressor {
        let n = y.links();
        let state = y.state();
        let length_of = |s: Symbol| {
            y.chain
                .length
                .iter()
                .position(|&l| l == s)
                .map(|k| lengths[k])
        };
        let mut trig: Vec<Trig> = Vec::new();
        let entries = y
            .matrix
            .iter()
            .map(|e| {
                let bound: Series<f64> = e.bind(&length_of);
                bound
                    .terms()
                    .iter()
                    .map(|t| Term {
                        coeff: t.coeff,
                        factors: t
                            .mono
                            .factors()
                            .iter()
                            .map(|&(s, e)| {
                                let i = state
                                    .iter()
                                    .position(|&x| x == s)
                                    .expect("Y depends on the state, the lengths and U only");
                                (i, e as i32)
                            })
                            .collect(),
                        trig: (t.trig != Trig::One).then(|| {
                            trig.iter().position(|&x| x == t.trig).unwrap_or_else(|| {
                                trig.push(t.trig);
                                trig.len() - 1
                            })
                        }),
                    })
                    .collect()
            })
            .collect();
        let named = (0..base.count())
            .map(|b| {
                let f = base.formula(b);
                Named {
                    name: base.name(b),
                    formula: render(&f, Syntax::Text),
                    latex: render(&f, Syntax::Latex),
                }
            })
            .collect();
        NumericRegressor {
            n,
            lengths: lengths.to_vec(),
            standard: y.parameters.iter().map(|p| p.name()).collect(),
            base: named,
            kept: base.kept.clone(),
            k: base.numeric(lengths),
            entries,
            trig,
            symbolic: base,
        }
    }

    /// Link count N.
    pub fn links(&self) -> usize {
        self.n
    }

    /// The link lengths (m).
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// P = 8N, the number of standard parameters.
    pub fn standard_count(&self) -> usize {
        self.standard.len()
    }

    /// B, the number of base parameters.
    pub fn base_count(&self) -> usize {
        self.base.len()
    }

    /// The standard parameters' names in π order (`m1`, `mLc1`, `J1`, …, `Ma0_1`, …).
    pub fn standard_names(&self) -> &[String] {
        &self.standard
    }

    /// The base parameters with their formulas, in β order.
    pub fn base_parameters(&self) -> &[Named] {
        &self.base
    }

    /// The exact symbolic analysis the base parameters come from.
    pub fn symbolic(&self) -> &BaseParameters {
        &self.symbolic
    }

    /// Indices (π order) of the standard parameters leading each base parameter.
    pub fn kept(&self) -> &[usize] {
        &self.kept
    }

    /// K at the lengths, B × P row-major: β = K π.
    pub fn k(&self) -> &[f64] {
        &self.k
    }

    /// β = K π for standard parameters `pi` (π order, SI).
    ///
    /// # Panics
    ///
    /// If `pi` does not have P entries (a programming error).
    #[track_caller]
    pub fn base_values(&self, pi: &[f64]) -> Vec<f64> {
        let p = self.standard_count();
        assert_eq!(
            pi.len(),
            p,
            "{} standard parameters, expected {p}",
            pi.len()
        );
        (0..self.base_count())
            .map(|b| (0..p).map(|j| self.k[b * p + j] * pi[j]).sum())
            .collect()
    }

    #[track_caller]
    fn state(&self, q: &[f64], qd: &[f64], qdd: &[f64], u: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        assert!(
            q.len() == n && qd.len() == n && qdd.len() == n,
            "q, qd, qdd must have {n} entries each"
        );
        let mut z = Vec::with_capacity(3 * n + 1);
        z.extend_from_slice(qd);
        z.extend_from_slice(qdd);
        z.extend_from_slice(q);
        z.push(u);
        let t = self.trig.iter().map(|t| t.eval(q)).collect();
        (z, t)
    }

    fn entry(&self, e: &[Term], z: &[f64], t: &[f64]) -> f64 {
        e.iter()
            .map(|term| {
                let mut v = term.coeff;
                for &(i, p) in &term.factors {
                    v *= z[i].powi(p);
                }
                if let Some(k) = term.trig {
                    v *= t[k];
                }
                v
            })
            .sum()
    }

    /// Y at angles `q` (rad), rates `qd` (rad/s), accelerations `qdd` (rad/s²) and speed
    /// `u` (m/s) into `out`, N × P row-major (N·m per unit of each standard parameter).
    ///
    /// # Panics
    ///
    /// On slices of the wrong length (a programming error).
    #[track_caller]
    pub fn standard(&self, q: &[f64], qd: &[f64], qdd: &[f64], u: f64, out: &mut [f64]) {
        assert_eq!(out.len(), self.n * self.standard_count(), "Y is N × P");
        let (z, t) = self.state(q, qd, qdd, u);
        for (o, e) in out.iter_mut().zip(&self.entries) {
            *o = self.entry(e, &z, &t);
        }
    }

    /// The base regressor Y_B (the kept columns of Y), N × B row-major.
    ///
    /// # Panics
    ///
    /// On slices of the wrong length (a programming error).
    #[track_caller]
    pub fn base(&self, q: &[f64], qd: &[f64], qdd: &[f64], u: f64, out: &mut [f64]) {
        let (b, p) = (self.base_count(), self.standard_count());
        assert_eq!(out.len(), self.n * b, "Y_B is N × B");
        let (z, t) = self.state(q, qd, qdd, u);
        for i in 0..self.n {
            for (c, &kp) in self.kept.iter().enumerate() {
                out[i * b + c] = self.entry(&self.entries[i * p + kp], &z, &t);
            }
        }
    }

    /// τ = Y_B β at one state (N·m).
    ///
    /// # Panics
    ///
    /// On slices of the wrong length (a programming error).
    #[track_caller]
    pub fn torque(&self, beta: &[f64], q: &[f64], qd: &[f64], qdd: &[f64], u: f64) -> Vec<f64> {
        let b = self.base_count();
        assert_eq!(beta.len(), b, "β has B entries");
        let mut yb = vec![0.0; self.n * b];
        self.base(q, qd, qdd, u, &mut yb);
        (0..self.n)
            .map(|i| (0..b).map(|c| yb[i * b + c] * beta[c]).sum())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_must_be_positive() {
        assert_eq!(
            NumericRegressor::new(&[0.3, -1.0]).unwrap_err(),
            ModelError::Length {
                link: 2,
                value: -1.0
            }
        );
        assert!(NumericRegressor::new(&[0.3, f64::NAN]).is_err());
    }

    /// One link by hand: τ = (J1 + Ma2_1) q̈ + U L² mae q̇ + U² (L mae − Ma0) q.
    #[test]
    fn one_link_by_hand() {
        let l = 0.4;
        let y = NumericRegressor::new(&[l]).unwrap();
        let names = y.standard_names().to_vec();
        let mut out = vec![0.0; 8];
        let (q, qd, qdd, u) = (0.3, -0.7, 1.9, 1.3);
        y.standard(&[q], &[qd], &[qdd], u, &mut out);
        let at = |n: &str| out[names.iter().position(|x| x == n).unwrap()];
        assert_eq!(at("J1"), qdd);
        assert_eq!(at("Ma2_1"), qdd);
        assert_eq!(at("m1"), 0.0);
        assert_eq!(at("mLc1"), 0.0);
        assert!((at("Ma0_1") + u * u * q).abs() < 1e-15);
        assert!((at("mae_1") - (u * l * l * qd + u * u * l * q)).abs() < 1e-15);
    }
}
