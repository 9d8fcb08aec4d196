//! Closed-loop computed-torque tracking of the gait (docs/model.md §8, thesis §3.6) in the
//! robustness scenarios: the run's settings and the errors they can raise, the thesis's claim
//! and figure numbers for each scenario, and the figures in the style of Figs. 3-8 to 3-27.
//! `fishdyn simulate` prints one run; section 5 of the report shows every run of
//! [`crate::report`].

use crate::error::CliError;
use crate::output::{joint_columns, output_dir, write_csv};
use control::plant::PlantKind;
use control::simulation::{
    self, Scenario, Simulation, SimulationConfig, SimulationError, StepRule, TorqueDisturbance,
};
use figures::{Figure, Panel, Series};
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

/// docs/model.md §8.3's 1 % specification: mean |position error| (rad) and mean |velocity
/// error| (rad/s), defined once in `control`.
pub use control::simulation::{SPEC_POSITION, SPEC_VELOCITY};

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
        fig.save_png(
            &path,
            FIGURE_SIZE.0,
            crate::output::figure_height(&fig, FIGURE_SIZE.1),
        )?;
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
