//! `fishdyn swim`: the vehicle swimming free (docs/model.md §11), a thin layer over
//! [`freeswim::swimming::swim`].
//!
//! The gait (at `--frequency`, default the file's) plus a constant tail bias (`--bias DEG`)
//! or a heading step tracked by the heading controller (`--heading-step DEG`, commanded at
//! 2 s) drives the floating forebody for `--duration` s, in the vehicle's water or, with
//! `--vacuum`, in none. Into `--out` (default `./swim`; with `--json` no files unless given)
//! it writes `swim.csv` (`t_s, x_m, y_m, heading_deg, surge_m_s, sway_m_s, yaw_rate_deg_s,
//! bias_deg, heading_ref_deg, tau1_n_m…`) and the figures `swim_path.png` (the path of
//! joint 1 in the plane), `swim_heading.png` (heading, reference and bias), `swim_speed.png`
//! (surge speed) and `swim_recoil.png` (sway speed and yaw rate).
//!
//! JSON keys (a public contract): `speed_m_s`, `speed_body_lengths_per_s`, `yaw_recoil_deg`
//! (peak-to-peak, steady state), `sway_recoil_m` (peak-to-peak), `turn_rate_deg_s` (positive
//! counter-clockwise), `path_radius_m` (`null` when not turning), with `--vacuum`
//! `momentum_drift_relative`, with `--heading-step` `heading_rise_s`,
//! `heading_overshoot_pct`, `heading_error_deg`; and `torque_peak_n_m`,
//! `torque_limit_n_m`, `torque_over_limit` (joints 1-based whose peak exceeds the limit),
//! `torque_window_peak_n_m` (steady window), `clamped_torque_peak_n_m` (the same joint motion
//! with the forebody clamped and towed at the mean speed; `null` with `--heading-step`),
//! `torque_change_clamped_to_free_pct`,
//! `frequency_hz`, `duration_s`, `window_start_s`, `medium`, `comparison` (Dewar and
//! Graham's 0.656 BL/s, the VCUUV's 1.2 m/s and 75°/s) and `files`.

use figures::{Aspect, Figure, Panel, Series, ShapePlot};
use fishdyn::{CliError, GeometryArgs};
use freeswim::Medium;
use freeswim::swimming::{Outcome, Settings, Steering, swim};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Time of the commanded heading step, s.
pub const HEADING_STEP_AT_S: f64 = 2.0;
/// Dewar and Graham's speed of the yellowfin tuna at 1 Hz, body lengths/s (thesis ref. [5]).
pub const DEWAR_GRAHAM_BL_S: f64 = 0.656;
/// The VCUUV's top speed in trials, m/s (Anderson and Chhabra 2002).
pub const VCUUV_SPEED_M_S: f64 = 1.2;
/// The VCUUV's top turn rate in trials, °/s (Anderson and Chhabra 2002).
pub const VCUUV_TURN_DEG_S: f64 = 75.0;
const FIGURE_SIZE: (u32, u32) = (1000, 700);

/// Arguments of `fishdyn swim`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Tail-beat frequency, Hz (default: the file's gait frequency).
    #[arg(long, value_name = "HZ", allow_hyphen_values = true)]
    pub frequency: Option<f64>,
    /// Constant tail bias, degrees (positive turns clockwise).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    pub bias: f64,
    /// Heading step commanded at 2 s, degrees (replaces --bias by the heading controller).
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub heading_step: Option<f64>,
    /// Duration, s.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 20.0,
        allow_hyphen_values = true
    )]
    pub duration: f64,
    /// Swim in vacuum: no water; reports the momentum drift.
    #[arg(long)]
    pub vacuum: bool,
    /// Output directory. Default `./swim`; with `--json`, no files unless given.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the text.
    #[arg(long)]
    pub json: bool,
}

fn finite(flag: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CliError::Argument {
            flag,
            problem: format!("must be a finite number, got {value}"),
        })
    }
}

