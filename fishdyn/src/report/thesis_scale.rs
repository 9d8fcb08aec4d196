//! The thesis's claims at its own load scale (docs/model.md §12.10): the
//! hydrodynamic scale fitted to the thesis's only torque data, Table C.2 and Fig. 2-17, and
//! the robustness scenarios of section 5 run on the estimated vehicle and on the vehicle at
//! each of those scales, side by side.

use super::document::{Document, Table};
use super::{Context, num};
use crate::design;
use crate::error::CliError;
use crate::thesis_scale::{self, FIG_2_17_SCALE_IN_LBF};
use crate::tracking::{SPEC_POSITION, SPEC_VELOCITY, scenario_config, thesis_claim};
use control::actuator::ActuatorLimits;
use control::plant::PlantKind;
use control::simulation::{self, DEFAULT_DURATION, DEFAULT_SEED, Scenario, SimulationError};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use swim::gait::JointTrajectory;

/// The scenarios compared, with the thesis's claim each is held to.
const SCENARIOS: [(Scenario, &str); 6] = [
    (Scenario::Nominal, "nominal"),
    (Scenario::NoiseDisturbance, "noise + fin disturbance"),
    (Scenario::ModelOver, "model +25 %"),
    (Scenario::ModelUnder, "model −25 %"),
    (Scenario::Saturation, "saturation at u_max"),
    (Scenario::Digital, "100 Hz digital controller"),
];

/// One scenario's outcome on one vehicle.
enum Outcome {
    /// The worst joint's mean |e_q| (rad) and mean |e_v| (rad/s), the largest peak |u| / u_max.
    Completed {
        position: f64,
        velocity: f64,
        usage: f64,
    },
    /// The run diverged at this time, s.
    Diverged(f64),
}

impl Outcome {
    fn meets_spec(&self) -> bool {
        match self {
            Outcome::Completed {
                position, velocity, ..
            } => *position <= SPEC_POSITION && *velocity <= SPEC_VELOCITY,
            Outcome::Diverged(_) => false,
        }
    }

    /// Whether the thesis's claim for `scenario` holds: the 1 % specification, and for the
    /// nominal run also efforts within u_max (Fig. 3-11: they "fall easily within"). `None`
    /// for the digital controller, which the thesis did not simulate and claimed nothing of.
    fn claim_holds(&self, scenario: Scenario) -> Option<bool> {
        match (scenario, self) {
            (Scenario::Digital, _) => None,
            (Scenario::Nominal, Outcome::Completed { usage, .. }) => {
                Some(self.meets_spec() && *usage <= 1.0)
            }
            _ => Some(self.meets_spec()),
        }
    }

    fn cell(&self, scenario: Scenario) -> String {
        let verdict = match self.claim_holds(scenario) {
            Some(true) => "holds",
            Some(false) => "**does not hold**",
            None if self.meets_spec() => "1 % spec met",
            None => "1 % spec **not met**",
        };
        match self {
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
}

/// Runs every scenario of [`SCENARIOS`] on `vehicle` (its gains designed on its own model).
fn scenarios(vehicle: &Vehicle) -> Result<Vec<Outcome>, CliError> {
    let limits: ActuatorLimits = design::limits(vehicle)?;
    let (model, _) = design::linear_model(vehicle)?;
    let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    SCENARIOS
        .iter()
        .map(|(scenario, _)| {
            let config = scenario_config(
                &trajectory,
                &limits,
                *scenario,
                PlantKind::Linear,
                DEFAULT_DURATION,
                DEFAULT_SEED,
                false,
                None,
            );
            match simulation::simulate(&model, &trajectory, &limits, &config) {
                Ok(sim) => {
                    let m = &sim.metrics;
                    let worst = |v: &[f64]| v.iter().fold(0.0_f64, |a, &b| a.max(b));
                    let usage = m
                        .peak_effort
                        .iter()
                        .zip(limits.u_max())
                        .map(|(p, u)| p / u)
                        .fold(0.0, f64::max);
                    Ok(Outcome::Completed {
                        position: worst(&m.mean_pos_err),
                        velocity: worst(&m.mean_vel_err),
                        usage,
                    })
                }
                Err(SimulationError::Diverged { time, .. }) => Ok(Outcome::Diverged(time)),
                Err(e) => Err(CliError::Numeric(e.to_string())),
            }
        })
        .collect()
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
    let fit = thesis_scale::fit(&v)?;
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

    let vehicles = [
        v.clone(),
        thesis_scale::scaled(
            &v,
            fit.table_c2.scale,
            &format!("{} (Table C.2 scale)", v.name),
        ),
        thesis_scale::scaled(
            &v,
            fit.figure_2_17,
            &format!("{} (Fig. 2-17 scale)", v.name),
        ),
    ];
    let outcomes: Vec<Vec<Outcome>> = std::thread::scope(|scope| {
        let handles: Vec<_> = vehicles
            .iter()
            .map(|v| scope.spawn(move || scenarios(v)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join().unwrap_or_else(|_| {
                    Err(CliError::Numeric(
                        "a scenario run stopped unexpectedly".into(),
                    ))
                })
            })
            .collect::<Result<Vec<_>, _>>()
    })?;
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
        row.extend(outcomes.iter().map(|o| o[k].cell(*scenario)));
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
