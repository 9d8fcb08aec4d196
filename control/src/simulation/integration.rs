//! One run of the closed loop: the controller designed, the integrator and its step chosen,
//! and the step loop (see the module docs of [`super`], "Integration").

use dynamics::Dynamics;
use dynamics::integrate::{RK4_WORK, rk4_step};
use nalgebra::{Complex, DMatrix};
use swim::gait::JointTrajectory;

use super::law::{Compensation, ControlLaw, DigitalSampler, Work};
use super::recording::Recorder;
use super::schedule::{Schedule, positive, steps_in};
use super::{
    ControllerTiming, FeedforwardSource, InitialState, JACOBIAN_POINTS, RUNAWAY_ERROR, Simulation,
    SimulationConfig, SimulationError, draw_noise,
};
use crate::actuator::ActuatorLimits;
use crate::computed_torque::ComputedTorque;
use crate::feedforward::{Feedforward, FeedforwardError, FeedforwardTable};
use crate::plant::{LinearModel, PlantError, PlantKind};
use crate::stability::{self, ExponentialStep, StepChoice};

/// How one integration ended.
pub(super) enum Outcome {
    Completed(Box<Simulation>),
    RanAway(Box<RunAway>),
}

/// What is known about a run that ran away.
pub(super) struct RunAway {
    /// Detection time, s.
    pub time: f64,
    /// Per joint, share of the steps so far at which the torque was clamped.
    pub clamped: Vec<f64>,
    /// The step and its eigenvalue judgement.
    pub step: StepChoice,
    /// The plant's linear model F (for the loop analyses).
    pub plant_linear: LinearModel,
    /// The designed gain `K = [K_p, K_d]`.
    pub gain: DMatrix<f64>,
}

/// The controller of one run and the linear model of the plant it runs on.
struct Design {
    /// The plant's linear model F.
    plant_linear: LinearModel,
    /// The controller, designed on the controller's model.
    controller: ComputedTorque,
    /// Its desired state and feedforward.
    feedforward: Feedforward,
    /// Its gain `K = [K_p, K_d]`.
    gain: DMatrix<f64>,
}

impl Design {
    /// The controller of `config` designed on `design` (the plant's own linear model when
    /// `None`) scaled by [`SimulationConfig::model_scale`], with `limits` for Bryson's `R`.
    fn of<D: Dynamics + ?Sized>(
        plant: &D,
        design: Option<&LinearModel>,
        trajectory: &JointTrajectory,
        limits: &ActuatorLimits,
        config: &SimulationConfig,
    ) -> Result<Design, SimulationError> {
        let plant_linear = LinearModel::from_dynamics(plant)?;
        let model = design.unwrap_or(&plant_linear).scaled(config.model_scale)?;
        let controller = ComputedTorque::design(&model, limits, &config.bounds)?;
        let feedforward = match config.feedforward {
            FeedforwardSource::Direct => Feedforward::direct(trajectory, &model)?,
            FeedforwardSource::Table { samples } => {
                Feedforward::Table(FeedforwardTable::build(trajectory, &model, samples)?)
            }
        };
        let gain = controller.lqr().gain().clone();
        Ok(Design {
            plant_linear,
            controller,
            feedforward,
            gain,
        })
    }
}

