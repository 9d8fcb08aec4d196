//! Per-call cost of the VCUUV dynamics: generated code, the CRBA/RNEA baseline and the
//! symbolic evaluator, plus the controller step and the closed-loop RK4 step.
//!
//! Every iteration takes the next state of a 64-state ring through `black_box`, so the
//! optimizer can neither hoist the call nor specialise it to one input; results go back
//! through `black_box` (criterion's `iter`).

use std::hint::black_box;
use std::time::Duration;

use benches::catalogue::{self as cat, BASELINE, GENERATED, SYMBOLIC};
use benches::controller::{Plant4, rk4_step};
use benches::reference::SympyForm;
use benches::setup::{STEP, Vcuuv};
use criterion::{Criterion, criterion_group, criterion_main};
use generated::vcuuv;
use nalgebra::SVector;

type V4 = SVector<f64, 4>;

fn group<'a>(
    c: &'a mut Criterion,
    name: &str,
) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    assert!(
        cat::VCUUV.iter().any(|q| q.group == name),
        "{name} not in the catalogue"
    );
    c.benchmark_group(name)
}

/// Runs `f` on ring state `i`, advancing `i` each iteration.
macro_rules! ring_bench {
    ($g:expr, $name:expr, $ring:expr, |$s:ident| $body:expr) => {{
        let mut i = 0usize;
        $g.bench_function($name, |b| {
            b.iter(|| {
                i = i.wrapping_add(1);
                let $s = black_box($ring.get(i));
                $body
            })
        });
    }};
}

