//! Choosing the vehicle a command works on: the embedded VCUUV or a geometry file.

use crate::error::CliError;
use geometry::Vehicle;
use std::collections::HashMap;
use std::path::Path;
use symbolic::Symbol;
use symbolic::mechanics::chain::{Chain, LinkValues};
use symbolic::mechanics::ebt::HydroSymbols;

/// Loads `path`, or the embedded VCUUV when none is given.
pub fn load(path: Option<&Path>) -> Result<Vehicle, CliError> {
    Ok(match path {
        Some(p) => Vehicle::from_path(p)?,
        None => Vehicle::vcuuv(),
    })
}

/// Per-link values of the vehicle in the form the symbolic chain binds.
pub fn link_values(v: &Vehicle) -> Vec<LinkValues> {
    v.links
        .iter()
        .map(|l| LinkValues {
            mass: l.mass,
            inertia: l.inertia,
            length: l.length,
            centroid: l.centroid,
        })
        .collect()
}

/// Per-link added-mass moments `[∫m_a, ∫x m_a, ∫x² m_a, m_a(0), m_a(l)]`, SI.
pub fn moments(v: &Vehicle) -> Vec<[f64; 5]> {
    v.link_moments()
        .iter()
        .map(|m| [m.m0, m.m1, m.m2, m.start, m.end])
        .collect()
}

/// Numeric values of every parameter symbol of the chain and its hydrodynamics,
/// at the vehicle's gait speed.
pub fn bindings(v: &Vehicle, chain: &Chain) -> HashMap<Symbol, f64> {
    let mut b = chain.bindings(&link_values(v));
    b.extend(HydroSymbols::new(chain.links()).bindings(&moments(v), v.gait.speed));
    b
}

/// The generated dynamics of the vehicle: the embedded VCUUV's baked module when
/// `embedded` (no `--geometry` given), otherwise the precompiled run-time chain with the
/// vehicle's links, added-mass moments and gait speed (SI).
///
/// Run-time chains exist for 1 to [`generated::MAX_RUNTIME_LINKS`] links; a longer chain
/// is reported as an error (`fishdyn codegen` can still emit its module).
pub fn model(v: &Vehicle, embedded: bool) -> Result<generated::Model, CliError> {
    if embedded {
        return Ok(generated::Model::Vcuuv);
    }
    let n = v.links.len();
    if n > generated::MAX_RUNTIME_LINKS {
        return Err(CliError::Model(format!(
            "{} has {n} links; the numeric commands evaluate precompiled dynamics for 1 to {} links",
            v.name,
            generated::MAX_RUNTIME_LINKS
        )));
    }
    control::plant::generated_model(v).map_err(|e| CliError::Model(format!("{}: {e}", v.name)))
}
