//! One identification run (docs/model.md §12): read the data, fill in derivatives,
//! fit the base parameters, check them, and predict a validation record.

use crate::consistency::{self, Violation};
use crate::data::{self, DataError, Sample};
use crate::fit::{self, Fit, FitError, Prediction};
use crate::regressor::{ModelError, NumericRegressor};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why an identification failed: one readable line each.
#[derive(Debug, Error)]
pub enum IdentError {
    /// The regressor could not be built.
    #[error("{0}")]
    Model(#[from] ModelError),
    /// A measurement file was refused.
    #[error("{0}")]
    Data(#[from] DataError),
    /// The fit failed (too few samples, rank deficiency, NaN); names the file.
    #[error("{path}: {source}")]
    Fit {
        /// The data file.
        path: String,
        /// Why.
        source: FitError,
    },
}

/// What to identify from.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// The measurement CSV.
    pub data: PathBuf,
    /// A second record to validate on.
    pub validate: Option<PathBuf>,
    /// The swimming speed U (m/s) when the files have no `U` column.
    pub speed: Option<f64>,
    /// Half-width h of the differentiating filter (samples); default from the step.
    pub half_width: Option<usize>,
}

/// The result.
#[derive(Clone, Debug)]
pub struct Identification {
    /// The regressor the fit used.
    pub model: NumericRegressor,
    /// The fit.
    pub fit: Fit,
    /// The prediction on the validation record.
    pub validation: Option<Prediction>,
    /// Broken physical-consistency rules.
    pub violations: Vec<Violation>,
    /// The mean swimming speed U of the fitted record, m/s (its `U` column, or the speed
    /// given): the speed a model of the fit must swim at to reproduce the record.
    pub speed: f64,
}

fn samples(path: &Path, n: usize, o: &Options) -> Result<Vec<Sample>, DataError> {
    data::read(path, n)?.samples(o.speed, o.half_width)
}

/// Identifies a chain of the given link lengths (m) from `options.data`.
///
/// # Errors
///
/// [`IdentError`], naming the file and what was wrong.
pub fn identify(lengths: &[f64], options: &Options) -> Result<Identification, IdentError> {
    let model = NumericRegressor::new(lengths)?;
    let n = model.links();
    let data = samples(&options.data, n, options)?;
    let fit = fit::fit(&model, &data).map_err(|source| IdentError::Fit {
        path: options.data.display().to_string(),
        source,
    })?;
    let validation = match &options.validate {
        Some(p) => Some(fit::predict(&model, &fit.beta, &samples(p, n, options)?)),
        None => None,
    };
    let violations = consistency::check(&model, &fit.beta, &fit.std);
    let speed = data.iter().map(|s| s.u).sum::<f64>() / data.len().max(1) as f64;
    Ok(Identification {
        model,
        fit,
        validation,
        violations,
        speed,
    })
}
