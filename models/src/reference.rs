//! The reference evaluator: every quantity evaluated from its Poisson series at each call.
//!
//! It uses the relative-angle Lagrange derivation (`symbolic::mechanics::lagrange`, eqs
//! 2.14–2.16) and the relative-angle EBT matrices directly, not the absolute-angle form the
//! generated code and [`crate::AnyChain`] are built on, so agreement between them checks
//! that form too. The parameters are folded into the series once ([`Bindings::bind`]);
//! each call binds the joint rates and accelerations. Forward dynamics solves with
//! nalgebra's Cholesky factorization. It is thousands of times slower than generated code:
//! it is the reference, not a model to simulate with.

use crate::{Bindings, ModelError, Parameters};
use dynamics::{Dynamics, ParamsError};
use nalgebra::{DMatrix, DVector};
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::derivatives::TorqueJacobians;
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::lagrange::Dynamics as Lagrange;
use symbolic::{Matrix, Series, Symbol};

/// A chain's symbolic dynamics with its parameters bound to numbers.
#[derive(Debug, Clone)]
pub struct SymbolicChain {
    chain: Chain,
    inertia: Vec<Series<f64>>,
    coriolis: Vec<Series<f64>>,
    coriolis_matrix: Vec<Series<f64>>,
    torque: Vec<Series<f64>>,
    /// ∂τ/∂q and ∂τ/∂q̇ of the rigid torque, row-major N·N each.
    torque_angle: Vec<Series<f64>>,
    torque_rate: Vec<Series<f64>>,
    lambda: DMatrix<f64>,
    omega: DMatrix<f64>,
    stiffness: DMatrix<f64>,
    mass_linear: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
}

#[track_caller]
fn check(what: &str, got: usize, want: usize) {
    assert!(
        got == want,
        "{what}: expected a slice of {want} values, got {got}"
    );
}

fn copy_into(m: &DMatrix<f64>, out: &mut [f64], what: &str) {
    check(what, out.len(), m.nrows() * m.ncols());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            out[i * m.ncols() + j] = m[(i, j)];
        }
    }
}

impl SymbolicChain {
    /// Derives the Lagrangian dynamics and the EBT matrices of `params.len()` links and binds
    /// the parameters.
    ///
    /// # Errors
    ///
    /// [`ModelError::Derivation`] for an unsupported link count or a centroid off its
    /// link's line, [`ModelError::Params`] if
    /// M = Λ + H(0) is not positive definite, [`ModelError::Unbound`] if the derivation uses
    /// a symbol the parameters do not bind (an internal invariant).
    pub fn new(params: &Parameters) -> Result<SymbolicChain, ModelError> {
        let n = params.len();
        if let Some(k) = params.links().iter().position(|l| !l.on_line()) {
            return Err(ModelError::Derivation {
                links: n,
                reason: format!(
                    "the symbolic reference carries centroids on the links' lines only, and \
                     link {} has lateral_centroid = {} m; use the loop model",
                    k + 1,
                    params.links()[k].lateral_centroid
                ),
            });
        }
        let chain = Chain::new(n).map_err(|e| ModelError::Derivation {
            links: n,
            reason: e.to_string(),
        })?;
        let lagrange = Lagrange::derive(&chain);
        let hydro = Hydrodynamics::derive(&chain);
        let values = Bindings::new()
            .with_chain(&chain, params.links())
            .with_hydro(&hydro, params.moments(), params.speed());
        let state: Vec<Symbol> = chain.rate.iter().chain(&chain.accel).copied().collect();
        let bind_all = |v: &[Series]| -> Result<Vec<Series<f64>>, ModelError> {
            v.iter().map(|s| values.bind(s, &state)).collect()
        };
        let entries = |m: &Matrix<Series>| m.iter().cloned().collect::<Vec<_>>();
        let constant = |m: &Matrix<Series>| -> Result<DMatrix<f64>, ModelError> {
            let mut out = DMatrix::zeros(n, n);
            for i in 0..n {
                for j in 0..n {
                    out[(i, j)] = values.value(&m[(i, j)])?;
                }
            }
            Ok(out)
        };
        let inertia = bind_all(&entries(&lagrange.inertia))?;
        let (lambda, omega, stiffness) = (
            constant(&hydro.lambda)?,
            constant(&hydro.omega)?,
            constant(&hydro.stiffness)?,
        );
        let h0 = DMatrix::from_fn(n, n, |i, j| {
            inertia[i * n + j].eval(&vec![0.0; n], &|_| 0.0)
        });
        let mass_linear = &lambda + h0;
        let chol = mass_linear
            .clone()
            .cholesky()
            .ok_or(ParamsError::MassNotPositiveDefinite)?;
        let (minv, me, mo) = (chol.inverse(), chol.solve(&stiffness), chol.solve(&omega));
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -me[(i, j)];
                a[(n + i, n + j)] = -mo[(i, j)];
                b[(n + i, j)] = minv[(i, j)];
            }
        }
        let jacobians = TorqueJacobians::of(&lagrange.torque, &chain.rate, &[]);
        Ok(SymbolicChain {
            torque_angle: bind_all(&entries(&jacobians.angle))?,
            torque_rate: bind_all(&entries(&jacobians.rate))?,
            coriolis: bind_all(&lagrange.coriolis)?,
            coriolis_matrix: bind_all(&entries(&lagrange.coriolis_matrix))?,
            torque: bind_all(&lagrange.torque)?,
            inertia,
            chain,
            lambda,
            omega,
            stiffness,
            mass_linear,
            a,
            b,
        })
    }

    /// `s` at angles `q`, rates `qd` and accelerations `qdd` (the only unbound symbols).
    fn eval(&self, s: &Series<f64>, q: &[f64], qd: &[f64], qdd: &[f64]) -> f64 {
        let chain = &self.chain;
        s.eval(q, &|x| {
            if let Some(j) = chain.rate.iter().position(|&r| r == x) {
                qd[j]
            } else if let Some(j) = chain.accel.iter().position(|&r| r == x) {
                qdd[j]
            } else {
                // `bind` left no other symbol (checked at construction).
                unreachable!("symbol {x} was bound at construction")
            }
        })
    }

    fn fill(&self, v: &[Series<f64>], q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        check("output", out.len(), v.len());
        for (o, s) in out.iter_mut().zip(v) {
            *o = self.eval(s, q, qd, qdd);
        }
    }

    /// (H [+ Λ]) q̈ = τ − c [− Ω q̇ − E q], by Cholesky; NaN where H is not positive definite.
    fn forward(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], hydro: bool) {
        let n = self.links();
        check("tau", tau.len(), n);
        check("qdd", qdd.len(), n);
        let (mut h, mut c) = (vec![0.0; n * n], vec![0.0; n]);
        self.inertia_and_coriolis(q, qd, &mut h, &mut c);
        let mut h = DMatrix::from_row_slice(n, n, &h);
        let mut rhs = DVector::from_column_slice(tau) - DVector::from_vec(c);
        if hydro {
            h += &self.lambda;
            rhs -= &self.omega * DVector::from_column_slice(qd)
                + &self.stiffness * DVector::from_column_slice(q);
        }
        match h.cholesky() {
            Some(chol) => qdd.copy_from_slice(chol.solve(&rhs).as_slice()),
            None => qdd.fill(f64::NAN),
        }
    }
}

