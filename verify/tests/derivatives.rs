//! Derivatives of the dynamics (docs/model.md §15): ∂τ/∂q, ∂τ/∂q̇ of the inverse dynamics
//! and q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ of the forward dynamics, rigid and with the EBT load.
//!
//! Two independent checks, each with a twin that must fail:
//!
//! 1. **Against the reference RNEA differentiated by forward-mode dual numbers.** The RNEA of
//!    `verify::reference::rnea` is repeated here over a dual type (a + b·ε, ε² = 0), its value
//!    part checked equal to the reference's, so that seeding q_j (or q̇_j) with ε gives column
//!    j of ∂τ/∂q (∂τ/∂q̇) exactly up to rounding: no step, no truncation. Tolerance: both sides
//!    evaluate each entry as sums of products bounded by [`Scales`]' amplitudes (a p-th
//!    derivative of a unit-coefficient harmonic along a unit vector keeps its amplitude), each
//!    correct to a few ulps, so `ROUND` (1e-12) of that bound. The forward-dynamics
//!    derivatives are checked by their backward error against the reference H (CRBA) and the
//!    dual ∂τ: H X + ∂τ/∂(q, q̇)|_{q̈} = 0 and H ∂q̈/∂τ = I, to 1e-10 of the terms'
//!    size (|H||X| + |∂τ|), which any backward-stable solve meets (1e-10 ≈ 4.5e5 ε) whatever
//!    the conditioning.
//! 2. **Against central differences of the model's own dynamics**, D(h) = [f(x + h) −
//!    f(x − h)]/2h, whose error is at most h²/6·max|f'''| (Taylor remainder) plus δ/h for
//!    values carrying absolute errors ≤ δ. For τ in q_j, f''' is bounded by [`Scales`]'
//!    torque bound (every q-dependence is a unit-coefficient harmonic, so its third
//!    derivative keeps its amplitude); in q̇, τ is quadratic, f''' = 0. For the forward
//!    dynamics f''' has no closed bound, so it is estimated by the third difference at a
//!    step 8h, [f(x+2H) − 2f(x+H) + 2f(x−H) − f(x−2H)]/2H³ with H = 8h, and a factor 4 is
//!    kept on that estimate; δ is the forward dynamics' rounding, 64 N ε κ |q̈|∞ with κ the
//!    condition number of H (the cases checked are limited to κ ≤ 1e6).
//!
//! The generated modules (1 to 8 links, and the VCUUV) are checked, through the
//! `dynamics::Dynamics` methods `fishdyn eval` calls; the trait's default derivatives (the
//! loop model's and every other model's without an override) on a model made of the
//! reference RNEA alone, at 1 to 10 links.

mod common;

use common::{Case, EPS, ROUND, Scales, State, VCUUV, hydro_case, vacuum_case, with_state};
use dynamics::Dynamics as Interface;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use std::ops::{Add, Mul, Neg, Sub};
use verify::Chain;
use verify::reference::{crba, rnea};

// ---------------------------------------------------------------------------------------
// Forward-mode dual numbers and the dual RNEA.
// ---------------------------------------------------------------------------------------

/// a + b·ε with ε² = 0: `v` the value, `d` the derivative along the seeded direction.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Dual {
    v: f64,
    d: f64,
}

impl Dual {
    fn constant(v: f64) -> Dual {
        Dual { v, d: 0.0 }
    }
    fn sin(self) -> Dual {
        Dual {
            v: self.v.sin(),
            d: self.d * self.v.cos(),
        }
    }
    fn cos(self) -> Dual {
        Dual {
            v: self.v.cos(),
            d: -self.d * self.v.sin(),
        }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            v: self.v + o.v,
            d: self.d + o.d,
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            v: self.v - o.v,
            d: self.d - o.d,
        }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self.v * o.v,
            d: self.d * o.v + self.v * o.d,
        }
    }
}

impl Mul<Dual> for f64 {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            v: self * o.v,
            d: self * o.d,
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual {
            v: -self.v,
            d: -self.d,
        }
    }
}

/// A plane vector of duals.
#[derive(Debug, Clone, Copy)]
struct V2(Dual, Dual);

