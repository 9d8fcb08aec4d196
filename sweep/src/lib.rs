//! Monte-Carlo robustness of the computed-torque controller (docs/sweep.md).
//!
//! The thesis tested model error with two cases, every matrix of the controller's model 25 %
//! over and 25 % under the plant's (§3.6.2, docs/model.md §8.4 scenario 4). A sweep draws
//! every physical parameter's error independently instead ([`perturbation`]), thousands of
//! times: each sample designs the controller (LQR gains and feedforward table) on the
//! perturbed vehicle's linear model F and runs the closed loop on the true plant, with the
//! settings of the thesis's model-error cases (linear plant, continuous controller, 5 s from
//! the desired state, integrated exactly per step). The [`Summary`] gives per-joint quantiles
//! of the mean and max tracking errors, the fraction of samples meeting the 1 % specification
//! and the worst sample's parameters.
//!
//! Samples run in parallel (rayon) and each is drawn from `(seed, index)` alone, so a sweep's
//! result does not depend on the thread count; [`Shard`] runs a deterministic slice of it and
//! [`Sweep::merge`] joins the slices into exactly the whole sweep's result.
//!
//! ```
//! use sweep::{Settings, Shard, Study};
//! let mut settings = Settings::model_error(2);
//! settings.seconds = 0.05;
//! let study = Study::new(&geometry::Vehicle::vcuuv(), &settings)?;
//! let sweep = study.run_shard(Shard::WHOLE, &|| {});
//! let summary = sweep.summary();
//! assert_eq!(summary.samples, 2);
//! let q = summary.mean_pos_err_quantiles.unwrap();
//! assert!(q.p50.iter().zip(&q.max).all(|(a, b)| a <= b));
//! # Ok::<(), sweep::SweepError>(())
//! ```

#![warn(missing_docs)]

mod output;
pub mod perturbation;
pub mod quantile;
mod shard;
pub mod study;
mod summary;

pub use output::OutputError;
pub use perturbation::Perturbation;
pub use shard::{Shard, ShardError};
pub use study::{
    DEFAULT_SEED, DEFAULT_SPREAD, FORMAT, MAX_DRAWS, Metrics, Parameter, SampleRecord, Settings,
    Study, Sweep, SweepError, SweepScenario,
};
pub use summary::{MergeError, Spec, Summary, WorstParameter, WorstSample};
