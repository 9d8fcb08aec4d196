//! The model-error scenarios of the calibrated VCUUV solved in the frequency domain, without
//! time stepping, against `simulate`'s time histories (docs/model.md §8.4, §14.5).
//!
//! On the linear plant M q̈ + Ω q̇ + E q = u with the controller
//! u = s (M q̈_d + Ω q̇_d + E q_d) + K_p e + K_d ė (its model scaled by s, its gains designed on
//! that model), the error e = q_d − q obeys
//!
//! M ë + (Ω + K_d) ė + (E + K_p) e = (1 − s) τ_d(t),   τ_d = M q̈_d + Ω q̇_d + E q_d,
//!
//! a stable linear system driven by a periodic force. Its periodic response is, harmonic by
//! harmonic, e_k = [E + K_p + iω_k (Ω + K_d) − ω_k² M]⁻¹ (1 − s) τ̂_k, with τ̂_k the DFT of
//! τ_d over one period. The simulation starts on the desired trajectory (e = 0), so its error
//! is that periodic response plus a transient that decays at the closed loop's slowest rate;
//! after it has decayed (a 20 s run, compared over its last period) the two must agree to the
//! integrator's accuracy.

use control::actuator::ActuatorLimits;
use control::simulation::{FeedforwardSource, Scenario, simulate};
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::TAU;
use swim::gait::JointTrajectory;

/// Samples per period of the DFT: far above the gait's 11 odd harmonics (no aliasing).
const SAMPLES: usize = 256;

fn periodic_error(scenario: Scenario, scale: f64) -> f64 {
    let v = geometry::Vehicle::vcuuv();
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
    let limits = ActuatorLimits::of_vehicle(&v).unwrap();
    let plant = generated::vcuuv::Model;
    let mut config = scenario.config();
    config.feedforward = FeedforwardSource::Direct;
    config.duration = 20.0; // the transient long gone over the last period
    let sim = simulate(&plant, &trajectory, &limits, &config).unwrap();
    let model = control::plant::LinearModel::from_dynamics(&plant).unwrap();
    let (m, omega, e) = (model.mass(), model.damping(), model.stiffness());
    let (kp, kd) = (
        sim.controller.position_gain(),
        sim.controller.velocity_gain(),
    );
    let n = trajectory.joints();
    let period = trajectory.period();

    // DFT of τ_d over one period.
    let mut tau_hat = vec![DVector::<Complex<f64>>::zeros(n); SAMPLES / 2];
    for s in 0..SAMPLES {
        let t = period * s as f64 / SAMPLES as f64;
        let st = trajectory.eval(t).unwrap();
        let tau = m * DVector::from_column_slice(&st.qdd)
            + omega * DVector::from_column_slice(&st.qd)
            + e * DVector::from_column_slice(&st.q);
        for (k, h) in tau_hat.iter_mut().enumerate() {
            let phase = Complex::from_polar(1.0, -TAU * (k * s) as f64 / SAMPLES as f64);
            *h += tau.map(|x| Complex::new(x, 0.0)) * phase;
        }
    }
    // Harmonic responses.
    let w0 = TAU / period;
    let mut response = Vec::with_capacity(tau_hat.len());
    for (k, h) in tau_hat.iter().enumerate() {
        let w = w0 * k as f64;
        let dynamic: DMatrix<Complex<f64>> = (e + &kp - m * (w * w)).map(|x| Complex::new(x, 0.0))
            + (omega + &kd).map(|x| Complex::new(0.0, w * x));
        let rhs = h * Complex::new((1.0 - scale) / SAMPLES as f64, 0.0);
        response.push(dynamic.lu().solve(&rhs).unwrap());
    }
    let error_at = |t: f64| -> DVector<f64> {
        let mut out = DVector::zeros(n);
        for (k, r) in response.iter().enumerate() {
            // Real signal: the k = 0 term once, the others with their conjugates.
            let weight = if k == 0 { 1.0 } else { 2.0 };
            let phase = Complex::from_polar(1.0, w0 * k as f64 * t);
            out += (r * phase).map(|z| weight * z.re);
        }
        out
    };
    // Compare over the last period of the 5 s run, after the transient.
    let (mut worst, mut scale_of_error) = (0.0f64, 0.0f64);
    for (j, &t) in sim.trace.time.iter().enumerate() {
        if t < sim.trace.time.last().unwrap() - period {
            continue;
        }
        let fd = error_at(t);
        for i in 0..n {
            let simulated = sim.trace.q_desired[j * n + i] - sim.trace.q[j * n + i];
            worst = worst.max((simulated - fd[i]).abs());
            scale_of_error = scale_of_error.max(fd[i].abs());
        }
    }
    assert!(
        scale_of_error > 1e-4,
        "the model error drives no error: {scale_of_error}"
    );
    worst / scale_of_error
}

#[test]
fn model_over_agrees_with_the_frequency_domain_solution() {
    let r = periodic_error(Scenario::ModelOver, 1.25);
    assert!(r < 1e-4, "relative disagreement {r}");
}

#[test]
fn model_under_agrees_with_the_frequency_domain_solution() {
    let r = periodic_error(Scenario::ModelUnder, 0.75);
    assert!(r < 1e-4, "relative disagreement {r}");
}

/// Twin: the same comparison with the wrong model-error factor (s = 1.2 for a 1.25 run)
/// disagrees by about the factor's share, (0.25 − 0.20)/0.25 = 20 %.
#[test]
fn twin_a_wrong_model_error_factor_disagrees() {
    let r = periodic_error(Scenario::ModelOver, 1.2);
    assert!(r > 0.1, "relative disagreement {r}");
}
