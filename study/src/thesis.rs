//! Every number the thesis publishes that fishdyn computes, on the calibrated VCUUV and on
//! the as-printed one, side by side (docs/model.md §14): `fishdyn thesis` prints the table and
//! the report's thesis section shows it.
//!
//! [`PUBLISHED`] holds the thesis's numbers, each with its table, figure or equation and
//! whether it is in the calibration set (it fixed a value of the calibrated reading) or the
//! validation set (it did not). [`Readings::of`] computes fishdyn's counterparts for one
//! vehicle; [`table`] pairs them.

use crate::error::StudyError;
use crate::kinematics::samples;
use crate::torques::{self, A, B, C, CORIOLIS, D, E, F};
use crate::tracking::{RunSettings, scenario_config};
use control::plant::PlantKind;
use control::simulation::{self, Scenario, Simulation, THESIS_VELOCITY_NOISE};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use swim::gait::JointTrajectory;
use swim::lighthill::{ContinuousEbt, Quadrature};

/// What the thesis says of a number: a value with a relative tolerance, or a range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Published {
    /// A value, and the relative tolerance within which fishdyn's is taken to agree.
    Value {
        /// The thesis's value, in the number's unit.
        value: f64,
        /// Relative tolerance of the agreement (0.25 = ±25 %).
        tolerance: f64,
    },
    /// A closed range `[low, high]` in the number's unit.
    Range(f64, f64),
}

impl Published {
    /// Whether `x` agrees with the thesis: within the tolerance of the value, or in the range.
    #[must_use]
    pub fn holds(&self, x: f64) -> bool {
        match *self {
            Published::Value { value, tolerance } => (x - value).abs() <= tolerance * value.abs(),
            Published::Range(low, high) => x >= low && x <= high,
        }
    }
}

/// Which set a published number belongs to (docs/model.md §14.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// It fixed one value of the calibrated reading.
    Calibration,
    /// It fixed nothing: the calibrated vehicle is checked against it.
    Validation,
}

/// One number the thesis publishes.
#[derive(Debug, Clone, Copy)]
pub struct Number {
    /// Stable identifier (the JSON `id`).
    pub id: &'static str,
    /// Where the thesis publishes it: table, figure, equation or section.
    pub source: &'static str,
    /// What it is, in a few words.
    pub what: &'static str,
    /// The thesis's value or range.
    pub thesis: Published,
    /// Unit of the thesis's value and of fishdyn's.
    pub unit: &'static str,
    /// Calibration or validation.
    pub role: Role,
    /// The reading that gives fishdyn's value (a field of [`Readings`]).
    pub reading: fn(&Readings) -> f64,
}

/// The robustness scenarios the thesis scores against its 1 % specification (§3.6, §4.1):
/// nominal, noise plus disturbance, the model 25 % over and under, and saturation.
pub const SCORED: [Scenario; 5] = [
    Scenario::Nominal,
    Scenario::NoiseDisturbance,
    Scenario::ModelOver,
    Scenario::ModelUnder,
    Scenario::Saturation,
];

/// The thesis's Table 3.5 actuator limits, in·lbf (joints 1–4).
pub const TABLE_3_5_IN_LBF: [f64; 4] = [1265.0, 661.8, 163.6, 131.0];
/// Table C.2's maximum torques, in·lbf (hip, #2, #3, tail).
pub const TABLE_C_2_IN_LBF: [f64; 4] = [950.0, 500.0, 200.0, 150.0];
/// The largest row sum of |K_deriv| among the thesis's printed derivative gains (joint 1's row,
/// 11026 + 5938 + 1972 + 38), in·lbf·s/rad (§3.6).
pub const THESIS_K_DERIV_ROW_1_SUM: f64 = 11026.0 + 5938.0 + 1972.0 + 38.0;
/// Length of the closed-loop runs, s (the thesis's figures run 5 s).
pub const RUN_SECONDS: f64 = 5.0;