/// Runs `fishdyn swim`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load()?;
    let medium = if args.vacuum {
        Medium::Vacuum
    } else {
        Medium::Water
    };
    let mut settings = Settings::of_vehicle(&v, medium);
    if let Some(f) = args.frequency {
        settings.frequency = fishdyn::error::positive("--frequency", f)?;
    }
    settings.duration = fishdyn::error::positive("--duration", args.duration)?;
    settings.steering = match args.heading_step {
        Some(step) => Steering::HeadingStep {
            step: finite("--heading-step", step)?.to_radians(),
            at: HEADING_STEP_AT_S,
        },
        None => Steering::Bias(finite("--bias", args.bias)?.to_radians()),
    };
    let out = swim(&v, &settings)?;
    let limits = control::actuator::ActuatorLimits::of_vehicle(&v)
        .ok()
        .map(|l| l.u_max().to_vec());
    let over: Vec<usize> = match &limits {
        Some(l) => (0..l.len())
            .filter(|&i| out.summary.peak_torque[i] > l[i])
            .map(|i| i + 1)
            .collect(),
        None => Vec::new(),
    };
    // Steady-window peak torques of the free body relative to the clamped forebody's.
    let change: Option<Vec<f64>> = out.summary.clamped_peak_torque.as_ref().map(|c| {
        c.iter()
            .zip(&out.summary.window_peak_torque)
            .map(|(c, f)| 100.0 * (f - c) / c)
            .collect()
    });
    let dir = match (&args.out, args.json) {
        (Some(d), _) => Some(d.clone()),
        (None, false) => Some(PathBuf::from("swim")),
        (None, true) => None,
    };
    let files: Vec<String> = match &dir {
        Some(d) => write_outputs(d, &out, &v.name)?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };
    let s = &out.summary;
    if args.json {
        let mut o = json!({
            "speed_m_s": s.speed,
            "speed_body_lengths_per_s": s.speed_body_lengths,
            "yaw_recoil_deg": s.yaw_recoil.to_degrees(),
            "sway_recoil_m": s.sway_recoil,
            "turn_rate_deg_s": s.turn_rate.to_degrees(),
            "path_radius_m": s.path_radius,
            "torque_peak_n_m": s.peak_torque,
            "torque_limit_n_m": limits,
            "torque_over_limit": over,
            "torque_window_peak_n_m": s.window_peak_torque,
            "clamped_torque_peak_n_m": s.clamped_peak_torque,
            "torque_change_clamped_to_free_pct": change,
            "frequency_hz": settings.frequency,
            "duration_s": settings.duration,
            "window_start_s": s.window_start,
            "medium": if args.vacuum { "vacuum" } else { "water" },
            "comparison": {
                "dewar_graham_body_lengths_per_s_at_1hz": DEWAR_GRAHAM_BL_S,
                "vcuuv_speed_m_s": VCUUV_SPEED_M_S,
                "vcuuv_turn_rate_deg_s": VCUUV_TURN_DEG_S,
            },
            "files": files,
        });
        if args.vacuum {
            o["momentum_drift_relative"] = json!(s.momentum_drift);
        }
        if let Some(h) = &s.heading {
            o["heading_rise_s"] = json!(h.rise);
            o["heading_overshoot_pct"] = json!(h.overshoot_pct);
            o["heading_error_deg"] = json!(h.error.to_degrees());
        }
        return fishdyn::output::print(&format!("{o:#}\n"));
    }
    let mut t = format!(
        "{} swimming free ({}, {} Hz, {} s; steady window from {:.1} s)\n",
        v.name,
        if args.vacuum { "vacuum" } else { "water" },
        settings.frequency,
        settings.duration,
        s.window_start
    );
    t += &format!(
        "  mean speed      {:.3} m/s = {:.3} body lengths/s (Dewar & Graham {DEWAR_GRAHAM_BL_S} BL/s at 1 Hz; VCUUV up to {VCUUV_SPEED_M_S} m/s)\n",
        s.speed, s.speed_body_lengths
    );
    t += &format!(
        "  turn rate       {:.2} °/s (VCUUV up to {VCUUV_TURN_DEG_S} °/s); path radius {}\n",
        s.turn_rate.to_degrees(),
        s.path_radius
            .map_or("— (straight)".to_owned(), |r| format!("{r:.2} m"))
    );
    t += &format!(
        "  recoil          yaw {:.2}° p-p, sway {:.4} m p-p\n",
        s.yaw_recoil.to_degrees(),
        s.sway_recoil
    );
    if args.vacuum {
        t += &format!("  momentum drift  {:.2e} (relative)\n", s.momentum_drift);
    }
    if let Some(h) = &s.heading {
        t += &format!(
            "  heading step    rise {}, overshoot {:.1} %, steady error {:.2}°\n",
            h.rise
                .map_or("— (90 % not reached)".to_owned(), |r| format!("{r:.2} s")),
            h.overshoot_pct,
            h.error.to_degrees()
        );
    }
    for (i, p) in s.peak_torque.iter().enumerate() {
        let lim = limits.as_ref().map(|l| l[i]);
        t += &format!(
            "  joint {} torque  peak {:.1} N·m{}\n",
            i + 1,
            p,
            match lim {
                Some(l) if *p > l => format!(" OVER the {l:.1} N·m limit"),
                Some(l) => format!(" (limit {l:.1} N·m)"),
                None => String::new(),
            }
        );
    }
    if let (Some(c), Some(ch)) = (&s.clamped_peak_torque, &change) {
        t += "  clamped forebody (the thesis's model), steady-window peak torques:\n";
        for (i, (c, ch)) in c.iter().zip(ch).enumerate() {
            t += &format!(
                "    joint {}: clamped {c:.1} N·m, free {:.1} N·m ({ch:+.1} %)\n",
                i + 1,
                s.window_peak_torque[i]
            );
        }
    }
    for f in &files {
        t += &format!("  wrote {f}\n");
    }
    fishdyn::output::print(&t)
}

