//! Support shared by the property tests that check the GENERATED dynamics (the
//! `generated` crate) against first principles and against the reference model of this
//! crate. Each test binary uses a different part of it.
//!
//! - [`Dynamics`]: the "model-like input" every `check_*` function takes. It is
//!   implemented by [`generated::Precompiled`] (the code under test) and by [`Mutant`], which
//!   wraps a generated model and perturbs one of its outputs (a coefficient off by 1 %, a
//!   sign flipped, a term dropped), so that the same check can be shown to reject it.
//! - [`Case`], [`State`], [`Trajectory`] and their strategies: random chains, depth
//!   profiles, densities, speeds and joint states, with readable `Debug` output so that a
//!   shrunk counterexample can be read off the failure message.
//! - [`link_moments`]: the per-link added-mass moments the generated model takes, computed
//!   exactly from the reference [`Depth`].
//! - [`derivative`] and [`derivative_error`]: the five-point central difference used by
//!   every finite-difference check, and the bound on its error from which each tolerance
//!   is derived.
//! - [`Scales`]: rigorous bounds on the entries of H, their q-derivatives, and the
//!   Coriolis and torque terms, which set the size of every rounding tolerance.

#![allow(dead_code)] // each test binary uses only part of this module

use std::fmt;
use std::ops::{Add, Mul, Sub};

use dynamics::Dynamics as Interface;
use generated::Precompiled as Model;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use verify::reference::vcuuv;
use verify::{Chain, Depth, LinkParams, strategies};

/// Machine epsilon.
pub const EPS: f64 = f64::EPSILON;

/// Relative rounding error allowed for one evaluation of a generated or reference
/// quantity, relative to the bound [`Scales`] gives for it. Both sides evaluate each entry
/// as a sum of at most a few hundred products of terms bounded by that scale (N ≤ 8), each
/// correct to a few ulps; `generated/tests/agreement.rs` measures differences of a few
/// hundred ulps at most. 1e-12 ≈ 4500 ε covers that with margin.
pub const ROUND: f64 = 1e-12;

// ---------------------------------------------------------------------------------------
// The model-like input.
// ---------------------------------------------------------------------------------------

/// The generated dynamics, seen through nalgebra types. Matrices are N×N unless stated.
pub trait Dynamics: fmt::Debug {
    /// Number of joints N.
    fn links(&self) -> usize;
    /// Joint-space inertia H(q), kg·m².
    fn inertia(&self, q: &DVector<f64>) -> DMatrix<f64>;
    /// Coriolis and centrifugal torque c(q, q̇), N·m.
    fn coriolis(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64>;
    /// Coriolis matrix C(q, q̇) with c = C q̇, kg·m²/s.
    fn coriolis_matrix(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DMatrix<f64>;
    /// τ = H q̈ + c in vacuo, N·m.
    fn inverse_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64>;
    /// τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m.
    fn inverse_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64>;
    /// q̈ = H⁻¹ (τ − c), rad/s².
    fn forward_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64>;
    /// q̈ of the rigid chain with the linear EBT load, rad/s².
    fn forward_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64>;
    /// q̈ of model F, M q̈ + Ω q̇ + E q = τ with M = Λ + H(0), rad/s².
    fn forward_dynamics_linear(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64>;
    /// (Λ, Ω, E): kg·m², kg·m²/s, N·m/rad.
    fn hydro(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);
    /// M = Λ + H(0), kg·m².
    fn mass_linear(&self) -> DMatrix<f64>;
    /// (A, B) of model F: A is 2N×2N, B is 2N×N.
    fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>);
}

fn square(n: usize, f: impl FnOnce(&mut [f64])) -> DMatrix<f64> {
    let mut buf = vec![0.0; n * n];
    f(&mut buf);
    DMatrix::from_row_slice(n, n, &buf)
}

fn column(n: usize, f: impl FnOnce(&mut [f64])) -> DVector<f64> {
    let mut buf = vec![0.0; n];
    f(&mut buf);
    DVector::from_vec(buf)
}

/// Every evaluator of the interface: the generated modules ([`Model`]), the loop model
/// ([`models::AnyChain`]) and the committed snapshot module the tests include.
impl<T: Interface + fmt::Debug> Dynamics for T {
    fn links(&self) -> usize {
        Interface::links(self)
    }
    fn inertia(&self, q: &DVector<f64>) -> DMatrix<f64> {
        square(q.len(), |h| Interface::inertia(self, q.as_slice(), h))
    }
    fn coriolis(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
        column(q.len(), |c| {
            Interface::coriolis(self, q.as_slice(), qd.as_slice(), c)
        })
    }
    fn coriolis_matrix(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DMatrix<f64> {
        square(q.len(), |c| {
            Interface::coriolis_matrix(self, q.as_slice(), qd.as_slice(), c)
        })
    }
    fn inverse_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64> {
        column(q.len(), |t| {
            Interface::inverse_dynamics(self, q.as_slice(), qd.as_slice(), qdd.as_slice(), t)
        })
    }
    fn inverse_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64> {
        column(q.len(), |t| {
            Interface::inverse_dynamics_hydro(self, q.as_slice(), qd.as_slice(), qdd.as_slice(), t)
        })
    }
    fn forward_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        column(q.len(), |a| {
            Interface::forward_dynamics(self, q.as_slice(), qd.as_slice(), tau.as_slice(), a)
        })
    }
    fn forward_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        column(q.len(), |a| {
            Interface::forward_dynamics_hydro(self, q.as_slice(), qd.as_slice(), tau.as_slice(), a)
        })
    }
    fn forward_dynamics_linear(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        column(q.len(), |a| {
            Interface::forward_dynamics_linear(self, q.as_slice(), qd.as_slice(), tau.as_slice(), a)
        })
    }
    fn hydro(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let n = Interface::links(self);
        let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        Interface::hydro(self, &mut l, &mut o, &mut e);
        (
            DMatrix::from_row_slice(n, n, &l),
            DMatrix::from_row_slice(n, n, &o),
            DMatrix::from_row_slice(n, n, &e),
        )
    }
    fn mass_linear(&self) -> DMatrix<f64> {
        square(Interface::links(self), |m| Interface::mass_linear(self, m))
    }
    fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = Interface::links(self);
        let (mut a, mut b) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * n]);
        Interface::state_space(self, &mut a, &mut b);
        (
            DMatrix::from_row_slice(2 * n, 2 * n, &a),
            DMatrix::from_row_slice(2 * n, n, &b),
        )
    }
}

