//! `fishdyn lqr`: the LQR design of docs/model.md §7 on the linear model F.
//!
//! Prints the state-space `A`, `B`, the Bryson weights `Q`, `R`, the gain `K` (`u = −Kx`) and
//! the closed-loop poles, all SI. Without `--integrator`: the 2N-state design used by the
//! computed-torque controller (docs/model.md §8), with `K_p`, `K_d` printed in in·lbf/rad next to
//! the thesis's `K_prop`, `K_deriv`. With `--integrator`: the 3N-state integrator design of
//! eqs 3.15–3.16 the thesis rejected, with its 0.1 rad step response on joint 1 (next to the
//! thesis's 0.35 s and 22 %) and its amplitude ratio and phase lag on the 1.0 Hz swimming
//! command.
//!
//! Actuator limits `u_max` (the `R` weight) come from the vehicle's `[actuators]` table, or
//! from its `[hydraulics]` cylinders by docs/model.md §7's formula `system_pressure × bore area ×
//! |distal y offset|` at the file's own pressure ([`control::actuator`]); the output names
//! the source. Without `--integrator` it also judges realism ([`control::stability::Realism`]):
//! the closed-loop bandwidth against the actuators' stated bandwidths (a design they cannot
//! follow is flagged, and checked again with their lags in the loop) and against the 100 Hz
//! digital controller's Nyquist frequency and sampled loop.
//!
//! With `--json`, one JSON object; keys (a public contract, SI): `A`, `B`, `Q`, `R`, `K`
//! (row arrays) and `poles` (`[re, im]` pairs, rad/s); also `u_max` (N·m), `u_max_source`
//! (text), `evaluator` (the model that evaluated the dynamics), with `--integrator` `step_response` and `sinusoid_tracking`, without it
//! `realism` (null if it could not be computed): `closed_loop_bandwidth_rad_s`, `fastest_pole`, `actuator_bandwidth_rad_s`
//! (null when not stated), `followable` and `lagged_stable` (null when not stated),
//! `lagged_poles`, and `digital` (`rate_hz`, `spectral_radius`, `eigenvalue`, `stable`,
//! `poles_beyond_nyquist`, `stable_from_hz`).

use control::actuator::ActuatorLimits;
use control::computed_torque::{THESIS_K_DERIV_IN_LBF, THESIS_K_PROP_IN_LBF};
use control::lqr::{JointErrorBounds, Lqr};
use control::plant::LinearModel;
use control::response::StepMetrics;
use fishdyn::files::lqr::write_integrator_outputs;
use fishdyn::output::print;
use fishdyn::output::rows;
use fishdyn::table::Table;
use fishdyn::text::{limits_label, poles_json, realism_json};
use fishdyn::vehicle::limits;
use fishdyn::{CliError, GeometryArgs};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use nalgebra::{Complex, DMatrix};
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;
use study::design::{
    STEP_AMPLITUDE, STEP_DURATION, THESIS_DAMPING, THESIS_NATURAL_FREQUENCY, THESIS_OVERSHOOT,
    THESIS_RISE_TIME, integrator_study, linear_model, realism,
};
use swim::gait::JointTrajectory;

/// Arguments of `fishdyn lqr`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Design the 3N-state integrator LQR (eqs 3.15–3.16) instead of the 2N-state one.
    #[arg(long)]
    pub integrator: bool,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// With `--integrator`: write the step response (Fig. 3-2) and the tracking run of the
    /// swimming command (Figs. 3-3 to 3-6), CSV and PNG, into this directory.
    #[arg(long, value_name = "DIR", requires = "integrator")]
    pub out: Option<PathBuf>,
}

fn matrix_text(out: &mut String, name: &str, unit: &str, m: &DMatrix<f64>) {
    let header: Vec<String> = (1..=m.ncols()).map(|j| format!("col {j}")).collect();
    let mut t = Table::with_header(
        format!("{name} ({unit}), {}×{}:", m.nrows(), m.ncols()),
        std::iter::once("row".to_string()).chain(header).collect(),
    );
    for i in 0..m.nrows() {
        let mut row = vec![(i + 1).to_string()];
        row.extend((0..m.ncols()).map(|j| format!("{:.5e}", m[(i, j)])));
        t.row(row);
    }
    out.push_str(&t.to_text());
}

fn poles_text(out: &mut String, p: &[Complex<f64>]) {
    let mut t = Table::new("closed-loop poles (rad/s):", &["pole", "real", "imaginary"]);
    for (k, c) in p.iter().enumerate() {
        t.row(vec![
            (k + 1).to_string(),
            format!("{:.5}", c.re),
            format!("{:+.5}j", c.im),
        ]);
    }
    out.push_str(&t.to_text());
}

