//! Bad `planar_chain!` input is a compile error on the offending tokens with a message a
//! user can act on, and the stub module the macro still emits keeps uses of the module
//! from cascading into further errors (each `.stderr` holds exactly one error).
//!
//! trybuild compiles each case as a binary of a project it writes into
//! `<target directory>/tests/trybuild/codegen-macro/`, so that is the invoking crate's
//! `CARGO_MANIFEST_DIR` the macro resolves `geometry = "…"` against. The geometry files the
//! cases read are copied into its `fixtures/` folder first: the cases then name them as
//! `fixtures/…` and their expected output holds that path as written, wherever the target
//! directory is (inside the clone or not, `CARGO_TARGET_DIR` set or not).
//!
//! Refresh the expected output after an intended message change with
//! `TRYBUILD=overwrite cargo test -p codegen-macro --test compile_fail`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Geometry files the cases read, as (source relative to this crate, name under `fixtures/`).
const FIXTURES: [(&str, &str); 3] = [
    ("../geometry/servo-robot.toml", "servo-robot.toml"),
    ("tests/compile_fail/bad_geometry.toml", "bad_geometry.toml"),
    (
        "tests/compile_fail/loaded_geometry.toml",
        "loaded_geometry.toml",
    ),
];

/// trybuild's project folder: `target_directory` of `cargo metadata`, as trybuild itself
/// finds it, then `tests/trybuild/<crate>`.
fn trybuild_project_dir() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--no-deps", "--format-version=1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let target = meta["target_directory"]
        .as_str()
        .expect("cargo metadata names the target directory");
    Path::new(target)
        .join("tests/trybuild")
        .join(env!("CARGO_PKG_NAME"))
}

#[test]
fn bad_input_is_a_compile_error() {
    let fixtures = trybuild_project_dir().join("fixtures");
    std::fs::create_dir_all(&fixtures).expect("the fixtures folder can be created");
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (source, name) in FIXTURES {
        std::fs::copy(here.join(source), fixtures.join(name))
            .unwrap_or_else(|e| panic!("copying {source} into {}: {e}", fixtures.display()));
    }
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/compile_fail/*.rs");
}
