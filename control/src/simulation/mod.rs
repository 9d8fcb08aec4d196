//! Closed-loop simulation of the computed-torque controller (docs/model.md §8, thesis §3.6).
//!
//! # Integration
//!
//! The plant state is `x = [q; q̇]` (rad, rad/s), the plant the linear model F or the
//! nonlinear plant ([`PlantKind`]), both from the generated dynamics. Piecewise-constant inputs
//! (sensor noise samples, the disturbance step, a digital controller's held torque) are
//! evaluated once per step at the step's midpoint and change only on step boundaries; every
//! switching instant must therefore be a multiple of the step grid [`SimulationConfig::step`]
//! ([`DEFAULT_STEP`] = 0.25 ms; checked). Two integrators ([`crate::stability`] explains
//! both, their accuracy and their cost):
//!
//! - **A linear loop** (linear plant, continuous controller, no saturation: nominal, noise,
//!   disturbance and model-error runs) is `ẋ = (A − BK) x + B g(t)` with `g = τ_ff + K(x_d −
//!   noise) + load`, and is integrated exactly over each step ([`ExponentialStep`]: the
//!   matrix exponential of the closed loop, `g` interpolated quadratically through the step's
//!   start, middle and end). It is stable at any step, so it runs at the grid step however
//!   stiff the loop.
//! - **Otherwise** (saturation, the nonlinear plant, the digital controller): classical RK4,
//!   at a step chosen from the eigenvalues of the loop being integrated ([`StepRule::Stable`],
//!   the default): the grid step divided into the fewest equal parts that put every eigenvalue
//!   within half of RK4's stability boundary. The eigenvalues are those of the plant's linear
//!   model F closed by the designed gains (the plant's, so a model-error study sees its own
//!   faster loop); with saturation, those of every pattern of clamped joints; for the digital
//!   controller, the open-loop plant's (the torque is held between samples); for the
//!   nonlinear plant, also the loop's Jacobian at eight points of the desired motion.
//!
//! [`StepRule::Fixed`] takes exactly the configured step (with either integrator).
//! [`Simulation::step`] says which step and integrator were used and why. The metrics are
//! sampled every [`SimulationConfig::metrics_interval`] (0.25 ms) whatever the step, and
//! halving the step changes every one of them by less than 1 % (tested, on the VCUUV and on
//! its stiff variant with the depth profile scaled by 0.385, whose poles reach −18191 rad/s).
//!
//! # Divergence
//!
//! A run whose state stops being finite, or moves more than [`RUNAWAY_ERROR`] from the
//! desired angles, ends in [`SimulationError::Diverged`] with a [`Divergence`] that says
//! whether the closed loop itself diverged (unstable loop, unstable sampled loop, saturation
//! that lost control of an unstable plant, a nonlinear run-away confirmed at a quarter of the
//! step) or only its integration (a step beyond RK4's stability region, or one that a quarter
//! of it cures), and what to do about it.
//!
//! # Controller
//!
//! [`ComputedTorque`] designed on the controller's model, which is the plant's linear model F
//! with `M`, `Ω`, `E` multiplied by [`SimulationConfig::model_scale`] (1.25 and 0.75 for the
//! thesis's ±25 % study; the gains are redesigned on the scaled model, since the designer only
//! knows that model). The desired state and feedforward come from the periodic look-up table
//! of [`crate::feedforward`] (thesis §4.1) or from direct evaluation ([`FeedforwardSource`]).
//!
//! - [`ControllerTiming::Continuous`]: the control law is evaluated at every RK4 stage.
//! - [`ControllerTiming::Digital`]: sampled at `rate` (default [`DIGITAL_RATE`] = 100 Hz, the
//!   VCUUV's), positions quantized ([`Quantizer`], 12 bits over ±0.5 rad by default), velocity
//!   by the backward difference of successive quantized positions, torque held (zero-order
//!   hold) until the next sample. At the first sample the previous position is taken equal to
//!   the current one (velocity estimate 0; the run starts at rest).
//!
//! # Sensors, disturbance, saturation
//!
//! - [`SensorNoise`]: independent uniform noise on every position and velocity measurement,
//!   `U[−a, a]` with peak `a`, from a `StdRng` seeded by [`SensorNoise::seed`], resampled every
//!   [`SensorNoise::interval`] (1 ms by default; a digital controller draws one sample per
//!   controller sample) and held in between. **Interpretation** (docs/model.md §8.4, §14.5): the
//!   thesis gives "about 20 quantization levels" of a 12-bit converter for the positions; over
//!   ±0.5 rad that is 20/4096 rad ≈ 0.005 rad peak; the velocity noise, 0.0079 rad/s, is read
//!   from Fig. 3-17's derivative effort; its "increased noise" is 0.02 rad and 0.2 rad/s.
//! - [`TorqueDisturbance`]: a torque pulse added to the plant input of one joint from `onset`
//!   for `duration` (the thesis's 150 in·lbf on the caudal fin; the reading, not in the scan, is
//!   0.1 s from 2.5 s, mid-way through the thesis's 5 s runs, docs/model.md §14.5; an infinite
//!   duration is a sustained step).
//! - Saturation: the controller's torque is clamped to `±u_max` before it reaches the plant
//!   (the disturbance is added after the clamp: it is a load, not an actuator command).
//!
//! # Metrics
//!
//! Errors are the true plant state against the exact desired trajectory (the series, not the
//! table or the noisy measurements), sampled every [`SimulationConfig::metrics_interval`] from
//! [`SimulationConfig::metrics_start`] to the end: per joint, mean and max `|q_d − q|` (rad),
//! mean and max `|q̇_d − q̇|` (rad/s), and the peak applied actuator torque `|u|` (N·m).
//!
//! By default the plant starts on the desired trajectory (`x(0) = x_d(0)`, the thesis's
//! "infinitely fast observers"; its Fig. 3-10 plots nominal errors on a 10⁻⁴ scale over the
//! whole run, which a start from rest cannot give) and the metrics cover the whole run: nothing
//! is excluded. [`SimulationConfig::from_rest`] starts at `q = q̇ = 0` instead and excludes the
//! first gait period from the metrics as start-up transient ([`TrackingMetrics::window_start`]
//! says so). That transient is slow: Bryson's equal bounds (0.1 rad, 0.1 rad/s) put the LQR in
//! its cheap-control regime, where the finite closed-loop poles approach the zero of
//! `q + q̇` at `s = −√(Q_q/Q_q̇) = −1 rad/s`, so an initial error decays as `e^{−t}`.

mod diagnosis;
mod integration;
mod law;
mod recording;
mod schedule;

