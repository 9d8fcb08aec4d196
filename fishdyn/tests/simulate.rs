//! Integration tests of `fishdyn simulate` and `fishdyn lqr` (docs/model.md §7–§8).

use std::process::Command;

fn fishdyn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(args)
        .output()
        .expect("run fishdyn")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = fishdyn(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn array(v: &serde_json::Value, key: &str) -> Vec<f64> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("missing key {key}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn simulate_json_contract_and_nominal_spec() {
    // Public contract: the five metric keys, each an array over the four joints. docs/model.md §8:
    // nominal tracking at 1.0 Hz on the linear plant meets the 1 % specification
    // (mean |e_q| ≤ 0.003 rad, mean |e_v| ≤ 0.019 rad/s) on every joint.
    let v = json(&["simulate", "--scenario", "nominal", "--json"]);
    for key in [
        "mean_pos_err",
        "max_pos_err",
        "mean_vel_err",
        "max_vel_err",
        "peak_effort",
    ] {
        assert_eq!(array(&v, key).len(), 4, "{key}");
    }
    for (p, q) in array(&v, "mean_pos_err")
        .iter()
        .zip(array(&v, "mean_vel_err"))
    {
        assert!(*p <= 0.003 && q <= 0.019, "{v}");
    }
    assert_eq!(v["metrics_window_s"][0].as_f64(), Some(0.0));
}

#[test]
fn simulate_nonlinear_plant_meets_the_spec() {
    let v = json(&[
        "simulate",
        "--scenario",
        "nominal",
        "--plant",
        "nonlinear",
        "--seconds",
        "2",
        "--json",
    ]);
    for (p, q) in array(&v, "mean_pos_err")
        .iter()
        .zip(array(&v, "mean_vel_err"))
    {
        assert!(*p <= 0.003 && q <= 0.019, "{v}");
    }
}

#[test]
fn simulate_saturation_clamps_at_u_max() {
    let v = json(&[
        "simulate",
        "--scenario",
        "saturation",
        "--seconds",
        "1",
        "--json",
    ]);
    let u_max = array(&v, "u_max");
    for (p, l) in array(&v, "peak_effort").iter().zip(&u_max) {
        assert!(p <= l, "{v}");
    }
    // docs/model.md §7's u_max at 700 psi: 1265, 661.8, 163.6, 131.0 in·lbf (0.2 % for joint 2).
    for (l, t) in u_max.iter().zip([1265.0, 661.8, 163.6, 131.0]) {
        assert!((l / 0.112984829 / t - 1.0).abs() < 2e-3);
    }
}

#[test]
fn simulate_seeded_runs_are_reproducible() {
    let args = [
        "simulate",
        "--scenario",
        "high-noise",
        "--seconds",
        "0.5",
        "--seed",
        "7",
        "--json",
    ];
    assert_eq!(json(&args), json(&args));
}

#[test]
fn simulate_from_rest_says_the_first_cycle_is_excluded() {
    let out = fishdyn(&["simulate", "--start", "rest", "--seconds", "2"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("EXCLUDED"), "{text}");
}

#[test]
fn simulate_writes_csv_and_figures() {
    let dir = std::env::temp_dir().join(format!("fishdyn-simulate-{}", std::process::id()));
    let v = json(&[
        "simulate",
        "--scenario",
        "model-over",
        "--seconds",
        "0.5",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let files: Vec<String> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap().to_owned())
        .collect();
    assert!(files.iter().any(|f| f.ends_with("simulate_model-over.csv")));
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        if f.ends_with(".png") {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        } else {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.starts_with("t_s,q1_rad,"));
            // 0.5 s every 2.5 ms: 201 rows plus the header.
            assert_eq!(text.lines().count(), 202);
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn simulate_bad_arguments_exit_2_with_one_line() {
    for args in [
        vec!["simulate", "--scenario", "bogus"],
        vec!["simulate", "--seconds", "-1"],
        vec!["simulate", "--seconds", "1.00001"],
    ] {
        let out = fishdyn(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
    let out = fishdyn(&["simulate", "--seconds", "-1"]);
    assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1);
}

#[test]
fn lqr_json_contract() {
    // Public contract: A, B, Q, R, K, poles ([re, im] pairs), SI. 8 states for the 4-joint
    // VCUUV, 12 with the integrator.
    for (flag, states) in [(None, 8usize), (Some("--integrator"), 12)] {
        let mut args = vec!["lqr", "--json"];
        args.extend(flag);
        let v = json(&args);
        let dims = |k: &str| {
            let rows = v[k].as_array().unwrap();
            (rows.len(), rows[0].as_array().unwrap().len())
        };
        assert_eq!(dims("A"), (states, states));
        assert_eq!(dims("B"), (states, 4));
        assert_eq!(dims("Q"), (states, states));
        assert_eq!(dims("R"), (4, 4));
        assert_eq!(dims("K"), (4, states));
        let poles = v["poles"].as_array().unwrap();
        assert_eq!(poles.len(), states);
        for p in poles {
            let p = p.as_array().unwrap();
            assert_eq!(p.len(), 2);
            assert!(p[0].as_f64().unwrap() < 0.0, "stable closed loop");
        }
        // Bryson's rule with the thesis's 0.1 bounds: Q_ii = 100.
        assert!((v["Q"][0][0].as_f64().unwrap() - 100.0).abs() < 1e-9);
    }
}
