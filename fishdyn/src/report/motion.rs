//! The swimming motion and the torques it needs: thesis §2.2–2.3, Table 2.1, Figs. 2-2 and
//! 2-14 to 2-18 (docs/model.md §3–§6).

use super::document::{Document, Table};
use super::{Context, file_name, num};
use crate::error::CliError;
use crate::files::kinematics;
use geometry::units::{DEGREE, IN_LBF};
use study::kinematics::{TABLE_2_1_ALPHA_DEG, TABLE_2_1_TIP, THESIS_STATED_DEG};
use study::torques;
use swim::lighthill::{ContinuousEbt, Quadrature};

/// Samples per second of the kinematics and torque histories.
const RATE: f64 = 200.0;
/// Gait periods of the torque comparison (the thesis's Figs. 2-15 to 2-18 show two).
const TORQUE_CYCLES: f64 = 2.0;
/// Fig. 2-17's torque scale, in·lbf (the plotted range of the hydrodynamic torques).
const FIG_2_17_SCALE_IN_LBF: f64 = 400.0;

/// Writes the kinematics section: Figs. 2-2 and 2-14, amplitudes, tip excursion.
pub fn kinematics(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let tr = &ctx.trajectory;
    let n = tr.joints();
    let times = kinematics::sample_times(tr.period(), 1.0, RATE)?;
    let files = kinematics::write_outputs(&ctx.dir, tr, &ctx.vehicle.name, &times)?;
    ctx.files.extend_from_slice(&files);
    doc.heading(2, "2. Swimming kinematics (thesis §2.2, Table 2.1)");
    doc.paragraph(format!(
        "Barrett's travelling wave y(x, t) = (c1 x + c2 x²) sin(kx − ωt) at {} Hz. Links 1–{} \
         are chord-fitted to the wave and link {n}, the caudal fin, pitches about joint {n}; the \
         result is an exact periodic series ({} odd harmonics, truncation ≤ {:.1e} rad).",
        num(tr.spine().frequency()),
        n.saturating_sub(1).max(1),
        tr.harmonics(),
        tr.truncation_error_bound().position
    ));
    doc.figure(
        file_name(&files[1]),
        format!(
            "Fig. 2-2 (thesis: motion of tail over one period): the {} linkage at ten instants \
             of one period, metres.",
            ctx.vehicle.name
        ),
        &["tail_shape.csv"],
    );
    doc.figure(
        file_name(&files[2]),
        "Fig. 2-14 (thesis: relative joint angles during swimming cycle): desired relative joint \
         angles over one period, rad.",
        &["kinematics.csv"],
    );
    let thesis = n == THESIS_STATED_DEG.len();
    let mut header = vec!["joint", "amplitude (rad)", "amplitude (deg)"];
    if thesis {
        header.push("thesis text (deg)");
    }
    let mut table = Table::new("Peak relative joint angle |q_i| over a period", &header);
    for (j, a) in tr.amplitudes().iter().enumerate() {
        let mut row = vec![format!("{}", j + 1), num(*a), num(a / DEGREE)];
        if thesis {
            row.push(THESIS_STATED_DEG[j].to_owned());
        }
        table.row(row);
    }
    doc.table(table);
    let tip = tr.tip_excursion();
    let alpha = tr.max_angle_of_attack();
    let mut table = Table::new(
        "Caudal fin, against Table 2.1",
        &["quantity", "this model", "Table 2.1", "difference"],
    );
    table.row(vec![
        "tip excursion, peak-to-peak (body lengths)".into(),
        format!("{tip:.4}"),
        num(TABLE_2_1_TIP),
        super::percent(tip, TABLE_2_1_TIP),
    ]);
    table.row(vec![
        "max angle of attack (deg; a diagnostic, θ0 is the input)".into(),
        format!("{:.2}", alpha / DEGREE),
        num(TABLE_2_1_ALPHA_DEG),
        "not comparable: the reference of α differs (§8, caudal fin motion)".into(),
    ]);
    doc.table(table);
    ctx.findings.push(format!(
        "Gait: tip excursion {tip:.4} body lengths (Table 2.1: {TABLE_2_1_TIP}); joint \
         amplitudes {} deg.",
        tr.amplitudes()
            .iter()
            .map(|a| format!("{:.2}", a / DEGREE))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    Ok(())
}

/// Writes the torque-model section: models A–F, Figs. 2-15 to 2-18.
pub fn torques(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let tr = &ctx.trajectory;
    let n = tr.joints();
    let ebt = ContinuousEbt::from_vehicle(&ctx.vehicle, Quadrature::default())?;
    let times = kinematics::sample_times(tr.period(), TORQUE_CYCLES, RATE)?;
    let histories = torques::evaluate(&ctx.model, tr, &ebt, &times)?;
    let span = format!(
        "{TORQUE_CYCLES} cycles at {} Hz",
        num(tr.spine().frequency())
    );
    let files =
        crate::files::torques::write_outputs(&ctx.dir, &histories, &ctx.vehicle.name, &span)?;
    ctx.files.extend_from_slice(&files);
    doc.heading(
        2,
        "3. Joint torques of the models A–F (thesis §2.3, Figs. 2-15 to 2-18)",
    );
    doc.paragraph(
        "The torques the actuators must supply along the desired motion, from six models: A the \
         full rigid chain H(q)q̈ + c(q, q̇), B its linearization H(0)q̈, C Lighthill's continuous \
         elongated-body theory along the prescribed spine, D the discrete EBT Λq̈ + Ωq̇ + Eq, \
         E = A + C and F = (Λ + H(0))q̈ + Ωq̇ + Eq, the linear design model.",
    );
    for (file, caption) in [
        (
            &files[1],
            "Fig. 2-15 (thesis: torque outputs from the Lagrange nonlinear model A, top, and the \
             linearized model B, bottom), N·m.",
        ),
        (
            &files[2],
            "Fig. 2-16 (thesis: torque outputs due to nonlinear Coriolis and centrifugal forces), \
             N·m.",
        ),
        (
            &files[3],
            "Fig. 2-17 (thesis: Lighthill continuous EBT model C, top, and discrete EBT model D, \
             bottom), N·m.",
        ),
        (
            &files[4],
            "Fig. 2-18 (thesis: full nonlinear model E, top, and linearized model F, bottom), N·m.",
        ),
    ] {
        doc.figure(file_name(file), caption, &["compare.csv"]);
    }
    let mut header = vec!["model".to_owned()];
    for j in 1..=n {
        header.push(format!("joint {j} (N·m)"));
        header.push(format!("joint {j} (in·lbf)"));
    }
    let mut peaks = Table::with_header("Peak |τ_j| over the run", header.clone());
    for (m, (key, formula, _)) in torques::MODELS.iter().enumerate() {
        let mut row = vec![format!("{key}: {formula}")];
        for p in histories.peak(m) {
            row.push(num(p));
            row.push(num(p / IN_LBF));
        }
        peaks.row(row);
    }
    doc.table(peaks);
    let mut rms = Table::with_header(
        "RMS difference between the paired models over the run",
        header,
    );
    for &(a, b) in &torques::PAIRS {
        let mut row = vec![format!(
            "{} − {}",
            torques::MODELS[a].0,
            torques::MODELS[b].0
        )];
        for p in histories.rms_difference(a, b) {
            row.push(num(p));
            row.push(num(p / IN_LBF));
        }
        rms.row(row);
    }
    doc.table(rms);

    // "Indistinguishable" on the thesis's plots: each panel draws every joint on one scale,
    // so compare the largest RMS difference with the panel's largest peak. Below 1 % of the
    // axis range the two curves lie within a line width of each other on a 350 px panel.
    let panel_scale = histories
        .peak(torques::A)
        .iter()
        .fold(0.0, |m: f64, v| m.max(*v));
    let ab_relative = histories
        .rms_difference(torques::A, torques::B)
        .iter()
        .fold(0.0, |m: f64, v| m.max(*v))
        / panel_scale.max(f64::MIN_POSITIVE);
    let cd = histories.rms_difference(torques::C, torques::D);
    let cd_largest = cd
        .iter()
        .enumerate()
        .max_by(|x, y| x.1.total_cmp(y.1))
        .map_or(1, |(j, _)| j + 1);
    let peak_c = histories.peak(torques::C);
    let c_max = peak_c.iter().fold(0.0, |m: f64, v| m.max(*v));
    let mut claims = Table::new(
        "The thesis's findings about the models, checked",
        &["thesis (§2.3)", "this model", "holds"],
    );
    claims.row(vec![
        "A and B are indistinguishable (Fig. 2-15)".into(),
        format!(
            "largest RMS(A − B) is {:.2} % of the largest peak |τ_A|",
            100.0 * ab_relative
        ),
        yes_no(ab_relative < 0.01),
    ]);
    claims.row(vec![
        "the C/D difference shows at joint 1 (Fig. 2-17)".into(),
        format!("largest RMS(C − D) at joint {cd_largest}"),
        yes_no(cd_largest == 1),
    ]);
    claims.row(vec![
        format!(
            "hydrodynamic torques within about ±{FIG_2_17_SCALE_IN_LBF} in·lbf (Fig. 2-17 scale)"
        ),
        format!("peak |τ_C| = {:.0} in·lbf", c_max / IN_LBF),
        yes_no(c_max / IN_LBF <= 1.1 * FIG_2_17_SCALE_IN_LBF),
    ]);
    doc.table(claims);
    if c_max / IN_LBF > 1.1 * FIG_2_17_SCALE_IN_LBF {
        doc.paragraph(
            "The hydrodynamic scale is not the thesis's because the depth profile is an estimate \
             (docs/model.md §2): the lunate fin's span dominates the added mass, and thrust scales \
             with the trailing-edge span squared. See `docs/compare.md`.",
        );
    }
    ctx.findings.push(format!(
        "Torques: RMS(A − B) ≤ {:.2} % of peak (thesis: indistinguishable); C − D largest at \
         joint {cd_largest} (thesis: joint 1); peak hydrodynamic torque {:.0} in·lbf (Fig. 2-17: \
         ±{FIG_2_17_SCALE_IN_LBF}).",
        100.0 * ab_relative,
        c_max / IN_LBF
    ));
    Ok(())
}

/// "yes" or "**no**".
pub fn yes_no(holds: bool) -> String {
    if holds { "yes".into() } else { "**no**".into() }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, context_of, number, printed, table, vcuuv};
    use super::*;
    use geometry::Vehicle;

    /// max_t |q_i(t)| of the exact chord fit (not the series the section reads), on 4000
    /// instants of a period: a sampled peak errs by at most (π/4000)²/2 ≈ 3e-7 of it.
    fn chord_amplitudes(ctx: &Context) -> Vec<f64> {
        let tr = &ctx.trajectory;
        let fit = tr.chord_fit();
        let samples = 4000;
        let mut peak = vec![0.0_f64; tr.joints()];
        for k in 0..samples {
            let q = fit
                .shape(k as f64 / samples as f64 * tr.period())
                .unwrap()
                .relative_angles();
            for (p, q) in peak.iter_mut().zip(q) {
                *p = p.max(q.abs());
            }
        }
        peak
    }

    #[test]
    fn joint_amplitudes_are_the_chord_fit_peaks() {
        let (mut ctx, _dir) = vcuuv("motion-kinematics");
        let mut doc = Document::default();
        kinematics(&mut ctx, &mut doc).unwrap();
        let t = table(&doc, "Peak relative joint angle");
        let peaks = chord_amplitudes(&ctx);
        for (j, p) in peaks.iter().enumerate() {
            let row = format!("{}", j + 1);
            printed(cell(t, &row, "amplitude (rad)"), *p, 4);
            printed(cell(t, &row, "amplitude (deg)"), p.to_degrees(), 4);
            assert_eq!(cell(t, &row, "thesis text (deg)"), THESIS_STATED_DEG[j]);
        }
        // The tip's peak-to-peak excursion from the chain's shape (its last point) over a
        // period, in body lengths. θ0 was chosen to give Table 2.1's 0.115, so this checks the
        // table's arithmetic, not the gait.
        let fit = ctx.trajectory.chord_fit();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..4000 {
            let shape = fit
                .shape(k as f64 / 4000.0 * ctx.trajectory.period())
                .unwrap();
            let y = shape.points.last().unwrap()[1];
            lo = lo.min(y);
            hi = hi.max(y);
        }
        let tip = (hi - lo) / ctx.vehicle.gait.body_length;
        let fin = table(&doc, "Caudal fin");
        let got = number(cell(
            fin,
            "tip excursion, peak-to-peak (body lengths)",
            "this model",
        ));
        assert!((got - tip).abs() <= 5e-5 + 1e-6, "{got} vs {tip}");
    }

    /// Peaks of |τ| over the section's instants (two periods at 200 samples/s), recomputed:
    /// model A from the rigid chain's inverse dynamics, B from H(0) computed by hand for the
    /// straight chain, D from Λ, Ω, E.
    #[test]
    fn torque_peaks_are_recomputed() {
        let (mut ctx, _dir) = vcuuv("motion-torques");
        let mut doc = Document::default();
        torques(&mut ctx, &mut doc).unwrap();
        let v = &ctx.vehicle;
        let n = v.links.len();
        // H(0) of the straight chain: Σ_{k ≥ max(i,j)} I_k + m_k (x_k − X_i)(x_k − X_j).
        let mut joint = vec![0.0; n];
        for k in 1..n {
            joint[k] = joint[k - 1] + v.links[k - 1].length;
        }
        let h0 = |i: usize, j: usize| -> f64 {
            (i.max(j)..n)
                .map(|k| {
                    let l = &v.links[k];
                    let x = joint[k] + l.centroid;
                    l.inertia + l.mass * (x - joint[i]) * (x - joint[j])
                })
                .sum()
        };
        let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        ctx.model.hydro(&mut l, &mut o, &mut e);
        let (mut pa, mut pb, mut pd) = (vec![0.0_f64; n], vec![0.0_f64; n], vec![0.0_f64; n]);
        let mut tau = vec![0.0; n];
        let samples = (TORQUE_CYCLES * ctx.trajectory.period() * RATE).round() as usize;
        for k in 0..=samples {
            let s = ctx.trajectory.eval(k as f64 / RATE).unwrap();
            ctx.model.inverse_dynamics(&s.q, &s.qd, &s.qdd, &mut tau);
            for i in 0..n {
                let b: f64 = (0..n).map(|j| h0(i, j) * s.qdd[j]).sum();
                let d: f64 = (0..n)
                    .map(|j| {
                        l[i * n + j] * s.qdd[j] + o[i * n + j] * s.qd[j] + e[i * n + j] * s.q[j]
                    })
                    .sum();
                pa[i] = pa[i].max(tau[i].abs());
                pb[i] = pb[i].max(b.abs());
                pd[i] = pd[i].max(d.abs());
            }
        }
        let peaks = table(&doc, "Peak |τ_j|");
        for j in 0..n {
            let column = format!("joint {} (N·m)", j + 1);
            printed(cell(peaks, "A: H(q)q̈ + c(q,q̇)", &column), pa[j], 4);
            printed(cell(peaks, "B: H(0)q̈", &column), pb[j], 4);
            printed(cell(peaks, "D: Λq̈ + Ωq̇ + Eq", &column), pd[j], 4);
            printed(
                cell(
                    peaks,
                    "D: Λq̈ + Ωq̇ + Eq",
                    &format!("joint {} (in·lbf)", j + 1),
                ),
                pd[j] / IN_LBF,
                4,
            );
        }
    }

    /// A slower gait changes the amplitude cells (the chord fit is of a different wave) and
    /// they follow the chord fit of that gait.
    #[test]
    fn another_gait_changes_the_amplitudes() {
        let mut v = Vehicle::vcuuv();
        v.gait.c2 *= 0.5;
        let (mut ctx, _dir) = context_of(v, false, "motion-other-gait");
        let mut doc = Document::default();
        kinematics(&mut ctx, &mut doc).unwrap();
        let t = table(&doc, "Peak relative joint angle");
        let peaks = chord_amplitudes(&ctx);
        printed(cell(t, "1", "amplitude (deg)"), peaks[0].to_degrees(), 4);
        assert!(
            (number(cell(t, "1", "amplitude (deg)")) - 1.524).abs() > 0.05,
            "the amplitude did not change"
        );
    }
}
