//! The VCUUV at the thesis's own load scale (docs/model.md §12.10): the scale of the
//! hydrodynamic load that the thesis's only torque data support, fitted with
//! [`ident::load_scale`], and the vehicle whose depth profile carries it.
//!
//! The data: Table C.2's maximum torques at 0.5 Hz (950, 500, 200, 150 in·lbf, the inputs of
//! the Appendix C study, [`hydraulics::study::AppendixC::thesis`]), and the ±400 in·lbf scale
//! of Fig. 2-17 (models C and D at the gait's 1.0 Hz). The report's section 9 runs the
//! robustness scenarios at both scales beside the estimated vehicle's.

use crate::StudyError;
use crate::tracking::{RunSettings, SPEC_POSITION, SPEC_VELOCITY, scenario_config};
use control::actuator::ActuatorLimits;
use control::plant::PlantKind;
use control::simulation::{self, Scenario, SimulationError};
use geometry::Vehicle;
use geometry::units::IN_LBF;
use hydraulics::study::AppendixC;
use ident::load_scale::{self, LoadScaleFit};
use swim::gait::JointTrajectory;

/// The scale of the thesis's Fig. 2-17 (models C and D along the 1.0 Hz gait), ±in·lbf.
pub const FIG_2_17_SCALE_IN_LBF: f64 = 400.0;
/// Samples per gait period of the torques the scales are fitted to.
pub const SAMPLES_PER_PERIOD: usize = 400;

/// Joint torques of model D along one period of a gait, split into the rigid chain's and the
/// discrete elongated-body load's, row-major `samples × joints`, N·m.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitTorques {
    /// H(q) q̈ + c(q, q̇), N·m.
    pub rigid: Vec<f64>,
    /// Λ q̈ + Ω q̇ + E q, N·m.
    pub hydro: Vec<f64>,
    /// Joints.
    pub joints: usize,
    /// Tail-beat frequency, Hz.
    pub frequency: f64,
    /// Forward speed U, m/s.
    pub speed: f64,
}

/// The torques of `vehicle`'s gait run at `frequency` Hz with the speed scaled with it,
/// U f / f_gait: the gait's shape, and so its ratio of speed to wave speed, kept
/// (docs/model.md §12.10). Every term then scales as f², so the peaks do too.
pub fn gait_torques(vehicle: &Vehicle, frequency: f64) -> Result<GaitTorques, StudyError> {
    let mut v = vehicle.clone();
    v.gait.speed = vehicle.gait.speed * frequency / vehicle.gait.frequency;
    v.gait.frequency = frequency;
    let model = crate::vehicle::model(&v)?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let n = v.links.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut rigid, mut total) = (vec![0.0; n], vec![0.0; n]);
    let mut out = GaitTorques {
        rigid: Vec::with_capacity(n * SAMPLES_PER_PERIOD),
        hydro: Vec::with_capacity(n * SAMPLES_PER_PERIOD),
        joints: n,
        frequency,
        speed: v.gait.speed,
    };
    let period = trajectory.period();
    for s in 0..SAMPLES_PER_PERIOD {
        let t = period * s as f64 / SAMPLES_PER_PERIOD as f64;
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd)?;
        dynamics::Dynamics::inverse_dynamics(&*model, &q, &qd, &qdd, &mut rigid);
        dynamics::Dynamics::inverse_dynamics_hydro(&*model, &q, &qd, &qdd, &mut total);
        out.rigid.extend_from_slice(&rigid);
        out.hydro
            .extend(total.iter().zip(&rigid).map(|(t, r)| t - r));
    }
    Ok(out)
}

