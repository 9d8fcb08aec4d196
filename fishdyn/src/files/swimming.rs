//! The files of the vehicle swimming free (docs/model.md §11, [`study::swimming`]): the CSV
//! and figures of a run of [`freeswim::swimming::swim`]. `fishdyn swim` writes one run's;
//! section 8 of the report ([`crate::report`]) those of the gait, a tail bias each way and a
//! heading step.

use crate::error::CliError;
use crate::output::{joint_columns, output_dir, write_csv};
use figures::{Aspect, Figure, Panel, Series, ShapePlot};
use freeswim::swimming::{Outcome, Trace};
use std::path::{Path, PathBuf};

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 700);

/// Writes the samples of `trace` as CSV: `t_s, x_m, y_m, heading_deg, surge_m_s, sway_m_s,
/// yaw_rate_deg_s, bias_deg, heading_ref_deg, tau1_n_m…`.
pub fn write_trace_csv(path: &Path, trace: &Trace) -> Result<(), CliError> {
    let n = trace.torque.len() / trace.time.len().max(1);
    let mut header: Vec<String> = [
        "t_s",
        "x_m",
        "y_m",
        "heading_deg",
        "surge_m_s",
        "sway_m_s",
        "yaw_rate_deg_s",
        "bias_deg",
        "heading_ref_deg",
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    header.extend(joint_columns("tau", "_n_m", n));
    let rows: Vec<Vec<f64>> = (0..trace.time.len())
        .map(|k| {
            let mut r = vec![
                trace.time[k],
                trace.x[k],
                trace.y[k],
                trace.heading[k].to_degrees(),
                trace.surge[k],
                trace.sway[k],
                trace.yaw_rate[k].to_degrees(),
                trace.bias[k].to_degrees(),
                trace.reference[k].to_degrees(),
            ];
            r.extend_from_slice(&trace.torque[k * n..(k + 1) * n]);
            r
        })
        .collect();
    write_csv(path, &header, &rows)
}

fn degrees(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

/// The path of joint 1 in the world plane of each run `(label, trace)`, equal axes, m.
#[must_use]
pub fn path_figure(name: &str, runs: &[(&str, &Trace)]) -> ShapePlot {
    let mut plot = ShapePlot::new(
        format!("{name} swimming free: path of joint 1"),
        "X (m)",
        "Y (m)",
    )
    .aspect(Aspect::Equal);
    for (k, (label, tr)) in runs.iter().enumerate() {
        plot.push(Series::new(*label, tr.x.clone(), tr.y.clone()).joint(k + 1));
    }
    plot
}

/// Heading with its reference (dashed), and the tail bias, against time, °.
#[must_use]
pub fn heading_figure(name: &str, trace: &Trace) -> Figure {
    let t = &trace.time;
    Figure::new(format!("{name} heading and tail bias"), "time, t (s)")
        .with(
            Panel::new("heading ψ (°)")
                .with(Series::new("heading", t.clone(), degrees(&trace.heading)))
                .with(Series::new("reference", t.clone(), degrees(&trace.reference)).dashed()),
        )
        .with(Panel::new("tail bias b (°)").with(Series::new(
            "bias",
            t.clone(),
            degrees(&trace.bias),
        )))
}

/// Surge speed of joint 1 of each run against time, m/s.
#[must_use]
pub fn speed_figure(name: &str, runs: &[(&str, &Trace)]) -> Figure {
    Figure::new(format!("{name} forward speed"), "time, t (s)").with(speed_panel(runs))
}

fn speed_panel(runs: &[(&str, &Trace)]) -> Panel {
    let mut p = Panel::new("surge speed of joint 1 (m/s)");
    for (k, (label, tr)) in runs.iter().enumerate() {
        p.push(Series::new(*label, tr.time.clone(), tr.surge.clone()).joint(k + 1));
    }
    p
}

/// Heading (°) and surge speed (m/s) of each run against time.
#[must_use]
pub fn heading_and_speed_figure(name: &str, runs: &[(&str, &Trace)]) -> Figure {
    let mut heading = Panel::new("heading ψ (°)");
    for (k, (label, tr)) in runs.iter().enumerate() {
        heading.push(Series::new(*label, tr.time.clone(), degrees(&tr.heading)).joint(k + 1));
    }
    Figure::new(format!("{name} heading and forward speed"), "time, t (s)")
        .with(heading)
        .with(speed_panel(runs))
}

/// The forebody's recoil: joint 1's sway speed (m/s) and the yaw rate (°/s) against time.
#[must_use]
pub fn recoil_figure(name: &str, trace: &Trace) -> Figure {
    Figure::new(format!("{name} recoil of the forebody"), "time, t (s)")
        .with(Panel::new("sway speed of joint 1 (m/s)").with(Series::new(
            "sway",
            trace.time.clone(),
            trace.sway.clone(),
        )))
        .with(Panel::new("yaw rate ψ̇ (°/s)").with(Series::new(
            "yaw rate",
            trace.time.clone(),
            degrees(&trace.yaw_rate),
        )))
}

/// Saves `figure` as a PNG of the module's size.
pub fn save(figure: &Figure, path: &Path) -> Result<(), CliError> {
    figure.save_png(path, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    Ok(())
}

/// Saves `plot` as a PNG of the module's size.
pub fn save_shape(plot: &ShapePlot, path: &Path) -> Result<(), CliError> {
    plot.save_png(path, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    Ok(())
}

/// The files of `fishdyn swim` in `dir` (created if missing): `swim.csv`, `swim_path.png`,
/// `swim_heading.png`, `swim_speed.png`, `swim_recoil.png`, in that order.
pub fn write_outputs(dir: &Path, out: &Outcome, name: &str) -> Result<Vec<PathBuf>, CliError> {
    output_dir(dir)?;
    let tr = &out.trace;
    let csv = dir.join("swim.csv");
    write_trace_csv(&csv, tr)?;
    let path = dir.join("swim_path.png");
    save_shape(&path_figure(name, &[("joint 1", tr)]), &path)?;
    let heading = dir.join("swim_heading.png");
    save(&heading_figure(name, tr), &heading)?;
    let speed = dir.join("swim_speed.png");
    save(&speed_figure(name, &[("surge", tr)]), &speed)?;
    let recoil = dir.join("swim_recoil.png");
    save(&recoil_figure(name, tr), &recoil)?;
    Ok(vec![csv, path, heading, speed, recoil])
}