fn write_outputs(dir: &Path, out: &Outcome, name: &str) -> Result<Vec<PathBuf>, CliError> {
    use fishdyn::output::{joint_columns, output_dir, write_csv};
    output_dir(dir)?;
    let tr = &out.trace;
    let n = tr.torque.len() / tr.time.len().max(1);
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
    let rows: Vec<Vec<f64>> = (0..tr.time.len())
        .map(|k| {
            let mut r = vec![
                tr.time[k],
                tr.x[k],
                tr.y[k],
                tr.heading[k].to_degrees(),
                tr.surge[k],
                tr.sway[k],
                tr.yaw_rate[k].to_degrees(),
                tr.bias[k].to_degrees(),
                tr.reference[k].to_degrees(),
            ];
            r.extend_from_slice(&tr.torque[k * n..(k + 1) * n]);
            r
        })
        .collect();
    let csv = dir.join("swim.csv");
    write_csv(&csv, &header, &rows)?;
    let deg = |v: &[f64]| v.iter().map(|x| x.to_degrees()).collect::<Vec<f64>>();
    let path = dir.join("swim_path.png");
    ShapePlot::new(
        format!("{name} swimming free: path of joint 1"),
        "X (m)",
        "Y (m)",
    )
    .aspect(Aspect::Equal)
    .with(Series::new("joint 1", tr.x.clone(), tr.y.clone()))
    .save_png(&path, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    let heading = dir.join("swim_heading.png");
    Figure::new(format!("{name} heading and tail bias"), "time, t (s)")
        .with(
            Panel::new("heading ψ (°)")
                .with(Series::new("heading", tr.time.clone(), deg(&tr.heading)))
                .with(Series::new("reference", tr.time.clone(), deg(&tr.reference)).dashed()),
        )
        .with(Panel::new("tail bias b (°)").with(Series::new(
            "bias",
            tr.time.clone(),
            deg(&tr.bias),
        )))
        .save_png(&heading, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    let speed = dir.join("swim_speed.png");
    Figure::new(format!("{name} forward speed"), "time, t (s)")
        .with(Panel::new("surge speed of joint 1 (m/s)").with(Series::new(
            "surge",
            tr.time.clone(),
            tr.surge.clone(),
        )))
        .save_png(&speed, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    let recoil = dir.join("swim_recoil.png");
    Figure::new(format!("{name} recoil of the forebody"), "time, t (s)")
        .with(Panel::new("sway speed of joint 1 (m/s)").with(Series::new(
            "sway",
            tr.time.clone(),
            tr.sway.clone(),
        )))
        .with(Panel::new("yaw rate ψ̇ (°/s)").with(Series::new(
            "yaw rate",
            tr.time.clone(),
            deg(&tr.yaw_rate),
        )))
        .save_png(&recoil, FIGURE_SIZE.0, FIGURE_SIZE.1)?;
    Ok(vec![csv, path, heading, speed, recoil])
}
