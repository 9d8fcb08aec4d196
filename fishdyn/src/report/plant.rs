//! The hydraulic plant (thesis §2.4 and Appendix C, docs/model.md §7 and §9): actuator limits, the
//! plant driven along the gait, and the Appendix C sizing study against Table C.2.

use super::document::{Document, Table};
use super::{Context, file_name, num};
use crate::error::CliError;
use crate::files::plant::{figures_c1_to_c6, write_instants_csv};
use control::actuator::THESIS_U_MAX_IN_LBF;
use geometry::Vehicle;
use geometry::units::{GPM, IN_LBF, INCH, LBF, MILLIAMPERE, PSI};
use hydraulics::study::{AppendixC, THESIS_TABLE_C2};
use hydraulics::{ActuatorLimit, Instant, Plant, Summary, actuator_limits};
use study::plant::feedforward;
use swim::gait::JointTrajectory;

/// Gait periods and samples per period of the gait-driven plant run.
const GAIT_PERIODS: usize = 2;
/// Samples per gait period.
const GAIT_SAMPLES: usize = 400;

/// Writes the figures and CSV of one plant run with file prefix `prefix`; returns the
/// figure and CSV file names.
fn outputs(
    ctx: &mut Context,
    prefix: &str,
    instants: &[Instant],
    what: &str,
) -> Result<(Vec<String>, String), CliError> {
    let figures = figures_c1_to_c6(&ctx.dir, prefix, instants, what)?;
    let csv = ctx.dir.join(format!("{prefix}hydraulics.csv"));
    write_instants_csv(&csv, instants)?;
    ctx.record(&figures);
    ctx.record(std::slice::from_ref(&csv));
    Ok((
        figures.iter().map(|p| file_name(p)).collect(),
        file_name(&csv),
    ))
}

/// Captions of Figs. C-1 to C-6 (the thesis's titles).
const CAPTIONS: [&str; 6] = [
    "Fig. C-1 (thesis: piston displacement and velocity), in and in/s",
    "Fig. C-2 (thesis: pressure drop across servovalve and piston), psi",
    "Fig. C-3 (thesis: fluid flow and servovalve current), gpm and mA",
    "Fig. C-4 (thesis: piston force and joint moment), lbf and in·lbf",
    "Fig. C-5 (thesis: total system power and efficiency), W and %",
    "Fig. C-6 (thesis: total flowrate and total servovalve current), gpm and mA",
];

/// Writes the hydraulics section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let v = ctx.vehicle.clone();
    let n = v.links.len();
    doc.heading(2, "6. Hydraulic plant (thesis §2.4, Appendix C)");
    let Some(hydraulic) = &v.hydraulics else {
        doc.paragraph(format!(
            "{} has no [hydraulics] table: its actuator limits come from its [actuators] table \
             ({}), and there is no hydraulic plant to study.",
            v.name,
            ctx.limits.source()
        ));
        return Ok(());
    };
    let pressure = hydraulic.system_pressure;
    let limits = actuator_limits(&v, pressure)?;
    let thesis = n == THESIS_U_MAX_IN_LBF.len() && ctx.embedded;
    doc.table(limits_table(&limits, pressure, thesis));
    if ctx.limits.source() == control::actuator::LimitSource::Table {
        doc.paragraph(
            "The controller does not use these limits: the file's [actuators] torque_limit \
             states the limits, and a stated limit wins over what the cylinders imply.",
        );
    }
    let gait = along_the_gait(ctx, doc, &v)?;
    appendix_c(ctx, doc, &v, &gait)
}

