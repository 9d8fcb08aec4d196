//! LQR designs on the linear model F (docs/model.md §6–§7, thesis §3.5): the actuator limits
//! that set the `R` weight, the realism of the 2N-state design, and the 3N-state integrator
//! design of eqs 3.15–3.16 the thesis rejected, with its step response (Fig. 3-2) and its
//! tracking of the swimming command (Figs. 3-3 to 3-6). `fishdyn lqr` prints them; section 4 of
//! the report shows them.

use crate::error::CliError;
use crate::vehicle;
use control::actuator::{ActuatorError, ActuatorLimits};
use control::lqr::{IntegralLqr, JointErrorBounds, Lqr};
use control::plant::LinearModel;
use control::response::{self, DEFAULT_RESPONSE_STEP, Response, SinusoidTracking, StepMetrics};
use control::simulation::DIGITAL_RATE;
use control::stability::Realism;
use geometry::Vehicle;
use geometry::units::IN_LBF;
use nalgebra::{Complex, DMatrix};
use serde_json::json;
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;

/// The thesis's integrator-LQR step response (§3.5, docs/model.md §7): rise time, s.
pub const THESIS_RISE_TIME: f64 = 0.35;
/// ... overshoot, fraction.
pub const THESIS_OVERSHOOT: f64 = 0.22;
/// ... natural frequency, rad/s.
pub const THESIS_NATURAL_FREQUENCY: f64 = 10.0;
/// ... damping ratio.
pub const THESIS_DAMPING: f64 = 0.43;
/// Step of the thesis's Fig. 3-2, rad on joint 1.
pub const STEP_AMPLITUDE: f64 = 0.1;
/// Length of the step-response run, s.
pub const STEP_DURATION: f64 = 10.0;

/// Length of the integrator LQR's tracking run on the swimming command, s.
pub const TRACKING_DURATION: f64 = 5.0;
/// Interval between recorded samples of the step and tracking runs, s.
const RECORD_INTERVAL: f64 = 2.5e-3;

/// The thesis's rejected integrator-LQR design (eqs 3.15–3.16) and how it responds.
pub struct IntegratorStudy {
    /// Bryson state weight of the 3N-state system.
    pub q: DMatrix<f64>,
    /// The design.
    pub design: IntegralLqr,
    /// Response to a [`STEP_AMPLITUDE`] rad step on joint 1 over [`STEP_DURATION`] s.
    pub step: Response,
    /// Its figures of merit.
    pub step_metrics: StepMetrics,
    /// Steady-state amplitude ratio and phase lag on the swimming command.
    pub sine: SinusoidTracking,
    /// Time response from rest with the swimming command `q_r = q_d(t)` as reference, over
    /// [`TRACKING_DURATION`] s.
    pub tracking: Response,
    /// Desired rates `q̇_d` at the tracking run's samples, row-major, rad/s.
    pub tracking_rate: Vec<f64>,
}

/// Designs the integrator LQR on `model` with the actuator limits `u` and runs its step and
/// tracking responses along the gait `trajectory`.
pub fn integrator_study(
    model: &LinearModel,
    u: &ActuatorLimits,
    trajectory: &JointTrajectory,
) -> Result<IntegratorStudy, CliError> {
    let numeric = |e: control::lqr::LqrError| CliError::Numeric(e.to_string());
    let response_error = |e: response::ResponseError| CliError::Numeric(e.to_string());
    let n = model.joints();
    let r = u
        .input_weight()
        .map_err(|e| CliError::Numeric(e.to_string()))?;
    let q = JointErrorBounds::THESIS
        .augmented_state_weight(n)
        .map_err(numeric)?;
    let design = IntegralLqr::design(model.a(), model.b(), &q, &r).map_err(numeric)?;
    let (step, step_metrics) = response::step_response(
        &design,
        0,
        STEP_AMPLITUDE,
        STEP_DURATION,
        DEFAULT_RESPONSE_STEP,
    )
    .map_err(response_error)?;
    let sine = response::sinusoid_tracking(&design, trajectory).map_err(response_error)?;
    let record_every = (RECORD_INTERVAL / DEFAULT_RESPONSE_STEP).round() as usize;
    let tracking = response::closed_loop_response(
        &design,
        |t, r| {
            let s = trajectory.eval(t)?;
            r.copy_from_slice(&s.q);
            Ok(())
        },
        TRACKING_DURATION,
        DEFAULT_RESPONSE_STEP,
        record_every,
    )
    .map_err(response_error)?;
    let mut tracking_rate = Vec::with_capacity(tracking.qd.len());
    for &t in &tracking.time {
        tracking_rate.extend(trajectory.eval(t)?.qd);
    }
    Ok(IntegratorStudy {
        q,
        design,
        step,
        step_metrics,
        sine,
        tracking,
        tracking_rate,
    })
}

