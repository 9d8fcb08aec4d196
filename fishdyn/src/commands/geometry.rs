//! `fishdyn geometry`: print the embedded default geometry.

use crate::error::CliError;

/// Arguments of `fishdyn geometry`.
#[derive(clap::Args, Debug)]
pub struct Args {}

/// Prints the embedded VCUUV geometry file verbatim.
pub fn run(_: &Args) -> Result<(), CliError> {
    super::print(geometry::VCUUV_TOML)
}
