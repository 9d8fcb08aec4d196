//! The derivatives of the dynamics (docs/model.md §15) three ways: the loop model's analytic
//! absolute-angle form, the symbolic reference's differentiated Poisson series, and the
//! `dynamics::derivatives` identities (the trait's defaults) applied to the loop model's own
//! inverse dynamics, at random states of random chains of 1 to 12 links, to 1e-10 relative.
//! (All three against independent physics: `verify/tests/derivatives.rs`.)
//!
//! The three share no derivative code: the analytic form differentiates the μ tables by hand,
//! the reference differentiates the relative-angle series term by term, the identities take
//! two evaluations of τ per column. Each entry is a sum of products bounded by the largest
//! entry; 1e-10 relative (4.5e5 ε) covers the few-hundred-ulp sums of 12 links and the
//! forward solves' loss of κ(H) ≲ 1e3 on these chains.

use dynamics::{Dynamics, Link, Moments, derivatives};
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

/// (∂τ/∂q, ∂τ/∂q̇) and (q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ), rigid and model D, in one vector.
type Eval<'a> = dyn Fn(&[f64], &[f64], &[f64], &[f64]) -> Vec<f64> + 'a;

fn through_trait(m: &dyn Dynamics) -> impl Fn(&[f64], &[f64], &[f64], &[f64]) -> Vec<f64> + '_ {
    move |q, qd, qdd, tau| {
        let n = m.links();
        let mut out = vec![0.0; 2 * (2 * n * n) + 2 * (n + 3 * n * n)];
        let (inv, fwd) = out.split_at_mut(4 * n * n);
        let (a, rest) = inv.split_at_mut(n * n);
        let (b, rest) = rest.split_at_mut(n * n);
        let (c, d) = rest.split_at_mut(n * n);
        m.inverse_dynamics_derivatives(q, qd, qdd, a, b);
        m.inverse_dynamics_hydro_derivatives(q, qd, qdd, c, d);
        let (rigid, hydro) = fwd.split_at_mut(n + 3 * n * n);
        for (k, part) in [rigid, hydro].into_iter().enumerate() {
            let (x, rest) = part.split_at_mut(n);
            let (p, rest) = rest.split_at_mut(n * n);
            let (r, s) = rest.split_at_mut(n * n);
            if k == 0 {
                m.forward_dynamics_derivatives(q, qd, tau, x, p, r, s);
            } else {
                m.forward_dynamics_hydro_derivatives(q, qd, tau, x, p, r, s);
            }
        }
        out
    }
}

/// The identities of `dynamics::derivatives` on `m`'s own inverse dynamics.
fn by_identities(m: &AnyChain) -> impl Fn(&[f64], &[f64], &[f64], &[f64]) -> Vec<f64> + '_ {
    move |q, qd, qdd, _tau| {
        let n = m.links();
        let mut s = vec![0.0; derivatives::scratch_len(n)];
        let mut out = vec![0.0; 4 * n * n];
        let (inv, hyd) = out.split_at_mut(2 * n * n);
        let (a, b) = inv.split_at_mut(n * n);
        derivatives::inverse_dynamics_derivatives(m, q, qd, qdd, a, b, &mut s);
        let (c, d) = hyd.split_at_mut(n * n);
        derivatives::inverse_dynamics_hydro_derivatives(m, q, qd, qdd, c, d, &mut s);
        out
    }
}

fn agree(what: &str, a: &Eval<'_>, b: &Eval<'_>, q: &[f64], qd: &[f64], qdd: &[f64], tau: &[f64]) {
    let (x, y) = (a(q, qd, qdd, tau), b(q, qd, qdd, tau));
    assert_eq!(x.len(), y.len());
    let r = rel(&x, &y);
    assert!(
        r <= 1e-10,
        "{what}: relative difference {r:e} (n = {})",
        q.len()
    );
}

