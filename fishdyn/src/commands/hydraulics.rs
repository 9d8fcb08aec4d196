//! `fishdyn hydraulics`: the hydraulic plant (docs/model.md §9) along a torque and motion
//! history, the actuator limits of docs/model.md §7, and the thesis's Appendix C sizing study.
//!
//! Without `--study`, the plant is driven along the default gait: the desired motion of
//! the vehicle's gait with the feedforward torque τ = M q̈ + Ω q̇ + E q of the linear model
//! (the computed-torque controller's feedforward, docs/model.md §8; its feedback adds little
//! when tracking is good), or along a recorded history given with `--history FILE.csv`
//! (columns `t_s, q1_rad…, qd1_rad_s…, tau1_nm…`).
//!
//! JSON keys (a public contract): `umax_inlbf` (per actuator, in·lbf, at the file's
//! `system_pressure` — 700 psi for the VCUUV — by docs/model.md §7's convention: pressure × bore
//! area × the distal attachment's lateral offset), and with
//! `--study appendix-c` an object `table_c2` with `flow_gpm_max`, `flow_gpm_avg`,
//! `power_in_w_peak`, `power_in_w_avg`, `power_out_w_peak`, `power_out_w_avg`,
//! `efficiency_avg`, `current_ma_peak`, `current_ma_avg`.

use fishdyn::files::plant::{figures_c1_to_c6, write_instants_csv};
use fishdyn::output::print;
use fishdyn::table::Table;
use fishdyn::{CliError, GeometryArgs};
use geometry::Vehicle;
use geometry::units::{GPM, IN_LBF, INCH, LBF, MILLIAMPERE, PSI};
use hydraulics::study::{AppendixC, THESIS_TABLE_C2, TableC2};
use hydraulics::{ActuatorLimit, Plant, Summary, actuator_limits};
use serde_json::{Map, Value, json};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Which study to run instead of the default gait.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Study {
    /// The thesis's Appendix C hydraulic sizing study, compared with its Table C.2.
    #[value(name = "appendix-c")]
    AppendixC,
}

/// Arguments of `fishdyn hydraulics`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Print one JSON object instead of the text report.
    #[arg(long)]
    pub json: bool,
    /// Write PNG figures like the thesis's Figs. C-1 to C-6, and `hydraulics.csv` with their
    /// data, into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run a study instead of the default gait.
    #[arg(long, value_enum)]
    pub study: Option<Study>,
    /// Drive the plant with a recorded history (CSV: t_s, q1_rad…, qd1_rad_s…, tau1_nm…)
    /// instead of the feedforward along the default gait.
    #[arg(long, conflicts_with = "study")]
    pub history: Option<PathBuf>,
    /// Gait periods simulated (default gait only).
    #[arg(long, default_value_t = 2)]
    pub periods: usize,
    /// Samples per gait period (default gait only).
    #[arg(long, default_value_t = 400)]
    pub samples: usize,
}

/// Runs the command.
pub fn run(args: &Args) -> Result<(), CliError> {
    let vehicle = args.geometry.load()?;
    // The limits at the file's own supply pressure: the one value the label also prints.
    let pressure = vehicle
        .hydraulics
        .as_ref()
        .map(|h| h.system_pressure)
        .ok_or_else(|| {
            CliError::from(hydraulics::HydraulicsError::NoPlant(vehicle.name.clone()))
        })?;
    let limits = actuator_limits(&vehicle, pressure)?;
    match args.study {
        Some(Study::AppendixC) => appendix_c(args, &vehicle, &limits),
        None => gait(args, &vehicle, &limits),
    }
}

