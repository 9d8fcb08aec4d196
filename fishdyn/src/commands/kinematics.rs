//! `fishdyn kinematics`: the desired joint trajectories of the gait (docs/model.md §3).
//!
//! Fits the chain to Barrett's spine wave and caudal-fin motion ([`swim::gait`]) and writes,
//! into `--out` (default `./kinematics`, created if needed):
//!
//! * `kinematics.csv`: `t_s`, then `q1_rad…qN_rad`, `qd1_rad_s…`, `qdd1_rad_s2…`, sampled at
//!   `--rate` samples per second over `--cycles` periods from `t = 0`;
//! * `fig2-2_tail_shape.png`: the linkage at ten instants of one period (thesis Fig. 2-2);
//! * `fig2-14_joint_angles.png`: the relative joint angles over one period (thesis Fig. 2-14);
//! * `tail_shape.csv`: the data of Fig. 2-2 (`t_s`, `instant`, `point`, `x_m`, `y_m`).
//!
//! It prints each joint's amplitude (peak `|q_i|`) next to the thesis's stated values, the
//! spectral fit's truncation bound, the fin's peak angle of attack and the tip excursion.
//!
//! With `--json` it prints one JSON object instead of the table and writes no files unless
//! `--out` names a folder (`files` then lists them; it is empty otherwise). Keys (a public contract): `frequency_hz` (Hz), `amplitude_rad` (peak relative
//! joint angle per joint, rad), and also `period_s`, `harmonics`, `truncation_bound`
//! (`{"position_rad", "velocity_rad_s", "acceleration_rad_s2"}`),
//! `max_angle_of_attack_rad`, `tip_excursion_body_lengths` (peak-to-peak, linkage tip),
//! `spine_tip_excursion_body_lengths` (peak-to-peak, spine wave at the tip station),
//! `samples` and `files` (paths written).

use crate::error::CliError;
use crate::vehicle;
use figures::{Aspect, Figure, Panel, Series, ShapePlot};
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;

/// Largest number of time samples a command writes; beyond it `--rate`/`--cycles` are refused
/// rather than filling the disk (10⁶ rows is 10⁴ s at 100 Hz).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Pixel size of the time-history figures.
const FIGURE_SIZE: (u32, u32) = (1000, 700);

/// docs/model.md §3's chord-fit estimate of the VCUUV's relative joint amplitudes, degrees.
pub const MODEL_ESTIMATE_DEG: [f64; 4] = [1.5, 3.7, 6.2, 11.5];
/// The thesis's stated joint amplitudes (text of §2.2: "7–10° and 16°"), degrees, as text.
pub const THESIS_STATED_DEG: [&str; 4] = ["7–10", "7–10", "7–10", "16"];
/// Table 2.1: peak-to-peak caudal fin tip amplitude, body lengths.
pub const TABLE_2_1_TIP: f64 = 0.115;
/// Table 2.1: maximum angle of attack of the caudal fin, degrees.
pub const TABLE_2_1_ALPHA_DEG: f64 = 16.2;

/// Arguments of `fishdyn kinematics`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Geometry file (TOML); default: the embedded VCUUV.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Number of gait periods sampled into the CSV (> 0; fractions allowed).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub cycles: f64,
    /// Sampling rate of the CSV, samples per second (> 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 200.0,
        allow_hyphen_values = true
    )]
    pub rate: f64,
    /// Output directory (created if missing).
    /// Default `./kinematics`; with `--json`, no files unless given.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Checks that a command-line number is finite and positive.
pub fn positive(flag: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::Argument {
            flag,
            problem: format!("must be a positive number, got {value}"),
        })
    }
}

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
    let intervals = intervals as usize;
    Ok((0..=intervals).map(|k| k as f64 / rate).collect())
}

/// Creates `dir` (and its parents) if missing.
pub fn output_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.display().to_string(),
        source,
    })
}

/// Writes a CSV file with `header` and one row of numbers per entry of `rows`.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<(), CliError> {
    let io = |source: std::io::Error| CliError::Io {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(|e| io(e.into()))?;
    w.write_record(header).map_err(|e| io(e.into()))?;
    for row in rows {
        w.write_record(row.iter().map(|v| v.to_string()))
            .map_err(|e| io(e.into()))?;
    }
    w.flush().map_err(io)
}