/// The actuator limits of the cylinders at the system pressure `pressure` (Pa), per joint:
/// bore area (in²), lateral offset (in), u_max with the thesis's arm, the exact arm and on
/// the annulus side (in·lbf), and beside docs/model.md §7's when `thesis`.
fn limits_table(limits: &[ActuatorLimit], pressure: f64, thesis: bool) -> Table {
    let mut header = vec![
        "joint",
        "bore (in²)",
        "lateral offset (in)",
        "u_max (in·lbf)",
        "u_max, exact arm (in·lbf)",
        "u_max, annulus side (in·lbf)",
    ];
    if thesis {
        header.extend(["docs/model.md §7 (in·lbf)", "difference"]);
    }
    let mut table = Table::new(
        format!(
            "Actuator limits at the file's system_pressure, {} psi: pressure × bore area × \
             lateral offset of the distal attachment (the thesis's moment arm); exact arm uses \
             |∂s/∂q| at q = 0, the annulus side is the weaker direction",
            num(pressure / PSI)
        ),
        &header,
    );
    for (k, l) in limits.iter().enumerate() {
        let mut row = vec![
            format!("{}", l.joint),
            format!("{:.4}", l.bore_area / (INCH * INCH)),
            format!("{:.3}", l.lateral_offset / INCH),
            format!("{:.1}", l.torque / IN_LBF),
            format!("{:.1}", l.torque_exact / IN_LBF),
            format!("{:.1}", l.torque_annulus / IN_LBF),
        ];
        if thesis {
            row.push(num(THESIS_U_MAX_IN_LBF[k]));
            row.push(super::percent(l.torque / IN_LBF, THESIS_U_MAX_IN_LBF[k]));
        }
        table.row(row);
    }
    table
}

/// The "Along the gait" subsection: runs `v`'s plant on the computed-torque feedforward
/// along its gait, renders the per-cylinder peaks and the over-supply flags, writes and
/// shows Figs. C-1 to C-6 of the run; returns the run's summary.
fn along_the_gait(ctx: &mut Context, doc: &mut Document, v: &Vehicle) -> Result<Summary, CliError> {
    let plant = Plant::new(v)?;
    let history = feedforward(v, GAIT_PERIODS, GAIT_SAMPLES)?;
    let run = plant.run(&history)?;
    let supply = plant.supply();
    doc.heading(3, "Along the gait");
    doc.paragraph(format!(
        "The plant driven by the feedforward torque τ = M q̈ + Ω q̇ + E q along the desired \
         motion ({GAIT_PERIODS} periods at {} Hz), supply {:.0} psi, servovalves {:.4} gpm/mA \
         at {:.0} psi rated {:.0} mA.",
        num(v.gait.frequency),
        supply.pressure / PSI,
        supply.valve_gain / GPM * MILLIAMPERE,
        supply.reference_pressure / PSI,
        supply.max_current / MILLIAMPERE
    ));
    let s = &run.summary;
    doc.table(cylinder_table(s, plant.joints()));
    let flagged = s.over_pressure_samples + s.over_current_samples > 0;
    doc.paragraph(if flagged {
        format!(
            "**Flagged:** {} of {} instants need more than the supply pressure and {} more than \
             the rated current (first at {:.3} s): the estimated loads exceed what this plant \
             can deliver at {} Hz, so its totals at those instants are not physical.",
            s.over_pressure_samples,
            s.samples,
            s.over_current_samples,
            s.first_flag.unwrap_or(0.0),
            num(v.gait.frequency)
        )
    } else {
        "No instant exceeds the supply pressure or the valves' rated current.".to_owned()
    });
    let (figures, csv) = outputs(ctx, "gait_", &run.instants, &format!("{} gait", v.name))?;
    for (file, caption) in figures.iter().zip(CAPTIONS) {
        doc.figure(
            file.clone(),
            format!("{caption}; {} along its gait.", v.name),
            &[csv.as_str()],
        );
    }
    Ok(run.summary)
}

/// Per cylinder of the `joints`, along the gait: peak |flow| (gpm), peak |current| (mA),
/// peak pressure (psi), least valve drop (psi) and peak |force| (lbf).
fn cylinder_table(s: &Summary, joints: usize) -> Table {
    let mut table = Table::new(
        "Per cylinder, along the gait",
        &[
            "cylinder",
            "peak |flow| (gpm)",
            "peak |I| (mA)",
            "peak pressure (psi)",
            "min valve drop (psi)",
            "peak |F| (lbf)",
        ],
    );
    for k in 0..joints {
        table.row(vec![
            format!("{}", k + 1),
            format!("{:.4}", s.cylinder_flow_peak[k] / GPM),
            format!("{:.2}", s.cylinder_current_peak[k] / MILLIAMPERE),
            format!("{:.1}", s.cylinder_pressure_peak[k] / PSI),
            format!("{:.1}", s.cylinder_valve_drop_min[k] / PSI),
            format!("{:.1}", s.cylinder_force_peak[k] / LBF),
        ]);
    }
    table
}

