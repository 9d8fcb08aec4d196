//! The digital computed-torque controller (`ControllerTiming::Digital`): the torque is held
//! between samples and is what the plant integrates, the velocity estimate is the backward
//! difference of the (quantized) positions, and the sample-rate findings of docs/control.md
//! and the report's sweep: with the thesis's gains the loop diverges at the VCUUV's 100 Hz and
//! meets the 1 % specification at 4 kHz with an ideal converter (saturation off).
//!
//! Every signal is read from the run's [`Trace`] recorded at every integration step
//! (`record_interval = step`); nothing is taken from the simulation's internals.

use control::actuator::ActuatorLimits;
use control::plant::{LinearModel, PlantKind};
use control::simulation::{
    ControllerTiming, DEFAULT_STEP, Quantizer, Scenario, Simulation, SimulationConfig,
    SimulationError, StepRule, Trace, simulate,
};
use control::stability::Divergence;

use geometry::Vehicle;
use nalgebra::DVector;
use swim::gait::JointTrajectory;

/// The 1 % specification at 1.0 Hz (docs/control.md, "Spec"): mean |e_q| ≤ 0.003 rad ...
const SPEC_POSITION: f64 = 0.003;
/// ... and mean |e_v| ≤ 0.019 rad/s, on every joint.
const SPEC_VELOCITY: f64 = 0.019;

const JOINTS: usize = 4;

fn setup() -> (JointTrajectory, ActuatorLimits) {
    let v = Vehicle::vcuuv_as_printed();
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
    let limits = ActuatorLimits::from_hydraulics(v.hydraulics.as_ref().unwrap()).unwrap();
    (trajectory, limits)
}

fn run(config: &SimulationConfig) -> Result<Simulation, SimulationError> {
    let (trajectory, limits) = setup();
    simulate(
        &generated::vcuuv_as_printed::Model,
        &trajectory,
        &limits,
        config,
    )
}

/// The digital scenario at `rate` Hz with `quantizer`, recorded at every integration step.
fn digital(
    rate: f64,
    quantizer: Option<Quantizer>,
    saturation: bool,
    duration: f64,
) -> SimulationConfig {
    let mut config = Scenario::Digital.config();
    config.timing = ControllerTiming::Digital { rate, quantizer };
    config.saturation = saturation;
    config.duration = duration;
    config.record_interval = config.step;
    config
}

/// Integration steps per controller sample.
fn steps_per_sample(config: &SimulationConfig) -> usize {
    let ControllerTiming::Digital { rate, .. } = config.timing else {
        unreachable!()
    };
    let ratio = 1.0 / (rate * config.step);
    assert!((ratio - ratio.round()).abs() < 1e-9);
    ratio.round() as usize
}

/// Joint `i` of row-major signal `s` at recorded step `k`.
fn at(trace: &Trace, s: &[f64], k: usize, i: usize) -> f64 {
    s[k * trace.joints + i]
}

