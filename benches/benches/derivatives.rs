//! The VCUUV's forward-dynamics derivatives (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ with q̈, model D and
//! rigid; docs/model.md §15) in one group beside what they are measured against: one
//! forward-dynamics call of the same module, central differences of that forward dynamics
//! (two calls per column of q, q̇ and τ: 2·3N calls), and the loop model's derivatives
//! (`models::AnyChain`, analytic). The target is the derivatives at most 3× one forward call.
//!
//! Run briefly: `cargo bench -p benches --bench derivatives -- --warm-up-time 1 --measurement-time 2`.

use std::hint::black_box;

use benches::catalogue as cat;
use criterion::{Criterion, criterion_group, criterion_main};
use dynamics::Dynamics;
use generated::vcuuv;

const N: usize = vcuuv::LINKS;
const RING: usize = 8;

/// Eight swimming states (q, q̇, τ), varied so nothing is hoisted.
fn states() -> Vec<([f64; N], [f64; N], [f64; N])> {
    (0..RING)
        .map(|k| {
            let x = k as f64;
            let q = core::array::from_fn(|j| 0.3 * (0.7 * x + j as f64).sin());
            let qd = core::array::from_fn(|j| 1.5 * (1.1 * x - j as f64).cos());
            let tau = core::array::from_fn(|j| 40.0 * (0.4 * x + 2.0 * j as f64).sin());
            (q, qd, tau)
        })
        .collect()
}

/// Central differences of the generated forward dynamics of model D in q, q̇ and τ.
fn central(q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [[f64; N]; 3 * N] {
    let h = 1e-6;
    let mut out = [[0.0; N]; 3 * N];
    for (col, slot) in out.iter_mut().enumerate() {
        let (which, j) = (col / N, col % N);
        let shifted = |s: f64| {
            let (mut a, mut b, mut t) = (*q, *qd, *tau);
            match which {
                0 => a[j] += s,
                1 => b[j] += s,
                _ => t[j] += s,
            }
            vcuuv::forward_dynamics_hydro(&a, &b, &t)
        };
        let (p, m) = (shifted(h), shifted(-h));
        for i in 0..N {
            slot[i] = (p[i] - m[i]) / (2.0 * h);
        }
    }
    out
}

fn derivatives(c: &mut Criterion) {
    let ring = states();
    let vehicle = geometry::Vehicle::vcuuv();
    let loop_model =
        models::AnyChain::new(&models::Parameters::from_vehicle(&vehicle)).expect("VCUUV");
    let mut g = c.benchmark_group(cat::FD_DERIVATIVES);
    let mut i = 0usize;
    g.bench_function(cat::FD_HYDRO_CALL, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (q, qd, tau) = black_box(&ring[i % RING]);
            vcuuv::forward_dynamics_hydro(q, qd, tau)
        })
    });
    g.bench_function(cat::FD_HYDRO_DERIVATIVES, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (q, qd, tau) = black_box(&ring[i % RING]);
            vcuuv::forward_dynamics_hydro_derivatives(q, qd, tau)
        })
    });
    g.bench_function(cat::FD_RIGID_DERIVATIVES, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (q, qd, tau) = black_box(&ring[i % RING]);
            vcuuv::forward_dynamics_derivatives(q, qd, tau)
        })
    });
    g.bench_function(cat::FD_HYDRO_CENTRAL, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (q, qd, tau) = black_box(&ring[i % RING]);
            central(q, qd, tau)
        })
    });
    let mut out = ([0.0; N], [0.0; N * N], [0.0; N * N], [0.0; N * N]);
    g.bench_function(cat::FD_HYDRO_DERIVATIVES_LOOP, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let (q, qd, tau) = black_box(&ring[i % RING]);
            loop_model.forward_dynamics_hydro_derivatives(
                q, qd, tau, &mut out.0, &mut out.1, &mut out.2, &mut out.3,
            );
            out.0[0]
        })
    });
    g.finish();
}

criterion_group!(benches, derivatives);
criterion_main!(benches);
