//! Every generated function agrees with numeric evaluation of the symbolic
//! expressions at random states, in both parameter modes, to 1e-12 relative to the
//! size of the quantity (the symbolic evaluator sums the canonical series term by
//! term; the generated code uses the absolute-angle form, recurrences and suffix
//! sums, so the two round differently but both are backward stable: differences are
//! a few hundred ulps of the largest term at most).

use generated::{LinkParams, Model};
use nalgebra::DMatrix;
use proptest::prelude::*;
use std::collections::HashMap;
use symbolic::mechanics::chain::{Chain, LinkValues};
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::lagrange::Dynamics;
use symbolic::{Matrix, Series, Symbol};

const REL: f64 = 1e-12;

struct Reference {
    dynamics: Dynamics,
    hydro: Hydrodynamics,
    values: HashMap<Symbol, f64>,
}

impl Reference {
    fn new(links: &[LinkParams], moments: &[[f64; 5]], speed: f64) -> Reference {
        let n = links.len();
        let chain = Chain::new(n).unwrap();
        let dynamics = Dynamics::derive(&chain);
        let hydro = Hydrodynamics::derive(&chain);
        let lv: Vec<LinkValues> = links
            .iter()
            .map(|l| LinkValues {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
            })
            .collect();
        let mut values = chain.bindings(&lv);
        values.extend(hydro.bindings(moments, speed));
        Reference {
            dynamics,
            hydro,
            values,
        }
    }

    fn eval(&self, s: &Series, q: &[f64], qd: &[f64], qdd: &[f64]) -> f64 {
        let c = &self.dynamics.chain;
        let h = &self.hydro.symbols;
        s.eval(q, &|x| {
            if let Some(j) = c.rate.iter().position(|&r| r == x) {
                qd[j]
            } else if let Some(j) = c.accel.iter().position(|&r| r == x) {
                qdd[j]
            } else if let Some(j) = h.angle.iter().position(|&r| r == x) {
                q[j]
            } else {
                self.values[&x]
            }
        })
    }

    fn mat(&self, m: &Matrix<Series>, q: &[f64], qd: &[f64]) -> Vec<f64> {
        m.iter()
            .map(|e| self.eval(e, q, qd, &vec![0.0; q.len()]))
            .collect()
    }
}

#[track_caller]
fn close(got: &[f64], want: &[f64], what: &str) {
    close_to(got, want, what, REL);
}

#[track_caller]
fn close_to(got: &[f64], want: &[f64], what: &str, rel: f64) {
    assert_eq!(got.len(), want.len());
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= rel * scale,
            "{what}[{i}]: generated {g:e}, symbolic {w:e} (scale {scale:e})"
        );
    }
}

fn check(model: &Model, r: &Reference, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = q.len();
    let zero = vec![0.0; n];
    let mut h = vec![0.0; n * n];
    model.inertia(q, &mut h);
    close(&h, &r.mat(&r.dynamics.inertia, q, qd), "H");
    let mut c = vec![0.0; n];
    model.coriolis(q, qd, &mut c);
    let c_ref: Vec<f64> = r
        .dynamics
        .coriolis
        .iter()
        .map(|e| r.eval(e, q, qd, &zero))
        .collect();
    close(&c, &c_ref, "c");
    // The combined function is the same arithmetic on one shared trig table.
    let (mut h2, mut c2) = (vec![0.0; n * n], vec![0.0; n]);
    model.inertia_and_coriolis(q, qd, &mut h2, &mut c2);
    close(&h2, &h, "inertia_and_coriolis.H");
    close(&c2, &c, "inertia_and_coriolis.c");
    let mut cm = vec![0.0; n * n];
    model.coriolis_matrix(q, qd, &mut cm);
    close(&cm, &r.mat(&r.dynamics.coriolis_matrix, q, qd), "C");
    let mut tau = vec![0.0; n];
    model.inverse_dynamics(q, qd, qdd, &mut tau);
    let tau_ref: Vec<f64> = r
        .dynamics
        .torque
        .iter()
        .map(|e| r.eval(e, q, qd, qdd))
        .collect();
    close(&tau, &tau_ref, "tau");
    let mut tau_h = vec![0.0; n];
    model.inverse_dynamics_hydro(q, qd, qdd, &mut tau_h);
    let hyd_ref: Vec<f64> = (0..n)
        .map(|i| tau_ref[i] + r.eval(&r.hydro.torque[i], q, qd, qdd))
        .collect();
    close(&tau_h, &hyd_ref, "tau_hydro");
    let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    model.hydro(&mut l, &mut o, &mut e);
    close(&l, &r.mat(&r.hydro.lambda, q, qd), "Lambda");
    close(&o, &r.mat(&r.hydro.omega, q, qd), "Omega");
    close(&e, &r.mat(&r.hydro.stiffness, q, qd), "E");
    // M = Λ + H(0).
    let h0 = r.mat(
        &r.dynamics.inertia.map(|s| s.at_zero_angles()),
        &zero,
        &zero,
    );
    let m_ref: Vec<f64> = (0..n * n)
        .map(|k| h0[k] + r.mat(&r.hydro.lambda, q, qd)[k])
        .collect();
    let mut m = vec![0.0; n * n];
    model.mass_linear(&mut m);
    close(&m, &m_ref, "M");
    // Forward dynamics: the reference solves H q̈ = τ − c with nalgebra's LU. A solve
    // is only as accurate as H's conditioning allows (backward-stable solvers differ by
    // up to ~n·ε·κ(H) relative), so the bound is max(1e-12, 64 ε κ(H)).
    let hm = DMatrix::from_row_slice(n, n, &r.mat(&r.dynamics.inertia, q, qd));
    let eig = hm.clone().symmetric_eigenvalues();
    let kappa = eig.max() / eig.min();
    let rel_solve = REL.max(64.0 * f64::EPSILON * kappa);
    let rhs = nalgebra::DVector::from_iterator(n, (0..n).map(|i| tau_ref[i] - c_ref[i]));
    let want = hm.lu().solve(&rhs).unwrap();
    let mut got = vec![0.0; n];
    model.forward_dynamics(q, qd, &tau_ref, &mut got);
    close_to(&got, qdd, "forward_dynamics(inverse_dynamics)", rel_solve);
    close_to(&got, want.as_slice(), "forward_dynamics", rel_solve);
}

