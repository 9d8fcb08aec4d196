//! `fishdyn sweep`: Monte-Carlo robustness of the computed-torque controller (the [`sweep`]
//! crate; docs/sweep.md), and `fishdyn sweep merge` to join the shards of one sweep.
//!
//! Each sample draws every parameter's error independently (each link's mass, inertia and
//! centroid, each added-mass moment; uniform within `±--spread`), designs the controller on
//! the perturbed model and simulates the loop on the true plant. Prints the quantiles of the
//! mean and max tracking errors per joint, the fraction meeting the 1 % specification and the
//! worst sample. `--shard K/M` runs samples `[⌊K·N/M⌋, ⌊(K+1)·N/M⌋)` only (K from 0).
//!
//! With `--out DIR`: `sweep.csv` (one row per sample), `sweep_histogram.png` and
//! `sweep_samples.json` (what `merge` reads); a shard writes `sweep_shard{K}of{M}…` instead.
//!
//! With `--json`, one JSON object ([`sweep::Summary`]); keys (a public contract): `samples`,
//! `fraction_meeting_spec`, `mean_pos_err_quantiles` (rad) and `mean_vel_err_quantiles`
//! (rad/s), each `{p50, p90, p99, max}` of per-joint arrays, `worst_sample`; also
//! `max_pos_err_quantiles`, `max_vel_err_quantiles`, `meeting_spec`, `failed`,
//! `rejected_draws`, `samples_total`, `shard`, `spread`, `seed`, `seconds`, `spec`, `vehicle`, `scenario`,
//! `files`. The same seed gives the same JSON whatever `RAYON_NUM_THREADS` is, and merged
//! shards give the JSON of the whole sweep.

use fishdyn::table::Table;
use fishdyn::{CliError, GeometryArgs};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;
use sweep::{Settings, Shard, Study, Summary, Sweep, SweepError, SweepScenario};

/// `--scenario` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScenarioArg {
    /// Every parameter of the controller's model wrong by an independent factor.
    ModelError,
}

/// Arguments of `fishdyn sweep`.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    /// `merge`: join shard files.
    #[command(subcommand)]
    pub action: Option<Action>,
    /// Run a sweep (or one shard of it).
    #[command(flatten)]
    pub run: RunArgs,
}

/// What else `fishdyn sweep` does.
#[derive(clap::Subcommand, Debug)]
pub enum Action {
    /// Join the `sweep_shard*_samples.json` files of every shard of one sweep into the
    /// whole sweep's result (the same as running it at once).
    Merge(MergeArgs),
}

/// Arguments of `fishdyn sweep merge`.
#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The shards' sweep files, in any order.
    #[arg(required = true, value_name = "FILES")]
    pub files: Vec<PathBuf>,
    /// Directory for the merged CSV, histogram and sweep file.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Arguments of a sweep run.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// What is swept.
    #[arg(long, value_enum, default_value = "model-error")]
    pub scenario: ScenarioArg,
    /// Samples of the whole sweep (all shards together).
    #[arg(long, default_value_t = 1000)]
    pub samples: u64,
    /// Half-width of every parameter's relative error, uniform in [−spread, spread].
    #[arg(long, default_value_t = sweep::DEFAULT_SPREAD, allow_hyphen_values = true)]
    pub spread: f64,
    /// Seed: sample i depends only on (seed, i).
    #[arg(long, default_value_t = sweep::DEFAULT_SEED)]
    pub seed: u64,
    /// Length of every closed-loop run, s (a multiple of 0.25 ms).
    #[arg(long, value_name = "T", default_value_t = control::simulation::DEFAULT_DURATION, allow_hyphen_values = true)]
    pub seconds: f64,
    /// Run only shard K of M (K = 0 … M−1), e.g. `--shard $SLURM_ARRAY_TASK_ID/16`.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<Shard>,
    /// Directory for the CSV, histogram and sweep file (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `fishdyn sweep` or `fishdyn sweep merge`.
pub fn run(args: &Args) -> Result<(), CliError> {
    match &args.action {
        Some(Action::Merge(m)) => merge(m),
        None => sweep(&args.run),
    }
}

