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
    /// No generated dynamics can evaluate this vehicle (link count or parameters).
    #[error("{0}")]
    Model(String),
    /// A figure could not be rendered or written.
    #[error("{0}")]
    Figure(#[from] figures::FigureError),
    /// A numerical step failed (e.g. a singular mass matrix).
    #[error("{0}")]
    Numeric(String),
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
