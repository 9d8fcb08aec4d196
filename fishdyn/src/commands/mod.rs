//! One module per subcommand.

pub mod codegen;
pub mod compare;
pub mod derive;
pub mod eval;
pub mod geometry;
pub mod hydraulics;
pub mod import;
pub mod kinematics;
pub mod lqr;
pub mod report;
pub mod simulate;
pub mod swim;

use crate::error::CliError;
use std::io::Write;

/// Writes `text` to standard output, reporting a closed pipe as an error.
pub fn print(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|source| CliError::Io {
            path: "<stdout>".into(),
            source,
        })
}