/// fishdyn's counterparts of the published numbers for one vehicle, in the units of
/// [`PUBLISHED`] (degrees, body lengths, in·lbf, rad, rad/s).
#[derive(Debug, Clone, PartialEq)]
pub struct Readings {
    /// Peak relative joint angles, degrees.
    pub joint_peak_deg: Vec<f64>,
    /// Peak-to-peak excursion of the linkage's tip, body lengths.
    pub tip_excursion: f64,
    /// Largest fin angle of attack, degrees.
    pub alpha_max_deg: f64,
    /// Strouhal number f·A_tip/U of the linkage's tip.
    pub strouhal: f64,
    /// Wavelength over body length.
    pub wavelength_body_lengths: f64,
    /// Peak |τ| per joint of each model block A, B, Coriolis, C, D, E, F (in the order of
    /// [`torques::MODELS`]), in·lbf.
    pub peak_in_lbf: Vec<Vec<f64>>,
    /// RMS of A − B at joint 1 over A's peak there.
    pub a_minus_b_share: f64,
    /// Actuator limits u_max per joint, in·lbf.
    pub u_max_in_lbf: Vec<f64>,
    /// LQR position gains K_p11 and K_pNN (the fin's), in·lbf/rad.
    pub k_p_first_last: [f64; 2],
    /// Per scored scenario ([`SCORED`]): mean |position error| (largest joint), rad; mean
    /// |velocity error| (largest joint), rad/s; max |position error|, rad; max |velocity
    /// error|, rad/s.
    pub scored: Vec<[f64; 4]>,
    /// Nominal run: peak applied effort per joint over its Table 3.5 limit.
    pub effort_share: Vec<f64>,
    /// Noise-plus-disturbance run: peak proportional and derivative efforts (largest joint),
    /// in·lbf.
    pub feedback_peaks_in_lbf: [f64; 2],
}

/// Samples per second of the model comparison (the `compare` command's default).
pub const COMPARISON_RATE: f64 = 200.0;

/// Converts N·m to in·lbf.
fn in_lbf(x: f64) -> f64 {
    x / IN_LBF
}

fn max(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
}

impl Readings {
    /// Computes every reading for `vehicle` (the gait, the model comparison of two periods at
    /// 200 samples/s, the LQR gains, and the five scored scenarios on the linear plant).
    ///
    /// # Errors
    /// [`StudyError::NotFourLinks`] for a chain other than the thesis's four links; any error
    /// of the analyses it runs (a vehicle without actuator limits, a gait the chord fit
    /// rejects, a failed design).
    pub fn of(vehicle: &Vehicle) -> Result<Readings, StudyError> {
        if vehicle.links.len() != 4 {
            return Err(StudyError::NotFourLinks {
                links: vehicle.links.len(),
            });
        }
        let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
        let gait = &vehicle.gait;
        let tip_excursion = trajectory.tip_excursion();
        let model = crate::vehicle::model(vehicle)?;
        let ebt = ContinuousEbt::from_vehicle(vehicle, Quadrature::default())?;
        let times = samples(trajectory.period(), 2.0, COMPARISON_RATE);
        let histories = torques::evaluate(&*model, &trajectory, &ebt, &times)?;
        let peak_in_lbf: Vec<Vec<f64>> = (0..torques::MODELS.len())
            .map(|m| histories.peak(m).into_iter().map(in_lbf).collect())
            .collect();
        let a_minus_b_share =
            histories.rms_difference(A, B)[0] / histories.peak(A)[0].max(f64::MIN_POSITIVE);
        let (linear_evaluator, _) = crate::design::linear_model(vehicle)?;
        let u = crate::design::limits(vehicle)?;
        let run = |s: Scenario| -> Result<Simulation, StudyError> {
            let config = scenario_config(
                &trajectory,
                &u,
                s,
                &RunSettings {
                    seconds: RUN_SECONDS,
                    ..RunSettings::on(PlantKind::Linear)
                },
            );
            Ok(simulation::simulate(
                &linear_evaluator,
                &trajectory,
                &u,
                &config,
            )?)
        };
        let mut scored = Vec::with_capacity(SCORED.len());
        let mut nominal = None;
        let mut disturbed = None;
        for s in SCORED {
            let sim = run(s)?;
            let m = &sim.metrics;
            scored.push([
                max(&m.mean_pos_err),
                max(&m.mean_vel_err),
                max(&m.max_pos_err),
                max(&m.max_vel_err),
            ]);
            match s {
                Scenario::Nominal => nominal = Some(sim),
                Scenario::NoiseDisturbance => disturbed = Some(sim),
                _ => {}
            }
        }
        let (Some(nominal), Some(disturbed)) = (nominal, disturbed) else {
            return Err(StudyError::RunStopped(
                "the scored scenarios lack a nominal or disturbed run",
            ));
        };
        let n = trajectory.joints();
        let effort_share = nominal
            .metrics
            .peak_effort
            .iter()
            .zip(u.u_max())
            .map(|(p, l)| p / l)
            .collect();
        let kp = nominal.controller.position_gain();
        Ok(Readings {
            joint_peak_deg: trajectory
                .amplitudes()
                .iter()
                .map(|a| a.to_degrees())
                .collect(),
            tip_excursion,
            alpha_max_deg: trajectory.max_angle_of_attack().to_degrees(),
            strouhal: gait.frequency * tip_excursion * gait.body_length / gait.speed,
            wavelength_body_lengths: gait.wavelength / gait.body_length,
            peak_in_lbf,
            a_minus_b_share,
            u_max_in_lbf: u.u_max().iter().map(|x| in_lbf(*x)).collect(),
            k_p_first_last: [in_lbf(kp[(0, 0)]), in_lbf(kp[(n - 1, n - 1)])],
            scored,
            effort_share,
            feedback_peaks_in_lbf: [
                in_lbf(max(&disturbed.trace.proportional)),
                in_lbf(max(&disturbed.trace.derivative)),
            ],
        })
    }
}

