//! The sweep itself: draw, design, simulate, for every sample of a shard.

use crate::perturbation::{Perturbation, PerturbationError, parameter_names};
use crate::shard::Shard;
use control::actuator::{ActuatorError, ActuatorLimits};
use control::exact_loop::{ExactLoop, Failure, LoopErrors};
use control::plant::{LinearModel, PlantError};
use control::simulation::{self, Scenario, SimulationConfig, TrackingMetrics};
use dynamics::Dynamics;
use generated::ChooseError;
use geometry::Vehicle;
use models::Parameters;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use swim::gait::{GaitError, JointTrajectory};

/// Version tag of the sweep file format ([`Sweep`] as JSON).
pub const FORMAT: &str = "fishdyn-sweep/1";

/// Default spread of every parameter's error (±25 %, the thesis's §3.6.2 magnitude).
pub const DEFAULT_SPREAD: f64 = 0.25;

/// Default seed of the sweep.
pub const DEFAULT_SEED: u64 = simulation::DEFAULT_SEED;

/// What is swept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SweepScenario {
    /// Model error: the controller is designed on a model whose every parameter is wrong by
    /// an independent factor; the loop runs on the true plant (the linear model F, continuous
    /// controller, no noise, disturbance or saturation: the thesis's §3.6.2 setting).
    ModelError,
}

impl SweepScenario {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            SweepScenario::ModelError => "model-error",
        }
    }
}

/// Everything that defines a sweep (every shard of it must agree on these).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Settings {
    /// What is swept.
    pub scenario: SweepScenario,
    /// Number of samples of the whole sweep (all shards together).
    pub samples: u64,
    /// Half-width of every factor's uniform distribution, `δ ∈ [−spread, spread]`
    /// (dimensionless, 0 ≤ spread < 1).
    pub spread: f64,
    /// Seed: sample `i` is drawn from `(seed, i)` alone.
    pub seed: u64,
    /// Length of each closed-loop run, s.
    pub seconds: f64,
}

impl Settings {
    /// `samples` samples of the model-error sweep at the default spread, seed and run
    /// length (5 s, the thesis's runs).
    pub fn model_error(samples: u64) -> Self {
        Self {
            scenario: SweepScenario::ModelError,
            samples,
            spread: DEFAULT_SPREAD,
            seed: DEFAULT_SEED,
            seconds: simulation::DEFAULT_DURATION,
        }
    }
}

/// Why a sweep cannot start.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A setting is out of range; names it.
    #[error("{field} = {value}: {requirement}")]
    Setting {
        /// The setting (`spread`, `samples`, `seconds`).
        field: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        requirement: String,
    },
    /// The vehicle's actuator limits (the LQR's input weight) are unavailable.
    #[error("{vehicle}: {source}")]
    Actuators {
        /// The vehicle's name.
        vehicle: String,
        /// Why.
        source: ActuatorError,
    },
    /// The gait gives no joint trajectory.
    #[error("{vehicle}: {source}")]
    Gait {
        /// The vehicle's name.
        vehicle: String,
        /// Why.
        source: GaitError,
    },
    /// No evaluator of the true plant's dynamics can be built.
    #[error("{vehicle}: {source}")]
    Evaluator {
        /// The vehicle's name.
        vehicle: String,
        /// Why.
        source: ChooseError,
    },
    /// The true plant's linear model cannot be built.
    #[error("{vehicle}: {source}")]
    Plant {
        /// The vehicle's name.
        vehicle: String,
        /// Why.
        source: PlantError,
    },
    /// The nominal (unperturbed) closed loop already fails: a sweep around it says nothing.
    #[error("{vehicle}: the nominal closed loop fails before any model error: {reason}")]
    Nominal {
        /// The vehicle's name.
        vehicle: String,
        /// The simulation's error.
        reason: String,
    },
}

/// Draws a sample may take before it is recorded as failed. A draw is redrawn when the
/// perturbed parameters are no physical model: independent errors on a link's added-mass
/// moments `m0`, `m1`, `m2` can describe no non-negative added-mass distribution, and the
/// design model's `M = Λ + H(0)` is then not always positive definite (for the VCUUV at
/// ±25 %, about a third of the draws). Redrawing samples the cube of factors uniformly on its physical part;
/// [`SampleRecord::draws`] and [`crate::Summary::rejected_draws`] say how often it happened.
pub const MAX_DRAWS: u32 = 1000;