/// Eigenvalues (rad/s) of the loop the integrator sees, for the step choice (see the module
/// docs, "Integration").
fn integrated_loop_eigenvalues<D: Dynamics + ?Sized>(
    plant: &D,
    config: &SimulationConfig,
    plant_linear: &LinearModel,
    gain: &DMatrix<f64>,
    feedforward: &mut Feedforward,
    trajectory: &JointTrajectory,
) -> Result<Vec<Complex<f64>>, SimulationError> {
    let eig =
        |m: Option<Vec<Complex<f64>>>| m.ok_or(SimulationError::Plant(PlantError::Eigenvalues));
    let (a, b) = (plant_linear.a(), plant_linear.b());
    let n = b.ncols();
    let digital = matches!(config.timing, ControllerTiming::Digital { .. });
    let mut values = if digital {
        stability::step_eigenvalues(a)
    } else if config.saturation {
        stability::saturation_eigenvalues(a, b, gain)
    } else {
        stability::step_eigenvalues(&(a - b * gain))
    };
    if config.plant == PlantKind::Nonlinear {
        let (mut q_d, mut qd_d, mut tau_ff) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let (mut u, mut qdd) = (vec![0.0; n], vec![0.0; n]);
        for j in 0..JACOBIAN_POINTS {
            let t = trajectory.period() * j as f64 / JACOBIAN_POINTS as f64;
            feedforward.eval_into(t, &mut q_d, &mut qd_d, &mut tau_ff)?;
            Compensation::of(plant).apply(plant, &q_d, &qd_d, &mut tau_ff);
            let x_d: Vec<f64> = q_d.iter().chain(&qd_d).copied().collect();
            let rhs = |x: &[f64], dx: &mut [f64]| {
                for i in 0..n {
                    let mut ui = tau_ff[i];
                    if !digital {
                        for c in 0..2 * n {
                            ui += gain[(i, c)] * (x_d[c] - x[c]);
                        }
                    }
                    u[i] = ui;
                }
                config
                    .plant
                    .acceleration(plant, &x[..n], &x[n..], &u, &mut qdd);
                dx[..n].copy_from_slice(&x[n..]);
                dx[n..].copy_from_slice(&qdd);
            };
            values.extend(eig(stability::jacobian_eigenvalues(&x_d, rhs))?);
        }
    }
    Ok(values)
}

/// The integrator of a run and its step: the exact exponential step for a linear loop
/// (linear plant, continuous controller, no saturation; module docs), RK4 otherwise, at the
/// step [`StepChoice::choose`] takes on the grid step `grid` (s) from the loop's
/// `eigenvalues` (rad/s).
fn choose_integrator(
    config: &SimulationConfig,
    grid: f64,
    plant_linear: &LinearModel,
    gain: &DMatrix<f64>,
    eigenvalues: &[Complex<f64>],
) -> (StepChoice, Option<ExponentialStep>) {
    let choice = StepChoice::choose(grid, config.step_rule, eigenvalues);
    let linear_loop = config.plant == PlantKind::Linear
        && !config.saturation
        && config.timing == ControllerTiming::Continuous;
    if !linear_loop {
        return (choice, None);
    }
    let choice = choice.exponential();
    let a_cl = plant_linear.a() - plant_linear.b() * gain;
    let step = ExponentialStep::new(&a_cl, plant_linear.b(), choice.step);
    (choice, Some(step))
}

/// The disturbance torque of `config` on each joint at time `t` (s) into `load` (N·m).
fn load_at(config: &SimulationConfig, t: f64, load: &mut [f64]) {
    for (i, l) in load.iter_mut().enumerate() {
        *l = match &config.disturbance {
            Some(d) if d.joint == i && d.acts_at(t) => d.torque,
            _ => 0.0,
        };
    }
}

/// One run: validation, design, step choice and the step loop.
pub(super) fn integrate<D: Dynamics + ?Sized>(
    plant: &D,
    design: Option<&LinearModel>,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
) -> Result<Outcome, SimulationError> {
    let run = Prepared::new(plant, design, trajectory, limits, config)?;
    step_loop(plant, trajectory, limits, config, run)
}

/// A run ready to integrate: its timing, its controller, its integrator and step, and its
/// pre-drawn noise.
struct Prepared {
    /// The timing on the grid of switching instants.
    schedule: Schedule,
    /// The same timing counted in integration steps.
    timing: Schedule,
    /// The controller and the plant's linear model.
    design: Design,
    /// The integration step and why.
    choice: StepChoice,
    /// The exact step of a linear loop; `None` for RK4.
    exponential: Option<ExponentialStep>,
    /// Integration steps between metrics samples.
    metrics_every: usize,
    /// The noise samples, `[position (N); velocity (N)]` each; empty without noise.
    noise: Vec<f64>,
}