/// `SCORED` index of a scenario.
const fn scored(s: Scenario) -> usize {
    match s {
        Scenario::Nominal => 0,
        Scenario::NoiseDisturbance => 1,
        Scenario::ModelOver => 2,
        Scenario::ModelUnder => 3,
        _ => 4,
    }
}

macro_rules! number {
    ($id:literal, $source:literal, $what:literal, $thesis:expr, $unit:literal, $role:ident, $r:expr) => {
        Number {
            id: $id,
            source: $source,
            what: $what,
            thesis: $thesis,
            unit: $unit,
            role: Role::$role,
            reading: $r,
        }
    };
}

const fn range(low: f64, high: f64) -> Published {
    Published::Range(low, high)
}

const fn value(value: f64, tolerance: f64) -> Published {
    Published::Value { value, tolerance }
}

/// The 1 % specification on the mean position error, rad (§3.6: 0.3 rad × 1 %).
const SPEC_Q: f64 = 0.003;
/// The 1 % specification on the mean velocity error, rad/s (§3.6: 0.3 × 27 × 1 % ≈ 0.019).
const SPEC_QD: f64 = 0.019;

/// Every number the thesis publishes that fishdyn computes (docs/model.md §14.1, §14.8).
///
/// Ranges read off a figure's axis take MATLAB's automatic limits: an axis to ±400 with ticks
/// every 100 holds data peaking in (300, 400]. "On the order of" is read as within a factor of
/// three; "about" as ±20 %; a gain as ±25 %; Table C.2, a feasibility study's estimates, as
/// within a factor of two.
pub const PUBLISHED: &[Number] = &[
    number!(
        "fig2_14_joint1",
        "Fig. 2-14, §2.5",
        "peak relative angle, joint 1",
        range(7.0, 10.0),
        "deg",
        Calibration,
        |r| r.joint_peak_deg[0]
    ),
    number!(
        "fig2_14_joint2",
        "Fig. 2-14, §2.5",
        "peak relative angle, joint 2",
        range(7.0, 10.0),
        "deg",
        Calibration,
        |r| r.joint_peak_deg[1]
    ),
    number!(
        "fig2_14_joint3",
        "Fig. 2-14, §2.5",
        "peak relative angle, joint 3",
        range(7.0, 10.0),
        "deg",
        Calibration,
        |r| r.joint_peak_deg[2]
    ),
    number!(
        "fig2_14_fin",
        "Fig. 2-14, §2.5",
        "peak relative angle, caudal fin (\"16°\")",
        range(15.5, 16.5),
        "deg",
        Calibration,
        |r| r.joint_peak_deg[3]
    ),
    number!(
        "table2_1_tip_excursion",
        "Table 2.1",
        "peak-to-peak tip amplitude",
        value(0.115, 0.05),
        "body lengths",
        Validation,
        |r| r.tip_excursion
    ),
    number!(
        "table2_1_alpha_max",
        "Table 2.1",
        "maximum fin angle of attack",
        value(16.2, 0.10),
        "deg",
        Validation,
        |r| r.alpha_max_deg
    ),
    number!(
        "table2_1_strouhal",
        "Table 2.1",
        "Strouhal number f A_tip / U",
        value(0.156, 0.10),
        "",
        Validation,
        |r| r.strouhal
    ),
    number!(
        "table2_1_wavelength",
        "Table 2.1, §2.3",
        "wavelength over body length",
        value(1.27, 0.05),
        "body lengths",
        Validation,
        |r| r.wavelength_body_lengths
    ),
    number!(
        "fig2_15_A_joint1",
        "Fig. 2-15 (top)",
        "model A peak, joint 1",
        range(150.0, 200.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[A][0]
    ),
    number!(
        "fig2_15_B_joint1",
        "Fig. 2-15 (bottom)",
        "model B peak, joint 1",
        range(150.0, 200.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[B][0]
    ),
    number!(
        "fig2_15_A_vs_B",
        "Fig. 2-15, §2.5",
        "\"no detectable difference\": RMS(A − B) over A's peak, joint 1",
        range(0.0, 0.02),
        "",
        Validation,
        |r| r.a_minus_b_share
    ),
    number!(
        "fig2_16_coriolis",
        "Fig. 2-16, §2.5",
        "Coriolis peak over model B's, joint 1 (\"how small\")",
        range(0.0, 0.05),
        "",
        Validation,
        |r| r.peak_in_lbf[CORIOLIS][0] / r.peak_in_lbf[B][0]
    ),
    number!(
        "fig2_17_C_joint1",
        "Fig. 2-17 (top)",
        "model C peak, joint 1",
        range(300.0, 400.0),
        "in*lbf",
        Calibration,
        |r| r.peak_in_lbf[C][0]
    ),
    number!(
        "fig2_17_D_joint1",
        "Fig. 2-17 (bottom)",
        "model D peak, joint 1",
        range(300.0, 400.0),
        "in*lbf",
        Calibration,
        |r| r.peak_in_lbf[D][0]
    ),
    number!(
        "fig2_17_C_joints_2_4",
        "Fig. 2-17 (top)",
        "model C peak, joints 2 to N, within the axis",
        range(0.0, 400.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[C][1..]
            .iter()
            .fold(0.0, |m: f64, v| m.max(*v))
    ),
    number!(
        "fig2_18_E_joint1",
        "Fig. 2-18 (top)",
        "model E peak, joint 1, within the axis",
        range(0.0, 500.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[E][0]
    ),
    number!(
        "fig2_18_F_joint1",
        "Fig. 2-18 (bottom)",
        "model F peak, joint 1, within the axis",
        range(0.0, 500.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[F][0]
    ),
    number!(
        "fig3_8_link1",
        "Figs. 3-8, 3-14",
        "link 1 position amplitude (axis ±0.15)",
        range(0.10, 0.15),
        "rad",
        Validation,
        |r| r.joint_peak_deg[0].to_radians()
    ),
    number!(
        "fig3_8_link2",
        "Figs. 3-8, 3-14",
        "link 2 position amplitude (axis ±0.2)",
        range(0.15, 0.20),
        "rad",
        Validation,
        |r| r.joint_peak_deg[1].to_radians()
    ),
    number!(
        "fig3_8_link4",
        "Figs. 3-8, 3-14",
        "link 4 position amplitude (axis ±0.3)",
        range(0.20, 0.30),
        "rad",
        Validation,
        |r| r.joint_peak_deg[3].to_radians()
    ),
    number!(
        "table3_5_u_max_1",
        "Table 3.5",
        "actuator limit, joint 1",
        value(1265.0, 0.01),
        "in*lbf",
        Validation,
        |r| r.u_max_in_lbf[0]
    ),
    number!(
        "table3_5_u_max_2",
        "Table 3.5",
        "actuator limit, joint 2",
        value(661.8, 0.01),
        "in*lbf",
        Validation,
        |r| r.u_max_in_lbf[1]
    ),
    number!(
        "table3_5_u_max_3",
        "Table 3.5",
        "actuator limit, joint 3",
        value(163.6, 0.01),
        "in*lbf",
        Validation,
        |r| r.u_max_in_lbf[2]
    ),
    number!(
        "table3_5_u_max_4",
        "Table 3.5",
        "actuator limit, joint 4",
        value(131.0, 0.01),
        "in*lbf",
        Validation,
        |r| r.u_max_in_lbf[3]
    ),
    number!(
        "table3_5_margin_1",
        "§3.6, Table 3.5",
        "nominal peak effort over the limit, joint 1 (\"fall easily within\")",
        range(0.0, 1.0),
        "",
        Validation,
        |r| r.effort_share[0]
    ),
    number!(
        "table3_5_margin_2",
        "§3.6, Table 3.5",
        "nominal peak effort over the limit, joint 2",
        range(0.0, 1.0),
        "",
        Validation,
        |r| r.effort_share[1]
    ),
    number!(
        "table3_5_margin_3",
        "§3.6, Table 3.5",
        "nominal peak effort over the limit, joint 3",
        range(0.0, 1.0),
        "",
        Validation,
        |r| r.effort_share[2]
    ),
    number!(
        "table3_5_margin_4",
        "§3.6, Table 3.5",
        "nominal peak effort over the limit, joint 4",
        range(0.0, 1.0),
        "",
        Validation,
        |r| r.effort_share[3]
    ),
    number!(
        "k_p11",
        "§3.6 (printed gains)",
        "LQR position gain K_p11",
        value(11591.0, 0.25),
        "in*lbf/rad",
        Validation,
        |r| r.k_p_first_last[0]
    ),
    number!(
        "k_p44",
        "§3.6 (printed gains)",
        "LQR position gain K_p44",
        value(1519.0, 0.25),
        "in*lbf/rad",
        Validation,
        |r| r.k_p_first_last[1]
    ),
    number!(
        "nominal_mean_q",
        "§3.6, Fig. 3-10",
        "nominal mean position error (1 % spec)",
        range(0.0, SPEC_Q),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::Nominal)][0]
    ),
    number!(
        "nominal_mean_qd",
        "§3.6, Fig. 3-10",
        "nominal mean velocity error (1 % spec)",
        range(0.0, SPEC_QD),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::Nominal)][1]
    ),
    number!(
        "disturbance_mean_q",
        "§3.6.1, §4.1, Fig. 3-16",
        "noise + disturbance mean position error (1 % spec)",
        range(0.0, SPEC_Q),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::NoiseDisturbance)][0]
    ),
    number!(
        "disturbance_mean_qd",
        "§3.6.1, §4.1, Fig. 3-16",
        "noise + disturbance mean velocity error (1 % spec)",
        range(0.0, SPEC_QD),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::NoiseDisturbance)][1]
    ),
    number!(
        "disturbance_max_q",
        "§3.6.1",
        "noise + disturbance position error \"on the order of .006\"",
        range(0.002, 0.018),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::NoiseDisturbance)][2]
    ),
    number!(
        "disturbance_max_qd",
        "§3.6.1",
        "noise + disturbance velocity error \"on the order of .13\"",
        range(0.043, 0.39),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::NoiseDisturbance)][3]
    ),
    number!(
        "fig3_17_proportional",
        "Fig. 3-17 (top)",
        "peak proportional effort (axis ±50)",
        range(0.0, 50.0),
        "in*lbf",
        Validation,
        |r| r.feedback_peaks_in_lbf[0]
    ),
    number!(
        "fig3_17_derivative_bound",
        "Fig. 3-17 (bottom), §3.6",
        "velocity-noise effort bound a_v·Σ|K_deriv,1j| with the printed gains (±100–200)",
        range(100.0, 200.0),
        "in*lbf",
        Calibration,
        |_| THESIS_VELOCITY_NOISE * THESIS_K_DERIV_ROW_1_SUM
    ),
    number!(
        "fig3_17_derivative",
        "Fig. 3-17 (bottom)",
        "peak derivative effort of the run (±100–200)",
        range(100.0, 200.0),
        "in*lbf",
        Validation,
        |r| r.feedback_peaks_in_lbf[1]
    ),
    number!(
        "model_over_mean_q",
        "§3.6.2, Fig. 3-24",
        "model 25 % over: mean position error (1 % spec)",
        range(0.0, SPEC_Q),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::ModelOver)][0]
    ),
    number!(
        "model_over_mean_qd",
        "§3.6.2, Fig. 3-24",
        "model 25 % over: mean velocity error (1 % spec)",
        range(0.0, SPEC_QD),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::ModelOver)][1]
    ),
    number!(
        "model_under_mean_q",
        "§3.6.2, Fig. 3-27",
        "model 25 % under: mean position error (1 % spec)",
        range(0.0, SPEC_Q),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::ModelUnder)][0]
    ),
    number!(
        "model_under_mean_qd",
        "§3.6.2, Fig. 3-27",
        "model 25 % under: mean velocity error (1 % spec)",
        range(0.0, SPEC_QD),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::ModelUnder)][1]
    ),
    number!(
        "saturation_mean_q",
        "§3.6, §4.2",
        "with saturation: mean position error (1 % spec)",
        range(0.0, SPEC_Q),
        "rad",
        Validation,
        |r| r.scored[scored(Scenario::Saturation)][0]
    ),
    number!(
        "saturation_mean_qd",
        "§3.6, §4.2",
        "with saturation: mean velocity error (1 % spec)",
        range(0.0, SPEC_QD),
        "rad/s",
        Validation,
        |r| r.scored[scored(Scenario::Saturation)][1]
    ),
    number!(
        "table_c2_joint1",
        "Table C.2 (at 1 Hz)",
        "peak total torque (model E), hip",
        range(475.0, 1900.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[E][0]
    ),
    number!(
        "table_c2_joint2",
        "Table C.2 (at 1 Hz)",
        "peak total torque (model E), joint 2",
        range(250.0, 1000.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[E][1]
    ),
    number!(
        "table_c2_joint3",
        "Table C.2 (at 1 Hz)",
        "peak total torque (model E), joint 3",
        range(100.0, 400.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[E][2]
    ),
    number!(
        "table_c2_joint4",
        "Table C.2 (at 1 Hz)",
        "peak total torque (model E), tail",
        range(75.0, 300.0),
        "in*lbf",
        Validation,
        |r| r.peak_in_lbf[E][3]
    ),
];

/// One row of the side-by-side table: a published number and fishdyn's two readings.
#[derive(Debug, Clone)]
pub struct Row {
    /// The published number.
    pub number: Number,
    /// fishdyn's value on the calibrated vehicle.
    pub fishdyn: f64,
    /// fishdyn's value on the as-printed vehicle.
    pub as_printed: f64,
    /// Whether the calibrated value agrees with the thesis.
    pub holds: bool,
}

/// The side-by-side table of [`PUBLISHED`] for the calibrated and the as-printed readings.
#[must_use]
pub fn table(calibrated: &Readings, as_printed: &Readings) -> Vec<Row> {
    PUBLISHED
        .iter()
        .map(|n| {
            let fishdyn = (n.reading)(calibrated);
            Row {
                number: *n,
                fishdyn,
                as_printed: (n.reading)(as_printed),
                holds: n.thesis.holds(fishdyn),
            }
        })
        .collect()
}

/// The robustness of the five scored scenarios at one added-mass coefficient.
#[derive(Debug, Clone, PartialEq)]
pub struct BandPoint {
    /// The added-mass coefficient C_a.
    pub added_mass_coefficient: f64,
    /// Per scored scenario: (mean position error, mean velocity error) of the worst joint and
    /// whether both meet the 1 % specification.
    pub scenarios: Vec<(Scenario, f64, f64, bool)>,
    /// Nominal run: peak effort per joint over its limit.
    pub effort_share: Vec<f64>,
}

/// The ends and the middle of the added-mass band that Fig. 2-17 allows (docs/model.md §14.3).
pub const ADDED_MASS_BAND: [f64; 3] = [0.1153, 0.134, 0.1526];

/// The scored scenarios run on `vehicle` with its added-mass coefficient replaced by each of
/// `coefficients` (the controller is redesigned on each, as a designer would).
///
/// # Errors
/// As [`Readings::of`].
pub fn band(vehicle: &Vehicle, coefficients: &[f64]) -> Result<Vec<BandPoint>, StudyError> {
    coefficients
        .iter()
        .map(|&c| {
            let mut v = vehicle.clone();
            v.added_mass_coefficient = c;
            let r = Readings::of(&v)?;
            Ok(BandPoint {
                added_mass_coefficient: c,
                scenarios: SCORED
                    .iter()
                    .zip(&r.scored)
                    .map(|(s, m)| (*s, m[0], m[1], m[0] <= SPEC_Q && m[1] <= SPEC_QD))
                    .collect(),
                effort_share: r.effort_share,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_holds_is_a_range_or_a_tolerance() {
        assert!(range(7.0, 10.0).holds(7.0) && range(7.0, 10.0).holds(10.0));
        assert!(!range(7.0, 10.0).holds(6.99) && !range(7.0, 10.0).holds(10.01));
        assert!(value(100.0, 0.25).holds(125.0) && !value(100.0, 0.25).holds(125.1));
        assert!(value(100.0, 0.25).holds(75.0) && !value(100.0, 0.25).holds(74.9));
    }

    #[test]
    fn ids_are_unique_and_at_least_thirty() {
        let mut ids: Vec<_> = PUBLISHED.iter().map(|n| n.id).collect();
        assert!(ids.len() >= 30, "{}", ids.len());
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), PUBLISHED.len());
    }
}