/// Per-joint tracking metrics of one completed sample (docs/model.md §8.4 "Metrics").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metrics {
    /// Mean `|q_d − q|` per joint, rad.
    pub mean_pos_err: Vec<f64>,
    /// Max `|q_d − q|` per joint, rad.
    pub max_pos_err: Vec<f64>,
    /// Mean `|q̇_d − q̇|` per joint, rad/s.
    pub mean_vel_err: Vec<f64>,
    /// Max `|q̇_d − q̇|` per joint, rad/s.
    pub max_vel_err: Vec<f64>,
}

impl Metrics {
    fn of(m: &TrackingMetrics) -> Self {
        Self {
            mean_pos_err: m.mean_pos_err.clone(),
            max_pos_err: m.max_pos_err.clone(),
            mean_vel_err: m.mean_vel_err.clone(),
            max_vel_err: m.max_vel_err.clone(),
        }
    }

    fn of_errors(e: LoopErrors) -> Self {
        Self {
            mean_pos_err: e.mean_pos_err,
            max_pos_err: e.max_pos_err,
            mean_vel_err: e.mean_vel_err,
            max_vel_err: e.max_vel_err,
        }
    }

    /// Whether every joint meets the 1 % specification (docs/model.md §8.3): mean |position
    /// error| ≤ [`simulation::SPEC_POSITION`] and mean |velocity error| ≤
    /// [`simulation::SPEC_VELOCITY`].
    pub fn meets_spec(&self) -> bool {
        self.mean_pos_err
            .iter()
            .all(|&e| e <= simulation::SPEC_POSITION)
            && self
                .mean_vel_err
                .iter()
                .all(|&e| e <= simulation::SPEC_VELOCITY)
    }

    /// The largest mean error as a fraction of its specification, over joints and over
    /// position and velocity (≤ 1 iff [`Metrics::meets_spec`]): how the samples are ranked.
    pub fn spec_ratio(&self) -> f64 {
        let p = self
            .mean_pos_err
            .iter()
            .map(|e| e / simulation::SPEC_POSITION);
        let v = self
            .mean_vel_err
            .iter()
            .map(|e| e / simulation::SPEC_VELOCITY);
        p.chain(v).fold(0.0, f64::max)
    }
}

/// One sample: its index, its parameter errors, and the closed loop's metrics or why there are
/// none (the design failed, or the loop diverged: such a sample misses the specification).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleRecord {
    /// Sample index in the whole sweep.
    pub index: u64,
    /// Draws taken (1: the first was a physical model; see [`MAX_DRAWS`]).
    pub draws: u32,
    /// Factor on each parameter (dimensionless), in `parameters` order of the [`Sweep`].
    pub factors: Perturbation,
    /// The closed loop's metrics, if it completed.
    pub metrics: Option<Metrics>,
    /// Why there are no metrics.
    pub failure: Option<String>,
}

impl SampleRecord {
    /// Whether the sample meets the 1 % specification (a failed sample does not).
    pub fn meets_spec(&self) -> bool {
        self.metrics.as_ref().is_some_and(Metrics::meets_spec)
    }

    /// Rank key: [`Metrics::spec_ratio`], infinite for a failed sample.
    pub fn spec_ratio(&self) -> f64 {
        self.metrics
            .as_ref()
            .map_or(f64::INFINITY, Metrics::spec_ratio)
    }
}

/// One perturbed parameter: its name, SI unit, true value and factor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// `link{j}.{mass, inertia, centroid, m0, m1, m2, start, end}`.
    pub name: String,
    /// SI unit of the value.
    pub unit: String,
    /// The true (plant's) value, SI.
    pub nominal: f64,
}

/// A sweep's samples, as written to and read from a sweep file: enough to merge shards into
/// exactly the result of the whole sweep run at once.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// [`FORMAT`].
    pub format: String,
    /// The vehicle's name.
    pub vehicle: String,
    /// The settings of the whole sweep.
    pub settings: Settings,
    /// Which slice of the samples this holds ([`Shard::WHOLE`] for all of them).
    pub shard: Shard,
    /// The perturbed parameters, in factor order.
    pub parameters: Vec<Parameter>,
    /// Number of joints.
    pub joints: usize,
    /// The samples, by increasing index.
    pub records: Vec<SampleRecord>,
}

