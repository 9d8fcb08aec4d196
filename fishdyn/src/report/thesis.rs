//! Report section: every number the thesis publishes that fishdyn computes, on this vehicle
//! and on the as-printed VCUUV, side by side (docs/model.md §14; the table of `fishdyn
//! thesis`), with the scored scenarios over the added-mass band of Fig. 2-17.

use super::Context;
use super::document::{Document, Table};
use crate::error::CliError;
use crate::text::published_numbers;
use geometry::Vehicle;
use study::thesis::{ADDED_MASS_BAND, Readings, band, table};

/// Writes the section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    doc.heading(2, "The thesis's published numbers, side by side");
    if ctx.vehicle.links.len() != 4 || ctx.vehicle.hydraulics.is_none() {
        doc.paragraph(
            "The thesis publishes its numbers for the four-link, hydraulic VCUUV; this vehicle \
             is not one (`fishdyn thesis` compares the VCUUV's readings, docs/model.md §14).",
        );
        return Ok(());
    }
    let printed = Vehicle::vcuuv_as_printed();
    let rows = table(&Readings::of(&ctx.vehicle)?, &Readings::of(&printed)?);
    let holds = rows.iter().filter(|r| r.holds).count();
    let printed_holds = rows
        .iter()
        .filter(|r| r.number.thesis.holds(r.as_printed))
        .count();
    doc.paragraph(format!(
        "Every number the thesis publishes that fishdyn computes (docs/model.md §14), for {} \
         and for {} (Table 2.1 read literally). The calibration set fixed one value each of the \
         calibrated reading; the validation set fixed nothing. {holds} of {} hold here, \
         {printed_holds} on the as-printed reading. `fishdyn thesis --json` prints the same table.",
        ctx.vehicle.name,
        printed.name,
        rows.len()
    ));
    let mut t = published_numbers("Published numbers", &rows);
    for row in &mut t.rows {
        row[0] = format!("`{}`", row[0]);
        if row[6] == "no" {
            row[6] = "**no**".into();
        }
    }
    doc.table(t);
    let mut b = Table::new(
        "The scored scenarios over Fig. 2-17's added-mass band (worst joint's mean errors)",
        &[
            "C_a",
            "scenario",
            "mean |e_q| (rad)",
            "mean |e_v| (rad/s)",
            "1 % spec",
        ],
    );
    for point in band(&ctx.vehicle, &ADDED_MASS_BAND)? {
        for (s, q, qd, ok) in &point.scenarios {
            b.row(vec![
                format!("{:.3}", point.added_mass_coefficient),
                s.name().to_owned(),
                format!("{q:.2e}"),
                format!("{qd:.2e}"),
                if *ok { "met" } else { "**not met**" }.to_owned(),
            ]);
        }
    }
    doc.table(b);
    ctx.findings.push(format!(
        "The thesis's published numbers: {holds} of {} hold on {}, {printed_holds} on the \
         as-printed reading (docs/model.md §14).",
        rows.len(),
        ctx.vehicle.name
    ));
    Ok(())
}