fn check(n: usize, seed: &[f64], state: &[f64]) {
    let p = params(n, seed);
    let (fast, slow) = (AnyChain::new(&p).unwrap(), SymbolicChain::new(&p).unwrap());
    let at = |k: usize, s: f64| -> Vec<f64> {
        (0..n)
            .map(|j| s * state[(k * 16 + j) % state.len()])
            .collect()
    };
    let (q, qd, qdd) = (at(0, 1.2), at(1, 3.0), at(2, 10.0));
    let mut tau = vec![0.0; n];
    slow.inverse_dynamics(&q, &qd, &qdd, &mut tau);
    agree(
        "loop model vs symbolic",
        &through_trait(&fast),
        &through_trait(&slow),
        &q,
        &qd,
        &qdd,
        &tau,
    );
    let analytic = through_trait(&fast);
    let inverse_only = |q: &[f64], qd: &[f64], qdd: &[f64], t: &[f64]| {
        analytic(q, qd, qdd, t)[..4 * n * n].to_vec()
    };
    agree(
        "loop model vs identities",
        &inverse_only,
        &by_identities(&fast),
        &q,
        &qd,
        &qdd,
        &tau,
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(24, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    #[test]
    fn three_derivations_agree(
        n in 1usize..=10,
        seed in prop::collection::vec(0.0f64..1.0, 40),
        state in prop::collection::vec(-1.0f64..1.0, 48),
    ) {
        check(n, &seed, &state);
    }
}

#[test]
fn long_chains_agree_too() {
    let seed: Vec<f64> = (0..97)
        .map(|k| 0.5 + 0.45 * (k as f64 * 1.7).sin())
        .collect();
    let state: Vec<f64> = (0..48).map(|k| (k as f64 * 0.77).sin()).collect();
    check(12, &seed, &state);
}

/// At the straight tail at rest with τ = 0 the model-D derivatives are the linear model's
/// state space: ∂q̈/∂q = −M⁻¹E, ∂q̈/∂q̇ = −M⁻¹Ω, ∂q̈/∂τ = M⁻¹ (the lower rows of A and B).
#[test]
fn at_rest_the_hydro_derivatives_are_the_state_space() {
    let seed: Vec<f64> = (0..40).map(|k| 0.3 + 0.015 * k as f64).collect();
    for n in [1, 3, 5] {
        let m = AnyChain::new(&params(n, &seed)).unwrap();
        let z = vec![0.0; n];
        let (mut x, mut p, mut r, mut s) = (
            vec![0.0; n],
            vec![0.0; n * n],
            vec![0.0; n * n],
            vec![0.0; n * n],
        );
        m.forward_dynamics_hydro_derivatives(&z, &z, &z, &mut x, &mut p, &mut r, &mut s);
        let (mut a, mut b) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * n]);
        m.state_space(&mut a, &mut b);
        let lower = |from: usize| -> Vec<f64> {
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| a[(n + i) * 2 * n + from + j])
                .collect()
        };
        assert!(rel(&p, &lower(0)) < 1e-12, "∂q̈/∂q vs −M⁻¹E");
        assert!(rel(&r, &lower(n)) < 1e-12, "∂q̈/∂q̇ vs −M⁻¹Ω");
        let bl: Vec<f64> = b[n * n..].to_vec();
        assert!(rel(&s, &bl) < 1e-12, "∂q̈/∂τ vs M⁻¹");
        assert!(x.iter().all(|v| *v == 0.0));
    }
}

/// The twin: the comparison rejects a derivative of a chain with one mass 1 % off.
#[test]
fn a_wrong_model_is_caught() {
    let seed: Vec<f64> = (0..40).map(|k| 0.3 + 0.02 * k as f64).collect();
    let p = params(3, &seed);
    let mut links = p.links().to_vec();
    links[2].mass *= 1.01;
    let wrong = Parameters::try_new(links, p.moments().to_vec(), p.speed()).unwrap();
    let (fast, slow) = (
        AnyChain::new(&wrong).unwrap(),
        SymbolicChain::new(&p).unwrap(),
    );
    let (q, qd, qdd) = ([0.1, 0.2, 0.3], [1.0, -1.0, 0.5], [1.0, 2.0, 3.0]);
    let result = std::panic::catch_unwind(|| {
        agree(
            "twin",
            &through_trait(&fast),
            &through_trait(&slow),
            &q,
            &qd,
            &qdd,
            &[0.5, 0.2, 0.1],
        )
    });
    assert!(result.is_err());
}
