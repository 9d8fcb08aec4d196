//! A model with gravity, buoyancy, joint friction and armature added to a rigid-chain model
//! (docs/model.md §13).

use dynamics::{Dynamics, Link, LinkTerms, ParamsError, loads};
use nalgebra::{DMatrix, DVector};

/// Gravity in the chain's plane, the water density and each link's rigid-body parameters
/// and joint/buoyancy terms: what [`Loaded`] adds to a rigid-chain model, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    /// Gravitational acceleration in the base frame (docs/model.md §13.1), m/s².
    pub gravity: [f64; 2],
    /// Water density ρ for the buoyancy, kg/m³.
    pub rho: f64,
    /// The links (mass and centroid enter the weight).
    pub links: Vec<Link>,
    /// One [`LinkTerms`] per link, or empty for none.
    pub terms: Vec<LinkTerms>,
}

impl Loads {
    /// A vehicle's loads: its `[environment]` gravity, water density, links and link terms.
    #[must_use]
    pub fn from_vehicle(v: &geometry::Vehicle) -> Loads {
        Loads {
            gravity: v.environment.gravity,
            rho: v.rho,
            links: v.links.clone(),
            terms: v.environment.links.clone(),
        }
    }

    /// g(0) (N, N·m) and ∂g/∂q(0) (N·N row-major, N·m/rad): the constant and the gravity
    /// stiffness of the first-order model about q = 0 (docs/model.md §13.2).
    #[must_use]
    pub fn at_rest(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.links.len();
        let zero = vec![0.0; n];
        let (mut g0, mut k) = (vec![0.0; n], vec![0.0; n * n]);
        let (links, terms) = (&self.links, &self.terms);
        loads::gravity(links, terms, self.gravity, self.rho, &zero, &mut g0);
        loads::gravity_stiffness(links, terms, self.gravity, self.rho, &zero, &mut k);
        (g0, k)
    }

    /// Whether there is nothing to add: no gravity and no link term.
    #[must_use]
    pub fn is_none(&self) -> bool {
        self.gravity == [0.0; 2] && self.terms.iter().all(LinkTerms::is_zero)
    }

    fn armature(&self, i: usize) -> f64 {
        self.terms.get(i).map_or(0.0, |t| t.armature)
    }

    fn damping(&self, i: usize) -> f64 {
        self.terms.get(i).map_or(0.0, |t| t.damping)
    }
}

/// A rigid-chain model `D` with [`Loads`]: τ = (H + diag(armature)) q̈ + c + g(q) + τ_f(q̇)
/// (plus the EBT load in the `_hydro` methods). Inverse dynamics adds the exact Coulomb
/// friction (`loads::friction`), forward dynamics the smooth one (`loads::friction_smooth`);
/// the linear model F is the first-order model about q = 0,
/// M' q̈ + Ω' q̇ + E' q + g(0) = τ with M' = M + diag(armature), Ω' = Ω + diag(d) and
/// E' = E + ∂g/∂q(0), and its state space A, B is built from M', Ω', E'.
#[derive(Debug, Clone)]
pub struct Loaded<D> {
    inner: D,
    loads: Loads,
    name: String,
    g0: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    m_inv: Vec<f64>,
}