impl Prepared {
    /// Validates `config`, designs the controller and chooses the integrator and its step.
    fn new<D: Dynamics + ?Sized>(
        plant: &D,
        design: Option<&LinearModel>,
        trajectory: &JointTrajectory,
        limits: &ActuatorLimits,
        config: &SimulationConfig,
    ) -> Result<Prepared, SimulationError> {
        let n = plant.links();
        if trajectory.joints() != n || limits.joints() != n {
            return Err(SimulationError::JointMismatch {
                plant: n,
                trajectory: trajectory.joints(),
                limits: limits.joints(),
            });
        }
        let schedule = Schedule::of(config, n)?;
        let mut design = Design::of(plant, design, trajectory, limits, config)?;
        let eigenvalues = integrated_loop_eigenvalues(
            plant,
            config,
            &design.plant_linear,
            &design.gain,
            &mut design.feedforward,
            trajectory,
        )?;
        let (choice, exponential) = choose_integrator(
            config,
            schedule.grid,
            &design.plant_linear,
            &design.gain,
            &eigenvalues,
        );
        let metrics_interval = positive(config.metrics_interval, "metrics_interval")?;
        let metrics_every =
            steps_in(metrics_interval, choice.step, "metrics_interval").unwrap_or(1);
        let timing = schedule.refined(choice.divisions);
        let noise = match (&config.noise, timing.noise_every) {
            (Some(noise), Some(every)) => draw_noise(noise, n, timing.grid_steps / every + 2),
            _ => Vec::new(),
        };
        Ok(Prepared {
            schedule,
            timing,
            design,
            choice,
            exponential,
            metrics_every,
            noise,
        })
    }
}

/// The state `[q; q̇]` (rad, rad/s) a run of `config` starts from: on the desired motion at
/// t = 0 (its acceleration into `qdd`, rad/s²) or at rest.
fn initial_state(
    config: &SimulationConfig,
    trajectory: &JointTrajectory,
    qdd: &mut [f64],
) -> Result<Vec<f64>, SimulationError> {
    let n = trajectory.joints();
    let mut x = vec![0.0; 2 * n];
    if config.initial == InitialState::Desired {
        let (q, qd) = x.split_at_mut(n);
        trajectory
            .eval_into(0.0, q, qd, qdd)
            .map_err(FeedforwardError::from)?;
    }
    Ok(x)
}