// ---------------------------------------------------------------------------------------
// Deliberately wrong models.
// ---------------------------------------------------------------------------------------

/// Relative size of the "off by 1 %" mutations.
pub const OFF: f64 = 0.01;

/// One deliberate error in one output of a generated model. Indices are zero-based.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mutation {
    /// H_ij and H_ji both 1 % too large (H stays symmetric).
    InertiaEntry(usize, usize),
    /// c_i 1 % too large.
    CoriolisEntry(usize),
    /// C_ij 1 % too large.
    CoriolisMatrixEntry(usize, usize),
    /// C returned transposed (an index-order bug).
    CoriolisMatrixTransposed,
    /// Inverse dynamics without its Coriolis term: τ = H q̈.
    InverseDynamicsWithoutCoriolis,
    /// τ_i of the rigid inverse dynamics 1 % too large.
    InverseDynamicsEntry(usize),
    /// q̈_i of the rigid forward dynamics 1 % too large.
    ForwardDynamicsEntry(usize),
    /// Rigid forward dynamics that ignores the Coriolis term: q̈ = H⁻¹ τ.
    ForwardDynamicsWithoutCoriolis,
    /// Rigid forward dynamics with the Coriolis term's sign flipped: q̈ = H⁻¹ (τ + c).
    ForwardDynamicsCoriolisSignFlipped,
    /// Rigid forward dynamics that ignores the joint torque: q̈ = −H⁻¹ c.
    ForwardDynamicsWithoutTorque,
    /// Rigid forward dynamics with the torque's sign flipped: q̈ = H⁻¹ (−τ − c).
    ForwardDynamicsTorqueSignFlipped,
    /// Rigid forward dynamics with τ_i taken 1 % too large.
    ForwardDynamicsTorqueEntry(usize),
    /// q̈_i of the hydrodynamic forward dynamics 1 % too large.
    ForwardHydroEntry(usize),
    /// Hydrodynamic inverse dynamics without the Ω q̇ term.
    InverseHydroWithoutDamping,
    /// Λ_ij 1 % too large.
    AddedMassEntry(usize, usize),
    /// Ω_ij 1 % too large.
    DampingEntry(usize, usize),
    /// E_ij with its sign flipped.
    StiffnessSignFlipped(usize, usize),
    /// A_ij 1 % too large.
    StateMatrixEntry(usize, usize),
    /// B_ij 1 % too large.
    InputMatrixEntry(usize, usize),
    /// q̈_i of the linear forward dynamics 1 % too large.
    ForwardLinearEntry(usize),
    /// M_ij and M_ji of M = Λ + H(0) both 1 % too large (M stays symmetric).
    MassLinearEntry(usize, usize),
    /// M without its added mass: M = H(0).
    MassLinearWithoutAddedMass,
    /// M with the added mass's sign flipped: M = H(0) − Λ.
    MassLinearAddedMassSignFlipped,
}