use diagnosis::diagnose;
use dynamics::Dynamics;
use integration::{Outcome, integrate};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use swim::gait::JointTrajectory;

use crate::actuator::ActuatorLimits;
use crate::computed_torque::{ComputedTorque, ComputedTorqueError};
use crate::feedforward::{DEFAULT_TABLE_SAMPLES, FeedforwardError};
use crate::lqr::JointErrorBounds;
use crate::plant::{LinearModel, PlantError, PlantKind};
use crate::stability::{Divergence, StepChoice};

pub use crate::stability::StepRule;

/// Default integration step, s (0.25 ms: 40 steps per 100 Hz controller sample).
pub const DEFAULT_STEP: f64 = 2.5e-4;

/// Default run length, s (the thesis's figures span 5 s).
pub const DEFAULT_DURATION: f64 = 5.0;

/// Default rate of the digital controller, Hz (the VCUUV's 100 Hz, thesis §3.6.1).
pub const DIGITAL_RATE: f64 = 100.0;

/// Default interval at which trace samples are recorded, s.
pub const DEFAULT_RECORD_INTERVAL: f64 = 2.5e-3;

/// Default resampling interval of continuous-time sensor noise, s.
pub const DEFAULT_NOISE_INTERVAL: f64 = 1e-3;

/// Default seed of the sensor-noise generator.
pub const DEFAULT_SEED: u64 = 1998;

/// docs/model.md §8.3's 1 % specification (thesis §3.6): 1 % of the caudal fin's maximum
/// angle of about 0.3 rad in mean |position error|, rad, on every joint over the run.
pub const SPEC_POSITION: f64 = 0.003;

/// docs/model.md §8.3's 1 % specification: 0.3 rad × 2π rad/s × 1 % in mean |velocity
/// error|, rad/s, on every joint over the run.
pub const SPEC_VELOCITY: f64 = 0.019;

/// A joint this far from its desired angle, rad (π: half a turn), is no longer tracked at all:
/// the run is stopped as diverged and its cause diagnosed. A stable loop's responses to the
/// scenarios' noise, disturbance (scaled to the vehicle, [`TorqueDisturbance::thesis_share`]),
/// model error and saturation stay far below it (the VCUUV's largest is 0.10 rad, under
/// saturation).
pub const RUNAWAY_ERROR: f64 = std::f64::consts::PI;

/// Points per gait period at which the nonlinear loop's Jacobian is evaluated for the step.
const JACOBIAN_POINTS: usize = 8;

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// A configuration value is out of range; names the field.
    #[error("simulation setting `{field}` = {value} is invalid: {requirement}")]
    InvalidSetting {
        /// The [`SimulationConfig`] field (dotted for nested ones).
        field: &'static str,
        /// The offending value.
        value: f64,
        /// What it must be.
        requirement: &'static str,
    },
    /// Plant, trajectory and actuator limits disagree on the number of joints.
    #[error(
        "the plant has {plant} joints, the trajectory {trajectory}, the actuator limits {limits}"
    )]
    JointMismatch {
        /// Joints of the plant.
        plant: usize,
        /// Joints of the trajectory.
        trajectory: usize,
        /// Number of actuator limits.
        limits: usize,
    },
    /// The disturbed joint does not exist.
    #[error("disturbance on joint {joint} but the vehicle has {joints} joints")]
    DisturbanceJoint {
        /// 1-based joint asked for.
        joint: usize,
        /// Joints available.
        joints: usize,
    },
    /// The controller's model could not be built.
    #[error("controller model: {0}")]
    Plant(#[from] PlantError),
    /// The controller could not be designed.
    #[error("{0}")]
    Controller(#[from] ComputedTorqueError),
    /// The desired trajectory or feedforward failed.
    #[error("{0}")]
    Feedforward(#[from] FeedforwardError),
    /// The state ran away (stopped being finite, or moved more than [`RUNAWAY_ERROR`] from
    /// the desired angles); `cause` says whether the closed loop or only its integration
    /// diverged.
    #[error("the run diverged at t = {time} s; {cause}")]
    Diverged {
        /// Time at which the run-away was detected, s.
        time: f64,
        /// Physical or numerical, and what to do about it.
        cause: Divergence,
    },
}

/// Uniform sensor noise (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorNoise {
    /// Peak position noise `a_q`, rad (noise uniform in `[−a_q, a_q]`).
    pub position: f64,
    /// Peak velocity noise `a_v`, rad/s.
    pub velocity: f64,
    /// Resampling interval of the continuous controller's noise, s (a digital controller
    /// draws one sample per controller sample instead).
    pub interval: f64,
    /// Seed of the `StdRng`.
    pub seed: u64,
}

impl SensorNoise {
    /// docs/model.md §8 scenario 2: 20 levels of a 12-bit converter over ±0.5 rad (20/4096 rad ≈
    /// 0.0049 rad, §4.1) and [`THESIS_VELOCITY_NOISE`] in rad/s (Fig. 3-17, §14.5).
    pub const QUANTIZATION_LEVELS: Self = Self {
        position: 20.0 / 4096.0,
        velocity: THESIS_VELOCITY_NOISE,
        interval: DEFAULT_NOISE_INTERVAL,
        seed: DEFAULT_SEED,
    };

    /// docs/model.md §8 scenario 3 (thesis Fig. 3-19): 0.02 rad and 0.2 rad/s.
    pub const INCREASED: Self = Self {
        position: 0.02,
        velocity: 0.2,
        interval: DEFAULT_NOISE_INTERVAL,
        seed: DEFAULT_SEED,
    };
}

/// Peak velocity noise of scenario 2, rad/s (docs/model.md §14.5): the middle of Fig. 3-17's
/// derivative effort band, 150 in·lbf, over the largest row sum of the thesis's printed
/// K_deriv, 11026 + 5938 + 1972 + 38 = 18974 in·lbf·s/rad (joint 1's): the noise bound at which
/// every velocity reading at its extreme gives that effort. 0.0079 rad/s.
pub const THESIS_VELOCITY_NOISE: f64 = 150.0 / 18974.0;

/// Length of the thesis's fin disturbance pulse, s (docs/model.md §14.5): a tenth of the 1 Hz
/// tail beat, the time the fin takes to sweep through a shed vortex.
pub const THESIS_DISTURBANCE_DURATION: f64 = 0.1;

/// The thesis's fin disturbance, 150 in·lbf, as a share of the VCUUV fin actuator's limit in the
/// thesis's table (131.0 in·lbf, [`crate::actuator::THESIS_U_MAX_IN_LBF`]): 1.145.
pub const THESIS_DISTURBANCE_SHARE: f64 = 150.0 / 131.0;

/// A torque pulse on one joint's plant input: `torque` added while
/// `onset ≤ t < onset + duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueDisturbance {
    /// 0-based joint index (3 = the VCUUV's caudal fin).
    pub joint: usize,
    /// Torque added from `onset` on, N·m.
    pub torque: f64,
    /// Onset time, s (a multiple of the integration step).
    pub onset: f64,
    /// How long the torque acts, s (> 0; a multiple of the integration step, or
    /// `f64::INFINITY` for a sustained step).
    pub duration: f64,
}