/// Writes the integrator study into `dir` (created if missing): `lqr_step.csv` and
/// `fig3-2_lqr_step.png`; `lqr_tracking.csv` (`t_s`, per joint `q{j}_rad`, `qd{j}_rad_s`,
/// `q_desired{j}_rad`, `qd_desired{j}_rad_s`, `u{j}_Nm`) and `fig3-3_lqr_positions.png`,
/// `fig3-4_lqr_velocities.png`, `fig3-5_lqr_efforts.png`, `fig3-6_lqr_errors.png`. Returns
/// the paths written.
pub fn write_integrator_outputs(
    dir: &Path,
    study: &IntegratorStudy,
    name: &str,
) -> Result<Vec<PathBuf>, CliError> {
    use crate::output::{joint_columns, output_dir, write_csv};
    use crate::tracking::{joints_figure, tracking_figure};
    use figures::{Figure, Panel, Series};
    output_dir(dir)?;
    let n = study.step.joints;
    let mut files = Vec::new();

    // The step response is integrated at 0.1 ms; record it at the tracking run's interval.
    let step = &study.step;
    let stride = match step.time.as_slice() {
        [t0, t1, ..] if t1 > t0 => ((RECORD_INTERVAL / (t1 - t0)).round() as usize).max(1),
        _ => 1,
    };
    let samples: Vec<usize> = (0..step.time.len()).step_by(stride).collect();
    let sampled = |signal: &[f64], j: usize| -> Vec<f64> {
        samples.iter().map(|&k| signal[k * n + j]).collect()
    };
    let step_time: Vec<f64> = samples.iter().map(|&k| step.time[k]).collect();
    let mut header = vec!["t_s".to_owned()];
    header.extend(joint_columns("q", "_rad", n));
    header.extend(joint_columns("qd", "_rad_s", n));
    header.extend(joint_columns("q_reference", "_rad", n));
    header.extend(joint_columns("u", "_Nm", n));
    let rows: Vec<Vec<f64>> = samples
        .iter()
        .map(|&k| {
            let mut row = vec![step.time[k]];
            for s in [&step.q, &step.qd, &step.reference, &step.effort] {
                row.extend_from_slice(&s[k * n..(k + 1) * n]);
            }
            row
        })
        .collect();
    let path = dir.join("lqr_step.csv");
    write_csv(&path, &header, &rows)?;
    files.push(path);
    let mut angles = Panel::new("joint angle (rad)").titled(format!(
        "{STEP_AMPLITUDE} rad step commanded on joint 1 at t = 0 (thesis: 0.35 s rise, 22 % overshoot)"
    ));
    angles.push(
        Series::new(
            "q_r1 (command)",
            step_time.clone(),
            sampled(&step.reference, 0),
        )
        .joint(1)
        .dashed(),
    );
    let mut efforts = Panel::new("actuator torque (N·m)");
    for j in 0..n {
        angles.push(
            Series::new(
                format!("q{}", j + 1),
                step_time.clone(),
                sampled(&step.q, j),
            )
            .joint(j + 1),
        );
        efforts.push(
            Series::new(
                format!("u{}", j + 1),
                step_time.clone(),
                sampled(&step.effort, j),
            )
            .joint(j + 1),
        );
    }
    let figure = Figure::new(
        format!(
            "Fig. 3-2: {name} integrator LQR, response to a {STEP_AMPLITUDE} rad step on link 1"
        ),
        "time (s)",
    )
    .with(angles)
    .with(efforts);
    let path = dir.join("fig3-2_lqr_step.png");
    figure.save_png(&path, 1000, crate::output::figure_height(&figure, 700))?;
    files.push(path);

    let tr = &study.tracking;
    let mut header = vec!["t_s".to_owned()];
    header.extend(joint_columns("q", "_rad", n));
    header.extend(joint_columns("qd", "_rad_s", n));
    header.extend(joint_columns("q_desired", "_rad", n));
    header.extend(joint_columns("qd_desired", "_rad_s", n));
    header.extend(joint_columns("u", "_Nm", n));
    let rows: Vec<Vec<f64>> = (0..tr.time.len())
        .map(|k| {
            let mut row = vec![tr.time[k]];
            for s in [
                &tr.q,
                &tr.qd,
                &tr.reference,
                &study.tracking_rate,
                &tr.effort,
            ] {
                row.extend_from_slice(&s[k * n..(k + 1) * n]);
            }
            row
        })
        .collect();
    let path = dir.join("lqr_tracking.csv");
    write_csv(&path, &header, &rows)?;
    files.push(path);
    let context = format!("{name}, integrator LQR, swimming command from rest");
    let tracking = |actual: &[f64], desired: &[f64], label: &str, title: String| {
        tracking_figure(&tr.time, n, actual, desired, label, title)
    };
    let joints =
        |panels: &[(&[f64], &str, &str)], title: String| joints_figure(&tr.time, n, panels, title);
    let pos_err: Vec<f64> = tr.reference.iter().zip(&tr.q).map(|(d, a)| d - a).collect();
    let vel_err: Vec<f64> = study
        .tracking_rate
        .iter()
        .zip(&tr.qd)
        .map(|(d, a)| d - a)
        .collect();
    let figures = [
        (
            "fig3-3_lqr_positions.png",
            tracking(
                &tr.q,
                &tr.reference,
                "angle (rad)",
                format!("Fig. 3-3: desired and actual joint angles ({context})"),
            ),
        ),
        (
            "fig3-4_lqr_velocities.png",
            tracking(
                &tr.qd,
                &study.tracking_rate,
                "rate (rad/s)",
                format!("Fig. 3-4: desired and actual joint rates ({context})"),
            ),
        ),
        (
            "fig3-5_lqr_efforts.png",
            joints(
                &[(&tr.effort, "torque (N·m)", "control effort u = −K x")],
                format!("Fig. 3-5: control efforts ({context})"),
            ),
        ),
        (
            "fig3-6_lqr_errors.png",
            joints(
                &[
                    (&pos_err, "error (rad)", "position error q_d − q"),
                    (&vel_err, "error (rad/s)", "velocity error q′_d − q′"),
                ],
                format!("Fig. 3-6: position and velocity errors ({context})"),
            ),
        ),
    ];
    for (file, figure) in figures {
        let path = dir.join(file);
        figure.save_png(&path, 1000, crate::output::figure_height(&figure, 800))?;
        files.push(path);
    }
    Ok(files)
}

