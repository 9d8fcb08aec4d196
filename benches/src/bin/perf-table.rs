//! Writes `benches/PERFORMANCE.md` and `benches/growth.png` from the criterion results of
//! `cargo bench -p benches`, the same table into `benches/README.md` between its
//! `perf-table` markers, and its VCUUV summary between the workspace README's markers.
//!
//! ```text
//! cargo bench -p benches && cargo run --profile bench -p benches --bin perf-table [CRITERION_DIR]
//! ```
//!
//! `CRITERION_DIR` defaults to the workspace's `target/criterion` (or
//! `$CARGO_TARGET_DIR/criterion`). Benchmarks that have not been run appear as "—" and are
//! listed on standard error.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use benches::report::{self, Machine, Results};

fn main() -> ExitCode {
    let dir = std::env::args_os()
        .nth(1)
        .map_or_else(report::default_criterion_dir, PathBuf::from);
    let out = Path::new(env!("CARGO_MANIFEST_DIR"));
    match run(&dir, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("perf-table: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(dir: &Path, out: &Path) -> Result<(), Box<dyn std::error::Error>> {
    let results = Results::collect(dir, Machine::detect())?;
    let missing = results.missing();
    if !missing.is_empty() {
        eprintln!(
            "perf-table: no results under {} for: {}",
            dir.display(),
            missing.join(", ")
        );
    }
    let figure = "growth.png";
    report::growth_figure(&results).save_png(out.join(figure), 900, 900)?;
    let md = out.join("PERFORMANCE.md");
    let table = report::markdown(&results, figure);
    std::fs::write(&md, &table)?;
    let readme_path = out.join("README.md");
    let readme = std::fs::read_to_string(&readme_path)?;
    // The README's copy drops the report's own title.
    let body = table
        .split_once('\n')
        .map_or(table.as_str(), |(_, rest)| rest);
    let spliced =
        report::splice_readme(&readme, body).ok_or("README.md has no perf-table markers")?;
    std::fs::write(&readme_path, spliced)?;
    // The workspace README's summary (its links are relative to the root).
    let root_readme = out.join("../README.md");
    let root = std::fs::read_to_string(&root_readme)?;
    let summary = report::readme_summary(&table).replace("](growth.png)", "](benches/growth.png)");
    let spliced = report::splice_readme(&root, &summary)
        .ok_or("the workspace README.md has no perf-table markers")?;
    std::fs::write(&root_readme, spliced)?;
    println!(
        "wrote {}, {} and the summaries in benches/README.md and README.md",
        md.display(),
        out.join(figure).display()
    );
    Ok(())
}