/// The Appendix C subsection: the thesis's own sizing study on `v`'s joint amplitudes (the
/// VCUUV's when `v` has not four joints), its results against Table C.2, its figures, and
/// the section's finding with the gait run's summary `gait`.
fn appendix_c(
    ctx: &mut Context,
    doc: &mut Document,
    v: &Vehicle,
    gait: &Summary,
) -> Result<(), CliError> {
    let n = v.links.len();
    doc.heading(3, "The Appendix C sizing study, against Table C.2");
    let amplitudes = if n == 4 {
        ctx.trajectory.amplitudes().to_vec()
    } else {
        let vcuuv = Vehicle::vcuuv();
        JointTrajectory::from_gait(&vcuuv.links, &vcuuv.gait)?
            .amplitudes()
            .to_vec()
    };
    doc.paragraph(format!(
        "The thesis's stated inputs (0.5 Hz, 30° lag between joints, maximum torques \
         950/500/200/150 in·lbf, moment arms 4.76/4.76/3.18/1.59 in, bores 1/0.75/0.75/0.75 in, \
         alternating orientation, 320 psi, HR Textron valve 0.4 gpm at 50 mA and 1000 psi) with \
         the choices of `docs/hydraulics.md`: joint amplitudes {} deg ({}), torque leading \
         displacement by 45°.",
        amplitudes
            .iter()
            .map(|a| format!("{:.3}", a.to_degrees()))
            .collect::<Vec<_>>()
            .join("/"),
        if n == 4 {
            format!("the peak joint angles of the {} gait", v.name)
        } else {
            format!(
                "this geometry has {n} joints, so the VCUUV's gait amplitudes are used: the study \
                 is of the thesis's four-cylinder hardware"
            )
        }
    ));
    let study = AppendixC::thesis(&amplitudes)?;
    let result = study.run()?;
    let ours = result.table.entries();
    doc.table(table_c2(&ours));
    let efficiency = ours[6].1;
    ctx.findings.push(format!(
        "Hydraulics: Appendix C efficiency {:.1} % (Table C.2: 39 %), peak output power {:.1} W \
         (23.5 W); along the default gait {} of {} instants exceed the supply.",
        100.0 * efficiency,
        ours[4].1,
        gait.over_pressure_samples,
        gait.samples
    ));
    let (figures, csv) = outputs(ctx, "appendix_c_", &result.instants, "Appendix C study")?;
    for (file, caption) in figures.iter().zip(CAPTIONS) {
        doc.figure(
            file.clone(),
            format!("{caption}; the Appendix C study."),
            &[csv.as_str()],
        );
    }
    Ok(())
}

