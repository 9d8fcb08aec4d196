//! Beyond the thesis: the vehicle swimming free and turning (docs/model.md §11, the
//! `freeswim` crate): the gait and a tail bias each way with the forebody floating,
//! a heading step under the heading controller, the speed and turn rates beside the published
//! ones, and the thesis's clamped forebody checked (its yaw recoil, and how much the joint
//! torques change between the clamped and the free forebody).

use super::document::{Document, Table};
use super::{Context, file_name, num};
use crate::error::CliError;
use crate::files::swimming;
use freeswim::Medium;
use freeswim::swimming::{Outcome, Settings, Summary};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use std::path::{Path, PathBuf};
use study::swimming::{
    BIAS_DEG, DEWAR_GRAHAM_BL_S, DEWAR_GRAHAM_HZ, FreeRun, HEADING_STEP_AT_S, HEADING_STEP_DEG,
    TorqueCheck, VCUUV_SPEED_M_S, VCUUV_TURN_DEG_S, report_runs, swim_all,
};

/// Joints as a list, `1, 3`, or `none`.
fn joint_list(joints: &[usize]) -> String {
    if joints.is_empty() {
        "none".into()
    } else {
        joints
            .iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// What the section's four free-swimming runs produced: the vehicle and the settings they
/// share, the runs (gait, tail bias each way, heading step, in that order), their traces
/// and steady-state summaries, the torque check of each and the file name of each run's CSV.
struct Swims {
    /// The vehicle swum.
    vehicle: Vehicle,
    /// The settings every run shares (frequency in Hz, duration in s, initial speed in m/s).
    base: Settings,
    /// The four runs of [`report_runs`].
    runs: [FreeRun; 4],
    /// Each run's trace and steady-state summary, in the order of `runs`.
    outcomes: Vec<Outcome>,
    /// Each run's peak joint torques against the actuator limits, in the order of `runs`.
    checks: Vec<TorqueCheck>,
    /// The file name of each run's trace CSV, in the order of `runs`.
    csv: Vec<String>,
}

impl Swims {
    /// The gait run's steady state (no bias).
    fn gait(&self) -> &Summary {
        &self.outcomes[0].summary
    }

    /// The steady states of the +bias and −bias runs.
    fn biased(&self) -> (&Summary, &Summary) {
        (&self.outcomes[1].summary, &self.outcomes[2].summary)
    }
}

/// Writes the free-swimming section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    doc.heading(
        2,
        "8. Beyond the thesis: swimming free and turning (docs/model.md §11)",
    );
    let v = ctx.vehicle.clone();
    let base = Settings::of_vehicle(&v, Medium::Water);
    let runs = report_runs();
    let outcomes = match swim_all(&ctx.vehicle, &base, &runs) {
        Ok(o) => o,
        Err(e) => {
            doc.paragraph(format!("Not assessed: {e}."));
            ctx.findings
                .push(format!("Swimming free: not assessed ({e})."));
            return Ok(());
        }
    };
    doc.paragraph(introduction(&base));
    let csv = write_traces(ctx, &runs, &outcomes)?;
    let checks: Vec<TorqueCheck> = outcomes
        .iter()
        .map(|o| TorqueCheck::of(&v, &o.summary))
        .collect();
    let swims = Swims {
        vehicle: v,
        base,
        runs,
        outcomes,
        checks,
        csv,
    };
    doc.table(steady_state_table(&swims));
    doc.table(published_table(&swims));
    doc.paragraph(published_comparison(&swims));
    if let Some(paragraph) = terminal_speed(&swims) {
        doc.paragraph(paragraph);
    }
    let [paths, heading_speed, recoil, step] = write_figures(ctx, &swims)?;
    run_figures(doc, &swims, &paths, &heading_speed, &recoil);
    heading_control(doc, &swims, &step);
    clamped_forebody(ctx, doc, &swims);
    Ok(())
}

