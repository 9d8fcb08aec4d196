//! `fishdyn compare`: joint torques of the thesis's model blocks along the desired
//! trajectory (docs/model.md §4–§6, thesis Figs. 2-15 to 2-18).
//!
//! Along `q_d(t)` of the gait (see `fishdyn kinematics`), over `--cycles` periods sampled at
//! `--rate` samples per second, it evaluates the torques the actuators supply (N·m):
//!
//! | key | model |
//! |---|---|
//! | `A` | full rigid-body model `H(q) q̈ + c(q, q̇)` (generated inverse dynamics) |
//! | `B` | linearized rigid-body model `H(0) q̈` |
//! | `Coriolis` | the Coriolis/centrifugal part `c(q, q̇)` of `A` alone |
//! | `C` | continuous Lighthill EBT along the prescribed spine ([`swim::lighthill`]) |
//! | `D` | discrete EBT, linear in the state: `Λ q̈ + Ω q̇ + E q` |
//! | `E` | full nonlinear model `A + C` |
//! | `F` | linear model `M q̈ + Ω q̇ + E q`, `M = Λ + H(0)` |
//!
//! Rigid-body and discrete-EBT terms come from the generated code (the embedded VCUUV's baked
//! module, or the run-time chain for a `--geometry` file). Into `--out` (default `./compare`,
//! created if needed) it writes `compare.csv` (`t_s`, then `{key}_tau{j}_N_m` for every key
//! above and joint `j`) and the figures `fig2-15_A_vs_B.png`, `fig2-16_coriolis.png`,
//! `fig2-17_C_vs_D.png`, `fig2-18_E_vs_F.png`. It prints the peak `|τ_j|` of every model and
//! the RMS difference of the pairs A−B, C−D, E−F per joint, in N·m and in·lbf.
//!
//! With `--json` it prints one JSON object instead of the tables (the files are still
//! written). Keys (a public contract): `peak_torque_nm` (`{"A": [..], "B", "Coriolis", "C",
//! "D", "E", "F"}`, per joint, max over the samples of `|τ_j|`, N·m), `rms_difference_nm`
//! (`{"A-B": [..], "C-D": [..], "E-F": [..]}`, per joint, root mean square over the samples
//! of the difference, N·m), and also `frequency_hz`, `cycles`, `samples` and `files`.

use fishdyn::files::kinematics::sample_times;
use fishdyn::files::torques::write_outputs;
use fishdyn::output::print;
use fishdyn::vehicle;
use fishdyn::{CliError, GeometryArgs};
use geometry::units::IN_LBF;
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::PathBuf;
use study::torques::{MODELS, PAIRS, evaluate};
use swim::gait::JointTrajectory;
use swim::lighthill::{ContinuousEbt, Quadrature};

/// Arguments of `fishdyn compare`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Number of gait periods compared (> 0; fractions allowed).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 2.0,
        allow_hyphen_values = true
    )]
    pub cycles: f64,
    /// Sampling rate, samples per second (> 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 200.0,
        allow_hyphen_values = true
    )]
    pub rate: f64,
    /// Output directory (created if missing); default `./compare`, and with `--json` no
    /// files unless given.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// Width of the label column of the tables, in terminal cells.
const LABEL_WIDTH: usize = 24;

/// `label` padded with spaces to [`LABEL_WIDTH`] terminal cells; combining diacritics
/// (U+0300–U+036F, the dots of q̇ and q̈) take no cell of their own.
fn padded(label: &str) -> String {
    let cells = label
        .chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count();
    format!("{label}{}", " ".repeat(LABEL_WIDTH.saturating_sub(cells)))
}

/// Formats one table row: a label, then per joint the value in N·m and in·lbf.
fn table_row(text: &mut String, label: &str, values: &[f64]) {
    text.push_str(&padded(label));
    for v in values {
        let _ = write!(text, "  {:>9.3} {:>9.2}", v, v / IN_LBF);
    }
    text.push('\n');
}

/// The two header lines of a table: joint numbers, then units.
fn table_header(text: &mut String, first: &str, n: usize) {
    text.push_str(&padded(first));
    for j in 1..=n {
        let _ = write!(text, "  {:>19}", format!("joint {j}"));
    }
    text.push('\n');
    text.push_str(&padded(""));
    for _ in 0..n {
        let _ = write!(text, "  {:>9} {:>9}", "N·m", "in·lbf");
    }
    text.push('\n');
}

/// Runs `fishdyn compare`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load_for_water()?;
    let model = vehicle::model(&v)?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let ebt = ContinuousEbt::from_vehicle(&v, Quadrature::default())?;
    let n = trajectory.joints();
    let times = sample_times(trajectory.period(), args.cycles, args.rate)?;
    let histories = evaluate(&*model, &trajectory, &ebt, &times)?;
    let frequency = trajectory.spine().frequency();
    let span = format!("{} cycles at {frequency} Hz", args.cycles);

    let out_dir = match (&args.out, args.json) {
        (Some(dir), _) => Some(dir.clone()),
        (None, false) => Some(PathBuf::from("compare")),
        (None, true) => None,
    };
    let files: Vec<String> = match &out_dir {
        Some(dir) => write_outputs(dir, &histories, &v.name, &span)?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };

    let peaks: Vec<Vec<f64>> = (0..MODELS.len()).map(|m| histories.peak(m)).collect();
    let rms: Vec<Vec<f64>> = PAIRS
        .iter()
        .map(|&(a, b)| histories.rms_difference(a, b))
        .collect();
    if args.json {
        let mut peak = Map::new();
        for ((key, _, _), p) in MODELS.iter().zip(&peaks) {
            peak.insert((*key).to_owned(), json!(p));
        }
        let mut difference = Map::new();
        for (&(a, b), r) in PAIRS.iter().zip(&rms) {
            difference.insert(format!("{}-{}", MODELS[a].0, MODELS[b].0), json!(r));
        }
        let out = json!({
            "frequency_hz": frequency,
            "cycles": args.cycles,
            "samples": times.len(),
            "peak_torque_nm": Value::Object(peak),
            "rms_difference_nm": Value::Object(difference),
            "files": files,
            "evaluator": model.evaluator(),
        });
        return print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ));
    }

    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: joint torques along the desired trajectory, {span}, {} samples (dynamics: {})",
        v.name,
        times.len(),
        model.evaluator()
    );
    let _ = writeln!(text, "\nPeak |τ_j| (N·m and in·lbf)");
    table_header(&mut text, "model", n);
    for ((key, formula, _), p) in MODELS.iter().zip(&peaks) {
        table_row(&mut text, &format!("{key}: {formula}"), p);
    }
    let _ = writeln!(
        text,
        "\nRMS difference between paired models (N·m and in·lbf)"
    );
    table_header(&mut text, "pair", n);
    for (&(a, b), r) in PAIRS.iter().zip(&rms) {
        table_row(&mut text, &format!("{} − {}", MODELS[a].0, MODELS[b].0), r);
    }
    text.push('\n');
    for f in &files {
        let _ = writeln!(text, "Wrote {f}");
    }
    print(&text)
}
