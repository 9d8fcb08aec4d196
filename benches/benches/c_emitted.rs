//! The emitted C (`codegen::emit_c` of the baked VCUUV, compiled by `build.rs` with
//! `-O3 -march=native -ffp-contract=off`) against the emitted Rust and the SymPy C
//! reference, on the same 64-state ring in the same run: H + c and forward dynamics.
//!
//! `nice -n 10 cargo bench -p benches --bench c_emitted -- --warm-up-time 1 --measurement-time 2`

use std::hint::black_box;

use benches::catalogue as cat;
use benches::fixtures::StateRing;
use benches::reference::SympyForm;
use criterion::{Criterion, criterion_group, criterion_main};
use generated::vcuuv;

unsafe extern "C" {
    fn emitted_vcuuv_inertia_and_coriolis(
        q: *const f64,
        qd: *const f64,
        h: *mut [f64; 4],
        c: *mut f64,
    );
    fn emitted_vcuuv_forward_dynamics(
        q: *const f64,
        qd: *const f64,
        tau: *const f64,
        qdd: *mut f64,
    );
}

/// H + c by the emitted C.
fn c_inertia_and_coriolis(q: &[f64; 4], qd: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
    let (mut h, mut c) = ([[0.0; 4]; 4], [0.0; 4]);
    // SAFETY: the C reads 4 doubles from q and qd and writes 4 × 4 into h and 4 into c,
    // all arrays of exactly those sizes.
    unsafe {
        emitted_vcuuv_inertia_and_coriolis(q.as_ptr(), qd.as_ptr(), h.as_mut_ptr(), c.as_mut_ptr())
    };
    (h, c)
}

/// Forward dynamics by the emitted C.
fn c_forward_dynamics(q: &[f64; 4], qd: &[f64; 4], tau: &[f64; 4]) -> [f64; 4] {
    let mut qdd = [0.0; 4];
    // SAFETY: the C reads 4 doubles from each input and writes 4 into qdd.
    unsafe {
        emitted_vcuuv_forward_dynamics(q.as_ptr(), qd.as_ptr(), tau.as_ptr(), qdd.as_mut_ptr())
    };
    qdd
}

fn emitted_c(c: &mut Criterion) {
    let ring = StateRing::<4>::new(64, 0xC0DE);
    // The C computes what the Rust computes (to the sines' last bit: libm against the Rust
    // kernels), checked before timing.
    for s in ring.states() {
        let (h, cv) = c_inertia_and_coriolis(&s.q, &s.qd);
        let (hr, cr) = vcuuv::inertia_and_coriolis(&s.q, &s.qd);
        for i in 0..4 {
            assert!((cv[i] - cr[i]).abs() <= 1e-12 * cr[i].abs().max(1.0));
            for j in 0..4 {
                assert!((h[i][j] - hr[i][j]).abs() <= 1e-12 * hr[i][j].abs().max(1.0));
            }
        }
    }
    let mut g = c.benchmark_group(cat::EMITTED_C);
    let mut i = 0usize;
    g.bench_function(cat::EMITTED_HC_RUST, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let s = black_box(ring.get(i));
            vcuuv::inertia_and_coriolis(&s.q, &s.qd)
        })
    });
    g.bench_function(cat::EMITTED_HC_C, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let s = black_box(ring.get(i));
            c_inertia_and_coriolis(&s.q, &s.qd)
        })
    });
    let sympy = SympyForm::Lagranges;
    g.bench_function(cat::EMITTED_HC_SYMPY, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let s = black_box(ring.get(i));
            sympy.inertia_and_coriolis(&s.q, &s.qd)
        })
    });
    g.bench_function(cat::EMITTED_FD_RUST, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let s = black_box(ring.get(i));
            vcuuv::forward_dynamics(&s.q, &s.qd, &s.tau)
        })
    });
    g.bench_function(cat::EMITTED_FD_C, |b| {
        b.iter(|| {
            i = i.wrapping_add(1);
            let s = black_box(ring.get(i));
            c_forward_dynamics(&s.q, &s.qd, &s.tau)
        })
    });
    g.finish();
}

criterion_group!(benches, emitted_c);
criterion_main!(benches);