/// `ours` (N·m/rad) in in·lbf/rad beside the thesis's 4×4 table.
fn gains_table(out: &mut String, title: &str, ours: &DMatrix<f64>, thesis: &[[f64; 4]; 4]) {
    let square = ours.nrows() == 4 && ours.ncols() == 4;
    let mut header = vec!["actuator".to_string()];
    header.extend((1..=ours.ncols()).map(|j| format!("ours e{j}")));
    if square {
        header.extend((1..=4).map(|j| format!("thesis e{j}")));
    }
    let mut t = Table::with_header(
        format!("{title}: ours beside the thesis's (rows = actuators, columns = joint errors)"),
        header,
    );
    for i in 0..ours.nrows() {
        let mut row = vec![(i + 1).to_string()];
        row.extend((0..ours.ncols()).map(|j| format!("{:.0}", ours[(i, j)] / IN_LBF)));
        if square {
            row.extend(thesis[i].iter().map(|v| format!("{v:.0}")));
        }
        t.row(row);
    }
    out.push_str(&t.to_text());
}

/// Runs `fishdyn lqr`: parse, design, print the tables or the JSON object.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load_for_water()?;
    let (evaluator, model) = linear_model(&v)?;
    let evaluator = evaluator.evaluator();
    let u = limits(&v)?;
    let r = u.input_weight()?;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "LQR on the linear model F of {} (docs/model.md §6–§7); Bryson bounds 0.1 rad, 0.1 rad/s{}; \
         {}",
        v.name,
        if args.integrator { ", 0.1 rad·s" } else { "" },
        limits_label(&u)
    );
    let _ = writeln!(
        text,
        "note: Λ, Ω, E come from the estimated depth profile (docs/model.md §2), not the thesis's hull data."
    );
    let out = if args.integrator {
        integrator_design(&mut text, args, &v, &model, &u, &r, evaluator)?
    } else {
        plain_design(&mut text, &model, &u, &r, evaluator)?
    };
    if args.json {
        print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ))
    } else {
        print(&text)
    }
}

/// The 3N-state integrator LQR of eqs 3.15–3.16 with its step and sinusoid responses: the
/// tables into `text`, the files into `--out`, the JSON object returned.
fn integrator_design(
    text: &mut String,
    args: &Args,
    v: &Vehicle,
    model: &LinearModel,
    u: &ActuatorLimits,
    r: &DMatrix<f64>,
    evaluator: &str,
) -> Result<serde_json::Value, CliError> {
    let n = model.joints();
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let study = integrator_study(model, u, &trajectory)?;
    if let Some(dir) = &args.out {
        for f in write_integrator_outputs(dir, &study, &v.name)? {
            let _ = writeln!(text, "wrote {}", f.display());
        }
    }
    let (q, design, step, sine) = (&study.q, &study.design, &study.step_metrics, &study.sine);
    matrix_text(text, "A_aug", "1/s, 1/s²", design.system().a());
    matrix_text(text, "B_aug", "1/(kg·m²)", design.system().b());
    matrix_text(text, "Q", "Bryson, 1/state²", q);
    matrix_text(text, "R", "1/(N·m)²", r);
    matrix_text(
        text,
        "K = [K_p K_d K_I]",
        "N·m/rad, N·m·s/rad, N·m/(rad·s)",
        design.gain(),
    );
    poles_text(text, design.closed_loop_poles());
    step_text(text, step);
    let mut swim = Table::new(
        format!(
            "swimming command at {} Hz (thesis Figs 3-3, 3-4: attenuated, lagging):",
            sine.frequency
        ),
        &["joint", "amplitude ratio", "phase lag (deg)"],
    );
    for i in 0..n {
        swim.row(vec![
            (i + 1).to_string(),
            format!("{:.4}", sine.amplitude_ratio[i]),
            format!("{:.1}", sine.phase_lag[i].to_degrees()),
        ]);
    }
    text.push_str(&swim.to_text());
    Ok(json!({
        "A": rows(design.system().a()),
        "B": rows(design.system().b()),
        "Q": rows(q),
        "R": rows(r),
        "K": rows(design.gain()),
        "poles": poles_json(design.closed_loop_poles()),
        "u_max": u.u_max(),
        "u_max_source": u.source().to_string(),
        "evaluator": evaluator,
        "step_response": {
            "joint": 1, "amplitude_rad": STEP_AMPLITUDE,
            "rise_time_10_90_s": step.rise_time, "peak_time_s": step.peak_time,
            "overshoot": step.overshoot, "settling_time_2pct_s": step.settling_time,
            "natural_frequency_rad_s": step.natural_frequency, "damping_ratio": step.damping_ratio,
            "final_value_rad": step.final_value,
        },
        "sinusoid_tracking": {
            "frequency_hz": sine.frequency,
            "amplitude_ratio": sine.amplitude_ratio,
            "phase_lag_rad": sine.phase_lag,
        },
    }))
}