/// Table C.2 beside this model's study, entry by entry (`ours`: key, value, unit), the
/// average efficiency in %.
fn table_c2(ours: &[(&str, f64, &str)]) -> Table {
    let mut table = Table::new(
        "Table C.2 (hydraulic plant final summary) and this model",
        &["quantity", "Table C.2", "this model", "difference"],
    );
    for ((key, a, unit), (_, b, _)) in ours.iter().zip(THESIS_TABLE_C2.entries()) {
        let (a, b, unit) = if *key == "efficiency_avg" {
            (100.0 * a, 100.0 * b, "%")
        } else {
            (*a, b, *unit)
        };
        table.row(vec![
            format!("{} ({unit})", key.replace('_', " ")),
            num(b),
            format!("{a:.3}"),
            super::percent(a, b),
        ]);
    }
    table
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, context_of, number, table, vcuuv};
    use super::*;
    use std::f64::consts::PI;

    fn render(ctx: &mut Context) -> Document {
        let mut doc = Document::default();
        section(ctx, &mut doc).unwrap();
        doc
    }

    /// u_max by hand: pressure × (π/4) bore² × the lateral offset of the distal attachment
    /// (bores 1, 0.75, 0.5, 0.5 in; offsets 2.3, 2.144, 1.19, 0.953 in, geometry/vcuuv.toml),
    /// printed to 0.1 in·lbf.
    fn umax_by_hand(psi: f64) -> [f64; 4] {
        let area = |b: f64| PI / 4.0 * b * b;
        [
            psi * area(1.0) * 2.3,
            psi * area(0.75) * 2.144,
            psi * area(0.5) * 1.19,
            psi * area(0.5) * 0.953,
        ]
    }

    #[test]
    fn limits_and_table_c2_rows_are_recomputed() {
        let (mut ctx, _dir) = vcuuv("plant");
        let doc = render(&mut ctx);
        let t = table(
            &doc,
            "Actuator limits at the file's system_pressure, 700 psi",
        );
        for (j, u) in umax_by_hand(700.0).iter().enumerate() {
            let got = number(cell(t, &format!("{}", j + 1), "u_max (in·lbf)"));
            assert!(
                (got - u).abs() <= 0.05 + 1e-9,
                "joint {}: {got} vs {u}",
                j + 1
            );
        }
        // The Appendix C study's averages in closed form (fishdyn/tests/hydraulics.rs derives
        // them): mean Σ|f| = Σ d sinθ ω (A_bore + A_annulus)/π, mean output power
        // (ω/2) sin 45° Σ τ sinθ, input power 320 psi × flow.
        let amplitudes = ctx.trajectory.amplitudes();
        let (torque, arm) = ([950.0, 500.0, 200.0, 150.0], [4.76, 4.76, 3.18, 1.59]);
        let (bore, rod) = ([1.0, 0.75, 0.75, 0.75], [0.375, 0.3125, 0.3125, 0.3125]);
        let omega = PI;
        let area = |d: f64| PI / 4.0 * d * d;
        let flow: f64 = (0..4)
            .map(|i| {
                arm[i] * amplitudes[i].sin() * omega * (2.0 * area(bore[i]) - area(rod[i])) / PI
            })
            .sum::<f64>()
            * 60.0
            / 231.0;
        let out: f64 = omega / 2.0
            * 45f64.to_radians().sin()
            * (0..4).map(|i| torque[i] * amplitudes[i].sin()).sum::<f64>()
            * 0.112_984_829;
        let input = 320.0 * flow * 6894.757 * 6.309_019_64e-5;
        let c2 = table(&doc, "Table C.2 (hydraulic plant final summary)");
        for (row, value) in [
            ("flow gpm avg (gpm)", flow),
            ("power out w avg (W)", out),
            ("power in w avg (W)", input),
            ("efficiency avg (%)", 100.0 * out / input),
        ] {
            let got = number(cell(c2, row, "this model"));
            // Printed with three decimals; the study's own quadrature is within 1e-4.
            assert!(
                (got - value).abs() <= 5e-4 + 1e-4 * value,
                "{row}: {got} vs {value} by hand"
            );
        }
        // Trapp 1998, Table C.2's printed column.
        assert_eq!(number(cell(c2, "efficiency avg (%)", "Table C.2")), 39.0);
        assert_eq!(number(cell(c2, "power out w peak (W)", "Table C.2")), 23.5);
    }

    /// A different system pressure moves the limits by its ratio; the Appendix C study, run at
    /// its own 320 psi, does not move.
    #[test]
    fn the_system_pressure_moves_the_limits() {
        let mut v = Vehicle::vcuuv();
        let hydraulics = v.hydraulics.as_mut().unwrap();
        hydraulics.system_pressure *= 800.0 / 700.0;
        let (mut ctx, _dir) = context_of(v, false, "plant-800psi");
        let doc = render(&mut ctx);
        let t = table(
            &doc,
            "Actuator limits at the file's system_pressure, 800 psi",
        );
        let got = number(cell(t, "1", "u_max (in·lbf)"));
        let want = umax_by_hand(800.0)[0];
        assert!((got - want).abs() <= 0.05 + 1e-9, "{got} vs {want}");
        assert!((got - umax_by_hand(700.0)[0]).abs() > 100.0);
    }
}
