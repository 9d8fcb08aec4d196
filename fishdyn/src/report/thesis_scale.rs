//! The thesis's claims at its own load scale (docs/model.md §12.10): the
//! hydrodynamic scale fitted to the thesis's only torque data, Table C.2 and Fig. 2-17, and
//! the robustness scenarios of section 5 run on the estimated vehicle and on the vehicle at
//! each of those scales, side by side.

use super::document::{Document, Table};
use super::{Context, num};
use crate::error::CliError;
use control::simulation::{DEFAULT_DURATION, Scenario};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use study::thesis_scale::{self, FIG_2_17_SCALE_IN_LBF, Outcome, SCENARIOS};
use study::tracking::thesis_claim;
#[cfg(test)]
use swim::gait::JointTrajectory;

/// One table cell: the outcome's errors and usage and whether the claim holds.
fn cell(outcome: &Outcome, scenario: Scenario) -> String {
    let verdict = match outcome.claim_holds(scenario) {
        Some(true) => "holds",
        Some(false) => "**does not hold**",
        None if outcome.meets_spec() => "1 % spec met",
        None => "1 % spec **not met**",
    };
    match outcome {
        Outcome::Completed {
            position,
            velocity,
            usage,
        } => format!(
            "{position:.2e} rad, {velocity:.2e} rad/s, peak |u|/u_max {usage:.2}: {verdict}"
        ),
        Outcome::Diverged(t) => format!("diverged at {t:.2} s: {verdict}"),
    }
}

/// Writes the section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    doc.heading(
        2,
        "9. The thesis's claims at its own load scale (docs/model.md §12.10)",
    );
    if !ctx.embedded {
        doc.paragraph(
            "The thesis's torque data (Table C.2, Fig. 2-17) describe the VCUUV; this section \
             is written for the embedded VCUUV only.",
        );
        return Ok(());
    }
    let v = ctx.vehicle.clone();
    let fit = fit_tables(&v, doc)?;
    scenario_table(ctx, doc, &v, &fit)
}

/// Writes the two fits of the load scale: the paragraph, the table of peak torques against
/// Table C.2 and the comparison with Fig. 2-17's reading.
fn fit_tables(v: &Vehicle, doc: &mut Document) -> Result<thesis_scale::ThesisScale, CliError> {
    let fit = thesis_scale::fit(v).map_err(|e| match e {
        e @ study::StudyError::TableC2 { .. } => CliError::Argument {
            flag: "--geometry",
            problem: e.to_string(),
        },
        other => other.into(),
    })?;
    let n = v.links.len();
    doc.paragraph(format!(
        "The hydrodynamic loads of this report come from an estimated depth profile (docs/model.md \
         §2.4). The thesis gives only two pieces of torque data: Table C.2's maximum torques at \
         {} Hz, the inputs of its Appendix C study, and the ±{} in·lbf scale of Fig. 2-17 \
         (models C and D along the 1.0 Hz gait). Multiplying every added-mass moment by k (the \
         depth profile by √k) multiplies the load Λ q̈ + Ω q̇ + E q by k exactly. k is fitted to \
         Table C.2 by least squares of the relative errors of the four peaks of model D's total \
         torque (rigid chain plus load) along the gait at {} Hz, the speed scaled with the \
         frequency ({} m/s: the gait's shape kept, so every torque scales as f²), and to Fig. \
         2-17 by bringing the largest load along the {} Hz gait to {} in·lbf (docs/model.md \
         §12.10, `ident::load_scale`).",
        num(fit.table_c2_frequency),
        num(FIG_2_17_SCALE_IN_LBF),
        num(fit.table_c2_frequency),
        num(v.gait.speed * fit.table_c2_frequency / v.gait.frequency),
        num(v.gait.frequency),
        num(FIG_2_17_SCALE_IN_LBF),
    ));
    let mut table = Table::new(
        format!(
            "Peak joint torque at {} Hz, in·lbf: Table C.2, the estimated vehicle (k = 1) and the \
             fitted scale (k = {})",
            num(fit.table_c2_frequency),
            num(fit.table_c2.scale)
        ),
        &[
            "joint",
            "Table C.2",
            "estimated",
            "fitted to Table C.2",
            "fitted vs Table C.2",
        ],
    );
    for j in 0..n {
        table.row(vec![
            format!("{}", j + 1),
            format!("{:.0}", fit.table_c2_targets[j] / IN_LBF),
            format!("{:.0}", fit.table_c2_estimated[j] / IN_LBF),
            format!("{:.0}", fit.table_c2.peaks[j] / IN_LBF),
            format!("{:+.1} %", 100.0 * fit.table_c2.relative_errors[j]),
        ]);
    }
    doc.table(table);
    let ratio = fit.table_c2.scale / fit.figure_2_17;
    doc.paragraph(format!(
        "Table C.2 supports k = {} (a depth scale of {}; RMS relative error of the four peaks \
         {:.0} %); Fig. 2-17 supports k = {} (the estimated vehicle's largest load, {:.0} in·lbf, \
         brought to {}). The two readings differ by a factor of {:.1}. Fig. 2-15's rigid-body \
         scale (±150–200 in·lbf, against this model's in section 3) is not fitted: the link \
         masses and inertias are the thesis's own Table 2.2.",
        num(fit.table_c2.scale),
        num(fit.table_c2.scale.sqrt()),
        100.0 * fit.table_c2.rms_relative,
        num(fit.figure_2_17),
        fit.figure_2_17_estimated / IN_LBF,
        num(FIG_2_17_SCALE_IN_LBF),
        ratio.max(1.0 / ratio),
    ));

    Ok(fit)
}

