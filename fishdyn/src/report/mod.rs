//! The thesis's analysis reproduced on one geometry, in one folder (`fishdyn report`).
//!
//! [`write`] writes into a folder (`fishdyn report --out`, default `./report`) every figure the project
//! reproduces, each with the CSV behind it, and `report.md` plus a self-contained
//! `report.html` (figures embedded, styles inline, nothing loaded from elsewhere) with the
//! tables: the model matrices, the gains next to the thesis's, tracking metrics next to the
//! thesis's claims, hydraulic sizing next to Table C.2, the generated code's operation counts
//! and every interpretation made where the thesis is ambiguous.
//!
//! The files, for a chain of any length (the thesis's figure numbers in the names):
//!
//! | section | files |
//! |---|---|
//! | kinematics | `kinematics.csv`, `tail_shape.csv`, `fig2-2_tail_shape.png`, `fig2-14_joint_angles.png` |
//! | torques A–F | `compare.csv`, `fig2-15_A_vs_B.png`, `fig2-16_coriolis.png`, `fig2-17_C_vs_D.png`, `fig2-18_E_vs_F.png` |
//! | integrator LQR | `lqr_step.csv`, `fig3-2_lqr_step.png`, `lqr_tracking.csv`, `fig3-3_lqr_positions.png` … `fig3-6_lqr_errors.png` |
//! | computed torque | per run of [`control::RUNS`], `{stem}.csv` and `{stem}_{positions,velocities,errors,efforts,feedback}.png`, with `_noise`/`_disturbance` where they apply (a run that diverges is shown up to just before its divergence) |
//! | Monte-Carlo model error (`robustness::SAMPLES` samples, seed `sweep::DEFAULT_SEED`) | `sweep.csv`, `sweep_samples.json`, `sweep_histogram.png` |
//! | hydraulics (with a `[hydraulics]` table) | `gait_hydraulics.csv`, `gait_fig_c1_…png` … `gait_fig_c6_…png`, and the same with prefix `appendix_c_` |
//! | swimming free (with a `[forebody]` table) | `free_gait.csv`, `free_bias_plus10.csv`, `free_bias_minus10.csv`, `free_heading_step.csv`, `free_paths.png`, `free_heading_speed.png`, `free_recoil.png`, `free_heading_step.png` |
//! | the thesis's published numbers (a four-link VCUUV) | a table only (`fishdyn thesis --out` draws the thesis's axes) |
//! | documents | `report.md`, `report.html` |
//!
//! A progress bar is drawn on standard error while it runs, only when that is a terminal.
//! At the end it prints the headline findings and the folder's path.

mod control;
mod document;
mod free;
mod generated;
mod interpretations;
mod model;
mod motion;
mod plant;
mod robustness;
mod thesis;
mod thesis_scale;

use crate::error::CliError;
use crate::output::output_dir;
use crate::vehicle::GeometryArgs;
use crate::vehicle::limits;
use ::control::actuator::ActuatorLimits;
use ::control::computed_torque::ComputedTorque;
use ::control::lqr::JointErrorBounds;
use ::control::plant::LinearModel;
use document::{Document, Table};
use geometry::Vehicle;
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::{Complex, DMatrix};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;
use study::design::linear_model;
use swim::gait::JointTrajectory;

/// What every section works from.
pub struct Context {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Whether it is the embedded VCUUV (its baked module, and the thesis's own tables apply).
    pub embedded: bool,
    /// Its generated dynamics.
    pub model: crate::vehicle::Model,
    /// Its linear model F.
    pub linear: LinearModel,
    /// The desired joint trajectories of its gait.
    pub trajectory: JointTrajectory,
    /// Its actuator limits (docs/model.md §7).
    pub limits: ActuatorLimits,
    /// The computed-torque controller designed on `linear` with the thesis's bounds (§3.6).
    pub controller: ComputedTorque,
    /// The report's folder.
    pub dir: PathBuf,
    /// One line per headline finding, for the top of the report and the terminal.
    pub findings: Vec<String>,
    /// Every data and figure file written, in order.
    pub files: Vec<PathBuf>,
}

impl Context {
    /// Notes files written into the report's folder.
    pub fn record(&mut self, files: &[PathBuf]) {
        self.files.extend_from_slice(files);
    }
}

/// The file name of `path` (the report's files all sit in one folder).
pub fn file_name(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// `v` with four significant digits, in scientific notation outside [10⁻³, 10⁵).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.3e}")
    } else {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    }
}

