//! The bad-input table: every command, given a bad geometry file or a bad flag, exits with
//! status 2 and prints exactly one line on standard error that says what was wrong and
//! where (`file:LINE: field` for a geometry file, the flag otherwise). Nothing panics
//! (status 101) and nothing is silently defaulted (status 0).
//!
//! Also: the standalone files `fishdyn codegen` writes with run-time parameters (for a
//! geometry and for a generic chain) compile with `rustc` without a warning, and the
//! geometry's run-time module gives the same inertia matrix as the baked VCUUV module.

mod common;

use common::{Scratch, fishdyn};
use std::process::{Command, Output};

/// Exit status 2, one line on stderr, containing every needle.
#[track_caller]
fn fails_with(what: &str, out: &Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{what}: status {:?}, stderr: {stderr}",
        out.status.code()
    );
    assert_eq!(
        stderr.trim_end().lines().count(),
        1,
        "{what}: not exactly one line on stderr: {stderr}"
    );
    assert!(
        stderr.starts_with("fishdyn: error: "),
        "{what}: not the error line: {stderr}"
    );
    for n in needles {
        assert!(stderr.contains(n), "{what}: `{n}` missing from: {stderr}");
    }
}

/// The 1-based line of the first line of `text` that contains `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("`{needle}` not in the text"))
        + 1
}

/// Every command that reads a geometry file, with the other arguments it needs to run (and
/// to write nothing into the working directory). `{out}` is replaced by a scratch folder.
const GEOMETRY_COMMANDS: &[&[&str]] = &[
    &["report", "--out", "{out}"],
    &["derive"],
    &["derive", "--format", "json"],
    &["eval", "--q", "0,0,0,0"],
    &["hydraulics", "--json"],
    &["hydraulics", "--study", "appendix-c", "--json"],
    &["codegen"],
    &["codegen", "--params", "runtime"],
    &["codegen", "--stats", "--json"],
    &["kinematics", "--json"],
    &["compare", "--json"],
    &["lqr"],
    &["lqr", "--integrator", "--json"],
    &["simulate", "--json"],
];

/// Bad geometry files: (file name, text, the field named, the needle that finds the
/// offending line in the text). The line is counted here, from the text itself.
fn bad_geometries() -> Vec<(&'static str, String, &'static str, &'static str)> {
    let vcuuv = geometry::VCUUV_TOML;
    vec![
        (
            "negative_mass.toml",
            vcuuv.replacen("mass = 58.6", "mass = -58.6", 1),
            "links[0].mass",
            "mass = -58.6",
        ),
        (
            "zero_length.toml",
            vcuuv.replacen("length = 11.45", "length = 0.0", 1),
            "links[0].length",
            "length = 0.0",
        ),
        (
            "unknown_field.toml",
            vcuuv.replacen("mass = 58.6", "mass = 58.6\ncolour = 3", 1),
            "links[0].colour",
            "colour = 3",
        ),
    ]
}

#[test]
fn every_command_names_the_file_line_and_field_of_a_bad_geometry() {
    let dir = Scratch::new("bad-geometry");
    for (name, text, field, needle) in bad_geometries() {
        assert_ne!(
            text,
            geometry::VCUUV_TOML,
            "{name}: the mutation did not apply"
        );
        let path = dir.join(name);
        std::fs::write(&path, &text).unwrap();
        let file = path.display().to_string();
        let at = format!("{file}:{}: {field}", line_of(&text, needle));
        for command in GEOMETRY_COMMANDS {
            let out_dir = dir.arg(&format!("out-{name}"));
            let mut args: Vec<&str> = command
                .iter()
                .map(|a| if *a == "{out}" { out_dir.as_str() } else { a })
                .collect();
            args.extend(["--geometry", file.as_str()]);
            let what = format!("fishdyn {}", args.join(" "));
            fails_with(&what, &fishdyn(&dir.0, &args), &[&at]);
        }
    }
}

#[test]
fn every_command_names_a_missing_geometry_file() {
    let dir = Scratch::new("missing-geometry");
    let missing = dir.arg("no-such-file.toml");
    for command in GEOMETRY_COMMANDS {
        let out_dir = dir.arg("out");
        let mut args: Vec<&str> = command
            .iter()
            .map(|a| if *a == "{out}" { out_dir.as_str() } else { a })
            .collect();
        args.extend(["--geometry", missing.as_str()]);
        let what = format!("fishdyn {}", args.join(" "));
        fails_with(&what, &fishdyn(&dir.0, &args), &[&missing, "cannot read"]);
    }
}