impl TorqueDisturbance {
    /// The thesis's 150 in·lbf on the caudal fin (joint 4 of the VCUUV), a pulse of
    /// [`THESIS_DISTURBANCE_DURATION`] from 2.5 s.
    pub fn thesis() -> Self {
        Self {
            joint: 3,
            torque: 150.0 * geometry::units::IN_LBF,
            onset: 2.5,
            duration: THESIS_DISTURBANCE_DURATION,
        }
    }

    /// Whether the torque acts at time `t`, s.
    #[must_use]
    pub fn acts_at(&self, t: f64) -> bool {
        t >= self.onset && t - self.onset < self.duration
    }

    /// The thesis's disturbance carried over to another vehicle: on `joint` (0-based, the
    /// caudal fin is the last), the same share [`THESIS_DISTURBANCE_SHARE`] of that joint's
    /// actuator limit `u_max` (N·m) as 150 in·lbf is of the VCUUV fin's 131.0 in·lbf, from
    /// 2.5 s for [`THESIS_DISTURBANCE_DURATION`]. For the VCUUV (computed limit 130.99 in·lbf)
    /// it is 149.99 in·lbf; for a servo robot whose fin servo gives 0.25 N·m it is 0.29 N·m
    /// instead of an absurd 16.9 N·m.
    pub fn thesis_share(joint: usize, u_max: f64) -> Self {
        Self {
            joint,
            torque: THESIS_DISTURBANCE_SHARE * u_max,
            onset: 2.5,
            duration: THESIS_DISTURBANCE_DURATION,
        }
    }
}

/// Uniform mid-tread quantizer of a position sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quantizer {
    /// Converter resolution, bits.
    pub bits: u32,
    /// Half range: the converter covers `[−range, range]`, rad; readings beyond are clipped.
    pub range: f64,
}

impl Quantizer {
    /// 12 bits over ±0.5 rad: one level is 1/4096 rad ≈ 0.000244 rad, the thesis's "1/2¹² =
    /// .000244 resolution" (§3.5), which implies a 1 rad span.
    pub const TWELVE_BIT: Self = Self {
        bits: 12,
        range: 0.5,
    };

    /// One quantization level, rad.
    pub fn level(&self) -> f64 {
        2.0 * self.range / f64::from(1u32 << self.bits.min(31))
    }

    /// The reading of angle `q` (rad): clipped to the range and rounded to the nearest level.
    pub fn quantize(&self, q: f64) -> f64 {
        let level = self.level();
        (q.clamp(-self.range, self.range) / level).round() * level
    }
}

/// When the control law is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerTiming {
    /// Continuous: at every RK4 stage, with the exact measured state (plus noise).
    Continuous,
    /// Digital, sampled at `rate` Hz with zero-order hold; velocity from differenced positions.
    Digital {
        /// Sample rate, Hz.
        rate: f64,
        /// Position quantization (`None`: ideal converter).
        quantizer: Option<Quantizer>,
    },
}

/// Where the controller's desired state and feedforward come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedforwardSource {
    /// Direct evaluation of the series.
    Direct,
    /// The periodic look-up table with this many samples per period.
    Table {
        /// Samples per period.
        samples: usize,
    },
}

/// Initial plant state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialState {
    /// At rest, `q = q̇ = 0`.
    Rest,
    /// On the desired trajectory, `q = q_d(0)`, `q̇ = q̇_d(0)`.
    Desired,
}

/// Everything that defines one closed-loop run.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationConfig {
    /// Plant dynamics.
    pub plant: PlantKind,
    /// Run length, s (a multiple of `step`).
    pub duration: f64,
    /// RK4 step with [`StepRule::Fixed`]; with [`StepRule::Stable`] the grid step that the
    /// simulator divides into as many equal parts as the closed loop needs. Every switching
    /// instant (record, noise, digital sample, disturbance onset, duration) is a multiple of
    /// it. s.
    pub step: f64,
    /// How the integration step follows from `step`.
    pub step_rule: StepRule,
    /// Continuous or digital controller.
    pub timing: ControllerTiming,
    /// Sensor noise, if any.
    pub noise: Option<SensorNoise>,
    /// Torque disturbance, if any.
    pub disturbance: Option<TorqueDisturbance>,
    /// Clamp the actuator torques at `±u_max`.
    pub saturation: bool,
    /// Factor on the controller model's `M`, `Ω`, `E` relative to the plant's.
    pub model_scale: f64,
    /// Feedforward source.
    pub feedforward: FeedforwardSource,
    /// Bryson bounds of the LQR gains.
    pub bounds: JointErrorBounds,
    /// Initial plant state.
    pub initial: InitialState,
    /// Start of the metrics window, s (default 0: the whole run; one gait period with
    /// [`SimulationConfig::from_rest`], excluding the start-up transient).
    pub metrics_start: f64,
    /// Interval between trace samples, s (a multiple of `step`).
    pub record_interval: f64,
    /// Interval between the samples the metrics average and maximise over, s (default
    /// [`DEFAULT_STEP`]: a 4 kHz logger). Fixed, so that a finer integration step changes
    /// the metrics only through its accuracy, not through where they are sampled: right after
    /// each noise sample the fast modes ring for ≈ 1/|λ_fast|, and a mean sampled at every
    /// step would move with the step by more than 1 %. When the step does not divide it, the
    /// metrics are sampled at every step.
    pub metrics_interval: f64,
}

impl SimulationConfig {
    /// Nominal settings: linear plant, continuous controller, no noise, disturbance or
    /// saturation, exact model, 256-sample table, 5 s, starting on the desired trajectory with
    /// metrics over the whole run ([`InitialState::Desired`]; see [`SimulationConfig::from_rest`]
    /// for the start-up from rest).
    pub fn nominal() -> Self {
        Self {
            plant: PlantKind::Linear,
            duration: DEFAULT_DURATION,
            step: DEFAULT_STEP,
            step_rule: StepRule::Stable,
            timing: ControllerTiming::Continuous,
            noise: None,
            disturbance: None,
            saturation: false,
            model_scale: 1.0,
            feedforward: FeedforwardSource::Table {
                samples: DEFAULT_TABLE_SAMPLES,
            },
            bounds: JointErrorBounds::THESIS,
            initial: InitialState::Desired,
            metrics_start: 0.0,
            record_interval: DEFAULT_RECORD_INTERVAL,
            metrics_interval: DEFAULT_STEP,
        }
    }

