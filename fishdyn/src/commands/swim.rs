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

use fishdyn::files::swimming::write_outputs;
use fishdyn::{CliError, GeometryArgs};
use freeswim::Medium;
use freeswim::swimming::{Settings, Steering, swim};
use serde_json::json;
use std::path::PathBuf;
use study::swimming::{
    DEWAR_GRAHAM_BL_S, HEADING_STEP_AT_S, TorqueCheck, VCUUV_SPEED_M_S, VCUUV_TURN_DEG_S,
};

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
        default_value_t = freeswim::swimming::DEFAULT_DURATION,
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
    let v = args.geometry.load_for_water()?;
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
    let TorqueCheck {
        limits,
        over_limit: over,
        change_clamped_to_free_pct: change,
    } = TorqueCheck::of(&v, &out.summary);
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
