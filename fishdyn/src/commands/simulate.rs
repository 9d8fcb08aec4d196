//! `fishdyn simulate`: closed-loop computed-torque tracking of the gait (docs/model.md §8, thesis
//! §3.6) in one of the robustness scenarios, on the linear model F or the nonlinear plant.
//!
//! Prints, per joint, the tracking metrics next to the thesis's claims for the scenario. With
//! `--out DIR` it also writes `simulate_<scenario>.csv` (columns `t_s`, then per joint
//! `q{j}_rad`, `qd{j}_rad_s`, `q_desired{j}_rad`, `qd_desired{j}_rad_s`, `u{j}_Nm`,
//! `u_ff{j}_Nm`, `u_p{j}_Nm`, `u_d{j}_Nm`, `noise_q{j}_rad`, `noise_qd{j}_rad_s`,
//! `disturbance{j}_Nm`) and PNG figures in the style of the thesis's Figs 3-8 to 3-27
//! (desired dashed, actual solid, one colour per joint).
//!
//! The run starts on the desired trajectory and the metrics cover the whole run, unless
//! `--start rest`, which starts at `q = q̇ = 0` and excludes the first gait period from the
//! metrics (the output says so). See [`control::simulation`] for every modelling choice.
//!
//! A linear loop (linear plant, continuous controller, no saturation) is integrated exactly at
//! the 0.25 ms grid step; any other with RK4 at a step chosen from the eigenvalues of the loop
//! ([`control::stability`]): the grid divided into the fewest equal parts that keep every pole
//! within half of RK4's stability boundary. `--step H` takes exactly `H` instead (every
//! switching instant must be a multiple of it). The output states the step, the integrator
//! and why. A run that diverges exits with status 2 and says whether the closed loop diverged
//! (physical) or only its integration (numerical), and what to do.
//!
//! With `--json`, one JSON object; keys (a public contract): `mean_pos_err`, `max_pos_err`
//! (rad), `mean_vel_err`, `max_vel_err` (rad/s), `peak_effort` (N·m), each an array over
//! joints; also `scenario`, `plant`, `seconds`, `start`, `metrics_window_s`, `u_max` (N·m),
//! `u_max_source`, `saturated_fraction`, `files`, and the step: `step_s`, `step_grid_s`,
//! `step_divisions`, `step_rule` (`"stable"` or `"fixed"`), `integrator` (`"exponential"` or
//! `"rk4"`), `step_reason`, `step_limiting_pole` (`[re, im]`, rad/s, or null) and
//! `step_h_lambda` (`h·|λ|` of that pole); `sampled_loop_spectral_radius` for the digital
//! controller (null otherwise).

use crate::commands::kinematics::{joint_columns, output_dir, positive, write_csv};
use crate::commands::lqr::{limits, limits_label, linear_model};
use crate::error::CliError;
use crate::vehicle;
use control::plant::PlantKind;
use control::simulation::{
    self, ControllerTiming, Scenario, Simulation, SimulationConfig, SimulationError, StepRule,
    TorqueDisturbance,
};
use control::stability::Integrator;
use figures::{Figure, Panel, Series};
use geometry::units::IN_LBF;
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

/// docs/model.md §8's 1 % specification: mean |position error|, rad.
pub const SPEC_POSITION: f64 = 0.003;
/// ... mean |velocity error|, rad/s.
pub const SPEC_VELOCITY: f64 = 0.019;

/// `--scenario` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioArg {
    /// Nominal tracking (Figs 3-8 to 3-11).
    Nominal,
    /// Sensor noise of ~20 quantization levels and 150 in·lbf on the caudal fin (Figs 3-12 to 3-18).
    NoiseDisturbance,
    /// Noise of 0.02 rad and 0.2 rad/s (Figs 3-19 to 3-21).
    HighNoise,
    /// Controller model 25 % over the plant (Figs 3-22 to 3-24).
    ModelOver,
    /// Controller model 25 % under the plant (Figs 3-25 to 3-27).
    ModelUnder,
    /// Actuator saturation at u_max.
    Saturation,
    /// 100 Hz digital controller: zero-order hold, 12-bit quantization, differenced velocity.
    Digital,
}