/// The section's opening paragraph: what the thesis assumed, what floats here, the four
/// runs and how they are integrated.
fn introduction(base: &Settings) -> String {
    format!(
        "The thesis clamps the forebody, assumes the speed U and leaves heading control to \
         future work (§2.5, §4.3). Here the forebody floats (`freeswim`, docs/model.md §11): the \
         joints follow the gait at {} Hz exactly, plus a tail bias shared by the joints, and \
         the forward speed, heading and recoil follow from Lighthill's large-amplitude reactive \
         forces on the whole body and the resistive drag. Four runs of {} s each, the duration \
         `fishdyn swim` uses, from the gait's U = {} m/s: the gait alone, a constant tail bias \
         of +{BIAS_DEG}° and −{BIAS_DEG}° (a positive bias turns clockwise), and a \
         {HEADING_STEP_DEG}° heading step commanded at {HEADING_STEP_AT_S} s and tracked by the \
         heading controller. RK4 at {} steps per period; steady-state figures over the whole \
         periods of each run's second half.",
        num(base.frequency),
        num(base.duration),
        num(base.initial_speed),
        freeswim::swimming::STEPS_PER_PERIOD
    )
}

/// Writes each run's trace as `{stem}.csv` in the report's folder; returns their file names.
fn write_traces(
    ctx: &mut Context,
    runs: &[FreeRun],
    outcomes: &[Outcome],
) -> Result<Vec<String>, CliError> {
    let mut csv = Vec::new();
    for (run, out) in runs.iter().zip(outcomes) {
        let path = ctx.dir.join(format!("{}.csv", run.stem));
        swimming::write_trace_csv(&path, &out.trace)?;
        ctx.record(std::slice::from_ref(&path));
        csv.push(file_name(&path));
    }
    Ok(csv)
}

/// The joints over the torque limit in `check`, or a dash when the vehicle states no limits.
fn over_limit(check: &TorqueCheck) -> String {
    match &check.limits {
        Some(_) => joint_list(&check.over_limit),
        None => "— (no limits stated)".into(),
    }
}

/// The steady state of each run: mean forward speed (m/s and body lengths/s), mean turn
/// rate (°/s), path radius (m), yaw (°) and sway (m) recoil, joints over the torque limit.
fn steady_state_table(swims: &Swims) -> Table {
    let mut table = Table::new(
        "Steady state of each run: mean forward speed, mean turn rate (positive counter-\
         clockwise), path radius, recoil (peak-to-peak about the trend), joints whose peak \
         torque exceeds the actuator limit",
        &[
            "run",
            "speed (m/s)",
            "speed (body lengths/s)",
            "turn rate (°/s)",
            "path radius (m)",
            "yaw recoil (° p-p)",
            "sway recoil (m p-p)",
            "over the torque limit (joints)",
        ],
    );
    for ((run, out), check) in swims.runs.iter().zip(&swims.outcomes).zip(&swims.checks) {
        let s = &out.summary;
        table.row(vec![
            run.label.clone(),
            format!("{:.3}", s.speed),
            format!("{:.3}", s.speed_body_lengths),
            format!("{:.2}", s.turn_rate.to_degrees()),
            s.path_radius
                .map_or("— (straight)".to_owned(), |r| format!("{r:.2}")),
            format!("{:.3}", s.yaw_recoil.to_degrees()),
            format!("{:.4}", s.sway_recoil),
            over_limit(check),
        ]);
    }
    table
}