    /// The same run started from rest (`q = q̇ = 0`) with the first gait period (`period`, s)
    /// excluded from the metrics as start-up transient.
    pub fn from_rest(mut self, period: f64) -> Self {
        self.initial = InitialState::Rest;
        self.metrics_start = period;
        self
    }
}

/// The robustness scenarios of docs/model.md §8 and the thesis §3.6.1–3.6.2, plus the digital
/// controller the thesis could not simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scenario {
    /// 1. Nominal tracking (thesis Figs 3-8 to 3-11).
    Nominal,
    /// 2. Sensor noise of about 20 quantization levels plus 150 in·lbf on the caudal fin
    ///    (Figs 3-12 to 3-18).
    NoiseDisturbance,
    /// 3. Increased noise, 0.02 rad and 0.2 rad/s (Figs 3-19 to 3-21).
    HighNoise,
    /// 4a. Controller model 25 % over the plant's (Figs 3-22 to 3-24).
    ModelOver,
    /// 4b. Controller model 25 % under the plant's (Figs 3-25 to 3-27).
    ModelUnder,
    /// 5. Actuator saturation at `u_max` (for the VCUUV at 1.0 Hz the feedforward alone exceeds
    ///    the 700 psi limits, so the clamp is active).
    Saturation,
    /// The 100 Hz digital controller: zero-order hold, 12-bit quantization, differenced
    /// velocity (not simulated by the thesis), with saturation.
    Digital,
}

impl Scenario {
    /// All scenarios, in docs/model.md §8 order.
    pub const ALL: [Scenario; 7] = [
        Scenario::Nominal,
        Scenario::NoiseDisturbance,
        Scenario::HighNoise,
        Scenario::ModelOver,
        Scenario::ModelUnder,
        Scenario::Saturation,
        Scenario::Digital,
    ];

    /// The command-line name (`nominal`, `noise-disturbance`, …).
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Nominal => "nominal",
            Scenario::NoiseDisturbance => "noise-disturbance",
            Scenario::HighNoise => "high-noise",
            Scenario::ModelOver => "model-over",
            Scenario::ModelUnder => "model-under",
            Scenario::Saturation => "saturation",
            Scenario::Digital => "digital",
        }
    }

    /// The scenario called `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The scenario's settings on top of [`SimulationConfig::nominal`].
    pub fn config(self) -> SimulationConfig {
        let mut c = SimulationConfig::nominal();
        match self {
            Scenario::Nominal => {}
            Scenario::NoiseDisturbance => {
                c.noise = Some(SensorNoise::QUANTIZATION_LEVELS);
                c.disturbance = Some(TorqueDisturbance::thesis());
            }
            Scenario::HighNoise => c.noise = Some(SensorNoise::INCREASED),
            Scenario::ModelOver => c.model_scale = 1.25,
            Scenario::ModelUnder => c.model_scale = 0.75,
            Scenario::Saturation => c.saturation = true,
            Scenario::Digital => {
                c.timing = ControllerTiming::Digital {
                    rate: DIGITAL_RATE,
                    quantizer: Some(Quantizer::TWELVE_BIT),
                };
                c.saturation = true;
            }
        }
        c
    }
}

/// Per-joint tracking metrics over `[window_start, window_end]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingMetrics {
    /// Start of the window, s (> 0 means the start-up transient before it is excluded).
    pub window_start: f64,
    /// End of the window (the end of the run), s.
    pub window_end: f64,
    /// Mean `|q_d − q|`, rad.
    pub mean_pos_err: Vec<f64>,
    /// Max `|q_d − q|`, rad.
    pub max_pos_err: Vec<f64>,
    /// Mean `|q̇_d − q̇|`, rad/s.
    pub mean_vel_err: Vec<f64>,
    /// Max `|q̇_d − q̇|`, rad/s.
    pub max_vel_err: Vec<f64>,
    /// Peak applied actuator torque `|u|`, N·m.
    pub peak_effort: Vec<f64>,
}

impl TrackingMetrics {
    /// Whether every joint meets the 1 % specification (docs/model.md §8.3): mean |position
    /// error| ≤ [`SPEC_POSITION`] rad and mean |velocity error| ≤ [`SPEC_VELOCITY`] rad/s.
    #[must_use]
    pub fn meets_spec(&self) -> bool {
        self.mean_pos_err.iter().all(|&e| e <= SPEC_POSITION)
            && self.mean_vel_err.iter().all(|&e| e <= SPEC_VELOCITY)
    }
}

/// Time histories, sampled every [`SimulationConfig::record_interval`]; every signal is
/// row-major `samples × N` (sample `k`, joint `i` at `k·N + i`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// Number of joints N.
    pub joints: usize,
    /// Sample times, s.
    pub time: Vec<f64>,
    /// Plant joint angles `q`, rad.
    pub q: Vec<f64>,
    /// Plant joint rates `q̇`, rad/s.
    pub qd: Vec<f64>,
    /// Desired angles `q_d` (exact series), rad.
    pub q_desired: Vec<f64>,
    /// Desired rates `q̇_d` (exact series), rad/s.
    pub qd_desired: Vec<f64>,
    /// Applied actuator torque `u` (after saturation), N·m.
    pub effort: Vec<f64>,
    /// Feedforward torque `τ_ff`, N·m.
    pub feedforward: Vec<f64>,
    /// Proportional feedback `K_p (q_d − q_meas)`, N·m.
    pub proportional: Vec<f64>,
    /// Derivative feedback `K_d (q̇_d − q̇_meas)`, N·m.
    pub derivative: Vec<f64>,
    /// Position measurement error (noise plus quantization), rad.
    pub position_noise: Vec<f64>,
    /// Velocity measurement error (noise plus differencing error), rad/s.
    pub velocity_noise: Vec<f64>,
    /// Disturbance torque on the plant input, N·m.
    pub disturbance: Vec<f64>,
}

impl Trace {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Joint `joint` (0-based) of a row-major signal of this trace, as one series.
    pub fn column(&self, signal: &[f64], joint: usize) -> Vec<f64> {
        signal
            .iter()
            .skip(joint)
            .step_by(self.joints.max(1))
            .copied()
            .collect()
    }
}