impl V2 {
    fn zero() -> V2 {
        V2(Dual::constant(0.0), Dual::constant(0.0))
    }
    fn add(self, o: V2) -> V2 {
        V2(self.0 + o.0, self.1 + o.1)
    }
    fn scale(self, s: Dual) -> V2 {
        V2(s * self.0, s * self.1)
    }
    fn cross(self, o: V2) -> Dual {
        self.0 * o.1 - self.1 * o.0
    }
}

fn prefix(v: &[Dual]) -> Vec<Dual> {
    let mut acc = Dual::constant(0.0);
    v.iter()
        .map(|&x| {
            acc = acc + x;
            acc
        })
        .collect()
}

/// The reference RNEA (`verify::reference::rnea`, derivation there) over dual numbers.
fn rnea_dual(chain: &Chain, q: &[Dual], qd: &[Dual], qdd: &[Dual]) -> Vec<Dual> {
    let n = chain.joints();
    let (theta, omega, alpha) = (prefix(q), prefix(qd), prefix(qdd));
    let mut joint_acc = V2::zero();
    let mut centroid_acc = Vec::with_capacity(n);
    for (i, link) in chain.links().iter().enumerate() {
        let along = V2(theta[i].cos(), theta[i].sin());
        let across = V2(-theta[i].sin(), theta[i].cos());
        let per_length = across
            .scale(alpha[i])
            .add(along.scale(-(omega[i] * omega[i])));
        centroid_acc.push(joint_acc.add(per_length.scale(Dual::constant(link.centroid))));
        joint_acc = joint_acc.add(per_length.scale(Dual::constant(link.length)));
    }
    let mut tau = vec![Dual::constant(0.0); n];
    let mut f_next = V2::zero();
    let mut n_next = Dual::constant(0.0);
    for (i, link) in chain.links().iter().enumerate().rev() {
        let along = V2(theta[i].cos(), theta[i].sin());
        let f = f_next.add(centroid_acc[i].scale(Dual::constant(link.mass)));
        let moment = n_next
            + link.inertia * alpha[i]
            + link.centroid * along.cross(f)
            + (link.length - link.centroid) * along.cross(f_next);
        tau[i] = moment;
        f_next = f;
        n_next = moment;
    }
    tau
}

/// Which input the reference differentiates by.
#[derive(Clone, Copy)]
enum By {
    Angle,
    Rate,
}

/// ∂τ/∂q or ∂τ/∂q̇ of the reference RNEA at (q, q̇, q̈), column by column.
fn reference_jacobian(chain: &Chain, s: &State, by: By) -> DMatrix<f64> {
    let n = chain.joints();
    let mut out = DMatrix::zeros(n, n);
    for j in 0..n {
        let seed = |v: &[f64], on: bool| -> Vec<Dual> {
            v.iter()
                .enumerate()
                .map(|(k, &x)| Dual {
                    v: x,
                    d: if on && k == j { 1.0 } else { 0.0 },
                })
                .collect()
        };
        let (a, b) = match by {
            By::Angle => (true, false),
            By::Rate => (false, true),
        };
        let tau = rnea_dual(chain, &seed(&s.q, a), &seed(&s.qd, b), &seed(&s.qdd, false));
        for i in 0..n {
            out[(i, j)] = tau[i].d;
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// What is checked, as functions (so that a twin can substitute a wrong one).
// ---------------------------------------------------------------------------------------

/// (∂τ/∂q, ∂τ/∂q̇) at a state.
type Inverse<'a> = dyn Fn(&State) -> (DMatrix<f64>, DMatrix<f64>) + 'a;
/// (q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) at a state and torque.
type Forward<'a> =
    dyn Fn(&State, &[f64]) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) + 'a;

fn square(n: usize, v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(n, n, v)
}

fn inverse_of(
    model: &dyn Interface,
    hydro: bool,
) -> impl Fn(&State) -> (DMatrix<f64>, DMatrix<f64>) + '_ {
    move |s: &State| {
        let n = model.links();
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
        if hydro {
            model.inverse_dynamics_hydro_derivatives(&s.q, &s.qd, &s.qdd, &mut a, &mut b);
        } else {
            model.inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd, &mut a, &mut b);
        }
        (square(n, &a), square(n, &b))
    }
}

