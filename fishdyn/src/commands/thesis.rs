//! `fishdyn thesis`: every number the thesis publishes that fishdyn computes, on the
//! calibrated VCUUV (or `--geometry FILE`) and on the as-printed reading, side by side
//! (docs/model.md §14), with the scored scenarios over the added-mass band of Fig. 2-17, and
//! with `--out DIR` the gait and the model torques drawn on the thesis's own axes.

use figures::{Figure, Panel, Series};
use fishdyn::files::kinematics::sample_times;
use fishdyn::output::{output_dir, print};
use fishdyn::text::published_numbers;
use fishdyn::{CliError, GeometryArgs};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use study::thesis::{ADDED_MASS_BAND, BandPoint, Published, Readings, Role, Row, band, table};
use study::torques::{self, C, D, E, F};
use swim::gait::JointTrajectory;
use swim::lighthill::{ContinuousEbt, Quadrature};

/// Arguments of `fishdyn thesis`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle of the `fishdyn` column.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Directory for the figures on the thesis's axes (created if missing); none when absent.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// The thesis's value as JSON: a number, or `[low, high]`.
fn published_json(p: &Published) -> Value {
    match *p {
        Published::Value { value, .. } => json!(value),
        Published::Range(low, high) => json!([low, high]),
    }
}

/// The thesis's value as text.
fn row_json(r: &Row) -> Value {
    let n = &r.number;
    let mut o = json!({
        "id": n.id,
        "source": n.source,
        "what": n.what,
        "thesis": published_json(&n.thesis),
        "fishdyn": r.fishdyn,
        "as_printed": r.as_printed,
        "unit": n.unit,
        "holds": r.holds,
        "as_printed_holds": n.thesis.holds(r.as_printed),
        "role": match n.role { Role::Calibration => "calibration", Role::Validation => "validation" },
    });
    if let Published::Value { tolerance, .. } = n.thesis {
        o["tolerance"] = json!(tolerance);
    }
    o
}

fn band_json(b: &BandPoint) -> Value {
    json!({
        "added_mass_coefficient": b.added_mass_coefficient,
        "scenarios": b.scenarios.iter().map(|(s, q, qd, ok)| json!({
            "scenario": s.name(),
            "mean_pos_err_rad": q,
            "mean_vel_err_rad_s": qd,
            "meets_spec": ok,
        })).collect::<Vec<_>>(),
        "nominal_effort_over_limit": b.effort_share,
    })
}

/// Prints the side-by-side table (or its JSON) and writes the figures when asked.
pub fn run(args: &Args) -> Result<(), CliError> {
    let calibrated = args.geometry.load_for_water()?;
    let printed = Vehicle::vcuuv_as_printed();
    let rows = table(&Readings::of(&calibrated)?, &Readings::of(&printed)?);
    let band = band(&calibrated, &ADDED_MASS_BAND)?;
    let files: Vec<String> = match &args.out {
        Some(dir) => write_figures(dir, &calibrated, &printed)?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };
    let ids = |role: Role| -> Vec<&str> {
        rows.iter()
            .filter(|r| r.number.role == role)
            .map(|r| r.number.id)
            .collect()
    };
    if args.json {
        let out = json!({
            "vehicle": calibrated.name,
            "as_printed_vehicle": printed.name,
            "numbers": rows.iter().map(row_json).collect::<Vec<_>>(),
            "calibration": ids(Role::Calibration),
            "validation": ids(Role::Validation),
            "holds": rows.iter().filter(|r| r.holds).count(),
            "as_printed_holds": rows.iter().filter(|r| r.number.thesis.holds(r.as_printed)).count(),
            "robustness_band": band.iter().map(band_json).collect::<Vec<_>>(),
            "files": files,
        });
        return print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ));
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "The thesis's published numbers against {} (calibrated, docs/model.md §14) and {}:",
        calibrated.name, printed.name
    );
    let table = published_numbers("", &rows);
    text.push_str(&table.to_text());
    let holds = rows.iter().filter(|r| r.holds).count();
    let printed_holds = rows
        .iter()
        .filter(|r| r.number.thesis.holds(r.as_printed))
        .count();
    let _ = writeln!(
        text,
        "{holds} of {} hold on the calibrated reading, {printed_holds} on the as-printed one.",
        rows.len()
    );
    let _ = writeln!(
        text,
        "\nThe scored scenarios over Fig. 2-17's added-mass band (mean errors of the worst joint; spec 0.003 rad, 0.019 rad/s):"
    );
    for b in &band {
        let _ = write!(text, "  C_a = {:.3}:", b.added_mass_coefficient);
        for (s, q, qd, ok) in &b.scenarios {
            let _ = write!(
                text,
                "  {} {:.2e}/{:.2e} {}",
                s.name(),
                q,
                qd,
                if *ok { "ok" } else { "FAILS" }
            );
        }
        text.push('\n');
    }
    for f in &files {
        let _ = writeln!(text, "wrote {f}");
    }
    print(&text)
}