/// The step response of the integrator LQR beside the thesis's Fig. 3-2.
fn step_text(text: &mut String, step: &StepMetrics) {
    let thesis_peak = std::f64::consts::PI
        / (THESIS_NATURAL_FREQUENCY * (1.0 - THESIS_DAMPING * THESIS_DAMPING).sqrt());
    let mut t = Table::new(
        format!("step of {STEP_AMPLITUDE} rad on joint 1 (thesis Fig. 3-2):"),
        &["quantity", "ours", "thesis"],
    );
    let peak = if step.overshoot > 0.0 {
        format!("{:.3}", step.peak_time)
    } else {
        "monotone (no overshoot)".into()
    };
    for (quantity, ours, thesis) in [
        (
            "10–90 % rise time (s)".to_string(),
            format!("{:.3}", step.rise_time),
            format!("{THESIS_RISE_TIME} (\"rise time\")"),
        ),
        (
            "peak time (s)".into(),
            peak,
            format!("{thesis_peak:.3} (π/ωd of its ωn, ζ)"),
        ),
        (
            "overshoot (%)".into(),
            format!("{:.1}", 100.0 * step.overshoot),
            format!("{:.0}", 100.0 * THESIS_OVERSHOOT),
        ),
        (
            "2 % settling time (s)".into(),
            format!("{:.3}", step.settling_time),
            "—".into(),
        ),
        (
            "implied ωn (rad/s), ζ".into(),
            format!("{:.2}, {:.2}", step.natural_frequency, step.damping_ratio),
            format!("{THESIS_NATURAL_FREQUENCY}, {THESIS_DAMPING}"),
        ),
        (
            format!("q1 at {STEP_DURATION} s (rad)"),
            format!("{:.4}", step.final_value),
            "—".into(),
        ),
    ] {
        t.row(vec![quantity, ours, thesis]);
    }
    text.push_str(&t.to_text());
}

/// The 2N-state LQR with Bryson's weights beside the thesis's gains, and its realism: the
/// tables into `text`, the JSON object returned.
fn plain_design(
    text: &mut String,
    model: &LinearModel,
    u: &ActuatorLimits,
    r: &DMatrix<f64>,
    evaluator: &str,
) -> Result<serde_json::Value, CliError> {
    let n = model.joints();
    let q = JointErrorBounds::THESIS.state_weight(n)?;
    let design = Lqr::design(model.a(), model.b(), &q, r)?;
    matrix_text(text, "A", "1/s, 1/s²", model.a());
    matrix_text(text, "B", "1/(kg·m²)", model.b());
    matrix_text(text, "Q", "Bryson, 1/state²", &q);
    matrix_text(text, "R", "1/(N·m)²", r);
    matrix_text(text, "K = [K_p K_d]", "N·m/rad, N·m·s/rad", design.gain());
    poles_text(text, design.closed_loop_poles());
    gains_table(
        text,
        "K_p (in·lbf/rad)",
        &design.position_gain(),
        &THESIS_K_PROP_IN_LBF,
    );
    gains_table(
        text,
        "K_d (in·lbf·s/rad)",
        &design.velocity_gain(),
        &THESIS_K_DERIV_IN_LBF,
    );
    // The gain stands on its own; a realism check that cannot be computed says so.
    let realism = realism(model, &design, u);
    match &realism {
        Ok(r) => {
            let _ = writeln!(text, "realism of the design:");
            for finding in r.findings() {
                let _ = writeln!(text, "  {finding}");
            }
        }
        Err(e) => {
            let _ = writeln!(text, "realism of the design: not assessed ({e})");
        }
    }
    Ok(json!({
        "A": rows(model.a()),
        "B": rows(model.b()),
        "Q": rows(&q),
        "R": rows(r),
        "K": rows(design.gain()),
        "poles": poles_json(design.closed_loop_poles()),
        "u_max": u.u_max(),
        "u_max_source": u.source().to_string(),
        "evaluator": evaluator,
        "realism": realism.as_ref().ok().map(realism_json),
    }))
}