impl<D: Dynamics> Loaded<D> {
    /// `inner` with `loads` (one link per link of `inner`).
    ///
    /// # Errors
    ///
    /// [`ParamsError::Shape`] if the loads' links or terms do not match `inner`'s link
    /// count, [`ParamsError::MassNotPositiveDefinite`] if M' is not positive definite.
    pub fn new(inner: D, loads: Loads) -> Result<Loaded<D>, ParamsError> {
        let n = inner.links();
        if loads.links.len() != n || !(loads.terms.is_empty() || loads.terms.len() == n) {
            return Err(ParamsError::Shape {
                links: n,
                moments: loads.links.len(),
            });
        }
        let (mut lambda, mut omega, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        inner.hydro(&mut lambda, &mut omega, &mut e);
        let mut m = vec![0.0; n * n];
        inner.mass_linear(&mut m);
        let (g0, k) = loads.at_rest();
        let mm = DMatrix::from_fn(n, n, |i, j| {
            m[i * n + j] + if i == j { loads.armature(i) } else { 0.0 }
        });
        let ee = DMatrix::from_fn(n, n, |i, j| e[i * n + j] + k[i * n + j]);
        let oo = DMatrix::from_fn(n, n, |i, j| {
            omega[i * n + j] + if i == j { loads.damping(i) } else { 0.0 }
        });
        let (am, bm) = crate::constants::state_space(&mm, &ee, &oo).map_err(|e| match e {
            crate::ModelError::Params(p) => p,
            _ => ParamsError::MassNotPositiveDefinite,
        })?;
        let rows = |m: &DMatrix<f64>, from: usize| -> Vec<f64> {
            (from..m.nrows())
                .flat_map(|i| m.row(i).iter().copied().collect::<Vec<_>>())
                .collect()
        };
        let (a, b) = (rows(&am, 0), rows(&bm, 0));
        let minv = rows(&bm, n);
        let name = format!(
            "{} with gravity, buoyancy, joint friction and armature",
            inner.evaluator()
        );
        Ok(Loaded {
            m_inv: minv,
            inner,
            loads,
            name,
            g0,
            a,
            b,
        })
    }

    /// The rigid-chain model inside.
    pub fn inner(&self) -> &D {
        &self.inner
    }

    /// The loads added.
    pub fn loads(&self) -> &Loads {
        &self.loads
    }

    fn add_armature(&self, h: &mut [f64]) {
        let n = self.inner.links();
        for i in 0..n {
            h[i * n + i] += self.loads.armature(i);
        }
    }

    fn has_armature(&self) -> bool {
        self.loads.terms.iter().any(|t| t.armature != 0.0)
    }

    /// τ minus g(q) and the smooth friction, into `out`.
    fn net_torque(&self, q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64]) {
        let n = q.len();
        let mut g = vec![0.0; n];
        self.gravity(q, &mut g);
        let mut f = vec![0.0; n];
        loads::friction_smooth(&self.loads.terms, qd, &mut f);
        for i in 0..n {
            out[i] = tau[i] - g[i] - f[i];
        }
    }

    /// Forward dynamics with armature: (H + diag(a) [+ Λ]) q̈ = τ' − c [− Ω q̇ − E q].
    fn forward_with_armature(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        hydro: bool,
    ) {
        let n = q.len();
        let (mut h, mut c) = (vec![0.0; n * n], vec![0.0; n]);
        self.inner.inertia_and_coriolis(q, qd, &mut h, &mut c);
        self.add_armature(&mut h);
        let mut rhs = DVector::from_fn(n, |i, _| tau[i] - c[i]);
        if hydro {
            let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            self.inner.hydro(&mut l, &mut o, &mut e);
            for i in 0..n {
                for j in 0..n {
                    h[i * n + j] += l[i * n + j];
                    rhs[i] -= o[i * n + j] * qd[j] + e[i * n + j] * q[j];
                }
            }
        }
        let hm = DMatrix::from_row_slice(n, n, &h);
        match hm.cholesky() {
            Some(ch) => qdd.copy_from_slice(ch.solve(&rhs).as_slice()),
            None => qdd.fill(f64::NAN),
        }
    }
}

impl<D: Dynamics> Dynamics for Loaded<D> {
    fn links(&self) -> usize {
        self.inner.links()
    }

    fn evaluator(&self) -> &str {
        &self.name
    }

    #[track_caller]
    fn inertia(&self, q: &[f64], h: &mut [f64]) {
        self.inner.inertia(q, h);
        self.add_armature(h);
    }

