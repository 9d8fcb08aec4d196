//! `fishdyn report`: the thesis's analysis reproduced on one geometry, in one folder.
//!
//! Writes into `--out` (default `./report`, created if missing) every figure the project
//! reproduces, each with the CSV behind it, and `report.md` plus a self-contained
//! `report.html`: the files and sections are listed in [`fishdyn::report`]. A progress bar is
//! drawn on standard error while it runs, only when that is a terminal. At the end it prints
//! the headline findings and the folder's path.

use fishdyn::output::print;
use fishdyn::{CliError, GeometryArgs, report};
use std::path::PathBuf;

/// Arguments of `fishdyn report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle (its file needs an [actuators] or a [hydraulics] table for the actuator
    /// limits).
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Output directory (created if missing; files of an earlier report are overwritten).
    #[arg(long, value_name = "DIR", default_value = "report")]
    pub out: PathBuf,
}

/// Runs `fishdyn report`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let written = report::write(&args.geometry, &args.out)?;
    let ctx = &written.context;
    let mut text = format!(
        "fishdyn report: {} ({} links{}) — {} files in {} ({:.1} s)\n\n",
        ctx.vehicle.name,
        ctx.vehicle.links.len(),
        match args.geometry.path() {
            Some(p) => format!(", {}", p.display()),
            None => ", embedded geometry".into(),
        },
        written.files,
        args.out.display(),
        written.seconds
    );
    for f in &ctx.findings {
        text.push_str("- ");
        text.push_str(f);
        text.push('\n');
    }
    text.push_str(&format!(
        "\nOpen {} (self-contained) or {}.\n",
        args.out.join("report.html").display(),
        args.out.join("report.md").display()
    ));
    print(&text)
}
