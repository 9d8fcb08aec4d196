//! The hydraulic plant (thesis §2.4 and Appendix C, docs/model.md §7 and §9): actuator limits, the
//! plant driven along the gait, and the Appendix C sizing study against Table C.2.

use super::document::{Document, Table};
use super::{Context, file_name, num};
use crate::commands::hydraulics::{feedforward, figures_c1_to_c6, write_instants_csv};
use crate::error::CliError;
use control::actuator::THESIS_U_MAX_IN_LBF;
use geometry::Vehicle;
use geometry::units::{GPM, IN_LBF, INCH, LBF, MILLIAMPERE, PSI};
use hydraulics::study::{AppendixC, THESIS_TABLE_C2};
use hydraulics::{Instant, Plant, actuator_limits};
use swim::gait::JointTrajectory;

/// Gait periods and samples per period of the gait-driven plant run.
const GAIT_PERIODS: usize = 2;
/// Samples per gait period.
const GAIT_SAMPLES: usize = 400;

fn numeric(e: impl std::fmt::Display) -> CliError {
    CliError::Numeric(e.to_string())
}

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
    let limits = actuator_limits(&v, pressure).map_err(numeric)?;
    let thesis = n == THESIS_U_MAX_IN_LBF.len() && ctx.embedded;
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
    doc.table(table);
    if ctx.limits.source() == control::actuator::LimitSource::Table {
        doc.paragraph(
            "The controller does not use these limits: the file's [actuators] torque_limit \
             states the limits, and a stated limit wins over what the cylinders imply.",
        );
    }

    // The plant along the gait, driven by the computed-torque feedforward.
    let plant = Plant::new(&v).map_err(numeric)?;
    let history = feedforward(&v, GAIT_PERIODS, GAIT_SAMPLES)?;
    let run = plant.run(&history).map_err(numeric)?;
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
    for k in 0..plant.joints() {
        table.row(vec![
            format!("{}", k + 1),
            format!("{:.4}", s.cylinder_flow_peak[k] / GPM),
            format!("{:.2}", s.cylinder_current_peak[k] / MILLIAMPERE),
            format!("{:.1}", s.cylinder_pressure_peak[k] / PSI),
            format!("{:.1}", s.cylinder_valve_drop_min[k] / PSI),
            format!("{:.1}", s.cylinder_force_peak[k] / LBF),
        ]);
    }
    doc.table(table);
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

    // Appendix C: the thesis's own sizing study.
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
    let study = AppendixC::thesis(&amplitudes).map_err(numeric)?;
    let result = study.run().map_err(numeric)?;
    let mut table = Table::new(
        "Table C.2 (hydraulic plant final summary) and this model",
        &["quantity", "Table C.2", "this model", "difference"],
    );
    let ours = result.table.entries();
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
    doc.table(table);
    let efficiency = ours[6].1;
    ctx.findings.push(format!(
        "Hydraulics: Appendix C efficiency {:.1} % (Table C.2: 39 %), peak output power {:.1} W \
         (23.5 W); along the default gait {} of {} instants exceed the supply.",
        100.0 * efficiency,
        ours[4].1,
        s.over_pressure_samples,
        s.samples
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
