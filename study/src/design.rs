//! LQR designs on the linear model F (docs/model.md §6–§7, thesis §3.5): the actuator limits
//! that set the `R` weight, the realism of the 2N-state design, and the 3N-state integrator
//! design of eqs 3.15–3.16 the thesis rejected, with its step response (Fig. 3-2) and its
//! tracking of the swimming command (Figs. 3-3 to 3-6). `fishdyn lqr` prints them; section 4 of the
//! report shows them.

use crate::StudyError;
use crate::vehicle;
use control::actuator::ActuatorLimits;
use control::lqr::{IntegralLqr, JointErrorBounds, Lqr};
use control::plant::LinearModel;
use control::response::{self, DEFAULT_RESPONSE_STEP, Response, SinusoidTracking, StepMetrics};
use control::simulation::DIGITAL_RATE;
use control::stability::Realism;
use geometry::Vehicle;
use nalgebra::DMatrix;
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
pub const RECORD_INTERVAL: f64 = 2.5e-3;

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
) -> Result<IntegratorStudy, StudyError> {
    let n = model.joints();
    let r = u.input_weight()?;
    let q = JointErrorBounds::THESIS.augmented_state_weight(n)?;
    let design = IntegralLqr::design(model.a(), model.b(), &q, &r)?;
    let (step, step_metrics) = response::step_response(
        &design,
        0,
        STEP_AMPLITUDE,
        STEP_DURATION,
        DEFAULT_RESPONSE_STEP,
    )?;
    let sine = response::sinusoid_tracking(&design, trajectory)?;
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
    )?;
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

/// Actuator limits of the vehicle, N·m per joint: its `[actuators]` torque limits, or its
/// cylinders' at its `system_pressure` ([`ActuatorLimits::of_vehicle`]).
pub fn limits(v: &Vehicle) -> Result<ActuatorLimits, StudyError> {
    Ok(ActuatorLimits::of_vehicle(v)?)
}

/// The realism of the 2N-state design `design` on `model` with the actuators of `u`
/// ([`Realism`]), at the thesis's 100 Hz digital rate.
pub fn realism(
    model: &LinearModel,
    design: &Lqr,
    u: &ActuatorLimits,
) -> Result<Realism, StudyError> {
    Realism::assess(
        model.a(),
        model.b(),
        design.gain(),
        design.closed_loop_poles(),
        u.bandwidth(),
        DIGITAL_RATE,
    )
    .ok_or(StudyError::Eigenvalues)
}

/// The linear model F of the vehicle from the generated dynamics.
pub fn linear_model(v: &Vehicle) -> Result<(vehicle::Model, LinearModel), StudyError> {
    let model = vehicle::model(v)?;
    let linear = LinearModel::from_dynamics(&*model)?;
    Ok((model, linear))
}
