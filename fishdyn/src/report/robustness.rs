//! Beyond the thesis: Monte-Carlo model error (the `sweep` crate, docs/sweep.md),
//! beside the thesis's two ±25 % cases (§3.6.2), which are two corners of the cube the sweep
//! samples.

use super::Context;
use super::document::{Document, Table};
use super::file_name;
use crate::error::CliError;
use study::tracking::{SPEC_POSITION, SPEC_VELOCITY};
use sweep::quantile::Quantiles;
use sweep::{Metrics, Perturbation, Settings, Shard, Study, Summary, Sweep};

/// Samples of the report's sweep (`fishdyn sweep` defaults to 1000; the report keeps its run
/// time modest).
pub const SAMPLES: u64 = 400;

/// The thesis's two model-error cases (§3.6.2) and the factor on every mass, inertia and
/// added-mass moment that makes each.
const CORNERS: [(&str, f64); 2] = [("model +25 %", 1.25), ("model −25 %", 0.75)];

/// `v` per joint in scientific notation.
fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

/// Writes the Monte-Carlo subsection of the tracking section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    section_of(ctx, doc, SAMPLES)
}

/// One of the two tracking errors the sweep's tables report.
#[derive(Clone, Copy)]
enum Measure {
    /// The mean |position error| per joint, rad.
    Position,
    /// The mean |velocity error| per joint, rad/s.
    Velocity,
}

impl Measure {
    /// Its name in the text.
    fn what(self) -> &'static str {
        match self {
            Measure::Position => "position",
            Measure::Velocity => "velocity",
        }
    }

    /// Its unit.
    fn unit(self) -> &'static str {
        match self {
            Measure::Position => "rad",
            Measure::Velocity => "rad/s",
        }
    }

    /// The 1 % specification on every joint's mean |error|, in its unit.
    fn spec(self) -> f64 {
        match self {
            Measure::Position => SPEC_POSITION,
            Measure::Velocity => SPEC_VELOCITY,
        }
    }

    /// The per-joint mean |error| of a run.
    fn pick(self, m: &Metrics) -> &[f64] {
        match self {
            Measure::Position => &m.mean_pos_err,
            Measure::Velocity => &m.mean_vel_err,
        }
    }

    /// Its quantiles over the samples, if any sample completed.
    fn quantiles(self, summary: &Summary) -> Option<&Quantiles> {
        match self {
            Measure::Position => summary.mean_pos_err_quantiles.as_ref(),
            Measure::Velocity => summary.mean_vel_err_quantiles.as_ref(),
        }
    }
}

/// The thesis's two cases run through the sweep's loop: each label with its metrics, or
/// why it failed.
type Corners<'a> = Vec<(&'a str, Result<Metrics, String>)>;

/// The subsection with a sweep of `samples` samples.
fn section_of(ctx: &mut Context, doc: &mut Document, samples: u64) -> Result<(), CliError> {
    let settings = Settings::model_error(samples);
    doc.heading(
        3,
        "Beyond the thesis: Monte-Carlo model error, every parameter drawn independently \
         (docs/sweep.md)",
    );
    let study = match Study::new(&ctx.vehicle, &settings) {
        Ok(s) => s,
        Err(e) => {
            doc.paragraph(format!("Not assessed: {e}."));
            ctx.findings
                .push(format!("Monte-Carlo model error: not assessed ({e})."));
            return Ok(());
        }
    };
    let n = ctx.vehicle.links.len();
    let sweep = study.run_shard(Shard::WHOLE, &|| {});
    let summary = sweep.summary();
    let files = sweep.write(&ctx.dir)?;
    ctx.record(&files);
    // The thesis's two cases, as the corners of the cube (docs/sweep.md §1).
    let corners: Corners = CORNERS
        .into_iter()
        .map(|(label, f)| (label, study.run_factors(&Perturbation::thesis_case(n, f))))
        .collect();
    doc.paragraph(introduction(&settings, &sweep, &summary));
    for measure in [Measure::Position, Measure::Velocity] {
        let Some(q) = measure.quantiles(&summary) else {
            doc.paragraph(format!(
                "No sample completed: no {} quantiles.",
                measure.what()
            ));
            continue;
        };
        doc.table(quantile_table(measure, q, summary.samples, &corners, n));
    }
    let headline = format!(
        "{:.1} % of {} independent ±{} % draws meet the 1 % specification ({} failed)",
        100.0 * summary.fraction_meeting_spec,
        summary.samples,
        100.0 * settings.spread,
        summary.failed,
    );
    doc.paragraph(format!(
        "{headline}; {} draws were rejected as no physical model and drawn again. {}. Of the \
         thesis's cases, {}. The per-sample errors, factors and failures are in `{}`; the \
         whole sweep, mergeable with `fishdyn sweep merge`, in `{}`.",
        summary.rejected_draws,
        worst_sample(&summary),
        corner_placement(&sweep, &corners).join("; "),
        file_name(&files[1]),
        file_name(&files[0]),
    ));
    doc.figure(
        file_name(&files[2]),
        format!(
            "No thesis counterpart (the thesis ran two cases): every joint's mean position \
             (top) and velocity (bottom) error over the {} samples as a fraction of the 1 % \
             specification (dashed line at 1).",
            summary.samples
        ),
        &[file_name(&files[1]).as_str()],
    );
    ctx.findings.push(format!(
        "Monte-Carlo model error (beyond the thesis): {headline}; the thesis's +25 % and −25 % \
         cases reach {} × the specification.",
        corners
            .iter()
            .map(|(_, m)| m
                .as_ref()
                .map_or("failed".to_owned(), |m| format!("{:.2}", m.spec_ratio())))
            .collect::<Vec<_>>()
            .join(" and ")
    ));
    Ok(())
}

