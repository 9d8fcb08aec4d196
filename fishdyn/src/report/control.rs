//! Controllers: the LQR gains (thesis §3.5, docs/model.md §7), the rejected integrator LQR
//! (Figs. 3-2 to 3-6) and computed-torque tracking in every robustness scenario (§3.6,
//! Figs. 3-8 to 3-27, docs/model.md §8).

use super::document::{Document, Table};
use super::{Context, file_name, num};
use crate::error::CliError;
use control::computed_torque::{ComputedTorque, THESIS_K_DERIV_IN_LBF, THESIS_K_PROP_IN_LBF};
use control::plant::PlantKind;
use control::response::StepMetrics;
use control::simulation::{
    self as simulation, DEFAULT_DURATION, DEFAULT_SEED, DIGITAL_RATE, Quantizer, Scenario,
    Simulation, SimulationConfig, SimulationError,
};
use control::stability::{self, Divergence};
use geometry::units::IN_LBF;
use nalgebra::DMatrix;
use std::path::PathBuf;
use study::design::{
    self, IntegratorStudy, STEP_AMPLITUDE, THESIS_DAMPING, THESIS_NATURAL_FREQUENCY,
    THESIS_OVERSHOOT, THESIS_RISE_TIME,
};
use study::sample_rate::{self, DIGITAL_RATES, RateOutcome};
use study::tracking::{SPEC_POSITION, SPEC_VELOCITY};

/// One closed-loop run of the report.
pub struct Run {
    /// The scenario.
    pub scenario: Scenario,
    /// The plant integrated.
    pub plant: PlantKind,
    /// File stem of its CSV and figures.
    pub stem: &'static str,
    /// Short description.
    pub label: &'static str,
}

/// The computed-torque runs, in docs/model.md §8 order, plus the nonlinear plant.
pub const RUNS: [Run; 8] = [
    Run {
        scenario: Scenario::Nominal,
        plant: PlantKind::Linear,
        stem: "simulate_nominal",
        label: "nominal, linear plant F",
    },
    Run {
        scenario: Scenario::Nominal,
        plant: PlantKind::Nonlinear,
        stem: "simulate_nominal_nonlinear",
        label: "nominal, nonlinear plant (full Lagrange + discrete EBT)",
    },
    Run {
        scenario: Scenario::NoiseDisturbance,
        plant: PlantKind::Linear,
        stem: "simulate_noise-disturbance",
        label: "sensor noise and 150 in·lbf fin disturbance",
    },
    Run {
        scenario: Scenario::HighNoise,
        plant: PlantKind::Linear,
        stem: "simulate_high-noise",
        label: "high noise (0.02 rad, 0.2 rad/s)",
    },
    Run {
        scenario: Scenario::ModelOver,
        plant: PlantKind::Linear,
        stem: "simulate_model-over",
        label: "controller model 25 % over the plant",
    },
    Run {
        scenario: Scenario::ModelUnder,
        plant: PlantKind::Linear,
        stem: "simulate_model-under",
        label: "controller model 25 % under the plant",
    },
    Run {
        scenario: Scenario::Saturation,
        plant: PlantKind::Linear,
        stem: "simulate_saturation",
        label: "actuator saturation at u_max",
    },
    Run {
        scenario: Scenario::Digital,
        plant: PlantKind::Linear,
        stem: "simulate_digital",
        label: "100 Hz digital controller (ZOH, 12-bit, differenced velocity)",
    },
];

/// |λ| of the controller's fastest closed-loop pole, rad/s.
fn fastest_pole(controller: &ComputedTorque) -> f64 {
    controller
        .lqr()
        .closed_loop_poles()
        .iter()
        .map(|p| p.norm())
        .fold(0.0, f64::max)
}

