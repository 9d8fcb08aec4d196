//! `fishdyn`: derive, evaluate and analyse the dynamics of fish-like planar linkages.
//!
//! Every command works on the VCUUV geometry embedded in the binary unless
//! `--geometry FILE` names another ([`fishdyn::GeometryArgs`]). Errors print one line and exit
//! with status 2. The binary is only the command line: parsing, dispatch and printing live in
//! [`commands`], the analyses in the `fishdyn` library.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Dynamics of fish-like planar linkages, from geometry to controller.
#[derive(Parser, Debug)]
#[command(name = "fishdyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The thesis's analysis reproduced in one folder: every figure with its CSV, report.md
    /// and a self-contained report.html.
    Report(commands::report::Args),
    /// Print the embedded VCUUV geometry file, or `--example servo-robot` (copy it and edit it).
    Geometry(commands::geometry::Args),
    /// Convert a URDF of a planar serial chain into a geometry file (water, gait and depth
    /// written as marked placeholders).
    Import(commands::import::Args),
    /// Derive the symbolic dynamics: Jacobians, H, h_ijk, c and the EBT matrices.
    Derive(commands::derive::Args),
    /// Evaluate H, c, C, τ and the linear model at one state, as JSON (SI units).
    Eval(commands::eval::Args),
    /// Hydraulic plant along the default gait (or a CSV history), actuator limits, and the
    /// thesis's Appendix C sizing study (`--study appendix-c`).
    Hydraulics(commands::hydraulics::Args),
    /// Write the generated Rust for a geometry (or a generic chain) as a standalone file.
    Codegen(commands::codegen::Args),
    /// Desired joint trajectories of the gait: CSV, Figs. 2-2 and 2-14, amplitudes.
    Kinematics(commands::kinematics::Args),
    /// Swim free: the gait (plus a tail bias or a heading step) drives the floating forebody;
    /// speed, turn, recoil, torques; CSV and figures.
    Swim(commands::swim::Args),
    /// Torques of the model blocks A–F along the gait: CSV, Figs. 2-15 to 2-18, peaks, RMS.
    Compare(commands::compare::Args),
    /// LQR design on the linear model F: A, B, Q, R, K, closed-loop poles (`--integrator`:
    /// the 12-state design with its step and sinusoid responses).
    Lqr(commands::lqr::Args),
    /// Fit the base parameters of the regressor to measured torques (CSV), with standard
    /// deviations, validation and a physical-consistency check.
    Identify(commands::identify::Args),
    /// Design a periodic excitation trajectory for identification (CSV t, q, qd, qdd, U).
    Excite(commands::excite::Args),
    /// Closed-loop computed-torque tracking in a robustness scenario: metrics, CSV, Figs. 3-8 to 3-27.
    Simulate(commands::simulate::Args),
    /// Monte-Carlo robustness: every parameter of the controller's model wrong by an
    /// independent factor, thousands of closed loops, quantiles; `sweep merge` joins shards.
    Sweep(commands::sweep::Args),
    /// Every number the thesis publishes that fishdyn computes, on the calibrated VCUUV and on
    /// the as-printed reading, side by side (docs/model.md §14); `--out` draws the thesis's axes.
    Thesis(commands::thesis::Args),
}

/// A command-line usage error as one line: clap's message without its usage and `--help`
/// hint, continuation lines (possible values, missing arguments) joined onto it.
fn usage_line(e: &clap::Error) -> String {
    let rendered = e.render().to_string();
    let text = rendered.strip_prefix("error: ").unwrap_or(&rendered);
    text.lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // `--help` and `--version` print on standard output and succeed.
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprintln!("fishdyn: error: {}", usage_line(&e));
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Report(a) => commands::report::run(&a),
        Command::Geometry(a) => commands::geometry::run(&a),
        Command::Import(a) => commands::import::run(&a),
        Command::Derive(a) => commands::derive::run(&a),
        Command::Eval(a) => commands::eval::run(&a),
        Command::Hydraulics(a) => commands::hydraulics::run(&a),
        Command::Codegen(a) => commands::codegen::run(&a),
        Command::Kinematics(a) => commands::kinematics::run(&a),
        Command::Swim(a) => commands::swim::run(&a),
        Command::Compare(a) => commands::compare::run(&a),
        Command::Lqr(a) => commands::lqr::run(&a),
        Command::Simulate(a) => commands::simulate::run(&a),
        Command::Identify(a) => commands::identify::run(&a),
        Command::Excite(a) => commands::excite::run(&a),
        Command::Sweep(a) => commands::sweep::run(&a),
        Command::Thesis(a) => commands::thesis::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fishdyn: error: {e}");
            ExitCode::from(2)
        }
    }
}
