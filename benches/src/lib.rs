//! # benches — what a control step costs
//!
//! Criterion benchmarks (in `benches/`) of the generated VCUUV and N-link dynamics against
//! two other ways of computing the same numbers, and the `perf-table` binary that turns
//! criterion's estimates into `PERFORMANCE.md` and a growth figure:
//!
//! - [`baseline`]: a generic composite-rigid-body plus recursive Newton–Euler
//!   implementation on nalgebra's fixed-size types (the honest general-purpose baseline);
//! - [`symbolic_model`]: the symbolic engine's own series evaluator;
//! - [`reference`](mod@reference): the SymPy-generated C that the performance bar is stated against, in
//!   two forms (trigsimp, and the faster LagrangesMethod one that sets the bar), compiled
//!   with `-O3 -march=native` and measured in the same run;
//! - [`controller`]: the control step being costed (periodic feedforward table, 4×4 PD) and
//!   the RK4 step of the closed loop;
//! - [`setup`]: the VCUUV scenario tying them together; [`fixtures`]: chains and states;
//! - [`catalogue`]: benchmark names; [`report`]: reading the results back.
//!
//! Everything is SI (kg, m, s, rad, N·m); times in the report are nanoseconds per call.

pub mod baseline;
pub mod catalogue;
pub mod controller;
pub mod fixtures;
pub mod reference;
pub mod report;
pub mod setup;
pub mod symbolic_model;