/// A vehicle ready to be swept: the true plant, its nominal parameters, the desired motion
/// and the actuator limits, built once and shared by every sample.
pub struct Study {
    vehicle: String,
    plant: Box<dyn Dynamics + Send + Sync>,
    nominal: Parameters,
    trajectory: JointTrajectory,
    limits: ActuatorLimits,
    config: SimulationConfig,
    settings: Settings,
    reference: ExactLoop,
}

impl Study {
    /// Prepares `settings` on `vehicle` and checks that the nominal loop tracks.
    ///
    /// # Errors
    ///
    /// [`SweepError::Setting`] for `spread` outside `[0, 1)` or one that could push a
    /// centroid beyond its link, a run length the 0.25 ms grid does not divide, or zero
    /// samples; [`SweepError::Actuators`], [`SweepError::Gait`], [`SweepError::Evaluator`], [`SweepError::Plant`] if the
    /// vehicle lacks what the controller needs; [`SweepError::Nominal`] if the loop fails
    /// without any model error.
    pub fn new(vehicle: &Vehicle, settings: &Settings) -> Result<Self, SweepError> {
        let setting = |field, value: f64, requirement: &str| SweepError::Setting {
            field,
            value,
            requirement: requirement.to_owned(),
        };
        if settings.samples == 0 {
            return Err(setting("samples", 0.0, "must be at least 1"));
        }
        if !(settings.spread.is_finite() && (0.0..1.0).contains(&settings.spread)) {
            return Err(setting(
                "spread",
                settings.spread,
                "must be in [0, 1) (a fraction: 0.25 is ±25 %)",
            ));
        }
        let name = vehicle.name.clone();
        for (j, l) in vehicle.links.iter().enumerate() {
            if l.centroid * (1.0 + settings.spread) > l.length {
                return Err(SweepError::Setting {
                    field: "spread",
                    value: settings.spread,
                    requirement: format!(
                        "would move link {}'s centroid ({} m) beyond its length ({} m); at most {:.4}",
                        j + 1,
                        l.centroid,
                        l.length,
                        l.length / l.centroid - 1.0
                    ),
                });
            }
        }
        let limits =
            ActuatorLimits::of_vehicle(vehicle).map_err(|source| SweepError::Actuators {
                vehicle: name.clone(),
                source,
            })?;
        let trajectory =
            JointTrajectory::from_gait(&vehicle.links, &vehicle.gait).map_err(|source| {
                SweepError::Gait {
                    vehicle: name.clone(),
                    source,
                }
            })?;
        let plant = generated::dynamics_for(vehicle).map_err(|source| SweepError::Evaluator {
            vehicle: name.clone(),
            source,
        })?;
        let mut config = Scenario::Nominal.config();
        config.duration = settings.seconds;
        // Only the metrics are kept: record the trace at the start and the end only.
        config.record_interval = settings.seconds;
        let nominal_error = |e: String| SweepError::Nominal {
            vehicle: name.clone(),
            reason: e,
        };
        if let Err(e) = simulation::simulate(&*plant, &trajectory, &limits, &config) {
            return Err(match e {
                simulation::SimulationError::InvalidSetting { .. } => {
                    setting("seconds", settings.seconds, &e.to_string())
                }
                _ => nominal_error(e.to_string()),
            });
        }
        let plant_linear =
            LinearModel::from_dynamics(&*plant).map_err(|source| SweepError::Plant {
                vehicle: name.clone(),
                source,
            })?;
        let reference =
            ExactLoop::new(plant_linear, &trajectory, &config).map_err(nominal_error)?;
        Ok(Self {
            vehicle: name.clone(),
            plant,
            nominal: Parameters::from_vehicle(vehicle),
            trajectory,
            limits,
            config,
            settings: settings.clone(),
            reference,
        })
    }

    /// The settings being swept.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Sample `index`: its factors drawn from `(seed, index)` (redrawn, from the same stream,
    /// while they give no physical model: see [`MAX_DRAWS`]), the controller designed on the
    /// perturbed vehicle's linear model F, the loop simulated on the true plant.
    pub fn sample(&self, index: u64) -> SampleRecord {
        self.sample_by(index, |s, d| s.run_designed(d))
    }

