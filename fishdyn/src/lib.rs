//! The `fishdyn` command line as a library: the arguments, files and text of the analyses of
//! a vehicle read from a geometry file, shared by the command that prints one and by the
//! report that collects them all.
//!
//! The analyses themselves (the torques, the designs, the runs' settings, the load scale) are
//! the [`study`] crate's; this crate parses the arguments, writes their files and formats
//! their text.
//!
//! | module | concern |
//! |---|---|
//! | [`vehicle`] | which vehicle ([`GeometryArgs`]: `--geometry FILE` or the embedded VCUUV), its actuator limits against `--geometry` |
//! | [`files`] | the CSV tables and figures of each analysis |
//! | [`text`] | text and JSON shared by commands and the report |
//! | [`operations`] | operation counts of the generated code against the term-by-term expansion (Appendices A, B) |
//! | [`report`] | all of them in one folder, `report.md` and `report.html` (the whole thesis) |
//! | [`output`] | the files and the stream the analyses write |
//!
//! Every failure is a [`CliError`]: one readable line, which the binary prints before exiting
//! with status 2.
//!
//! ```
//! let vehicle = fishdyn::GeometryArgs::default().load()?;
//! let limits = fishdyn::vehicle::limits(&vehicle)?;
//! assert_eq!(limits.u_max().len(), 4);
//! # Ok::<(), fishdyn::CliError>(())
//! ```

pub mod error;
pub mod files;
pub mod operations;
pub mod output;
pub mod report;
pub mod table;
pub mod text;
pub mod vehicle;

pub use error::CliError;
pub use vehicle::GeometryArgs;