/// The step loop of a prepared run, from the initial state to the end or a run-away.
fn step_loop<D: Dynamics + ?Sized>(
    plant: &D,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
    run: Prepared,
) -> Result<Outcome, SimulationError> {
    let Prepared {
        schedule,
        timing,
        design:
            Design {
                plant_linear,
                controller,
                mut feedforward,
                gain,
            },
        choice,
        exponential,
        metrics_every,
        noise,
    } = run;
    let n = plant.links();
    let (h, steps) = (choice.step, timing.grid_steps);
    let mut w = Work::new(n);
    let mut rk4_work = vec![0.0; RK4_WORK * 2 * n];
    let mut x = initial_state(config, trajectory, &mut w.qdd_d)?;
    let mut law = ControlLaw {
        plant,
        controller: &controller,
        feedforward: &mut feedforward,
        compensation: Compensation::of(plant),
        limits,
        saturation: config.saturation,
    };
    let mut sampler = DigitalSampler::of(config, n, timing.sample_every, h);
    let mut recorder = Recorder::new(
        n,
        metrics_every,
        schedule.metrics_start,
        timing.record_every,
        steps,
    );
    let (zero_state, zero_noise) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
    let ran_away = |t: f64, s: usize, recorder: &Recorder| {
        Outcome::RanAway(Box::new(RunAway {
            time: t,
            clamped: recorder.clamped_share(s),
            step: choice.clone(),
            plant_linear: plant_linear.clone(),
            gain: gain.clone(),
        }))
    };
    for s in 0..=steps {
        let t = s as f64 * h;
        if x.iter().any(|v| !v.is_finite()) {
            return Ok(ran_away(t, s, &recorder));
        }
        // Piecewise-constant inputs of this step, at its midpoint.
        let mid = t + 0.5 * h;
        let noise_row = timing.noise_every.map(|every| {
            let k = (mid / (every as f64 * h)).floor() as usize;
            &noise[k * 2 * n..(k + 1) * 2 * n]
        });
        load_at(config, mid, &mut w.load);
        // The digital controller samples at the start of its period.
        if let Some(sampler) = &mut sampler
            && sampler.due(s)
        {
            sampler.sample(t, &x, noise_row, &mut law, &mut w)?;
        }

        // The control law at (t, x): the torque applied at the start of this step.
        let mut control = |tau: f64, state: &[f64], w: &mut Work| match &sampler {
            Some(held) => {
                w.u.copy_from_slice(held.torque());
                Ok(held.mask())
            }
            None => law.continuous(tau, state, noise_row, w),
        };
        let mask = control(t, &x, &mut w)?;
        recorder.clamped(mask);

        // Metrics and trace at t, against the exact desired state.
        trajectory
            .eval_into(t, &mut w.q_d, &mut w.qd_d, &mut w.qdd_d)
            .map_err(FeedforwardError::from)?;
        if (0..n).any(|i| (w.q_d[i] - x[i]).abs() > RUNAWAY_ERROR) {
            return Ok(ran_away(t, s, &recorder));
        }
        recorder.metrics(s, t, h, &x, &w);
        if recorder.records(s) {
            recorder.record_state(t, &x, &w);
            match &sampler {
                Some(held) => recorder.record_parts(held.parts(), held.measurement_error()),
                None => {
                    // Recompute the parts at (t, x) (the metrics evaluation reused the buffers).
                    control(t, &x, &mut w)?;
                    let row = noise_row.unwrap_or(&zero_noise);
                    recorder.record_parts([&w.tau_ff, &w.up, &w.ud], [&row[..n], &row[n..]]);
                }
            }
        }
        if s == steps {
            break;
        }

        // The exact step of a linear loop: its input g = τ_ff + K(x_d − noise) + load (the
        // control law at the zero state, plus the load) at the step's start, middle and end.
        if let Some(step) = &exponential {
            for (slot, tau) in [t, t + 0.5 * h, t + h].into_iter().enumerate() {
                control(tau, &zero_state, &mut w)?;
                for i in 0..n {
                    w.k[slot][i] = w.u[i] + w.load[i];
                }
            }
            step.advance(&x, &w.k[0][..n], &w.k[1][..n], &w.k[2][..n], &mut w.stage);
            x.copy_from_slice(&w.stage);
            continue;
        }

        // One RK4 step from (t, x) of ẋ = [q̇; q̈(q, q̇, u(t, x) + load)].
        let mut field = |tau: f64, state: &[f64], dx: &mut [f64]| -> Result<(), SimulationError> {
            control(tau, state, &mut w)?;
            for i in 0..n {
                w.u[i] += w.load[i];
            }
            let (q, qd) = state.split_at(n);
            config.plant.acceleration(plant, q, qd, &w.u, &mut w.qdd);
            dx[..n].copy_from_slice(qd);
            dx[n..].copy_from_slice(&w.qdd);
            Ok(())
        };
        rk4_step(&mut field, t, h, &mut x, &mut rk4_work)?;
    }
    drop(law);
    let (metrics, saturated_fraction, trace) = recorder.finish(schedule.duration, steps);
    Ok(Outcome::Completed(Box::new(Simulation {
        controller,
        metrics,
        trace,
        saturated_fraction,
        step: choice,
    })))
}
