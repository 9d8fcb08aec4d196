//! The numeric regressor against the independent loop model, and the base parameters'
//! exact rank against the numeric rank of stacked random states.

mod common;

use common::{model_d, random_chain};
use dynamics::Dynamics;
use ident::NumericRegressor;
use nalgebra::DMatrix;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use symbolic::mechanics::base_parameters::Part;
use symbolic::mechanics::base_parameters::expected_count;
use symbolic::mechanics::regressor::standard_values;

fn random_state(rng: &mut StdRng, n: usize) -> [Vec<f64>; 3] {
    let mut v = || {
        (0..n)
            .map(|_| rng.random_range(-2.0..2.0))
            .collect::<Vec<f64>>()
    };
    [v(), v(), v()]
}

/// Y π = τ of model D (`AnyChain::inverse_dynamics_hydro`) at random states of random
/// chains, 1 to 6 links, to 1e-12 relative to the torque scale.
#[test]
fn y_pi_is_inverse_dynamics_hydro() {
    let mut rng = StdRng::seed_from_u64(0x1d_e001);
    for n in 1..=6 {
        for _ in 0..3 {
            let (links, moments) = random_chain(&mut rng, n);
            let u = rng.random_range(0.0..2.0);
            let model = model_d(&links, &moments, u);
            let lengths: Vec<f64> = links.iter().map(|l| l.length).collect();
            let y = NumericRegressor::new(&lengths).unwrap();
            let pi = standard_values(&links, &moments);
            let p = pi.len();
            let beta = y.base_values(&pi);
            for _ in 0..10 {
                let [q, qd, qdd] = random_state(&mut rng, n);
                let mut tau = vec![0.0; n];
                model.inverse_dynamics_hydro(&q, &qd, &qdd, &mut tau);
                let mut ym = vec![0.0; n * p];
                y.standard(&q, &qd, &qdd, u, &mut ym);
                let tb = y.torque(&beta, &q, &qd, &qdd, u);
                let scale = tau.iter().fold(1.0f64, |m, x| m.max(x.abs()));
                for i in 0..n {
                    let ypi: f64 = (0..p).map(|c| ym[i * p + c] * pi[c]).sum();
                    assert!(
                        (ypi - tau[i]).abs() <= 1e-12 * scale,
                        "n={n} joint {i}: {ypi} vs {}",
                        tau[i]
                    );
                    assert!((tb[i] - tau[i]).abs() <= 1e-12 * scale, "Y_B β, n={n}");
                }
            }
        }
    }
}

/// The twin: a 1 % change of one link's mass moves Y π off the model by far more than
/// the tolerance, so the comparison above can fail.
#[test]
fn a_wrong_parameter_is_detected() {
    let mut rng = StdRng::seed_from_u64(7);
    let (links, moments) = random_chain(&mut rng, 3);
    let model = model_d(&links, &moments, 1.0);
    let y = NumericRegressor::new(&links.iter().map(|l| l.length).collect::<Vec<_>>()).unwrap();
    let mut wrong = links.clone();
    wrong[2].mass *= 1.01;
    let pi = standard_values(&wrong, &moments);
    let [q, qd, qdd] = random_state(&mut rng, 3);
    let mut tau = vec![0.0; 3];
    model.inverse_dynamics_hydro(&q, &qd, &qdd, &mut tau);
    let mut ym = vec![0.0; 3 * 24];
    y.standard(&q, &qd, &qdd, 1.0, &mut ym);
    let err: f64 = (0..3)
        .map(|i| ((0..24).map(|c| ym[i * 24 + c] * pi[c]).sum::<f64>() - tau[i]).abs())
        .fold(0.0, f64::max);
    assert!(err > 1e-6, "{err}");
}

fn numeric_rank(m: &DMatrix<f64>) -> usize {
    let mut s = m.clone();
    for c in 0..s.ncols() {
        let norm = s.column(c).norm();
        if norm > 0.0 {
            s.column_mut(c).scale_mut(1.0 / norm);
        }
    }
    let sv = s.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&x| x > 1e-9 * max).count()
}

/// Numeric cross-check of the exact analysis: the stacked Y of 60 random states (and
/// speeds) has numeric rank B = 5N − 2, and the stacked Y_B has full column rank B.
#[test]
fn numeric_rank_agrees_with_the_exact_count() {
    let mut rng = StdRng::seed_from_u64(42);
    for n in 1..=5 {
        let lengths: Vec<f64> = (0..n).map(|_| rng.random_range(0.1..0.5)).collect();
        let y = NumericRegressor::new(&lengths).unwrap();
        let (p, b) = (y.standard_count(), y.base_count());
        assert_eq!(b, expected_count(n, Part::Combined));
        let states = 60;
        let mut full = DMatrix::zeros(n * states, p);
        let mut base = DMatrix::zeros(n * states, b);
        let (mut ym, mut yb) = (vec![0.0; n * p], vec![0.0; n * b]);
        for s in 0..states {
            let [q, qd, qdd] = random_state(&mut rng, n);
            let u = rng.random_range(0.2..2.0);
            y.standard(&q, &qd, &qdd, u, &mut ym);
            y.base(&q, &qd, &qdd, u, &mut yb);
            for i in 0..n {
                for c in 0..p {
                    full[(s * n + i, c)] = ym[i * p + c];
                }
                for c in 0..b {
                    base[(s * n + i, c)] = yb[i * b + c];
                }
            }
        }
        assert_eq!(numeric_rank(&full), b, "n = {n}");
        assert_eq!(numeric_rank(&base), b, "n = {n}");
        // Each dropped column is the exact combination K gives: Y = Y_B K.
        let k = DMatrix::from_row_slice(b, p, y.k());
        let diff = &full - &base * k;
        assert!(
            diff.amax() < 1e-12 * full.amax().max(1.0),
            "n = {n}: {}",
            diff.amax()
        );
    }
}