#[allow(clippy::type_complexity)]
fn forward_of(
    model: &dyn Interface,
    hydro: bool,
) -> impl Fn(&State, &[f64]) -> (DVector<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) + '_ {
    move |s: &State, tau: &[f64]| {
        let n = model.links();
        let mut qdd = vec![0.0; n];
        let (mut a, mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        if hydro {
            model.forward_dynamics_hydro_derivatives(
                &s.q, &s.qd, tau, &mut qdd, &mut a, &mut b, &mut c,
            );
        } else {
            model.forward_dynamics_derivatives(&s.q, &s.qd, tau, &mut qdd, &mut a, &mut b, &mut c);
        }
        (
            DVector::from_vec(qdd),
            square(n, &a),
            square(n, &b),
            square(n, &c),
        )
    }
}

/// Entrywise bound on ∂τ_i/∂q_j: |∂H_ik/∂q_j| ≤ s_ik and every q-derivative of c keeps c's
/// bound, so the torque bound of [`Scales`] in every column.
fn angle_bound(scales: &Scales, s: &State) -> DMatrix<f64> {
    let t = scales.torque(&s.qd(), &s.qdd());
    let n = t.len();
    DMatrix::from_fn(n, n, |i, _| t[i])
}

/// Entrywise bound on ∂c_i/∂q̇_j = Σ_k (h_ijk + h_ikj) q̇_k with |h_ijk| ≤ s_ij + ½ s_jk.
fn rate_bound(scales: &Scales, s: &State) -> DMatrix<f64> {
    let sc = &scales.inertia;
    let n = s.q.len();
    DMatrix::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| {
                (sc[(i, j)] + 0.5 * sc[(j, k)] + sc[(i, k)] + 0.5 * sc[(k, j)]) * s.qd[k].abs()
            })
            .sum()
    })
}

/// Check 1, rigid inverse dynamics: against the dual RNEA to `ROUND` of the bounds.
fn check_inverse_reference(chain: &Chain, s: &State, got: &Inverse<'_>) -> Result<(), String> {
    let scales = Scales::new(chain);
    // The dual RNEA's value part is the reference RNEA.
    let duals = |v: &[f64]| v.iter().map(|&x| Dual::constant(x)).collect::<Vec<_>>();
    let value = rnea_dual(chain, &duals(&s.q), &duals(&s.qd), &duals(&s.qdd));
    let reference =
        rnea::inverse_dynamics(chain, &s.q(), &s.qd(), &s.qdd()).map_err(|e| e.to_string())?;
    let t = scales.torque(&s.qd(), &s.qdd());
    for i in 0..value.len() {
        if (value[i].v - reference[i]).abs() > ROUND * t[i] {
            return Err(format!(
                "dual RNEA τ[{i}] = {} ≠ reference {}",
                value[i].v, reference[i]
            ));
        }
    }
    let (dq, dqd) = got(s);
    let (aq, ar) = (angle_bound(&scales, s), rate_bound(&scales, s));
    common::compare(
        "dtau_dq",
        &dq,
        &reference_jacobian(chain, s, By::Angle),
        &(aq * ROUND),
    )?;
    common::compare(
        "dtau_dqd",
        &dqd,
        &reference_jacobian(chain, s, By::Rate),
        &(ar * ROUND),
    )
}