/// A generated model with one [`Mutation`] applied to its outputs; every other output is
/// passed through unchanged.
#[derive(Debug, Clone)]
pub struct Mutant<M = Model> {
    /// The correct model (generated, or the loop model).
    pub model: M,
    /// The error introduced.
    pub mutation: Mutation,
}

fn bump_vector(mut v: DVector<f64>, i: usize) -> DVector<f64> {
    v[i] *= 1.0 + OFF;
    v
}

fn bump_matrix(mut m: DMatrix<f64>, i: usize, j: usize) -> DMatrix<f64> {
    m[(i, j)] *= 1.0 + OFF;
    m
}

impl<M: Dynamics> Dynamics for Mutant<M> {
    fn links(&self) -> usize {
        Dynamics::links(&self.model)
    }
    fn inertia(&self, q: &DVector<f64>) -> DMatrix<f64> {
        let h = Dynamics::inertia(&self.model, q);
        match self.mutation {
            Mutation::InertiaEntry(i, j) if i == j => bump_matrix(h, i, i),
            Mutation::InertiaEntry(i, j) => bump_matrix(bump_matrix(h, i, j), j, i),
            _ => h,
        }
    }
    fn coriolis(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DVector<f64> {
        let c = Dynamics::coriolis(&self.model, q, qd);
        match self.mutation {
            Mutation::CoriolisEntry(i) => bump_vector(c, i),
            _ => c,
        }
    }
    fn coriolis_matrix(&self, q: &DVector<f64>, qd: &DVector<f64>) -> DMatrix<f64> {
        let c = Dynamics::coriolis_matrix(&self.model, q, qd);
        match self.mutation {
            Mutation::CoriolisMatrixEntry(i, j) => bump_matrix(c, i, j),
            Mutation::CoriolisMatrixTransposed => c.transpose(),
            _ => c,
        }
    }
    fn inverse_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64> {
        let tau = Dynamics::inverse_dynamics(&self.model, q, qd, qdd);
        match self.mutation {
            Mutation::InverseDynamicsWithoutCoriolis => {
                tau - Dynamics::coriolis(&self.model, q, qd)
            }
            Mutation::InverseDynamicsEntry(i) => bump_vector(tau, i),
            _ => tau,
        }
    }
    fn inverse_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> DVector<f64> {
        let tau = Dynamics::inverse_dynamics_hydro(&self.model, q, qd, qdd);
        match self.mutation {
            Mutation::InverseHydroWithoutDamping => tau - Dynamics::hydro(&self.model).1 * qd,
            _ => tau,
        }
    }
    fn forward_dynamics(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        let c = || Dynamics::coriolis(&self.model, q, qd);
        match self.mutation {
            Mutation::ForwardDynamicsEntry(i) => {
                bump_vector(Dynamics::forward_dynamics(&self.model, q, qd, tau), i)
            }
            Mutation::ForwardDynamicsWithoutCoriolis => {
                Dynamics::forward_dynamics(&self.model, q, qd, &(tau + c()))
            }
            Mutation::ForwardDynamicsCoriolisSignFlipped => {
                Dynamics::forward_dynamics(&self.model, q, qd, &(tau + 2.0 * c()))
            }
            Mutation::ForwardDynamicsWithoutTorque => {
                Dynamics::forward_dynamics(&self.model, q, qd, &DVector::zeros(tau.len()))
            }
            Mutation::ForwardDynamicsTorqueSignFlipped => {
                Dynamics::forward_dynamics(&self.model, q, qd, &(-tau))
            }
            Mutation::ForwardDynamicsTorqueEntry(i) => {
                Dynamics::forward_dynamics(&self.model, q, qd, &bump_vector(tau.clone(), i))
            }
            _ => Dynamics::forward_dynamics(&self.model, q, qd, tau),
        }
    }
    fn forward_dynamics_hydro(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        let qdd = Dynamics::forward_dynamics_hydro(&self.model, q, qd, tau);
        match self.mutation {
            Mutation::ForwardHydroEntry(i) => bump_vector(qdd, i),
            _ => qdd,
        }
    }
    fn forward_dynamics_linear(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        tau: &DVector<f64>,
    ) -> DVector<f64> {
        let qdd = Dynamics::forward_dynamics_linear(&self.model, q, qd, tau);
        match self.mutation {
            Mutation::ForwardLinearEntry(i) => bump_vector(qdd, i),
            _ => qdd,
        }
    }
    fn hydro(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let (l, o, mut e) = Dynamics::hydro(&self.model);
        match self.mutation {
            Mutation::AddedMassEntry(i, j) => (bump_matrix(l, i, j), o, e),
            Mutation::DampingEntry(i, j) => (l, bump_matrix(o, i, j), e),
            Mutation::StiffnessSignFlipped(i, j) => {
                e[(i, j)] = -e[(i, j)];
                (l, o, e)
            }
            _ => (l, o, e),
        }
    }
    fn mass_linear(&self) -> DMatrix<f64> {
        let m = Dynamics::mass_linear(&self.model);
        let lambda = || Dynamics::hydro(&self.model).0;
        match self.mutation {
            Mutation::MassLinearEntry(i, j) if i == j => bump_matrix(m, i, i),
            Mutation::MassLinearEntry(i, j) => bump_matrix(bump_matrix(m, i, j), j, i),
            Mutation::MassLinearWithoutAddedMass => m - lambda(),
            Mutation::MassLinearAddedMassSignFlipped => m - 2.0 * lambda(),
            _ => m,
        }
    }
    fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let (a, b) = Dynamics::state_space(&self.model);
        match self.mutation {
            Mutation::StateMatrixEntry(i, j) => (bump_matrix(a, i, j), b),
            Mutation::InputMatrixEntry(i, j) => (a, bump_matrix(b, i, j)),
            _ => (a, b),
        }
    }
}

