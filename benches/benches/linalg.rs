//! nalgebra (fixed-size and dynamic) versus faer at the sizes fishdyn solves:
//! the N × N SPD solve of forward dynamics (N = 2 … 16, matrices H(q) of the tapered
//! chain), a 12 × 12 LU solve with 12 right-hand sides, and one Newton step of the matrix
//! sign function on the 24 × 24 Hamiltonian of the VCUUV's 12-state integral-LQR Riccati
//! equation (the core of `control::riccati`), plus that complete Riccati solve.

use std::hint::black_box;
use std::time::Duration;

use benches::baseline::Baseline;
use benches::catalogue::{self as cat, FAER, NALGEBRA_DYNAMIC, NALGEBRA_STATIC};
use benches::fixtures::{StateRing, tapered_chain};
use control::lqr::{AugmentedSystem, JointErrorBounds, bryson_weight};
use control::riccati::Care;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::linalg::solvers::{DenseSolveCore, Solve};
use nalgebra::{DMatrix, SMatrix, SVector};

/// Problems in a ring of eight, varied so nothing is hoisted.
const RING: usize = 8;

fn spd<const N: usize>(c: &mut Criterion) {
    let baseline = Baseline::<N>::new(&tapered_chain(N)).expect("valid chain");
    let ring = StateRing::<N>::new(RING, 3);
    let problems: Vec<(SMatrix<f64, N, N>, SVector<f64, N>)> = ring
        .states()
        .iter()
        .map(|s| (baseline.mass_matrix(&s.q.into()), s.tau.into()))
        .collect();
    let dynamic: Vec<(DMatrix<f64>, DMatrix<f64>)> = problems
        .iter()
        .map(|(h, b)| {
            (
                DMatrix::from_column_slice(N, N, h.as_slice()),
                DMatrix::from_column_slice(N, 1, b.as_slice()),
            )
        })
        .collect();
    let faer: Vec<(faer::Mat<f64>, faer::Mat<f64>)> = problems
        .iter()
        .map(|(h, b)| {
            (
                faer::Mat::from_fn(N, N, |i, j| h[(i, j)]),
                faer::Mat::from_fn(N, 1, |i, _| b[i]),
            )
        })
        .collect();
    let mut g = c.benchmark_group(cat::SPD_SOLVE);
    let mut i = 0usize;
    g.bench_function(BenchmarkId::new(NALGEBRA_STATIC, N), |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (h, rhs) = black_box(&problems[i % RING]);
            h.cholesky().map(|l| l.solve(rhs))
        })
    });
    g.bench_function(BenchmarkId::new(NALGEBRA_DYNAMIC, N), |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (h, rhs) = black_box(&dynamic[i % RING]);
            h.clone().cholesky().map(|l| l.solve(rhs))
        })
    });
    g.bench_function(BenchmarkId::new(FAER, N), |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (h, rhs) = black_box(&faer[i % RING]);
            h.llt(faer::Side::Lower).map(|l| l.solve(rhs)).ok()
        })
    });
    g.finish();
}

fn spd_all(c: &mut Criterion) {
    spd::<2>(c);
    spd::<4>(c);
    spd::<8>(c);
    spd::<12>(c);
    spd::<16>(c);
}

/// (A, B, Q, R, Hamiltonian).
type RiccatiProblem = (
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
    DMatrix<f64>,
);

/// The VCUUV's 12-state integral-LQR problem (A, B, Q, R) and its Hamiltonian
/// [[A, −BR⁻¹Bᵀ], [−Q, −Aᵀ]].
fn riccati_problem() -> RiccatiProblem {
    let (a, b) = generated::vcuuv::state_space();
    let a = DMatrix::from_fn(8, 8, |i, j| a[i][j]);
    let b = DMatrix::from_fn(8, 4, |i, j| b[i][j]);
    let sys = AugmentedSystem::new(&a, &b).expect("joint-space model");
    let q = JointErrorBounds::THESIS
        .augmented_state_weight(4)
        .expect("valid bounds");
    let r = bryson_weight(&[benches::setup::TORQUE_BOUND; 4]).expect("valid bound");
    let (a, b) = (sys.a().clone(), sys.b().clone());
    let g = &b * r.clone().try_inverse().expect("R ≻ 0") * b.transpose();
    let mut h = DMatrix::zeros(24, 24);
    h.view_mut((0, 0), (12, 12)).copy_from(&a);
    h.view_mut((0, 12), (12, 12)).copy_from(&(-g));
    h.view_mut((12, 0), (12, 12)).copy_from(&(-&q));
    h.view_mut((12, 12), (12, 12)).copy_from(&(-a.transpose()));
    (a, b, q, r, h)
}