/// The subsection's opening paragraph: the thesis's two cases, what each sample draws
/// (spread in %), how it is run (duration in s), the seed, and the cube's corners.
fn introduction(settings: &Settings, sweep: &Sweep, summary: &Summary) -> String {
    format!(
        "The thesis tested model error with two cases, every matrix of the controller's model \
         25 % over and 25 % under the plant's (§3.6.2, the runs above). Here each of {} \
         samples draws every physical parameter's error independently, uniform within ±{} % \
         (per link its mass, inertia and centroid, and the five added-mass moments: {} \
         parameters), designs the LQR gains and the feedforward table on the perturbed model \
         and runs the closed loop on the true plant with the settings of the thesis's cases \
         (linear plant, continuous controller, {} s from the desired state). A draw that is no \
         physical model is drawn again (docs/sweep.md §1). The sweep is deterministic: seed \
         {}, sample i drawn from (seed, i) alone, the same result at any thread count (`fishdyn \
         sweep --samples {} --seed {}` reproduces it). The thesis's cases are the corners of \
         the same cube with every mass, inertia and moment × {} or × {} and the centroids \
         kept, run here through the sweep's own loop.",
        summary.samples,
        100.0 * settings.spread,
        sweep.parameters.len(),
        super::num(settings.seconds),
        settings.seed,
        settings.samples,
        settings.seed,
        CORNERS[0].1,
        CORNERS[1].1,
    )
}

/// Per joint of the `n`, the quantiles `q` of `measure`'s mean |error| over the `samples`
/// samples (p50, p90, p99, max, in its unit), beside the thesis's two cases, `corners`.
fn quantile_table(
    measure: Measure,
    q: &Quantiles,
    samples: u64,
    corners: &Corners,
    n: usize,
) -> Table {
    let (what, unit, spec) = (measure.what(), measure.unit(), measure.spec());
    let mut table = Table::new(
        format!(
            "Mean |{what} error| per joint ({unit}) over the {} samples (quantiles, \
             Hyndman and Fan's definition 7), beside the thesis's two ±25 % cases; the 1 % \
             specification is {spec} {unit}",
            samples
        ),
        &[
            "joint",
            "p50",
            "p90",
            "p99",
            "max",
            "model +25 % (thesis)",
            "model −25 % (thesis)",
        ],
    );
    for j in 0..n {
        let mut row = vec![
            format!("{}", j + 1),
            sci(q.p50[j]),
            sci(q.p90[j]),
            sci(q.p99[j]),
            sci(q.max[j]),
        ];
        for (_, corner) in corners {
            row.push(match corner {
                Ok(m) => sci(measure.pick(m)[j]),
                Err(_) => "failed".into(),
            });
        }
        table.row(row);
    }
    table
}

