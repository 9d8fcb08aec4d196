//! `fishdyn import`: the hand-written VCUUV URDF round-trips to the H and c of
//! geometry/vcuuv.toml through `fishdyn eval`, a CAD-style file imports with
//! `--tip-length`, and refusals are one line with exit status 2.

mod common;

use common::{Scratch, fishdyn, fishdyn_ok};
use std::path::{Path, PathBuf};

/// A URDF of the import crate's test data.
fn urdf(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../import/tests/data")
        .join(name)
        .display()
        .to_string()
}

fn repo_file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name)
}

/// `H` and `c` of `fishdyn eval` at (q, q̇), with `geometry` (or the embedded VCUUV).
fn h_and_c(cwd: &Path, geometry: Option<&str>, q: &str, qd: &str) -> (Vec<Vec<f64>>, Vec<f64>) {
    let mut args = vec!["eval", "--q", q, "--qd", qd];
    if let Some(g) = geometry {
        args.extend(["--geometry", g]);
    }
    let v: serde_json::Value =
        serde_json::from_str(&fishdyn_ok(cwd, &args)).expect("eval prints JSON");
    let h = v["H"]
        .as_array()
        .unwrap()
        .iter()
        .map(|row| {
            row.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect();
    let c = v["c"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    (h, c)
}

/// Every entry of `got` within `rtol` × (largest |entry| of `want`) of `want`'s.
#[track_caller]
fn close(got: &[f64], want: &[f64], rtol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= rtol * scale,
            "{what}: {g} vs {w} (scale {scale})"
        );
    }
}

/// The judged round trip: the imported VCUUV URDF gives the H (and c) of vcuuv.toml, to
/// 1e-12 relative, at rest and at bent, moving states; both against the file read through
/// the same run-time module and against the embedded VCUUV's baked module.
#[test]
fn the_imported_vcuuv_gives_the_h_of_vcuuv_toml() {
    let dir = Scratch::new("import-vcuuv");
    let imported = dir.arg("vcuuv.toml");
    fishdyn_ok(&dir.0, &["import", &urdf("vcuuv.urdf"), "--out", &imported]);
    let reference = repo_file("geometry/vcuuv.toml").display().to_string();
    for (q, qd) in [
        ("0,0,0,0", "0,0,0,0"),
        ("0.3,-0.2,0.5,-0.7", "1.1,-0.4,2.0,0.9"),
        ("-1.2,0.8,-0.35,1.5", "-2.5,3.0,0.1,-1.7"),
    ] {
        let (h, c) = h_and_c(&dir.0, Some(&imported), q, qd);
        for (name, geometry) in [("vcuuv.toml", Some(reference.as_str())), ("embedded", None)] {
            let (h_ref, c_ref) = h_and_c(&dir.0, geometry, q, qd);
            close(
                &h.concat(),
                &h_ref.concat(),
                1e-12,
                &format!("H at q = {q} vs {name}"),
            );
            close(
                &c,
                &c_ref,
                1e-12,
                &format!("c at q = {q}, qd = {qd} vs {name}"),
            );
        }
    }
}

/// Without `--out` the same file goes to standard output.
#[test]
fn import_prints_the_file_without_out() {
    let dir = Scratch::new("import-stdout");
    let file = dir.arg("a.toml");
    fishdyn_ok(&dir.0, &["import", &urdf("vcuuv.urdf"), "--out", &file]);
    let printed = fishdyn_ok(&dir.0, &["import", &urdf("vcuuv.urdf")]);
    assert_eq!(printed, std::fs::read_to_string(&file).unwrap());
    assert!(printed.contains("PLACEHOLDER"));
}

/// The CAD-style arm needs its last link's length; with it, the other commands run on it.
#[test]
fn a_cad_style_arm_imports_with_a_tip_length() {
    let dir = Scratch::new("import-cad");
    let refused = fishdyn(&dir.0, &["import", &urdf("cad_arm.urdf")]);
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(":168: link 'link_3': is the last link and nothing marks its far end"),
        "{stderr}"
    );
    let file = dir.arg("arm.toml");
    fishdyn_ok(
        &dir.0,
        &[
            "import",
            &urdf("cad_arm.urdf"),
            "--tip-length",
            "0.2",
            "--out",
            &file,
        ],
    );
    let (h, _) = h_and_c(&dir.0, Some(&file), "0.1,0.2,0.3", "0,0,0");
    assert_eq!(h.len(), 3);
}

/// Bad input: one line, exit status 2, naming what is wrong.
#[test]
fn refusals_are_one_line_with_status_2() {
    let dir = Scratch::new("import-bad");
    let bad = dir.join("prismatic.urdf");
    let text = std::fs::read_to_string(urdf("vcuuv.urdf"))
        .unwrap()
        .replacen(
            r#"<joint name="joint_3" type="continuous">"#,
            r#"<joint name="joint_3" type="prismatic">"#,
            1,
        );
    std::fs::write(&bad, text).unwrap();
    let bad = bad.display().to_string();
    for (args, needle) in [
        (
            vec!["import", bad.as_str()],
            "joint 'joint_3': is a prismatic joint".to_owned(),
        ),
        (
            vec!["import", "/no/such/robot.urdf"],
            "/no/such/robot.urdf: cannot read the file".to_owned(),
        ),
        (
            vec!["import", &urdf("vcuuv.urdf"), "--tolerance", "0"],
            "--tolerance must be a positive finite number, got 0".to_owned(),
        ),
    ] {
        let o = fishdyn(&dir.0, &args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
        assert!(stderr.contains(&needle), "{needle} missing from {stderr}");
    }
}
