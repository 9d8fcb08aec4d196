//! The files of the thesis's rejected integrator-LQR design ([`study::design`], eqs
//! 3.15–3.16): its step response (Fig. 3-2) and its tracking of the swimming command
//! (Figs. 3-3 to 3-6). `fishdyn lqr` writes them; section 4 of the report shows them.

use crate::error::CliError;
use std::path::{Path, PathBuf};
use study::design::{IntegratorStudy, RECORD_INTERVAL, STEP_AMPLITUDE};

/// Writes the integrator study into `dir` (created if missing): `lqr_step.csv` and
/// `fig3-2_lqr_step.png`; `lqr_tracking.csv` (`t_s`, per joint `q{j}_rad`, `qd{j}_rad_s`,
/// `q_desired{j}_rad`, `qd_desired{j}_rad_s`, `u{j}_Nm`) and `fig3-3_lqr_positions.png`,
/// `fig3-4_lqr_velocities.png`, `fig3-5_lqr_efforts.png`, `fig3-6_lqr_errors.png`. Returns
/// the paths written.
pub fn write_integrator_outputs(
    dir: &Path,
    study: &IntegratorStudy,
    name: &str,
) -> Result<Vec<PathBuf>, CliError> {
    crate::output::output_dir(dir)?;
    let mut files = write_step_response(dir, study, name)?;
    files.extend(write_swimming_tracking(dir, study, name)?);
    Ok(files)
}

/// Writes the step response into `dir`: `lqr_step.csv` (`t_s`, per joint `q{j}_rad`,
/// `qd{j}_rad_s`, `q_reference{j}_rad`, `u{j}_Nm`) and `fig3-2_lqr_step.png`, the joint
/// angles (rad) and actuator torques (N·m) of `name`; returns the two paths.
fn write_step_response(
    dir: &Path,
    study: &IntegratorStudy,
    name: &str,
) -> Result<Vec<PathBuf>, CliError> {
    use crate::output::{joint_columns, write_csv};
    use figures::{Figure, Panel, Series};
    let n = study.step.joints;
    let mut files = Vec::new();

    // The step response is integrated at 0.1 ms; record it at the tracking run's interval.
    let step = &study.step;
    let stride = match step.time.as_slice() {
        [t0, t1, ..] if t1 > t0 => ((RECORD_INTERVAL / (t1 - t0)).round() as usize).max(1),
        _ => 1,
    };
    let samples: Vec<usize> = (0..step.time.len()).step_by(stride).collect();
    let sampled = |signal: &[f64], j: usize| -> Vec<f64> {
        samples.iter().map(|&k| signal[k * n + j]).collect()
    };
    let step_time: Vec<f64> = samples.iter().map(|&k| step.time[k]).collect();
    let mut header = vec!["t_s".to_owned()];
    header.extend(joint_columns("q", "_rad", n));
    header.extend(joint_columns("qd", "_rad_s", n));
    header.extend(joint_columns("q_reference", "_rad", n));
    header.extend(joint_columns("u", "_Nm", n));
    let rows: Vec<Vec<f64>> = samples
        .iter()
        .map(|&k| {
            let mut row = vec![step.time[k]];
            for s in [&step.q, &step.qd, &step.reference, &step.effort] {
                row.extend_from_slice(&s[k * n..(k + 1) * n]);
            }
            row
        })
        .collect();
    let path = dir.join("lqr_step.csv");
    write_csv(&path, &header, &rows)?;
    files.push(path);
    let mut angles = Panel::new("joint angle (rad)").titled(format!(
        "{STEP_AMPLITUDE} rad step commanded on joint 1 at t = 0 (thesis: 0.35 s rise, 22 % overshoot)"
    ));
    angles.push(
        Series::new(
            "q_r1 (command)",
            step_time.clone(),
            sampled(&step.reference, 0),
        )
        .joint(1)
        .dashed(),
    );
    let mut efforts = Panel::new("actuator torque (N·m)");
    for j in 0..n {
        angles.push(
            Series::new(
                format!("q{}", j + 1),
                step_time.clone(),
                sampled(&step.q, j),
            )
            .joint(j + 1),
        );
        efforts.push(
            Series::new(
                format!("u{}", j + 1),
                step_time.clone(),
                sampled(&step.effort, j),
            )
            .joint(j + 1),
        );
    }
    let figure = Figure::new(
        format!(
            "Fig. 3-2: {name} integrator LQR, response to a {STEP_AMPLITUDE} rad step on link 1"
        ),
        "time (s)",
    )
    .with(angles)
    .with(efforts);
    let path = dir.join("fig3-2_lqr_step.png");
    figure.save_png(&path, 1000, crate::output::figure_height(&figure, 700))?;
    files.push(path);
    Ok(files)
}