fn link() -> impl Strategy<Value = LinkParams> {
    (0.1..30.0f64, 0.001..0.5f64, 0.05..0.5f64, 0.0..1.0f64).prop_map(
        |(mass, inertia, length, f)| LinkParams {
            mass,
            inertia,
            length,
            centroid: f * length,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn runtime_modules_agree_with_the_symbolic_expressions(
        links in prop::collection::vec(link(), 1..=8),
        seed in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 8),
        ends in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 8),
        speed in 0.0..2.0f64,
    ) {
        let n = links.len();
        // Moments of a physical added mass, linear along each link: m_a(x) = a + b x with
        // m_a(0) = a, m_a(l) = a + b l (random independent moments need not give a
        // positive definite Λ).
        let mom: Vec<[f64; 5]> = links
            .iter()
            .zip(&ends)
            .map(|(l, &(a, e))| {
                let (len, b) = (l.length, (e - a) / l.length);
                [a * len + b * len.powi(2) / 2.0, a * len.powi(2) / 2.0 + b * len.powi(3) / 3.0, a * len.powi(3) / 3.0 + b * len.powi(4) / 4.0, a, e]
            })
            .collect();
        let model = Model::runtime(&links, &mom, speed).unwrap();
        let r = Reference::new(&links, &mom, speed);
        let q: Vec<f64> = seed[..n].iter().map(|s| s.0).collect();
        let qd: Vec<f64> = seed[..n].iter().map(|s| s.1).collect();
        let qdd: Vec<f64> = seed[..n].iter().map(|s| s.2).collect();
        check(&model, &r, &q, &qd, &qdd);
    }

    #[test]
    fn baked_vcuuv_agrees_with_the_symbolic_expressions(
        seed in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 4),
    ) {
        let v = geometry::Vehicle::vcuuv();
        let links: Vec<LinkParams> = v.links.iter().map(|l| LinkParams { mass: l.mass, inertia: l.inertia, length: l.length, centroid: l.centroid }).collect();
        let mom: Vec<[f64; 5]> = v.link_moments().iter().map(|m| [m.m0, m.m1, m.m2, m.start, m.end]).collect();
        let r = Reference::new(&links, &mom, v.gait.speed);
        let q: Vec<f64> = seed.iter().map(|s| s.0).collect();
        let qd: Vec<f64> = seed.iter().map(|s| s.1).collect();
        let qdd: Vec<f64> = seed.iter().map(|s| s.2).collect();
        check(&Model::Vcuuv, &r, &q, &qd, &qdd);
        // The run-time module with the VCUUV's numbers gives the same results.
        check(&Model::runtime(&links, &mom, v.gait.speed).unwrap(), &r, &q, &qd, &qdd);
    }
}