/// The outcome of one run.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The controller that ran (gains designed on the controller's model).
    pub controller: ComputedTorque,
    /// Metrics over the window.
    pub metrics: TrackingMetrics,
    /// Recorded histories.
    pub trace: Trace,
    /// Per joint, the fraction of integration steps (whole run) at which the actuator torque
    /// was clamped at `±u_max`.
    pub saturated_fraction: Vec<f64>,
    /// The integration step used and why.
    pub step: StepChoice,
}

/// Pre-drawn noise: `count` samples of `[position noise (N); velocity noise (N)]`.
fn draw_noise(noise: &SensorNoise, joints: usize, count: usize) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(noise.seed);
    let draw = |a: f64, rng: &mut StdRng| {
        if a > 0.0 {
            rng.random_range(-a..=a)
        } else {
            0.0
        }
    };
    let mut out = Vec::with_capacity(count * 2 * joints);
    for _ in 0..count {
        for _ in 0..joints {
            out.push(draw(noise.position, &mut rng));
        }
        for _ in 0..joints {
            out.push(draw(noise.velocity, &mut rng));
        }
    }
    out
}

/// Runs the closed loop of `config` on `plant` (the generated dynamics of the vehicle) tracking
/// `trajectory`, with actuator limits `limits` (used for the LQR's Bryson weight `R` and, if
/// [`SimulationConfig::saturation`], for clamping).
///
/// # Errors
///
/// [`SimulationError::InvalidSetting`] for a bad setting, [`SimulationError::JointMismatch`],
/// [`SimulationError::DisturbanceJoint`], design failures, and
/// [`SimulationError::Diverged`] if the state runs away, with its physical or numerical cause.
pub fn simulate<D: Dynamics + ?Sized>(
    plant: &D,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
) -> Result<Simulation, SimulationError> {
    run(plant, None, trajectory, limits, config)
}

/// As [`simulate`], but with the controller (gains and feedforward) designed on `design`, the
/// linear model F the designer believes in (for instance that of a vehicle whose every mass,
/// inertia, centroid and added-mass moment is mis-estimated), while the loop runs on `plant`.
/// [`SimulationConfig::model_scale`] still multiplies `design`'s `M`, `Ω`, `E` (1 leaves it
/// as given).
///
/// # Errors
///
/// As [`simulate`]; a `design` with another joint count than `plant` is
/// [`SimulationError::JointMismatch`] (its `plant` field is the design's joint count).
pub fn simulate_designed_on<D: Dynamics + ?Sized>(
    plant: &D,
    design: &LinearModel,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
) -> Result<Simulation, SimulationError> {
    if design.joints() != plant.links() {
        return Err(SimulationError::JointMismatch {
            plant: design.joints(),
            trajectory: trajectory.joints(),
            limits: limits.joints(),
        });
    }
    run(plant, Some(design), trajectory, limits, config)
}