    #[track_caller]
    fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        self.inner.coriolis(q, qd, c);
    }

    #[track_caller]
    fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
        self.inner.inertia_and_coriolis(q, qd, h, c);
        self.add_armature(h);
    }

    #[track_caller]
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], cm: &mut [f64]) {
        self.inner.coriolis_matrix(q, qd, cm);
    }

    #[track_caller]
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inner.inverse_dynamics(q, qd, qdd, tau);
        self.add_loads(q, qd, qdd, tau);
    }

    #[track_caller]
    fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inner.inverse_dynamics_hydro(q, qd, qdd, tau);
        self.add_loads(q, qd, qdd, tau);
    }

    #[track_caller]
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let mut net = vec![0.0; q.len()];
        self.net_torque(q, qd, tau, &mut net);
        if self.has_armature() {
            self.forward_with_armature(q, qd, &net, qdd, false);
        } else {
            self.inner.forward_dynamics(q, qd, &net, qdd);
        }
    }

    #[track_caller]
    fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let mut net = vec![0.0; q.len()];
        self.net_torque(q, qd, tau, &mut net);
        if self.has_armature() {
            self.forward_with_armature(q, qd, &net, qdd, true);
        } else {
            self.inner.forward_dynamics_hydro(q, qd, &net, qdd);
        }
    }

    #[track_caller]
    fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.links();
        assert!(
            q.len() == n && qd.len() == n && tau.len() == n && qdd.len() == n,
            "expected slices of {n} values"
        );
        for (i, out) in qdd.iter_mut().enumerate() {
            let (a, b) = (&self.a[(n + i) * 2 * n..], &self.b[(n + i) * n..]);
            let mut v = 0.0;
            for j in 0..n {
                // B (τ − g(0)): the constant of the first-order model.
                v += a[j] * q[j] + a[n + j] * qd[j] + b[j] * (tau[j] - self.g0[j]);
            }
            *out = v;
        }
    }

    #[track_caller]
    fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
        self.inner.hydro(lambda, omega, stiffness);
    }

    #[track_caller]
    fn mass_linear(&self, m: &mut [f64]) {
        self.inner.mass_linear(m);
        self.add_armature(m);
    }

    #[track_caller]
    fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
        assert!(
            a.len() == self.a.len() && b.len() == self.b.len(),
            "expected A of {} and B of {} values",
            self.a.len(),
            self.b.len()
        );
        a.copy_from_slice(&self.a);
        b.copy_from_slice(&self.b);
    }

    /// The inner model's derivatives with ∂g/∂q added to ∂τ/∂q and the damping to ∂τ/∂q̇;
    /// the exact Coulomb law that inverse dynamics adds has zero derivative away from
    /// q̇_i = 0 (and is taken as zero there), and the armature's q̈ term none in q or q̇.
    #[track_caller]
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        self.inner
            .inverse_dynamics_derivatives(q, qd, qdd, dtau_dq, dtau_dqd);
        self.add_load_derivatives(q, dtau_dq, dtau_dqd);
    }

    /// As [`Dynamics::inverse_dynamics_derivatives`], for model D's torque.
    #[track_caller]
    fn inverse_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        self.inner
            .inverse_dynamics_hydro_derivatives(q, qd, qdd, dtau_dq, dtau_dqd);
        self.add_load_derivatives(q, dtau_dq, dtau_dqd);
    }

    /// The derivatives of this model's forward dynamics, whose friction is the smooth law:
    /// ∂q̈/∂q = −M'⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M'⁻¹ (∂τ/∂q̇ + diag(f_i σ'(q̇_i))), ∂q̈/∂τ = M'⁻¹,
    /// M' = H + diag(armature), the inverse-dynamics derivatives taken at q̈ itself.
    #[track_caller]
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) {
        self.forward_derivatives(false, [q, qd, tau], qdd, [dqdd_dq, dqdd_dqd, dqdd_dtau]);
    }

    /// As [`Dynamics::forward_dynamics_derivatives`], for model D (M' + Λ).
    #[track_caller]
    fn forward_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) {
        self.forward_derivatives(true, [q, qd, tau], qdd, [dqdd_dq, dqdd_dqd, dqdd_dtau]);
    }

    #[track_caller]
    fn gravity(&self, q: &[f64], g: &mut [f64]) {
        let l = &self.loads;
        loads::gravity(&l.links, &l.terms, l.gravity, l.rho, q, g);
    }

    #[track_caller]
    fn joint_friction(&self, qd: &[f64], f: &mut [f64]) {
        loads::friction(&self.loads.terms, qd, f);
    }

    #[track_caller]
    fn gravity_stiffness(&self, q: &[f64], k: &mut [f64]) {
        let l = &self.loads;
        loads::gravity_stiffness(&l.links, &l.terms, l.gravity, l.rho, q, k);
    }

    #[track_caller]
    fn joint_damping(&self, d: &mut [f64]) {
        assert!(d.len() == self.links(), "expected {} values", self.links());
        for (i, x) in d.iter_mut().enumerate() {
            *x = self.loads.damping(i);
        }
    }
}