/// Check 1, rigid forward dynamics: backward errors against the reference H and dual ∂τ.
fn check_forward_reference(
    chain: &Chain,
    s: &State,
    tau: &[f64],
    got: &Forward<'_>,
) -> Result<(), String> {
    const REL: f64 = 1e-10;
    let n = chain.joints();
    let h = crba::mass_matrix(chain, &s.q()).map_err(|e| e.to_string())?;
    let (qdd, dq, dqd, dtau) = got(s, tau);
    let at = State::new(&s.q, &s.qd, qdd.as_slice());
    let bias = rnea::bias_torque(chain, &s.q(), &s.qd()).map_err(|e| e.to_string())?;
    let tau_v = DVector::from_column_slice(tau);
    let habs = h.abs();
    let residual = &h * &qdd + &bias - &tau_v;
    let size = &habs * qdd.abs() + bias.abs() + tau_v.abs();
    common::compare_vectors(
        "H qdd + c − τ",
        &residual,
        &DVector::zeros(n),
        &(size * REL),
    )?;
    for (name, x, by) in [("dqdd_dq", &dq, By::Angle), ("dqdd_dqd", &dqd, By::Rate)] {
        let d = reference_jacobian(chain, &at, by);
        let residual = &h * x + &d;
        // An entry that cancels to zero (∂c/∂q̇ of one link) is computed from terms as large
        // as the matrix's largest: its rounding is bounded by that scale, not by its own.
        let size = &habs * x.abs() + d.abs();
        let size = size.add_scalar(size.max() + habs.max());
        common::compare(
            &format!("H {name} + dtau"),
            &residual,
            &DMatrix::zeros(n, n),
            &(size * REL),
        )?;
    }
    let residual = &h * &dtau - DMatrix::identity(n, n);
    let size = &habs * dtau.abs() + DMatrix::identity(n, n);
    common::compare(
        "H dqdd_dtau − I",
        &residual,
        &DMatrix::zeros(n, n),
        &(size * REL),
    )
}

/// Central difference of a vector function of one scalar, and its third-difference
/// estimate of |f'''| at step 8h.
fn central(f: &dyn Fn(f64) -> DVector<f64>, h: f64) -> (DVector<f64>, DVector<f64>) {
    let d = (f(h) - f(-h)) / (2.0 * h);
    let big = 8.0 * h;
    let third = (f(2.0 * big) - f(big) * 2.0 + f(-big) * 2.0 - f(-2.0 * big)) / (2.0 * big.powi(3));
    (d, third.abs())
}

fn with(v: &[f64], j: usize, t: f64) -> Vec<f64> {
    let mut v = v.to_vec();
    v[j] += t;
    v
}

/// Check 2, inverse dynamics (rigid or model D): central differences of the model's own τ.
fn check_inverse_differences(
    case: &Case,
    model: &dyn Interface,
    s: &State,
    hydro: bool,
    got: &Inverse<'_>,
) -> Result<(), String> {
    let n = model.links();
    let scales = Scales::new(&case.chain);
    // δ: the rounding of τ (and τ_D), ROUND of its terms' size.
    let mut size = scales.torque(&s.qd(), &s.qdd());
    if hydro {
        let (l, o, e) = {
            let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            model.hydro(&mut l, &mut o, &mut e);
            (square(n, &l), square(n, &o), square(n, &e))
        };
        size += l.abs() * s.qdd().abs()
            + o.abs() * s.qd().abs()
            + e.abs() * (s.q().abs().add_scalar(1.0));
    }
    let delta = &size * ROUND;
    let torque = |q: &[f64], qd: &[f64]| {
        let mut t = vec![0.0; n];
        if hydro {
            model.inverse_dynamics_hydro(q, qd, &s.qdd, &mut t);
        } else {
            model.inverse_dynamics(q, qd, &s.qdd, &mut t);
        }
        DVector::from_vec(t)
    };
    let (dq, dqd) = got(s);
    // In q: |f'''| ≤ the torque bound (the linear E q adds nothing); h balances h²/6 M3
    // against δ/h with δ/M3 = ROUND: h = (3 ROUND)^(1/3).
    let h = (3.0 * ROUND).cbrt();
    let m3 = scales.torque(&s.qd(), &s.qdd());
    for j in 0..n {
        let d = (torque(&with(&s.q, j, h), &s.qd) - torque(&with(&s.q, j, -h), &s.qd)) / (2.0 * h);
        let tol =
            m3.map(|m| h * h / 6.0 * m) + &delta / h + angle_bound(&scales, s).column(j) * ROUND;
        common::compare_vectors(
            &format!("dtau_dq[:, {j}]"),
            &dq.column(j).into_owned(),
            &d,
            &tol,
        )?;
    }
    // In q̇: τ is quadratic, f''' = 0, only rounding: δ/h with h = 0.1 rad/s.
    let h = 0.1;
    for j in 0..n {
        let d = (torque(&s.q, &with(&s.qd, j, h)) - torque(&s.q, &with(&s.qd, j, -h))) / (2.0 * h);
        let tol = &delta / h + rate_bound(&scales, s).column(j) * ROUND;
        common::compare_vectors(
            &format!("dtau_dqd[:, {j}]"),
            &dqd.column(j).into_owned(),
            &d,
            &tol,
        )?;
    }
    Ok(())
}