/// The gait's forward speed (body lengths/s and m/s) and the biased runs' turn rates (°/s)
/// beside Dewar and Graham's speed and the VCUUV's trials.
fn published_table(swims: &Swims) -> Table {
    let (base, gait) = (&swims.base, swims.gait());
    let (plus, minus) = swims.biased();
    let body_length = swims.vehicle.gait.body_length;
    let mut table = Table::new(
        "Speed and turning beside the published figures (Dewar and Graham, thesis ref. [5]; \
         the VCUUV's trials, Anderson and Chhabra 2002, docs/model.md §11)",
        &["quantity", "this model", "published"],
    );
    table.row(vec![
        format!(
            "forward speed at {} Hz (body lengths/s)",
            num(base.frequency)
        ),
        format!("{:.3}", gait.speed_body_lengths),
        format!(
            "{DEWAR_GRAHAM_BL_S} at {DEWAR_GRAHAM_HZ} Hz (yellowfin tuna; the thesis's assumed \
             U, {} m/s for this body length of {} m)",
            num(DEWAR_GRAHAM_BL_S * body_length),
            num(body_length)
        ),
    ]);
    table.row(vec![
        format!("forward speed at {} Hz (m/s)", num(base.frequency)),
        format!("{:.3}", gait.speed),
        format!(
            "the VCUUV swam at up to {VCUUV_SPEED_M_S} ({} body lengths/s)",
            num(VCUUV_SPEED_M_S / body_length)
        ),
    ]);
    table.row(vec![
        format!("turn rate with ±{BIAS_DEG}° tail bias (°/s)"),
        format!(
            "{:+.2} and {:+.2}",
            plus.turn_rate.to_degrees(),
            minus.turn_rate.to_degrees()
        ),
        format!("the VCUUV turned at up to {VCUUV_TURN_DEG_S}"),
    ]);
    table
}

/// The paragraph under the published figures: the speed and turn rates as ratios of the
/// published ones, and whether the two biases turn the vehicle in opposite senses.
fn published_comparison(swims: &Swims) -> String {
    let (base, gait) = (&swims.base, swims.gait());
    let (plus, minus) = swims.biased();
    let opposite = plus.turn_rate * minus.turn_rate < 0.0;
    format!(
        "At {} Hz the free body settles at {:.3} body lengths/s, {} Dewar and Graham's \
         {DEWAR_GRAHAM_BL_S} at {DEWAR_GRAHAM_HZ} Hz that the thesis assumes, and {} the \
         VCUUV's {VCUUV_SPEED_M_S} m/s. A tail bias of ±{BIAS_DEG}° turns it at {:.1} and \
         {:.1} °/s ({}), {} the {VCUUV_TURN_DEG_S} °/s the VCUUV reached. The drag and the \
         forebody's mass are estimates (docs/model.md §11.2, §11.4), so the speed is an \
         estimate too.",
        num(base.frequency),
        gait.speed_body_lengths,
        relation(gait.speed_body_lengths, DEWAR_GRAHAM_BL_S),
        relation(gait.speed, VCUUV_SPEED_M_S),
        plus.turn_rate.to_degrees(),
        minus.turn_rate.to_degrees(),
        if opposite {
            "opposite senses, as they must be"
        } else {
            "**not** of opposite sense"
        },
        relation(
            plus.turn_rate.abs().max(minus.turn_rate.abs()).to_degrees(),
            VCUUV_TURN_DEG_S
        ),
    )
}

/// Whether the gait run's speed has settled: compares the mean surge (m/s) over the steady
/// window's first and last period, and returns a warning paragraph when they differ by more
/// than 1 %.
fn terminal_speed(swims: &Swims) -> Option<String> {
    let gait = swims.gait();
    let tr = &swims.outcomes[0].trace;
    let per = freeswim::swimming::SAMPLES_PER_PERIOD;
    let first = tr
        .time
        .iter()
        .position(|&t| t >= gait.window_start)
        .unwrap_or(0);
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let (early, late) = (
        mean(&tr.surge[first..(first + per).min(tr.surge.len())]),
        mean(&tr.surge[tr.surge.len().saturating_sub(per)..]),
    );
    let rise = (late - early) / early;
    (rise.abs() > 0.01).then(|| {
        format!(
            "The gait run has not reached its terminal speed in {} s: over the steady window its \
             mean speed per period still changes by {:+.1} %, from {:.3} to {:.3} m/s, so the \
             mean above {} it.",
            num(swims.base.duration),
            100.0 * rise,
            early,
            late,
            if rise > 0.0 {
                "understates"
            } else {
                "overstates"
            }
        )
    })
}

