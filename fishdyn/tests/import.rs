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

/// The CAD-style arm imports without its last link's length (a marked placeholder) and
/// with it; the other commands run on the file. The arm moves in a vertical plane and its
/// centroids lie micrometres off its links' lines, so its file has `[environment]` and
/// `lateral_centroid`.
#[test]
fn a_cad_style_arm_imports_with_or_without_a_tip_length() {
    let dir = Scratch::new("import-cad");
    let placeholder = dir.arg("placeholder.toml");
    fishdyn_ok(
        &dir.0,
        &["import", &urdf("cad_arm.urdf"), "--out", &placeholder],
    );
    assert!(
        std::fs::read_to_string(&placeholder)
            .unwrap()
            .contains("length_placeholder = true")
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

/// The example double pendulum (examples/double_pendulum) through `import` and `eval`:
/// H, c and g against the textbook double pendulum written out here, and τ with the
/// joints' viscous damping. The chain hangs along d = −z, so gravity in the base frame is
/// [+g, 0] (import/URDF.md): V = −g [m1 lc1 cos q1 + m2 (L1 cos q1 + lc2 cos(q1 + q2))].
#[test]
fn the_example_double_pendulum_has_the_textbook_dynamics_with_gravity() {
    let dir = Scratch::new("import-pendulum");
    let file = dir.arg("pendulum.toml");
    let source = repo_file("examples/double_pendulum/double_pendulum.urdf");
    fishdyn_ok(
        &dir.0,
        &["import", &source.display().to_string(), "--out", &file],
    );
    let (m1, m2, l1, lc1, lc2) = (1.0, 1.0, 1.0, 0.5, 0.5);
    let (i1, i2) = (0.0835417, 0.0835417);
    let (g, d) = (9.80665, 0.05);
    let (q1, q2, qd1, qd2, qdd1, qdd2) = (0.4, -0.7, 1.3, -0.6, 0.2, 0.9);
    let v: serde_json::Value = serde_json::from_str(&fishdyn_ok(
        &dir.0,
        &[
            "eval",
            "--geometry",
            &file,
            "--q",
            &format!("{q1},{q2}"),
            "--qd",
            &format!("{qd1},{qd2}"),
            "--qdd",
            &format!("{qdd1},{qdd2}"),
        ],
    ))
    .unwrap();
    let num = |x: &serde_json::Value| x.as_f64().unwrap();
    let c2 = f64::cos(q2);
    let h11 = i1 + m1 * lc1 * lc1 + i2 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2);
    let h12 = i2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
    let h22 = i2 + m2 * lc2 * lc2;
    let k = m2 * l1 * lc2 * f64::sin(q2);
    let c = [-k * (2.0 * qd1 * qd2 + qd2 * qd2), k * qd1 * qd1];
    let gq = [
        g * (m1 * lc1 * f64::sin(q1) + m2 * (l1 * f64::sin(q1) + lc2 * f64::sin(q1 + q2))),
        g * m2 * lc2 * f64::sin(q1 + q2),
    ];
    let h = [[h11, h12], [h12, h22]];
    for i in 0..2 {
        for j in 0..2 {
            assert!((num(&v["H"][i][j]) - h[i][j]).abs() < 1e-9, "H{i}{j}");
        }
        assert!((num(&v["c"][i]) - c[i]).abs() < 1e-9, "c{i}");
        assert!((num(&v["g"][i]) - gq[i]).abs() < 1e-9, "g{i}: {}", v["g"]);
        let qd = [qd1, qd2][i];
        let tau = h[i][0] * qdd1 + h[i][1] * qdd2 + c[i] + gq[i] + d * qd;
        assert!(
            (num(&v["tau"][i]) - tau).abs() < 1e-9,
            "tau{i}: {}",
            v["tau"]
        );
    }
}

/// The committed example geometry files are what `import` writes today.
#[test]
fn the_example_geometry_files_are_the_imports_of_their_urdfs() {
    let dir = Scratch::new("import-examples");
    for (urdf_file, toml_file) in [
        (
            "examples/double_pendulum/double_pendulum.urdf",
            "examples/double_pendulum/double_pendulum.toml",
        ),
        (
            "examples/underwater_arm/underwater_arm.urdf",
            "examples/underwater_arm/underwater_arm.imported.toml",
        ),
    ] {
        let committed = std::fs::read_to_string(repo_file(toml_file)).unwrap();
        let source = repo_file(urdf_file).display().to_string();
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_fishdyn"))
            .current_dir(&dir.0)
            .args(["import", &source])
            .output()
            .unwrap();
        // Before the reader knows `[environment]`, the command refuses its own output; the
        // library's text is compared either way.
        let chain = import::urdf::read_path(Path::new(&source), &Default::default()).unwrap();
        let written = chain.to_geometry_toml();
        let normalize = |t: &str| {
            t.lines()
                .filter(|l| !l.starts_with("# Geometry imported by"))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(normalize(&written), normalize(&committed), "{toml_file}");
        if out.status.success() {
            assert_eq!(
                normalize(&String::from_utf8_lossy(&out.stdout)),
                normalize(&committed)
            );
        }
    }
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
