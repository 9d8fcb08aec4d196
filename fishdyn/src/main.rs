//! `fishdyn`: derive, evaluate and analyse the dynamics of fish-like planar linkages.
//!
//! Every command works on the VCUUV geometry embedded in the binary unless
//! `--geometry FILE` names another. Errors print one line and exit with status 2.

mod commands;
mod error;
mod vehicle;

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
    /// Print the embedded VCUUV geometry file (copy it and edit it for your vehicle).
    Geometry(commands::geometry::Args),
    /// Derive the symbolic dynamics: Jacobians, H, h_ijk, c and the EBT matrices.
    Derive(commands::derive::Args),
    /// Evaluate H, c, C, τ and the linear model at one state, as JSON (SI units).
    Eval(commands::eval::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Geometry(a) => commands::geometry::run(&a),
        Command::Derive(a) => commands::derive::run(&a),
        Command::Eval(a) => commands::eval::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fishdyn: error: {e}");
            ExitCode::from(2)
        }
    }
}
