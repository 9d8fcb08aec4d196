//! Cost of the Monte-Carlo sweep on the VCUUV (its target, docs/sweep.md §5: 10,000 five-second
//! samples within 120 s on a 2-core machine).
//!
//! - `sample`: one sample on one thread (draw, design on the perturbed model, 5 s closed loop
//!   on the true plant), cycling through sample indices;
//! - `design` and `simulate`: its two parts, the design alone (the perturbed model F, its LQR
//!   and feedforward table through a 0.25 ms run) and the loop alone;
//! - `sweep_64`: a whole 64-sample sweep on every rayon thread, from which 10,000 samples are
//!   extrapolated (`cargo run --release -p sweep --example extrapolate` prints the estimate
//!   from criterion's output).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use sweep::{Settings, Shard, Study};

fn bench(c: &mut Criterion) {
    let vehicle = geometry::Vehicle::vcuuv();
    let study = Study::new(&vehicle, &Settings::model_error(64)).expect("VCUUV study");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(20);
    let mut i = 0u64;
    g.bench_function("sample", |b| {
        b.iter(|| {
            i = (i + 1) % 64;
            black_box(study.sample(black_box(i)))
        })
    });
    let mut short = Settings::model_error(64);
    short.seconds = control::simulation::DEFAULT_STEP;
    let design_only = Study::new(&vehicle, &short).expect("short study");
    g.bench_function("design", |b| {
        b.iter(|| {
            i = (i + 1) % 64;
            black_box(design_only.sample(black_box(i)))
        })
    });
    g.sample_size(10);
    g.bench_function("sweep_64", |b| {
        b.iter(|| black_box(study.run_shard(Shard::WHOLE, &|| {})))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
