//! What a sweep found: quantiles, the fraction meeting the specification, the worst sample;
//! and the merge of shards.

use crate::quantile::Quantiles;
use crate::shard::Shard;
use crate::study::{FORMAT, Metrics, SampleRecord, Sweep};
use control::simulation;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The 1 % specification the samples are held to (docs/model.md §8.3).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spec {
    /// Mean |position error| bound, rad.
    pub mean_pos_err_rad: f64,
    /// Mean |velocity error| bound, rad/s.
    pub mean_vel_err_rad_s: f64,
}

/// One parameter of the worst sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstParameter {
    /// `link{j}.{field}`.
    pub name: String,
    /// SI unit.
    pub unit: String,
    /// The true value, SI.
    pub nominal: f64,
    /// The factor the design model used (dimensionless).
    pub factor: f64,
    /// The design model's value, `nominal × factor`, SI.
    pub value: f64,
}

/// The sample farthest from the specification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorstSample {
    /// Its index.
    pub index: u64,
    /// Its largest mean error as a fraction of the specification (null if it failed).
    pub spec_ratio: Option<f64>,
    /// Whether it meets the specification.
    pub meets_spec: bool,
    /// Its metrics (null if it failed).
    pub metrics: Option<Metrics>,
    /// Why it failed, if it did.
    pub failure: Option<String>,
    /// The design model's parameters.
    pub parameters: Vec<WorstParameter>,
}

/// The result of a sweep or shard, as `fishdyn sweep --json` prints it. Keys (a public
/// contract): `samples`, `fraction_meeting_spec`, `mean_pos_err_quantiles` (rad) and
/// `mean_vel_err_quantiles` (rad/s), `max_pos_err_quantiles`, `max_vel_err_quantiles`, each
/// `{p50, p90, p99, max}` of per-joint arrays (null when no sample completed), and
/// `worst_sample`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The vehicle's name.
    pub vehicle: String,
    /// `model-error`.
    pub scenario: &'static str,
    /// Samples summarized (the shard's, or the whole sweep's).
    pub samples: u64,
    /// Samples of the whole sweep.
    pub samples_total: u64,
    /// The shard (null for the whole sweep, whether run at once or merged).
    pub shard: Option<Shard>,
    /// Spread of the factors (dimensionless).
    pub spread: f64,
    /// Seed.
    pub seed: u64,
    /// Run length, s.
    pub seconds: f64,
    /// The specification.
    pub spec: Spec,
    /// Fraction of the samples meeting it on every joint (failed samples do not).
    pub fraction_meeting_spec: f64,
    /// Samples meeting it.
    pub meeting_spec: u64,
    /// Samples whose design or closed loop failed.
    pub failed: u64,
    /// Draws rejected as no physical model and drawn again, over all samples
    /// ([`crate::study::MAX_DRAWS`]).
    pub rejected_draws: u64,
    /// Quantiles of the mean |position error|, rad, per joint.
    pub mean_pos_err_quantiles: Option<Quantiles>,
    /// Quantiles of the mean |velocity error|, rad/s, per joint.
    pub mean_vel_err_quantiles: Option<Quantiles>,
    /// Quantiles of the max |position error|, rad, per joint.
    pub max_pos_err_quantiles: Option<Quantiles>,
    /// Quantiles of the max |velocity error|, rad/s, per joint.
    pub max_vel_err_quantiles: Option<Quantiles>,
    /// The sample with the largest [`SampleRecord::spec_ratio`] (the lowest index among
    /// equals; a failed sample ranks above every completed one).
    pub worst_sample: Option<WorstSample>,
    /// Files written (with `--out`).
    pub files: Vec<PathBuf>,
}

/// Why shards cannot be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// No files given.
    #[error("no sweep files to merge")]
    Empty,
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A file is not a sweep file.
    #[error("{path}: not a sweep file: {source}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Why (with line and column).
        source: serde_json::Error,
    },
    /// A file is of another format version.
    #[error("{path}: format `{found}`, expected `{FORMAT}`")]
    Format {
        /// The file.
        path: PathBuf,
        /// Its format.
        found: String,
    },
    /// A file belongs to another sweep than the first.
    #[error("{path}: {field} differs from {first}'s: a shard of another sweep")]
    Mismatch {
        /// The file.
        path: PathBuf,
        /// The first file.
        first: PathBuf,
        /// Which field differs.
        field: &'static str,
    },
    /// A file's records are not its shard's samples.
    #[error("{path}: holds {found} samples, shard {shard} of {total} has {expected}")]
    Incomplete {
        /// The file.
        path: PathBuf,
        /// Its shard.
        shard: Shard,
        /// Samples of the whole sweep.
        total: u64,
        /// Samples the shard should hold.
        expected: u64,
        /// Samples it holds.
        found: usize,
    },
    /// Two files are the same shard.
    #[error("{path}: shard {shard} given twice (also {other})")]
    Duplicate {
        /// The file.
        path: PathBuf,
        /// The other file.
        other: PathBuf,
        /// The shard.
        shard: Shard,
    },
    /// Shards are missing.
    #[error("shards {missing:?} of {count} are missing")]
    Missing {
        /// Their indices.
        missing: Vec<u64>,
        /// The shard count.
        count: u64,
    },
}