/// Draws and records the section's four figures: the paths in the plane, heading and
/// speed against time, the gait's recoil, and the heading step; returns their paths in
/// that order.
fn write_figures(ctx: &mut Context, swims: &Swims) -> Result<[PathBuf; 4], CliError> {
    let (name, outcomes) = (&swims.vehicle.name, &swims.outcomes);
    let traces: Vec<(&str, &freeswim::swimming::Trace)> = swims.runs[..3]
        .iter()
        .zip(outcomes)
        .map(|(r, o)| (r.label.as_str(), &o.trace))
        .collect();
    let paths = ctx.dir.join("free_paths.png");
    swimming::save_shape(&swimming::path_figure(name, &traces), &paths)?;
    let heading_speed = ctx.dir.join("free_heading_speed.png");
    swimming::save(
        &swimming::heading_and_speed_figure(name, &traces),
        &heading_speed,
    )?;
    let recoil = ctx.dir.join("free_recoil.png");
    swimming::save(&swimming::recoil_figure(name, &outcomes[0].trace), &recoil)?;
    let step = ctx.dir.join("free_heading_step.png");
    swimming::save(&swimming::heading_figure(name, &outcomes[3].trace), &step)?;
    let figures = [paths, heading_speed, recoil, step];
    ctx.record(&figures);
    Ok(figures)
}

/// The figures of the gait and the biased runs: their paths (m), heading (°) and speed
/// (m/s), and the gait's recoil (m/s, °/s).
fn run_figures(
    doc: &mut Document,
    swims: &Swims,
    paths: &Path,
    heading_speed: &Path,
    recoil: &Path,
) {
    let csv = &swims.csv;
    let three: Vec<&str> = csv[..3].iter().map(String::as_str).collect();
    doc.figure(
        file_name(paths),
        format!(
            "No thesis counterpart (the thesis clamps the forebody): the path of joint 1 in the \
             plane, m, for the gait and for ±{BIAS_DEG}° tail bias."
        ),
        &three,
    );
    doc.figure(
        file_name(heading_speed),
        "No thesis counterpart: heading (°) and forward speed of joint 1 (m/s) against time, \
         for the same three runs; the speed starts at the gait's U and settles where the mean \
         thrust balances the drag.",
        &three,
    );
    doc.figure(
        file_name(recoil),
        "No thesis counterpart: the recoil of the free forebody along the gait, joint 1's sway \
         speed (m/s) and the yaw rate (°/s).",
        &[csv[0].as_str()],
    );
}

/// The heading-control subsection: the controller's gains, the step's rise time (s),
/// overshoot (%) and settling error (°), the peak tail bias (°), and the step's figure.
fn heading_control(doc: &mut Document, swims: &Swims, step: &Path) {
    let step_out = &swims.outcomes[3].summary;
    doc.heading(3, "Heading control (thesis §4.3, future work there)");
    let peak_bias = swims.outcomes[3]
        .trace
        .bias
        .iter()
        .fold(0.0_f64, |m, b| m.max(b.abs()))
        .to_degrees();
    match &step_out.heading {
        Some(h) => {
            doc.paragraph(format!(
                "The controller sets the tail bias b = −(K_p e + K_i ∫e), K_p = {}, K_i = {} /s, \
                 clamped to ±{}° (docs/model.md §11.5). After the {HEADING_STEP_DEG}° step the \
                 heading (averaged over one period) rises from 10 % to 90 % in {}, overshoots \
                 by {:.1} % and settles {:.2}° from the command over the last two periods; the \
                 bias peaks at {:.1}°. Joints whose peak torque exceeds the actuator limit in \
                 this run: {}.",
                freeswim::swimming::HEADING_KP,
                freeswim::swimming::HEADING_KI,
                freeswim::swimming::BIAS_LIMIT_DEG,
                h.rise
                    .map_or("— (90 % not reached)".to_owned(), |r| format!("{r:.2} s")),
                h.overshoot_pct,
                h.error.to_degrees(),
                peak_bias,
                over_limit(&swims.checks[3])
            ));
        }
        None => doc.paragraph("The heading step returned no step metrics."),
    }
    doc.figure(
        file_name(step),
        format!(
            "No thesis counterpart: the {HEADING_STEP_DEG}° heading step — heading and its \
             reference (dashed), °, and the tail bias the controller sets, °."
        ),
        &[swims.csv[3].as_str()],
    );
}