/// Asserts that `check` rejects `model`, and that its message mentions `expect` (so the
/// intended part of the property is the one that fires). Prints the message.
#[track_caller]
pub fn assert_rejects(what: &str, result: Result<(), String>, expect: &str) {
    match result {
        Ok(()) => panic!("{what}: the check accepted a wrong model"),
        Err(message) => {
            eprintln!("{what}: rejected as expected: {message}");
            assert!(
                message.contains(expect),
                "{what}: rejected, but not by the '{expect}' part: {message}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------
// Cases, states, trajectories.
// ---------------------------------------------------------------------------------------

/// A vehicle for the generated model: the chain, its depth profile, the water density
/// ρ (kg/m³) and the forward speed U (m/s).
#[derive(Clone)]
pub struct Case {
    /// The link parameters (reference type).
    pub chain: Chain,
    /// Depth profile s(x) covering the tail.
    pub depth: Depth,
    /// Water density, kg/m³.
    pub rho: f64,
    /// Forward speed U, m/s.
    pub speed: f64,
}

impl fmt::Debug for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Case {{ rho: {}, speed: {},", self.rho, self.speed)?;
        for (i, l) in self.chain.links().iter().enumerate() {
            writeln!(
                f,
                "  link {}: mass {} kg, inertia {} kg·m², length {} m, centroid {} m",
                i + 1,
                l.mass,
                l.inertia,
                l.length,
                l.centroid
            )?;
        }
        writeln!(f, "  depth x = {:?} m", self.depth.positions())?;
        write!(f, "  depth s = {:?} m }}", self.depth.depths())
    }
}

impl Case {
    /// A chain in vacuo: zero depth, so Λ = Ω = E = 0 (density 1000 kg/m³, U = 0).
    pub fn vacuum(chain: Chain) -> Case {
        let depth = Depth::uniform(chain.tail_length(), 0.0).expect("valid zero profile");
        Case {
            chain,
            depth,
            rho: 1000.0,
            speed: 0.0,
        }
    }

    /// The VCUUV as baked into `generated::vcuuv`: Table 2.2, the docs/model.md §2
    /// estimated depth profile, sea water, and U = 0.656 body lengths/s of an 86 in body
    /// (geometry/vcuuv.toml).
    ///
    /// The baked model converts lbm·in² with the exact product
    /// 0.45359237 kg × (0.0254 m)² = 2.92639653e-4 kg·m², while `vcuuv::chain` uses the
    /// 7-figure 2.926397e-4 printed in docs/model.md §1 (1.6e-7 relative, which the rounding-level
    /// checks resolve), so the inertias are rescaled to the exact factor here.
    pub fn vcuuv() -> Case {
        let exact = vcuuv::LBM * vcuuv::INCH * vcuuv::INCH;
        let table = vcuuv::chain().expect("Table 2.2 is valid");
        let links = table
            .links()
            .iter()
            .map(|l| LinkParams {
                inertia: l.inertia / vcuuv::LBM_IN2 * exact,
                ..*l
            })
            .collect();
        Case {
            chain: Chain::new(links).expect("Table 2.2 is valid"),
            depth: vcuuv::depth().expect("docs/model.md §2 profile is valid"),
            // The calibrated VCUUV (docs/model.md §14.3): strip theory's added mass times the
            // added-mass coefficient C_a = 0.134, i.e. (π/4)(C_a ρ) s², at U = 0.656 body
            // lengths/s of the 94.5 in (2.4 m) body.
            rho: vcuuv::SEA_WATER * 0.134,
            speed: 0.656 * 94.5 * vcuuv::INCH,
        }
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.chain.joints()
    }

    /// The link parameters in the generated crate's type.
    pub fn links(&self) -> Vec<dynamics::Link> {
        self.chain
            .links()
            .iter()
            .map(|l| dynamics::Link {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
                lateral_centroid: 0.0,
            })
            .collect()
    }

    /// Per-link added-mass moments for the generated model (see [`link_moments`]).
    pub fn moments(&self) -> Vec<[f64; 5]> {
        link_moments(&self.chain, &self.depth, self.rho)
    }

    /// The generated run-time model of this case.
    pub fn model(&self) -> Model {
        runtime(&self.links(), &self.moments(), self.speed)
    }

    /// The loop model (`models::AnyChain`, the evaluator commands use beyond
    /// [`generated::Precompiled`]'s 8 links) of this case, on a derivation built once per
    /// link count.
    pub fn loop_model(&self) -> models::AnyChain {
        let moments = self
            .moments()
            .iter()
            .map(|m| dynamics::Moments::from_array(*m))
            .collect();
        let params = models::Parameters::try_new(self.links(), moments, self.speed)
            .unwrap_or_else(|e| panic!("loop model rejected {self:?}: {e}"));
        let constants = models::Constants::evaluate(derivation(self.joints()), &params)
            .unwrap_or_else(|e| panic!("loop model tables for {self:?}: {e}"));
        models::AnyChain::from_constants(&constants)
    }

    /// The same case with link `link`'s field scaled by `factor` (for wrong-parameter
    /// mutants; the caller keeps the centroid within the link).
    pub fn with_link(&self, link: usize, change: impl FnOnce(&mut LinkParams)) -> Case {
        let mut links = self.chain.links().to_vec();
        change(&mut links[link]);
        Case {
            chain: Chain::new(links).expect("mutated chain stays valid"),
            ..self.clone()
        }
    }
}

/// The symbolic derivation of an `n`-link chain (1 ≤ n ≤ [`verify::MAX_LINKS`]), derived
/// on first use and kept for the process (a 16-link derivation takes a noticeable fraction
/// of a second; property tests ask for it at every case).
pub fn derivation(n: usize) -> &'static models::Derivation {
    static CACHE: [std::sync::OnceLock<models::Derivation>; verify::MAX_LINKS + 1] =
        [const { std::sync::OnceLock::new() }; verify::MAX_LINKS + 1];
    CACHE[n].get_or_init(|| {
        models::Derivation::new(n).unwrap_or_else(|e| panic!("{n}-link derivation: {e}"))
    })
}

/// A joint state as plain vectors (readable in counterexamples): angles q (rad), rates q̇
/// (rad/s), accelerations q̈ (rad/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Relative joint angles, rad.
    pub q: Vec<f64>,
    /// Joint rates, rad/s.
    pub qd: Vec<f64>,
    /// Joint accelerations, rad/s².
    pub qdd: Vec<f64>,
}

impl State {
    /// From three slices.
    pub fn new(q: &[f64], qd: &[f64], qdd: &[f64]) -> State {
        State {
            q: q.to_vec(),
            qd: qd.to_vec(),
            qdd: qdd.to_vec(),
        }
    }
    /// q as a vector.
    pub fn q(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.q)
    }
    /// q̇ as a vector.
    pub fn qd(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.qd)
    }
    /// q̈ as a vector.
    pub fn qdd(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.qdd)
    }
}