fn run<D: Dynamics + ?Sized>(
    plant: &D,
    design: Option<&LinearModel>,
    trajectory: &JointTrajectory,
    limits: &ActuatorLimits,
    config: &SimulationConfig,
) -> Result<Simulation, SimulationError> {
    match integrate(plant, design, trajectory, limits, config)? {
        Outcome::Completed(sim) => Ok(*sim),
        Outcome::RanAway(r) => {
            let cause = diagnose(plant, design, trajectory, limits, config, &r)?;
            Err(SimulationError::Diverged {
                time: r.time,
                cause,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability;
    use geometry::Vehicle;
    use integration::RunAway;
    use nalgebra::{Complex, DMatrix};

    /// The time and cause of a run that must diverge (a completed run panics with its
    /// metrics only: its trace would flood the output).
    fn diverged(result: Result<Simulation, SimulationError>) -> (f64, Divergence, String) {
        match result {
            Ok(sim) => panic!(
                "expected a divergence, the run completed: {:?}",
                sim.metrics
            ),
            Err(e @ SimulationError::Diverged { .. }) => {
                let text = e.to_string();
                let SimulationError::Diverged { time, cause } = e else {
                    unreachable!()
                };
                (time, cause, text)
            }
            Err(e) => panic!("expected a divergence, got: {e}"),
        }
    }

    /// docs/model.md §8's 1 % specification at 1.0 Hz: mean |position error| (rad).
    const SPEC_POSITION: f64 = 0.003;
    /// ... and mean |velocity error| (rad/s).
    const SPEC_VELOCITY: f64 = 0.019;

    fn setup() -> (JointTrajectory, ActuatorLimits) {
        let v = Vehicle::vcuuv_as_printed();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let limits = ActuatorLimits::from_hydraulics(v.hydraulics.as_ref().unwrap()).unwrap();
        (trajectory, limits)
    }

    fn run(config: &SimulationConfig) -> Simulation {
        let (trajectory, limits) = setup();
        simulate(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &limits,
            config,
        )
        .unwrap()
    }

    #[test]
    fn nominal_tracking_meets_the_one_percent_spec_on_both_plants() {
        // docs/model.md §8: mean |e_q| ≤ 0.003 rad and mean |e_v| ≤ 0.019 rad/s on every joint at
        // 1.0 Hz, over the whole 5 s run (started on the trajectory, nothing excluded).
        for plant in [PlantKind::Linear, PlantKind::Nonlinear] {
            let mut config = Scenario::Nominal.config();
            config.plant = plant;
            let sim = run(&config);
            let m = &sim.metrics;
            assert_eq!(m.window_start, 0.0);
            for i in 0..4 {
                assert!(
                    m.mean_pos_err[i] <= SPEC_POSITION,
                    "{plant:?} joint {i}: {m:?}"
                );
                assert!(
                    m.mean_vel_err[i] <= SPEC_VELOCITY,
                    "{plant:?} joint {i}: {m:?}"
                );
            }
            if plant == PlantKind::Linear {
                // On the exact linear plant with an exact model the error is only integration
                // and table error: the closed loop is driven by nothing else. 1e-7 rad is
                // 3e-5 of the spec (measured ≈ 1e-10).
                assert!(m.max_pos_err.iter().all(|&e| e < 1e-7), "{m:?}");
            }
        }
    }

    #[test]
    fn tracking_from_rest_decays_with_the_slow_lqr_pole() {
        // From rest the initial error q_d(0) decays through the LQR's slow poles (≈ −1 rad/s,
        // the cheap-control zero of Bryson's equal 0.1 rad / 0.1 rad/s bounds), so the first
        // cycle is excluded and the window says so; the error still present after it is of
        // the order of |q_d(0)|·e^{-1}.
        let mut config = Scenario::Nominal.config().from_rest(1.0);
        config.duration = 3.0;
        let sim = run(&config);
        assert_eq!(sim.metrics.window_start, 1.0);
        let poles = sim.controller.lqr().closed_loop_poles();
        assert!(
            (poles[0].re + 1.0).abs() < 0.01 && poles[0].im == 0.0,
            "{poles:?}"
        );
        // Errors at the end of the run shrink by e^{−2} ≈ 0.135 per 2 s relative to t = 1 s,
        // give or take the faster modes: check the decay between the recorded samples at 1 s
        // and 3 s is at least a factor 4.
        let tr = &sim.trace;
        let at = |t: f64| {
            let k = tr.time.iter().position(|&s| (s - t).abs() < 1e-9).unwrap();
            (0..4)
                .map(|i| (tr.q_desired[k * 4 + i] - tr.q[k * 4 + i]).abs())
                .fold(0.0, f64::max)
        };
        assert!(at(3.0) < at(1.0) / 4.0, "{} vs {}", at(3.0), at(1.0));
    }

    /// The eigenvalue of largest modulus of A − BK, A and B of `model`'s linear model F
    /// (`Dynamics::state_space`, row-major) and K the designed gain, computed here by
    /// nalgebra's eigenvalue routine, not by the step choice under test.
    fn fastest_closed_loop_pole(model: &dyn Dynamics, k: &nalgebra::DMatrix<f64>) -> Complex<f64> {
        let n = model.links();
        let (mut a, mut b) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * n]);
        model.state_space(&mut a, &mut b);
        let a = nalgebra::DMatrix::from_row_slice(2 * n, 2 * n, &a);
        let b = nalgebra::DMatrix::from_row_slice(2 * n, n, &b);
        (a - b * k)
            .complex_eigenvalues()
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()))
            .unwrap()
    }

    /// The VCUUV with its depth profile scaled by `factor` (0.385: model C peaks at the
    /// ±400 in·lbf of the thesis's Fig. 2-17, and the closed loop reaches −18191 rad/s), its
    /// generated run-time model, trajectory and limits.
    fn scaled_depth(
        factor: f64,
    ) -> (
        Box<dyn Dynamics + Send + Sync>,
        JointTrajectory,
        ActuatorLimits,
    ) {
        let mut v = Vehicle::vcuuv_as_printed();
        for s in &mut v.depth.s {
            *s *= factor;
        }
        let model = crate::plant::dynamics_for(&v).unwrap();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let limits = ActuatorLimits::of_vehicle(&v).unwrap();
        (model, trajectory, limits)
    }

    /// Runs `config` at its chosen step and at half of it; asserts every metric changes by
    /// less than 1 % (relative), or by less than `floor` absolute (rad, rad/s, N·m) where the
    /// metric is itself round-off (the exact linear nominal run).
    fn assert_halving_is_below_one_percent(
        model: &dyn Dynamics,
        trajectory: &JointTrajectory,
        limits: &ActuatorLimits,
        config: &SimulationConfig,
        floor: f64,
    ) -> StepChoice {
        let coarse = simulate(model, trajectory, limits, config).unwrap();
        let mut fine_config = config.clone();
        fine_config.step = coarse.step.step / 2.0;
        fine_config.step_rule = StepRule::Fixed;
        let fine = simulate(model, trajectory, limits, &fine_config).unwrap();
        let (a, b) = (&coarse.metrics, &fine.metrics);
        for (name, x, y) in [
            ("mean |e_q|", &a.mean_pos_err, &b.mean_pos_err),
            ("max |e_q|", &a.max_pos_err, &b.max_pos_err),
            ("mean |e_v|", &a.mean_vel_err, &b.mean_vel_err),
            ("max |e_v|", &a.max_vel_err, &b.max_vel_err),
            ("peak |u|", &a.peak_effort, &b.peak_effort),
        ] {
            for (u, v) in x.iter().zip(y) {
                assert!(
                    (u - v).abs() <= (0.01 * v.abs()).max(floor),
                    "{config:?}, {name}: {u} at {} vs {v} at half",
                    coarse.step.step
                );
            }
        }
        coarse.step
    }

    #[test]
    fn halving_the_step_changes_the_metrics_by_less_than_one_percent() {
        // Scenarios whose errors are physical (not round-off): the nonlinear plant, model
        // error, noise with and without the disturbance, saturation and the start from rest.
        // The nominal linear run's errors are ≈ 1e-10 rad, pure integration error, and are
        // checked on an absolute scale instead (1e-7: ≤ 5e-5 of the spec).
        let (trajectory, limits) = setup();
        let mut cases = Vec::new();
        let mut c = Scenario::Nominal.config();
        c.plant = PlantKind::Nonlinear;
        cases.push(c);
        for s in [
            Scenario::ModelOver,
            Scenario::NoiseDisturbance,
            Scenario::HighNoise,
            Scenario::Saturation,
        ] {
            cases.push(s.config());
        }
        cases.push(Scenario::Nominal.config().from_rest(1.0));
        for config in cases {
            let step = assert_halving_is_below_one_percent(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &limits,
                &config,
                0.0,
            );
            // The VCUUV's −6604 rad/s pole needs half the 0.25 ms grid with RK4; a linear loop
            // is integrated exactly at the grid step (the halved run is RK4 at 0.125 ms, so the
            // comparison is also one of the two integrators).
            let linear = config.plant == PlantKind::Linear && !config.saturation;
            let expected = if linear {
                (stability::Integrator::Exponential, 1, 2.5e-4)
            } else {
                (stability::Integrator::Rk4, 2, 1.25e-4)
            };
            assert_eq!(
                (step.method, step.divisions, step.step),
                expected,
                "{config:?}"
            );
        }
        assert_halving_is_below_one_percent(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &limits,
            &Scenario::Nominal.config(),
            1e-7,
        );
    }

    #[test]
    fn the_stiff_vehicle_gets_a_step_it_can_bear_and_halving_it_changes_little() {
        // Depth × 0.385: the fastest closed-loop pole is −18191 rad/s, so RK4 at the 0.25 ms
        // grid step would have h|λ| = 4.5, beyond its real boundary 2.785, and blow up at
        // t ≈ 0.08 s. RK4's chosen step is 0.25 ms / 4 = 62.5 µs (h|λ| = 1.14); the linear
        // loops are integrated exactly at the 0.25 ms grid step.
        let (model, trajectory, limits) = scaled_depth(0.385);
        let mut nonlinear = Scenario::Nominal.config();
        nonlinear.plant = PlantKind::Nonlinear;
        let sim = simulate(&model, &trajectory, &limits, &nonlinear).unwrap();
        assert_eq!(sim.step.divisions, 4);
        let fastest = sim.step.limiting.unwrap();
        assert!(
            (fastest.re + 18191.4).abs() < 1.0 && fastest.im == 0.0,
            "{fastest}"
        );
        // −18191.4 rad/s is the fastest eigenvalue of A − BK of this vehicle's model F,
        // recomputed here: the step is limited by the linear loop's pole.
        let independent = fastest_closed_loop_pole(&*model, sim.controller.lqr().gain());
        assert!(
            (independent.re + 18191.4).abs() < 0.05 && independent.im.abs() < 1e-6,
            "{independent}"
        );
        assert!((fastest - independent).norm() <= 1e-6 * independent.norm());
        assert!(sim.step.within_region());
        // Nominal tracking meets the 1 % spec on both plants.
        for plant in [PlantKind::Linear, PlantKind::Nonlinear] {
            let mut c = Scenario::Nominal.config();
            c.plant = plant;
            let m = simulate(&model, &trajectory, &limits, &c).unwrap().metrics;
            assert!(
                m.mean_pos_err.iter().all(|&e| e <= SPEC_POSITION)
                    && m.mean_vel_err.iter().all(|&e| e <= SPEC_VELOCITY),
                "{plant:?}: {m:?}"
            );
        }
        let mut cases = Vec::new();
        let mut c = Scenario::Nominal.config();
        c.plant = PlantKind::Nonlinear;
        cases.push(c);
        for s in [
            Scenario::NoiseDisturbance,
            Scenario::HighNoise,
            Scenario::ModelOver,
            Scenario::Saturation,
        ] {
            cases.push(s.config());
        }
        for config in cases {
            assert_halving_is_below_one_percent(&model, &trajectory, &limits, &config, 0.0);
        }
        assert_halving_is_below_one_percent(
            &model,
            &trajectory,
            &limits,
            &Scenario::Nominal.config(),
            1e-7,
        );
    }

    #[test]
    fn a_step_beyond_rk4s_region_is_reported_as_numerical() {
        // 0.5 ms against the VCUUV's −6604 rad/s: h|λ| = 3.3 > 2.785, for RK4 on the nonlinear
        // plant. The linear loop at the same step is integrated exactly and meets the spec.
        let (trajectory, limits) = setup();
        let mut c = Scenario::Nominal.config();
        c.step = 5e-4;
        c.step_rule = StepRule::Fixed;
        let linear = simulate(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &limits,
            &c,
        )
        .unwrap();
        assert_eq!(linear.step.method, stability::Integrator::Exponential);
        assert!(
            linear
                .metrics
                .mean_pos_err
                .iter()
                .all(|&e| e <= SPEC_POSITION)
        );
        c.plant = PlantKind::Nonlinear;
        let (time, cause, text) = diverged(simulate(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &limits,
            &c,
        ));
        assert!(!cause.is_physical(), "{cause}");
        let Divergence::StepBeyondRegion {
            step,
            eigenvalue,
            amplification,
            stable_step,
        } = cause
        else {
            panic!("{cause}")
        };
        assert_eq!(step, 5e-4);
        assert!((eigenvalue.re + 6604.4).abs() < 1.0, "{eigenvalue}");
        // −6604.4 rad/s is the fastest eigenvalue of the VCUUV's A − BK (model F, Bryson's LQR),
        // recomputed here; RK4's real boundary 2.7853 over it is the largest stable step.
        let independent = fastest_closed_loop_pole(
            &generated::vcuuv_as_printed::Model,
            linear.controller.lqr().gain(),
        );
        assert!(
            (independent.re + 6604.4).abs() < 0.05 && independent.im.abs() < 1e-6,
            "{independent}"
        );
        assert!((eigenvalue - independent).norm() <= 1e-6 * independent.norm());
        assert!(amplification > 1.0);
        assert!((stable_step * 6604.4 / stability::RK4_REAL_BOUNDARY - 1.0).abs() < 1e-4);
        // |R(−3.3)| = 1.95 per step: from 1e-10 rad to π within a few hundred steps.
        assert!(time < 0.5, "{time}");
        assert!(text.contains("numerical, not the closed loop"), "{text}");
        assert!(!text.contains("the closed loop diverged"), "{text}");
    }

    #[test]
    fn saturation_far_too_low_loses_control_physically() {
        // 0.01 N·m on every joint cannot hold the open-loop plant, unstable through the
        // Munk moment of E (+3.2 rad/s).
        let (trajectory, _) = setup();
        let tiny = ActuatorLimits::new(vec![0.01; 4]).unwrap();
        let (_, cause, text) = diverged(simulate(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &tiny,
            &Scenario::Saturation.config(),
        ));
        assert!(cause.is_physical());
        let Divergence::SaturationLostControl {
            ref clamped,
            open_loop,
        } = cause
        else {
            panic!("{cause}")
        };
        assert!(clamped.iter().all(|&c| c > 0.5), "{clamped:?}");
        assert!(open_loop.re > 3.0, "{open_loop}");
        assert!(text.contains("physical: saturation lost control"), "{text}");
    }

    #[test]
    fn the_100_hz_digital_loop_is_physically_unstable_and_says_why() {
        // The fastest poles −1778 and −6604 rad/s lie beyond π · 100 = 314 rad/s.
        let (trajectory, limits) = setup();
        let (_, cause, text) = diverged(simulate(
            &generated::vcuuv_as_printed::Model,
            &trajectory,
            &limits,
            &Scenario::Digital.config(),
        ));
        let Divergence::SampledUnstable {
            eigenvalue,
            rate,
            ref beyond_nyquist,
            stable_from,
        } = cause
        else {
            panic!("{cause}")
        };
        assert_eq!(rate, DIGITAL_RATE);
        assert!(eigenvalue.norm() > 1.0);
        assert!(beyond_nyquist.iter().any(|l| (l.re + 6604.4).abs() < 1.0));
        // The report's rate sweep meets the spec at 4 kHz with an ideal converter and
        // diverges at 2 kHz: the sampled loop's stability boundary lies between.
        let from = stable_from.unwrap();
        assert!((2000.0..4000.0).contains(&from), "{from}");
        assert!(
            text.contains("physical: the 100 Hz sampled loop is unstable"),
            "{text}"
        );
        assert!(text.contains("Nyquist"), "{text}");
    }

    #[test]
    fn an_unstable_loop_is_diagnosed_before_the_step() {
        // LQR gains with Bryson's weights keep the VCUUV stable even when designed on a
        // model 100× too light (K_p ≈ u_max/0.1 rad dwarfs the Munk stiffness), so no
        // scenario produces an unstable continuous loop; the diagnosis is checked on a
        // run-away record of a loop without feedback (K = 0: the open-loop plant, unstable at
        // +3.2 rad/s) and a step beyond RK4's region: the physical cause is named first.
        let (trajectory, limits) = setup();
        let plant_linear = LinearModel::from_dynamics(&generated::vcuuv_as_printed::Model).unwrap();
        let open = plant_linear.open_loop_poles().unwrap();
        let record = RunAway {
            time: 0.5,
            clamped: vec![0.0; 4],
            step: StepChoice::choose(1.0, StepRule::Fixed, &[Complex::new(-10.0, 0.0)]),
            plant_linear,
            gain: DMatrix::zeros(4, 8),
        };
        assert!(!record.step.within_region());
        let mut config = Scenario::Nominal.config();
        config.model_scale = 1.25;
        let cause = diagnose(
            &generated::vcuuv_as_printed::Model,
            None,
            &trajectory,
            &limits,
            &config,
            &record,
        )
        .unwrap();
        assert_eq!(
            cause,
            Divergence::Unstable {
                eigenvalue: open[0],
                model_error: true
            }
        );
        assert!(open[0].re > 3.0);
        assert!(
            cause
                .to_string()
                .starts_with("physical: the closed loop is unstable")
        );
    }

    #[test]
    fn seeded_runs_are_reproducible_and_seeds_matter() {
        let mut config = Scenario::HighNoise.config();
        config.duration = 1.0;
        let a = run(&config);
        let b = run(&config);
        assert_eq!(a.metrics, b.metrics);
        assert_eq!(a.trace, b.trace);
        config.noise.as_mut().unwrap().seed += 1;
        let c = run(&config);
        assert_ne!(a.metrics.mean_pos_err, c.metrics.mean_pos_err);
        // The recorded noise respects its peak bound (uniform in [−a, a]).
        let noise = config.noise.unwrap();
        assert!(
            a.trace
                .position_noise
                .iter()
                .all(|v| v.abs() <= noise.position)
        );
        assert!(
            a.trace
                .velocity_noise
                .iter()
                .all(|v| v.abs() <= noise.velocity)
        );
        assert!(
            a.trace
                .position_noise
                .iter()
                .any(|v| v.abs() > 0.5 * noise.position)
        );
    }

    #[test]
    fn saturation_clamps_every_applied_torque() {
        let (_, limits) = setup();
        let sim = run(&Scenario::Saturation.config());
        let n = 4;
        for (k, u) in sim.trace.effort.iter().enumerate() {
            assert!(u.abs() <= limits.u_max()[k % n] * (1.0 + 1e-15), "{u}");
        }
        for (p, l) in sim.metrics.peak_effort.iter().zip(limits.u_max()) {
            assert!(p <= l);
        }
        // The VCUUV's feedforward alone exceeds u_max at 1.0 Hz on joint 3 (≈ 151 N·m against
        // 18.5 N·m in the nominal run), so the clamp is active most of the time there.
        assert!(
            sim.saturated_fraction[2] > 0.5,
            "{:?}",
            sim.saturated_fraction
        );
        // Without saturation the same run exceeds the limits.
        let free = run(&Scenario::Nominal.config());
        assert!(free.metrics.peak_effort[2] > limits.u_max()[2]);
    }

    #[test]
    fn disturbance_acts_from_its_onset_for_its_duration_on_the_fin_only() {
        let mut config = Scenario::NoiseDisturbance.config();
        config.noise = None;
        config.duration = 3.0;
        let sim = run(&config);
        let d = TorqueDisturbance::thesis();
        let end = 2.5 + 0.1; // the thesis reading: 0.1 s from 2.5 s (docs/model.md §14.5)
        assert_eq!((d.onset, d.duration), (2.5, 0.1));
        for (k, &t) in sim.trace.time.iter().enumerate() {
            if (t - end).abs() < 1e-9 {
                continue; // the pulse's last instant: on either side of the step boundary
            }
            for i in 0..4 {
                let expected = if i == 3 && t >= d.onset && t < end {
                    d.torque
                } else {
                    0.0
                };
                assert_eq!(sim.trace.disturbance[k * 4 + i], expected, "t {t}");
            }
        }
        // Before the onset the run is the nominal one (errors at the nominal level).
        let k = sim.trace.time.iter().position(|&t| t >= 2.0).unwrap();
        let before = (0..k * 4)
            .map(|j| (sim.trace.q_desired[j] - sim.trace.q[j]).abs())
            .fold(0.0, f64::max);
        assert!(before < 1e-7, "{before}");
        assert!(sim.metrics.max_pos_err[3] > 1e-3);
    }

    #[test]
    fn quantizer_levels() {
        // 12 bits over ±0.5 rad: 1/4096 rad per level (thesis §3.5's ".000244").
        let q = Quantizer::TWELVE_BIT;
        assert_eq!(q.level(), 1.0 / 4096.0);
        assert_eq!(q.quantize(0.0), 0.0);
        assert_eq!(q.quantize(1.4 / 4096.0), 1.0 / 4096.0);
        assert_eq!(q.quantize(2.0), 0.5);
        assert_eq!(q.quantize(-2.0), -0.5);
    }

    #[test]
    fn bad_settings_are_rejected() {
        let (trajectory, limits) = setup();
        let mut c = Scenario::Nominal.config();
        c.step = 0.0;
        assert!(matches!(
            simulate(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &limits,
                &c
            ),
            Err(SimulationError::InvalidSetting { field: "step", .. })
        ));
        let mut c = Scenario::Digital.config();
        c.timing = ControllerTiming::Digital {
            rate: 3000.0,
            quantizer: None,
        };
        assert!(matches!(
            simulate(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &limits,
                &c
            ),
            Err(SimulationError::InvalidSetting { .. })
        ));
        let mut c = Scenario::Nominal.config();
        c.duration = 1.0001;
        assert!(
            simulate(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &limits,
                &c
            )
            .is_err()
        );
        let mut c = Scenario::NoiseDisturbance.config();
        c.disturbance.as_mut().unwrap().joint = 7;
        assert!(matches!(
            simulate(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &limits,
                &c
            ),
            Err(SimulationError::DisturbanceJoint {
                joint: 8,
                joints: 4
            })
        ));
        let three = ActuatorLimits::new(vec![1.0; 3]).unwrap();
        assert!(matches!(
            simulate(
                &generated::vcuuv_as_printed::Model,
                &trajectory,
                &three,
                &Scenario::Nominal.config()
            ),
            Err(SimulationError::JointMismatch { .. })
        ));
    }

    #[test]
    fn scenario_names_round_trip() {
        for s in Scenario::ALL {
            assert_eq!(Scenario::from_name(s.name()), Some(s));
        }
        assert_eq!(Scenario::from_name("bogus"), None);
    }
}