/// The condition number of a symmetric positive-definite matrix.
fn condition(m: &DMatrix<f64>) -> f64 {
    let eig = m.clone().symmetric_eigenvalues();
    eig.max() / eig.min()
}

/// Check 2, forward dynamics (rigid or model D): central differences of the model's own q̈
/// in q, q̇ and τ, with |f'''| estimated by the third difference (factor 4 kept on it).
fn check_forward_differences(
    model: &dyn Interface,
    s: &State,
    tau: &[f64],
    hydro: bool,
    got: &Forward<'_>,
) -> Result<(), String> {
    let n = model.links();
    let mut hm = vec![0.0; n * n];
    model.inertia(&s.q, &mut hm);
    let kappa = condition(&square(n, &hm));
    let fd = |q: &[f64], qd: &[f64], t: &[f64]| {
        let mut a = vec![0.0; n];
        if hydro {
            model.forward_dynamics_hydro(q, qd, t, &mut a);
        } else {
            model.forward_dynamics(q, qd, t, &mut a);
        }
        DVector::from_vec(a)
    };
    let (qdd, dq, dqd, dtau) = got(s, tau);
    let base = fd(&s.q, &s.qd, tau);
    let delta = 64.0 * n as f64 * EPS * kappa * base.amax().max(1.0);
    common::compare_vectors("qdd", &qdd, &base, &DVector::from_element(n, 2.0 * delta))?;
    let h = 1e-4;
    for (name, m, by) in [("dqdd_dq", &dq, By::Angle), ("dqdd_dqd", &dqd, By::Rate)] {
        for j in 0..n {
            let f = |t: f64| match by {
                By::Angle => fd(&with(&s.q, j, t), &s.qd, tau),
                By::Rate => fd(&s.q, &with(&s.qd, j, t), tau),
            };
            let (d, m3) = central(&f, h);
            let tol = m3.map(|m| 4.0 * h * h / 6.0 * m)
                + DVector::from_element(n, delta / h)
                + m.column(j).abs() * (64.0 * n as f64 * EPS * kappa);
            common::compare_vectors(
                &format!("{name}[:, {j}]"),
                &m.column(j).into_owned(),
                &d,
                &tol,
            )?;
        }
    }
    // In τ, q̈ is affine: f''' = 0 and only rounding, δ/h at h = 1e-2 (|τ|∞ + 1) N·m.
    let h = 1e-2 * (tau.iter().fold(0.0f64, |a, t| a.max(t.abs())) + 1.0);
    for j in 0..n {
        let d =
            (fd(&s.q, &s.qd, &with(tau, j, h)) - fd(&s.q, &s.qd, &with(tau, j, -h))) / (2.0 * h);
        let tol = DVector::from_element(n, delta / h)
            + dtau.column(j).abs() * (64.0 * n as f64 * EPS * kappa);
        common::compare_vectors(
            &format!("dqdd_dtau[:, {j}]"),
            &dtau.column(j).into_owned(),
            &d,
            &tol,
        )?;
    }
    Ok(())
}

fn torque_for(case: &Case, s: &State) -> Vec<f64> {
    // A torque of the size the state produces: τ = ID(q, q̇, q̈) of the reference.
    rnea::inverse_dynamics(&case.chain, &s.q(), &s.qd(), &s.qdd())
        .expect("valid state")
        .as_slice()
        .to_vec()
}

// ---------------------------------------------------------------------------------------
// A model of the reference alone, for the trait's default derivatives.
// ---------------------------------------------------------------------------------------

/// The reference chain in vacuo behind `dynamics::Dynamics`: inverse dynamics from the RNEA,
/// H from the CRBA, no water (Λ = Ω = E = 0), so its derivative methods are the trait's
/// defaults. Only what those defaults call is implemented.
struct ReferenceModel(Chain);

impl ReferenceModel {
    fn v(x: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(x)
    }
}