impl ScenarioArg {
    fn scenario(self) -> Scenario {
        match self {
            ScenarioArg::Nominal => Scenario::Nominal,
            ScenarioArg::NoiseDisturbance => Scenario::NoiseDisturbance,
            ScenarioArg::HighNoise => Scenario::HighNoise,
            ScenarioArg::ModelOver => Scenario::ModelOver,
            ScenarioArg::ModelUnder => Scenario::ModelUnder,
            ScenarioArg::Saturation => Scenario::Saturation,
            ScenarioArg::Digital => Scenario::Digital,
        }
    }
}

/// `--plant` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantArg {
    /// Linear model F.
    Linear,
    /// Full nonlinear rigid chain plus discrete EBT.
    Nonlinear,
}

/// `--start` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum StartArg {
    /// On the desired trajectory; metrics over the whole run.
    Desired,
    /// At rest; the first gait period is excluded from the metrics.
    Rest,
}

/// Arguments of `fishdyn simulate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Geometry file (TOML); default: the embedded VCUUV.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Robustness scenario (docs/model.md §8).
    #[arg(long, value_enum, default_value = "nominal")]
    pub scenario: ScenarioArg,
    /// Plant dynamics.
    #[arg(long, value_enum, default_value = "linear")]
    pub plant: PlantArg,
    /// Length of the run, s (a multiple of the 0.25 ms step grid, or of `--step`).
    #[arg(long, value_name = "T", default_value_t = simulation::DEFAULT_DURATION, allow_hyphen_values = true)]
    pub seconds: f64,
    /// Initial state.
    #[arg(long, value_enum, default_value = "desired")]
    pub start: StartArg,
    /// Seed of the sensor-noise generator.
    #[arg(long, default_value_t = simulation::DEFAULT_SEED)]
    pub seed: u64,
    /// Integrate at exactly this step, s, instead of the one chosen for the loop (it must
    /// divide the 2.5 ms record interval, the 1 ms noise interval, the digital controller's
    /// period and the run length).
    #[arg(long, value_name = "H")]
    pub step: Option<f64>,
    /// Directory for the CSV trace and PNG figures (created if missing); none written without it.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The thesis's statement for the scenario (docs/model.md §8).
pub fn thesis_claim(s: Scenario) -> &'static str {
    match s {
        Scenario::Nominal => {
            "thesis Figs 3-8–3-11: errors \"so small as to be insignificant\" (Fig. 3-10 on a ×1e-4 scale); \
             spec: mean |pos err| ≤ 0.003 rad, mean |vel err| ≤ 0.019 rad/s"
        }
        Scenario::NoiseDisturbance => {
            "thesis Figs 3-14–3-16: errors on the order of 0.006 rad and 0.13 rad/s, peaks from the \
             150 in·lbf fin disturbance (here 1.145 × the fin actuator's limit); §4.1: < 1 % \
             average error"
        }
        Scenario::HighNoise => {
            "thesis Figs 3-20–3-21: performance degrades visibly (no numbers given)"
        }
        Scenario::ModelOver | Scenario::ModelUnder => {
            "thesis Figs 3-22–3-27: tracking stays under 1 % average error (≤ 0.003 rad, ≤ 0.019 rad/s)"
        }
        Scenario::Saturation => {
            "thesis Fig. 3-11: efforts \"fall easily within\" u_max; §4.2: saturation \"easily taken care of in software\""
        }
        Scenario::Digital => {
            "thesis §3.6.1: the 100 Hz zero-order hold \"may have a significant effect\"; not simulated there"
        }
    }
}