/// `(ours − reference) / reference` as a signed percentage.
pub fn percent(ours: f64, reference: f64) -> String {
    if reference == 0.0 {
        "—".into()
    } else {
        format!("{:+.1} %", 100.0 * (ours - reference) / reference)
    }
}

/// A complex number `a ± bj` with three decimals.
pub fn complex(c: Complex<f64>) -> String {
    ::control::stability::complex_with(c, |v| format!("{v:.3}"))
}

/// `m` as a table with one row per row of `m`, labelled `rows`, and columns `columns`.
pub fn matrix_table(caption: &str, m: &DMatrix<f64>, rows: &[String], columns: &[String]) -> Table {
    let mut header = vec![String::new()];
    header.extend(columns.iter().cloned());
    let mut t = Table::with_header(caption, header);
    for (i, label) in rows.iter().enumerate().take(m.nrows()) {
        let mut row = vec![label.clone()];
        row.extend((0..m.ncols()).map(|j| num(m[(i, j)])));
        t.row(row);
    }
    t
}

/// The progress bar: drawn on standard error only when it is a terminal.
struct Progress(ProgressBar);

impl Progress {
    fn new(steps: u64) -> Self {
        if !std::io::stderr().is_terminal() {
            return Self(ProgressBar::hidden());
        }
        let bar = ProgressBar::new(steps);
        if let Ok(style) =
            ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {elapsed} {wide_msg}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        bar.set_prefix("fishdyn report");
        Self(bar)
    }