    /// Sample `index` run through control's general simulation
    /// ([`simulation::simulate_designed_on`]) instead of the sweep's specialised exact loop:
    /// the same metrics to round-off, several times slower (for checking).
    pub fn sample_with_control(&self, index: u64) -> SampleRecord {
        self.sample_by(index, |s, d| s.run_control(d))
    }

    fn sample_by(
        &self,
        index: u64,
        run: impl Fn(&Self, &LinearModel) -> Result<Metrics, String>,
    ) -> SampleRecord {
        let mut draws = Perturbation::draws(
            self.nominal.len(),
            self.settings.spread,
            self.settings.seed,
            index,
        );
        let mut draw = 1;
        loop {
            let factors = draws.next().expect("the draws never end");
            let (metrics, failure) = match self.design_model(&factors) {
                Ok(design) => match run(self, &design) {
                    Ok(m) => (Some(m), None),
                    Err(e) => (None, Some(e)),
                },
                Err(_) if draw < MAX_DRAWS => {
                    draw += 1;
                    continue;
                }
                Err(e) => (
                    None,
                    Some(format!("no physical model in {MAX_DRAWS} draws: {e}")),
                ),
            };
            return SampleRecord {
                index,
                draws: draw,
                factors,
                metrics,
                failure,
            };
        }
    }

    /// The linear model F of the vehicle with `factors` applied.
    fn design_model(&self, factors: &Perturbation) -> Result<LinearModel, String> {
        let perturbed = factors
            .apply(&self.nominal)
            .map_err(|e: PerturbationError| e.to_string())?;
        let dynamics =
            generated::dynamics_of(&perturbed).map_err(|e| format!("design model: {e}"))?;
        LinearModel::from_dynamics(&*dynamics).map_err(|e| format!("design model: {e}"))
    }

    /// The closed loop with the controller designed on the vehicle with `factors` applied
    /// (the step [`Study::sample`] takes after drawing them).
    ///
    /// # Errors
    ///
    /// Why the design or the loop failed, in words (a diverged loop says why).
    pub fn run_factors(&self, factors: &Perturbation) -> Result<Metrics, String> {
        self.run(factors)
    }

    fn run(&self, factors: &Perturbation) -> Result<Metrics, String> {
        self.run_designed(&self.design_model(factors)?)
    }

    fn run_designed(&self, design: &LinearModel) -> Result<Metrics, String> {
        match self
            .reference
            .run(design, &self.trajectory, &self.limits, &self.config)
        {
            Ok(m) => Ok(Metrics::of_errors(m)),
            Err(Failure::Design(e)) => Err(e),
            // control's simulation diagnoses the run-away (physical or numerical, and why).
            Err(Failure::RanAway) => self.run_control(design),
        }
    }

    fn run_control(&self, design: &LinearModel) -> Result<Metrics, String> {
        let sim = simulation::simulate_designed_on(
            &*self.plant,
            design,
            &self.trajectory,
            &self.limits,
            &self.config,
        )
        .map_err(|e| e.to_string())?;
        Ok(Metrics::of(&sim.metrics))
    }

    /// Every sample of `shard`, on every core rayon gives (`RAYON_NUM_THREADS`), calling
    /// `progress` once per finished sample (from any thread). The records are in index order
    /// and each depends only on its index, so the result is the same whatever the thread
    /// count.
    pub fn run_shard(&self, shard: Shard, progress: &(dyn Fn() + Sync)) -> Sweep {
        let records = shard
            .range(self.settings.samples)
            .into_par_iter()
            .map(|i| {
                let r = self.sample(i);
                progress();
                r
            })
            .collect();
        let values = Perturbation::nominal_values(&self.nominal);
        let parameters = parameter_names(self.nominal.len())
            .into_iter()
            .zip(values)
            .map(|((name, unit), nominal)| Parameter {
                name,
                unit: unit.to_owned(),
                nominal,
            })
            .collect();
        Sweep {
            format: FORMAT.to_owned(),
            vehicle: self.vehicle.clone(),
            settings: self.settings.clone(),
            shard,
            parameters,
            joints: self.nominal.len(),
            records,
        }
    }
}