/// Thesis figure numbers for [positions, velocities, errors, efforts, P/D efforts, noise,
/// disturbance] of a scenario (`None`: no counterpart in the thesis).
pub fn thesis_figures(s: Scenario) -> [Option<&'static str>; 7] {
    match s {
        Scenario::Nominal => [
            Some("3-8"),
            Some("3-9"),
            Some("3-10"),
            Some("3-11"),
            None,
            None,
            None,
        ],
        Scenario::NoiseDisturbance => [
            Some("3-14"),
            Some("3-15"),
            Some("3-16"),
            Some("3-18"),
            Some("3-17"),
            Some("3-12"),
            Some("3-13"),
        ],
        Scenario::HighNoise => [
            Some("3-20"),
            Some("3-21"),
            None,
            None,
            None,
            Some("3-19"),
            None,
        ],
        Scenario::ModelOver => [
            Some("3-22"),
            Some("3-23"),
            Some("3-24"),
            None,
            None,
            None,
            None,
        ],
        Scenario::ModelUnder => [
            Some("3-25"),
            Some("3-26"),
            Some("3-27"),
            None,
            None,
            None,
            None,
        ],
        Scenario::Saturation | Scenario::Digital => [None; 7],
    }
}

fn title(figure: Option<&str>, what: &str, context: &str) -> String {
    match figure {
        Some(f) => format!("Fig. {f}: {what} ({context})"),
        None => format!("{what} ({context}; no thesis counterpart)"),
    }
}

/// Joint `joint` (0-based) of a row-major `samples × joints` signal.
fn column(signal: &[f64], joints: usize, joint: usize) -> Vec<f64> {
    signal
        .iter()
        .skip(joint)
        .step_by(joints.max(1))
        .copied()
        .collect()
}

/// One panel per joint of row-major `samples × joints` signals sampled at `time` (s):
/// `actual` solid, `desired` dashed, the y axis labelled `label`.
pub fn tracking_figure(
    time: &[f64],
    joints: usize,
    actual: &[f64],
    desired: &[f64],
    label: &str,
    title: String,
) -> Figure {
    let mut f = Figure::new(title, "time (s)");
    for j in 0..joints {
        f.push(
            Panel::new(label)
                .titled(format!("link {}", j + 1))
                .with(
                    Series::new("desired", time.to_vec(), column(desired, joints, j))
                        .joint(j + 1)
                        .dashed(),
                )
                .with(Series::new("actual", time.to_vec(), column(actual, joints, j)).joint(j + 1)),
        );
    }
    f
}

/// Panels `(signal, y label, caption)`, each holding every joint of one row-major
/// `samples × joints` signal sampled at `time` (s).
pub fn joints_figure(
    time: &[f64],
    joints: usize,
    panels: &[(&[f64], &str, &str)],
    title: String,
) -> Figure {
    let mut f = Figure::new(title, "time (s)");
    for (signal, label, name) in panels {
        let mut p = Panel::new(*label).titled(*name);
        for j in 0..joints {
            p.push(
                Series::new(
                    format!("link {}", j + 1),
                    time.to_vec(),
                    column(signal, joints, j),
                )
                .joint(j + 1),
            );
        }
        f.push(p);
    }
    f
}

