//! The files of a hydraulic plant run (docs/model.md §9, [`study::plant`]): its instants as
//! CSV and the thesis's Figs. C-1 to C-6. `fishdyn hydraulics` writes them; section 6 of the
//! report shows them.

use crate::error::CliError;
use figures::{Figure, Panel, Series};
use geometry::units::{GPM, IN_LBF, INCH, LBF, MILLIAMPERE, PSI};
use hydraulics::Instant;
use std::path::{Path, PathBuf};

/// Figure size, pixels.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

/// Writes the per-instant states of a plant run as CSV: `t_s`, per cylinder `extension{k}_in`,
/// `rate{k}_in_s`, `pressure{k}_psi`, `valve_drop{k}_psi`, `flow{k}_gpm`, `current{k}_mA`
/// (empty where the request exceeds the supply pressure), `force{k}_lbf`,
/// `moment{k}_inlbf`, then `total_flow_gpm`, `total_current_mA`, `power_in_W`,
/// `power_out_W` — the data of Figs. C-1 to C-6, in the thesis's units.
pub fn write_instants_csv(path: &Path, instants: &[Instant]) -> Result<(), CliError> {
    let io = |source: std::io::Error| CliError::Io {
        path: path.display().to_string(),
        source,
    };
    let n = instants.first().map_or(0, |i| i.cylinders.len());
    let mut header = vec!["t_s".to_owned()];
    for k in 1..=n {
        for (name, unit) in [
            ("extension", "in"),
            ("rate", "in_s"),
            ("pressure", "psi"),
            ("valve_drop", "psi"),
            ("flow", "gpm"),
            ("current", "mA"),
            ("force", "lbf"),
            ("moment", "inlbf"),
        ] {
            header.push(format!("{name}{k}_{unit}"));
        }
    }
    header.extend(
        [
            "total_flow_gpm",
            "total_current_mA",
            "power_in_W",
            "power_out_W",
        ]
        .map(String::from),
    );
    let mut w = csv::Writer::from_path(path).map_err(|e| io(e.into()))?;
    w.write_record(&header).map_err(|e| io(e.into()))?;
    let optional = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
    for i in instants {
        let mut row = vec![i.t.to_string()];
        for c in &i.cylinders {
            row.extend(
                [
                    c.extension / INCH,
                    c.rate / INCH,
                    c.pressure / PSI,
                    c.valve_drop / PSI,
                    c.flow / GPM,
                ]
                .map(|v| v.to_string()),
            );
            row.push(optional(c.current.map(|v| v / MILLIAMPERE)));
            row.extend([c.force / LBF, c.torque / IN_LBF].map(|v| v.to_string()));
        }
        row.push((i.total_flow / GPM).to_string());
        row.push(optional(i.total_current.map(|v| v / MILLIAMPERE)));
        row.push(i.power_in.to_string());
        row.push(i.power_out.to_string());
        w.write_record(&row).map_err(|e| io(e.into()))?;
    }
    w.flush().map_err(io)
}

/// Draws the thesis's Figs. C-1 to C-6 from a run into `dir` (created if missing), as
/// `{prefix}fig_c1_piston_displacement_velocity.png` … `{prefix}fig_c6_total_flow_current.png`;
/// `what` names the run in the titles. Returns the paths written.
pub fn figures_c1_to_c6(
    dir: &Path,
    prefix: &str,
    instants: &[Instant],
    what: &str,
) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let figures = figures_of(instants, what);
    let mut files = Vec::with_capacity(figures.len());
    for (name, mut figure) in figures {
        // A quantity undefined at every instant (current where every request exceeds the
        // supply pressure) leaves its panel empty: drop the panel rather than draw nothing.
        figure.panels.retain(|p| !p.series.is_empty());
        let path = dir.join(format!("{prefix}{name}"));
        figure.save_png(
            &path,
            FIGURE_SIZE.0,
            crate::output::figure_height(&figure, FIGURE_SIZE.1),
        )?;
        files.push(path);
    }
    Ok(files)
}

/// Per joint, one line per stretch of constant chamber of the quantity `f` of each
/// cylinder (in the unit `label` names): the chamber switch is a jump (Fig. C-2's "obvious
/// nonlinearity"), drawn as a break rather than a steep segment.
fn per_joint_panel(
    instants: &[Instant],
    label: &str,
    f: &dyn Fn(&hydraulics::CylinderState) -> Option<f64>,
) -> Panel {
    let n = instants.first().map_or(0, |i| i.cylinders.len());
    let mut panel = Panel::new(label);
    for k in 0..n {
        let mut segments: Vec<(Vec<f64>, Vec<f64>)> = Vec::new();
        let mut previous = None;
        for i in instants {
            let c = &i.cylinders[k];
            match f(c) {
                Some(v) => {
                    if previous != Some(c.chamber) {
                        segments.push((Vec::new(), Vec::new()));
                    }
                    if let Some((xs, ys)) = segments.last_mut() {
                        xs.push(i.t);
                        ys.push(v);
                    }
                    previous = Some(c.chamber);
                }
                None => previous = None,
            }
        }
        for (m, (xs, ys)) in segments.into_iter().enumerate() {
            let legend = if m == 0 {
                format!("link {}", k + 1)
            } else {
                String::new()
            };
            panel.push(Series::new(legend, xs, ys).joint(k + 1));
        }
    }
    panel
}

