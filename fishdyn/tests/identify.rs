//! `fishdyn derive --regressor`, `eval`'s `Y`/`pi`/`pi_names`, `excite` and `identify`
//! end to end, and `identify`'s one-line refusals of bad data.

mod common;

use common::{fails_with, json, run as fishdyn, stderr, temp_dir};
use dynamics::Dynamics;
use std::path::{Path, PathBuf};

fn servo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../geometry/servo-robot.toml")
}

/// Y·pi from `eval` equals the generated code's H q̈ + c plus Λ q̈ + Ω q̇ + E q from the
/// same JSON, at a state of the VCUUV (the generated module is an independent path).
#[test]
fn eval_y_times_pi_is_the_torque_in_water() {
    let (q, qd, qdd) = (
        [0.1, -0.2, 0.3, 0.15],
        [0.4, -0.3, 0.9, -1.1],
        [1.0, 2.0, -1.5, 0.7],
    );
    let join = |v: &[f64]| v.iter().map(f64::to_string).collect::<Vec<_>>().join(",");
    let (qs, qds, qdds) = (join(&q), join(&qd), join(&qdd));
    let v = json(&fishdyn(&[
        "eval", "--q", &qs, "--qd", &qds, "--qdd", &qdds,
    ]));
    let y = v["Y"].as_array().unwrap();
    let pi: Vec<f64> = v["pi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(pi.len(), 32);
    assert_eq!(v["pi_names"][0], "m1");
    assert_eq!(v["pi_names"][8 * 4 - 1], "mae_4");
    let m = |key: &str, i: usize, j: usize| v[key][i][j].as_f64().unwrap();
    for i in 0..4 {
        let ypi: f64 = (0..32).map(|p| y[i][p].as_f64().unwrap() * pi[p]).sum();
        let mut want = v["tau"][i].as_f64().unwrap();
        for j in 0..4 {
            want += m("Lambda", i, j) * qdd[j] + m("Omega", i, j) * qd[j] + m("E", i, j) * q[j];
        }
        assert!(
            (ypi - want).abs() < 1e-9 * want.abs().max(1.0),
            "joint {i}: {ypi} vs {want}"
        );
    }
}

#[test]
fn derive_regressor_prints_the_base_parameters() {
    let v = json(&fishdyn(&[
        "derive",
        "--regressor",
        "--links",
        "2",
        "--format",
        "json",
    ]));
    assert_eq!(v["count"], 8);
    assert_eq!(v["expected_count"], 8);
    let names: Vec<&str> = v["base_parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "J1R", "J2R", "mLc2", "Ma0_1", "Ma0_2", "Ma1_2", "mas_2R", "mae_2"
        ]
    );
    assert_eq!(v["base_parameters"][0]["formula"], "J1 + Ma2_1 + L1^2*m2");
    let text = fishdyn(&["derive", "--regressor", "--links", "3"]);
    assert!(text.status.success());
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("13 base parameters (theory 5N - 2 = 13)"),
        "{text}"
    );
    let latex = fishdyn(&["derive", "--regressor", "--links", "2", "--format", "latex"]);
    assert!(String::from_utf8_lossy(&latex.stdout).contains("\\begin{align*}"));
}