/// `m` (N·m/rad) in in·lbf/rad, rounded, one row per actuator.
fn gain_rows(m: &DMatrix<f64>) -> Vec<String> {
    (0..m.nrows())
        .map(|i| {
            (0..m.ncols())
                .map(|j| format!("{:.0}", m[(i, j)] / IN_LBF))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect()
}

/// Writes the LQR-gain and integrator-LQR sections.
pub fn lqr(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let design = &ctx.controller;
    doc.heading(2, "4. LQR design (thesis §3.2–3.5, docs/model.md §7)");
    doc.paragraph(format!(
        "Bryson weights from the allowed errors 0.1 rad and 0.1 rad/s and the actuator limits \
         {}; the Riccati equation is solved by the matrix sign function with Newton–Kleinman \
         refinement and checked.",
        crate::text::limits_label(&ctx.limits)
    ));
    doc.table(gain_table(design, ctx.trajectory.joints()));
    let poles = design.lqr().closed_loop_poles();
    doc.paragraph(format!(
        "Closed-loop poles (rad/s): {}.",
        poles
            .iter()
            .map(|p| super::complex(*p))
            .collect::<Vec<_>>()
            .join(", "),
    ));
    doc.heading(3, "Realism: can the hardware run this design?");
    match design::realism(&ctx.linear, design.lqr(), &ctx.limits) {
        Ok(realism) => realism_section(ctx, doc, &realism),
        Err(e) => {
            doc.paragraph(format!("Not assessed: {e}."));
            ctx.findings.push(format!("Realism: not assessed ({e})."));
        }
    }
    integrator_lqr(ctx, doc)
}

/// The computed-torque feedback gains K_p (in·lbf/rad) and K_d (in·lbf·s/rad) of `design`,
/// one row per actuator of the `n` joints, beside the thesis's when `n` is four.
fn gain_table(design: &ComputedTorque, n: usize) -> Table {
    let thesis = n == 4;
    let header: &[&str] = if thesis {
        &[
            "actuator",
            "K_p, this model",
            "K_prop, thesis",
            "K_d, this model",
            "K_deriv, thesis",
        ]
    } else {
        &["actuator", "K_p", "K_d"]
    };
    let mut table = Table::new(
        "Computed-torque feedback gains u = K_p (q_d − q) + K_d (q̇_d − q̇), in·lbf/rad and \
         in·lbf·s/rad (rows = actuators, columns = joint errors; thesis values as docs/model.md §8 \
         reads the scan)",
        header,
    );
    let (kp, kd) = (
        gain_rows(&design.position_gain()),
        gain_rows(&design.velocity_gain()),
    );
    let thesis_row = |m: &[[f64; 4]; 4], i: usize| {
        m[i].iter()
            .map(|v| format!("{v:.0}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for i in 0..n {
        let mut row = vec![format!("{}", i + 1), kp[i].clone()];
        if thesis {
            row.push(thesis_row(&THESIS_K_PROP_IN_LBF, i));
        }
        row.push(kd[i].clone());
        if thesis {
            row.push(thesis_row(&THESIS_K_DERIV_IN_LBF, i));
        }
        table.row(row);
    }
    table
}

/// The integrator-LQR subsection: designs it, writes its CSVs and figures (Figs. 3-2 to
/// 3-6), and renders its step response and steady-state tracking tables and its finding.
fn integrator_lqr(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let study = design::integrator_study(&ctx.linear, &ctx.limits, &ctx.trajectory)?;
    let files = crate::files::lqr::write_integrator_outputs(&ctx.dir, &study, &ctx.vehicle.name)?;
    ctx.record(&files);
    doc.heading(
        3,
        "The integrator LQR the thesis rejected (eqs 3.15–3.16, Figs. 3-2 to 3-6)",
    );
    doc.paragraph(
        "The 3N-state design with integral error states (allowed error 0.1 rad·s), commanded \
         first with a step and then with the swimming motion itself.",
    );
    doc.table(step_table(&study.step_metrics));
    doc.table(sine_table(&study, ctx.trajectory.joints()));
    integrator_figures(doc, &files);
    let m = &study.step_metrics;
    let worst_ratio = study
        .sine
        .amplitude_ratio
        .iter()
        .fold(f64::INFINITY, |a, &b| a.min(b));
    ctx.findings.push(format!(
        "Integrator LQR: step rise {:.2} s, overshoot {:.0} % (thesis 0.35 s, 22 %); on the \
         swimming command the weakest joint reaches {:.0} % amplitude (thesis: attenuated, \
         rejected).",
        m.rise_time,
        100.0 * m.overshoot,
        100.0 * worst_ratio
    ));
    Ok(())
}

/// The integrator LQR's response to a step on joint 1 (Fig. 3-2) beside the thesis's §3.5:
/// rise time (s), overshoot (%), peak time (s), the implied ω_n (rad/s) and ζ, settling
/// time (s).
fn step_table(m: &StepMetrics) -> Table {
    let mut table = Table::new(
        format!("Response to a {STEP_AMPLITUDE} rad step on joint 1 (Fig. 3-2)"),
        &["quantity", "this model", "thesis (§3.5)"],
    );
    let thesis_peak = std::f64::consts::PI
        / (THESIS_NATURAL_FREQUENCY * (1.0 - THESIS_DAMPING * THESIS_DAMPING).sqrt());
    table.row(vec![
        "10–90 % rise time (s)".into(),
        format!("{:.3}", m.rise_time),
        num(THESIS_RISE_TIME),
    ]);
    table.row(vec![
        "overshoot (%)".into(),
        format!("{:.1}", 100.0 * m.overshoot),
        format!("{:.0}", 100.0 * THESIS_OVERSHOOT),
    ]);
    table.row(vec![
        "peak time (s)".into(),
        if m.overshoot > 0.0 {
            format!("{:.3}", m.peak_time)
        } else {
            "no overshoot".into()
        },
        format!("{thesis_peak:.3} (π/ω_d of its ω_n, ζ)"),
    ]);
    table.row(vec![
        "implied ω_n (rad/s), ζ".into(),
        if m.overshoot > 0.0 {
            format!("{:.2}, {:.2}", m.natural_frequency, m.damping_ratio)
        } else {
            "— (no overshoot: not second-order-like)".into()
        },
        format!("{THESIS_NATURAL_FREQUENCY}, {THESIS_DAMPING}"),
    ]);
    table.row(vec![
        "2 % settling time (s)".into(),
        format!("{:.3}", m.settling_time),
        "—".into(),
    ]);
    table
}

/// The integrator LQR's steady-state tracking of the swimming command, per joint of the
/// `n`: amplitude ratio and phase lag (°) (thesis Figs. 3-3, 3-4).
fn sine_table(study: &IntegratorStudy, n: usize) -> Table {
    let mut table = Table::new(
        format!(
            "Steady-state tracking of the {} Hz swimming command (thesis Figs. 3-3, 3-4: \
             attenuated and lagging, \"unacceptable\")",
            num(study.sine.frequency)
        ),
        &["joint", "amplitude ratio", "phase lag (deg)"],
    );
    for j in 0..n {
        table.row(vec![
            format!("{}", j + 1),
            format!("{:.4}", study.sine.amplitude_ratio[j]),
            format!("{:.1}", study.sine.phase_lag[j].to_degrees()),
        ]);
    }
    table
}

/// The integrator LQR's figures, Figs. 3-2 to 3-6, of the `files` its outputs wrote.
fn integrator_figures(doc: &mut Document, files: &[PathBuf]) {
    let captions = [
        format!(
            "Fig. 3-2 (thesis: response of linkage to a step input of {STEP_AMPLITUDE} radians \
             to link #1): joint angles (rad) and actuator torques (N·m)."
        ),
        "Fig. 3-3 (thesis: actual position plotted with desired position for the initial LQR \
         control design), rad."
            .to_owned(),
        "Fig. 3-4 (thesis: actual velocity plotted with desired velocity for the LQR control \
         method), rad/s."
            .to_owned(),
        "Fig. 3-5 (thesis: control effort signal for the initial LQR control design), N·m."
            .to_owned(),
        "Fig. 3-6 (thesis: position and velocity errors for the initial LQR control design), \
         rad and rad/s."
            .to_owned(),
    ];
    doc.figure(file_name(&files[1]), &captions[0], &["lqr_step.csv"]);
    for (file, caption) in files[3..].iter().zip(&captions[1..]) {
        doc.figure(file_name(file), caption, &["lqr_tracking.csv"]);
    }
}

/// The realism paragraph and finding ([`control::stability::Realism`]).
fn realism_section(ctx: &mut Context, doc: &mut Document, realism: &control::stability::Realism) {
    let findings = realism.findings();
    doc.paragraph(format!(
        "Bryson's cheap-control weights put the fast poles where the actuator limits allow, not \
         where actuators or a digital controller can follow. {}",
        findings.join(" ")
    ));
    ctx.findings.push(format!(
        "Realism: {}",
        match realism.followable() {
            Some(true) => "the actuators can follow the design".to_owned(),
            Some(false) => format!(
                "the actuators cannot follow the design (fastest pole {:.0} rad/s against the \
                 slowest actuator's {:.0} rad/s)",
                realism.closed_loop_bandwidth,
                realism.slowest_actuator().map_or(0.0, |(_, w)| w)
            ),
            None => format!(
                "no actuator bandwidth stated; the fastest pole is {:.0} rad/s",
                realism.closed_loop_bandwidth
            ),
        } + &if realism.digital.is_stable() {
            format!("; a {} Hz digital loop is stable.", DIGITAL_RATE)
        } else {
            format!(
                "; a {} Hz digital loop is unstable (|z| = {:.1}), its Nyquist frequency being \
                 {:.0} rad/s.",
                DIGITAL_RATE,
                realism.digital.radius,
                std::f64::consts::PI * DIGITAL_RATE
            )
        }
    ));
}

/// The step of a run and its integrator: `250.0 µs exact`, `62.50 µs RK4`.
fn step_label(step: &stability::StepChoice) -> String {
    format!(
        "{} {}",
        stability::duration(step.step),
        match step.method {
            stability::Integrator::Exponential => "exact",
            stability::Integrator::Rk4 => "RK4",
        }
    )
}

/// Runs `run` of [`RUNS`]. A run that diverges is run again up to just before its divergence,
/// so that its figures show how it diverged: returns that shorter run (`None` when it diverged
/// within the first ten record intervals) with the divergence's time and cause.
#[allow(clippy::type_complexity)]
fn run_or_show_divergence(
    ctx: &Context,
    run: &Run,
) -> Result<(Option<Simulation>, Option<(f64, Divergence)>), CliError> {
    let mut config = study::tracking::scenario_config(
        &ctx.trajectory,
        &ctx.limits,
        run.scenario,
        &study::tracking::RunSettings::on(run.plant),
    );
    let error =
        |e, c: &SimulationConfig| crate::error::setting_error(e, c, DEFAULT_DURATION, false);
    match simulation::simulate(&ctx.model, &ctx.trajectory, &ctx.limits, &config) {
        Ok(sim) => Ok((Some(sim), None)),
        Err(SimulationError::Diverged { time, cause }) => {
            let records = (time / config.record_interval).floor() - 1.0;
            if records < 10.0 {
                return Ok((None, Some((time, cause))));
            }
            config.duration = records * config.record_interval;
            let sim = simulation::simulate(&ctx.model, &ctx.trajectory, &ctx.limits, &config)
                .map_err(|e| error(e, &config))?;
            Ok((Some(sim), Some((time, cause))))
        }
        Err(e) => Err(error(e, &config)),
    }
}

/// Writes the computed-torque section: every run of [`RUNS`].
pub fn tracking(
    ctx: &mut Context,
    doc: &mut Document,
    progress: &dyn Fn(&str),
) -> Result<(), CliError> {
    tracking_runs(ctx, doc, progress, &RUNS.iter().collect::<Vec<_>>())?;
    digital_rates(ctx, doc, progress)
}

/// The computed-torque runs `runs` (of [`RUNS`]): their summary table, figures and finding.
fn tracking_runs(
    ctx: &mut Context,
    doc: &mut Document,
    progress: &dyn Fn(&str),
    runs: &[&Run],
) -> Result<(), CliError> {
    doc.heading(
        2,
        "5. Computed-torque tracking and its robustness (thesis §3.6, Figs. 3-8 to 3-27)",
    );
    doc.paragraph(tracking_introduction());
    let mut summary = Table::new(
        "Tracking metrics per run, per joint (rad, rad/s), next to the thesis's claims",
        &[
            "run",
            "mean |e_q| (rad)",
            "max |e_q| (rad)",
            "mean |e_v| (rad/s)",
            "peak |u| / u_max",
            "saturated",
            "step",
            "thesis",
            "1 % spec",
        ],
    );
    let mut sections = Vec::new();
    let mut spec_met = Vec::new();
    for &run in runs {
        progress(&format!("simulating: {}", run.label));
        let (sim, diverged) = run_or_show_divergence(ctx, run)?;
        let plant = match run.plant {
            PlantKind::Linear => "linear",
            PlantKind::Nonlinear => "nonlinear",
        };
        let files = match &sim {
            Some(sim) => {
                crate::files::tracking::write_outputs(&ctx.dir, run.stem, run.scenario, plant, sim)?
            }
            None => Vec::new(),
        };
        ctx.record(&files);
        if let Some((time, cause)) = &diverged {
            spec_met.push((run.label, false));
            summary.row(diverged_row(run, sim.as_ref(), *time, cause));
            sections.push((run, files, diverged));
            continue;
        }
        let Some(sim) = sim else {
            continue;
        };
        let (row, met) = metrics_row(ctx, run, &sim);
        spec_met.push((run.label, met));
        summary.row(row);
        sections.push((run, files, None));
    }
    doc.table(summary);
    doc.paragraph(
        "Where a claim does not reproduce, the cause is documented in `docs/control.md`: the \
         hydrodynamic loads come from the estimated depth profile, so the feedforward alone \
         exceeds the actuator limits, and the gains' fastest poles lie beyond what a 100 Hz \
         controller can sample.",
    );
    for (run, files, diverged) in sections {
        run_figures(doc, run, &files, diverged.as_ref());
    }
    ctx.findings.push(spec_finding(&spec_met));
    Ok(())
}

/// The computed-torque section's opening paragraph: the control law, the integration of
/// each kind of run, and the 1 % specification (rad, rad/s).
fn tracking_introduction() -> String {
    format!(
        "u = τ_ff + K_p (q_d − q) + K_d (q̇_d − q̇) with the LQR gains above and the feedforward \
         τ_ff = M q̈_d + Ω q̇_d + E q_d from a periodic look-up table, over {} s, starting on \
         the desired trajectory, metrics over the whole run (sampled every 0.25 ms). A linear \
         loop is integrated exactly at 0.25 ms steps; saturated, nonlinear and digital runs by \
         RK4 at a step chosen from the eigenvalues of the loop: the 0.25 ms grid divided into \
         the fewest equal parts that keep every pole within half of RK4's stability boundary \
         (column \"step\"; `docs/control.md`). A run whose state runs away is stopped and its \
         cause, physical or numerical, stated; its figures show it up to just before. \
         Specification (docs/model.md §8, 1 % at 1.0 Hz): mean |position error| ≤ {SPEC_POSITION} \
         rad and mean |velocity error| ≤ {SPEC_VELOCITY} rad/s on every joint. Noise seed \
         {DEFAULT_SEED}.",
        num(DEFAULT_DURATION)
    )
}

/// The summary row of a run that diverged at `time` (s) of `cause`: the divergence, the
/// step of the shortened run `sim` if there is one, the thesis's claim, the spec not met.
fn diverged_row(run: &Run, sim: Option<&Simulation>, time: f64, cause: &Divergence) -> Vec<String> {
    vec![
        run.label.to_owned(),
        format!("diverged at t = {time:.3} s"),
        "—".into(),
        "—".into(),
        "—".into(),
        "—".into(),
        sim.map_or("—".into(), |s| step_label(&s.step)),
        study::tracking::thesis_claim(run.scenario).to_owned(),
        format!(
            "**not met** ({})",
            if cause.is_physical() {
                "diverged, physical"
            } else {
                "diverged, numerical"
            }
        ),
    ]
}

/// The summary row of a run that completed, and whether it met the 1 % spec: per joint
/// the mean and maximum |position error| (rad) and mean |velocity error| (rad/s), the peak
/// effort as a fraction of u_max, the largest saturated fraction of time (%), the step.
fn metrics_row(ctx: &Context, run: &Run, sim: &Simulation) -> (Vec<String>, bool) {
    let m = &sim.metrics;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.2e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let usage = m
        .peak_effort
        .iter()
        .zip(ctx.limits.u_max())
        .map(|(p, u)| p / u)
        .fold(0.0, f64::max);
    let saturated = sim
        .saturated_fraction
        .iter()
        .fold(0.0, |a: f64, &b| a.max(b));
    let met = m
        .mean_pos_err
        .iter()
        .zip(&m.mean_vel_err)
        .all(|(p, v)| *p <= SPEC_POSITION && *v <= SPEC_VELOCITY);
    let row = vec![
        run.label.to_owned(),
        list(&m.mean_pos_err),
        list(&m.max_pos_err),
        list(&m.mean_vel_err),
        format!("{usage:.2}"),
        format!("{:.0} %", 100.0 * saturated),
        step_label(&sim.step),
        study::tracking::thesis_claim(run.scenario).to_owned(),
        if met {
            "met".into()
        } else {
            "**not met**".into()
        },
    ];
    (row, met)
}

/// The figure of each kind a tracking run writes, by file suffix, with what it shows.
const TRACKING_FIGURES: [(&str, &str); 7] = [
    (
        "positions",
        "desired (dashed) and actual (solid) joint angles, rad",
    ),
    (
        "velocities",
        "desired (dashed) and actual (solid) joint rates, rad/s",
    ),
    ("errors", "position and velocity errors, rad and rad/s"),
    ("efforts", "total control efforts, N·m"),
    ("feedback", "proportional and derivative efforts, N·m"),
    (
        "noise",
        "measurement noise added to the sensors, rad and rad/s",
    ),
    ("disturbance", "input torque disturbance, N·m"),
];

/// The subsection of one run: its divergence (time in s and cause) if it diverged, and
/// its figures of `files` (the CSV first), each with the thesis figure it reproduces.
fn run_figures(
    doc: &mut Document,
    run: &Run,
    files: &[PathBuf],
    diverged: Option<&(f64, Divergence)>,
) {
    doc.heading(3, format!("Run: {}", run.label));
    if let Some((time, cause)) = diverged {
        doc.paragraph(format!(
            "This run diverged at t = {time:.3} s: {cause}.{}",
            if files.is_empty() {
                " It diverged too early to plot."
            } else {
                " The figures show it up to just before."
            }
        ));
    }
    if files.is_empty() {
        return;
    }
    let figures = study::tracking::thesis_figures(run.scenario);
    let csv = file_name(&files[0]);
    for file in &files[1..] {
        let name = file_name(file);
        let Some((k, (_, description))) = TRACKING_FIGURES
            .iter()
            .enumerate()
            .find(|(_, (w, _))| name.ends_with(&format!("_{w}.png")))
        else {
            continue;
        };
        let reference = match (figures[k], run.plant) {
            (Some(f), PlantKind::Linear) => format!("Fig. {f}"),
            (Some(f), PlantKind::Nonlinear) => {
                format!("Fig. {f} on the nonlinear plant (the thesis simulated model F)")
            }
            (None, _) => "No thesis counterpart".to_owned(),
        };
        doc.figure(
            name.clone(),
            format!("{reference}: {} — {description}.", run.label),
            &[csv.as_str()],
        );
    }
}

/// The computed-torque finding: in how many of the runs the 1 % spec is met, and which.
fn spec_finding(spec_met: &[(&str, bool)]) -> String {
    let met: Vec<&str> = spec_met
        .iter()
        .filter(|(_, m)| *m)
        .map(|(l, _)| *l)
        .collect();
    let failed: Vec<&str> = spec_met
        .iter()
        .filter(|(_, m)| !*m)
        .map(|(l, _)| *l)
        .collect();
    format!(
        "Computed torque: the 1 % spec is met in {} of {} runs ({}); not met: {}.",
        met.len(),
        spec_met.len(),
        if met.is_empty() {
            "none".into()
        } else {
            met.join("; ")
        },
        if failed.is_empty() {
            "none".into()
        } else {
            failed.join("; ")
        }
    )
}

/// The three cells of one run of the sample-rate study: mean |e_q|, mean |e_v|, the 1 % spec.
fn rate_cells(outcome: &RateOutcome, row: &mut Vec<String>) {
    match outcome {
        RateOutcome::Completed {
            position: p,
            velocity: v,
            sampled_radius,
        } => {
            row.push(format!("{p:.2e}"));
            row.push(format!("{v:.2e}"));
            // A run that completes although its sampled loop is unstable was held bounded
            // only by the converter's ±0.5 rad clip: say so.
            row.push(match (outcome.meets_spec(), sampled_radius) {
                (true, _) => "met".into(),
                (false, Some(r)) if *r >= 1.0 => format!(
                    "**not met** (sampled loop unstable, |z| = {r:.1}: bounded by the \
                     converter's clip)"
                ),
                (false, _) => "**not met**".into(),
            });
        }
        RateOutcome::Diverged { time, cause } => {
            row.push(format!(
                "diverges at {time:.2} s ({})",
                match cause {
                    Divergence::SampledUnstable { eigenvalue, .. } => {
                        format!("sampled loop |z| = {:.1}", eigenvalue.norm())
                    }
                    c if c.is_physical() => "physical".to_owned(),
                    _ => "numerical".to_owned(),
                }
            ));
            row.push("—".into());
            row.push("**not met**".into());
        }
    }
}

/// Beyond the thesis: the sample rate the computed-torque controller needs, with the 12-bit
/// converter and with an ideal one, saturation off so that only sampling is measured.
fn digital_rates(
    ctx: &mut Context,
    doc: &mut Document,
    progress: &dyn Fn(&str),
) -> Result<(), CliError> {
    progress("simulating: digital controller at 100 Hz to 4 kHz");
    let fastest = fastest_pole(&ctx.controller);
    doc.heading(
        3,
        "Beyond the thesis: what sample rate the digital controller needs",
    );
    doc.paragraph(
        "The computed-torque controller sampled with a zero-order hold and velocity by backward \
         difference, without saturation so that only the sampling is measured, with the \
         thesis's 12-bit converter (±0.5 rad) and with an ideal one. The worst joint's mean \
         errors over the 5 s run.",
    );
    let mut table = Table::new(
        "Digital computed torque against its sample rate (no saturation)",
        &[
            "rate (Hz)",
            "12-bit: mean |e_q| (rad)",
            "12-bit: mean |e_v| (rad/s)",
            "12-bit: 1 % spec",
            "ideal: mean |e_q| (rad)",
            "ideal: mean |e_v| (rad/s)",
            "ideal: 1 % spec",
        ],
    );
    let runs = sample_rate::sweep(
        &ctx.model,
        &ctx.trajectory,
        &ctx.limits,
        &ctx.linear,
        ctx.controller.lqr().gain(),
    )?;
    for runs in &runs {
        let mut row = vec![format!("{:.0}", runs.rate)];
        for outcome in [&runs.twelve_bit, &runs.ideal] {
            rate_cells(outcome, &mut row);
        }
        table.row(row);
    }
    let lowest = [
        sample_rate::lowest_meeting(&runs, |r| &r.twelve_bit),
        sample_rate::lowest_meeting(&runs, |r| &r.ideal),
    ];
    doc.table(table);
    let describe = |r: Option<f64>| match r {
        Some(r) => format!("{r:.0} Hz"),
        None => format!(
            "none up to {:.0} Hz",
            DIGITAL_RATES[DIGITAL_RATES.len() - 1]
        ),
    };
    let text = format!(
        "Lowest rate meeting the 1 % spec: {} with the 12-bit converter, {} with an ideal one \
         (the thesis planned 100 Hz).",
        describe(lowest[0]),
        describe(lowest[1])
    );
    doc.paragraph(format!(
        "{text} A sampled loop is only as good as its period is short against the fastest \
         closed-loop pole (|λ| = {fastest:.0} rad/s here, so T·|λ| = {:.1} at 100 Hz): these \
         gains need a controller that is nearly continuous. With the 12-bit converter the \
         differenced velocity carries one quantization level per period, {:.3} rad/s at 4 kHz, \
         so faster sampling trades position accuracy for velocity noise. By the usual rule of \
         sampling 10 to 20 times faster than the closed loop, a 100 Hz controller needs gains \
         whose poles are slower than about 30 to 60 rad/s.",
        fastest / DIGITAL_RATE,
        Quantizer::TWELVE_BIT.level() * DIGITAL_RATES[DIGITAL_RATES.len() - 1]
    ));
    ctx.findings.push(format!("Digital controller: {text}"));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, number, table, text, vcuuv};
    use super::*;
    use nalgebra::DMatrix;

    /// The gains in the table solve the Riccati equation with Bryson's weights built here
    /// from the thesis's bounds (0.1 rad, 0.1 rad/s, the actuator limits u_max):
    /// Q = diag(1/0.1²), R = diag(1/u_max²), AᵀP + PA − PBR⁻¹BᵀP + Q = 0 and K = R⁻¹BᵀP; the
    /// closed-loop poles printed are the eigenvalues of A − BK computed here.
    #[test]
    fn gains_solve_the_riccati_equation_and_poles_are_those_of_the_loop() {
        let (mut ctx, _dir) = vcuuv("control-lqr");
        let mut doc = Document::default();
        lqr(&mut ctx, &mut doc).unwrap();
        let n = ctx.vehicle.links.len();
        let (a, b) = (ctx.linear.a().clone(), ctx.linear.b().clone());
        let p = ctx.controller.lqr().riccati().p().clone();
        let q = DMatrix::from_diagonal_element(2 * n, 2 * n, 1.0 / 0.01);
        let r_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n,
            ctx.limits.u_max().iter().map(|u| u * u),
        ));
        let residual = a.transpose() * &p + &p * &a - &p * &b * &r_inv * b.transpose() * &p + &q;
        assert!(
            residual.amax() <= 1e-8 * q.amax().max((&p * &a).amax()),
            "Riccati residual {}",
            residual.amax()
        );
        let k = &r_inv * b.transpose() * &p;
        let t = table(&doc, "Computed-torque feedback gains");
        for i in 0..n {
            let row = format!("{}", i + 1);
            let kp: Vec<f64> = cell(t, &row, "K_p, this model")
                .split(", ")
                .map(number)
                .collect();
            let kd: Vec<f64> = cell(t, &row, "K_d, this model")
                .split(", ")
                .map(number)
                .collect();
            for j in 0..n {
                // Whole in·lbf/rad: within 0.5 of the value.
                assert!(
                    (kp[j] - k[(i, j)] / IN_LBF).abs() <= 0.5 + 1e-9,
                    "K_p[{i}][{j}]"
                );
                assert!(
                    (kd[j] - k[(i, n + j)] / IN_LBF).abs() <= 0.5 + 1e-9,
                    "K_d[{i}][{j}]"
                );
            }
        }
        // The thesis column is docs/model.md §8's reading of the scan: K_prop row 1 begins
        // with the thesis's hip gain.
        assert_eq!(
            cell(t, "1", "K_prop, thesis")
                .split(", ")
                .next()
                .map(number),
            Some(THESIS_K_PROP_IN_LBF[0][0].round())
        );
        let closed = (&a - &b * &k).complex_eigenvalues();
        let words = text(&doc);
        for pole in closed.iter() {
            assert!(pole.re < 0.0, "{pole}");
            let printed = super::super::complex(*pole);
            let conjugate = super::super::complex(pole.conj());
            assert!(
                words.contains(&printed) || words.contains(&conjugate),
                "pole {printed} not in the paragraph"
            );
        }
    }

    /// Mean |e_q|, max |e_q| and peak |u|/u_max of the nominal run and of the +25 % model
    /// run, recomputed from the histories the section writes (every 2.5 ms; the section's
    /// metrics sample every 0.25 ms): within 2 % for the means (the record grid is ten times
    /// coarser on smooth periodic errors; printed to three digits), the maximum at most the
    /// true one. A different model error changes the cells.
    #[test]
    fn tracking_metrics_are_those_of_the_written_histories() {
        let (mut ctx, _dir) = vcuuv("control-tracking");
        let mut doc = Document::default();
        let runs = [&RUNS[0], &RUNS[4]];
        tracking_runs(&mut ctx, &mut doc, &|_| {}, &runs).unwrap();
        let t = table(&doc, "Tracking metrics per run");
        let n = ctx.vehicle.links.len();
        let mut means = Vec::new();
        for run in &runs {
            let csv = std::fs::read_to_string(ctx.dir.join(format!("{}.csv", run.stem))).unwrap();
            let mut lines = csv.lines();
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
            let rows: Vec<Vec<f64>> = lines
                .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
                .collect();
            let list =
                |c: &str| -> Vec<f64> { cell(t, run.label, c).split(", ").map(number).collect() };
            let (mean_cell, max_cell) = (list("mean |e_q| (rad)"), list("max |e_q| (rad)"));
            let mut usage = 0.0_f64;
            for j in 0..n {
                let (qd, q, u) = (
                    col(&format!("q_desired{}_rad", j + 1)),
                    col(&format!("q{}_rad", j + 1)),
                    col(&format!("u{}_Nm", j + 1)),
                );
                let e: Vec<f64> = rows.iter().map(|r| (r[qd] - r[q]).abs()).collect();
                let mean = e.iter().sum::<f64>() / e.len() as f64;
                let max = e.iter().fold(0.0_f64, |m, x| m.max(*x));
                assert!(
                    (mean_cell[j] / mean - 1.0).abs() < 0.02,
                    "{} joint {}: {} vs {mean} from the history",
                    run.label,
                    j + 1,
                    mean_cell[j]
                );
                assert!(
                    max <= max_cell[j] * (1.0 + 5e-3) && max >= 0.9 * max_cell[j],
                    "{} joint {}: max {} vs {max}",
                    run.label,
                    j + 1,
                    max_cell[j]
                );
                let peak = rows.iter().fold(0.0_f64, |m, r| m.max(r[u].abs()));
                usage = usage.max(peak / ctx.limits.u_max()[j]);
            }
            let usage_cell = number(cell(t, run.label, "peak |u| / u_max"));
            assert!(
                usage <= usage_cell + 0.005 && usage >= 0.95 * usage_cell,
                "{}: {usage} vs {usage_cell}",
                run.label
            );
            means.push(mean_cell);
        }
        assert!(
            (means[0][0] / means[1][0] - 1.0).abs() > 0.05,
            "model error left the metrics unchanged: {means:?}"
        );
    }
}
