//! The complete continuous algebraic Riccati solve of `control::riccati::Care::try_new`
//! (validation, PBH tests, matrix sign function, Newton refinement, residual and
//! closed-loop verification) per state dimension: the VCUUV's 8-state joint-space LQR and
//! its 12-state integral LQR (`benches::setup`'s torque bound, the thesis's joint-error
//! bounds), and random unstable 24- and 32-state problems (entries of A, B and C uniform in
//! [−1, 1), A shifted by 0.5·I, Q = CᵀC + 0.1·I, R = diag(0.5, 1.5, …)), the sizes SciPy's
//! `solve_continuous_are` is compared on.

use std::hint::black_box;
use std::time::Duration;

use control::lqr::{AugmentedSystem, JointErrorBounds, bryson_weight};
use control::riccati::Care;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::DMatrix;

/// Group: `Care::try_new` by state dimension.
const GROUP: &str = "care";

/// (A, B, Q, R).
type Problem = (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>);

/// Deterministic pseudo-random entries in [−1, 1) (64-bit LCG, Knuth's MMIX constants).
fn pseudo_random(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
    let mut state = seed;
    DMatrix::from_fn(rows, cols, |_, _| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    })
}

/// A random n-state, m-input problem with an unstable open loop.
fn random_problem(n: usize, m: usize, seed: u64) -> Problem {
    let a = pseudo_random(n, n, seed) * 2.0 + DMatrix::identity(n, n) * 0.5;
    let b = pseudo_random(n, m, seed + 1000);
    let c = pseudo_random(n, n, seed + 2000);
    let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
    let r = DMatrix::from_fn(m, m, |i, j| if i == j { 0.5 + i as f64 } else { 0.0 });
    (a, b, q, r)
}

/// The VCUUV's 8-state LQR and 12-state integral-LQR problems.
fn vcuuv_problems() -> [Problem; 2] {
    let (a, b) = generated::vcuuv::state_space();
    let a = DMatrix::from_fn(8, 8, |i, j| a[i][j]);
    let b = DMatrix::from_fn(8, 4, |i, j| b[i][j]);
    let r = bryson_weight(&[benches::setup::TORQUE_BOUND; 4]).expect("valid bound");
    let q8 = JointErrorBounds::THESIS
        .state_weight(4)
        .expect("valid bounds");
    let q12 = JointErrorBounds::THESIS
        .augmented_state_weight(4)
        .expect("valid bounds");
    let sys = AugmentedSystem::new(&a, &b).expect("joint-space model");
    let (a12, b12) = (sys.a().clone(), sys.b().clone());
    [(a, b, q8, r.clone()), (a12, b12, q12, r)]
}

fn care(c: &mut Criterion) {
    let [p8, p12] = vcuuv_problems();
    let problems = [
        (8, p8),
        (12, p12),
        (24, random_problem(24, 6, 24)),
        (32, random_problem(32, 8, 32)),
    ];
    let mut g = c.benchmark_group(GROUP);
    g.sample_size(20);
    for (n, (a, b, q, r)) in &problems {
        g.bench_function(BenchmarkId::new("control", n), |bch| {
            bch.iter(|| Care::try_new(black_box(a), b, q, r).expect("solvable"))
        });
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1500))
}

criterion_group! { name = riccati; config = config(); targets = care }
criterion_main!(riccati);