/// Column names `{prefix}{j}{suffix}` for joints `1..=n`.
pub fn joint_columns(prefix: &str, suffix: &str, n: usize) -> impl Iterator<Item = String> {
    let (prefix, suffix) = (prefix.to_owned(), suffix.to_owned());
    (1..=n).map(move |j| format!("{prefix}{j}{suffix}"))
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
    angles_figure(trajectory, name)?.save_png(&angles_path, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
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

/// Runs `fishdyn kinematics`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = vehicle::load(args.geometry.as_deref())?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let n = trajectory.joints();
    let times = sample_times(trajectory.period(), args.cycles, args.rate)?;
    let out_dir = match (&args.out, args.json) {
        (Some(dir), _) => Some(dir.clone()),
        (None, false) => Some(PathBuf::from("kinematics")),
        (None, true) => None,
    };
    let files: Vec<String> = match &out_dir {
        Some(dir) => write_outputs(dir, &trajectory, &v.name, &times)?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };

    let bound = trajectory.truncation_error_bound();
    let amplitudes = trajectory.amplitudes();
    let alpha = trajectory.max_angle_of_attack();
    let tip = trajectory.tip_excursion();
    let spine_tip = trajectory.spine_tip_excursion();
    if args.json {
        let out = json!({
            "frequency_hz": trajectory.spine().frequency(),
            "amplitude_rad": amplitudes,
            "period_s": trajectory.period(),
            "harmonics": trajectory.harmonics(),
            "truncation_bound": {
                "position_rad": bound.position,
                "velocity_rad_s": bound.velocity,
                "acceleration_rad_s2": bound.acceleration,
            },
            "max_angle_of_attack_rad": alpha,
            "tip_excursion_body_lengths": tip,
            "spine_tip_excursion_body_lengths": spine_tip,
            "samples": times.len(),
            "files": files,
        });
        return super::print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ));
    }

    // The thesis's values describe the VCUUV's four joints; show them for four-link chains.
    let references = n == MODEL_ESTIMATE_DEG.len();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {n} links, gait {} Hz, U = {:.3} m/s ({:.3} body lengths/s)",
        v.name,
        trajectory.spine().frequency(),
        trajectory.speed(),
        trajectory.speed() / trajectory.body_length()
    );
    let _ = writeln!(text, "\nPeak relative joint angle |q_i| over a period");
    if references {
        let _ = writeln!(
            text,
            "joint  amplitude (rad)  amplitude (deg)  docs/model.md chord-fit estimate (deg)  thesis text (deg)"
        );
    } else {
        let _ = writeln!(text, "joint  amplitude (rad)  amplitude (deg)");
    }
    for (j, a) in amplitudes.iter().enumerate() {
        let _ = write!(text, "{:>5}  {:>15.4}  {:>15.2}", j + 1, a, a.to_degrees());
        if references {
            let _ = write!(
                text,
                "  {:>33.1}  {:>17}",
                MODEL_ESTIMATE_DEG[j], THESIS_STATED_DEG[j]
            );
        }
        text.push('\n');
    }
    if references {
        let _ = writeln!(
            text,
            "(the thesis's text states \"7–10° and 16°\"; docs/model.md §3 records the disagreement)"
        );
    }
    let _ = writeln!(
        text,
        "\nSpectral fit: {} harmonics from {} samples per period; truncation bound \
         |Δq| ≤ {:.2e} rad, |Δq̇| ≤ {:.2e} rad/s, |Δq̈| ≤ {:.2e} rad/s²",
        trajectory.harmonics(),
        trajectory.samples(),
        bound.position,
        bound.velocity,
        bound.acceleration
    );
    let _ = writeln!(
        text,
        "Caudal fin: peak angle of attack α_max = {:.2}° (Table 2.1: {TABLE_2_1_ALPHA_DEG}°; \
         a diagnostic, θ0 = {:.2}° is an input)",
        alpha.to_degrees(),
        v.gait.theta0.to_degrees()
    );
    let _ = writeln!(
        text,
        "Tip excursion, peak-to-peak: linkage {:.4} body lengths, spine wave at the tip {:.4} \
         (Table 2.1: {TABLE_2_1_TIP})",
        tip, spine_tip
    );
    let _ = writeln!(text, "\nWrote {} ({} samples)", files[0], times.len());
    for f in &files[1..] {
        let _ = writeln!(text, "Wrote {f}");
    }
    super::print(&text)
}