/// A random state of `n` joints (ranges of [`strategies::state`]: |q| ≤ 1 rad,
/// |q̇| ≤ 3 rad/s, |q̈| ≤ 20 rad/s²).
pub fn state(n: usize) -> impl Strategy<Value = State> {
    strategies::state(n).prop_map(|s| State {
        q: s.q.as_slice().to_vec(),
        qd: s.qd.as_slice().to_vec(),
        qdd: s.qdd.as_slice().to_vec(),
    })
}

/// A random chain of `links` links in vacuo ([`Case::vacuum`]; link ranges of
/// [`strategies::link`]: 0.05–50 kg, 1e-4–0.5 kg·m², 0.05–0.6 m, centroid anywhere on the
/// link).
pub fn vacuum_case(links: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Case> {
    strategies::chain(links).prop_map(Case::vacuum)
}

/// A random chain with a random depth profile ([`strategies::depth_for`]), density and
/// speed.
pub fn hydro_case(links: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Case> {
    strategies::chain_with_depth(links).prop_flat_map(|(chain, depth)| {
        (strategies::density(), strategies::speed()).prop_map(move |(rho, speed)| Case {
            chain: chain.clone(),
            depth: depth.clone(),
            rho,
            speed,
        })
    })
}

/// A case together with a random state of its joints.
pub fn with_state(case: impl Strategy<Value = Case>) -> impl Strategy<Value = (Case, State)> {
    case.prop_flat_map(|c| {
        let n = c.joints();
        (Just(c), state(n))
    })
}

/// A smooth joint trajectory q_i(t) = c_i + a_i sin(ω_i t + φ_i), rad, t in s.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Offsets c_i, rad.
    pub offset: Vec<f64>,
    /// Amplitudes a_i ≥ 0, rad.
    pub amplitude: Vec<f64>,
    /// Angular frequencies ω_i > 0, rad/s.
    pub frequency: Vec<f64>,
    /// Phases φ_i, rad.
    pub phase: Vec<f64>,
}

impl Trajectory {
    /// q(t), rad.
    pub fn q(&self, t: f64) -> DVector<f64> {
        DVector::from_fn(self.offset.len(), |i, _| {
            self.offset[i] + self.amplitude[i] * (self.frequency[i] * t + self.phase[i]).sin()
        })
    }
    /// q̇(t), rad/s.
    pub fn qd(&self, t: f64) -> DVector<f64> {
        DVector::from_fn(self.offset.len(), |i, _| {
            let w = self.frequency[i];
            self.amplitude[i] * w * (w * t + self.phase[i]).cos()
        })
    }
    /// q̈(t), rad/s².
    pub fn qdd(&self, t: f64) -> DVector<f64> {
        DVector::from_fn(self.offset.len(), |i, _| {
            let w = self.frequency[i];
            -self.amplitude[i] * w * w * (w * t + self.phase[i]).sin()
        })
    }
}

/// A random trajectory of `n` joints: offsets in [−0.5, 0.5] rad, amplitudes in
/// [0, 0.5] rad, frequencies in [0.2, 3] rad/s, phases in [0, 2π).
pub fn trajectory(n: usize) -> impl Strategy<Value = Trajectory> {
    let v = |r: std::ops::RangeInclusive<f64>| proptest::collection::vec(r, n);
    (
        v(-0.5..=0.5),
        v(0.0..=0.5),
        v(0.2..=3.0),
        v(0.0..=std::f64::consts::TAU),
    )
        .prop_map(|(offset, amplitude, frequency, phase)| Trajectory {
            offset,
            amplitude,
            frequency,
            phase,
        })
}

// ---------------------------------------------------------------------------------------
// Added-mass moments.
// ---------------------------------------------------------------------------------------

/// Gauss–Legendre nodes on [−1, 1], three points: 0 and ±√(3/5).
const GAUSS_NODES: [f64; 3] = [-0.774_596_669_241_483_4, 0.0, 0.774_596_669_241_483_4];
/// Gauss–Legendre weights, three points: 5/9, 8/9, 5/9.
const GAUSS_WEIGHTS: [f64; 3] = [5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0];

/// Added mass per unit length m_a = (π/4) ρ s², kg/m, at `x` m aft of joint 1, with x
/// clamped into the profile (the strategies' end knots sit at or beyond the tail ends;
/// the clamp only absorbs the last-bit difference between Σ L and the knot).
fn added_mass(depth: &Depth, rho: f64, x: f64) -> f64 {
    let p = depth.positions();
    let x = x.clamp(p[0], p[p.len() - 1]);
    depth
        .added_mass_at(x, rho)
        .expect("x clamped into the profile")
}

/// The baked VCUUV module, as a [`Model`].
pub const VCUUV: Model = Model::Vcuuv(generated::vcuuv::Model);

/// The generated run-time module for `links` with per-link moments `[∫ m_a dx, ∫ x m_a dx,
/// ∫ x² m_a dx, m_a(0), m_a(l)]` and speed U (m/s).
pub fn runtime(links: &[dynamics::Link], moments: &[[f64; 5]], speed: f64) -> Model {
    let moments: Vec<dynamics::Moments> = moments
        .iter()
        .map(|m| dynamics::Moments::from_array(*m))
        .collect();
    Model::runtime(links, &moments, speed)
        .unwrap_or_else(|e| panic!("generated model rejected {links:?}: {e}"))
}

/// Per-link moments `[∫ m_a dx, ∫ x m_a dx, ∫ x² m_a dx, m_a(0), m_a(l)]` (SI, x local to
/// the link from its proximal joint), the input of the generated run-time modules.
///
/// Exact to rounding: between consecutive breakpoints (the link ends and the depth knots
/// inside the link) s is linear, m_a quadratic and xⁿ m_a a polynomial of degree ≤ 4, which
/// three-point Gauss–Legendre quadrature integrates exactly (it is exact to degree 5).
pub fn link_moments(chain: &Chain, depth: &Depth, rho: f64) -> Vec<[f64; 5]> {
    let mut start = 0.0;
    chain
        .links()
        .iter()
        .map(|link| {
            let end = start + link.length;
            let mut breaks = vec![start];
            breaks.extend(
                depth
                    .positions()
                    .iter()
                    .copied()
                    .filter(|&k| k > start && k < end),
            );
            breaks.push(end);
            let mut m = [0.0; 5];
            for piece in breaks.windows(2) {
                let (mid, half) = (0.5 * (piece[0] + piece[1]), 0.5 * (piece[1] - piece[0]));
                for (node, weight) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
                    let x = mid + half * node;
                    let w = weight * half * added_mass(depth, rho, x);
                    let local = x - start;
                    m[0] += w;
                    m[1] += w * local;
                    m[2] += w * local * local;
                }
            }
            m[3] = added_mass(depth, rho, start);
            m[4] = added_mass(depth, rho, end);
            start = end;
            m
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Finite differences and scales.
// ---------------------------------------------------------------------------------------

/// Five-point central difference f'(0) ≈ [f(−2h) − 8 f(−h) + 8 f(h) − f(2h)] / 12h, for
/// scalars, vectors and matrices. See [`derivative_error`] for its error.
pub fn derivative<V, F>(h: f64, f: F) -> V
where
    F: Fn(f64) -> V,
    V: Add<Output = V> + Sub<Output = V> + Mul<f64, Output = V>,
{
    (f(-2.0 * h) - f(2.0 * h) + (f(h) - f(-h)) * 8.0) * (1.0 / (12.0 * h))
}

/// Bound on the error of [`derivative`] with step `h` for a function whose fifth
/// derivative is bounded by `d5` on [−2h, 2h] and whose values carry absolute errors of
/// at most `delta`: truncation h⁴ d5 / 30 (Taylor remainder of the stencil) plus rounding
/// (1 + 8 + 8 + 1) delta / 12h = 1.5 delta / h.
pub fn derivative_error(h: f64, d5: f64, delta: f64) -> f64 {
    h.powi(4) * d5 / 30.0 + 1.5 * delta / h
}

/// Rigorous magnitude bounds for the in-vacuo dynamics of a chain.
///
/// With X_i the distance from joint i to the tip along the links (X_i = L_i + … + L_N),
/// column i of the centroid Jacobian of link k ≥ i is a sum of vectors ℓ e⊥ with
/// Σ ℓ ≤ X_i, and H_ij = Σ_k m_k J_kiᵀ J_kj + Ic_k is, for each k, Ic_k plus a sum of
/// ℓ_a ℓ_b cos(θ_a − θ_b) terms with Σ ℓ_a ℓ_b ≤ X_i X_j. Each θ_a − θ_b is a sum of joint
/// angles with unit coefficients, so any p-th derivative along a direction v is bounded by
/// |v|₁^p times the same amplitude sum. Hence, with
/// S_i = Σ_(k≥i) (m_k X_i² + Ic_k) and s_ij = √(S_i S_j) (Cauchy–Schwarz):
///
///   |H_ij| ≤ s_ij  and  |dᵖ/dtᵖ H_ij(q + t v)| ≤ s_ij |v|₁ᵖ  (p ≥ 1).
#[derive(Debug, Clone)]
pub struct Scales {
    /// s_ij, kg·m².
    pub inertia: DMatrix<f64>,
}

impl Scales {
    /// The bounds for `chain`.
    pub fn new(chain: &Chain) -> Scales {
        let n = chain.joints();
        let links = chain.links();
        let s: Vec<f64> = (0..n)
            .map(|i| {
                let reach: f64 = links[i..].iter().map(|l| l.length).sum();
                links[i..]
                    .iter()
                    .map(|l| l.mass * reach * reach + l.inertia)
                    .sum()
            })
            .collect();
        Scales {
            inertia: DMatrix::from_fn(n, n, |i, j| (s[i] * s[j]).sqrt()),
        }
    }

    /// Bound on |c_i| (N·m) at rates q̇: c_i = Σ_jk (∂_k H_ij − ½ ∂_i H_jk) q̇_j q̇_k, so
    /// |c_i| ≤ Σ_jk (s_ij + ½ s_jk) |q̇_j| |q̇_k|.
    pub fn coriolis(&self, qd: &DVector<f64>) -> DVector<f64> {
        let n = qd.len();
        let s = &self.inertia;
        DVector::from_fn(n, |i, _| {
            let mut b = 0.0;
            for j in 0..n {
                for k in 0..n {
                    b += (s[(i, j)] + 0.5 * s[(j, k)]) * qd[j].abs() * qd[k].abs();
                }
            }
            b
        })
    }

    /// Bound on |C_ij| (kg·m²/s): C_ij = ½ Σ_k (∂_k H_ij + ∂_j H_ik − ∂_i H_jk) q̇_k, so
    /// |C_ij| ≤ ½ Σ_k (s_ij + s_ik + s_jk) |q̇_k|.
    pub fn coriolis_matrix(&self, qd: &DVector<f64>) -> DMatrix<f64> {
        let n = qd.len();
        let s = &self.inertia;
        DMatrix::from_fn(n, n, |i, j| {
            0.5 * (0..n)
                .map(|k| (s[(i, j)] + s[(i, k)] + s[(j, k)]) * qd[k].abs())
                .sum::<f64>()
        })
    }

    /// Bound on the terms of τ_i = Σ_j H_ij q̈_j + c_i, N·m.
    pub fn torque(&self, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
        self.inertia.map(f64::abs) * qdd.abs() + self.coriolis(qd)
    }

    /// Bound on the kinetic energy ½ |v|ᵀ S |v| at rates v, J.
    pub fn energy(&self, v: &DVector<f64>) -> f64 {
        0.5 * v.abs().dot(&(&self.inertia * v.abs()))
    }
}

/// Unit vector e_i of length n.
pub fn unit(n: usize, i: usize) -> DVector<f64> {
    let mut e = DVector::zeros(n);
    e[i] = 1.0;
    e
}

/// Checks |got − want| ≤ tol entrywise; on failure names the worst entry.
pub fn compare(
    what: &str,
    got: &DMatrix<f64>,
    want: &DMatrix<f64>,
    tol: &DMatrix<f64>,
) -> Result<(), String> {
    let mut worst: Option<(f64, usize, usize)> = None;
    for i in 0..got.nrows() {
        for j in 0..got.ncols() {
            let err = (got[(i, j)] - want[(i, j)]).abs();
            if err <= tol[(i, j)] {
                continue;
            }
            // NaN compares false above and lands here too, as an infinite ratio.
            let ratio = if err.is_nan() {
                f64::INFINITY
            } else {
                err / tol[(i, j)]
            };
            if worst.is_none_or(|(r, _, _)| ratio > r) {
                worst = Some((ratio, i, j));
            }
        }
    }
    match worst {
        None => Ok(()),
        Some((ratio, i, j)) => Err(format!(
            "{what}[{i},{j}]: got {:e}, expected {:e}, error {:e} = {ratio:.3e} × tolerance {:e}",
            got[(i, j)],
            want[(i, j)],
            (got[(i, j)] - want[(i, j)]).abs(),
            tol[(i, j)]
        )),
    }
}

/// [`compare`] for vectors.
pub fn compare_vectors(
    what: &str,
    got: &DVector<f64>,
    want: &DVector<f64>,
    tol: &DVector<f64>,
) -> Result<(), String> {
    let as_matrix = |v: &DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
    compare(what, &as_matrix(got), &as_matrix(want), &as_matrix(tol))
}

/// The step of 1e-5 … 1e-1 (three per decade) minimizing [`derivative_error`] for fifth-
/// derivative bound `d5` and value error `delta`, with that minimal error.
pub fn best_step(d5: f64, delta: f64) -> (f64, f64) {
    (0..13)
        .map(|k| {
            let h = 1e-5 * 10f64.powf(f64::from(k) / 3.0);
            (h, derivative_error(h, d5, delta))
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("non-empty list of steps")
}