impl<D: Dynamics> Loaded<D> {
    /// ∂g/∂q into `dtau_dq` and diag(d) into `dtau_dqd` (N·N row-major each).
    fn add_load_derivatives(&self, q: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]) {
        let n = q.len();
        let mut k = vec![0.0; n * n];
        self.gravity_stiffness(q, &mut k);
        for (d, k) in dtau_dq.iter_mut().zip(&k) {
            *d += k;
        }
        for i in 0..n {
            dtau_dqd[i * n + i] += self.loads.damping(i);
        }
    }

    /// Forward dynamics and its derivatives (docs/model.md §15): q̈ by this model's
    /// forward dynamics, then the inverse-dynamics derivatives at q̈ with the smooth
    /// Coulomb law's slope f σ'(q̇) = (f/ω_s)(1 − tanh²(q̇/ω_s)), solved with M' [+ Λ].
    fn forward_derivatives(
        &self,
        hydro: bool,
        [q, qd, tau]: [&[f64]; 3],
        qdd: &mut [f64],
        [dqdd_dq, dqdd_dqd, dqdd_dtau]: [&mut [f64]; 3],
    ) {
        let n = self.links();
        let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        let mut m = vec![0.0; n * n];
        self.inertia(q, &mut m);
        if hydro {
            self.forward_dynamics_hydro(q, qd, tau, qdd);
            self.inverse_dynamics_hydro_derivatives(q, qd, qdd, &mut dq, &mut dqd);
            let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            self.inner.hydro(&mut l, &mut o, &mut e);
            for (m, l) in m.iter_mut().zip(&l) {
                *m += l;
            }
        } else {
            self.forward_dynamics(q, qd, tau, qdd);
            self.inverse_dynamics_derivatives(q, qd, qdd, &mut dq, &mut dqd);
        }
        let rate = loads::FRICTION_SMOOTHING_RATE;
        for (i, t) in self.loads.terms.iter().enumerate() {
            if t.friction != 0.0 {
                let s = (qd[i] / rate).tanh();
                dqd[i * n + i] += t.friction / rate * (1.0 - s * s);
            }
        }
        let inverse = DMatrix::from_row_slice(n, n, &m)
            .cholesky()
            .map(|c| c.inverse());
        let Some(inverse) = inverse else {
            for out in [dqdd_dq, dqdd_dqd, dqdd_dtau] {
                out.fill(f64::NAN);
            }
            return;
        };
        let minus = |d: &[f64]| -(&inverse * DMatrix::from_row_slice(n, n, d));
        for (out, value) in [
            (dqdd_dq, minus(&dq)),
            (dqdd_dqd, minus(&dqd)),
            (dqdd_dtau, inverse.clone()),
        ] {
            for i in 0..n {
                for j in 0..n {
                    out[i * n + j] = value[(i, j)];
                }
            }
        }
    }

    /// Adds diag(armature) q̈ + g(q) + τ_f(q̇) (exact Coulomb) to `tau`.
    fn add_loads(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let n = q.len();
        let (mut g, mut f) = (vec![0.0; n], vec![0.0; n]);
        self.gravity(q, &mut g);
        self.joint_friction(qd, &mut f);
        for i in 0..n {
            tau[i] += self.loads.armature(i) * qdd[i] + g[i] + f[i];
        }
    }

    /// M'⁻¹ of the first-order model (N·N row-major), kg⁻¹·m⁻².
    #[must_use]
    pub fn mass_linear_inverse(&self) -> &[f64] {
        &self.m_inv
    }
}
