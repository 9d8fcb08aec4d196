//! Why a hydraulic computation could not be carried out.

use thiserror::Error;

/// Everything that can go wrong between a vehicle, a motion history and the plant's
/// quantities. Every variant names the cylinder, sample or line concerned (1-based, as
/// printed for people) so the message can be acted on.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum HydraulicsError {
    /// The vehicle's geometry file has no `[hydraulics]` table.
    #[error("the vehicle \"{0}\" has no hydraulic plant ([hydraulics] table)")]
    NoPlant(String),
    /// The plant lists a different number of cylinders than the chain has joints.
    #[error("{cylinders} cylinders for {joints} joints: exactly one cylinder per joint is needed")]
    CylinderCount {
        /// Cylinders in the plant.
        cylinders: usize,
        /// Joints (links) of the chain.
        joints: usize,
    },
    /// A parameter is out of its physical range (non-finite, non-positive, …).
    #[error("{what}: {problem}")]
    Parameter {
        /// The parameter, e.g. `cylinder 2 bore`.
        what: String,
        /// What is wrong with its value.
        problem: String,
    },
    /// A cylinder's two attachment points coincide at joint angle `q`, so its axis, length
    /// rate and moment arm are undefined there.
    #[error(
        "cylinder {cylinder}: attachment points coincide at q = {q} rad; the piston axis is undefined"
    )]
    Degenerate {
        /// 1-based cylinder (joint) number.
        cylinder: usize,
        /// The joint angle, rad.
        q: f64,
    },
    /// The moment arm vanishes (the piston axis passes through the joint) where a torque is
    /// asked for, so no finite piston force produces it.
    #[error(
        "cylinder {cylinder} at sample {sample}: the moment arm is zero (piston axis through the joint) but a torque of {torque} N·m is required"
    )]
    ZeroMomentArm {
        /// 1-based cylinder (joint) number.
        cylinder: usize,
        /// 1-based sample number of the history.
        sample: usize,
        /// The torque asked for, N·m.
        torque: f64,
    },
    /// The motion history is malformed (lengths disagree, values non-finite, time not
    /// increasing).
    #[error("history sample {sample}: {problem}")]
    History {
        /// 1-based sample number.
        sample: usize,
        /// What is wrong.
        problem: String,
    },
    /// A history file could not be read.
    #[error("cannot read {path}: {problem}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        problem: String,
    },
    /// A CSV history could not be parsed.
    #[error("{source_name}:{line}: {problem}")]
    Csv {
        /// The file name or `<stdin>`.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        problem: String,
    },
}

/// Checks that `value` is finite and positive, naming it in the error.
pub(crate) fn positive(what: impl Into<String>, value: f64) -> Result<f64, HydraulicsError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(HydraulicsError::Parameter {
            what: what.into(),
            problem: format!("must be a finite positive number, got {value}"),
        })
    }
}

/// Checks that `value` is finite, naming it in the error.
pub(crate) fn finite(what: impl Into<String>, value: f64) -> Result<f64, HydraulicsError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(HydraulicsError::Parameter {
            what: what.into(),
            problem: format!("must be a finite number, got {value}"),
        })
    }
}
