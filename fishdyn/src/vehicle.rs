//! Choosing the vehicle a command works on (the embedded VCUUV or a geometry file) and the
//! evaluator of its dynamics.
//!
//! [`GeometryArgs`] is the one `--geometry FILE` option: every command that works on a vehicle
//! flattens it into its arguments (`#[command(flatten)]`) and calls [`GeometryArgs::load`].

use crate::error::CliError;
use dynamics::Dynamics;
use geometry::Vehicle;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use symbolic::Symbol;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::HydroSymbols;

/// A vehicle's dynamics behind the interface, whichever evaluator provides them.
pub type Model = Box<dyn Dynamics + Send + Sync>;

/// The vehicle a command works on: `--geometry FILE`, or the VCUUV geometry embedded in the
/// binary (`fishdyn geometry` prints it) when the flag is absent.
#[derive(clap::Args, Debug, Clone, Default, PartialEq, Eq)]
pub struct GeometryArgs {
    /// Geometry file (TOML; `geometry/FORMAT.md`); default: the embedded VCUUV.
    #[arg(long, value_name = "FILE")]
    pub geometry: Option<PathBuf>,
}

impl GeometryArgs {
    /// The file named by `--geometry`, or `None` for the embedded VCUUV.
    pub fn path(&self) -> Option<&Path> {
        self.geometry.as_deref()
    }

    /// Whether the command works on the embedded VCUUV (its baked module, and the thesis's
    /// own tables apply).
    pub fn is_embedded(&self) -> bool {
        self.geometry.is_none()
    }

    /// Loads the vehicle: the file, checked field by field, or the embedded VCUUV.
    pub fn load(&self) -> Result<Vehicle, CliError> {
        load(self.path())
    }

    /// Loads the vehicle for a command whose results depend on the water or the gait (the
    /// added mass of the body sections, Λ, Ω, E, the chord fit): as [`GeometryArgs::load`],
    /// and refused when a link's length is a placeholder (`length_placeholder = true`).
    pub fn load_for_water(&self) -> Result<Vehicle, CliError> {
        let v = self.load()?;
        v.require_real_lengths()?;
        Ok(v)
    }
}

/// Loads `path`, or the embedded VCUUV when none is given.
pub fn load(path: Option<&Path>) -> Result<Vehicle, CliError> {
    Ok(match path {
        Some(p) => Vehicle::from_path(p)?,
        None => Vehicle::vcuuv(),
    })
}

/// Numeric values of every parameter symbol of the chain and its hydrodynamics,
/// at the vehicle's gait speed.
pub fn bindings(v: &Vehicle, chain: &Chain) -> HashMap<Symbol, f64> {
    let mut b = chain.bindings(&v.links);
    b.extend(HydroSymbols::new(chain.links()).bindings(&v.link_moments(), v.gait.speed));
    b
}

/// The vehicle's dynamics from the fastest evaluator that has them
/// ([`generated::dynamics_for`]: the baked VCUUV module, a precompiled run-time module
/// for 1 to 8 links, the loop model beyond); `Dynamics::evaluator` names it.
pub fn model(v: &Vehicle) -> Result<Model, CliError> {
    generated::dynamics_for(v).map_err(|e| CliError::Model(format!("{}: {e}", v.name)))
}