/// The two readings of the thesis's load scale.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisScale {
    /// Table C.2's maximum torques, N·m per joint.
    pub table_c2_targets: Vec<f64>,
    /// Table C.2's tail-beat frequency, Hz.
    pub table_c2_frequency: f64,
    /// The estimated vehicle's peak torques at that frequency, N·m per joint (scale 1).
    pub table_c2_estimated: Vec<f64>,
    /// The scale on every added-mass moment fitted to Table C.2 (relative least squares).
    pub table_c2: LoadScaleFit,
    /// The estimated vehicle's largest model-D load along its gait, N·m (scale 1).
    pub figure_2_17_estimated: f64,
    /// The scale that brings that largest load to Fig. 2-17's ±400 in·lbf (model D is linear
    /// in the moments, so this is exact).
    pub figure_2_17: f64,
}

/// Fits both scales on `vehicle` (four joints, as Table C.2 has).
///
/// # Errors
///
/// [`StudyError::TableC2`] when the chain does not have four joints; the model's or the fit's
/// error otherwise.
pub fn fit(vehicle: &Vehicle) -> Result<ThesisScale, StudyError> {
    let n = vehicle.links.len();
    let amplitudes = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?
        .amplitudes()
        .to_vec();
    let study = AppendixC::thesis(&amplitudes)
        .map_err(|source| StudyError::TableC2 { joints: n, source })?;
    let at_c2 = gait_torques(vehicle, study.frequency)?;
    let table_c2 = load_scale::fit(&at_c2.rigid, &at_c2.hydro, n, &study.max_torques)?;
    let at_gait = gait_torques(vehicle, vehicle.gait.frequency)?;
    let zero = vec![0.0; at_gait.hydro.len()];
    let figure_2_17_estimated = load_scale::peaks(&zero, &at_gait.hydro, n, 1.0)
        .into_iter()
        .fold(0.0, f64::max);
    Ok(ThesisScale {
        table_c2_estimated: load_scale::peaks(&at_c2.rigid, &at_c2.hydro, n, 1.0),
        table_c2_targets: study.max_torques.clone(),
        table_c2_frequency: study.frequency,
        table_c2,
        figure_2_17: FIG_2_17_SCALE_IN_LBF * IN_LBF / figure_2_17_estimated,
        figure_2_17_estimated,
    })
}

/// `vehicle` with every added-mass moment × `scale`: every depth of its profile × √scale
/// (m_a = (π/4) ρ s², docs/model.md §5.1), and stated `added_mass` moments × `scale`; named
/// `name`.
#[must_use]
pub fn scaled(vehicle: &Vehicle, scale: f64, name: &str) -> Vehicle {
    let mut v = vehicle.clone();
    v.name = name.to_owned();
    for s in &mut v.depth.s {
        *s *= scale.sqrt();
    }
    if let Some(moments) = v.added_mass.as_mut() {
        for m in moments.iter_mut() {
            *m = dynamics::Moments::from_array(m.to_array().map(|x| x * scale));
        }
    }
    v
}

/// The scenarios compared, with the thesis's claim each is held to.
pub const SCENARIOS: [(Scenario, &str); 6] = [
    (Scenario::Nominal, "nominal"),
    (Scenario::NoiseDisturbance, "noise + fin disturbance"),
    (Scenario::ModelOver, "model +25 %"),
    (Scenario::ModelUnder, "model −25 %"),
    (Scenario::Saturation, "saturation at u_max"),
    (Scenario::Digital, "100 Hz digital controller"),
];

/// One scenario's outcome on one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The run completed.
    Completed {
        /// The worst joint's mean |e_q|, rad.
        position: f64,
        /// The worst joint's mean |e_v|, rad/s.
        velocity: f64,
        /// The largest peak |u| / u_max over the joints.
        usage: f64,
    },
    /// The run diverged at this time, s.
    Diverged(f64),
}

