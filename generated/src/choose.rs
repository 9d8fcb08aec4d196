//! The fastest evaluator of a vehicle's dynamics, chosen at run time (feature `choose`):
//! the baked module [`crate::vcuuv`] for the embedded VCUUV's parameters, the precompiled
//! run-time module of the link count ([`Precompiled`], 1 to [`crate::MAX_RUNTIME_LINKS`] links),
//! else the loop model [`models::AnyChain`] (any link count). Every command, simulation and
//! sweep that learns its vehicle only when it runs builds its model here, and
//! [`Dynamics::evaluator`] names the one it got.

use std::boxed::Box;
use std::sync::OnceLock;

use dynamics::{Dynamics, ParamsError};
use geometry::Vehicle;
use models::{AnyChain, ModelError, Parameters};

use crate::{Precompiled, PrecompiledError};

/// Why no evaluator could be built for a parameter set.
#[derive(Debug, Clone, PartialEq)]
pub enum ChooseError {
    /// The parameters give no usable model (names the link, field and value; for instance
    /// M = Λ + H(0) not positive definite).
    Params(ParamsError),
    /// The loop model could not be built.
    Model(ModelError),
}

impl core::fmt::Display for ChooseError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ChooseError::Params(e) => write!(f, "{e}"),
            ChooseError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for ChooseError {}

impl From<ParamsError> for ChooseError {
    fn from(e: ParamsError) -> Self {
        ChooseError::Params(e)
    }
}

impl From<ModelError> for ChooseError {
    fn from(e: ModelError) -> Self {
        ChooseError::Model(e)
    }
}

/// A vehicle's dynamics behind the [`Dynamics`] interface, from the fastest evaluator
/// that has it: the baked module [`crate::vcuuv`] when the vehicle's links, added-mass
/// moments and speed are the embedded VCUUV's; the precompiled run-time module of its link
/// count for 1 to [`crate::MAX_RUNTIME_LINKS`] links with every centroid on its link's
/// line; the loop model [`models::AnyChain`] beyond, or for a centroid off the line. With
/// gravity, buoyancy or joint terms in the geometry the model is wrapped in
/// [`models::Loaded`] ([`with_loads`]). [`Dynamics::evaluator`] names which one it is.
///
/// # Errors
///
/// [`ChooseError::Params`] for parameters a model rejects (M = Λ + H(0) not positive
/// definite), [`ChooseError::Model`] if the loop model's derivation fails.
pub fn dynamics_for(vehicle: &Vehicle) -> Result<Box<dyn Dynamics + Send + Sync>, ChooseError> {
    with_loads(
        dynamics_of(&Parameters::from_vehicle(vehicle))?,
        models::Loads::from_vehicle(vehicle),
    )
}

/// `model` with `loads` (gravity, buoyancy, joint friction, armature) added by
/// [`models::Loaded`], or `model` itself when there are none (docs/model.md §13).
///
/// # Errors
///
/// [`ChooseError::Params`] if the loads do not fit the model or M + diag(armature) is not
/// positive definite.
pub fn with_loads(
    model: Box<dyn Dynamics + Send + Sync>,
    loads: models::Loads,
) -> Result<Box<dyn Dynamics + Send + Sync>, ChooseError> {
    if loads.is_none() {
        return Ok(model);
    }
    Ok(Box::new(models::Loaded::new(model, loads)?))
}

/// The dynamics of a parameter set (links, added-mass moments, speed; for instance a
/// vehicle's with every parameter perturbed), from the fastest evaluator that has them, as
/// [`dynamics_for`] chooses.
///
/// # Errors
///
/// As [`dynamics_for`].
pub fn dynamics_of(params: &Parameters) -> Result<Box<dyn Dynamics + Send + Sync>, ChooseError> {
    // The embedded VCUUV's parameters, derived once (its file is parsed and its depth
    // profile integrated only on the first call).
    static VCUUV: OnceLock<Parameters> = OnceLock::new();
    if params == VCUUV.get_or_init(|| Parameters::from_vehicle(&Vehicle::vcuuv())) {
        return Ok(Box::new(crate::vcuuv::Model));
    }
    match Precompiled::runtime(params.links(), params.moments(), params.speed()) {
        Ok(m) => Ok(Box::new(m)),
        Err(PrecompiledError::Params(e)) => Err(e.into()),
        Err(PrecompiledError::Unsupported(_) | PrecompiledError::OffLine(_)) => {
            Ok(Box::new(AnyChain::new(params)?))
        }
    }
}
