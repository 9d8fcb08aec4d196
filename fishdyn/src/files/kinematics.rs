//! The files of the gait's desired joint trajectories (docs/model.md §3): sampled into the
//! tables `kinematics.csv` and `tail_shape.csv` and drawn as the thesis's Figs. 2-2 (the tail's
//! shape) and 2-14 (the joint angles); the thesis's stated amplitudes and Table 2.1's values
//! to set beside them are [`study::kinematics`]'s. `fishdyn kinematics` prints them; section 2
//! of the report shows them.

use crate::error::{CliError, positive};
use crate::output::{joint_columns, output_dir, write_csv};
use figures::{Aspect, Figure, Panel, Series, ShapePlot};
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;

/// Largest number of time samples a command writes; beyond it `--rate`/`--cycles` are refused
/// rather than filling the disk (10⁶ rows is 10⁴ s at 100 Hz).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Pixel size of the time-history figures.
const FIGURE_SIZE: (u32, u32) = (1000, 700);

/// Sample instants `t_k = k / rate` (s) for `k = 0, 1, …` up to and including `cycles`
/// periods of length `period` (s), to within a part in 10⁹ of a sample interval.
pub fn sample_times(period: f64, cycles: f64, rate: f64) -> Result<Vec<f64>, CliError> {
    let cycles = positive("--cycles", cycles)?;
    let rate = positive("--rate", rate)?;
    let intervals = (cycles * period * rate + 1e-9).floor();
    if !intervals.is_finite() || intervals >= MAX_SAMPLES as f64 {
        return Err(CliError::Argument {
            flag: "--rate",
            problem: format!(
                "{cycles} cycles at {rate} samples/s would be more than {MAX_SAMPLES} samples"
            ),
        });
    }
    Ok(study::kinematics::samples(period, cycles, rate))
}

/// Number of instants of one period drawn in Fig. 2-2.
const SHAPE_INSTANTS: usize = 10;

/// The linkage's joint and tip positions at [`SHAPE_INSTANTS`] instants of one period
/// (the data of Fig. 2-2): columns `t_s`, `instant`, `point` (0 = joint 1, N = tail tip),
/// `x_m`, `y_m`.
pub fn shape_table(trajectory: &JointTrajectory) -> Result<(Vec<String>, Vec<Vec<f64>>), CliError> {
    let period = trajectory.period();
    let header = ["t_s", "instant", "point", "x_m", "y_m"]
        .map(String::from)
        .to_vec();
    let mut rows = Vec::new();
    for j in 0..SHAPE_INSTANTS {
        let t = j as f64 * period / SHAPE_INSTANTS as f64;
        for (k, p) in trajectory.shape(t)?.points.iter().enumerate() {
            rows.push(vec![t, j as f64, k as f64, p[0], p[1]]);
        }
    }
    Ok((header, rows))
}

/// The desired trajectory sampled at `times` (s): columns `t_s`, then `q{j}_rad`,
/// `qd{j}_rad_s`, `qdd{j}_rad_s2` for every joint.
pub fn trajectory_table(
    trajectory: &JointTrajectory,
    times: &[f64],
) -> Result<(Vec<String>, Vec<Vec<f64>>), CliError> {
    let n = trajectory.joints();
    let mut header = vec!["t_s".to_owned()];
    header.extend(joint_columns("q", "_rad", n));
    header.extend(joint_columns("qd", "_rad_s", n));
    header.extend(joint_columns("qdd", "_rad_s2", n));
    let mut rows = Vec::with_capacity(times.len());
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for &t in times {
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd)?;
        let mut row = Vec::with_capacity(1 + 3 * n);
        row.push(t);
        row.extend_from_slice(&q);
        row.extend_from_slice(&qd);
        row.extend_from_slice(&qdd);
        rows.push(row);
    }
    Ok((header, rows))
}

/// Writes `kinematics.csv` (the trajectory at `times`), `tail_shape.csv` and the figures
/// `fig2-2_tail_shape.png` and `fig2-14_joint_angles.png` into `dir`; returns the paths.
pub fn write_outputs(
    dir: &Path,
    trajectory: &JointTrajectory,
    name: &str,
    times: &[f64],
) -> Result<Vec<PathBuf>, CliError> {
    output_dir(dir)?;
    let (header, rows) = trajectory_table(trajectory, times)?;
    let csv_path = dir.join("kinematics.csv");
    write_csv(&csv_path, &header, &rows)?;
    let (header, rows) = shape_table(trajectory)?;
    let shape_csv = dir.join("tail_shape.csv");
    write_csv(&shape_csv, &header, &rows)?;
    let shape_path = dir.join("fig2-2_tail_shape.png");
    shape_figure(trajectory, name)?.save_png(&shape_path, 1000, 600)?;
    let angles_path = dir.join("fig2-14_joint_angles.png");
    let angles = angles_figure(trajectory, name)?;
    let height = crate::output::figure_height(&angles, FIGURE_SIZE.1);
    angles.save_png(&angles_path, FIGURE_SIZE.0, height)?;
    Ok(vec![csv_path, shape_path, angles_path, shape_csv])
}

/// The tail's shape at ten instants of one period (thesis Fig. 2-2), metres.
pub fn shape_figure(trajectory: &JointTrajectory, name: &str) -> Result<ShapePlot, CliError> {
    let period = trajectory.period();
    let mut plot = ShapePlot::new(
        format!("Fig. 2-2: {name} tail shape at ten instants of one period"),
        "distance aft of joint 1, x (m)",
        "lateral displacement, y (m)",
    )
    .aspect(Aspect::Free);
    for j in 0..SHAPE_INSTANTS {
        let fraction = j as f64 / SHAPE_INSTANTS as f64;
        let shape = trajectory.shape(fraction * period)?;
        let (xs, ys): (Vec<f64>, Vec<f64>) = shape.points.iter().map(|p| (p[0], p[1])).unzip();
        plot.push(Series::new(format!("t = {fraction:.1} T"), xs, ys));
    }
    Ok(plot)
}

/// The relative joint angles over one period (thesis Fig. 2-14), radians.
pub fn angles_figure(trajectory: &JointTrajectory, name: &str) -> Result<Figure, CliError> {
    let n = trajectory.joints();
    let period = trajectory.period();
    let steps = 400;
    let t: Vec<f64> = (0..=steps)
        .map(|k| k as f64 * period / steps as f64)
        .collect();
    let mut q = vec![Vec::with_capacity(t.len()); n];
    for &ti in &t {
        let state = trajectory.eval(ti)?;
        for (column, v) in q.iter_mut().zip(state.q) {
            column.push(v);
        }
    }
    let mut figure = Figure::new(
        format!(
            "Fig. 2-14: {name} desired relative joint angles over one period ({} Hz)",
            trajectory.spine().frequency()
        ),
        "time, t (s)",
    );
    // The joint palette has eight colours: longer chains get one panel per eight joints.
    let per_panel = figures::JOINT_PALETTE.len();
    for (p, columns) in q.chunks(per_panel).enumerate() {
        let first = p * per_panel + 1;
        let mut panel = Panel::new("relative joint angle, q (rad)");
        if n > per_panel {
            panel = panel.titled(format!("joints {first}–{}", first + columns.len() - 1));
        }
        for (j, column) in columns.iter().enumerate() {
            panel.push(
                Series::new(format!("q{}", first + j), t.clone(), column.clone()).joint(j + 1),
            );
        }
        figure.push(panel);
    }
    Ok(figure)
}
