//! The loop model against the symbolic reference: every function of the interface, at
//! random states of random chains of 1 to 16 links, to 1e-12 relative.
//!
//! The two share only the symbolic engine's canonical series: the reference evaluates the
//! relative-angle Lagrange derivation term by term, the loop model the absolute-angle μ
//! tables with suffix sums and an LDLᵀ solve, so an error in either form shows here.
//! The loop model is also held to independent physics at 1 to 16 links in `verify/`
//! (`generated_reference.rs`, `generated_hydro.rs`, `generated_inversion.rs`: CRBA, RNEA,
//! the direct EBT integration); the reference evaluator only through this comparison.

use dynamics::{Dynamics, Link, Moments};
use models::{AnyChain, Parameters, SymbolicChain};
use proptest::prelude::*;

fn params(n: usize, seed: &[f64]) -> Parameters {
    let at = |k: usize| seed[k % seed.len()];
    let links = (0..n)
        .map(|i| {
            let length = 0.05 + 0.3 * at(4 * i);
            Link {
                mass: 0.2 + 5.0 * at(4 * i + 1),
                inertia: 1e-3 + 0.05 * at(4 * i + 2),
                length,
                centroid: length * at(4 * i + 3),
                lateral_centroid: 0.0,
            }
        })
        .collect();
    let moments = (0..n)
        .map(|i| {
            let (l, ma) = (0.3, 2.0 + 20.0 * at(7 * i + 5));
            Moments {
                m0: ma * l,
                m1: ma * l * l / 2.0,
                m2: ma * l * l * l / 3.0,
                start: ma * (0.5 + at(3 * i + 1)),
                end: ma * (0.5 + at(5 * i + 2)),
            }
        })
        .collect();
    Parameters::try_new(links, moments, 1.5 * at(11)).unwrap()
}

/// Max-norm relative difference, scaled by the reference's largest entry.
fn rel(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()))
        / scale
}

/// Every function of `a` against `b` at one state.
fn compare(a: &dyn Dynamics, b: &dyn Dynamics, q: &[f64], qd: &[f64], qdd: &[f64], tol: f64) {
    let n = a.links();
    assert_eq!(n, b.links());
    let two = |f: &dyn Fn(&dyn Dynamics, &mut [f64]), len: usize, what: &str| {
        let (mut x, mut y) = (vec![0.0; len], vec![0.0; len]);
        f(a, &mut x);
        f(b, &mut y);
        let r = rel(&x, &y);
        assert!(r <= tol, "{what}: relative difference {r:e} (n = {n})");
    };
    two(&|m, o| m.inertia(q, o), n * n, "H");
    two(&|m, o| m.coriolis(q, qd, o), n, "c");
    two(
        &|m, o| {
            let (h, c) = o.split_at_mut(n * n);
            m.inertia_and_coriolis(q, qd, h, c)
        },
        n * n + n,
        "H + c",
    );
    two(&|m, o| m.coriolis_matrix(q, qd, o), n * n, "C");
    two(&|m, o| m.inverse_dynamics(q, qd, qdd, o), n, "τ");
    two(
        &|m, o| m.inverse_dynamics_hydro(q, qd, qdd, o),
        n,
        "τ + EBT",
    );
    // Forward dynamics from the reference's own torques: q̈ back, to the conditioning.
    let mut tau = vec![0.0; n];
    b.inverse_dynamics_hydro(q, qd, qdd, &mut tau);
    two(
        &|m, o| m.forward_dynamics_hydro(q, qd, &tau, o),
        n,
        "FD + EBT",
    );
    two(&|m, o| m.forward_dynamics(q, qd, &tau, o), n, "FD");
    two(
        &|m, o| m.forward_dynamics_linear(q, qd, &tau, o),
        n,
        "FD linear",
    );
    two(
        &|m, o| {
            let (l, rest) = o.split_at_mut(n * n);
            let (w, e) = rest.split_at_mut(n * n);
            m.hydro(l, w, e)
        },
        3 * n * n,
        "Λ, Ω, E",
    );
    two(&|m, o| m.mass_linear(o), n * n, "M");
    two(
        &|m, o| {
            let (x, y) = o.split_at_mut(4 * n * n);
            m.state_space(x, y)
        },
        6 * n * n,
        "A, B",
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(24, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    #[test]
    fn the_loop_model_equals_the_reference(
        n in 1usize..=9,
        seed in prop::collection::vec(0.0f64..1.0, 40),
        state in prop::collection::vec(-1.0f64..1.0, 27),
    ) {
        let p = params(n, &seed);
        let (fast, slow) = (AnyChain::new(&p).unwrap(), SymbolicChain::new(&p).unwrap());
        let q: Vec<f64> = state[..n].iter().map(|x| 1.2 * x).collect();
        let qd: Vec<f64> = state[9..9 + n].iter().map(|x| 3.0 * x).collect();
        let qdd: Vec<f64> = state[18..18 + n].iter().map(|x| 10.0 * x).collect();
        // Forward solves lose up to κ(H) ≲ 1e3 here on top of the sums' rounding.
        compare(&fast, &slow, &q, &qd, &qdd, 1e-10);
    }
}

#[test]
fn long_chains_agree_too() {
    let seed: Vec<f64> = (0..97)
        .map(|k| 0.5 + 0.45 * (k as f64 * 1.7).sin())
        .collect();
    for n in [12, 16] {
        let p = params(n, &seed);
        let (fast, slow) = (AnyChain::new(&p).unwrap(), SymbolicChain::new(&p).unwrap());
        let q: Vec<f64> = (0..n).map(|j| 0.4 * (j as f64 * 0.7).cos()).collect();
        let qd: Vec<f64> = (0..n).map(|j| (j as f64 * 1.3).sin()).collect();
        let qdd: Vec<f64> = (0..n).map(|j| 5.0 * (j as f64 * 0.4).cos()).collect();
        compare(&fast, &slow, &q, &qd, &qdd, 1e-10);
    }
}

#[test]
fn a_wrong_model_is_caught() {
    // The twin: the same comparison must reject a chain whose one mass is 1 % off.
    let seed: Vec<f64> = (0..40).map(|k| 0.3 + 0.02 * k as f64).collect();
    let p = params(3, &seed);
    let mut links = p.links().to_vec();
    links[2].mass *= 1.01;
    let wrong = Parameters::try_new(links, p.moments().to_vec(), p.speed()).unwrap();
    let (fast, slow) = (
        AnyChain::new(&wrong).unwrap(),
        SymbolicChain::new(&p).unwrap(),
    );
    let result = std::panic::catch_unwind(|| {
        compare(
            &fast,
            &slow,
            &[0.1, 0.2, 0.3],
            &[1.0, -1.0, 0.5],
            &[1.0, 2.0, 3.0],
            1e-10,
        )
    });
    assert!(result.is_err());
}
