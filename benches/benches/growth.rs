//! Growth with link count N = 2, 4, 8, 12, 16: derivation time, and evaluation time of
//! H + c (the fused `inertia_and_coriolis`) and of forward dynamics for the generated run-time-parameter modules against the
//! CRBA/RNEA baseline, on the tapered chain of `benches::fixtures::tapered_chain`.

use std::hint::black_box;
use std::time::Duration;

use benches::baseline::Baseline;
use benches::catalogue::{self as cat, BASELINE, GENERATED};
use benches::fixtures::{StateRing, tapered_chain};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::SVector;

/// Benchmarks one link count: `$m` is the generated module of `$n` links.
macro_rules! chain_benches {
    ($c:expr, $m:ident, $n:literal) => {{
        use generated::$m as m;
        let links = tapered_chain($n);
        let params = m::Params::new(
            &core::array::from_fn(|i| links[i]),
            &[dynamics::Moments::default(); $n],
            0.0,
        )
        .expect("valid tapered chain");
        // The loop model of the same chain (any link count, no compile-time module).
        let any = models::AnyChain::new(
            &models::Parameters::try_new(
                links.clone(),
                vec![dynamics::Moments::default(); $n],
                0.0,
            )
            .expect("valid tapered chain"),
        )
        .expect("valid tapered chain");
        let baseline = Baseline::<$n>::new(&links).expect("valid tapered chain");
        let ring = StateRing::<$n>::new(64, $n);
        let v = |x: &[f64; $n]| SVector::<f64, $n>::from(*x);
        {
            let mut g = $c.benchmark_group(cat::GROWTH_HC);
            let mut i = 0usize;
            g.bench_function(BenchmarkId::new(GENERATED, $n), |b| {
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    params.inertia_and_coriolis(&s.q, &s.qd)
                })
            });
            g.bench_function(BenchmarkId::new(BASELINE, $n), |b| {
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    baseline.mass_and_bias(&v(&s.q), &v(&s.qd))
                })
            });
            g.bench_function(BenchmarkId::new(cat::LOOP_MODEL, $n), |b| {
                let (mut h, mut c) = ([[0.0; $n]; $n], [0.0; $n]);
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    dynamics::Dynamics::inertia_and_coriolis(
                        &any,
                        &s.q,
                        &s.qd,
                        h.as_flattened_mut(),
                        &mut c,
                    );
                    black_box((&h, &c));
                })
            });
            g.finish();
        }
        {
            let mut g = $c.benchmark_group(cat::GROWTH_FD);
            let mut i = 0usize;
            g.bench_function(BenchmarkId::new(GENERATED, $n), |b| {
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    params.forward_dynamics(&s.q, &s.qd, &s.tau)
                })
            });
            g.bench_function(BenchmarkId::new(BASELINE, $n), |b| {
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    baseline.forward_dynamics(&v(&s.q), &v(&s.qd), &v(&s.tau))
                })
            });
            g.bench_function(BenchmarkId::new(cat::LOOP_MODEL, $n), |b| {
                let mut qdd = [0.0; $n];
                b.iter(|| {
                    i = i.wrapping_add(1);
                    let s = black_box(ring.get(i));
                    dynamics::Dynamics::forward_dynamics(&any, &s.q, &s.qd, &s.tau, &mut qdd);
                    black_box(&qdd);
                })
            });
            g.finish();
        }
    }};
}

fn evaluation(c: &mut Criterion) {
    chain_benches!(c, chain2, 2);
    chain_benches!(c, chain4, 4);
    chain_benches!(c, chain8, 8);
    chain_benches!(c, chain12, 12);
    chain_benches!(c, chain16, 16);
}

fn derivation(c: &mut Criterion) {
    use codegen::{Function, ParamMode, Request};
    use symbolic::mechanics::chain::Chain;
    use symbolic::mechanics::lagrange::Dynamics;
    let mut g = c.benchmark_group(cat::GROWTH_DERIVE);
    // Derivations take milliseconds to seconds: the minimum of ten samples, and
    // criterion's warning about the target time is expected for N = 16.
    // Flat sampling: ten samples of equal iteration counts, not criterion's linear ramp of
    // 55 iterations or more, which would take minutes for N = 16.
    g.sample_size(10)
        .sampling_mode(criterion::SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(100))
        .measurement_time(Duration::from_secs(2));
    // A derivation that takes longer than this once is not repeated (its row shows "—"),
    // to keep the whole run within a few minutes.
    let budget = Duration::from_secs(3);
    let lagrange = |n: usize| Dynamics::derive(&Chain::new(n).expect("1 ≤ n ≤ 16"));
    for n in cat::GROWTH_LINKS {
        let once = std::time::Instant::now();
        black_box(lagrange(n));
        if once.elapsed() > budget {
            eprintln!(
                "growth-derive/lagrange/{n}: one run took {:?}; not repeated",
                once.elapsed()
            );
        } else {
            g.bench_function(BenchmarkId::new(cat::DERIVE_LAGRANGE, n), |b| {
                b.iter(|| lagrange(black_box(n)))
            });
        }
        let req = Request::new(format!("chain{n}"), n, ParamMode::Runtime)
            .with_functions([
                Function::Inertia,
                Function::Coriolis,
                Function::ForwardDynamics,
            ])
            .with_origin(format!("a generic {n}-link chain"));
        let once = std::time::Instant::now();
        black_box(codegen::emit(&req).expect("1 ≤ n ≤ 16").tokens);
        if once.elapsed() > budget {
            eprintln!(
                "growth-derive/emit/{n}: one run took {:?}; not repeated",
                once.elapsed()
            );
        } else {
            g.bench_function(BenchmarkId::new(cat::DERIVE_EMIT, n), |b| {
                b.iter(|| codegen::emit(black_box(&req)).expect("1 ≤ n ≤ 16").tokens)
            });
        }
    }
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1200))
        .sample_size(40)
}

criterion_group! { name = growth; config = config(); targets = evaluation, derivation }
criterion_main!(growth);
