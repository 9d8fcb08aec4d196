//! `fishdyn import`: a URDF robot description of a planar serial chain as a geometry file.
//!
//! Reads the URDF, reduces it to a planar chain and writes the geometry TOML (SI units) to
//! standard output or `--out FILE`. The reduction, its refusals and the placeholder tables
//! are the `import` crate's (import/URDF.md); a refused file exits with status 2 and one
//! line naming the file, the line, the link or joint and the reason.

use std::path::PathBuf;

use fishdyn::CliError;
use fishdyn::output::print;

/// Arguments of `fishdyn import`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The URDF file.
    #[arg(value_name = "ROBOT.urdf")]
    pub urdf: PathBuf,
    /// Write the geometry file to FILE instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Length of the last link (m), when no fixed tip frame marks its far end (replaces
    /// the tip frame when both are present).
    #[arg(long, value_name = "METRES")]
    pub tip_length: Option<f64>,
    /// Relative tolerance of the planar reduction: rad between joint axes, fraction of the
    /// chain's length for offsets off its line.
    #[arg(long, default_value_t = import::urdf::DEFAULT_TOLERANCE)]
    pub tolerance: f64,
    /// Magnitude of the world's gravity (m/s²), pointing along the URDF root frame's −z
    /// (a URDF states none); its component in the chain's plane is written as
    /// `[environment] gravity`. 0 for none.
    #[arg(long, value_name = "M_PER_S2", default_value_t = import::urdf::STANDARD_GRAVITY)]
    pub gravity: f64,
}

/// Imports `args.urdf` and writes the geometry file.
pub fn run(args: &Args) -> Result<(), CliError> {
    let options = import::urdf::Options {
        tip_length: args.tip_length,
        tolerance: args.tolerance,
        gravity: args.gravity,
    };
    let chain = import::urdf::read_path(&args.urdf, &options)?;
    let text = chain.to_geometry_toml();
    // The file must be one the other commands read; a reduction bug is not printed.
    geometry::Vehicle::from_toml_str(&text, "<imported geometry>")?;
    match &args.out {
        Some(path) => std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        }),
        None => print(&text),
    }
}
