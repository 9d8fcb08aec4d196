//! The plants the controllers act on (docs/model.md §6), built from any [`Dynamics`]
//! (the fastest evaluator of a vehicle is `generated::dynamics_for`).
//!
//! - [`LinearModel`]: block F, `M q̈ + Ω q̇ + E q = τ` with `M = Λ + H(0)` (kg·m²), `Ω`
//!   (N·m·s/rad) and `E` (N·m/rad) from the discrete elongated-body theory, and its state space
//!   `x = [q; q̇]`, `A = [[0, I], [−M⁻¹E, −M⁻¹Ω]]`, `B = [0; M⁻¹]`. It is both the controller's
//!   design model and (through [`Dynamics::forward_dynamics_linear`]) the linear plant.
//! - [`PlantKind`]: which forward dynamics of a [`Dynamics`] a simulation integrates:
//!   the linear model F or the nonlinear plant (full Lagrange rigid-chain dynamics `H(q)`,
//!   `h(q, q̇)` plus the discrete EBT loads).
//!
//! The hydrodynamic matrices come from the vehicle's depth profile, which for the VCUUV is an
//! estimate (docs/model.md §2), not the thesis's hull data.

use dynamics::{Dynamics, ParamsError};
use nalgebra::{Complex, DMatrix};

// The tests of this crate's modules build their plants through the one chooser.
#[cfg(test)]
pub(crate) use generated::dynamics_for;

/// Why a plant could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    /// The vehicle's parameters give no usable model (names the link, field and value).
    #[error("{0}")]
    Params(#[from] ParamsError),
    /// The matrices are not all N×N for one N ≥ 1.
    #[error("M is {m_rows}×{m_cols}, Ω {o_rows}×{o_cols}, E {e_rows}×{e_cols}; all must be N×N")]
    Shape {
        /// Rows of M.
        m_rows: usize,
        /// Columns of M.
        m_cols: usize,
        /// Rows of Ω.
        o_rows: usize,
        /// Columns of Ω.
        o_cols: usize,
        /// Rows of E.
        e_rows: usize,
        /// Columns of E.
        e_cols: usize,
    },
    /// A matrix entry is NaN or infinite.
    #[error("model matrices must be finite")]
    NonFinite,
    /// The inertia `M` is not symmetric positive definite, so `M⁻¹` does not exist.
    #[error("the linear mass matrix M = Λ + H(0) is not symmetric positive definite")]
    MassNotPositiveDefinite,
    /// A model scale factor is not a finite positive number.
    #[error("model scale factor {0} must be finite and > 0")]
    InvalidScale(f64),
    /// The QR iteration for the eigenvalues of `A` did not converge.
    #[error("the eigenvalues of the state matrix A did not converge")]
    Eigenvalues,
}

/// Which dynamics a simulation integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlantKind {
    /// Block F: `(Λ + H(0)) q̈ + Ω q̇ + E q = τ`.
    Linear,
    /// Full nonlinear rigid chain `H(q) q̈ + h(q, q̇)` plus the discrete EBT loads
    /// `Λ q̈ + Ω q̇ + E q` ([`Dynamics::forward_dynamics_hydro`]).
    Nonlinear,
}

impl PlantKind {
    /// Joint accelerations `q̈` (rad/s²) of this plant under joint torques `tau` (N·m).
    #[inline]
    pub fn acceleration<D: Dynamics + ?Sized>(
        self,
        model: &D,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) {
        match self {
            PlantKind::Linear => model.forward_dynamics_linear(q, qd, tau, qdd),
            PlantKind::Nonlinear => model.forward_dynamics_hydro(q, qd, tau, qdd),
        }
    }
}

/// Block F of docs/model.md §6, `M q̈ + Ω q̇ + E q = τ`, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    mass: DMatrix<f64>,
    damping: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
}

