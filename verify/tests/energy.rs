//! Energy balance of the RK4 simulator: conservation without torque, with the O(h⁴)
//! convergence rate shown by halving the step, and T(t) − T(0) = ∫ q̇·τ dt with torque.

use nalgebra::DVector;
use verify::reference::vcuuv;
use verify::{Chain, LinkParams, kinetic_energy, simulate};

/// Duration of every run, s: several periods of the fastest motions below.
const DURATION: f64 = 2.0;

/// The VCUUV tail (Table 2.2) from a bent, fast state: |q̇| up to 4 rad/s, far beyond the
/// swimming motion, so the energy error is well above rounding at the steps used.
fn vcuuv_case() -> (Chain, DVector<f64>, DVector<f64>) {
    (
        vcuuv::chain().unwrap(),
        DVector::from_vec(vec![0.3, -0.2, 0.4, -0.5]),
        DVector::from_vec(vec![1.0, -2.0, 3.0, -4.0]),
    )
}

/// A six-link chain with uneven parameters (masses over two decades, centroids at both
/// ends of their links), to exercise more than the VCUUV's proportions.
fn uneven_case() -> (Chain, DVector<f64>, DVector<f64>) {
    let p = |mass, inertia, length, centroid| LinkParams {
        mass,
        inertia,
        length,
        centroid,
    };
    let chain = Chain::new(vec![
        p(20.0, 0.3, 0.35, 0.10),
        p(8.0, 0.05, 0.30, 0.30),
        p(2.0, 0.01, 0.25, 0.0),
        p(1.0, 0.004, 0.20, 0.12),
        p(0.5, 0.002, 0.15, 0.05),
        p(0.2, 0.001, 0.22, 0.20),
    ])
    .unwrap();
    (
        chain,
        DVector::from_vec(vec![0.1, 0.5, -0.4, 0.3, -0.2, 0.6]),
        DVector::from_vec(vec![0.5, -1.0, 1.5, -1.0, 2.0, -1.5]),
    )
}

/// Largest |T(t) − T(0) − W(t)| over a run with step `h` (with τ = 0, W ≡ 0 and this is
/// the energy drift).
fn balance_error<F>(chain: &Chain, q0: &DVector<f64>, qd0: &DVector<f64>, h: f64, torque: F) -> f64
where
    F: FnMut(f64, &DVector<f64>, &DVector<f64>) -> DVector<f64>,
{
    let steps = (DURATION / h).round() as usize;
    let t0 = kinetic_energy(chain, q0, qd0).unwrap();
    simulate(chain, q0, qd0, h, steps, torque)
        .unwrap()
        .iter()
        .map(|s| (kinetic_energy(chain, &s.q, &s.qd).unwrap() - t0 - s.work).abs())
        .fold(0.0, f64::max)
}

/// Checks the O(h⁴) rate: for steps h, h/2, h/4 the error must fall by 16× per halving.
/// RK4's global error is C h⁴ + O(h⁵), so the ratio is 16 (1 + O(h)); at these steps the
/// O(h) correction is a few per cent (measured: 15.79 then 15.90 for the VCUUV, 15.47 then 15.74 for the six-link chain), and the
/// errors (≥ 1e-11 J) are far above the rounding floor (≈ ε T · steps ≈ 1e-13 J). Ratios in
/// [15, 17] therefore confirm fourth order; a third-order error would give 8, fifth 32.
fn assert_fourth_order(errors: &[f64]) {
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!(
            (15.0..=17.0).contains(&ratio),
            "error ratio {ratio} on halving h (errors {errors:?})"
        );
    }
}

#[test]
fn energy_is_conserved_at_fourth_order_without_torque() {
    for (name, (chain, q0, qd0), h) in [
        ("VCUUV", vcuuv_case(), 0.01),
        ("uneven six-link", uneven_case(), 0.01),
    ] {
        let t0 = kinetic_energy(&chain, &q0, &qd0).unwrap();
        let errors: Vec<f64> = [h, h / 2.0, h / 4.0]
            .iter()
            .map(|&h| balance_error(&chain, &q0, &qd0, h, |_, q, _| DVector::zeros(q.len())))
            .collect();
        eprintln!(
            "{name}: T0 = {t0:.6} J, max |ΔT| for h = {h}, {}, {}: {errors:?}",
            h / 2.0,
            h / 4.0
        );
        // Absolute size: at the smallest step the drift is below 1e-8 of T0.
        assert!(
            errors[2] < 1e-8 * t0,
            "{name}: drift {:e} J of {t0} J",
            errors[2]
        );
        assert_fourth_order(&errors);
    }
}

/// With a smooth time-varying torque the kinetic energy changes by exactly the work done,
/// T(t) − T(0) = ∫ q̇·τ dt (no potential energy in the horizontal plane). The balance
/// defect is RK4's O(h⁴) error again, while the work itself is of order T0.
#[test]
fn energy_changes_by_the_work_done_with_torque() {
    let (chain, q0, qd0) = vcuuv_case();
    // 1, 0.5, 0.2, 0.1 N·m (falling with the links' inertia), out of phase, at 1 Hz: the
    // work reaches about half of T0 while the rates stay below 5 rad/s, so the steps below
    // remain in RK4's asymptotic regime (a torque four times larger spins the light fin up
    // to 17 rad/s, and the halving ratios then only approach 16 from 14.4).
    const AMPLITUDE: [f64; 4] = [1.0, 0.5, 0.2, 0.1];
    let torque = |t: f64, q: &DVector<f64>, _: &DVector<f64>| {
        DVector::from_fn(q.len(), |i, _| {
            AMPLITUDE[i] * (2.0 * std::f64::consts::PI * t + i as f64).sin()
        })
    };
    let samples = simulate(&chain, &q0, &qd0, 0.0025, 800, torque).unwrap();
    let work = samples.iter().map(|s| s.work.abs()).fold(0.0, f64::max);
    let t0 = kinetic_energy(&chain, &q0, &qd0).unwrap();
    let errors: Vec<f64> = [0.01, 0.005, 0.0025]
        .iter()
        .map(|&h| balance_error(&chain, &q0, &qd0, h, torque))
        .collect();
    eprintln!(
        "VCUUV with torque: T0 = {t0:.6} J, max |W| = {work:.6} J, balance defects {errors:?}"
    );
    assert!(
        work > 0.1 * t0,
        "the torque must do significant work ({work} J vs T0 = {t0} J)"
    );
    assert!(
        errors[2] < 1e-8 * work,
        "defect {:e} J against work {work} J",
        errors[2]
    );
    assert_fourth_order(&errors);
}