    /// Starts the next step, described by `what`.
    fn step(&self, what: &str) {
        if self.0.message().is_empty() {
            self.0.set_message(what.to_owned());
        } else {
            self.0.inc(1);
            self.0.set_message(what.to_owned());
        }
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// Steps of the progress bar: model, kinematics, torques, LQR, each computed-torque run, the
/// digital-rate study, the Monte-Carlo sweep, hydraulics, generated code, swimming free, the
/// thesis's load scale, the thesis's published numbers, documents.
const STEPS: u64 = 12 + control::RUNS.len() as u64;

/// The report written: what it found and how many files it wrote, for the terminal.
pub struct Written {
    /// Everything the sections worked from, with the headline findings and the data files.
    pub context: Context,
    /// Files written, `report.md` and `report.html` included.
    pub files: usize,
    /// Wall-clock time of the whole report, s.
    pub seconds: f64,
}

/// Writes the whole report on the vehicle of `geometry` into `out` (created if missing; files
/// of an earlier report are overwritten), with a progress bar on a terminal.
pub fn write(geometry: &GeometryArgs, out: &Path) -> Result<Written, CliError> {
    let started = Instant::now();
    let progress = Progress::new(STEPS);
    let result = build(geometry, out, &progress);
    progress.finish();
    let (context, files) = result?;
    Ok(Written {
        context,
        files,
        seconds: started.elapsed().as_secs_f64(),
    })
}

/// What the sections work from for `vehicle` (`embedded`: the embedded VCUUV), writing into
/// `out`, created if missing.
fn context(vehicle: Vehicle, embedded: bool, out: &Path) -> Result<Context, CliError> {
    // From [actuators] or the cylinders; with neither, refused before anything is written.
    let limits = limits(&vehicle)?;
    let (model, linear) = linear_model(&vehicle)?;
    let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    let controller = ComputedTorque::design(&linear, &limits, &JointErrorBounds::THESIS)?;
    output_dir(out)?;
    Ok(Context {
        vehicle,
        embedded,
        model,
        linear,
        trajectory,
        limits,
        controller,
        dir: out.to_path_buf(),
        findings: Vec::new(),
        files: Vec::new(),
    })
}

/// Builds the whole report; returns the context and the number of files written.
fn build(
    geometry: &GeometryArgs,
    out: &Path,
    progress: &Progress,
) -> Result<(Context, usize), CliError> {
    progress.step("model");
    let ctx = context(geometry.load_for_water()?, geometry.is_embedded(), out)?;
    // The figures are drawn and written by a background thread while the sections compute
    // on; they are all on disk before the documents embed them.
    let (sections, figures) = figures::rendering_in_background(|| sections(ctx, progress));
    let (ctx, body) = sections?;
    figures?;
    progress.step("documents");
    documents(geometry, out, ctx, body)
}

/// Every section of the report, in order, into one body.
fn sections(mut ctx: Context, progress: &Progress) -> Result<(Context, Document), CliError> {
    let mut body = Document::default();
    model::section(&mut ctx, &mut body)?;
    progress.step("kinematics");
    motion::kinematics(&mut ctx, &mut body)?;
    progress.step("torques of models A–F");
    motion::torques(&mut ctx, &mut body)?;
    progress.step("LQR designs");
    control::lqr(&mut ctx, &mut body)?;
    control::tracking(&mut ctx, &mut body, &|what| progress.step(what))?;
    progress.step("Monte-Carlo model error");
    robustness::section(&mut ctx, &mut body)?;
    progress.step("hydraulics");
    plant::section(&mut ctx, &mut body)?;
    progress.step("generated code");
    generated::section(&mut ctx, &mut body)?;
    progress.step("swimming free");
    free::section(&mut ctx, &mut body)?;
    progress.step("the thesis's load scale");
    thesis_scale::section(&mut ctx, &mut body)?;
    progress.step("the thesis's published numbers");
    thesis::section(&mut ctx, &mut body)?;
    interpretations::section(&mut body)?;
    Ok((ctx, body))
}

/// `report.md` and `report.html` of the sections' `body`; returns the context and the number
/// of files written.
fn documents(
    geometry: &GeometryArgs,
    out: &Path,
    ctx: Context,
    body: Document,
) -> Result<(Context, usize), CliError> {
    let mut doc = Document::default();
    let title = format!(
        "{}: modelling and control of a fish-like vehicle, reproduced",
        ctx.vehicle.name
    );
    doc.heading(1, &title);
    doc.paragraph(format!(
        "Generated by `fishdyn report` (fishdyn {}) from {}. It reproduces the analysis of \
         T. A. Trapp, “Modeling and Control of a Fish-Like Vehicle” (MIT, 1998) — Maple, MATLAB \
         and Simulink replaced by exact symbolic derivation, generated Rust and closed-loop \
         simulation — and says where the result agrees with the thesis and where it does not. \
         SI units, with the thesis's units beside them where it used them.",
        env!("CARGO_PKG_VERSION"),
        match geometry.path() {
            Some(p) => format!("the geometry file `{}`", p.display()),
            None => "the embedded VCUUV geometry".into(),
        }
    ));
    doc.heading(2, "Summary");
    doc.list(ctx.findings.clone());
    doc.blocks.extend(body.blocks);
    files_section(&mut doc, &ctx);

    let md = out.join("report.md");
    write_file(&md, &doc.to_markdown())?;
    let html = doc
        .to_html(&title, out)
        .map_err(|(path, source)| CliError::Io { path, source })?;
    let html_path = out.join("report.html");
    write_file(&html_path, &html)?;
    let written = ctx.files.len() + 2;
    Ok((ctx, written))
}

/// The closing list of every file in the folder.
fn files_section(doc: &mut Document, ctx: &Context) {
    doc.heading(2, "Files");
    doc.paragraph(format!(
        "Everything in this folder, {} files besides `report.md` and `report.html`. CSV columns \
         are named with their units (`_rad`, `_N_m`, `_psi`, …); times in seconds.",
        ctx.files.len()
    ));
    doc.list(
        ctx.files
            .iter()
            .map(|f| format!("`{}`", file_name(f)))
            .collect(),
    );
}

fn write_file(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// What the sections' unit tests share: a context on a vehicle in a scratch folder, and the
/// look-up of a rendered table's cells.
#[cfg(test)]
pub(crate) mod testing {
    use super::document::{Block, Document, Table};
    use super::{Context, context};
    use geometry::Vehicle;
    use std::path::PathBuf;

    /// A scratch folder, removed when dropped.
    pub struct Scratch(pub PathBuf);

    impl Drop for Scratch {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    /// The context of `vehicle` (`embedded`: treat it as the embedded VCUUV, whose thesis
    /// columns then appear) writing into a fresh scratch folder named after `tag`.
    pub fn context_of(vehicle: Vehicle, embedded: bool, tag: &str) -> (Context, Scratch) {
        let dir =
            std::env::temp_dir().join(format!("fishdyn-report-unit-{}-{tag}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let ctx = context(vehicle, embedded, &dir).expect("report context");
        (ctx, Scratch(dir))
    }

    /// The embedded VCUUV's context.
    pub fn vcuuv(tag: &str) -> (Context, Scratch) {
        context_of(Vehicle::vcuuv(), true, tag)
    }

    /// The tables of `doc`, in order.
    pub fn tables(doc: &Document) -> Vec<&Table> {
        doc.blocks
            .iter()
            .filter_map(|b| match b {
                Block::Table(t) => Some(t),
                _ => None,
            })
            .collect()
    }

    /// The table whose caption starts with `caption`.
    #[track_caller]
    pub fn table<'a>(doc: &'a Document, caption: &str) -> &'a Table {
        tables(doc)
            .into_iter()
            .find(|t| t.caption.starts_with(caption))
            .unwrap_or_else(|| panic!("no table `{caption}…`"))
    }

    /// The cell of `table` in the row whose first cell is `row` and the column headed `column`.
    #[track_caller]
    pub fn cell<'a>(table: &'a Table, row: &str, column: &str) -> &'a str {
        let c = table
            .header
            .iter()
            .position(|h| h == column)
            .unwrap_or_else(|| panic!("no column `{column}` in {:?}", table.header));
        let r = table
            .rows
            .iter()
            .find(|r| r[0] == row)
            .unwrap_or_else(|| panic!("no row `{row}` in `{}`", table.caption));
        &r[c]
    }

    /// The paragraphs of `doc`, joined by newlines.
    pub fn text(doc: &Document) -> String {
        doc.blocks
            .iter()
            .filter_map(|b| match b {
                Block::Paragraph(p) => Some(p.as_str()),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// The number a cell starts with (`"1265"`, `"-1.000e-7"`, `"0.115 body lengths"`).
    #[track_caller]
    pub fn number(cell: &str) -> f64 {
        let end = cell
            .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
            .unwrap_or(cell.len());
        cell[..end]
            .parse()
            .unwrap_or_else(|e| panic!("`{cell}` does not start with a number: {e}"))
    }

    /// Asserts that `cell`, printed with `digits` significant digits, is `value` rounded: within
    /// half a unit of its last digit (and a little more for the rounding of the test's own
    /// arithmetic).
    #[track_caller]
    pub fn printed(cell: &str, value: f64, digits: i32) {
        let got = number(cell);
        let unit = 10f64.powi(value.abs().log10().floor() as i32 - (digits - 1));
        assert!(
            (got - value).abs() <= 0.5 * unit * (1.0 + 1e-9) + 1e-12 * value.abs(),
            "cell `{cell}` is not {value} to {digits} digits"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_four_significant_digits() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1264.53), "1265");
        assert_eq!(num(3.25159), "3.252");
        assert_eq!(num(-0.0123456), "-0.01235");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(1.0e-7), "1.000e-7");
        assert_eq!(num(123456.0), "1.235e5");
    }

    #[test]
    fn percentages_and_complex_numbers() {
        assert_eq!(percent(39.4, 39.0), "+1.0 %");
        assert_eq!(percent(1.0, 0.0), "—");
        assert_eq!(complex(Complex::new(3.2, -0.55)), "3.200 − 0.550j");
        assert_eq!(complex(Complex::new(-1.0, 0.0)), "-1.000");
    }
}