/// Actuator limits of the vehicle: its `[actuators]` torque limits, or its cylinders' at its
/// `system_pressure` ([`ActuatorLimits::of_vehicle`]); a vehicle with neither is refused
/// against `--geometry`, naming both ways to supply them.
pub fn limits(v: &Vehicle) -> Result<ActuatorLimits, CliError> {
    ActuatorLimits::of_vehicle(v).map_err(|e| match e {
        ActuatorError::NoLimits { .. } | ActuatorError::JointMismatch { .. } => {
            CliError::Argument {
                flag: "--geometry",
                problem: format!(
                    "{e} (`fishdyn geometry --example servo-robot` prints a file with \
                     [actuators])"
                ),
            }
        }
        other => CliError::Numeric(other.to_string()),
    })
}

/// `u_max` as text: N·m and in·lbf, and where the limits came from.
pub fn limits_label(u: &ActuatorLimits) -> String {
    let list = |scale: f64, decimals: usize| {
        u.u_max()
            .iter()
            .map(|x| format!("{:.decimals$}", x / scale))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "u_max = {} N·m = {} in·lbf, from {}",
        list(1.0, 3),
        list(IN_LBF, 1),
        u.source()
    )
}

/// The realism of the 2N-state design `design` on `model` with the actuators of `u`
/// ([`Realism`]), at the thesis's 100 Hz digital rate.
pub fn realism(model: &LinearModel, design: &Lqr, u: &ActuatorLimits) -> Result<Realism, CliError> {
    Realism::assess(
        model.a(),
        model.b(),
        design.gain(),
        design.closed_loop_poles(),
        u.bandwidth(),
        DIGITAL_RATE,
    )
    .ok_or_else(|| CliError::Numeric("the eigenvalues of the closed loop did not converge".into()))
}

/// [`Realism`] as the `realism` JSON object (see the module docs).
pub fn realism_json(r: &Realism) -> serde_json::Value {
    let pair = |c: Complex<f64>| [c.re, c.im];
    json!({
        "closed_loop_bandwidth_rad_s": r.closed_loop_bandwidth,
        "fastest_pole": pair(r.fastest),
        "actuator_bandwidth_rad_s": r.actuator_bandwidth,
        "followable": r.followable(),
        "lagged_stable": r.lagged_stable(),
        "lagged_poles": r.lagged.as_ref().map(|l| poles_json(l)),
        "digital": {
            "rate_hz": r.digital.rate,
            "spectral_radius": r.digital.radius,
            "eigenvalue": pair(r.digital.eigenvalue),
            "stable": r.digital.is_stable(),
            "poles_beyond_nyquist": poles_json(&r.digital.beyond_nyquist),
            "stable_from_hz": r.digital.stable_from,
        },
    })
}

/// The linear model F of the vehicle from the generated dynamics.
pub fn linear_model(v: &Vehicle) -> Result<(vehicle::Model, LinearModel), CliError> {
    let model = vehicle::model(v)?;
    let linear =
        LinearModel::from_dynamics(&*model).map_err(|e| CliError::Numeric(e.to_string()))?;
    Ok((model, linear))
}

/// Poles as `[re, im]` pairs, rad/s (for JSON).
pub fn poles_json(p: &[Complex<f64>]) -> Vec<[f64; 2]> {
    p.iter().map(|c| [c.re, c.im]).collect()
}
