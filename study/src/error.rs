//! The study's error type: one variant per library error an analysis can meet, keeping the
//! library's own typed error, and the few failures the study itself detects.

use thiserror::Error;

/// Why an analysis of the study failed.
#[derive(Debug, Error)]
pub enum StudyError {
    /// The geometry file could not be read or is invalid.
    #[error(transparent)]
    Geometry(#[from] geometry::GeometryError),
    /// The gait cannot be turned into joint trajectories.
    #[error(transparent)]
    Gait(#[from] swim::gait::GaitError),
    /// The continuous elongated-body torques (model C) cannot be evaluated.
    #[error(transparent)]
    Lighthill(#[from] swim::lighthill::LighthillError),
    /// No generated dynamics can evaluate the vehicle (link count or parameters).
    #[error("{vehicle}: {source}")]
    Model {
        /// The vehicle's name.
        vehicle: String,
        /// Why no evaluator has it.
        source: generated::ChooseError,
    },
    /// The linear model F cannot be built from the dynamics.
    #[error(transparent)]
    LinearModel(#[from] control::plant::PlantError),
    /// The actuator limits of the vehicle are missing or invalid.
    #[error(transparent)]
    Actuator(#[from] control::actuator::ActuatorError),
    /// An LQR design failed (weights, Riccati equation).
    #[error(transparent)]
    Lqr(#[from] control::lqr::LqrError),
    /// A linear closed-loop response (step, sinusoid, tracking run) failed.
    #[error(transparent)]
    Response(#[from] control::response::ResponseError),
    /// A closed-loop computed-torque run was refused or failed.
    #[error(transparent)]
    Simulation(#[from] control::simulation::SimulationError),
    /// The free-swimming model or run was refused.
    #[error(transparent)]
    FreeSwim(#[from] freeswim::FreeSwimError),
    /// The hydraulic model was refused (e.g. Table C.2 on a chain without four joints).
    #[error(transparent)]
    Hydraulics(#[from] hydraulics::HydraulicsError),
    /// The thesis's Table C.2 was applied to a chain without four joints.
    #[error("the thesis's Table C.2 describes four joints, not {joints}: {source}")]
    TableC2 {
        /// The chain's joints.
        joints: usize,
        /// The hydraulic model's refusal.
        source: hydraulics::HydraulicsError,
    },
    /// The fit of the hydrodynamic load scale failed.
    #[error(transparent)]
    LoadScale(#[from] ident::load_scale::LoadScaleError),
    /// A model of the torque comparison gave a non-finite torque.
    #[error("model {model} gave a non-finite torque at joint {joint}")]
    NonFiniteTorque {
        /// The model's key (`A`…`F`, `Coriolis`).
        model: &'static str,
        /// The joint, 1-based.
        joint: usize,
    },
    /// The eigenvalue iteration of a closed loop did not converge.
    #[error("the eigenvalues of the closed loop did not converge")]
    Eigenvalues,
    /// A run on a thread of its own stopped without a result.
    #[error("a {0} run stopped unexpectedly")]
    RunStopped(&'static str),
    /// The thesis's published numbers are of a four-link tail.
    #[error(
        "the thesis's published numbers are of the four-link VCUUV; this vehicle has {links} links"
    )]
    NotFourLinks {
        /// The vehicle's link count.
        links: usize,
    },
    /// A sampled history needs at least one period and two samples per period.
    #[error("need at least one period and two samples per period")]
    TooFewSamples,
}
