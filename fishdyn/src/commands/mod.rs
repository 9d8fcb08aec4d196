//! The command layer: one module per subcommand, each a thin clap + print layer over the
//! `fishdyn` library.
//!
//! # The pattern every command follows
//!
//! A command file `commands/<name>.rs` holds exactly three things:
//!
//! 1. a module doc comment stating what the command prints and writes, and its JSON keys
//!    with their units (a public contract: extend, never rename);
//! 2. `pub struct Args`, `#[derive(clap::Args, Debug)]`, whose first field is the vehicle,
//!    flattened — never a `--geometry` of its own:
//!
//!    ```ignore
//!    #[derive(clap::Args, Debug)]
//!    pub struct Args {
//!        /// The vehicle.
//!        #[command(flatten)]
//!        pub geometry: fishdyn::GeometryArgs,
//!        /// Print one JSON object instead of the table.
//!        #[arg(long)]
//!        pub json: bool,
//!    }
//!    ```
//!
//! 3. `pub fn run(args: &Args) -> Result<(), fishdyn::CliError>`, which loads the vehicle
//!    (`args.geometry.load()?`), calls the analysis in the library (a `fishdyn::<domain>`
//!    module, or a crate of its own such as `control` or `hydraulics`), and formats its result
//!    as text or JSON for [`fishdyn::output::print`].
//!
//! Everything that computes, or that another command or the report also needs, lives in the
//! library, not here: no command module imports another (`use super::<command>` or
//! `crate::commands::…`). Bad input is a [`fishdyn::CliError`] naming the flag, or the file,
//! line and field; `main` prints it as one line and exits with status 2.
//!
//! A new command adds its module below, one variant to `Command` in `main.rs` (its doc comment
//! is the command's help line) and one arm to the `match` there.

pub mod codegen;
pub mod compare;
pub mod derive;
pub mod eval;
pub mod excite;
pub mod geometry;
pub mod hydraulics;
pub mod identify;
pub mod import;
pub mod kinematics;
pub mod lqr;
pub mod report;
pub mod simulate;
pub mod sweep;
pub mod swim;
pub mod thesis;