impl Interface for ReferenceModel {
    fn links(&self) -> usize {
        self.0.joints()
    }
    fn evaluator(&self) -> &str {
        "reference RNEA"
    }
    fn inertia(&self, q: &[f64], h: &mut [f64]) {
        let m = crba::mass_matrix(&self.0, &Self::v(q)).expect("valid q");
        let n = q.len();
        for i in 0..n {
            for j in 0..n {
                h[i * n + j] = m[(i, j)];
            }
        }
    }
    fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        c.copy_from_slice(
            rnea::bias_torque(&self.0, &Self::v(q), &Self::v(qd))
                .expect("valid")
                .as_slice(),
        );
    }
    fn coriolis_matrix(&self, _: &[f64], _: &[f64], _: &mut [f64]) {
        unreachable!("not used by the derivative defaults")
    }
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let t = rnea::inverse_dynamics(&self.0, &Self::v(q), &Self::v(qd), &Self::v(qdd))
            .expect("valid");
        tau.copy_from_slice(t.as_slice());
    }
    fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inverse_dynamics(q, qd, qdd, tau);
    }
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = q.len();
        let mut h = vec![0.0; n * n];
        self.inertia(q, &mut h);
        let mut c = vec![0.0; n];
        self.coriolis(q, qd, &mut c);
        let x = square(n, &h)
            .cholesky()
            .expect("H positive definite")
            .solve(&(Self::v(tau) - Self::v(&c)));
        qdd.copy_from_slice(x.as_slice());
    }
    fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        self.forward_dynamics(q, qd, tau, qdd);
    }
    fn forward_dynamics_linear(&self, _: &[f64], _: &[f64], _: &[f64], _: &mut [f64]) {
        unreachable!("not used by the derivative defaults")
    }
    fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
        lambda.fill(0.0);
        omega.fill(0.0);
        stiffness.fill(0.0);
    }
    fn mass_linear(&self, m: &mut [f64]) {
        self.inertia(&vec![0.0; self.links()], m);
    }
    fn state_space(&self, _: &mut [f64], _: &mut [f64]) {
        unreachable!("not used by the derivative defaults")
    }
}

fn well_conditioned(case: &Case, s: &State) -> bool {
    let h = crba::mass_matrix(&case.chain, &s.q()).expect("valid");
    condition(&h) <= 1e6
}

proptest! {
    #![proptest_config(verify::strategies::config(48))]

    /// The generated modules' rigid derivatives equal the dual RNEA's (1–8 links).
    #[test]
    fn generated_rigid_derivatives_match_the_dual_reference((case, s) in with_state(vacuum_case(1..=8))) {
        let model = case.model();
        let tau = torque_for(&case, &s);
        check_inverse_reference(&case.chain, &s, &inverse_of(&model, false)).map_err(TestCaseError::fail)?;
        check_forward_reference(&case.chain, &s, &tau, &forward_of(&model, false)).map_err(TestCaseError::fail)?;
    }

    /// The trait's default derivatives, on a model made of the reference RNEA alone, equal
    /// the dual RNEA's (1–10 links).
    #[test]
    fn default_derivatives_match_the_dual_reference((case, s) in with_state(vacuum_case(1..=10))) {
        let model = ReferenceModel(case.chain.clone());
        let tau = torque_for(&case, &s);
        check_inverse_reference(&case.chain, &s, &inverse_of(&model, false)).map_err(TestCaseError::fail)?;
        check_forward_reference(&case.chain, &s, &tau, &forward_of(&model, false)).map_err(TestCaseError::fail)?;
    }

    /// The generated modules' derivatives, rigid and with the EBT, equal central differences
    /// of their own dynamics within the bound of the module documentation.
    #[test]
    fn generated_derivatives_match_central_differences((case, s) in with_state(hydro_case(1..=8))) {
        let model = case.model();
        for hydro in [false, true] {
            check_inverse_differences(&case, &model, &s, hydro, &inverse_of(&model, hydro)).map_err(TestCaseError::fail)?;
        }
        if well_conditioned(&case, &s) {
            let tau = torque_for(&case, &s);
            for hydro in [false, true] {
                check_forward_differences(&model, &s, &tau, hydro, &forward_of(&model, hydro)).map_err(TestCaseError::fail)?;
            }
        }
    }
}