impl Dynamics for SymbolicChain {
    fn links(&self) -> usize {
        self.chain.links()
    }

    fn evaluator(&self) -> &str {
        "symbolic reference (Poisson series evaluated per call)"
    }

    #[track_caller]
    fn inertia(&self, q: &[f64], h: &mut [f64]) {
        check("q", q.len(), self.links());
        self.fill(&self.inertia, q, &[], &[], h);
    }

    #[track_caller]
    fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        check("q", q.len(), self.links());
        check("qd", qd.len(), self.links());
        self.fill(&self.coriolis, q, qd, &[], c);
    }

    #[track_caller]
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], cm: &mut [f64]) {
        check("q", q.len(), self.links());
        check("qd", qd.len(), self.links());
        self.fill(&self.coriolis_matrix, q, qd, &[], cm);
    }

    #[track_caller]
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let n = self.links();
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("qdd", qdd.len(), n);
        self.fill(&self.torque, q, qd, qdd, tau);
    }

    #[track_caller]
    fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inverse_dynamics(q, qd, qdd, tau);
        let v = DVector::from_column_slice;
        let load = &self.lambda * v(qdd) + &self.omega * v(qd) + &self.stiffness * v(q);
        for (t, l) in tau.iter_mut().zip(load.iter()) {
            *t += l;
        }
    }

    #[track_caller]
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        self.forward(q, qd, tau, qdd, false);
    }

    #[track_caller]
    fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        self.forward(q, qd, tau, qdd, true);
    }

    #[track_caller]
    fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.links();
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("tau", tau.len(), n);
        check("qdd", qdd.len(), n);
        for (i, out) in qdd.iter_mut().enumerate() {
            *out = (0..n)
                .map(|j| {
                    self.a[(n + i, j)] * q[j]
                        + self.a[(n + i, n + j)] * qd[j]
                        + self.b[(n + i, j)] * tau[j]
                })
                .sum();
        }
    }

    #[track_caller]
    fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
        copy_into(&self.lambda, lambda, "Λ");
        copy_into(&self.omega, omega, "Ω");
        copy_into(&self.stiffness, stiffness, "E");
    }

    #[track_caller]
    fn mass_linear(&self, m: &mut [f64]) {
        copy_into(&self.mass_linear, m, "M");
    }

    #[track_caller]
    fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
        copy_into(&self.a, a, "A");
        copy_into(&self.b, b, "B");
    }

    /// The symbolic derivatives (`symbolic::mechanics::derivatives`) evaluated.
    #[track_caller]
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        let n = self.links();
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("qdd", qdd.len(), n);
        self.fill(&self.torque_angle, q, qd, qdd, dtau_dq);
        self.fill(&self.torque_rate, q, qd, qdd, dtau_dqd);
    }

    /// The rigid derivatives plus E and Ω.
    #[track_caller]
    fn inverse_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        self.inverse_dynamics_derivatives(q, qd, qdd, dtau_dq, dtau_dqd);
        let n = self.links();
        for i in 0..n {
            for j in 0..n {
                dtau_dq[i * n + j] += self.stiffness[(i, j)];
                dtau_dqd[i * n + j] += self.omega[(i, j)];
            }
        }
    }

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
        let mut scratch = vec![0.0; dynamics::derivatives::scratch_len(self.links())];
        dynamics::derivatives::forward_dynamics_derivatives(
            self,
            q,
            qd,
            tau,
            qdd,
            dqdd_dq,
            dqdd_dqd,
            dqdd_dtau,
            &mut scratch,
        );
    }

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
        let mut scratch = vec![0.0; dynamics::derivatives::scratch_len(self.links())];
        dynamics::derivatives::forward_dynamics_hydro_derivatives(
            self,
            q,
            qd,
            tau,
            qdd,
            dqdd_dq,
            dqdd_dqd,
            dqdd_dtau,
            &mut scratch,
        );
    }
}
