//! The files and the stream the analyses write: standard output, output folders, CSV tables.

use crate::error::CliError;
use nalgebra::DMatrix;
use std::io::Write;
use std::path::Path;

/// Writes `text` to standard output, reporting a closed pipe as an error.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|source| CliError::Io {
            path: "<stdout>".into(),
            source,
        })
}

/// Creates `dir` (and its parents) if missing.
pub fn output_dir(dir: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(|source| CliError::Io {
        path: dir.display().to_string(),
        source,
    })
}

/// Writes a CSV file with `header` and one row of numbers per entry of `rows`.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<(), CliError> {
    let io = |source: std::io::Error| CliError::Io {
        path: path.display().to_string(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(|e| io(e.into()))?;
    w.write_record(header).map_err(|e| io(e.into()))?;
    for row in rows {
        w.write_record(row.iter().map(|v| v.to_string()))
            .map_err(|e| io(e.into()))?;
    }
    w.flush().map_err(io)
}

/// Column names `{prefix}{j}{suffix}` for joints `1..=n`.
pub fn joint_columns(prefix: &str, suffix: &str, n: usize) -> impl Iterator<Item = String> {
    let (prefix, suffix) = (prefix.to_owned(), suffix.to_owned());
    (1..=n).map(move |j| format!("{prefix}{j}{suffix}"))
}

/// Rows of a matrix as nested vectors (for JSON).
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// Height (px) for `figure`: at least `base`, and enough that each stacked panel keeps a
/// readable plot (100 px) and room for its legend (25 px an entry), so that a 16-link
/// vehicle's one-panel-per-joint and one-curve-per-joint figures still render.
pub fn figure_height(figure: &figures::Figure, base: u32) -> u32 {
    let per_panel = figure
        .panels
        .iter()
        .map(|p| (25 * p.series.len() as u32).max(100))
        .fold(0, u32::max);
    base.max(400 + per_panel * figure.panels.len() as u32)
}
