//! Choosing the vehicle a command works on (the embedded VCUUV or a geometry file).
//!
//! [`GeometryArgs`] is the one `--geometry FILE` option: every command that works on a vehicle
//! flattens it into its arguments (`#[command(flatten)]`) and calls [`GeometryArgs::load`].
//! The evaluator of a vehicle's dynamics is [`study::vehicle::model`].

use crate::error::CliError;
use control::actuator::{ActuatorError, ActuatorLimits};
use geometry::Vehicle;
use std::path::{Path, PathBuf};
use study::StudyError;

pub use study::vehicle::{Model, bindings, model};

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

    /// Loads the vehicle for identification (`excite`, `identify`): as
    /// [`GeometryArgs::load_for_water`], and refused when it states what the regressor does
    /// not carry (docs/model.md §12: rigid links with centroids on their lines and the
    /// elongated-body water): a lateral centroid, gravity, buoyancy, joint friction or
    /// armature. A fit that ignored them would be a fit of another model, written to
    /// `--out` as if it were this one.
    pub fn load_for_identification(&self) -> Result<Vehicle, CliError> {
        let v = self.load_for_water()?;
        let file = self.path().map_or_else(
            || "the embedded VCUUV".to_string(),
            |p| p.display().to_string(),
        );
        let refuse = |what: String| CliError::Argument {
            flag: "--geometry",
            problem: format!(
                "{file}: {what}, which the identification regressor does not carry \
                 (docs/model.md §12 fits rigid links with centroids on their lines and the \
                 elongated-body water); remove it to identify the rest"
            ),
        };
        if let Some(k) = v.links.iter().position(|l| l.lateral_centroid != 0.0) {
            return Err(refuse(format!(
                "links[{k}].lateral_centroid = {} m is not zero",
                v.links[k].lateral_centroid
            )));
        }
        if v.environment.gravity != [0.0; 2] {
            let [gx, gy] = v.environment.gravity;
            return Err(refuse(format!(
                "[environment] gravity = [{gx}, {gy}] m/s² is not zero"
            )));
        }
        for (k, t) in v.environment.links.iter().enumerate() {
            let stated = [
                ("joint_damping", t.damping),
                ("joint_friction", t.friction),
                ("armature", t.armature),
                ("displaced_volume", t.displaced_volume),
            ];
            if let Some((field, value)) = stated.into_iter().find(|(_, x)| *x != 0.0) {
                return Err(refuse(format!("links[{k}].{field} = {value} is not zero")));
            }
        }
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

/// Actuator limits of the vehicle ([`study::design::limits`]); a vehicle with neither
/// `[actuators]` torque limits nor cylinders is refused against `--geometry`, naming both
/// ways to supply them.
pub fn limits(v: &Vehicle) -> Result<ActuatorLimits, CliError> {
    study::design::limits(v).map_err(|e| match e {
        StudyError::Actuator(
            e @ (ActuatorError::NoLimits { .. } | ActuatorError::JointMismatch { .. }),
        ) => CliError::Argument {
            flag: "--geometry",
            problem: format!(
                "{e} (`fishdyn geometry --example servo-robot` prints a file with \
                 [actuators])"
            ),
        },
        other => other.into(),
    })
}