/// The gait's joint angles (Fig. 2-14, ±20°) and models A, C, D, E, F (Figs. 2-15, 2-17,
/// 2-18 at ±200, ±400, ±500 in·lbf) over two periods, each on the thesis's axis, for both
/// readings; returns the files written.
fn write_figures(
    dir: &Path,
    calibrated: &Vehicle,
    printed: &Vehicle,
) -> Result<Vec<PathBuf>, CliError> {
    output_dir(dir)?;
    let mut files = Vec::new();
    for (tag, v) in [("calibrated", calibrated), ("as_printed", printed)] {
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
        let period = trajectory.period();
        let times = sample_times(period, 2.0, 200.0)?;
        let phase: Vec<f64> = times.iter().map(|t| t / period).collect();
        let n = trajectory.joints();
        let mut angles = vec![Vec::with_capacity(times.len()); n];
        for &t in &times {
            let state = trajectory.eval(t)?;
            for (a, x) in angles.iter_mut().zip(state.q) {
                a.push(x.to_degrees());
            }
        }
        let mut panel = Panel::new("relative joint angle (deg)")
            .titled("Fig. 2-14 axes: ±20°")
            .y_range(-20.0, 20.0);
        for (j, a) in angles.into_iter().enumerate() {
            panel.push(Series::new(format!("joint {}", j + 1), phase.clone(), a).joint(j + 1));
        }
        let path = dir.join(format!("fig2-14_{tag}.png"));
        Figure::new(format!("{}: joint angles", v.name), "time / period")
            .with(panel)
            .save_png(&path, 1000, 500)?;
        files.push(path);

        let model = study::vehicle::model(v)?;
        let ebt = ContinuousEbt::from_vehicle(v, Quadrature::default())?;
        let histories = torques::evaluate(&*model, &trajectory, &ebt, &times)?;
        let mut figure = Figure::new(
            format!("{}: model torques on the thesis's axes", v.name),
            "time / period",
        );
        for (m, limit, figure_name) in [
            (torques::A, 200.0, "Fig. 2-15"),
            (C, 400.0, "Fig. 2-17 top"),
            (D, 400.0, "Fig. 2-17 bottom"),
            (E, 500.0, "Fig. 2-18 top"),
            (F, 500.0, "Fig. 2-18 bottom"),
        ] {
            let mut panel = Panel::new("torque (in·lbf)")
                .titled(format!(
                    "model {} ({figure_name}: ±{limit})",
                    torques::MODELS[m].0
                ))
                .y_range(-limit, limit);
            for (j, s) in histories.torque[m].iter().enumerate() {
                panel.push(
                    Series::new(
                        format!("joint {}", j + 1),
                        phase.clone(),
                        s.iter().map(|x| x / IN_LBF).collect::<Vec<_>>(),
                    )
                    .joint(j + 1),
                );
            }
            figure.push(panel);
        }
        let path = dir.join(format!("fig2-15_2-18_{tag}.png"));
        figure.save_png(&path, 1000, 1500)?;
        files.push(path);
    }
    Ok(files)
}