/// The VCUUV module at a swimming state: both checks, rigid and with the EBT.
#[test]
fn vcuuv_derivatives() {
    let case = Case::vcuuv();
    let s = State::new(
        &[0.1, -0.2, 0.3, 0.15],
        &[0.5, -1.0, 0.8, 1.2],
        &[2.0, -3.0, 1.0, 4.0],
    );
    let tau = torque_for(&case, &s);
    check_inverse_reference(&case.chain, &s, &inverse_of(&VCUUV, false)).unwrap();
    check_forward_reference(&case.chain, &s, &tau, &forward_of(&VCUUV, false)).unwrap();
    for hydro in [false, true] {
        check_inverse_differences(&case, &VCUUV, &s, hydro, &inverse_of(&VCUUV, hydro)).unwrap();
        check_forward_differences(&VCUUV, &s, &tau, hydro, &forward_of(&VCUUV, hydro)).unwrap();
    }
}

// ---------------------------------------------------------------------------------------
// Twins: each check rejects a derivative with one term dropped.
// ---------------------------------------------------------------------------------------

fn twin_case() -> (Case, State) {
    let case = Case::vcuuv();
    let s = State::new(
        &[0.4, -0.3, 0.5, 0.2],
        &[0.9, -1.3, 1.1, 0.7],
        &[3.0, -2.0, 5.0, 1.5],
    );
    (case, s)
}

/// ∂τ/∂q without the ∂H/∂q q̈ term (taken at q̈ = 0) fails both inverse checks.
#[test]
fn twin_inverse_without_the_inertial_term_fails() {
    let (case, s) = twin_case();
    let right = inverse_of(&VCUUV, false);
    let wrong = |st: &State| right(&State::new(&st.q, &st.qd, &vec![0.0; st.q.len()]));
    common::assert_rejects(
        "dual reference",
        check_inverse_reference(&case.chain, &s, &wrong),
        "dtau_dq",
    );
    common::assert_rejects(
        "central differences",
        check_inverse_differences(&case, &VCUUV, &s, false, &wrong),
        "dtau_dq",
    );
}

/// ∂τ_D/∂q without E (the rigid derivative in its place) fails the central differences of
/// τ_D.
#[test]
fn twin_hydro_without_stiffness_fails() {
    let (case, s) = twin_case();
    let rigid = inverse_of(&VCUUV, false);
    let hydro = inverse_of(&VCUUV, true);
    let wrong = |st: &State| (rigid(st).0, hydro(st).1);
    common::assert_rejects(
        "central differences",
        check_inverse_differences(&case, &VCUUV, &s, true, &wrong),
        "dtau_dq",
    );
}

/// ∂q̈/∂q̇ with its sign lost (+H⁻¹ ∂τ/∂q̇), and ∂q̈/∂q taken at q̈ = 0 (the ∂H/∂q q̈ term
/// dropped), fail both forward checks.
#[test]
fn twin_forward_with_a_term_dropped_fails() {
    let (case, s) = twin_case();
    let tau = torque_for(&case, &s);
    let right = forward_of(&VCUUV, false);
    let sign = |st: &State, t: &[f64]| {
        let (a, b, c, d) = right(st, t);
        (a, b, -c, d)
    };
    common::assert_rejects(
        "dual reference",
        check_forward_reference(&case.chain, &s, &tau, &sign),
        "dqdd_dqd",
    );
    common::assert_rejects(
        "central differences",
        check_forward_differences(&VCUUV, &s, &tau, false, &sign),
        "dqdd_dqd",
    );
    let inertial = |st: &State, t: &[f64]| {
        let (a, _, c, d) = right(st, t);
        let n = st.q.len();
        let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        VCUUV.inverse_dynamics_derivatives(&st.q, &st.qd, &vec![0.0; n], &mut dq, &mut dqd);
        (a, -&d * square(n, &dq), c, d)
    };
    common::assert_rejects(
        "dual reference",
        check_forward_reference(&case.chain, &s, &tau, &inertial),
        "dqdd_dq",
    );
    common::assert_rejects(
        "central differences",
        check_forward_differences(&VCUUV, &s, &tau, false, &inertial),
        "dqdd_dq",
    );
}