#[test]
fn every_command_names_the_flag_of_a_bad_value() {
    let dir = Scratch::new("bad-flag");
    // A geometry with no actuator limits ([actuators] or [hydraulics]): the VCUUV's tables cut.
    let no_limits = geometry::VCUUV_TOML
        .split("\n[hydraulics]")
        .next()
        .unwrap()
        .to_owned();
    assert!(!no_limits.contains("\n[actuators]") && !no_limits.contains("\n[hydraulics]"));
    let no_limits_path = dir.arg("no_limits.toml");
    std::fs::write(&no_limits_path, no_limits).unwrap();
    let a_file = dir.arg("a_file");
    std::fs::write(&a_file, "not a folder").unwrap();
    let urdf = dir.arg("robot.urdf");
    std::fs::write(&urdf, "<robot name=\"r\"><link name=\"a\"/>").unwrap();
    let missing_csv = dir.arg("no-such-history.csv");
    let out = dir.arg("out");

    let table: &[(&[&str], &[&str])] = &[
        // report
        (
            &["report", "--geometry", &no_limits_path, "--out", &out],
            &["--geometry", "[actuators]"],
        ),
        (&["report", "--out", &a_file], &[&a_file]),
        // geometry
        (&["geometry", "--example", "nope"], &["--example", "nope"]),
        // import
        (&["import", &dir.arg("no-such.urdf")], &["no-such.urdf"]),
        (&["import", &urdf], &["robot.urdf"]),
        (&["import"], &["ROBOT.urdf"]),
        // derive
        (&["derive", "--links", "0"], &["at least one link"]),
        (
            &["derive", "--links", "2", "--geometry", &no_limits_path],
            &["--links", "--geometry"],
        ),
        (&["derive", "--format", "yaml"], &["--format", "yaml"]),
        // eval
        (&["eval", "--q", "1,2"], &["--q", "expected 4"]),
        (
            &["eval", "--q", "0,0,0,0", "--qd", "0,0,0,nan"],
            &["--qd", "finite"],
        ),
        (&["eval", "--q", "0,0,0,x"], &["--q", "x"]),
        // hydraulics
        (
            &["hydraulics", "--geometry", &no_limits_path],
            &["[hydraulics] table"],
        ),
        (&["hydraulics", "--history", &missing_csv], &[&missing_csv]),
        (&["hydraulics", "--periods", "x"], &["--periods", "x"]),
        // codegen
        (
            &["codegen", "--links", "3", "--params", "baked"],
            &["--params"],
        ),
        (&["codegen", "--links", "0"], &["link count 0"]),
        (&["codegen", "--module", "fn"], &["--module", "fn"]),
        (&["codegen", "--json"], &["--stats"]),
        (
            &["codegen", "-o", &dir.arg("no-such-dir/f.rs")],
            &["no-such-dir"],
        ),
        // kinematics
        (&["kinematics", "--rate", "0", "--json"], &["--rate"]),
        (&["kinematics", "--cycles", "nan", "--json"], &["--cycles"]),
        (
            &["kinematics", "--rate", "1e9", "--cycles", "1e9", "--json"],
            &["--rate"],
        ),
        // compare
        (&["compare", "--rate", "-1", "--json"], &["--rate"]),
        (&["compare", "--cycles", "0", "--json"], &["--cycles"]),
        // lqr
        (
            &["lqr", "--geometry", &no_limits_path],
            &["--geometry", "[actuators]"],
        ),
        (&["lqr", "--out", &out], &["--integrator"]),
        (
            &["lqr", "--integrator", "--geometry", &no_limits_path],
            &["--geometry"],
        ),
        // simulate
        (&["simulate", "--seconds", "0", "--json"], &["--seconds"]),
        (&["simulate", "--seconds", "-1", "--json"], &["--seconds"]),
        (&["simulate", "--step=-0.001", "--json"], &["--step"]),
        (&["simulate", "--step", "0.0003", "--json"], &["0.0003"]),
        (&["simulate", "--scenario", "nope"], &["--scenario", "nope"]),
        (
            &["simulate", "--geometry", &no_limits_path, "--json"],
            &["--geometry"],
        ),
        // the command line itself
        (&["no-such-command"], &["no-such-command"]),
        (&["eval", "--no-such-flag"], &["--no-such-flag"]),
    ];
    for (args, needles) in table {
        let what = format!("fishdyn {}", args.join(" "));
        fails_with(&what, &fishdyn(&dir.0, args), needles);
    }
    // Nothing was written into the working directory by a failing command.
    let left: Vec<_> = std::fs::read_dir(&dir.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    let mut left = left;
    left.sort();
    assert_eq!(left, ["a_file", "no_limits.toml", "robot.urdf"]);
}

/// The twin of the table's check: a successful run or a multi-line message is refused by it.
#[test]
#[should_panic(expected = "status Some(0)")]
fn the_table_check_refuses_a_success() {
    let dir = Scratch::new("bad-input-twin");
    fails_with("geometry", &fishdyn(&dir.0, &["geometry"]), &[]);
}

/// No warning is allowed in the run-time files (`the_run_time_standalone_files_draw_no_warning`).
const KNOWN_RUNTIME_WARNING: &[&str] = &[];

/// Compiles `source` with `rustc -D warnings` (and `allow`, e.g. [`KNOWN_RUNTIME_WARNING`]);
/// panics with its diagnostics.
fn compile(source: &std::path::Path, out: &std::path::Path, crate_type: &str, allow: &[&str]) {
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let c = Command::new(rustc)
        .args([
            "--edition",
            "2024",
            "--crate-type",
            crate_type,
            "-D",
            "warnings",
        ])
        .args(allow)
        .arg("-o")
        .arg(out)
        .arg(source)
        .output()
        .expect("rustc runs");
    assert!(
        c.status.success() && c.stderr.is_empty(),
        "{}: rustc failed or warned: {}",
        source.display(),
        String::from_utf8_lossy(&c.stderr)
    );
}

/// `--params runtime` for the VCUUV file and `--links N` for a generic chain write files that
/// compile on their own, without warnings; the VCUUV's, with the geometry's numbers passed
/// to `Params::new` at run time, gives the baked module's inertia matrix.
#[test]
fn the_run_time_standalone_files_compile_and_agree_with_the_baked_module() {
    let dir = Scratch::new("runtime-standalone");
    for (name, args) in [
        ("links6.rs", vec!["codegen", "--links", "6"]),
        ("runtime_vcuuv.rs", vec!["codegen", "--params", "runtime"]),
    ] {
        let path = dir.join(name);
        let mut args = args;
        let p = path.display().to_string();
        args.extend(["-o", p.as_str()]);
        common::fishdyn_ok(&dir.0, &args);
        compile(
            &path,
            &dir.join(&format!("{name}.rlib")),
            "lib",
            KNOWN_RUNTIME_WARNING,
        );
    }

    // A program that fills `Params` from the VCUUV's own numbers and prints H at one state.
    let v = geometry::Vehicle::vcuuv();
    let links: Vec<String> = v
        .links
        .iter()
        .map(|l| {
            format!(
                "fishdyn_dynamics::Link {{ mass: {:?}, inertia: {:?}, length: {:?}, centroid: {:?}, lateral_centroid: {:?} }}",
                l.mass, l.inertia, l.length, l.centroid, l.lateral_centroid
            )
        })
        .collect();
    let moments: Vec<String> = v
        .link_moments()
        .iter()
        .map(|m| format!("fishdyn_dynamics::Moments::from_array({:?})", m.to_array()))
        .collect();
    let q = [0.1, -0.2, 0.3, -0.4];
    let code = std::fs::read_to_string(dir.join("runtime_vcuuv.rs")).unwrap();
    let main = format!(
        "{code}\nfn main() {{\n         let links = [{}];\n    let moments = [{}];\n    \
         let p = dynamics::Params::new(&links, &moments, {:?}).expect(\"valid\");\n    \
         let mut h = [0.0; 16];\n    fishdyn_dynamics::Dynamics::inertia(&p, &{q:?}, &mut h);\n    println!(\"{{h:?}}\");\n}}\n",
        links.join(", "),
        moments.join(", "),
        v.gait.speed
    );
    let main_rs = dir.join("main.rs");
    std::fs::write(&main_rs, main).unwrap();
    let exe = dir.join("runtime_main");
    compile(&main_rs, &exe, "bin", KNOWN_RUNTIME_WARNING);
    let run = Command::new(&exe).output().expect("the program runs");
    assert!(run.status.success());
    let printed: Vec<f64> = String::from_utf8_lossy(&run.stdout)
        .trim()
        .trim_matches(['[', ']'])
        .split(", ")
        .map(|x| x.parse().expect("a number"))
        .collect();
    let baked = generated::vcuuv::inertia(&q);
    let baked: Vec<f64> = baked.iter().flatten().copied().collect();
    assert_eq!(printed.len(), baked.len());
    for (k, (a, b)) in printed.iter().zip(&baked).enumerate() {
        assert!(
            (a - b).abs() <= 1e-12 * b.abs().max(1.0),
            "H[{k}]: run-time {a} vs baked {b}"
        );
    }
}

/// The run-time file compiles without any warning at all (`Params::new` once bound its
/// constants as `let pk0 = (a + b);`, an `unused_parens` warning).
#[test]
fn the_run_time_standalone_files_draw_no_warning() {
    let dir = Scratch::new("runtime-warnings");
    let path = dir.join("links6.rs");
    let p = path.display().to_string();
    common::fishdyn_ok(&dir.0, &["codegen", "--links", "6", "-o", &p]);
    compile(&path, &dir.join("links6.rlib"), "lib", &[]);
}
