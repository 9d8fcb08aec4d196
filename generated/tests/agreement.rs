//! Every generated function agrees with numeric evaluation of the symbolic
//! expressions at random states, in both parameter modes, to 1e-12 relative to the
//! size of the quantity (the symbolic evaluator sums the canonical series term by
//! term; the generated code uses the absolute-angle form, recurrences and suffix
//! sums, so the two round differently but both are backward stable: differences are
//! a few hundred ulps of the largest term at most).

use dynamics::{Dynamics, Link, Moments};
use generated::Precompiled;
use models::{Parameters, SymbolicChain};
use nalgebra::DMatrix;
use proptest::prelude::*;

const REL: f64 = 1e-12;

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

/// Every function of `model` against the reference evaluator `r` at one state.
fn check(model: &dyn Dynamics, r: &SymbolicChain, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = q.len();
    let both = |f: &dyn Fn(&dyn Dynamics, &mut [f64]), len: usize| {
        let (mut got, mut want) = (vec![0.0; len], vec![0.0; len]);
        f(model, &mut got);
        f(r, &mut want);
        (got, want)
    };
    let (h, h_ref) = both(&|m, o| m.inertia(q, o), n * n);
    close(&h, &h_ref, "H");
    let (c, c_ref) = both(&|m, o| m.coriolis(q, qd, o), n);
    close(&c, &c_ref, "c");
    // The combined function is the same arithmetic on one shared trig table.
    let (mut h2, mut c2) = (vec![0.0; n * n], vec![0.0; n]);
    model.inertia_and_coriolis(q, qd, &mut h2, &mut c2);
    close(&h2, &h, "inertia_and_coriolis.H");
    close(&c2, &c, "inertia_and_coriolis.c");
    let (cm, cm_ref) = both(&|m, o| m.coriolis_matrix(q, qd, o), n * n);
    close(&cm, &cm_ref, "C");
    let (tau, tau_ref) = both(&|m, o| m.inverse_dynamics(q, qd, qdd, o), n);
    close(&tau, &tau_ref, "tau");
    let (tau_h, tau_h_ref) = both(&|m, o| m.inverse_dynamics_hydro(q, qd, qdd, o), n);
    close(&tau_h, &tau_h_ref, "tau_hydro");
    let (hydro, hydro_ref) = both(
        &|m, o| {
            let (l, rest) = o.split_at_mut(n * n);
            let (w, e) = rest.split_at_mut(n * n);
            m.hydro(l, w, e)
        },
        3 * n * n,
    );
    close(&hydro, &hydro_ref, "Lambda, Omega, E");
    let (m, m_ref) = both(&|m, o| m.mass_linear(o), n * n);
    close(&m, &m_ref, "M");
    let (ab, ab_ref) = both(
        &|m, o| {
            let (a, b) = o.split_at_mut(4 * n * n);
            m.state_space(a, b)
        },
        6 * n * n,
    );
    // A and B pass through M⁻¹: as accurate as M's conditioning allows.
    close_to(&ab, &ab_ref, "A, B", solve_tolerance(&m_ref, n));
    // Forward dynamics: a solve is only as accurate as H's conditioning allows
    // (backward-stable solvers differ by up to ~n·ε·κ(H) relative), so the bound is
    // max(1e-12, 64 ε κ(H)).
    let rel_solve = solve_tolerance(&h_ref, n);
    let (fd, fd_ref) = both(&|m, o| m.forward_dynamics(q, qd, &tau_ref, o), n);
    close_to(&fd, qdd, "forward_dynamics(inverse_dynamics)", rel_solve);
    close_to(&fd, &fd_ref, "forward_dynamics", rel_solve);
    let mut hl = h_ref.clone();
    for (x, l) in hl.iter_mut().zip(&hydro_ref[..n * n]) {
        *x += l;
    }
    let rel_hydro = solve_tolerance(&hl, n);
    let (fdh, fdh_ref) = both(&|m, o| m.forward_dynamics_hydro(q, qd, &tau_h_ref, o), n);
    close_to(
        &fdh,
        qdd,
        "forward_dynamics_hydro(inverse_dynamics_hydro)",
        rel_hydro,
    );
    close_to(&fdh, &fdh_ref, "forward_dynamics_hydro", rel_hydro);
    let (fdl, fdl_ref) = both(&|m, o| m.forward_dynamics_linear(q, qd, &tau_ref, o), n);
    close_to(
        &fdl,
        &fdl_ref,
        "forward_dynamics_linear",
        solve_tolerance(&m_ref, n),
    );
}

/// max(1e-12, 64 ε κ(X)) for the symmetric positive definite N × N matrix `x`.
fn solve_tolerance(x: &[f64], n: usize) -> f64 {
    let eig = DMatrix::from_row_slice(n, n, x).symmetric_eigenvalues();
    REL.max(64.0 * f64::EPSILON * eig.max() / eig.min())
}

fn link() -> impl Strategy<Value = Link> {
    (0.1..30.0f64, 0.001..0.5f64, 0.05..0.5f64, 0.0..1.0f64).prop_map(
        |(mass, inertia, length, f)| Link {
            mass,
            inertia,
            length,
            centroid: f * length,
            lateral_centroid: 0.0,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(48, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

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
        let mom: Vec<Moments> = links
            .iter()
            .zip(&ends)
            .map(|(l, &(a, e))| {
                let (len, b) = (l.length, (e - a) / l.length);
                Moments::from_array([a * len + b * len.powi(2) / 2.0, a * len.powi(2) / 2.0 + b * len.powi(3) / 3.0, a * len.powi(3) / 3.0 + b * len.powi(4) / 4.0, a, e])
            })
            .collect();
        let model = Precompiled::runtime(&links, &mom, speed).unwrap();
        let r = SymbolicChain::new(&Parameters::try_new(links.clone(), mom.clone(), speed).unwrap()).unwrap();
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
        let p = Parameters::from_vehicle(&v);
        let r = SymbolicChain::new(&p).unwrap();
        let q: Vec<f64> = seed.iter().map(|s| s.0).collect();
        let qd: Vec<f64> = seed.iter().map(|s| s.1).collect();
        let qdd: Vec<f64> = seed.iter().map(|s| s.2).collect();
        check(&generated::vcuuv::Model, &r, &q, &qd, &qdd);
        // The run-time module with the VCUUV's numbers gives the same results.
        check(&Precompiled::runtime(p.links(), p.moments(), p.speed()).unwrap(), &r, &q, &qd, &qdd);
    }
}

/// An emitted run-time module refuses a link whose centroid lies off its line, which its
/// derivation does not carry, naming the link and the value; the same links with the
/// centroid on the line (the twin) are accepted.
#[test]
fn runtime_params_refuse_an_off_line_centroid() {
    let mut links = [Link {
        mass: 2.0,
        inertia: 0.05,
        length: 0.3,
        centroid: 0.12,
        lateral_centroid: 0.0,
    }; 3];
    let moments = [Moments {
        m0: 1.0,
        m1: 0.15,
        m2: 0.03,
        start: 3.0,
        end: 3.5,
    }; 3];
    assert!(generated::chain3::Params::new(&links, &moments, 0.5).is_ok());
    links[1].lateral_centroid = 0.01;
    let err = generated::chain3::Params::new(&links, &moments, 0.5).unwrap_err();
    assert_eq!(
        err,
        dynamics::ParamsError::OffLineCentroid {
            link: 1,
            value: 0.01
        }
    );
    assert!(
        err.to_string()
            .starts_with("link 2: lateral_centroid = 0.01 m"),
        "{err}"
    );
}