/// The clamped-forebody subsection: the gait's yaw (°) and sway (mm) recoil, the peak joint
/// torques (N·m and in·lbf) with the forebody clamped and free, the verdict on the thesis's
/// clamped forebody, and the section's finding.
fn clamped_forebody(ctx: &mut Context, doc: &mut Document, swims: &Swims) {
    let (base, gait) = (&swims.base, swims.gait());
    doc.heading(3, "The clamped forebody, checked (thesis §2.5)");
    doc.paragraph(format!(
        "The thesis neglects the forebody's yawing: it \"should be very small\", and initial \
         tests showed it \"extremely small at 1.0 Hz\" (§2.5). With the forebody free, the gait \
         at {} Hz gives a yaw recoil of {:.3}° peak-to-peak and a sway recoil of joint 1 of {:.1} \
         mm peak-to-peak. The joint torques the same joint motion needs with the forebody \
         clamped and towed straight at the run's mean speed (the thesis's model) are set beside \
         the free body's below, both the peaks over the steady window.",
        num(base.frequency),
        gait.yaw_recoil.to_degrees(),
        1000.0 * gait.sway_recoil
    ));
    let (Some(clamped), Some(change)) = (
        &gait.clamped_peak_torque,
        &swims.checks[0].change_clamped_to_free_pct,
    ) else {
        doc.paragraph("The gait run returned no clamped comparison.");
        return;
    };
    doc.table(clamped_torque_table(swims, clamped, change));
    let largest = change.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let text = format!(
        "freeing the forebody changes the peak joint torques by at most {largest:.1} % and \
         gives {:.3}° of yaw recoil at {} Hz",
        gait.yaw_recoil.to_degrees(),
        num(base.frequency)
    );
    doc.paragraph(format!(
        "So {text}: {}",
        if largest < 10.0 {
            "the thesis's clamped forebody is a fair model of the tail's loads (with \
             the estimated forebody of docs/model.md §11.2)."
        } else {
            "the clamped forebody misstates the tail's loads by more than 10 %. The \
             forebody's mass and yaw inertia are estimates (docs/model.md §11.2): a heavier \
             hull would recoil less."
        }
    ));
    let (plus, minus) = swims.biased();
    ctx.findings.push(format!(
        "Swimming free (beyond the thesis): {:.3} body lengths/s at {} Hz (Dewar and Graham \
         {DEWAR_GRAHAM_BL_S}); ±{BIAS_DEG}° tail bias turns at {:+.1}/{:+.1} °/s (VCUUV up \
         to {VCUUV_TURN_DEG_S}); a {HEADING_STEP_DEG}° heading step settles {}; {text}.",
        gait.speed_body_lengths,
        num(base.frequency),
        plus.turn_rate.to_degrees(),
        minus.turn_rate.to_degrees(),
        swims.outcomes[3]
            .summary
            .heading
            .as_ref()
            .map_or("—".to_owned(), |h| format!(
                "{:.2}° from the command",
                h.error.to_degrees()
            )),
    ));
}