/// Where the thesis's cases fall among the samples: for each, its worst mean error as a
/// multiple of its specification, whether it meets it, and the percentage of samples whose
/// worst is at most the case's; or why the case failed.
fn corner_placement(sweep: &Sweep, corners: &Corners) -> Vec<String> {
    let ratios: Vec<f64> = sweep.records.iter().map(|r| r.spec_ratio()).collect();
    corners
        .iter()
        .map(|(label, m)| match m {
            Ok(m) => {
                let r = m.spec_ratio();
                let below = ratios.iter().filter(|&&x| x <= r).count();
                format!(
                    "the {label} case's worst mean error is {r:.2} × its specification ({}), \
                     at or above that of {:.0} % of the samples",
                    if m.meets_spec() { "met" } else { "**not met**" },
                    100.0 * below as f64 / ratios.len().max(1) as f64
                )
            }
            Err(e) => format!("the {label} case failed: {e}"),
        })
        .collect()
}

/// The sweep's worst sample: its index and its worst mean error as a multiple of the
/// specification, or how it failed.
fn worst_sample(summary: &Summary) -> String {
    summary.worst_sample.as_ref().map_or_else(
        || "There is no worst sample".to_owned(),
        |w| match (&w.spec_ratio, &w.failure) {
            (Some(r), _) => format!(
                "The worst sample, {}, reaches {r:.2} × the specification",
                w.index
            ),
            (None, Some(f)) => format!("The worst sample, {}, failed ({f})", w.index),
            (None, None) => format!("The worst sample is {}", w.index),
        },
    )
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, number, table, vcuuv};
    use super::*;
    use control::plant::PlantKind;
    use control::simulation::{self, Scenario};

    /// Hyndman and Fan's definition 7: x sorted, h = (N − 1) p, linear between neighbours.
    fn quantile(mut x: Vec<f64>, p: f64) -> f64 {
        x.sort_by(f64::total_cmp);
        let h = (x.len() - 1) as f64 * p;
        let (lo, frac) = (h.floor() as usize, h - h.floor());
        let hi = (lo + 1).min(x.len() - 1);
        x[lo] + frac * (x[hi] - x[lo])
    }

    /// The quantile cells are those of the per-sample errors the section writes to
    /// `sweep_samples.json`, recomputed here; the thesis's ±25 % corner columns are the report's
    /// own ±25 % runs (control's simulation of `Scenario::ModelOver`/`ModelUnder`: M, Ω, E of
    /// the controller's model × 1.25 or 0.75 with the gains redesigned), which scale every
    /// mass, inertia and moment alike; and the two corners differ.
    #[test]
    fn quantiles_and_corners_are_recomputed() {
        let (mut ctx, _dir) = vcuuv("robustness");
        let mut doc = Document::default();
        section_of(&mut ctx, &mut doc, 12).unwrap();
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(ctx.dir.join("sweep_samples.json")).unwrap(),
        )
        .unwrap();
        let records = json["records"].as_array().unwrap();
        assert_eq!(records.len(), 12);
        let errors = |j: usize| -> Vec<f64> {
            records
                .iter()
                .map(|r| r["metrics"]["mean_pos_err"][j].as_f64().expect("completed"))
                .collect()
        };
        let t = table(&doc, "Mean |position error| per joint");
        let close = |got: &str, want: f64, what: &str| {
            // Printed as {:.2e}: three digits.
            assert!(
                (number(got) / want - 1.0).abs() <= 5e-3 + 1e-12,
                "{what}: {got} vs {want}"
            );
        };
        for j in 0..ctx.vehicle.links.len() {
            let row = format!("{}", j + 1);
            for (column, p) in [("p50", 0.5), ("p90", 0.9), ("max", 1.0)] {
                close(cell(t, &row, column), quantile(errors(j), p), column);
            }
        }
        let mut corner = Vec::new();
        for (scenario, column) in [
            (Scenario::ModelOver, "model +25 % (thesis)"),
            (Scenario::ModelUnder, "model −25 % (thesis)"),
        ] {
            let config = study::tracking::scenario_config(
                &ctx.trajectory,
                &ctx.limits,
                scenario,
                &study::tracking::RunSettings::on(PlantKind::Linear),
            );
            let sim =
                simulation::simulate(&ctx.model, &ctx.trajectory, &ctx.limits, &config).unwrap();
            close(cell(t, "1", column), sim.metrics.mean_pos_err[0], column);
            corner.push(number(cell(t, "1", column)));
        }
        // The two model errors give different cells (5.85e-3 and 5.71e-3 rad for the VCUUV).
        assert_ne!(corner[0], corner[1]);
    }
}