/// Writes the tracking of the swimming command from rest into `dir`: `lqr_tracking.csv`
/// and Figs. 3-3 to 3-6 of `name` (positions in rad, velocities in rad/s, efforts in N·m,
/// errors); returns the five paths.
fn write_swimming_tracking(
    dir: &Path,
    study: &IntegratorStudy,
    name: &str,
) -> Result<Vec<PathBuf>, CliError> {
    use crate::files::tracking::{joints_figure, tracking_figure};
    use crate::output::{joint_columns, write_csv};
    let n = study.step.joints;
    let mut files = Vec::new();
    let tr = &study.tracking;
    let mut header = vec!["t_s".to_owned()];
    header.extend(joint_columns("q", "_rad", n));
    header.extend(joint_columns("qd", "_rad_s", n));
    header.extend(joint_columns("q_desired", "_rad", n));
    header.extend(joint_columns("qd_desired", "_rad_s", n));
    header.extend(joint_columns("u", "_Nm", n));
    let rows: Vec<Vec<f64>> = (0..tr.time.len())
        .map(|k| {
            let mut row = vec![tr.time[k]];
            for s in [
                &tr.q,
                &tr.qd,
                &tr.reference,
                &study.tracking_rate,
                &tr.effort,
            ] {
                row.extend_from_slice(&s[k * n..(k + 1) * n]);
            }
            row
        })
        .collect();
    let path = dir.join("lqr_tracking.csv");
    write_csv(&path, &header, &rows)?;
    files.push(path);
    let context = format!("{name}, integrator LQR, swimming command from rest");
    let tracking = |actual: &[f64], desired: &[f64], label: &str, title: String| {
        tracking_figure(&tr.time, n, actual, desired, label, title)
    };
    let joints =
        |panels: &[(&[f64], &str, &str)], title: String| joints_figure(&tr.time, n, panels, title);
    let pos_err: Vec<f64> = tr.reference.iter().zip(&tr.q).map(|(d, a)| d - a).collect();
    let vel_err: Vec<f64> = study
        .tracking_rate
        .iter()
        .zip(&tr.qd)
        .map(|(d, a)| d - a)
        .collect();
    let figures = [
        (
            "fig3-3_lqr_positions.png",
            tracking(
                &tr.q,
                &tr.reference,
                "angle (rad)",
                format!("Fig. 3-3: desired and actual joint angles ({context})"),
            ),
        ),
        (
            "fig3-4_lqr_velocities.png",
            tracking(
                &tr.qd,
                &study.tracking_rate,
                "rate (rad/s)",
                format!("Fig. 3-4: desired and actual joint rates ({context})"),
            ),
        ),
        (
            "fig3-5_lqr_efforts.png",
            joints(
                &[(&tr.effort, "torque (N·m)", "control effort u = −K x")],
                format!("Fig. 3-5: control efforts ({context})"),
            ),
        ),
        (
            "fig3-6_lqr_errors.png",
            joints(
                &[
                    (&pos_err, "error (rad)", "position error q_d − q"),
                    (&vel_err, "error (rad/s)", "velocity error q′_d − q′"),
                ],
                format!("Fig. 3-6: position and velocity errors ({context})"),
            ),
        ),
    ];
    for (file, figure) in figures {
        let path = dir.join(file);
        figure.save_png(&path, 1000, crate::output::figure_height(&figure, 800))?;
        files.push(path);
    }
    Ok(files)
}