/// The applied torque is piecewise constant on the sample grid: at every integration step
/// inside a sample period it equals its value at the period's first step, it does change at
/// sample instants, and each held value is the clamped sum of the held feedforward,
/// proportional and derivative parts. Then the held torque is what the plant integrates: an
/// independent RK4 step of the linear model F, `ẋ = Ax + Bu` from `LinearModel`, with that
/// torque constant through all four stages reproduces the recorded next state.
///
/// Fails if the control law were evaluated at every step or RK4 stage (the torque would drift
/// within a period), if the hold were released early or late (changes off the grid), or if
/// the plant saw a different torque from the one recorded (the one-step prediction misses).
#[test]
fn torque_is_held_between_samples_and_drives_the_plant() {
    let (_, limits) = setup();
    let model = LinearModel::from_dynamics(&generated::vcuuv_as_printed::Model).unwrap();
    // Rates above the ≈ 3.3 kHz where the thesis's gains become stable when sampled (at
    // 100 Hz the loop runs away within 30 ms: `thesis_gains_diverge_at_100_hz`), integrated at
    // a quarter of the sample period so that every hold spans four steps.
    for (rate, saturation) in [(4000.0, true), (5000.0, false)] {
        let mut config = digital(rate, Some(Quantizer::TWELVE_BIT), saturation, 0.5);
        config.step = 0.25 / rate;
        config.step_rule = StepRule::Fixed;
        config.record_interval = config.step;
        let every = steps_per_sample(&config);
        let sim = run(&config).unwrap();
        let tr = &sim.trace;
        assert_eq!(tr.len(), (0.5 / config.step).round() as usize + 1);
        let mut changes = 0;
        for k in 0..tr.len() {
            let start = k - k % every;
            for i in 0..JOINTS {
                let u = at(tr, &tr.effort, k, i);
                assert_eq!(
                    u,
                    at(tr, &tr.effort, start, i),
                    "{rate} Hz: torque {i} moved at step {k} inside the period from {start}"
                );
                let parts = |k: usize| {
                    at(tr, &tr.feedforward, k, i)
                        + at(tr, &tr.proportional, k, i)
                        + at(tr, &tr.derivative, k, i)
                };
                assert_eq!(parts(k), parts(start), "{rate} Hz: parts moved at step {k}");
                if k % every == 0 {
                    let limit = limits.u_max()[i];
                    let expected = if saturation {
                        parts(k).clamp(-limit, limit)
                    } else {
                        parts(k)
                    };
                    assert!(
                        (u - expected).abs() <= 1e-12 * expected.abs().max(1.0),
                        "{rate} Hz, step {k}: u = {u} but τ_ff + u_p + u_d clamped = {expected}"
                    );
                    if k > 0 && parts(k) != parts(k - 1) {
                        changes += 1;
                    }
                }
            }
        }
        // The command is not trivially constant: it changes at (nearly) every sample (the
        // applied torque itself may sit at a limit for several samples when saturated).
        let samples = (tr.len() - 1) / every;
        assert!(
            changes >= JOINTS * samples * 9 / 10,
            "{rate} Hz: only {changes} changes at {samples} samples"
        );

        // One RK4 step of ẋ = Ax + Bu with u held, against the recorded state.
        let (a, b) = (model.a(), model.b());
        let h = config.step;
        let state = |k: usize| {
            let mut x = DVector::zeros(2 * JOINTS);
            for i in 0..JOINTS {
                x[i] = at(tr, &tr.q, k, i);
                x[JOINTS + i] = at(tr, &tr.qd, k, i);
            }
            x
        };
        let torque = |k: usize| {
            DVector::from_fn(JOINTS, |i, _| {
                at(tr, &tr.effort, k, i) + at(tr, &tr.disturbance, k, i)
            })
        };
        // The relative miss of one RK4 step from step k with torque u held through it.
        let miss = |k: usize, u: &DVector<f64>| {
            let x = state(k);
            let f = |x: &DVector<f64>| a * x + b * u;
            let k1 = f(&x);
            let k2 = f(&(&x + &k1 * (0.5 * h)));
            let k3 = f(&(&x + &k2 * (0.5 * h)));
            let k4 = f(&(&x + &k3 * h));
            let predicted = &x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            let scale = x.abs().max() + h * (a * &x).abs().max() + h * (b * u).abs().max();
            (predicted - state(k + 1)).abs().max() / scale
        };
        let worst = (0..tr.len() - 1)
            .map(|k| miss(k, &torque(k)))
            .fold(0.0, f64::max);
        // The twin: the last step of each period predicted with the next sample's torque
        // instead (what a hold released one step early would apply).
        let early = (1..tr.len() - 1)
            .filter(|&k| (k + 1) % every == 0 && torque(k + 1) != torque(k))
            .map(|k| miss(k, &torque(k + 1)))
            .fold(0.0, f64::max);
        // Both sides evaluate the same RK4 step of the same matrices (the simulation through
        // the generated `forward_dynamics_linear`, here through A and B): they differ by
        // rounding, a few ε relative to the state and its increments (measured ≤ 5e-16), so
        // 1e-12 is far above rounding and far below what a wrong torque leaves.
        eprintln!("{rate} Hz: one-step miss {worst:e}, with the next sample's torque {early:e}");
        assert!(
            worst <= 1e-12,
            "{rate} Hz: one-step prediction off by {worst:e}"
        );
        assert!(
            early > 1e-9,
            "{rate} Hz: the prediction cannot tell torques apart"
        );
    }
}