/// Per joint, the gait's peak torque over the steady window with the forebody clamped
/// (`clamped`) and free, N·m (in·lbf), their change in % (`change`), and the actuator limit.
fn clamped_torque_table(swims: &Swims, clamped: &[f64], change: &[f64]) -> Table {
    let gait = swims.gait();
    let limits = &swims.checks[0].limits;
    let mut table = Table::new(
        "Peak joint torques over the steady window of the gait, clamped against free \
         forebody, N·m (in·lbf)",
        &[
            "joint",
            "clamped forebody",
            "free forebody",
            "free vs clamped",
            "actuator limit",
        ],
    );
    for (i, (c, ch)) in clamped.iter().zip(change).enumerate() {
        let f = gait.window_peak_torque[i];
        table.row(vec![
            format!("{}", i + 1),
            format!("{c:.1} ({:.0})", c / IN_LBF),
            format!("{f:.1} ({:.0})", f / IN_LBF),
            format!("{ch:+.1} %"),
            limits.as_ref().map_or("—".into(), |l| {
                format!("{:.1} ({:.0})", l[i], l[i] / IN_LBF)
            }),
        ]);
    }
    table
}

/// `ours / reference` in words: `0.76 times`.
fn relation(ours: f64, reference: f64) -> String {
    format!("{:.2} times", ours / reference)
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, number, table, vcuuv};
    use super::*;

    /// A run's CSV as (header, rows).
    fn read(path: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let header = lines
            .next()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
            .collect();
        (header, rows)
    }

    /// The steady-state cells recomputed from the traces the section writes: over the whole
    /// periods of each run's second half, the mean surge (m/s, and per body length) and the
    /// change of heading over the window's duration (°/s); a tail bias of ±10° turns the
    /// vehicle at mirror-image rates (the vehicle is symmetric, so only the gait's phase
    /// differs between the two).
    #[test]
    fn steady_state_cells_are_those_of_the_traces() {
        let (mut ctx, _dir) = vcuuv("free");
        let mut doc = Document::default();
        section(&mut ctx, &mut doc).unwrap();
        let t = table(&doc, "Steady state of each run");
        let period = 1.0 / ctx.vehicle.gait.frequency;
        let body = ctx.vehicle.gait.body_length;
        let mut rates = Vec::new();
        for (stem, label) in [
            ("free_gait", "gait, no bias".to_owned()),
            ("free_bias_plus10", format!("tail bias +{BIAS_DEG}°")),
            ("free_bias_minus10", format!("tail bias −{BIAS_DEG}°")),
        ] {
            let (header, rows) = read(&ctx.dir.join(format!("{stem}.csv")));
            let col = |n: &str| header.iter().position(|h| h == n).unwrap();
            let (time, surge, heading) = (col("t_s"), col("surge_m_s"), col("heading_deg"));
            let end = rows.last().unwrap()[time];
            let periods = ((end - 0.5 * end) / period).floor().max(1.0);
            let start = end - periods * period;
            let window: Vec<&Vec<f64>> = rows.iter().filter(|r| r[time] >= start - 1e-9).collect();
            let speed = window.iter().map(|r| r[surge]).sum::<f64>() / window.len() as f64;
            let first = window[0];
            let last = window[window.len() - 1];
            let rate = (last[heading] - first[heading]) / (last[time] - first[time]);
            let got = number(cell(t, &label, "speed (m/s)"));
            assert!(
                (got - speed).abs() <= 5e-4 + 1e-3 * speed,
                "{label}: {got} vs {speed}"
            );
            let got = number(cell(t, &label, "speed (body lengths/s)"));
            assert!((got - speed / body).abs() <= 5e-4 + 1e-3 * speed / body);
            let got = number(cell(t, &label, "turn rate (°/s)"));
            assert!(
                (got - rate).abs() <= 5e-3 + 1e-3 * rate.abs(),
                "{label}: {got} vs {rate}"
            );
            rates.push(got);
        }
        assert!(rates[1].abs() > 1.0, "{rates:?}");
        assert!(
            (rates[1] + rates[2]).abs() <= 0.05 * rates[1].abs(),
            "±10° bias should turn at mirror-image rates: {rates:?}"
        );
    }
}