fn sweep(args: &RunArgs) -> Result<(), CliError> {
    let v = args.geometry.load_for_water()?;
    let settings = Settings {
        scenario: match args.scenario {
            ScenarioArg::ModelError => SweepScenario::ModelError,
        },
        samples: args.samples,
        spread: args.spread,
        seed: args.seed,
        seconds: args.seconds,
    };
    let study = Study::new(&v, &settings).map_err(|e| match e {
        SweepError::Setting { field, .. } => CliError::Argument {
            flag: match field {
                "spread" => "--spread",
                "samples" => "--samples",
                _ => "--seconds",
            },
            problem: e.to_string(),
        },
        other => other.into(),
    })?;
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let range = shard.range(settings.samples);
    let bar = progress(range.end - range.start);
    let started = Instant::now();
    let result = study.run_shard(shard, &|| bar.inc(1));
    bar.finish_and_clear();
    let elapsed = started.elapsed().as_secs_f64();
    finish(&result, args.out.as_ref(), args.json, Some(elapsed))
}

fn merge(args: &MergeArgs) -> Result<(), CliError> {
    let problem = |e: sweep::MergeError| CliError::Argument {
        flag: "FILES",
        problem: e.to_string(),
    };
    let parts = args
        .files
        .iter()
        .map(|p| Sweep::read(p).map(|s| (p.clone(), s)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(problem)?;
    let whole = Sweep::merge(parts).map_err(problem)?;
    finish(&whole, args.out.as_ref(), args.json, None)
}

/// A progress bar on standard error when it is a terminal, hidden otherwise.
fn progress(samples: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(samples);
    if let Ok(style) =
        ProgressStyle::with_template("fishdyn sweep [{bar:30}] {pos}/{len} {elapsed} (eta {eta})")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn finish(
    result: &Sweep,
    out: Option<&PathBuf>,
    json: bool,
    elapsed: Option<f64>,
) -> Result<(), CliError> {
    let mut summary = result.summary();
    if let Some(dir) = out {
        summary.files = result.write(dir)?;
    }
    if json {
        let text = serde_json::to_string_pretty(&summary)?;
        return fishdyn::output::print(&(text + "\n"));
    }
    fishdyn::output::print(&table(&summary, elapsed))
}

fn table(s: &Summary, elapsed: Option<f64>) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{} sweep of {}: {} samples{} (of {}), every parameter ±{} %, seed {}, {} s runs",
        s.scenario,
        s.vehicle,
        s.samples,
        s.shard.map(|k| format!(", shard {k}")).unwrap_or_default(),
        s.samples_total,
        s.spread * 100.0,
        s.seed,
        s.seconds
    );
    if let Some(e) = elapsed {
        let _ = writeln!(t, "ran in {e:.1} s");
    }
    let _ = writeln!(
        t,
        "meeting the 1 % specification (mean |pos err| ≤ {} rad and mean |vel err| ≤ {} rad/s on \
         every joint): {} of {} ({:.1} %); failed runs: {}; draws rejected as unphysical and \
         drawn again: {}",
        s.spec.mean_pos_err_rad,
        s.spec.mean_vel_err_rad_s,
        s.meeting_spec,
        s.samples,
        s.fraction_meeting_spec * 100.0,
        s.failed,
        s.rejected_draws
    );
    for (name, q) in [
        ("mean |position error| (rad)", &s.mean_pos_err_quantiles),
        ("max |position error| (rad)", &s.max_pos_err_quantiles),
        ("mean |velocity error| (rad/s)", &s.mean_vel_err_quantiles),
        ("max |velocity error| (rad/s)", &s.max_vel_err_quantiles),
    ] {
        let Some(q) = q else { continue };
        let mut table = Table::new(format!("\n{name}"), &["joint", "p50", "p90", "p99", "max"]);
        for j in 0..q.p50.len() {
            table.row(vec![
                (j + 1).to_string(),
                format!("{:.3e}", q.p50[j]),
                format!("{:.3e}", q.p90[j]),
                format!("{:.3e}", q.p99[j]),
                format!("{:.3e}", q.max[j]),
            ]);
        }
        t.push_str(&table.to_text());
    }
    if let Some(w) = &s.worst_sample {
        let _ = writeln!(
            t,
            "\nworst sample {}: {}",
            w.index,
            match (&w.spec_ratio, &w.failure) {
                (Some(r), _) => format!("largest mean error {r:.3} × its specification"),
                (None, Some(f)) => format!("failed: {f}"),
                (None, None) => String::new(),
            }
        );
        let mut table = Table::new(
            "",
            &[
                "parameter",
                "factor",
                "design value",
                "true value",
                "unit (SI)",
            ],
        );
        for p in &w.parameters {
            table.row(vec![
                p.name.to_string(),
                format!("{:.4}", p.factor),
                format!("{:.6e}", p.value),
                format!("{:.6e}", p.nominal),
                p.unit.to_string(),
            ]);
        }
        t.push_str(&table.to_text());
    }
    for f in &s.files {
        let _ = writeln!(t, "wrote {}", f.display());
    }
    t
}
