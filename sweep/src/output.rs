//! The files of a sweep: the sweep file (mergeable), a CSV of every sample and the histogram
//! figure.
//!
//! - `{stem}_samples.json`: the [`Sweep`] itself (format [`crate::FORMAT`]), what
//!   `fishdyn sweep merge` reads.
//! - `{stem}.csv`: one row per sample: `sample`, `draws` (see [`crate::MAX_DRAWS`]),
//!   `meets_spec` (0/1), `failure` (empty if the
//!   run completed), per joint `mean_pos_err{j}_rad`, `max_pos_err{j}_rad`,
//!   `mean_vel_err{j}_rad_s`, `max_vel_err{j}_rad_s` (empty for a failed sample), then the
//!   factor of every parameter, `{name}_factor` (dimensionless).
//! - `{stem}_histogram.png`: the distribution of every joint's mean position and velocity
//!   error as a fraction of the 1 % specification, the specification marked.
//!
//! `stem` is `sweep` for a whole sweep and `sweep_shard{K}of{M}` for shard K/M.

use crate::study::Sweep;
use control::simulation;
use figures::{Figure, FigureError, Panel, Rgb, Series};
use std::path::{Path, PathBuf};

/// Bins of the histogram.
const BINS: usize = 40;

/// Pixel size of the histogram.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

/// Why the files could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Writing a file failed.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The figure could not be rendered.
    #[error("{path}: {source}")]
    Figure {
        /// The file.
        path: PathBuf,
        /// Why.
        source: FigureError,
    },
}

impl Sweep {
    /// The file stem of this sweep or shard.
    pub fn stem(&self) -> String {
        if self.shard.is_whole() {
            "sweep".to_owned()
        } else {
            format!("sweep_shard{}of{}", self.shard.index, self.shard.count)
        }
    }

    /// Writes the sweep file, the CSV and the histogram into `dir` (created if missing);
    /// returns their paths.
    ///
    /// # Errors
    ///
    /// [`OutputError`] naming the file.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>, OutputError> {
        let io = |path: &Path| {
            let path = path.to_owned();
            move |source| OutputError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let stem = self.stem();
        let json = dir.join(format!("{stem}_samples.json"));
        let text = serde_json::to_string(self).map_err(|e| io(&json)(e.into()))?;
        std::fs::write(&json, text).map_err(io(&json))?;
        let csv = dir.join(format!("{stem}.csv"));
        self.write_csv(&csv).map_err(io(&csv))?;
        let png = dir.join(format!("{stem}_histogram.png"));
        self.histogram()
            .save_png(&png, FIGURE_SIZE.0, FIGURE_SIZE.1)
            .map_err(|source| OutputError::Figure {
                path: png.clone(),
                source,
            })?;
        Ok(vec![json, csv, png])
    }

    fn write_csv(&self, path: &Path) -> std::io::Result<()> {
        let mut w = csv::Writer::from_path(path)?;
        let n = self.joints;
        let mut header = vec![
            "sample".into(),
            "draws".into(),
            "meets_spec".into(),
            "failure".into(),
        ];
        for (metric, unit) in [
            ("mean_pos_err", "rad"),
            ("max_pos_err", "rad"),
            ("mean_vel_err", "rad_s"),
            ("max_vel_err", "rad_s"),
        ] {
            header.extend((1..=n).map(|j| format!("{metric}{j}_{unit}")));
        }
        header.extend(self.parameters.iter().map(|p| format!("{}_factor", p.name)));
        w.write_record(&header)?;
        for r in &self.records {
            let mut row = vec![
                r.index.to_string(),
                r.draws.to_string(),
                u8::from(r.meets_spec()).to_string(),
                r.failure.clone().unwrap_or_default(),
            ];
            match &r.metrics {
                Some(m) => {
                    for v in [
                        &m.mean_pos_err,
                        &m.max_pos_err,
                        &m.mean_vel_err,
                        &m.max_vel_err,
                    ] {
                        row.extend(v.iter().map(f64::to_string));
                    }
                }
                None => row.extend((0..4 * n).map(|_| String::new())),
            }
            row.extend(r.factors.factors().iter().map(f64::to_string));
            w.write_record(&row)?;
        }
        w.flush()
    }

    /// The histogram figure: per joint, the mean position (top) and velocity (bottom) errors
    /// of the completed samples divided by their specification, as bar outlines over
    /// [`BINS`] bins, and the specification (1) as a vertical line.
    pub fn histogram(&self) -> Figure {
        let n = self.joints;
        let completed: Vec<_> = self
            .records
            .iter()
            .filter_map(|r| r.metrics.as_ref())
            .collect();
        let failed = self.records.len() - completed.len();
        let title = format!(
            "{}: mean tracking errors of {} samples, every parameter ±{} % ({} failed)",
            self.vehicle,
            self.records.len(),
            self.settings.spread * 100.0,
            failed
        );
        let mut figure = Figure::new(title, "mean |error| ÷ 1 % specification");
        let panels: [(&str, f64, MetricOf); 2] = [
            ("position", simulation::SPEC_POSITION, |m| &m.mean_pos_err),
            ("velocity", simulation::SPEC_VELOCITY, |m| &m.mean_vel_err),
        ];
        let ratios: Vec<Vec<Vec<f64>>> = panels
            .iter()
            .map(|(_, spec, f)| {
                (0..n)
                    .map(|j| completed.iter().map(|m| f(m)[j] / spec).collect())
                    .collect()
            })
            .collect();
        let top = ratios
            .iter()
            .flatten()
            .flatten()
            .copied()
            .fold(1.0f64, f64::max);
        let width = top / BINS as f64;
        for ((name, spec, _), joints) in panels.iter().zip(&ratios) {
            let mut panel = Panel::new("samples").titled(format!(
                "mean |{name} error| (specification {spec} {})",
                if *name == "position" { "rad" } else { "rad/s" }
            ));
            let mut tallest = 0usize;
            for (j, values) in joints.iter().enumerate() {
                let mut counts = [0usize; BINS];
                for v in values {
                    counts[((v / width) as usize).min(BINS - 1)] += 1;
                }
                tallest = tallest.max(counts.iter().copied().max().unwrap_or(0));
                let (mut xs, mut ys) = (vec![0.0], vec![0.0]);
                for (b, &c) in counts.iter().enumerate() {
                    xs.extend([b as f64 * width, (b + 1) as f64 * width]);
                    ys.extend([c as f64, c as f64]);
                }
                xs.push(top);
                ys.push(0.0);
                panel.push(Series::new(format!("link {}", j + 1), xs, ys).joint(j + 1));
            }
            panel.push(
                Series::new(
                    "1 % specification",
                    vec![1.0, 1.0],
                    vec![0.0, tallest.max(1) as f64],
                )
                .rgb(Rgb(0, 0, 0))
                .dashed(),
            );
            figure.push(panel);
        }
        figure
    }
}

/// Reads one per-joint metric (rad or rad/s) of a sample.
type MetricOf = fn(&crate::Metrics) -> &[f64];
