//! The files of a closed-loop computed-torque run ([`study::tracking`], docs/model.md §8,
//! thesis §3.6): its CSV and the figures in the style of Figs. 3-8 to 3-27. `fishdyn simulate`
//! writes one run's; section 5 of the report every run's of [`crate::report`].

use crate::error::CliError;
use crate::output::{joint_columns, output_dir, write_csv};
use control::simulation::{Scenario, Simulation};
use figures::{Figure, Panel, Series};
use std::path::{Path, PathBuf};
use study::tracking::thesis_figures;

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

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
    let csv_path = dir.join(format!("{stem}.csv"));
    write_run_csv(&csv_path, sim)?;
    let mut files = vec![csv_path];
    let figures = run_figures(scenario, plant, sim);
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

/// Writes the run's trace at `path` as CSV: `t_s`, then per signal one column per joint
/// (angles in rad, rates in rad/s, efforts, noise and disturbance in N·m or their sensor's
/// unit), as the module docs list them.
fn write_run_csv(path: &Path, sim: &Simulation) -> Result<(), CliError> {
    let tr = &sim.trace;
    let n = tr.joints;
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
    write_csv(path, &header, &rows)
}

/// The run's figures, each with its file suffix: positions (rad), velocities (rad/s),
/// errors, efforts and feedback (N·m), and noise and disturbance when the run has them,
/// titled with the thesis figure of `scenario` on the `plant` plant.
fn run_figures(scenario: Scenario, plant: &str, sim: &Simulation) -> Vec<(&'static str, Figure)> {
    let tr = &sim.trace;
    let n = tr.joints;
    let name = scenario.name();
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
    figures
}