fn vcuuv_benches(c: &mut Criterion) {
    let s = Vcuuv::new().expect("the VCUUV scenario");
    let (ring, bl, sym) = (&s.ring, &s.baseline, &s.symbolic);
    let v4 = |x: &[f64; 4]| V4::from(*x);

    let mut g = group(c, "vcuuv-h");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::inertia(&s.q));
    ring_bench!(g, BASELINE, ring, |s| bl.mass_matrix(&v4(&s.q)));
    ring_bench!(g, SYMBOLIC, ring, |s| sym.inertia(&s.q));
    g.finish();

    let mut g = group(c, "vcuuv-c");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::coriolis(&s.q, &s.qd));
    ring_bench!(g, BASELINE, ring, |s| bl.bias(&v4(&s.q), &v4(&s.qd)));
    ring_bench!(g, SYMBOLIC, ring, |s| sym.coriolis(&s.q, &s.qd));
    g.finish();

    // H and c for one state: the fused function a controller or simulator calls (one
    // set of sin_cos), and the two separate calls for comparison.
    let mut g = group(c, "vcuuv-hc");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::inertia_and_coriolis(
        &s.q, &s.qd
    ));
    ring_bench!(g, cat::GENERATED_SEPARATE, ring, |s| (
        vcuuv::inertia(&s.q),
        vcuuv::coriolis(&s.q, &s.qd)
    ));
    // The two SymPy C references (benches/reference): trigsimp's composite angles, and
    // LagrangesMethod's single-angle products, the stronger form.
    ring_bench!(g, cat::SYMPY_C_TRIGSIMP, ring, |s| {
        SympyForm::Trigsimp.inertia_and_coriolis(&s.q, &s.qd)
    });
    ring_bench!(g, cat::SYMPY_C_LAGRANGES, ring, |s| {
        SympyForm::Lagranges.inertia_and_coriolis(&s.q, &s.qd)
    });
    ring_bench!(g, BASELINE, ring, |s| bl
        .mass_and_bias(&v4(&s.q), &v4(&s.qd)));
    ring_bench!(g, SYMBOLIC, ring, |s| (
        sym.inertia(&s.q),
        sym.coriolis(&s.q, &s.qd)
    ));
    g.finish();

    let mut g = group(c, "vcuuv-cmat");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::coriolis_matrix(&s.q, &s.qd));
    ring_bench!(g, SYMBOLIC, ring, |s| sym.coriolis_matrix(&s.q, &s.qd));
    g.finish();

    let mut g = group(c, "vcuuv-id");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::inverse_dynamics(
        &s.q, &s.qd, &s.qdd
    ));
    ring_bench!(g, BASELINE, ring, |s| bl.inverse_dynamics(
        &v4(&s.q),
        &v4(&s.qd),
        &v4(&s.qdd)
    ));
    ring_bench!(g, SYMBOLIC, ring, |s| sym
        .inverse_dynamics(&s.q, &s.qd, &s.qdd));
    g.finish();

    let mut g = group(c, "vcuuv-id-hydro");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::inverse_dynamics_hydro(
        &s.q, &s.qd, &s.qdd
    ));
    ring_bench!(g, BASELINE, ring, |s| bl.inverse_dynamics_hydro(
        &v4(&s.q),
        &v4(&s.qd),
        &v4(&s.qdd)
    ));
    ring_bench!(g, SYMBOLIC, ring, |s| sym
        .inverse_dynamics_hydro(&s.q, &s.qd, &s.qdd));
    g.finish();

    let mut g = group(c, "vcuuv-fd");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::forward_dynamics(
        &s.q, &s.qd, &s.tau
    ));
    ring_bench!(g, BASELINE, ring, |s| bl.forward_dynamics(
        &v4(&s.q),
        &v4(&s.qd),
        &v4(&s.tau)
    ));
    ring_bench!(g, SYMBOLIC, ring, |s| sym
        .forward_dynamics(&s.q, &s.qd, &s.tau));
    g.finish();

    let mut g = group(c, "vcuuv-fd-hydro");
    ring_bench!(g, GENERATED, ring, |s| vcuuv::forward_dynamics_hydro(
        &s.q, &s.qd, &s.tau
    ));
    ring_bench!(g, BASELINE, ring, |s| bl.forward_dynamics_hydro(
        &v4(&s.q),
        &v4(&s.qd),
        &v4(&s.tau)
    ));
    ring_bench!(g, SYMBOLIC, ring, |s| sym
        .forward_dynamics_hydro(&s.q, &s.qd, &s.tau));
    g.finish();

    // The controller step: the same code whatever model the plant uses.
    let ctl = &s.controller;
    let mut g = group(c, "vcuuv-controller");
    ring_bench!(g, GENERATED, ring, |s| ctl.torque(s.qdd[0], &s.q, &s.qd));
    g.finish();

    // One closed-loop RK4 step from the current state; the state evolves (a real
    // simulation at 1 kHz tracking the tail motion), so no two calls see the same input.
    let mut g = group(c, "vcuuv-rk4");
    let (q0, qd0) = (s.ring.get(0).q.map(|x| 0.1 * x), [0.0; 4]);
    let mut rk4 = |name: &str, plant: &Plant4| {
        let (mut t, mut q, mut qd, mut k) = (0.0, q0, qd0, 0u32);
        g.bench_function(name, |b| {
            b.iter(|| {
                (q, qd) = rk4_step(
                    ctl,
                    plant,
                    black_box(t),
                    STEP,
                    black_box(&q),
                    black_box(&qd),
                );
                t += STEP;
                // Restart the 1 s trajectory every 1000 steps.
                k += 1;
                if k == 1000 {
                    (t, q, qd, k) = (0.0, q0, qd0, 0);
                }
            })
        });
        if !q.iter().chain(&qd).all(|x| x.is_finite()) {
            eprintln!("vcuuv-rk4/{name}: the closed loop left the finite range");
        }
    };
    rk4(GENERATED, &|q, qd, u| {
        vcuuv::forward_dynamics_hydro(q, qd, u)
    });
    rk4(BASELINE, &|q, qd, u| {
        bl.forward_dynamics_hydro(&v4(q), &v4(qd), &v4(u))
            .expect("H + Λ is positive definite")
            .into()
    });
    rk4(SYMBOLIC, &|q, qd, u| {
        let a = sym
            .forward_dynamics_hydro(q, qd, u)
            .expect("H + Λ is positive definite");
        [a[0], a[1], a[2], a[3]]
    });
    g.finish();
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_millis(1500))
        .sample_size(50)
}

criterion_group! { name = dynamics; config = config(); targets = vcuuv_benches }
criterion_main!(dynamics);
