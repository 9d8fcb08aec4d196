//! The parameter-only tables of one chain, evaluated.

use crate::{Derivation, Loads, ModelError, Parameters};
use dynamics::{ParamsError, loads};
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
    /// Gravity, buoyancy and joint friction ([`Constants::with_loads`]); all zero for a
    /// chain without (the VCUUV swims horizontally).
    pub loads: LoadConstants,
}

/// The parameter-only constants of a chain's gravity, buoyancy and joint friction
/// (docs/model.md §13), one entry per link and its proximal joint, SI.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadConstants {
    /// (α_l, β_l) of the gravity torque in absolute angles,
    /// ∂V/∂θ_l = α_l sin θ_l + β_l cos θ_l, N·m ([`loads::gravity_coefficients`]).
    pub gravity: Vec<[f64; 2]>,
    /// g(0), N·m: the constant of the first-order model, M q̈ + Ω q̇ + E q + g(0) = τ.
    pub gravity_at_zero: Vec<f64>,
    /// Viscous joint damping d_i, N·m·s/rad.
    pub damping: Vec<f64>,
    /// Coulomb joint friction f_i, N·m.
    pub friction: Vec<f64>,
    /// Reflected rotor inertia I_a,i at each joint, kg·m² (added to H's diagonal).
    pub armature: Vec<f64>,
}

impl LoadConstants {
    /// Whether any link has gravity or buoyancy.
    #[must_use]
    pub fn has_gravity(&self) -> bool {
        self.gravity.iter().flatten().any(|&x| x != 0.0)
    }

    /// Whether any joint has viscous damping.
    #[must_use]
    pub fn has_damping(&self) -> bool {
        self.damping.iter().any(|&x| x != 0.0)
    }

    /// Whether any joint has armature.
    #[must_use]
    pub fn has_armature(&self) -> bool {
        self.armature.iter().any(|&x| x != 0.0)
    }

    /// Whether any joint has Coulomb friction.
    #[must_use]
    pub fn has_friction(&self) -> bool {
        self.friction.iter().any(|&x| x != 0.0)
    }
}

/// A = [[0, I], [−M⁻¹E, −M⁻¹Ω]] and B = [0; M⁻¹] of `mass`, `stiffness` and `omega`, or why
/// not (M not positive definite, a non-finite entry).
pub(crate) fn state_space(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    omega: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ModelError> {
    let n = mass.nrows();
    let chol = mass
        .clone()
        .cholesky()
        .ok_or(ParamsError::MassNotPositiveDefinite)?;
    let minv = chol.inverse();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut bm = DMatrix::zeros(2 * n, n);
    let me = chol.solve(stiffness);
    let mo = chol.solve(omega);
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
    Ok((a, bm))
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
        let (a, bm) = state_space(&mass_linear, &stiffness, &omega)?;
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
            loads: LoadConstants::default(),
        })
    }

    /// These constants with `loads` added: the gravity coefficients, g(0), the damping and
    /// friction, and model F's M, A and B rebuilt as M' = M + diag(armature),
    /// E' = E + ∂g/∂q(0) and Ω' = Ω + diag(d) (docs/model.md §13; the Coulomb law has no
    /// first-order term about q̇ = 0 that model F could carry).
    ///
    /// # Errors
    ///
    /// [`ModelError::Params`] if `loads` has another link count
    /// ([`ParamsError::Shape`]) or M' is not positive definite, [`ModelError::NonFinite`]
    /// for a non-finite load constant.
    pub fn with_loads(mut self, loads: &Loads) -> Result<Constants, ModelError> {
        let n = self.diagonal.len();
        if loads.links.len() != n || !(loads.terms.is_empty() || loads.terms.len() == n) {
            return Err(ParamsError::Shape {
                links: n,
                moments: loads.links.len(),
            }
            .into());
        }
        let term = |i: usize| loads.terms.get(i).copied().unwrap_or_default();
        let mut gravity = vec![[0.0; 2]; n];
        loads::gravity_coefficients(
            &loads.links,
            &loads.terms,
            loads.gravity,
            loads.rho,
            &mut gravity,
        );
        let (g0, k) = loads.at_rest();
        let constants = LoadConstants {
            gravity,
            gravity_at_zero: g0,
            damping: (0..n).map(|i| term(i).damping).collect(),
            friction: (0..n).map(|i| term(i).friction).collect(),
            armature: (0..n).map(|i| term(i).armature).collect(),
        };
        let finite = constants
            .gravity
            .iter()
            .flatten()
            .chain(&constants.gravity_at_zero);
        if finite
            .chain(&constants.damping)
            .chain(&constants.friction)
            .chain(&constants.armature)
            .chain(&k)
            .any(|x| !x.is_finite())
        {
            return Err(ModelError::NonFinite("gravity, buoyancy or joint friction"));
        }
        for i in 0..n {
            self.mass_linear[(i, i)] += constants.armature[i];
        }
        let stiffness = DMatrix::from_fn(n, n, |i, j| self.stiffness[(i, j)] + k[i * n + j]);
        let omega = DMatrix::from_fn(n, n, |i, j| {
            self.omega[(i, j)] + if i == j { constants.damping[i] } else { 0.0 }
        });
        (self.a, self.b) = state_space(&self.mass_linear, &stiffness, &omega)?;
        self.loads = constants;
        Ok(self)
    }
}