impl LinearModel {
    /// The linear model with inertia `mass` (`M = Λ + H(0)`, kg·m², SPD), damping `damping`
    /// (`Ω`, N·m·s/rad) and stiffness `stiffness` (`E`, N·m/rad), all N×N.
    ///
    /// # Errors
    ///
    /// [`PlantError::Shape`], [`PlantError::NonFinite`], [`PlantError::MassNotPositiveDefinite`].
    pub fn new(
        mass: DMatrix<f64>,
        damping: DMatrix<f64>,
        stiffness: DMatrix<f64>,
    ) -> Result<Self, PlantError> {
        let n = mass.nrows();
        let square = |m: &DMatrix<f64>| m.nrows() == n && m.ncols() == n;
        if n == 0 || !square(&mass) || !square(&damping) || !square(&stiffness) {
            return Err(PlantError::Shape {
                m_rows: mass.nrows(),
                m_cols: mass.ncols(),
                o_rows: damping.nrows(),
                o_cols: damping.ncols(),
                e_rows: stiffness.nrows(),
                e_cols: stiffness.ncols(),
            });
        }
        if [&mass, &damping, &stiffness]
            .iter()
            .any(|m| m.iter().any(|v| !v.is_finite()))
        {
            return Err(PlantError::NonFinite);
        }
        let scale = mass.amax();
        let asymmetric = (0..n).any(|i| {
            (0..i)
                .any(|j| (mass[(i, j)] - mass[(j, i)]).abs() > 1e-12 * scale.max(f64::MIN_POSITIVE))
        });
        if asymmetric {
            return Err(PlantError::MassNotPositiveDefinite);
        }
        let chol = mass
            .clone()
            .cholesky()
            .ok_or(PlantError::MassNotPositiveDefinite)?;
        let minv_e = chol.solve(&stiffness);
        let minv_o = chol.solve(&damping);
        let minv = chol.inverse();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -minv_e[(i, j)];
                a[(n + i, n + j)] = -minv_o[(i, j)];
                b[(n + i, j)] = minv[(i, j)];
            }
        }
        Ok(Self {
            mass,
            damping,
            stiffness,
            a,
            b,
        })
    }

    /// The linear model F of a chain's dynamics: `M` from [`Dynamics::mass_linear`], `Ω`
    /// and `E` from [`Dynamics::hydro`], with the joints' viscous damping
    /// ([`Dynamics::joint_damping`]) added to `Ω`'s diagonal and the gravity stiffness at
    /// q = 0 ([`Dynamics::gravity_stiffness`]) to `E` (docs/model.md §13.2; both zero for a
    /// horizontal chain with frictionless joints).
    ///
    /// # Errors
    ///
    /// As [`LinearModel::new`] (the models' constructors already checked `M ≻ 0`).
    pub fn from_dynamics<D: Dynamics + ?Sized>(model: &D) -> Result<Self, PlantError> {
        let n = model.links();
        let mut m = vec![0.0; n * n];
        let mut lambda = vec![0.0; n * n];
        let mut omega = vec![0.0; n * n];
        let mut e = vec![0.0; n * n];
        model.mass_linear(&mut m);
        model.hydro(&mut lambda, &mut omega, &mut e);
        let (mut k, mut d) = (vec![0.0; n * n], vec![0.0; n]);
        model.gravity_stiffness(&vec![0.0; n], &mut k);
        model.joint_damping(&mut d);
        if k.iter().chain(&d).any(|x| *x != 0.0) {
            for i in 0..n {
                omega[i * n + i] += d[i];
                for j in 0..n {
                    e[i * n + j] += k[i * n + j];
                }
            }
        }
        Self::new(
            DMatrix::from_row_slice(n, n, &m),
            DMatrix::from_row_slice(n, n, &omega),
            DMatrix::from_row_slice(n, n, &e),
        )
    }

    /// The same model with `M`, `Ω` and `E` all multiplied by `factor` (the thesis's ±25 %
    /// model-error study, §3.6.2: 1.25 over-, 0.75 under-estimates the plant).
    ///
    /// # Errors
    ///
    /// [`PlantError::InvalidScale`] unless `factor` is finite and positive.
    pub fn scaled(&self, factor: f64) -> Result<Self, PlantError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(PlantError::InvalidScale(factor));
        }
        Self::new(
            &self.mass * factor,
            &self.damping * factor,
            &self.stiffness * factor,
        )
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.mass.nrows()
    }

    /// `M = Λ + H(0)`, kg·m².
    pub fn mass(&self) -> &DMatrix<f64> {
        &self.mass
    }

    /// `Ω`, N·m·s/rad (not symmetric).
    pub fn damping(&self) -> &DMatrix<f64> {
        &self.damping
    }

    /// `E`, N·m/rad (not symmetric; its U² part is a negative stiffness).
    pub fn stiffness(&self) -> &DMatrix<f64> {
        &self.stiffness
    }

    /// State matrix `A = [[0, I], [−M⁻¹E, −M⁻¹Ω]]` (2N×2N, 1/s in the lower-right block,
    /// 1/s² in the lower-left).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// Input matrix `B = [0; M⁻¹]` (2N×N, 1/(kg·m²) in the lower block).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// Open-loop poles: the eigenvalues of `A` (rad/s), sorted by decreasing real part, so a
    /// positive first real part means the uncontrolled chain is unstable (for the VCUUV the
    /// U² terms of `E` act as the destabilizing Munk moment, docs/model.md §6).
    ///
    /// # Errors
    ///
    /// [`PlantError::Eigenvalues`] if the QR iteration does not converge.
    pub fn open_loop_poles(&self) -> Result<Vec<Complex<f64>>, PlantError> {
        crate::spectrum::eigenvalues(&self.a).ok_or(PlantError::Eigenvalues)
    }

    /// `τ = M q̈ + Ω q̇ + E q` (N·m) into `tau`; all slices of length N.
    pub fn torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let n = self.joints();
        for (i, t) in tau.iter_mut().enumerate().take(n) {
            let mut s = 0.0;
            for j in 0..n {
                s += self.mass[(i, j)] * qdd[j]
                    + self.damping[(i, j)] * qd[j]
                    + self.stiffness[(i, j)] * q[j];
            }
            *t = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use generated::Precompiled;
    use geometry::Vehicle;
    use models::Parameters;

    #[test]
    fn state_space_matches_the_generated_code() {
        // A and B are assembled here by Cholesky from M, Ω, E; the generated crate emits its
        // own A and B (inverted symbolically/numerically by the code generator). Agreement to
        // 1e-9 relative to the largest entry shows both assemblies read M, Ω, E the same way.
        let model = generated::vcuuv::Model;
        let linear = LinearModel::from_dynamics(&model).unwrap();
        let n = 4;
        let mut a = vec![0.0; 4 * n * n];
        let mut b = vec![0.0; 2 * n * n];
        model.state_space(&mut a, &mut b);
        let a_gen = DMatrix::from_row_slice(2 * n, 2 * n, &a);
        let b_gen = DMatrix::from_row_slice(2 * n, n, &b);
        assert!((linear.a() - &a_gen).amax() <= 1e-9 * a_gen.amax());
        assert!((linear.b() - &b_gen).amax() <= 1e-9 * b_gen.amax());
    }

    #[test]
    fn runtime_model_of_the_vcuuv_equals_the_baked_one() {
        // The baked module and the run-time chain4 are generated separately; the embedded
        // vehicle must give the same linear model through both (to round-off).
        let p = Parameters::from_vehicle(&Vehicle::vcuuv());
        let runtime = Precompiled::runtime(p.links(), p.moments(), p.speed()).unwrap();
        let a = LinearModel::from_dynamics(&runtime).unwrap();
        let b = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
        assert!((a.mass() - b.mass()).amax() <= 1e-12 * b.mass().amax());
        assert!((a.damping() - b.damping()).amax() <= 1e-12 * b.damping().amax());
        assert!((a.stiffness() - b.stiffness()).amax() <= 1e-12 * b.stiffness().amax());
    }

    #[test]
    fn scaling_leaves_a_and_scales_b() {
        // M, Ω, E all × s: M⁻¹E and M⁻¹Ω are unchanged, M⁻¹ is divided by s.
        let model = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
        let over = model.scaled(1.25).unwrap();
        assert!((over.a() - model.a()).amax() <= 1e-12 * model.a().amax());
        assert!((over.b() * 1.25 - model.b()).amax() <= 1e-12 * model.b().amax());
        assert_eq!(model.scaled(0.0), Err(PlantError::InvalidScale(0.0)));
    }

    #[test]
    fn linear_plant_inverts_the_linear_torque() {
        // forward_dynamics_linear (generated) must undo M q̈ + Ω q̇ + E q (assembled here).
        let model = generated::vcuuv::Model;
        let linear = LinearModel::from_dynamics(&model).unwrap();
        let (q, qd, qdd) = (
            [0.1, -0.2, 0.15, 0.3],
            [1.0, -0.5, 0.7, 2.0],
            [3.0, -4.0, 6.0, -9.0],
        );
        let mut tau = [0.0; 4];
        linear.torque_into(&q, &qd, &qdd, &mut tau);
        let mut back = [0.0; 4];
        PlantKind::Linear.acceleration(&model, &q, &qd, &tau, &mut back);
        for (x, y) in back.iter().zip(qdd) {
            // M is well conditioned (κ ≈ 1e3): 1e-9 relative leaves room for the solve.
            assert!((x - y).abs() <= 1e-9 * 9.0, "{back:?}");
        }
    }

    #[test]
    fn open_loop_poles_of_one_link_are_the_quadratic_roots() {
        // m λ² + ω λ + e = 0 has the roots (−ω ± √(ω² − 4me)) / 2m: here m = 2, ω = 1,
        // e = −3 (a negative stiffness, like the Munk moment) gives λ = 1 and −1.5.
        let one = |v: f64| DMatrix::from_element(1, 1, v);
        let model = LinearModel::new(one(2.0), one(1.0), one(-3.0)).unwrap();
        let poles = model.open_loop_poles().unwrap();
        assert_eq!(poles.len(), 2);
        // Balanced QR on a 2×2 companion-like matrix: a few ulps of the unit-size roots.
        assert!(
            (poles[0] - Complex::new(1.0, 0.0)).norm() <= 1e-14,
            "{poles:?}"
        );
        assert!(
            (poles[1] - Complex::new(-1.5, 0.0)).norm() <= 1e-14,
            "{poles:?}"
        );
    }

    #[test]
    fn bad_matrices_are_rejected() {
        let i = DMatrix::<f64>::identity(2, 2);
        assert!(matches!(
            LinearModel::new(i.clone(), i.clone(), DMatrix::identity(3, 3)),
            Err(PlantError::Shape { .. })
        ));
        assert_eq!(
            LinearModel::new(-i.clone(), i.clone(), i.clone()),
            Err(PlantError::MassNotPositiveDefinite)
        );
        let mut nan = i.clone();
        nan[(0, 1)] = f64::NAN;
        assert_eq!(
            LinearModel::new(i.clone(), nan, i),
            Err(PlantError::NonFinite)
        );
    }
}
