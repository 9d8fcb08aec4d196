//! Throughput of the eight-state (`_x8`) VCUUV functions against their scalar twins in the
//! same run (docs/generator.md §16): per group, `generated` is the scalar function called
//! on the eight states of one batch, `generated-x8` one batched call on the same eight
//! states. Both time one batch; the report divides by eight for the cost per state.
//!
//! Every iteration takes the next batch of an eight-batch ring (64 states, the same ring
//! as the per-call benchmarks) through `black_box`, so neither call can be hoisted or
//! specialised to one input.

use std::hint::black_box;
use std::time::Duration;

use benches::catalogue::{self as cat, GENERATED, GENERATED_X8};
use benches::fixtures::{JointState, StateRing};
use criterion::{Criterion, criterion_group, criterion_main};
use generated::vcuuv;

const LANES: usize = 8;
type Lanes4 = [[f64; LANES]; 4];

/// One batch in both layouts: the eight states, and their structure of arrays.
struct Batch {
    states: [JointState<4>; LANES],
    q: Lanes4,
    qd: Lanes4,
    tau: Lanes4,
}

impl Batch {
    fn new(states: [JointState<4>; LANES]) -> Batch {
        let soa = |f: fn(&JointState<4>) -> [f64; 4]| -> Lanes4 {
            core::array::from_fn(|i| core::array::from_fn(|k| f(&states[k])[i]))
        };
        Batch {
            q: soa(|s| s.q),
            qd: soa(|s| s.qd),
            tau: soa(|s| s.tau),
            states,
        }
    }
}

fn batched_benches(c: &mut Criterion) {
    let ring = StateRing::<4>::new(64, benches::setup::RING_SEED);
    let batches: Vec<Batch> = ring
        .states()
        .chunks_exact(LANES)
        .map(|c| Batch::new(c.try_into().expect("eight states")))
        .collect();
    let mask = batches.len() - 1;
    assert!(batches.len().is_power_of_two());

    macro_rules! batch_bench {
        ($g:expr, $name:expr, |$b:ident| $body:expr) => {{
            let mut i = 0usize;
            $g.bench_function($name, |bench| {
                bench.iter(|| {
                    i = i.wrapping_add(1);
                    let $b = black_box(&batches[i & mask]);
                    $body
                })
            });
        }};
    }

    let mut g = c.benchmark_group(cat::VCUUV_HC_X8);
    batch_bench!(g, GENERATED, |b| b
        .states
        .each_ref()
        .map(|s| vcuuv::inertia_and_coriolis(&s.q, &s.qd)));
    batch_bench!(g, GENERATED_X8, |b| vcuuv::inertia_and_coriolis_x8(
        &b.q, &b.qd
    ));
    g.finish();

    let mut g = c.benchmark_group(cat::VCUUV_FD_X8);
    batch_bench!(g, GENERATED, |b| b
        .states
        .each_ref()
        .map(|s| vcuuv::forward_dynamics(&s.q, &s.qd, &s.tau)));
    batch_bench!(g, GENERATED_X8, |b| vcuuv::forward_dynamics_x8(
        &b.q, &b.qd, &b.tau
    ));
    g.finish();

    let mut g = c.benchmark_group(cat::VCUUV_FD_HYDRO_X8);
    batch_bench!(g, GENERATED, |b| b
        .states
        .each_ref()
        .map(|s| vcuuv::forward_dynamics_hydro(&s.q, &s.qd, &s.tau)));
    batch_bench!(g, GENERATED_X8, |b| vcuuv::forward_dynamics_hydro_x8(
        &b.q, &b.qd, &b.tau
    ));
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500))
        .sample_size(50)
}

criterion_group! { name = batched; config = config(); targets = batched_benches }
criterion_main!(batched);
