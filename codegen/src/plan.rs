//! The derivation a generated module is built from, and its parameter-only constants.
//!
//! Everything the hot functions need that depends on parameters alone — μ_ll' and the
//! diagonal of M^θ (ENGINE.md §2), Λ, Ω, E of the discrete EBT, M = Λ + H(0), A and B —
//! is named here once. In baked mode the constants are numbers folded at generation
//! time; in run-time mode they become fields of `Params`, computed by its constructor.

use crate::EmitError;
use nalgebra::DMatrix;
use symbolic::mechanics::absolute::AbsoluteForm;
use symbolic::mechanics::chain::{Chain, LinkValues};
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::{Matrix, Series, Symbol};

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
}

impl Derivation {
    /// Derives everything for N links.
    pub fn new(n: usize) -> Result<Derivation, EmitError> {
        let absolute = AbsoluteForm::derive(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
        let chain = Chain::new(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
        let hydro = Hydrodynamics::derive(&chain);
        Ok(Derivation {
            n,
            absolute,
            hydro,
            chain,
        })
    }
}

/// Numeric parameter values for baked mode, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct BakedValues {
    /// Per-link mass, inertia, length, centroid.
    pub links: Vec<LinkValues>,
    /// Per-link added-mass moments `[∫m_a, ∫x m_a, ∫x² m_a, m_a(0), m_a(l)]`.
    pub moments: Vec<[f64; 5]>,
    /// Swimming speed U, m/s.
    pub speed: f64,
}

impl BakedValues {
    /// The values of a validated vehicle (links, exact added-mass moments, gait speed).
    pub fn from_vehicle(v: &geometry::Vehicle) -> BakedValues {
        BakedValues {
            links: v
                .links
                .iter()
                .map(|l| LinkValues {
                    mass: l.mass,
                    inertia: l.inertia,
                    length: l.length,
                    centroid: l.centroid,
                })
                .collect(),
            moments: v
                .link_moments()
                .iter()
                .map(|m| [m.m0, m.m1, m.m2, m.start, m.end])
                .collect(),
            speed: v.gait.speed,
        }
    }
}

/// The numbers of every constant, for baked mode.
pub struct Constants {
    /// μ_ll' (symmetric; the diagonal is unused by the hot code).
    pub mu: DMatrix<f64>,
    /// M^θ_ll = μ_ll + Ic_l.
    pub diagonal: Vec<f64>,
    /// Λ.
    pub lambda: DMatrix<f64>,
    /// Ω.
    pub omega: DMatrix<f64>,
    /// E.
    pub stiffness: DMatrix<f64>,
    /// M = Λ + H(0).
    pub mass_linear: DMatrix<f64>,
    /// A (2N × 2N).
    pub a: DMatrix<f64>,
    /// B (2N × N).
    pub b: DMatrix<f64>,
}

fn eval(s: &Series, values: &dyn Fn(Symbol) -> f64) -> f64 {
    s.eval(&[], values)
}

/// H(0) = Tᵀ M^θ(0) T with M^θ(0) = μ + diag(Ic): H_ij = Σ_(l≥i) Σ_(l'≥j) M^θ_ll'(0).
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

impl Constants {
    /// Evaluates every constant at `values`, checking the results are finite and M is
    /// positive definite.
    pub fn evaluate(d: &Derivation, values: &BakedValues) -> Result<Constants, EmitError> {
        let n = d.n;
        let mut b = d.chain.bindings(&values.links);
        b.extend(d.absolute.chain.bindings(&values.links));
        b.extend(d.hydro.bindings(&values.moments, values.speed));
        let v = |s: Symbol| b.get(&s).copied().unwrap_or(f64::NAN);
        let mat = |m: &Matrix<Series>| DMatrix::from_fn(n, n, |i, j| eval(&m[(i, j)], &v));
        let mu = mat(&d.absolute.mu);
        let diagonal: Vec<f64> = d.absolute.diagonal.iter().map(|s| eval(s, &v)).collect();
        let lambda = mat(&d.hydro.lambda);
        let omega = mat(&d.hydro.omega);
        let stiffness = mat(&d.hydro.stiffness);
        let mass_linear = &lambda + inertia_at_zero(&mu, &diagonal);
        let chol = mass_linear
            .clone()
            .cholesky()
            .ok_or_else(|| EmitError::Parameters("M = Λ + H(0) is not positive definite".into()))?;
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
        let c = Constants {
            mu,
            diagonal,
            lambda,
            omega,
            stiffness,
            mass_linear,
            a,
            b: bm,
        };
        let all_finite =
            c.mu.iter()
                .chain(&c.diagonal)
                .chain(c.lambda.iter())
                .chain(c.omega.iter())
                .chain(c.stiffness.iter())
                .chain(c.a.iter())
                .chain(c.b.iter())
                .all(|x| x.is_finite());
        if !all_finite {
            return Err(EmitError::Parameters(
                "a derived constant is not finite".into(),
            ));
        }
        Ok(c)
    }
}
