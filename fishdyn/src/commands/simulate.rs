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
//! `u_max_source`, `evaluator` (which model evaluated the dynamics), `saturated_fraction`, `files`, and the step: `step_s`, `step_grid_s`,
//! `step_divisions`, `step_rule` (`"stable"` or `"fixed"`), `integrator` (`"exponential"` or
//! `"rk4"`), `step_reason`, `step_limiting_pole` (`[re, im]`, rad/s, or null) and
//! `step_h_lambda` (`h·|λ|` of that pole); `sampled_loop_spectral_radius` for the digital
//! controller (null otherwise); `meets_spec` (every joint within docs/model.md §8.3's 1 %
//! specification) and `spec` (`mean_pos_err_rad`, `mean_vel_err_rad_s`: its bounds).

use control::actuator::ActuatorLimits;
use control::plant::{LinearModel, PlantKind};
use control::simulation::{self, ControllerTiming, Scenario, Simulation, StepRule};
use control::stability::Integrator;
use fishdyn::error::{positive, setting_error};
use fishdyn::files::tracking::write_outputs;
use fishdyn::output::print;
use fishdyn::table::Table;
use fishdyn::text::limits_label;
use fishdyn::vehicle::limits;
use fishdyn::{CliError, GeometryArgs};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;
use study::design::linear_model;
use study::tracking::{RunSettings, SPEC_POSITION, SPEC_VELOCITY, scenario_config, thesis_claim};
use swim::gait::JointTrajectory;

/// `--scenario` values: the scenarios' own names ([`Scenario::name`]), so the command line
/// and `control` cannot disagree.
fn scenario_parser() -> impl clap::builder::TypedValueParser<Value = Scenario> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(Scenario::ALL.map(Scenario::name))
        .try_map(|name| Scenario::from_name(&name).ok_or(format!("no scenario '{name}'")))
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
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Robustness scenario (docs/model.md §8): nominal, noise-disturbance, high-noise,
    /// model-over, model-under, saturation, digital.
    #[arg(long, value_parser = scenario_parser(), default_value = "nominal")]
    pub scenario: Scenario,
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

/// Runs `fishdyn simulate`: parse, simulate, write the files, print JSON or the table.
pub fn run(args: &Args) -> Result<(), CliError> {
    let seconds = positive("--seconds", args.seconds)?;
    let step = args.step.map(|h| positive("--step", h)).transpose()?;
    let v = args.geometry.load_for_water()?;
    let (model, linear) = linear_model(&v)?;
    let u = limits(&v)?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let scenario = args.scenario;
    let plant_kind = match args.plant {
        PlantArg::Linear => PlantKind::Linear,
        PlantArg::Nonlinear => PlantKind::Nonlinear,
    };
    let config = scenario_config(
        &trajectory,
        &u,
        scenario,
        &RunSettings {
            plant: plant_kind,
            seconds,
            seed: args.seed,
            from_rest: args.start == StartArg::Rest,
            step,
        },
    );
    let sim = simulation::simulate(&model, &trajectory, &u, &config)
        .map_err(|e| setting_error(e, &config, seconds, step.is_some()))?;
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
    let run = Run {
        vehicle: &v,
        evaluator: model.evaluator(),
        limits: &u,
        sim: &sim,
        scenario,
        plant,
        start: match args.start {
            StartArg::Desired => "desired",
            StartArg::Rest => "rest",
        },
        fixed_step: args.step.is_some(),
        sampled_radius: sampled_radius(scenario, &linear, &sim),
        files,
    };
    if args.json {
        return print(&format!(
            "{}\n",
            serde_json::to_string(&json_output(&run)).expect("finite numbers serialize")
        ));
    }
    print(&text_output(&run))
}

/// A finished run and what the output says about it.
struct Run<'a> {
    vehicle: &'a Vehicle,
    evaluator: &'a str,
    limits: &'a ActuatorLimits,
    sim: &'a Simulation,
    scenario: Scenario,
    plant: &'static str,
    start: &'static str,
    /// Whether `--step` fixed the step.
    fixed_step: bool,
    sampled_radius: Option<f64>,
    files: Vec<String>,
}