fn riccati(c: &mut Criterion) {
    let (a, b, q, r, h) = riccati_problem();

    // 12 × 12 LU solves: the closed-loop matrices A − B K for a ring of gains
    // K = k·Bᵀ (k = 1 … 8), right-hand side Q.
    let lu12: Vec<(DMatrix<f64>, DMatrix<f64>)> = (1..=RING)
        .map(|k| (&a - &b * (k as f64) * b.transpose(), q.clone()))
        .collect();
    let lu12_static: Vec<(SMatrix<f64, 12, 12>, SMatrix<f64, 12, 12>)> = lu12
        .iter()
        .map(|(m, rhs)| {
            (
                SMatrix::from_column_slice(m.as_slice()),
                SMatrix::from_column_slice(rhs.as_slice()),
            )
        })
        .collect();
    let to_faer = |m: &DMatrix<f64>| faer::Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)]);
    let lu12_faer: Vec<(faer::Mat<f64>, faer::Mat<f64>)> = lu12
        .iter()
        .map(|(m, rhs)| (to_faer(m), to_faer(rhs)))
        .collect();
    let mut g = c.benchmark_group(cat::LU_SOLVE_12);
    let mut i = 0usize;
    g.bench_function(NALGEBRA_STATIC, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let (m, rhs) = black_box(&lu12_static[i % RING]);
            m.lu().solve(rhs)
        })
    });
    g.bench_function(NALGEBRA_DYNAMIC, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let (m, rhs) = black_box(&lu12[i % RING]);
            m.clone().lu().solve(rhs)
        })
    });
    g.bench_function(FAER, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let (m, rhs) = black_box(&lu12_faer[i % RING]);
            m.partial_piv_lu().solve(rhs)
        })
    });
    g.finish();

    // One sign-function Newton step on the Hamiltonian scaled by μ = 1 … 8 (the
    // determinant scaling of the iteration changes Z by such factors).
    let ham: Vec<DMatrix<f64>> = (1..=RING).map(|k| &h * (k as f64)).collect();
    let ham_static: Vec<SMatrix<f64, 24, 24>> = ham
        .iter()
        .map(|m| SMatrix::from_column_slice(m.as_slice()))
        .collect();
    let ham_faer: Vec<faer::Mat<f64>> = ham.iter().map(to_faer).collect();
    let mut g = c.benchmark_group(cat::SIGN_STEP_24);
    g.bench_function(NALGEBRA_STATIC, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let z = black_box(&ham_static[i % RING]);
            z.lu().try_inverse().map(|inv| (z + inv) * 0.5)
        })
    });
    g.bench_function(NALGEBRA_DYNAMIC, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let z = black_box(&ham[i % RING]);
            z.clone().lu().try_inverse().map(|inv| (z + inv) * 0.5)
        })
    });
    g.bench_function(FAER, |bch| {
        bch.iter(|| {
            i = i.wrapping_add(1);
            let z = black_box(&ham_faer[i % RING]);
            let inv = z.partial_piv_lu().inverse();
            faer::Mat::from_fn(24, 24, |r, c| 0.5 * (z[(r, c)] + inv[(r, c)]))
        })
    });
    g.finish();

    let mut g = c.benchmark_group(cat::CARE_12);
    g.sample_size(20);
    g.bench_function(cat::CONTROL_CRATE, |bch| {
        bch.iter(|| Care::try_new(black_box(&a), &b, &q, &r).expect("solvable"))
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1200))
        .sample_size(40)
}

criterion_group! { name = linalg; config = config(); targets = spd_all, riccati }
criterion_main!(linalg);
