//! The vehicle an analysis works on (a geometry file or the embedded VCUUV) and the
//! evaluator of its dynamics.

use crate::StudyError;
use dynamics::Dynamics;
use geometry::Vehicle;
use std::collections::HashMap;
use std::path::Path;
use symbolic::Symbol;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::HydroSymbols;

/// A vehicle's dynamics behind the interface, whichever evaluator provides them.
pub type Model = Box<dyn Dynamics + Send + Sync>;

/// Loads `path` (a geometry file, checked field by field), or the embedded VCUUV (thesis
/// Table 2.1) when none is given.
pub fn load(path: Option<&Path>) -> Result<Vehicle, StudyError> {
    Ok(match path {
        Some(p) => Vehicle::from_path(p)?,
        None => Vehicle::vcuuv(),
    })
}

/// Numeric values of every parameter symbol of the chain and its hydrodynamics (SI: kg, m,
/// kg·m², the added-mass moments per unit length), at the vehicle's gait speed (m/s).
pub fn bindings(v: &Vehicle, chain: &Chain) -> HashMap<Symbol, f64> {
    let mut b = chain.bindings(&v.links);
    b.extend(HydroSymbols::new(chain.links()).bindings(&v.link_moments(), v.gait.speed));
    b
}

/// The vehicle's dynamics from the fastest evaluator that has them
/// ([`generated::dynamics_for`]: the baked VCUUV module, a precompiled run-time module
/// for 1 to 8 links, the loop model beyond); `Dynamics::evaluator` names it.
pub fn model(v: &Vehicle) -> Result<Model, StudyError> {
    generated::dynamics_for(v).map_err(|source| StudyError::Model {
        vehicle: v.name.clone(),
        source,
    })
}