/// The spectral radius of the digital controller's sampled loop (`None` for a continuous
/// controller): a digital run that completes although it is above 1 was held bounded only by
/// saturation and the converter's clip.
fn sampled_radius(scenario: Scenario, linear: &LinearModel, sim: &Simulation) -> Option<f64> {
    match scenario.config().timing {
        ControllerTiming::Digital { rate, .. } => control::stability::sampled_loop_eigenvalues(
            linear.a(),
            linear.b(),
            sim.controller.lqr().gain(),
            rate,
        )
        .and_then(|z| control::stability::spectral_radius(&z))
        .map(|(_, r)| r),
        ControllerTiming::Continuous => None,
    }
}

/// The `--json` object (the keys of the module docs).
fn json_output(r: &Run) -> serde_json::Value {
    let (m, sim, u) = (&r.sim.metrics, r.sim, r.limits);
    json!({
        "mean_pos_err": m.mean_pos_err,
        "max_pos_err": m.max_pos_err,
        "mean_vel_err": m.mean_vel_err,
        "max_vel_err": m.max_vel_err,
        "peak_effort": m.peak_effort,
        "scenario": r.scenario.name(),
        "plant": r.plant,
        "seconds": m.window_end,
        "start": r.start,
        "metrics_window_s": [m.window_start, m.window_end],
        "u_max": u.u_max(),
        "u_max_source": u.source().to_string(),
        "evaluator": r.evaluator,
        "saturated_fraction": sim.saturated_fraction,
        "files": r.files,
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
        "sampled_loop_spectral_radius": r.sampled_radius,
        "meets_spec": m.meets_spec(),
        "spec": {
            "mean_pos_err_rad": SPEC_POSITION,
            "mean_vel_err_rad_s": SPEC_VELOCITY,
        },
    })
}

/// The table printed without `--json`.
fn text_output(r: &Run) -> String {
    let (m, sim, u, v) = (&r.sim.metrics, r.sim, r.limits, r.vehicle);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "computed-torque tracking of {} at {} Hz: scenario {}, {} plant, {} s, start {}",
        v.name,
        v.gait.frequency,
        r.scenario.name(),
        r.plant,
        m.window_end,
        r.start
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
    let _ = writeln!(text, "{}", thesis_claim(r.scenario));
    let _ = writeln!(text, "{}", limits_label(u));
    if let Some(radius) = r.sampled_radius.filter(|radius| *radius >= 1.0) {
        let _ = writeln!(
            text,
            "warning: the sampled loop is unstable (|z| = {radius:.3} > 1); this run stayed \
             bounded only through saturation and the converter's clip, so its numbers describe \
             a loop out of control"
        );
    }
    let _ = writeln!(
        text,
        "step {}{}",
        sim.step.reason(),
        if r.fixed_step { " [--step]" } else { "" }
    );
    let mut joints = Table::new(
        "",
        &[
            "joint",
            "mean|e_q| (rad)",
            "max|e_q| (rad)",
            "mean|e_v| (rad/s)",
            "max|e_v| (rad/s)",
            "peak |u| (N·m)",
            "u_max (N·m)",
            "saturated",
            "1% spec",
        ],
    );
    for i in 0..m.mean_pos_err.len() {
        let ok = m.mean_pos_err[i] <= SPEC_POSITION && m.mean_vel_err[i] <= SPEC_VELOCITY;
        joints.row(vec![
            (i + 1).to_string(),
            format!("{:.3e}", m.mean_pos_err[i]),
            format!("{:.3e}", m.max_pos_err[i]),
            format!("{:.3e}", m.mean_vel_err[i]),
            format!("{:.3e}", m.max_vel_err[i]),
            format!("{:.2}", m.peak_effort[i]),
            format!("{:.2}", u.u_max()[i]),
            format!("{:.1}%", 100.0 * sim.saturated_fraction[i]),
            (if ok { "met" } else { "NOT met" }).to_string(),
        ]);
    }
    text.push_str(&joints.to_text());
    let _ = writeln!(
        text,
        "peak |u| in in·lbf: {}",
        m.peak_effort
            .iter()
            .map(|x| format!("{:.1}", x / IN_LBF))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for f in &r.files {
        let _ = writeln!(text, "wrote {f}");
    }
    text
}
