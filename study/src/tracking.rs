//! Closed-loop computed-torque tracking of the gait (docs/model.md §8, thesis §3.6) in the
//! robustness scenarios: the settings of a run, and the thesis's claim and figure numbers for
//! each scenario.

use control::plant::PlantKind;
use control::simulation::{Scenario, SimulationConfig, StepRule, TorqueDisturbance};
use swim::gait::JointTrajectory;

/// docs/model.md §8.3's 1 % specification: mean |position error| (rad) and mean |velocity
/// error| (rad/s), defined once in `control`.
pub use control::simulation::{SPEC_POSITION, SPEC_VELOCITY};

/// The thesis's statement for the scenario (docs/model.md §8).
pub fn thesis_claim(s: Scenario) -> &'static str {
    match s {
        Scenario::Nominal => {
            "thesis Figs 3-8–3-11: errors \"so small as to be insignificant\" (Fig. 3-10 on a ×1e-4 scale); \
             spec: mean |pos err| ≤ 0.003 rad, mean |vel err| ≤ 0.019 rad/s"
        }
        Scenario::NoiseDisturbance => {
            "thesis Figs 3-14–3-16: errors on the order of 0.006 rad and 0.13 rad/s, peaks from the \
             150 in·lbf fin disturbance (here 1.145 × the fin actuator's limit); §4.1: < 1 % \
             average error"
        }
        Scenario::HighNoise => {
            "thesis Figs 3-20–3-21: performance degrades visibly (no numbers given)"
        }
        Scenario::ModelOver | Scenario::ModelUnder => {
            "thesis Figs 3-22–3-27: tracking stays under 1 % average error (≤ 0.003 rad, ≤ 0.019 rad/s)"
        }
        Scenario::Saturation => {
            "thesis Fig. 3-11: efforts \"fall easily within\" u_max; §4.2: saturation \"easily taken care of in software\""
        }
        Scenario::Digital => {
            "thesis §3.6.1: the 100 Hz zero-order hold \"may have a significant effect\"; not simulated there"
        }
    }
}

/// Thesis figure numbers for [positions, velocities, errors, efforts, P/D efforts, noise,
/// disturbance] of a scenario (`None`: no counterpart in the thesis).
pub fn thesis_figures(s: Scenario) -> [Option<&'static str>; 7] {
    match s {
        Scenario::Nominal => [
            Some("3-8"),
            Some("3-9"),
            Some("3-10"),
            Some("3-11"),
            None,
            None,
            None,
        ],
        Scenario::NoiseDisturbance => [
            Some("3-14"),
            Some("3-15"),
            Some("3-16"),
            Some("3-18"),
            Some("3-17"),
            Some("3-12"),
            Some("3-13"),
        ],
        Scenario::HighNoise => [
            Some("3-20"),
            Some("3-21"),
            None,
            None,
            None,
            Some("3-19"),
            None,
        ],
        Scenario::ModelOver => [
            Some("3-22"),
            Some("3-23"),
            Some("3-24"),
            None,
            None,
            None,
            None,
        ],
        Scenario::ModelUnder => [
            Some("3-25"),
            Some("3-26"),
            Some("3-27"),
            None,
            None,
            None,
            None,
        ],
        Scenario::Saturation | Scenario::Digital => [None; 7],
    }
}

/// How one closed-loop run is set up beyond its scenario (docs/control.md, "Setup").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSettings {
    /// The plant integrated.
    pub plant: PlantKind,
    /// Length of the run, s.
    pub seconds: f64,
    /// Seed of the sensor-noise generator.
    pub seed: u64,
    /// Start at rest and leave the first gait period out of the metrics; else start on the
    /// desired trajectory with the metrics over the whole run.
    pub from_rest: bool,
    /// Integrate at exactly this step, s, instead of the one the closed loop can bear.
    pub step: Option<f64>,
}

impl RunSettings {
    /// The thesis's run on `plant`: [`control::simulation::DEFAULT_DURATION`] s, the noise
    /// seed [`control::simulation::DEFAULT_SEED`], from the desired state, at the step
    /// chosen from the loop's eigenvalues.
    #[must_use]
    pub fn on(plant: PlantKind) -> Self {
        Self {
            plant,
            seconds: control::simulation::DEFAULT_DURATION,
            seed: control::simulation::DEFAULT_SEED,
            from_rest: false,
            step: None,
        }
    }
}

/// The settings of one closed-loop run of `scenario` as `run` says: the scenario's, with the
/// thesis's fin disturbance carried over to this vehicle's last joint and limit
/// ([`TorqueDisturbance::thesis_share`]).
pub fn scenario_config(
    trajectory: &JointTrajectory,
    u: &control::actuator::ActuatorLimits,
    scenario: Scenario,
    run: &RunSettings,
) -> SimulationConfig {
    let RunSettings {
        plant,
        seconds,
        seed,
        from_rest,
        step,
    } = *run;
    let mut config: SimulationConfig = scenario.config();
    config.duration = seconds;
    config.plant = plant;
    if let Some(h) = step {
        config.step = h;
        config.step_rule = StepRule::Fixed;
    }
    if let Some(noise) = config.noise.as_mut() {
        noise.seed = seed;
    }
    if from_rest {
        config = config.from_rest(trajectory.period());
    }
    if let Some(d) = config.disturbance.as_mut() {
        // The thesis's disturbance acts on the caudal fin, the last joint of any chain, with the
        // same share of that actuator's limit as 150 in·lbf of the VCUUV fin's 131 in·lbf.
        let fin = trajectory.joints().saturating_sub(1);
        let onset = d.onset;
        *d = TorqueDisturbance {
            onset,
            ..TorqueDisturbance::thesis_share(fin, u.u_max()[fin])
        };
        if d.onset >= seconds {
            // Keep the disturbance inside short runs: half-way, on the step grid.
            d.onset = ((0.5 * seconds / config.step).round() * config.step).max(0.0);
        }
    }
    config
}