/// A total `f` of the plant at each instant (in the unit `label` names) as one line named
/// `legend`, broken where the quantity is undefined (current at over-pressure instants).
fn total_panel(
    instants: &[Instant],
    label: &str,
    legend: &str,
    f: &dyn Fn(&Instant) -> Option<f64>,
) -> Panel {
    let mut panel = Panel::new(label);
    let mut segment: (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let flush = |segment: &mut (Vec<f64>, Vec<f64>), panel: &mut Panel| {
        if !segment.0.is_empty() {
            let name = if panel.series.is_empty() { legend } else { "" };
            // Every piece in the palette's first colour, so the pieces read as one line.
            let (xs, ys) = (
                std::mem::take(&mut segment.0),
                std::mem::take(&mut segment.1),
            );
            panel.push(Series::new(name, xs, ys).joint(1));
        }
    };
    for i in instants {
        match f(i) {
            Some(v) => {
                segment.0.push(i.t);
                segment.1.push(v);
            }
            None => flush(&mut segment, &mut panel),
        }
    }
    flush(&mut segment, &mut panel);
    panel
}

/// Figs. C-1 to C-6 of a run's `instants`, each with its file name (without prefix);
/// `what` names the run in the titles.
fn figures_of(instants: &[Instant], what: &str) -> [(&'static str, Figure); 6] {
    let t: Vec<f64> = instants.iter().map(|i| i.t).collect();
    let per_joint = |label: &str, f: &dyn Fn(&hydraulics::CylinderState) -> Option<f64>| {
        per_joint_panel(instants, label, f)
    };
    let total = |label: &str, legend: &str, f: &dyn Fn(&Instant) -> Option<f64>| {
        total_panel(instants, label, legend, f)
    };
    let time = "time (s)";
    [
        (
            "fig_c1_piston_displacement_velocity.png",
            Figure::new(
                format!("Fig. C-1: piston displacement and velocity — {what}"),
                time,
            )
            .with(per_joint("ram displacement (in)", &|c| {
                Some(c.extension / INCH)
            }))
            .with(per_joint("ram velocity (in/s)", &|c| Some(c.rate / INCH))),
        ),
        (
            "fig_c2_pressure_drops.png",
            Figure::new(
                format!("Fig. C-2: pressure drop across servovalve and piston — {what}"),
                time,
            )
            .with(per_joint("valve drop (psi)", &|c| Some(c.valve_drop / PSI)))
            .with(per_joint("cylinder pressure (psi)", &|c| {
                Some(c.pressure / PSI)
            })),
        ),
        (
            "fig_c3_flow_current.png",
            Figure::new(
                format!("Fig. C-3: fluid flow and servovalve current — {what}"),
                time,
            )
            .with(per_joint("flow (gpm)", &|c| Some(c.flow / GPM)))
            .with(per_joint("servo current (mA)", &|c| {
                c.current.map(|i| i / MILLIAMPERE)
            })),
        ),
        (
            "fig_c4_force_moment.png",
            Figure::new(
                format!("Fig. C-4: piston force and joint moment — {what}"),
                time,
            )
            .with(per_joint("ram force (lbf)", &|c| Some(c.force / LBF)))
            .with(per_joint("joint moment (in·lbf)", &|c| {
                Some(c.torque / IN_LBF)
            })),
        ),
        (
            "fig_c5_power_efficiency.png",
            Figure::new(
                format!("Fig. C-5: total system power and efficiency — {what}"),
                time,
            )
            .with(
                total("power (W)", "power in", &|i| Some(i.power_in)).with(
                    Series::new(
                        "power out",
                        t.clone(),
                        instants.iter().map(|i| i.power_out).collect::<Vec<_>>(),
                    )
                    .joint(2),
                ),
            )
            .with(total("efficiency (%)", "out / in", &|i| {
                i.efficiency().map(|e| 100.0 * e)
            })),
        ),
        (
            "fig_c6_total_flow_current.png",
            Figure::new(
                format!("Fig. C-6: total flow and total servovalve current — {what}"),
                time,
            )
            .with(total("total flow (gpm)", "Σ|f|", &|i| {
                Some(i.total_flow / GPM)
            }))
            .with(total("total current (mA)", "Σ|I|", &|i| {
                i.total_current.map(|c| c / MILLIAMPERE)
            })),
        ),
    ]
}