/// Writes `{stem}.csv` (the columns listed in the module docs) and the figures
/// `{stem}_{positions,velocities,errors,efforts,feedback}.png`, plus `{stem}_noise.png` and
/// `{stem}_disturbance.png` when the run has noise or a disturbance, into `dir` (created if
/// missing). `plant` names the plant in the titles. Returns the paths written, CSV first.
pub fn write_outputs(
    dir: &Path,
    stem: &str,
    scenario: Scenario,
    plant: &str,
    sim: &Simulation,
) -> Result<Vec<PathBuf>, CliError> {
    output_dir(dir)?;
    let tr = &sim.trace;
    let n = tr.joints;
    let name = scenario.name();
    let signals: [(&[f64], &str, &str); 11] = [
        (&tr.q, "q", "_rad"),
        (&tr.qd, "qd", "_rad_s"),
        (&tr.q_desired, "q_desired", "_rad"),
        (&tr.qd_desired, "qd_desired", "_rad_s"),
        (&tr.effort, "u", "_Nm"),
        (&tr.feedforward, "u_ff", "_Nm"),
        (&tr.proportional, "u_p", "_Nm"),
        (&tr.derivative, "u_d", "_Nm"),
        (&tr.position_noise, "noise_q", "_rad"),
        (&tr.velocity_noise, "noise_qd", "_rad_s"),
        (&tr.disturbance, "disturbance", "_Nm"),
    ];
    let mut header = vec!["t_s".to_string()];
    for (_, prefix, suffix) in &signals {
        header.extend(joint_columns(prefix, suffix, n));
    }
    let rows: Vec<Vec<f64>> = (0..tr.len())
        .map(|k| {
            let mut row = vec![tr.time[k]];
            for (s, _, _) in &signals {
                row.extend_from_slice(&s[k * n..(k + 1) * n]);
            }
            row
        })
        .collect();
    let csv_path = dir.join(format!("{stem}.csv"));
    write_csv(&csv_path, &header, &rows)?;
    let mut files = vec![csv_path];

    let figs = thesis_figures(scenario);
    let context = format!("computed torque, {name}, {plant} plant");
    let pos_err: Vec<f64> = tr.q_desired.iter().zip(&tr.q).map(|(d, a)| d - a).collect();
    let vel_err: Vec<f64> = tr
        .qd_desired
        .iter()
        .zip(&tr.qd)
        .map(|(d, a)| d - a)
        .collect();
    let mut figures = vec![
        (
            "positions",
            tracking_figure(
                &tr.time,
                n,
                &tr.q,
                &tr.q_desired,
                "angle (rad)",
                title(figs[0], "desired and actual joint angles", &context),
            ),
        ),
        (
            "velocities",
            tracking_figure(
                &tr.time,
                n,
                &tr.qd,
                &tr.qd_desired,
                "rate (rad/s)",
                title(figs[1], "desired and actual joint rates", &context),
            ),
        ),
        (
            "errors",
            joints_figure(
                &tr.time,
                n,
                &[
                    (&pos_err, "error (rad)", "position error q_d − q"),
                    (&vel_err, "error (rad/s)", "velocity error q′_d − q′"),
                ],
                title(figs[2], "position and velocity errors", &context),
            ),
        ),
        (
            "efforts",
            joints_figure(
                &tr.time,
                n,
                &[(&tr.effort, "torque (N·m)", "total control effort u")],
                title(figs[3], "control efforts", &context),
            ),
        ),
        (
            "feedback",
            joints_figure(
                &tr.time,
                n,
                &[
                    (&tr.proportional, "torque (N·m)", "proportional effort"),
                    (&tr.derivative, "torque (N·m)", "derivative effort"),
                ],
                title(
                    figs[4],
                    "proportional and derivative control efforts",
                    &context,
                ),
            ),
        ),
    ];
    if tr
        .position_noise
        .iter()
        .chain(&tr.velocity_noise)
        .any(|v| *v != 0.0)
    {
        figures.push((
            "noise",
            joints_figure(
                &tr.time,
                n,
                &[
                    (&tr.position_noise, "error (rad)", "position sensor"),
                    (&tr.velocity_noise, "error (rad/s)", "velocity sensor"),
                ],
                title(figs[5], "measurement noise", &context),
            ),
        ));
    }
    if tr.disturbance.iter().any(|v| *v != 0.0) {
        figures.push((
            "disturbance",
            joints_figure(
                &tr.time,
                n,
                &[(&tr.disturbance, "torque (N·m)", "input torque disturbance")],
                title(figs[6], "input disturbance", &context),
            ),
        ));
    }
    for (what, fig) in figures {
        let path = dir.join(format!("{stem}_{what}.png"));
        fig.save_png(&path, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
        files.push(path);
    }
    Ok(files)
}

/// One closed-loop run of `scenario` on `plant` for `seconds` s (noise seeded with `seed`;
/// from rest with the first period excluded when `from_rest`; at exactly `step` s if given,
/// otherwise at the step the closed loop can bear), reporting bad settings against the flags
/// that set them.
#[allow(clippy::too_many_arguments)]
pub fn run_scenario(
    model: &dyn dynamics::Dynamics,
    trajectory: &JointTrajectory,
    u: &control::actuator::ActuatorLimits,
    scenario: Scenario,
    plant: PlantKind,
    seconds: f64,
    seed: u64,
    from_rest: bool,
    step: Option<f64>,
) -> Result<Simulation, CliError> {
    let config = scenario_config(
        trajectory, u, scenario, plant, seconds, seed, from_rest, step,
    );
    simulation::simulate(model, trajectory, u, &config)
        .map_err(|e| setting_error(e, &config, seconds, step.is_some()))
}

/// The settings of [`run_scenario`]: the scenario's, with the thesis's fin disturbance carried
/// over to this vehicle's last joint and limit ([`TorqueDisturbance::thesis_share`]).
#[allow(clippy::too_many_arguments)]
pub fn scenario_config(
    trajectory: &JointTrajectory,
    u: &control::actuator::ActuatorLimits,
    scenario: Scenario,
    plant: PlantKind,
    seconds: f64,
    seed: u64,
    from_rest: bool,
    step: Option<f64>,
) -> SimulationConfig {
    let mut config: SimulationConfig = scenario.config();
    config.duration = seconds;
    config.plant = plant;
    if let Some(h) = step {
        config.step = h;
        config.step_rule = StepRule::Fixed;
    }
    if let Some(noise) = config.noise.as_mut() {
        noise.seed = seed;
    }
    if from_rest {
        config = config.from_rest(trajectory.period());
    }
    if let Some(d) = config.disturbance.as_mut() {
        // The thesis's disturbance acts on the caudal fin, the last joint of any chain, with the
        // same share of that actuator's limit as 150 in·lbf of the VCUUV fin's 131 in·lbf.
        let fin = trajectory.joints().saturating_sub(1);
        let onset = d.onset;
        *d = TorqueDisturbance {
            onset,
            ..TorqueDisturbance::thesis_share(fin, u.u_max()[fin])
        };
        if d.onset >= seconds {
            // Keep the disturbance inside short runs: half-way, on the step grid.
            d.onset = ((0.5 * seconds / config.step).round() * config.step).max(0.0);
        }
    }
    config
}

/// A simulation error as the command line reports it: a bad setting against the flag that set
/// it (`--seconds`, `--step` when `fixed_step`), anything else as one line.
pub fn setting_error(
    e: SimulationError,
    config: &SimulationConfig,
    seconds: f64,
    fixed_step: bool,
) -> CliError {
    match e {
        SimulationError::InvalidSetting {
            field: "duration", ..
        } => CliError::Argument {
            flag: "--seconds",
            problem: format!(
                "must be a positive multiple of the {} s step grid, got {seconds}",
                config.step
            ),
        },
        SimulationError::InvalidSetting {
            field: "metrics_start",
            ..
        } => CliError::Argument {
            flag: "--seconds",
            problem: "with --start rest the run must be longer than one gait period".into(),
        },
        SimulationError::InvalidSetting {
            field,
            value,
            requirement,
        } if fixed_step => CliError::Argument {
            flag: "--step",
            problem: format!(
                "{} s does not fit the run: {field} = {value} s {requirement}",
                config.step
            ),
        },
        other => CliError::Numeric(other.to_string()),
    }
}

/// Runs `fishdyn simulate`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let seconds = positive("--seconds", args.seconds)?;
    let step = args.step.map(|h| positive("--step", h)).transpose()?;
    let v = vehicle::load(args.geometry.as_deref())?;
    let (model, linear) = linear_model(&v)?;
    let u = limits(&v)?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let scenario = args.scenario.scenario();
    let plant_kind = match args.plant {
        PlantArg::Linear => PlantKind::Linear,
        PlantArg::Nonlinear => PlantKind::Nonlinear,
    };
    let sim = run_scenario(
        &model,
        &trajectory,
        &u,
        scenario,
        plant_kind,
        seconds,
        args.seed,
        args.start == StartArg::Rest,
        step,
    )?;
    let plant = match args.plant {
        PlantArg::Linear => "linear",
        PlantArg::Nonlinear => "nonlinear",
    };
    let files: Vec<String> = match &args.out {
        Some(dir) => write_outputs(
            dir,
            &format!("simulate_{}", scenario.name()),
            scenario,
            plant,
            &sim,
        )?
        .iter()
        .map(|p| p.display().to_string())
        .collect(),
        None => Vec::new(),
    };
    // A digital run that completes although its sampled loop is unstable was held bounded
    // only by saturation and the converter's clip.
    let sampled_radius = match scenario.config().timing {
        ControllerTiming::Digital { rate, .. } => control::stability::sampled_loop_eigenvalues(
            linear.a(),
            linear.b(),
            sim.controller.lqr().gain(),
            rate,
        )
        .and_then(|z| control::stability::spectral_radius(&z))
        .map(|(_, r)| r),
        ControllerTiming::Continuous => None,
    };
    let m = &sim.metrics;
    let start = match args.start {
        StartArg::Desired => "desired",
        StartArg::Rest => "rest",
    };
    if args.json {
        let out = json!({
            "mean_pos_err": m.mean_pos_err,
            "max_pos_err": m.max_pos_err,
            "mean_vel_err": m.mean_vel_err,
            "max_vel_err": m.max_vel_err,
            "peak_effort": m.peak_effort,
            "scenario": scenario.name(),
            "plant": plant,
            "seconds": m.window_end,
            "start": start,
            "metrics_window_s": [m.window_start, m.window_end],
            "u_max": u.u_max(),
            "u_max_source": u.source().to_string(),
            "saturated_fraction": sim.saturated_fraction,
            "files": files,
            "step_s": sim.step.step,
            "step_grid_s": sim.step.grid,
            "step_divisions": sim.step.divisions,
            "step_rule": match sim.step.rule {
                StepRule::Stable => "stable",
                StepRule::Fixed => "fixed",
            },
            "integrator": match sim.step.method {
                Integrator::Exponential => "exponential",
                Integrator::Rk4 => "rk4",
            },
            "step_reason": sim.step.reason(),
            "step_limiting_pole": sim.step.limiting.map(|l| [l.re, l.im]),
            "step_h_lambda": sim.step.h_lambda(),
            "sampled_loop_spectral_radius": sampled_radius,
        });
        return super::print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ));
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "computed-torque tracking of {} at {} Hz: scenario {}, {plant} plant, {} s, start {start}",
        v.name,
        v.gait.frequency,
        scenario.name(),
        m.window_end
    );
    if m.window_start > 0.0 {
        let _ = writeln!(
            text,
            "metrics over t ∈ [{}, {}] s: the first cycle (start-up transient from rest) is EXCLUDED",
            m.window_start, m.window_end
        );
    } else {
        let _ = writeln!(
            text,
            "metrics over the whole run t ∈ [0, {}] s (nothing excluded)",
            m.window_end
        );
    }
    let _ = writeln!(text, "{}", thesis_claim(scenario));
    let _ = writeln!(text, "{}", limits_label(&u));
    if let Some(r) = sampled_radius.filter(|r| *r >= 1.0) {
        let _ = writeln!(
            text,
            "warning: the sampled loop is unstable (|z| = {r:.3} > 1); this run stayed bounded \
             only through saturation and the converter's clip, so its numbers describe a loop \
             out of control"
        );
    }
    let _ = writeln!(
        text,
        "step {}{}",
        sim.step.reason(),
        if args.step.is_some() { " [--step]" } else { "" }
    );
    let _ = writeln!(
        text,
        "joint  mean|e_q| (rad)  max|e_q| (rad)  mean|e_v| (rad/s)  max|e_v| (rad/s)  peak |u| (N·m)  u_max (N·m)  saturated  1% spec"
    );
    for i in 0..m.mean_pos_err.len() {
        let ok = m.mean_pos_err[i] <= SPEC_POSITION && m.mean_vel_err[i] <= SPEC_VELOCITY;
        let _ = writeln!(
            text,
            "{:>5}  {:>15.3e}  {:>14.3e}  {:>17.3e}  {:>16.3e}  {:>14.2}  {:>11.2}  {:>8.1}%  {}",
            i + 1,
            m.mean_pos_err[i],
            m.max_pos_err[i],
            m.mean_vel_err[i],
            m.max_vel_err[i],
            m.peak_effort[i],
            u.u_max()[i],
            100.0 * sim.saturated_fraction[i],
            if ok { "met" } else { "NOT met" }
        );
    }
    let _ = writeln!(
        text,
        "peak |u| in in·lbf: {}",
        m.peak_effort
            .iter()
            .map(|x| format!("{:.1}", x / IN_LBF))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for f in &files {
        let _ = writeln!(text, "wrote {f}");
    }
    super::print(&text)
}