fn gait(args: &Args, vehicle: &Vehicle, limits: &[ActuatorLimit]) -> Result<(), CliError> {
    let plant = Plant::new(vehicle)?;
    let (history, source) = match &args.history {
        Some(path) => (
            hydraulics::history::read_csv(path)?,
            format!("recorded history {}", path.display()),
        ),
        None => (
            study::plant::feedforward(vehicle, args.periods, args.samples).map_err(
                |e| match e {
                    e @ study::StudyError::TooFewSamples => CliError::Argument {
                        flag: "--periods/--samples",
                        problem: e.to_string(),
                    },
                    other => other.into(),
                },
            )?,
            "feedforward torque τ = M q̈ + Ω q̇ + E q along the desired motion of the gait \
             (computed-torque feedforward; the closed-loop simulation is not used)"
                .to_string(),
        ),
    };
    let run = plant.run(&history)?;
    let s = &run.summary;
    if let Some(dir) = &args.out {
        figures_c1_to_c6(dir, "", &run.instants, &vehicle.name)?;
        write_instants_csv(&dir.join("hydraulics.csv"), &run.instants)?;
    }
    let supply = plant.supply();
    if args.json {
        let mut out = limits_json(limits);
        out.insert("vehicle".into(), json!(vehicle.name));
        out.insert("source".into(), json!(source));
        out.insert("system_pressure_psi".into(), json!(supply.pressure / PSI));
        out.insert(
            "umax_system_pressure_inlbf".into(),
            json!(
                actuator_limits(vehicle, supply.pressure)?
                    .iter()
                    .map(|l| l.torque / IN_LBF)
                    .collect::<Vec<_>>()
            ),
        );
        out.insert("summary".into(), summary_json(s));
        return print(&format!("{}\n", Value::Object(out)));
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "Hydraulic plant of {} (docs/model.md §9)",
        vehicle.name
    );
    let _ = writeln!(text, "driven by: {source}");
    let _ = writeln!(
        text,
        "{} samples over {:.3} s; supply {:.0} psi; valve {:.4} gpm/mA at {:.0} psi, rated {:.0} mA\n",
        s.samples,
        s.duration,
        supply.pressure / PSI,
        supply.valve_gain / GPM * MILLIAMPERE,
        supply.reference_pressure / PSI,
        supply.max_current / MILLIAMPERE
    );
    text.push_str(&limits_text(limits));
    if let Some(stated) = vehicle
        .actuators
        .as_ref()
        .and_then(|a| a.torque_limit.as_ref())
    {
        let _ = writeln!(
            text,
            "note: the controller uses the [actuators] torque_limit = {} in·lbf instead (a stated \
             limit wins over the cylinders')",
            stated
                .iter()
                .map(|u| format!("{:.1}", u / IN_LBF))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    let mut cylinders = Table::new(
        "\nper cylinder",
        &[
            "cylinder",
            "peak |flow| gpm",
            "peak |I| mA",
            "peak P psi",
            "min ΔP_valve psi",
            "peak |F| lbf",
        ],
    );
    for k in 0..plant.joints() {
        cylinders.row(vec![
            (k + 1).to_string(),
            format!("{:.4}", s.cylinder_flow_peak[k] / GPM),
            format!("{:.2}", s.cylinder_current_peak[k] / MILLIAMPERE),
            format!("{:.1}", s.cylinder_pressure_peak[k] / PSI),
            format!("{:.1}", s.cylinder_valve_drop_min[k] / PSI),
            format!("{:.1}", s.cylinder_force_peak[k] / LBF),
        ]);
    }
    text.push_str(&cylinders.to_text());
    text.push('\n');
    text.push_str(&summary_text(s));
    if let Some(dir) = &args.out {
        let _ = writeln!(text, "\nfigures C-1 to C-6 written to {}", dir.display());
    }
    print(&text)
}

fn limits_json(limits: &[ActuatorLimit]) -> Map<String, Value> {
    let col = |f: &dyn Fn(&ActuatorLimit) -> f64| limits.iter().map(f).collect::<Vec<f64>>();
    let mut out = Map::new();
    out.insert("umax_inlbf".into(), json!(col(&|l| l.torque / IN_LBF)));
    out.insert(
        "umax_exact_arm_inlbf".into(),
        json!(col(&|l| l.torque_exact / IN_LBF)),
    );
    out.insert(
        "umax_annulus_inlbf".into(),
        json!(col(&|l| l.torque_annulus / IN_LBF)),
    );
    out.insert(
        "lateral_offset_in".into(),
        json!(col(&|l| l.lateral_offset / INCH)),
    );
    out.insert(
        "moment_arm_at_rest_in".into(),
        json!(col(&|l| l.moment_arm_at_rest / INCH)),
    );
    out
}

fn limits_text(limits: &[ActuatorLimit]) -> String {
    let pressure = limits.first().map_or(0.0, |l| l.pressure);
    let mut table = Table::new(
        format!(
            "actuator limits at {:.0} psi, the file's system_pressure (docs/model.md §7, at 700 \
             psi: 1265, 661.8, 163.6, 131.0 in·lbf)",
            pressure / PSI
        ),
        &[
            "joint",
            "bore in²",
            "offset in",
            "arm(0) in",
            "u_max in·lbf",
            "exact-arm",
            "annulus side",
        ],
    );
    for l in limits {
        table.row(vec![
            l.joint.to_string(),
            format!("{:.4}", l.bore_area / (INCH * INCH)),
            format!("{:.3}", l.lateral_offset / INCH),
            format!("{:.4}", l.moment_arm_at_rest / INCH),
            format!("{:.1}", l.torque / IN_LBF),
            format!("{:.1}", l.torque_exact / IN_LBF),
            format!("{:.1}", l.torque_annulus / IN_LBF),
        ]);
    }
    let mut text = table.to_text();
    text.push_str(
        "(u_max = pressure × bore area × lateral offset of the distal attachment, the thesis's \
         moment arm; exact-arm uses |∂s/∂q| at q = 0; annulus side is the weaker direction)\n",
    );
    text
}

fn summary_json(s: &Summary) -> Value {
    json!({
        "flow_gpm_peak": s.flow_peak / GPM,
        "flow_gpm_mean": s.flow_mean / GPM,
        "current_ma_peak": s.current_peak / MILLIAMPERE,
        "current_ma_mean": s.current_mean / MILLIAMPERE,
        "power_in_w_peak": s.power_in_peak,
        "power_in_w_mean": s.power_in_mean,
        "power_out_w_peak": s.power_out_peak,
        "power_out_w_mean": s.power_out_mean,
        "valve_loss_w_mean": s.valve_loss_mean,
        "efficiency_mean": s.efficiency,
        "cylinder_flow_gpm_peak": s.cylinder_flow_peak.iter().map(|v| v / GPM).collect::<Vec<_>>(),
        "cylinder_current_ma_peak": s.cylinder_current_peak.iter().map(|v| v / MILLIAMPERE).collect::<Vec<_>>(),
        "cylinder_pressure_psi_peak": s.cylinder_pressure_peak.iter().map(|v| v / PSI).collect::<Vec<_>>(),
        "cylinder_valve_drop_psi_min": s.cylinder_valve_drop_min.iter().map(|v| v / PSI).collect::<Vec<_>>(),
        "cylinder_force_lbf_peak": s.cylinder_force_peak.iter().map(|v| v / LBF).collect::<Vec<_>>(),
        "over_pressure_samples": s.over_pressure_samples,
        "over_current_samples": s.over_current_samples,
        "first_flag_s": s.first_flag,
        "samples": s.samples,
        "duration_s": s.duration,
    })
}

fn summary_text(s: &Summary) -> String {
    let mut totals = Table::new("totals", &["quantity", "peak", "mean"]);
    let pair =
        |p: f64, m: f64, decimals: usize| [format!("{p:.decimals$}"), format!("{m:.decimals$}")];
    for (label, [p, m]) in [
        ("flow (gpm)", pair(s.flow_peak / GPM, s.flow_mean / GPM, 4)),
        (
            "current (mA, Σ|I| over the valves)",
            pair(
                s.current_peak / MILLIAMPERE,
                s.current_mean / MILLIAMPERE,
                2,
            ),
        ),
        ("power in (W)", pair(s.power_in_peak, s.power_in_mean, 2)),
        ("power out (W)", pair(s.power_out_peak, s.power_out_mean, 2)),
    ] {
        totals.row(vec![label.into(), p, m]);
    }
    totals.row(vec![
        "valve loss (W)".into(),
        "—".into(),
        format!("{:.2}", s.valve_loss_mean),
    ]);
    totals.row(vec![
        "efficiency".into(),
        "—".into(),
        s.efficiency.map_or_else(
            || "undefined (no flow)".into(),
            |e| format!("{:.1} %", 100.0 * e),
        ),
    ]);
    let mut text = totals.to_text();
    if s.over_pressure_samples + s.over_current_samples == 0 {
        let _ = writeln!(
            text,
            "no instant exceeds the supply pressure or the valves' rated current"
        );
    } else {
        let _ = writeln!(
            text,
            "FLAGGED: {} of {} instants over the supply pressure, {} over the rated current (first at {:.4} s)",
            s.over_pressure_samples,
            s.samples,
            s.over_current_samples,
            s.first_flag.unwrap_or(0.0)
        );
    }
    if s.over_pressure_samples > 0 {
        let _ = writeln!(
            text,
            "  the plant cannot deliver those instants: their valve drop is negative, so the \
             totals there (valve loss, output power, efficiency) are not physical"
        );
    }
    text
}

fn appendix_c(args: &Args, vehicle: &Vehicle, limits: &[ActuatorLimit]) -> Result<(), CliError> {
    if args.history.is_some() {
        return Err(CliError::Argument {
            flag: "--history",
            problem: "the Appendix C study prescribes its own motion".into(),
        });
    }
    let trajectory = swim::gait::JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    let amplitudes = trajectory.amplitudes().to_vec();
    let study = AppendixC::thesis(&amplitudes)?;
    let run = study.run()?;
    if let Some(dir) = &args.out {
        figures_c1_to_c6(dir, "", &run.instants, "Appendix C study")?;
        write_instants_csv(&dir.join("hydraulics.csv"), &run.instants)?;
    }
    let ours = run.table.entries();
    let thesis = THESIS_TABLE_C2.entries();
    let sensitivity: Vec<(f64, TableC2)> = [30.0, 45.0, 60.0, 90.0]
        .iter()
        .map(|&deg: &f64| {
            let mut s = study.clone();
            s.torque_phase = deg.to_radians();
            s.run().map(|r| (deg, r.table)).map_err(CliError::from)
        })
        .collect::<Result<_, _>>()?;
    let deg: Vec<f64> = amplitudes.iter().map(|a| a.to_degrees()).collect();
    if args.json {
        let object = |entries: &[(&str, f64, &str)]| {
            Value::Object(
                entries
                    .iter()
                    .map(|(k, v, _)| (k.to_string(), json!(v)))
                    .collect(),
            )
        };
        let difference: Map<String, Value> = ours
            .iter()
            .zip(&thesis)
            .map(|((k, a, _), (_, b, _))| (format!("{k}_percent"), json!(100.0 * (a - b) / b)))
            .collect();
        let mut out = limits_json(limits);
        out.insert("table_c2".into(), object(&ours));
        out.insert("thesis_table_c2".into(), object(&thesis));
        out.insert("difference".into(), Value::Object(difference));
        out.insert(
            "assumptions".into(),
            json!({
                "joint_amplitudes_deg": deg,
                "joint_amplitudes_source": format!("peak joint angles of the gait of {}", vehicle.name),
                "torque_phase_deg": study.torque_phase.to_degrees(),
                "rod_diameters_in": study.rods.iter().map(|r| r / INCH).collect::<Vec<_>>(),
                "first_orientation": "bore-proximal (hip), then alternating",
                "current": "total Σ|I| of the four valves",
                "duration_s": study.duration,
            }),
        );
        out.insert(
            "torque_phase_sensitivity".into(),
            Value::Array(
                sensitivity
                    .iter()
                    .map(|(d, t)| {
                        let mut o = Map::new();
                        o.insert("torque_phase_deg".into(), json!(d));
                        for (k, v, _) in t.entries() {
                            o.insert(k.into(), json!(v));
                        }
                        Value::Object(o)
                    })
                    .collect(),
            ),
        );
        out.insert("summary".into(), summary_json(&run.summary));
        return print(&format!("{}\n", Value::Object(out)));
    }
    let mut text = String::new();
    let _ = writeln!(text, "Appendix C hydraulic sizing study (thesis Table C.2)");
    let _ = writeln!(
        text,
        "stated: 0.5 Hz, 30° lag between joints, max torques 950/500/200/150 in·lbf, moment arms \
         4.76/4.76/3.18/1.59 in, bores 1/0.75/0.75/0.75 in, alternating orientation, 320 psi, \
         HR Textron valve 0.4 gpm at 50 mA and 1000 psi"
    );
    let _ = writeln!(
        text,
        "chosen: joint amplitudes {} deg (peak joint angles of the {} gait); torque leads \
         displacement by {:.0}°; rods {} in; hip bore-proximal; current = Σ|I| of the valves\n",
        deg.iter()
            .map(|d| format!("{d:.3}"))
            .collect::<Vec<_>>()
            .join("/"),
        vehicle.name,
        study.torque_phase.to_degrees(),
        study
            .rods
            .iter()
            .map(|r| format!("{:.4}", r / INCH))
            .collect::<Vec<_>>()
            .join("/")
    );
    let mut comparison = Table::new(
        "",
        &["quantity", "unit", "thesis", "this model", "difference"],
    );
    for ((key, a, unit), (_, b, _)) in ours.iter().zip(&thesis) {
        comparison.row(vec![
            (*key).to_string(),
            (*unit).to_string(),
            format!("{b:.3}"),
            format!("{a:.3}"),
            format!("{:+.1} %", 100.0 * (a - b) / b),
        ]);
    }
    text.push_str(&comparison.to_text());
    let mut phases = Table::new(
        "\nsensitivity to the torque–motion phase ψ:",
        &[
            "ψ (deg)",
            "flow max/avg gpm",
            "P_in pk/avg W",
            "P_out pk/avg W",
            "eff %",
            "I pk/avg mA",
        ],
    );
    for (d, t) in &sensitivity {
        let e = t.entries();
        phases.row(vec![
            format!("{d:.0}"),
            format!("{:.3}/{:.3}", e[0].1, e[1].1),
            format!("{:.1}/{:.1}", e[2].1, e[3].1),
            format!("{:.1}/{:.1}", e[4].1, e[5].1),
            format!("{:.1}", 100.0 * e[6].1),
            format!("{:.1}/{:.1}", e[7].1, e[8].1),
        ]);
    }
    text.push_str(&phases.to_text());
    text.push('\n');
    text.push_str(&summary_text(&run.summary));
    if let Some(dir) = &args.out {
        let _ = writeln!(text, "\nfigures C-1 to C-6 written to {}", dir.display());
    }
    print(&text)
}
