//! `fishdyn geometry`: print an embedded geometry file, to copy and edit.
//!
//! The default is the VCUUV (hydraulic cylinders; its comments document every table,
//! `[actuators]` included); `--example servo-robot` prints a small electric-servo robot with
//! an `[actuators]` table and no `[hydraulics]` (the example of `geometry/FORMAT.md`).

use fishdyn::CliError;
use fishdyn::output::print;

/// Which embedded file to print.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Example {
    /// The VCUUV of the thesis, in its units, with its hydraulic plant.
    #[default]
    Vcuuv,
    /// The VCUUV with Table 2.1 read literally (docs/model.md §14.4), to compare with the
    /// calibrated default.
    VcuuvAsPrinted,
    /// A three-link electric-servo robot in SI, limits in `[actuators]`, no `[hydraulics]`.
    ServoRobot,
}

/// Arguments of `fishdyn geometry`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The file to print.
    #[arg(long, value_enum, default_value = "vcuuv")]
    pub example: Example,
}

/// Prints the chosen embedded geometry file verbatim.
pub fn run(args: &Args) -> Result<(), CliError> {
    print(match args.example {
        Example::Vcuuv => geometry::VCUUV_TOML,
        Example::VcuuvAsPrinted => geometry::VCUUV_AS_PRINTED_TOML,
        Example::ServoRobot => geometry::SERVO_ROBOT_TOML,
    })
}