/// Runs the robustness scenarios on the estimated vehicle and at both fitted scales and writes
/// their table and the finding.
fn scenario_table(
    ctx: &mut Context,
    doc: &mut Document,
    v: &Vehicle,
    fit: &thesis_scale::ThesisScale,
) -> Result<(), CliError> {
    let outcomes = thesis_scale::scenarios_at_scales(v, fit)?;
    let mut table = Table::new(
        format!(
            "The robustness scenarios of section 5 (linear plant, {} s, gains designed on each \
             vehicle's own model with the same actuator limits) at the three load scales: the \
             worst joint's mean |e_q| and mean |e_v|, the largest peak |u| / u_max, and whether \
             the thesis's claim holds (the 1 % specification; nominal also efforts within u_max)",
            num(DEFAULT_DURATION)
        ),
        &[
            "scenario",
            "thesis's claim",
            "estimated (k = 1)",
            "Table C.2 scale",
            "Fig. 2-17 scale",
        ],
    );
    for (k, (scenario, label)) in SCENARIOS.iter().enumerate() {
        let mut row = vec![(*label).to_owned(), thesis_claim(*scenario).to_owned()];
        row.extend(outcomes.iter().map(|o| cell(&o[k], *scenario)));
        table.row(row);
    }
    doc.table(table);
    let holding = |col: usize| -> Vec<&str> {
        SCENARIOS
            .iter()
            .enumerate()
            .filter(|(k, (s, _))| outcomes[col][*k].claim_holds(*s) == Some(true))
            .map(|(_, (_, l))| *l)
            .collect()
    };
    let list = |v: Vec<&str>| {
        if v.is_empty() {
            "none".to_owned()
        } else {
            v.join(", ")
        }
    };
    let (est, c2, fig) = (holding(0), holding(1), holding(2));
    let claims = SCENARIOS
        .iter()
        .filter(|(s, _)| !matches!(s, Scenario::Digital))
        .count();
    let text = format!(
        "the thesis's claims hold in {} of {} scenarios at the estimated scale ({}), {} at Table \
         C.2's ({}) and {} at Fig. 2-17's ({})",
        est.len(),
        claims,
        list(est.clone()),
        c2.len(),
        list(c2.clone()),
        fig.len(),
        list(fig.clone())
    );
    doc.paragraph(format!(
        "So {text}. A claim that holds at Fig. 2-17's scale but not at the estimated one fails \
         in this report because of the load scale, not because of the controller."
    ));
    ctx.findings.push(format!(
        "The thesis's load scale: Table C.2 supports k = {}, Fig. 2-17 k = {} on the added mass; \
         {text}.",
        num(fit.table_c2.scale),
        num(fit.figure_2_17)
    ));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, number, table, text};
    use super::*;
    use dynamics::Dynamics as _;

    /// Per joint, the peaks over one period (400 instants) of τ_R + k τ_H, model D's rigid
    /// chain plus k × its load, along `vehicle`'s gait run at `frequency` with the speed scaled
    /// with it (docs/model.md §12.10), N·m; computed here from the model's inverse dynamics.
    fn peaks(vehicle: &Vehicle, frequency: f64, k: f64) -> Vec<f64> {
        let mut v = vehicle.clone();
        v.gait.speed *= frequency / v.gait.frequency;
        v.gait.frequency = frequency;
        let model = crate::vehicle::model(&v).unwrap();
        let tr = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let n = v.links.len();
        let (mut rigid, mut total) = (vec![0.0; n], vec![0.0; n]);
        let mut peak = vec![0.0_f64; n];
        for s in 0..400 {
            let st = tr.eval(tr.period() * s as f64 / 400.0).unwrap();
            model.inverse_dynamics(&st.q, &st.qd, &st.qdd, &mut rigid);
            model.inverse_dynamics_hydro(&st.q, &st.qd, &st.qdd, &mut total);
            for i in 0..n {
                peak[i] = peak[i].max((rigid[i] + k * (total[i] - rigid[i])).abs());
            }
        }
        peak
    }

    /// J(k) = Σ (P_i(k)/T_i − 1)² against Table C.2's 950, 500, 200, 150 in·lbf.
    fn misfit(v: &Vehicle, k: f64) -> f64 {
        peaks(v, 0.5, k)
            .iter()
            .zip([950.0, 500.0, 200.0, 150.0])
            .map(|(p, t)| (p / IN_LBF / t - 1.0).powi(2))
            .sum()
    }

    #[test]
    fn the_fitted_scales_are_recomputed() {
        let v = Vehicle::vcuuv();
        let mut doc = Document::default();
        fit_tables(&v, &mut doc).unwrap();
        let t = table(&doc, "Peak joint torque at 0.5 Hz");
        // The scale k as the caption prints it (four digits).
        let k = number(t.caption.split("k = ").nth(2).unwrap());
        let estimated = peaks(&v, 0.5, 1.0);
        let fitted = peaks(&v, 0.5, k);
        for (j, target) in [950.0, 500.0, 200.0, 150.0].iter().enumerate() {
            let row = format!("{}", j + 1);
            // Trapp 1998, Table C.2's maximum torques.
            assert_eq!(number(cell(t, &row, "Table C.2")), *target);
            // Printed as whole in·lbf.
            let got = number(cell(t, &row, "estimated"));
            assert!(
                (got - estimated[j] / IN_LBF).abs() <= 0.5 + 1e-9,
                "joint {row}: {got}"
            );
            // k printed to four digits moves a peak by at most 5e-4 of its load part.
            let got = number(cell(t, &row, "fitted to Table C.2"));
            assert!(
                (got - fitted[j] / IN_LBF).abs() <= 0.5 + 5e-4 * fitted[j] / IN_LBF,
                "joint {row}: {got} vs {}",
                fitted[j] / IN_LBF
            );
        }
        // k minimizes the relative misfit: 2 % either side is worse.
        let j = misfit(&v, k);
        assert!(
            j < misfit(&v, 1.02 * k) && j < misfit(&v, 0.98 * k),
            "k = {k}"
        );
        // Fig. 2-17's reading: 400 in·lbf over the largest load |τ_H| along the 1 Hz gait.
        let model = crate::vehicle::model(&v).unwrap();
        let tr = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let (mut rigid, mut total) = (vec![0.0; 4], vec![0.0; 4]);
        let mut largest = 0.0_f64;
        for s in 0..400 {
            let st = tr.eval(tr.period() * s as f64 / 400.0).unwrap();
            model.inverse_dynamics(&st.q, &st.qd, &st.qdd, &mut rigid);
            model.inverse_dynamics_hydro(&st.q, &st.qd, &st.qdd, &mut total);
            for i in 0..4 {
                largest = largest.max((total[i] - rigid[i]).abs());
            }
        }
        let words = text(&doc);
        let k_fig = FIG_2_17_SCALE_IN_LBF * IN_LBF / largest;
        assert!(
            words.contains(&format!("Fig. 2-17 supports k = {}", num(k_fig))),
            "k = {k_fig} not in: {words}"
        );
    }

    /// A deeper hull (depths × 1.2, loads × 1.44) changes the estimated peaks, and the cells
    /// follow.
    #[test]
    fn a_deeper_hull_changes_the_estimated_peaks() {
        let v = thesis_scale::scaled(&Vehicle::vcuuv(), 1.44, "deeper");
        let mut doc = Document::default();
        fit_tables(&v, &mut doc).unwrap();
        let t = table(&doc, "Peak joint torque at 0.5 Hz");
        let estimated = peaks(&v, 0.5, 1.0);
        let original = peaks(&Vehicle::vcuuv(), 0.5, 1.0);
        assert!(estimated[0] > 1.2 * original[0]);
        assert!((number(cell(t, "1", "estimated")) - estimated[0] / IN_LBF).abs() <= 0.5 + 1e-9);
    }
}
