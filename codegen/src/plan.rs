//! The derivation a generated module is built from, and its parameter-only constants.
//!
//! Everything the hot functions need that depends on parameters alone — μ_ll' and the
//! diagonal of M^θ (docs/generator.md §2), Λ, Ω, E of the discrete EBT, M = Λ + H(0), A and B —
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
    pub fn new(n: usize) -> Result<Derivation, EmitError> {
        let absolute = AbsoluteForm::derive(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
        let chain = Chain::new(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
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
    /// Λ^θ = T⁻ᵀ Λ T⁻¹.
    pub lambda_theta: DMatrix<f64>,
    /// Ω^θ = T⁻ᵀ Ω.
    pub omega_theta: DMatrix<f64>,
    /// E^θ = T⁻ᵀ E.
    pub stiffness_theta: DMatrix<f64>,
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
        let lambda_theta = mat(&d.hydro_theta.lambda);
        let omega_theta = mat(&d.hydro_theta.omega);
        let stiffness_theta = mat(&d.hydro_theta.stiffness);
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
            lambda_theta,
            omega_theta,
            stiffness_theta,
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
                .chain(c.lambda_theta.iter())
                .chain(c.omega_theta.iter())
                .chain(c.stiffness_theta.iter())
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
