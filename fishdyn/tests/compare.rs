//! `fishdyn compare`: files written, the JSON contract, agreement with the symbolic evaluator
//! and with `swim::lighthill`, the thesis's findings, other geometries, bad flags.

mod common;

use common::*;
use serde_json::Value;

const MODELS: [&str; 7] = ["A", "B", "Coriolis", "C", "D", "E", "F"];
const PAIRS: [(&str, &str); 3] = [("A", "B"), ("C", "D"), ("E", "F")];

/// The output of one `compare --json` run: the JSON and the CSV.
struct Run {
    json: Value,
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
    _dir: Scratch,
}

impl Run {
    fn new(tag: &str, geometry: Option<&str>) -> Self {
        let dir = Scratch::new(tag);
        let mut args = vec![
            "compare".to_owned(),
            "--json".into(),
            "--out".into(),
            dir.arg("out"),
        ];
        if let Some(text) = geometry {
            std::fs::write(dir.join("geometry.toml"), text).unwrap();
            args.extend(["--geometry".to_owned(), dir.arg("geometry.toml")]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let stdout = fishdyn_ok(&dir.0, &args);
        assert_eq!(stdout.trim_end().lines().count(), 1, "one JSON object");
        let json = serde_json::from_str(&stdout).expect("JSON");
        for figure in [
            "fig2-15_A_vs_B.png",
            "fig2-16_coriolis.png",
            "fig2-17_C_vs_D.png",
            "fig2-18_E_vs_F.png",
        ] {
            assert_png(&dir.join(&format!("out/{figure}")));
        }
        let (header, rows) = read_csv(&dir.join("out/compare.csv"));
        Run {
            json,
            header,
            rows,
            _dir: dir,
        }
    }

    /// Column of model `key`, joint `j` (1-based).
    fn column(&self, key: &str, j: usize) -> Vec<f64> {
        let name = format!("{key}_tau{j}_N_m");
        let c = self
            .header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"));
        self.rows.iter().map(|r| r[c]).collect()
    }

    fn array(&self, group: &str, key: &str) -> Vec<f64> {
        self.json[group][key]
            .as_array()
            .unwrap_or_else(|| panic!("{group}.{key} missing"))
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    }
}

/// Largest |value|.
fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

#[test]
fn json_contract_csv_and_figures() {
    let run = Run::new("cmp-contract", None);
    // Defaults: two cycles of the 1.0 Hz gait at 200 samples/s, both ends included.
    assert_eq!(run.rows.len(), 401);
    assert_eq!(run.header.len(), 1 + 7 * 4);
    assert_eq!(run.header[0], "t_s");
    assert_eq!(run.json["frequency_hz"].as_f64(), Some(1.0));
    for key in MODELS {
        let p = run.array("peak_torque_nm", key);
        assert_eq!(p.len(), 4, "{key}");
        for (j, value) in p.iter().enumerate() {
            // The JSON peak is the CSV column's peak (a few ulps for the JSON round trip).
            let expected = peak(&run.column(key, j + 1));
            assert!(
                (value - expected).abs() <= 1e-15 * expected,
                "{key} joint {}",
                j + 1
            );
        }
    }
    for (a, b) in PAIRS {
        let r = run.array("rms_difference_nm", &format!("{a}-{b}"));
        assert_eq!(r.len(), 4);
        for (j, value) in r.iter().enumerate() {
            let (x, y) = (run.column(a, j + 1), run.column(b, j + 1));
            let mean_square =
                x.iter().zip(&y).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / x.len() as f64;
            assert!((value - mean_square.sqrt()).abs() <= 1e-12 * value.max(1e-12));
        }
    }
}

#[test]
fn combined_models_are_sums_of_their_blocks() {
    // E = A + C by definition; F = (Λ + H(0))q̈ + Ωq̇ + Eq = B + D (docs/model.md §6). F uses the
    // generated M = Λ + H(0), B and D use H(0) and Λ separately, so they agree to rounding:
    // a few ulps of the largest term, 1e-12 of the peak torque.
    let run = Run::new("cmp-sums", None);
    for j in 1..=4 {
        let (a, b, c, d, e, f) = (
            run.column("A", j),
            run.column("B", j),
            run.column("C", j),
            run.column("D", j),
            run.column("E", j),
            run.column("F", j),
        );
        let scale = peak(&c).max(peak(&a));
        for k in 0..a.len() {
            assert!(
                (e[k] - (a[k] + c[k])).abs() <= 1e-12 * scale,
                "E, joint {j}"
            );
            assert!(
                (f[k] - (b[k] + d[k])).abs() <= 1e-12 * scale,
                "F, joint {j}"
            );
        }
    }
}

/// `fishdyn eval` (the symbolic evaluator) at one state, as JSON.
fn eval(dir: &Scratch, q: &[f64], qd: &[f64], qdd: &[f64]) -> Value {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| x.to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let (q, qd, qdd) = (
        format!("--q={}", list(q)),
        format!("--qd={}", list(qd)),
        format!("--qdd={}", list(qdd)),
    );
    // The symbolic reference, not the default (the baked module `compare` itself uses): the
    // check is then between two derivation paths, not the same code twice.
    let out: Value = serde_json::from_str(&fishdyn_ok(
        &dir.0,
        &["eval", "--evaluator", "symbolic", &q, &qd, &qdd],
    ))
    .expect("eval JSON");
    assert!(
        out["evaluator"]
            .as_str()
            .is_some_and(|e| e.starts_with("symbolic reference")),
        "eval ran {}",
        out["evaluator"]
    );
    out
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix_times(m: &Value, x: &[f64]) -> Vec<f64> {
    m.as_array()
        .unwrap()
        .iter()
        .map(|row| vector(row).iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

#[test]
fn generated_torques_agree_with_the_symbolic_evaluator() {
    // Models A, B, Coriolis and D come from the generated code; `fishdyn eval` evaluates the
    // symbolic expressions directly. Both are exact formulas evaluated in floating point in
    // different orders, so they agree to rounding: 1e-9 of the model's peak is far above
    // that and far below any modelling difference.
    let run = Run::new("cmp-symbolic", None);
    let dir = Scratch::new("cmp-symbolic-kin");
    fishdyn_ok(
        &dir.0,
        &["kinematics", "--cycles", "2", "--out", &dir.arg("out")],
    );
    let (_, kin) = read_csv(&dir.join("out/kinematics.csv"));
    assert_eq!(kin.len(), run.rows.len());
    let zero = eval(&dir, &[0.0; 4], &[0.0; 4], &[0.0; 4]);
    for k in [0, 37, 150, 333] {
        assert_eq!(kin[k][0], run.rows[k][0]);
        let (q, qd, qdd) = (&kin[k][1..5], &kin[k][5..9], &kin[k][9..13]);
        let at = eval(&dir, q, qd, qdd);
        let lambda_qdd = matrix_times(&at["Lambda"], qdd);
        let omega_qd = matrix_times(&at["Omega"], qd);
        let e_q = matrix_times(&at["E"], q);
        let expected = [
            ("A", vector(&at["tau"])),
            ("B", matrix_times(&zero["H"], qdd)),
            ("Coriolis", vector(&at["c"])),
            (
                "D",
                (0..4)
                    .map(|i| lambda_qdd[i] + omega_qd[i] + e_q[i])
                    .collect(),
            ),
        ];
        for (key, values) in expected {
            for (j, v) in values.iter().enumerate() {
                let column = run.column(key, j + 1);
                assert!(
                    (column[k] - v).abs() <= 1e-9 * peak(&column),
                    "{key} joint {} at row {k}: {} vs symbolic {v}",
                    j + 1,
                    column[k]
                );
            }
        }
    }
}

#[test]
fn block_c_is_the_swim_continuous_ebt() {
    let run = Run::new("cmp-lighthill", None);
    let vehicle = geometry::Vehicle::vcuuv();
    for k in [0, 101, 290] {
        let t = run.rows[k][0];
        let tau = swim::lighthill::continuous_torques(&vehicle, t).unwrap();
        for (j, v) in tau.iter().enumerate() {
            // Same computation, printed with a round-trip exact format: equal.
            assert_eq!(run.column("C", j + 1)[k], *v, "joint {} at t = {t}", j + 1);
        }
    }
}

#[test]
fn reproduces_the_thesis_findings() {
    let run = Run::new("cmp-thesis", None);
    let peak_a = run.array("peak_torque_nm", "A");
    let ab = run.array("rms_difference_nm", "A-B");
    // Thesis Fig. 2-15: models A and B are indistinguishable. All four joints share a panel,
    // and a plotted line is about 1 % of the panel's height thick, so "indistinguishable"
    // means an RMS difference below 1 % of the panel's largest torque at every joint.
    let panel = peak(&peak_a);
    for (j, d) in ab.iter().enumerate() {
        assert!(
            *d < 0.01 * panel,
            "joint {}: {d} vs panel peak {panel}",
            j + 1
        );
    }
    // Thesis Fig. 2-17 (docs/model.md §6): the difference between C and D shows at joint 1.
    let cd = run.array("rms_difference_nm", "C-D");
    assert!(cd[1..].iter().all(|&d| d < cd[0]), "{cd:?}");
}

#[test]
fn runtime_parameters_reproduce_the_baked_vcuuv() {
    // A geometry file with the VCUUV's numbers goes through the run-time-parameter module;
    // the embedded VCUUV through the baked one. The same formulas with the same inputs
    // (constants folded differently) agree to rounding; 1e-9 relative is far above it.
    let baked = Run::new("cmp-baked", None);
    let runtime = Run::new("cmp-runtime", Some(&vcuuv_copy_toml()));
    for key in MODELS {
        let (a, b) = (
            baked.array("peak_torque_nm", key),
            runtime.array("peak_torque_nm", key),
        );
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-9 * x.abs(), "{key}: {x} vs {y}");
        }
    }
}

#[test]
fn three_link_geometry_gives_complete_output() {
    let run = Run::new("cmp-three", Some(&three_link_toml()));
    assert_eq!(run.header.len(), 1 + 7 * 3);
    for key in MODELS {
        assert_eq!(run.array("peak_torque_nm", key).len(), 3, "{key}");
    }
    for (a, b) in PAIRS {
        assert_eq!(run.array("rms_difference_nm", &format!("{a}-{b}")).len(), 3);
    }
    assert!(
        run.rows
            .iter()
            .all(|r| r.len() == 22 && r.iter().all(|v| v.is_finite()))
    );
}

#[test]
fn more_than_eight_links_run_on_the_loop_model() {
    // No module is precompiled for nine links: the loop model evaluates them, and the
    // output says so.
    let dir = Scratch::new("cmp-nine");
    std::fs::write(dir.join("nine.toml"), nine_link_toml()).unwrap();
    let out = dir.arg("out");
    let result = fishdyn(
        &dir.0,
        &[
            "compare",
            "--geometry",
            &dir.arg("nine.toml"),
            "--json",
            "--out",
            &out,
        ],
    );
    assert_eq!(result.status.code(), Some(0), "{result:?}");
    let json: serde_json::Value = serde_json::from_slice(&result.stdout).unwrap();
    assert!(
        json["evaluator"]
            .as_str()
            .unwrap()
            .starts_with("loop model"),
        "{json}"
    );
    assert_eq!(json["peak_torque_nm"]["A"].as_array().unwrap().len(), 9);
    let files = json["files"].as_array().unwrap();
    assert!(files.iter().any(|f| f.as_str().unwrap().ends_with(".csv")));
    assert!(files.iter().any(|f| f.as_str().unwrap().ends_with(".png")));
    for f in files {
        assert!(std::path::Path::new(f.as_str().unwrap()).exists(), "{f}");
    }
}

#[test]
fn bad_flags_exit_2_with_one_line_naming_the_flag() {
    let dir = Scratch::new("cmp-bad");
    let out = dir.arg("out");
    for (flag, value) in [
        ("--cycles", "0"),
        ("--cycles", "-2"),
        ("--rate", "0"),
        ("--rate", "-200"),
        ("--rate", "inf"),
    ] {
        let result = fishdyn(&dir.0, &["compare", flag, value, "--out", &out]);
        assert_flag_error(&result, flag);
    }
    assert!(!dir.join("out").exists(), "nothing written on error");
}