/// The velocity the controller uses is the backward difference of the quantized positions,
/// `(q_k − q_{k−1})/T_s`, with `q_k` the 12-bit reading (nearest multiple of 1/4096 rad,
/// clipped to ±0.5 rad) of the true angle at sample k, and 0 at the first sample. With an
/// ideal converter the reading is the true angle itself.
///
/// The measurements are recovered from the trace as true value + recorded measurement error
/// (`q + position_noise`, `q̇ + velocity_noise`) at the sample steps; the recorded errors are
/// held in between.
///
/// Fails if the velocity came from the true state, were divided by the integration step
/// instead of the sample period, differenced unquantized positions, or if the quantizer
/// rounded differently.
#[test]
fn velocity_estimate_is_the_backward_difference_of_quantized_positions() {
    for quantizer in [Some(Quantizer::TWELVE_BIT), None] {
        let rate = 100.0;
        let config = digital(rate, quantizer, true, 1.0);
        let every = steps_per_sample(&config);
        let ts = 1.0 / rate;
        let sim = run(&config).unwrap();
        let tr = &sim.trace;
        let reading = |k: usize, i: usize| at(tr, &tr.q, k, i) + at(tr, &tr.position_noise, k, i);
        let rate_reading =
            |k: usize, i: usize| at(tr, &tr.qd, k, i) + at(tr, &tr.velocity_noise, k, i);
        let mut nonzero = 0;
        for k in (0..tr.len()).step_by(every) {
            for i in 0..JOINTS {
                let q = at(tr, &tr.q, k, i);
                let expected = match quantizer {
                    // Independent 12-bit reading: 4096 levels over [−0.5, 0.5] rad.
                    Some(_) => (q.clamp(-0.5, 0.5) * 4096.0).round() / 4096.0,
                    None => q,
                };
                // `reading` is rebuilt as q + (reading − q): exact up to one rounding of q.
                let got = reading(k, i);
                assert!(
                    (got - expected).abs() <= 2.0 * f64::EPSILON * q.abs().max(1.0),
                    "sample at step {k}, joint {i}: reading {got} vs {expected}"
                );
                let previous = if k == 0 { got } else { reading(k - every, i) };
                let velocity = (got - previous) / ts;
                // Each reading carries ≤ 2ε·max(|q|, 1) of reconstruction rounding; divided by
                // T_s = 0.01 s that is ≤ 4ε/T_s on the difference, plus the velocity's own.
                let tol = 4.0 * f64::EPSILON / ts + 4.0 * f64::EPSILON * velocity.abs();
                let v = rate_reading(k, i);
                assert!(
                    (v - velocity).abs() <= tol,
                    "sample at step {k}, joint {i}: velocity {v} vs Δq/T_s = {velocity}"
                );
                if v != 0.0 {
                    nonzero += 1;
                }
                if quantizer.is_some() {
                    // On the quantizer's grid: the difference is a whole number of levels.
                    let levels = (got - previous) * 4096.0;
                    assert!((levels - levels.round()).abs() < 1e-6, "{levels}");
                }
                // Between samples the trace keeps the measurement error of the last sample
                // (the controller's readings are held with the torque).
                for j in k + 1..(k + every).min(tr.len()) {
                    assert_eq!(
                        at(tr, &tr.position_noise, j, i),
                        at(tr, &tr.position_noise, k, i)
                    );
                    assert_eq!(
                        at(tr, &tr.velocity_noise, j, i),
                        at(tr, &tr.velocity_noise, k, i)
                    );
                }
            }
        }
        // The first sample has velocity 0 (the run starts with q_prev = q), the rest do not.
        for i in 0..JOINTS {
            assert_eq!(rate_reading(0, i), 0.0);
        }
        // Not vacuous: most of the 100 readings per joint move (a 12-bit level is 0.24 mrad,
        // so a slow joint near a turning point can read the same level twice).
        assert!(nonzero > JOINTS * 75, "{nonzero}");
    }
}