impl Outcome {
    /// Whether the run meets docs/model.md §8.3's 1 % specification on every joint.
    pub fn meets_spec(&self) -> bool {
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
    pub fn claim_holds(&self, scenario: Scenario) -> Option<bool> {
        match (scenario, self) {
            (Scenario::Digital, _) => None,
            (Scenario::Nominal, Outcome::Completed { usage, .. }) => {
                Some(self.meets_spec() && *usage <= 1.0)
            }
            _ => Some(self.meets_spec()),
        }
    }
}

/// Runs every scenario of [`SCENARIOS`] on `vehicle` (its gains designed on its own model).
pub fn scenarios(vehicle: &Vehicle) -> Result<Vec<Outcome>, StudyError> {
    let limits: ActuatorLimits = crate::design::limits(vehicle)?;
    let (model, _) = crate::design::linear_model(vehicle)?;
    let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    SCENARIOS
        .iter()
        .map(|(scenario, _)| {
            let config = scenario_config(
                &trajectory,
                &limits,
                *scenario,
                &RunSettings::on(PlantKind::Linear),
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
                Err(e) => Err(e.into()),
            }
        })
        .collect()
}

/// The scenarios of [`SCENARIOS`] on `v` and on `v` at each of `fit`'s two scales (Table C.2's,
/// then Fig. 2-17's), in that order, each vehicle on its own thread.
pub fn scenarios_at_scales(
    v: &Vehicle,
    fit: &ThesisScale,
) -> Result<Vec<Vec<Outcome>>, StudyError> {
    let vehicles = [
        v.clone(),
        scaled(
            v,
            fit.table_c2.scale,
            &format!("{} (Table C.2 scale)", v.name),
        ),
        scaled(v, fit.figure_2_17, &format!("{} (Fig. 2-17 scale)", v.name)),
    ];
    std::thread::scope(|scope| {
        let handles: Vec<_> = vehicles
            .iter()
            .map(|v| scope.spawn(move || scenarios(v)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or(Err(StudyError::RunStopped("scenario"))))
            .collect::<Result<Vec<_>, _>>()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_load_scales_with_the_square_of_the_frequency() {
        // With U ∝ f every term of model D is ∝ f² (q̈, U q̇, U² q, and the rigid q̇², q̈).
        let v = Vehicle::vcuuv();
        let (a, b) = (
            gait_torques(&v, 1.0).unwrap(),
            gait_torques(&v, 0.5).unwrap(),
        );
        for (x, y) in a
            .hydro
            .iter()
            .zip(&b.hydro)
            .chain(a.rigid.iter().zip(&b.rigid))
        {
            assert!(
                (x - 4.0 * y).abs() <= 1e-9 * x.abs().max(1.0),
                "{x} vs 4 × {y}"
            );
        }
    }

    #[test]
    fn a_scaled_vehicle_scales_every_added_mass_moment() {
        let v = Vehicle::vcuuv();
        let s = scaled(&v, 0.25, "quarter");
        for (a, b) in v.link_moments().iter().zip(s.link_moments()) {
            for (x, y) in a.to_array().iter().zip(b.to_array()) {
                assert!((0.25 * x - y).abs() <= 1e-12 * x.abs(), "{x} vs {y}");
            }
        }
        assert_eq!(s.links, v.links);
    }

    #[test]
    fn the_figure_scale_brings_the_largest_load_to_400_in_lbf() {
        let v = Vehicle::vcuuv();
        let fit = fit(&v).unwrap();
        let s = scaled(&v, fit.figure_2_17, "fig");
        let t = gait_torques(&s, v.gait.frequency).unwrap();
        let peak = t.hydro.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        assert!((peak / IN_LBF - 400.0).abs() < 1e-6, "{}", peak / IN_LBF);
        // The Table C.2 fit's peaks are the scaled vehicle's own.
        let c2 = scaled(&v, fit.table_c2.scale, "c2");
        let t = gait_torques(&c2, 0.5).unwrap();
        for j in 0..4 {
            let p = t
                .rigid
                .iter()
                .zip(&t.hydro)
                .skip(j)
                .step_by(4)
                .fold(0.0_f64, |m, (r, h)| m.max((r + h).abs()));
            assert!(
                (p - fit.table_c2.peaks[j]).abs() < 1e-6 * p,
                "joint {}",
                j + 1
            );
        }
    }
}
