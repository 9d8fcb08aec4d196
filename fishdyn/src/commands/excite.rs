//! `fishdyn excite`: design a periodic excitation trajectory for identification
//! (`ident::excite`; docs/model.md §12.8) and write it as CSV t, q, qd, qdd, U.

use fishdyn::{CliError, GeometryArgs};
use ident::excite::{self, Limits, Settings};
use std::path::PathBuf;

/// Arguments of `fishdyn excite`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Write the trajectory CSV here (default: standard output).
    #[arg(long, value_name = "FILE.csv")]
    pub out: Option<PathBuf>,
    /// Base frequency (Hz); default: the gait's.
    #[arg(long)]
    pub frequency: Option<f64>,
    /// Number of harmonics of the base frequency.
    #[arg(long, default_value_t = 4)]
    pub harmonics: usize,
    /// Speeds to swim the trajectory at (m/s, comma-separated); default: half and all of
    /// the gait speed.
    #[arg(long, value_delimiter = ',', num_args = 1)]
    pub speeds: Option<Vec<f64>>,
    /// Joint-angle limit (rad), the same for every joint.
    #[arg(long, default_value_t = 0.35)]
    pub max_angle: f64,
    /// Joint-rate limit (rad/s), the same for every joint.
    #[arg(long, default_value_t = 3.0)]
    pub max_rate: f64,
    /// Sampling rate of the CSV (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Periods per speed in the CSV.
    #[arg(long, default_value_t = 4)]
    pub periods: usize,
    /// Candidates the search tries.
    #[arg(long, default_value_t = 300)]
    pub iterations: usize,
    /// Seed of the search.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

/// Runs `fishdyn excite`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load_for_identification()?;
    let n = v.links.len();
    if !(args.rate.is_finite() && args.rate > 0.0) || args.periods == 0 {
        return Err(CliError::Argument {
            flag: "--rate",
            problem: "the sampling rate must be > 0 Hz and --periods ≥ 1".into(),
        });
    }
    let lengths: Vec<f64> = v.links.iter().map(|l| l.length).collect();
    let model =
        ident::NumericRegressor::new(&lengths).map_err(|source| CliError::NumericRegressor {
            vehicle: v.name.clone(),
            source,
        })?;
    let prior = symbolic::mechanics::regressor::standard_values(&v.links, &v.link_moments());
    let torque = control::actuator::ActuatorLimits::of_vehicle(&v)
        .ok()
        .map(|l| l.u_max().to_vec());
    let limits = Limits {
        angle: vec![args.max_angle; n],
        rate: vec![args.max_rate; n],
        torque: torque.clone(),
    };
    let settings = Settings {
        frequency: args.frequency.unwrap_or(v.gait.frequency),
        harmonics: args.harmonics,
        speeds: args
            .speeds
            .clone()
            .unwrap_or_else(|| vec![0.5 * v.gait.speed, v.gait.speed]),
        grid: 64,
        iterations: args.iterations,
        seed: args.seed,
    };
    let ex = excite::design(&model, &prior, &limits, &settings)?;
    let text = ident::data::to_csv(&ex.samples(args.rate, args.periods), false);
    eprintln!(
        "condition number {:.4e} ({} base parameters, {} harmonics of {} Hz, speeds {:?} m/s, torque limits {})",
        ex.condition_number,
        model.base_count(),
        settings.harmonics,
        settings.frequency,
        settings.speeds,
        if torque.is_some() {
            "from the vehicle's actuators"
        } else {
            "unchecked: the vehicle states none"
        }
    );
    match &args.out {
        Some(path) => std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        }),
        None => fishdyn::output::print(&text),
    }
}
