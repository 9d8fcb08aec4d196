//! The command line's error type: every failure is one readable line, exit status 2.

use control::simulation::{SimulationConfig, SimulationError};
use thiserror::Error;

/// Why a command failed.
#[derive(Debug, Error)]
pub enum CliError {
    /// The geometry file could not be read or is invalid.
    #[error(transparent)]
    Geometry(#[from] geometry::GeometryError),
    /// A hydrodynamic command on a vehicle whose link length is a placeholder.
    #[error(transparent)]
    PlaceholderLength(#[from] geometry::PlaceholderLength),
    /// A robot description (URDF) was refused by `fishdyn import`.
    #[error(transparent)]
    Import(#[from] import::ImportError),
    /// The chain description is unusable (e.g. zero links).
    #[error("{0}")]
    Chain(#[from] symbolic::mechanics::chain::ChainError),
    /// A command-line value is wrong; names the flag.
    #[error("{flag}: {problem}")]
    Argument {
        /// The offending flag, e.g. `--q`.
        flag: &'static str,
        /// What is wrong with it.
        problem: String,
    },
    /// The gait cannot be turned into joint trajectories.
    #[error("{0}")]
    Gait(#[from] swim::gait::GaitError),
    /// The continuous elongated-body torques (block C) cannot be evaluated.
    #[error("{0}")]
    Lighthill(#[from] swim::lighthill::LighthillError),
    /// An evaluator chosen by `--evaluator` refused the vehicle's parameters.
    #[error("{vehicle}: {source}")]
    Evaluator {
        /// The vehicle's name.
        vehicle: String,
        /// Why the evaluator refused it.
        source: models::ModelError,
    },
    /// The vehicle's dynamics gave a non-finite value at the state asked for.
    #[error("{vehicle}: the forward dynamics{suffix} at this state is not finite ({value})")]
    NonFiniteDynamics {
        /// The vehicle's name.
        vehicle: String,
        /// Which forward dynamics (empty: without the hydrodynamic load).
        suffix: String,
        /// The first non-finite value.
        value: f64,
    },
    /// The numeric identification regressor refused the vehicle's link lengths.
    #[error("{vehicle}: {source}")]
    NumericRegressor {
        /// The vehicle's name.
        vehicle: String,
        /// Why the regressor refused them.
        source: ident::ModelError,
    },
    /// The identified parameters cannot be written as a physical vehicle.
    #[error("--out {path}: {source}")]
    Fitted {
        /// The geometry file asked for.
        path: String,
        /// Why the parameters are not physical.
        source: ident::fitted::FittedError,
    },
    /// The symbolic identification regressor of an N-link chain could not be derived.
    #[error("{links}-link regressor: {source}")]
    Regressor {
        /// Links of the chain.
        links: usize,
        /// Why the derivation failed.
        source: symbolic::mechanics::regressor::RegressorError,
    },
    /// The base parameters of an N-link chain's regressor could not be found.
    #[error("{links}-link regressor: {source}")]
    BaseParameters {
        /// Links of the chain.
        links: usize,
        /// Why the reduction failed.
        source: symbolic::mechanics::base_parameters::BaseError,
    },
    /// A figure could not be rendered or written.
    #[error("{0}")]
    Figure(#[from] figures::FigureError),
    /// The linear model F or its open-loop poles could not be computed.
    #[error(transparent)]
    LinearModel(#[from] control::plant::PlantError),
    /// The actuator limits of the vehicle are invalid.
    #[error(transparent)]
    Actuator(#[from] control::actuator::ActuatorError),
    /// An LQR design failed (weights, Riccati equation).
    #[error(transparent)]
    Lqr(#[from] control::lqr::LqrError),
    /// The computed-torque controller could not be designed.
    #[error(transparent)]
    ComputedTorque(#[from] control::computed_torque::ComputedTorqueError),
    /// The feedforward table along the gait could not be built.
    #[error(transparent)]
    Feedforward(#[from] control::feedforward::FeedforwardError),
    /// The hydraulic model or a torque history was refused.
    #[error(transparent)]
    Hydraulics(#[from] hydraulics::HydraulicsError),
    /// The code generator refused the request or its output.
    #[error(transparent)]
    Codegen(#[from] codegen::EmitError),
    /// A Monte-Carlo sweep was refused.
    #[error(transparent)]
    Sweep(#[from] sweep::SweepError),
    /// A Monte-Carlo sweep's files could not be written.
    #[error(transparent)]
    SweepOutput(#[from] sweep::OutputError),
    /// A JSON document could not be produced.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// An identification was refused (bad data, too few samples, rank deficiency).
    #[error(transparent)]
    Identify(#[from] ident::identification::IdentError),
    /// No excitation could be designed.
    #[error(transparent)]
    Excite(#[from] ident::excite::ExciteError),
    /// The free-swimming model or run was refused.
    #[error("{0}")]
    FreeSwim(#[from] freeswim::FreeSwimError),
    /// An analysis of the thesis study failed.
    #[error(transparent)]
    Study(#[from] study::StudyError),
    /// A closed-loop computed-torque run was refused or failed.
    #[error(transparent)]
    Simulation(#[from] control::simulation::SimulationError),
    /// Writing output failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file or stream.
        path: String,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// Checks that a command-line number is finite and positive.
pub fn positive(flag: &'static str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::Argument {
            flag,
            problem: format!("must be a positive number, got {value}"),
        })
    }
}

/// A simulation error as the command line reports it: a bad setting against the flag that set
/// it (`--seconds`, `--step` when `fixed_step`), anything else as one line.
pub fn setting_error(
    e: SimulationError,
    config: &SimulationConfig,
    seconds: f64,
    fixed_step: bool,
) -> CliError {
    match e {
        SimulationError::InvalidSetting {
            field: "duration", ..
        } => CliError::Argument {
            flag: "--seconds",
            problem: format!(
                "must be a positive multiple of the {} s step grid, got {seconds}",
                config.step
            ),
        },
        SimulationError::InvalidSetting {
            field: "metrics_start",
            ..
        } => CliError::Argument {
            flag: "--seconds",
            problem: "with --start rest the run must be longer than one gait period".into(),
        },
        SimulationError::InvalidSetting {
            field,
            value,
            requirement,
        } if fixed_step => CliError::Argument {
            flag: "--step",
            problem: format!(
                "{} s does not fit the run: {field} = {value} s {requirement}",
                config.step
            ),
        },
        other => CliError::Simulation(other),
    }
}