/// With the thesis's LQR gains the computed-torque loop cannot be sampled at the VCUUV's
/// 100 Hz (the fastest closed-loop pole is −6604 rad/s, so T·|λ| = 66; docs/control.md):
/// without saturation and with an ideal converter the state leaves the finite numbers within
/// the 5 s run. With the 12-bit converter the readings clip at ±0.5 rad, which bounds the
/// feedback, so the state stays finite but runs away to errors of hundreds to thousands of
/// radians; with the saturation clamp as well (the thesis's digital scenario) it tracks
/// nothing either.
///
/// Fails if the digital controller were secretly continuous (it would meet the spec, as the
/// continuous nominal run does), or if sampling were modelled more gently than a zero-order
/// hold with differenced velocity.
#[test]
fn thesis_gains_diverge_at_100_hz() {
    let fastest = run(&Scenario::Nominal.config())
        .unwrap()
        .controller
        .lqr()
        .closed_loop_poles()
        .iter()
        .map(|p| p.norm())
        .fold(0.0, f64::max);
    assert!(fastest / 100.0 > 2.0, "T·|λ| = {}", fastest / 100.0);
    let mut config = digital(100.0, None, false, 5.0);
    config.record_interval = 2.5e-3;
    match run(&config) {
        Err(SimulationError::Diverged { time, .. }) => assert!(time > 0.0 && time < 5.0, "{time}"),
        Ok(sim) => panic!("100 Hz did not diverge: {:?}", sim.metrics),
        Err(e) => panic!("{e}"),
    }
    // With the 12-bit converter and with or without saturation, the run also runs away (a
    // tracking error beyond π rad), and the diagnosis is the sampled loop itself: a z-plane
    // eigenvalue outside the unit circle at 100 Hz, and a lowest stable rate between 100 Hz
    // and the 4 kHz at which `thesis_gains_meet_the_spec_at_4_khz_with_an_ideal_converter`
    // passes.
    for saturation in [false, true] {
        let mut config = digital(100.0, Some(Quantizer::TWELVE_BIT), saturation, 5.0);
        config.record_interval = 2.5e-3;
        match run(&config) {
            Err(SimulationError::Diverged {
                time,
                cause:
                    Divergence::SampledUnstable {
                        eigenvalue,
                        rate,
                        stable_from,
                        ..
                    },
            }) => {
                assert!(time > 0.0 && time < 5.0, "saturation {saturation}: {time}");
                assert!(
                    eigenvalue.norm() > 1.0,
                    "saturation {saturation}: {eigenvalue}"
                );
                assert_eq!(rate, 100.0);
                let from = stable_from.expect("a stable rate exists");
                assert!(from > 100.0 && from < 4000.0, "stable from {from} Hz");
            }
            Ok(sim) => panic!("saturation {saturation}: no divergence, {:?}", sim.metrics),
            Err(e) => panic!("saturation {saturation}: {e}"),
        }
    }
}

/// At 4 kHz with an ideal converter and saturation off, the same gains (of the as-printed
/// VCUUV, whose fastest pole is slower than the calibrated default's) meet the 1 % spec on
/// every joint over the whole 5 s run (the report's sample-rate sweep run on that reading),
/// while still showing the sampling: their errors exceed the continuous controller's by
/// orders of magnitude.
///
/// Fails if the 4 kHz loop diverged or degraded past the spec (a hold that leaked, a velocity
/// estimate off by a factor), or if the digital path were the continuous one.
#[test]
fn thesis_gains_meet_the_spec_at_4_khz_with_an_ideal_converter() {
    let mut config = digital(4000.0, None, false, 5.0);
    config.record_interval = 2.5e-3;
    assert_eq!(
        steps_per_sample(&config),
        1,
        "4 kHz is one 0.25 ms step per sample"
    );
    assert_eq!(config.step, DEFAULT_STEP);
    assert_eq!(config.plant, PlantKind::Linear);
    let sim = run(&config).unwrap();
    let m = &sim.metrics;
    assert_eq!((m.window_start, m.window_end), (0.0, 5.0));
    for i in 0..JOINTS {
        assert!(m.mean_pos_err[i] <= SPEC_POSITION, "joint {i}: {m:?}");
        assert!(m.mean_vel_err[i] <= SPEC_VELOCITY, "joint {i}: {m:?}");
    }
    eprintln!("4 kHz, ideal converter: {m:?}");
    let continuous = run(&Scenario::Nominal.config()).unwrap();
    let worst = |v: &[f64]| v.iter().fold(0.0, |a: f64, &b| a.max(b));
    assert!(
        worst(&m.mean_pos_err) > 100.0 * worst(&continuous.metrics.mean_pos_err),
        "{m:?} vs {:?}",
        continuous.metrics
    );
}
