//! Proptest failures are kept as regressions: every property test of the workspace runs with
//! proptest's default file persistence, which writes the seed of a failing case to
//! `<test file stem>.proptest-regressions` beside the test file and replays it first on every
//! later run; the files are committed.
//!
//! Fails if the workspace's proptest loses its `std` feature (persistence is then off by
//! default), if `PROPTEST_DISABLE_FAILURE_PERSISTENCE` is set for the test run, if any file
//! of the workspace sets `failure_persistence` or that variable, or if a regression file is
//! orphaned (its test file moved or renamed, so its cases would silently stop being replayed).

use std::fs;
use std::path::{Path, PathBuf};

use proptest::test_runner::Config;

/// The settings whose presence would turn persistence off or redirect it.
const DISABLERS: [&str; 2] = [
    "failure_persistence",
    "PROPTEST_DISABLE_FAILURE_PERSISTENCE",
];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("verify/ sits in the workspace")
        .to_path_buf()
}

/// The workspace's files, skipping build output and hidden directories other than `.ci` and
/// `.cargo` (which hold the CI script and cargo's configuration).
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            let hidden = name.starts_with('.') && name != ".ci" && name != ".cargo";
            if !(hidden || name == "target") {
                files(&path, out);
            }
        } else {
            out.push(path);
        }
    }
}

/// The ways the workspace's `proptest!` blocks are configured all keep the default,
/// file persistence parallel to the source file.
#[test]
fn configured_runs_persist_failures() {
    for config in [
        verify::strategies::config(64),
        Config::with_cases(48),
        Config {
            cases: 64,
            ..Config::default()
        },
    ] {
        let persistence = config
            .failure_persistence
            .expect("failure persistence is off (proptest without `std`, or disabled by env)");
        let described = format!("{persistence:?}");
        assert!(
            described.contains("SourceParallel") && described.contains("proptest-regressions"),
            "{described}"
        );
    }
}

#[test]
fn nothing_in_the_workspace_disables_persistence() {
    let mut all = Vec::new();
    files(&workspace(), &mut all);
    let this = Path::new(file!()).file_name().unwrap();
    let checked: Vec<&PathBuf> = all
        .iter()
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            name.ends_with(".rs") || name.ends_with(".toml") || name == "run"
        })
        .filter(|p| p.file_name().unwrap() != this)
        .collect();
    assert!(checked.len() > 50, "walked only {} files", checked.len());
    for path in checked {
        let text = fs::read_to_string(path).unwrap_or_default();
        for disabler in DISABLERS {
            assert!(
                !text.contains(disabler),
                "{} sets `{disabler}`",
                path.display()
            );
        }
    }
}

#[test]
fn every_regression_file_sits_beside_its_property_tests() {
    let mut all = Vec::new();
    files(&workspace(), &mut all);
    let regressions: Vec<&PathBuf> = all
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "proptest-regressions"))
        .collect();
    assert!(!regressions.is_empty());
    for path in regressions {
        let source = path.with_extension("rs");
        let text = fs::read_to_string(&source)
            .unwrap_or_else(|_| panic!("{} has no test file {}", path.display(), source.display()));
        assert!(
            text.contains("proptest!"),
            "{} holds no property test for {}",
            source.display(),
            path.display()
        );
    }
}

/// Every `proptest!` configuration in the workspace reads `PROPTEST_CASES` (so that CI can
/// raise all of them at once): a count written into the code, `cases: 24` or
/// `with_cases(24)`, would override the environment.
#[test]
fn no_property_test_fixes_its_case_count() {
    let mut all = Vec::new();
    files(&workspace(), &mut all);
    let this = Path::new(file!()).file_name().unwrap();
    let fixed = |text: &str| {
        text.lines().any(|line| {
            let digits_after = |key: &str| {
                line.find(key).is_some_and(|at| {
                    line[at + key.len()..]
                        .trim_start()
                        .starts_with(|c: char| c.is_ascii_digit())
                })
            };
            line.contains("proptest_config")
                && (digits_after("cases:") || digits_after("with_cases("))
        })
    };
    // The detector itself: a fixed count is found, the environment-reading forms are not.
    assert!(fixed(
        "#![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]"
    ));
    assert!(fixed("#![proptest_config(ProptestConfig::with_cases(48))]"));
    assert!(!fixed(
        "#![proptest_config(verify::strategies::config(48))]"
    ));
    assert!(!fixed(
        "#![proptest_config(ProptestConfig { cases: std::env::var(\"PROPTEST_CASES\").map_or(24, |v| v.parse().unwrap()), ..ProptestConfig::default() })]"
    ));
    let sources: Vec<&PathBuf> = all
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "rs") && p.file_name().unwrap() != this)
        .collect();
    assert!(sources.len() > 50, "walked only {} files", sources.len());
    for path in sources {
        let text = fs::read_to_string(path).unwrap_or_default();
        assert!(
            !fixed(&text),
            "{} fixes a property test's case count",
            path.display()
        );
    }
}