impl Sweep {
    /// The summary of these samples.
    pub fn summary(&self) -> Summary {
        let n = self.joints;
        let completed: Vec<&Metrics> = self
            .records
            .iter()
            .filter_map(|r| r.metrics.as_ref())
            .collect();
        let column = |f: fn(&Metrics) -> &[f64]| {
            let rows: Vec<&[f64]> = completed.iter().map(|m| f(m)).collect();
            Quantiles::of(&rows, n)
        };
        let meeting = self.records.iter().filter(|r| r.meets_spec()).count() as u64;
        let samples = self.records.len() as u64;
        let worst = self
            .records
            .iter()
            .reduce(|w, r| {
                if r.spec_ratio() > w.spec_ratio() {
                    r
                } else {
                    w
                }
            })
            .map(|r| self.worst(r));
        Summary {
            vehicle: self.vehicle.clone(),
            scenario: self.settings.scenario.name(),
            samples,
            samples_total: self.settings.samples,
            shard: (!self.shard.is_whole()).then_some(self.shard),
            spread: self.settings.spread,
            seed: self.settings.seed,
            seconds: self.settings.seconds,
            spec: Spec {
                mean_pos_err_rad: simulation::SPEC_POSITION,
                mean_vel_err_rad_s: simulation::SPEC_VELOCITY,
            },
            fraction_meeting_spec: if samples == 0 {
                0.0
            } else {
                meeting as f64 / samples as f64
            },
            meeting_spec: meeting,
            failed: samples - completed.len() as u64,
            rejected_draws: self.records.iter().map(|r| u64::from(r.draws - 1)).sum(),
            mean_pos_err_quantiles: column(|m| &m.mean_pos_err),
            mean_vel_err_quantiles: column(|m| &m.mean_vel_err),
            max_pos_err_quantiles: column(|m| &m.max_pos_err),
            max_vel_err_quantiles: column(|m| &m.max_vel_err),
            worst_sample: worst,
            files: Vec::new(),
        }
    }

    fn worst(&self, r: &SampleRecord) -> WorstSample {
        WorstSample {
            index: r.index,
            spec_ratio: r.metrics.as_ref().map(Metrics::spec_ratio),
            meets_spec: r.meets_spec(),
            metrics: r.metrics.clone(),
            failure: r.failure.clone(),
            parameters: self
                .parameters
                .iter()
                .zip(r.factors.factors())
                .map(|(p, &factor)| WorstParameter {
                    name: p.name.clone(),
                    unit: p.unit.clone(),
                    nominal: p.nominal,
                    factor,
                    value: p.nominal * factor,
                })
                .collect(),
        }
    }

    /// Reads a sweep file (the JSON [`Sweep`] that `--out` writes).
    ///
    /// # Errors
    ///
    /// [`MergeError::Io`], [`MergeError::Parse`] (with line and column),
    /// [`MergeError::Format`].
    pub fn read(path: &Path) -> Result<Sweep, MergeError> {
        let text = std::fs::read_to_string(path).map_err(|source| MergeError::Io {
            path: path.to_owned(),
            source,
        })?;
        let sweep: Sweep = serde_json::from_str(&text).map_err(|source| MergeError::Parse {
            path: path.to_owned(),
            source,
        })?;
        if sweep.format != FORMAT {
            return Err(MergeError::Format {
                path: path.to_owned(),
                found: sweep.format,
            });
        }
        Ok(sweep)
    }

    /// The whole sweep from all of its shards, each with the path it came from (for
    /// messages), in any order. The result equals the sweep run at once.
    ///
    /// # Errors
    ///
    /// [`MergeError::Empty`], [`MergeError::Mismatch`] if the shards are of different sweeps
    /// (vehicle, settings, shard count, parameters), [`MergeError::Incomplete`],
    /// [`MergeError::Duplicate`], [`MergeError::Missing`].
    pub fn merge(shards: Vec<(PathBuf, Sweep)>) -> Result<Sweep, MergeError> {
        let Some((first_path, first)) = shards.first() else {
            return Err(MergeError::Empty);
        };
        let (first_path, first) = (first_path.clone(), first.clone());
        let count = first.shard.count;
        let mut slots: Vec<Option<(PathBuf, Vec<SampleRecord>)>> =
            (0..count).map(|_| None).collect();
        for (path, s) in shards {
            let mismatch = |field| MergeError::Mismatch {
                path: path.clone(),
                first: first_path.clone(),
                field,
            };
            if s.vehicle != first.vehicle {
                return Err(mismatch("vehicle"));
            }
            if s.settings != first.settings {
                return Err(mismatch("settings"));
            }
            if s.shard.count != count {
                return Err(mismatch("shard count"));
            }
            if s.parameters != first.parameters || s.joints != first.joints {
                return Err(mismatch("parameters"));
            }
            let range = s.shard.range(s.settings.samples);
            let indices_match = s.records.len() as u64 == range.end - range.start
                && s.records
                    .iter()
                    .zip(range.clone())
                    .all(|(r, i)| r.index == i);
            if !indices_match {
                return Err(MergeError::Incomplete {
                    path,
                    shard: s.shard,
                    total: s.settings.samples,
                    expected: range.end - range.start,
                    found: s.records.len(),
                });
            }
            let slot = &mut slots[s.shard.index as usize];
            if let Some((other, _)) = slot {
                return Err(MergeError::Duplicate {
                    other: other.clone(),
                    path,
                    shard: s.shard,
                });
            }
            *slot = Some((path, s.records));
        }
        let missing: Vec<u64> = (0..count)
            .filter(|&k| slots[k as usize].is_none())
            .collect();
        if !missing.is_empty() {
            return Err(MergeError::Missing { missing, count });
        }
        Ok(Sweep {
            shard: Shard::WHOLE,
            records: slots.into_iter().flatten().flat_map(|(_, r)| r).collect(),
            ..first
        })
    }
}