/// `excite` designs a trajectory for the servo robot; torques of model D (the loop model)
/// with 1 % noise are added; `identify` fits them and predicts a second record within 2 %.
#[test]
fn excite_then_identify_round_trip() {
    let dir = temp_dir("round");
    let geometry = servo();
    let g = geometry.to_str().unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    for (path, seed) in [(&a, "1"), (&b, "2")] {
        let o = fishdyn(&[
            "excite",
            "--geometry",
            g,
            "--out",
            path.to_str().unwrap(),
            "--seed",
            seed,
            "--iterations",
            "40",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains("condition number"), "{}", stderr(&o));
    }
    let vehicle = geometry::Vehicle::from_path(&geometry).unwrap();
    let n = vehicle.links.len();
    let mut noise_state = 12345u64;
    let mut noise = move || {
        noise_state = noise_state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        // Sum of four uniforms: roughly normal, unit variance.
        (0..4)
            .map(|k| ((noise_state >> (16 * k)) & 0xffff) as f64 / 65535.0 - 0.5)
            .sum::<f64>()
            * 3f64.sqrt()
    };
    for path in [&a, &b] {
        // `excite` writes t, q1..qN, qd1..qdN, qdd1..qddN, U (no torques yet).
        let text = std::fs::read_to_string(path).unwrap();
        let mut lines = text.lines();
        let mut header = vec!["t".to_string()];
        for prefix in ["q", "qd", "qdd"] {
            header.extend((1..=n).map(|j| format!("{prefix}{j}")));
        }
        header.push("U".into());
        assert_eq!(lines.next().unwrap(), header.join(","));
        let mut samples: Vec<ident::data::Sample> = lines
            .map(|l| {
                let x: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
                ident::data::Sample {
                    t: x[0],
                    q: x[1..=n].to_vec(),
                    qd: x[n + 1..=2 * n].to_vec(),
                    qdd: x[2 * n + 1..=3 * n].to_vec(),
                    u: x[3 * n + 1],
                    tau: vec![0.0; n],
                }
            })
            .collect();
        let mut rms = vec![0.0; n];
        let count = samples.len() as f64;
        for s in &mut samples {
            let p = models::Parameters::try_new(vehicle.links.clone(), vehicle.link_moments(), s.u)
                .unwrap();
            let model = models::AnyChain::new(&p).unwrap();
            model.inverse_dynamics_hydro(&s.q, &s.qd, &s.qdd, &mut s.tau);
            for (r, t) in rms.iter_mut().zip(&s.tau) {
                *r += t * t / count;
            }
        }
        for s in &mut samples {
            for (t, r) in s.tau.iter_mut().zip(&rms) {
                *t += 0.01 * r.sqrt() * noise();
            }
        }
        std::fs::write(path, ident::data::to_csv(&samples, true)).unwrap();
    }
    let fitted = dir.join("fitted.toml");
    let v = json(&fishdyn(&[
        "identify",
        "--geometry",
        g,
        "--data",
        a.to_str().unwrap(),
        "--validate",
        b.to_str().unwrap(),
        "--json",
        "--out",
        fitted.to_str().unwrap(),
    ]));
    // The written geometry's model D (the loop model) equals the fitted Y_B β.
    let written = geometry::Vehicle::from_path(&fitted).unwrap();
    assert!(written.added_mass.is_some());
    let beta: Vec<f64> = v["base_parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["value"].as_f64().unwrap())
        .collect();
    let y =
        ident::NumericRegressor::new(&vehicle.links.iter().map(|l| l.length).collect::<Vec<_>>())
            .unwrap();
    for (k, u) in [0.2, 0.7].into_iter().enumerate() {
        let p =
            models::Parameters::try_new(written.links.clone(), written.link_moments(), u).unwrap();
        let model = models::AnyChain::new(&p).unwrap();
        let x = |j: usize| ((k * 7 + j) as f64 * 0.37).sin();
        let (q, qd, qdd): (Vec<f64>, Vec<f64>, Vec<f64>) = (
            (0..n).map(x).collect(),
            (0..n).map(|j| 2.0 * x(j + 3)).collect(),
            (0..n).map(|j| 5.0 * x(j + 5)).collect(),
        );
        let mut tau = vec![0.0; n];
        model.inverse_dynamics_hydro(&q, &qd, &qdd, &mut tau);
        let want = y.torque(&beta, &q, &qd, &qdd, u);
        for i in 0..n {
            assert!(
                (tau[i] - want[i]).abs() < 1e-9 * want[i].abs().max(1e-3),
                "joint {i}: {} vs {}",
                tau[i],
                want[i]
            );
        }
    }
    assert_eq!(v["base_parameters"].as_array().unwrap().len(), 5 * n - 2);
    for key in ["name", "formula", "value", "std"] {
        assert!(!v["base_parameters"][0][key].is_null(), "{key}");
    }
    let rel = v["validation_rms_relative"].as_f64().unwrap();
    assert!(rel < 0.02, "validation {rel}");
    assert!(v["rms_residual"].as_f64().unwrap() > 0.0);
    assert!(v["validation_rms"].as_f64().unwrap() > 0.0);
    assert!(v["condition_number"].as_f64().unwrap() >= 1.0);
    let text = fishdyn(&["identify", "--geometry", g, "--data", a.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("condition number"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn identify_refuses_bad_data_in_one_line() {
    let dir = temp_dir("bad");
    let geometry = servo();
    let g = geometry.to_str().unwrap();
    let n = geometry::Vehicle::from_path(&geometry).unwrap().links.len();
    let header = {
        let mut h = vec!["t".to_string()];
        h.extend((1..=n).map(|j| format!("q{j}")));
        h.extend((1..=n).map(|j| format!("tau{j}")));
        h.push("U".into());
        h.join(",")
    };
    let row_at = |t: f64, x: &str, u: &str| {
        let mut r = vec![t.to_string()];
        r.extend((0..2 * n).map(|k| {
            if k == 1 {
                x.to_string()
            } else {
                format!("{}", (t * (k + 1) as f64).sin())
            }
        }));
        r.push(u.into());
        r.join(",")
    };
    let row = |t: f64, x: &str| row_at(t, x, "0.5");
    let write = |name: &str, rows: Vec<String>| {
        let p = dir.join(name);
        std::fs::write(&p, format!("{header}\n{}\n", rows.join("\n"))).unwrap();
        p
    };
    let nan = write(
        "nan.csv",
        (0..50)
            .map(|k| row(k as f64 * 0.01, if k == 7 { "nan" } else { "0.1" }))
            .collect(),
    );
    fails_with(
        &fishdyn(&["identify", "--geometry", g, "--data", nan.to_str().unwrap()]),
        &["nan.csv", "line 9", "q2", "not a finite number"],
    );
    let mut rows: Vec<String> = (0..50).map(|k| row(k as f64 * 0.01, "0.1")).collect();
    rows[20] = row(0.1, "0.1");
    let back = write("back.csv", rows);
    fails_with(
        &fishdyn(&[
            "identify",
            "--geometry",
            g,
            "--data",
            back.to_str().unwrap(),
        ]),
        &["back.csv", "line 22", "does not increase"],
    );
    let few = write(
        "few.csv",
        (0..12).map(|k| row(k as f64 * 0.01, "0.1")).collect(),
    );
    fails_with(
        &fishdyn(&["identify", "--geometry", g, "--data", few.to_str().unwrap()]),
        &["few.csv", "too few"],
    );
    // Not swimming (U = 0): the speed-dependent parameters are not excited.
    let still = write(
        "still.csv",
        (0..400)
            .map(|k| row_at(k as f64 * 0.01, "0.1", "0"))
            .collect(),
    );
    fails_with(
        &fishdyn(&[
            "identify",
            "--geometry",
            g,
            "--data",
            still.to_str().unwrap(),
        ]),
        &["still.csv", "rank deficient", "does not determine"],
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A geometry that states what the regressor does not carry (gravity, joint friction) is
/// refused by `excite` and `identify` in one line naming the file and the field, instead of
/// being fitted as if those terms were absent.
#[test]
fn identification_refuses_terms_the_regressor_does_not_carry() {
    let dir = temp_dir("loads");
    let text = std::fs::read_to_string(servo()).unwrap();
    let vertical = dir.join("vertical.toml");
    std::fs::write(
        &vertical,
        format!("{text}\n[environment]\ngravity = [0.0, -9.80665]\n"),
    )
    .unwrap();
    let damped = dir.join("damped.toml");
    let mut lines: Vec<&str> = text.lines().collect();
    let first = lines
        .iter()
        .position(|l| l.starts_with("[[links]]"))
        .unwrap();
    lines.insert(first + 1, "joint_damping = 0.05");
    std::fs::write(&damped, lines.join("\n")).unwrap();
    let data = dir.join("unused.csv");
    std::fs::write(&data, "t,q1\n").unwrap();
    for (file, field) in [
        (&vertical, "gravity = [0, -9.80665]"),
        (&damped, "links[0].joint_damping = 0.05"),
    ] {
        let g = file.to_str().unwrap();
        let name = file.file_name().unwrap().to_str().unwrap();
        fails_with(
            &fishdyn(&[
                "identify",
                "--geometry",
                g,
                "--data",
                data.to_str().unwrap(),
            ]),
            &[name, field, "regressor does not carry"],
        );
        fails_with(
            &fishdyn(&[
                "excite",
                "--geometry",
                g,
                "--out",
                dir.join("x.csv").to_str().unwrap(),
            ]),
            &[name, field, "regressor does not carry"],
        );
    }
}
