//! `fishdyn kinematics`: files written, the JSON contract, agreement with `swim`, bad flags.

mod common;

use common::*;
use serde_json::Value;
use swim::gait::JointTrajectory;

/// Relative agreement of numbers that went through JSON: serde_json prints the shortest
/// round-trip representation, but its default parser may be one ulp off (it is exact only
/// with the `float_roundtrip` feature), so allow a few ulps.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
}

#[test]
fn writes_csv_and_both_figures() {
    let dir = Scratch::new("kin-files");
    let stdout = fishdyn_ok(
        &dir.0,
        &[
            "kinematics",
            "--cycles",
            "2",
            "--rate",
            "50",
            "--out",
            &dir.arg("out"),
        ],
    );
    let (header, rows) = read_csv(&dir.join("out/kinematics.csv"));
    let mut expected = vec!["t_s".to_owned()];
    for (prefix, unit) in [("q", "rad"), ("qd", "rad_s"), ("qdd", "rad_s2")] {
        expected.extend((1..=4).map(|j| format!("{prefix}{j}_{unit}")));
    }
    assert_eq!(header, expected);
    // Two periods of 1 s (the VCUUV gait is 1.0 Hz) at 50 samples/s, both ends included.
    assert_eq!(rows.len(), 101);
    assert!(rows.iter().all(|r| r.len() == 13));
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[100][0] - 2.0).abs() < 1e-12);
    assert_png(&dir.join("out/fig2-2_tail_shape.png"));
    assert_png(&dir.join("out/fig2-14_joint_angles.png"));
    for text in ["16", "7–10", "Table 2.1", "truncation bound", "α_max"] {
        assert!(stdout.contains(text), "missing {text:?} in:\n{stdout}");
    }
}

#[test]
fn default_output_directory_is_created_in_the_working_directory() {
    let dir = Scratch::new("kin-default");
    fishdyn_ok(&dir.0, &["kinematics", "--rate", "20"]);
    assert!(dir.join("kinematics/kinematics.csv").is_file());
    assert_png(&dir.join("kinematics/fig2-2_tail_shape.png"));
}

#[test]
fn csv_columns_are_consistent_derivatives() {
    // The rate and acceleration columns must be the time derivatives of the angle columns.
    // Central differences at h = 1 ms have error h²/6·max|q'''| ≤ 1e-6/6 · (2π)³ · 0.29 ≈ 1.2e-5
    // rad/s for the first derivative (q4 has amplitude 0.29 rad at 1 Hz, and its higher
    // harmonics are small), and h²/12·max|q''''| ≈ 4e-5 rad/s² for the second (rounding adds
    // only 2e-16·0.3/h² ≈ 6e-11); 1e-3 leaves margin while any column mix-up gives errors of
    // order 0.1–10.
    let dir = Scratch::new("kin-deriv");
    fishdyn_ok(
        &dir.0,
        &["kinematics", "--rate", "1000", "--out", &dir.arg("out")],
    );
    let (_, rows) = read_csv(&dir.join("out/kinematics.csv"));
    let h = 1e-3;
    for k in 1..rows.len() - 1 {
        for j in 0..4 {
            let (q, qd, qdd) = (1 + j, 5 + j, 9 + j);
            let rate = (rows[k + 1][q] - rows[k - 1][q]) / (2.0 * h);
            let accel = (rows[k + 1][q] - 2.0 * rows[k][q] + rows[k - 1][q]) / (h * h);
            assert!((rate - rows[k][qd]).abs() < 1e-3, "row {k} joint {}", j + 1);
            assert!(
                (accel - rows[k][qdd]).abs() < 1e-3,
                "row {k} joint {}",
                j + 1
            );
        }
    }
}

#[test]
fn json_contract_matches_the_swim_library() {
    let dir = Scratch::new("kin-json");
    let stdout = fishdyn_ok(&dir.0, &["kinematics", "--json", "--out", &dir.arg("out")]);
    assert_eq!(stdout.trim_end().lines().count(), 1, "one JSON object");
    let v: Value = serde_json::from_str(&stdout).expect("JSON");
    let vehicle = geometry::Vehicle::vcuuv();
    let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait).unwrap();
    assert_eq!(v["frequency_hz"].as_f64(), Some(vehicle.gait.frequency));
    let amplitudes: Vec<f64> = v["amplitude_rad"]
        .as_array()
        .expect("amplitude_rad array")
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    assert_eq!(amplitudes.len(), 4);
    for (a, b) in amplitudes.iter().zip(trajectory.amplitudes()) {
        assert!(close(*a, *b), "{a} vs swim {b}");
    }
    // §2.5: the caudal fin swings 16°; the embedded θ0 was chosen to reproduce it (docs/model.md
    // §14.2, to the file's two decimals of θ0), so this checks that the chosen θ0 is the one in
    // use, not the kinematics: those are held to an independent evaluation of the wave in
    // `joint_angles_are_the_chord_fit_of_barretts_wave` below.
    assert!(
        (amplitudes[3].to_degrees() - 16.0).abs() < 0.05,
        "{}",
        amplitudes[3]
    );
    // The linkage tip then sweeps 0.139 body lengths, not Table 2.1's 0.115 (§14.2's
    // contradiction, printed to three decimals).
    let tip = v["tip_excursion_body_lengths"].as_f64().unwrap();
    assert!((tip - 0.139).abs() <= 0.0005, "{tip}");
    // The CSV agrees with the library at every sample (Display of f64 round-trips exactly).
    let (_, rows) = read_csv(&dir.join("out/kinematics.csv"));
    for row in rows.iter().step_by(17) {
        let s = trajectory.eval(row[0]).unwrap();
        let expected: Vec<f64> = [&s.q, &s.qd, &s.qdd]
            .into_iter()
            .flatten()
            .copied()
            .collect();
        assert_eq!(&row[1..], &expected[..], "t = {}", row[0]);
    }
}

#[test]
fn three_link_geometry_gives_complete_output() {
    let dir = Scratch::new("kin-three");
    std::fs::write(dir.join("three.toml"), three_link_toml()).unwrap();
    let stdout = fishdyn_ok(
        &dir.0,
        &[
            "kinematics",
            "--geometry",
            &dir.arg("three.toml"),
            "--json",
            "--out",
            &dir.arg("out"),
        ],
    );
    let v: Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(v["amplitude_rad"].as_array().unwrap().len(), 3);
    let (header, rows) = read_csv(&dir.join("out/kinematics.csv"));
    assert_eq!(header.len(), 1 + 3 * 3);
    assert!(rows.len() > 1 && rows.iter().all(|r| r.len() == 10));
    assert_png(&dir.join("out/fig2-2_tail_shape.png"));
    assert_png(&dir.join("out/fig2-14_joint_angles.png"));
}

#[test]
fn json_on_stdout_writes_no_files_unless_out_is_given() {
    for command in ["kinematics", "compare"] {
        let dir = Scratch::new(&format!("{command}-json-only"));
        let stdout = fishdyn_ok(&dir.0, &[command, "--json"]);
        let v: Value = serde_json::from_str(&stdout).expect("JSON");
        assert_eq!(
            v["files"].as_array().map(Vec::len),
            Some(0),
            "{command}: {v}"
        );
        let written: Vec<_> = std::fs::read_dir(&dir.0).unwrap().collect();
        assert!(written.is_empty(), "{command} --json wrote {written:?}");
    }
}

#[test]
fn nine_link_geometry_is_not_limited_by_the_generated_dynamics() {
    // Kinematics needs no generated dynamics, so chains longer than eight links work; the
    // joint-angle figure then uses one panel per eight joints.
    let dir = Scratch::new("kin-nine");
    std::fs::write(dir.join("nine.toml"), nine_link_toml()).unwrap();
    let stdout = fishdyn_ok(
        &dir.0,
        &[
            "kinematics",
            "--geometry",
            &dir.arg("nine.toml"),
            "--json",
            "--out",
            &dir.arg("out"),
        ],
    );
    let v: Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(v["amplitude_rad"].as_array().unwrap().len(), 9);
    assert_png(&dir.join("out/fig2-14_joint_angles.png"));
}

#[test]
fn bad_flags_exit_2_with_one_line_naming_the_flag() {
    let dir = Scratch::new("kin-bad");
    let out = dir.arg("out");
    for (flag, value) in [
        ("--cycles", "0"),
        ("--cycles", "-1"),
        ("--cycles", "inf"),
        ("--rate", "0"),
        ("--rate", "-50"),
        ("--rate", "NaN"),
        ("--rate", "1e12"),
    ] {
        let result = fishdyn(&dir.0, &["kinematics", flag, value, "--out", &out]);
        assert_flag_error(&result, flag);
    }
    let result = fishdyn(
        &dir.0,
        &["kinematics", "--geometry", &dir.arg("missing.toml")],
    );
    assert_eq!(result.status.code(), Some(2));
    assert_eq!(
        String::from_utf8_lossy(&result.stderr)
            .trim_end()
            .lines()
            .count(),
        1
    );
}

/// Joints 2–4 on Barrett's travelling wave in the calibrated reading (thesis eqs 2.1–2.2,
/// docs/model.md §14.2): y(x, t) = a(x) sin(kx − ωt) − a(0) sin(−ωt) with the envelope
/// a(x) = κ (c1 ξ + c2 ξ²), ξ = x + 46.02 in from the nose, κ = 0.3873, Table 2.1's c1 = 0.00372,
/// c2 = 0.002 /in, λ = 109.2 in, x in inches aft of joint 1, 1.0 Hz), each the point of the
/// wave at the link's length (Table 2.2: 11.45, 11.20, 10.33 in) from the joint before, found
/// here by bisection; the relative angles q1..q3 between those chords. Returns q1..q3 at time
/// t, rad.
fn barrett_chord_angles(t: f64) -> [f64; 3] {
    use std::f64::consts::PI;
    let (c1, c2, k, omega) = (0.00372, 0.002, 2.0 * PI / 109.2, 2.0 * PI * 1.0);
    let (kappa, nose) = (0.3873, 46.02);
    let a = |x: f64| kappa * (c1 * (x + nose) + c2 * (x + nose) * (x + nose));
    let y = |x: f64| a(x) * (k * x - omega * t).sin() + a(0.0) * (omega * t).sin();
    let (mut px, mut py) = (0.0_f64, 0.0_f64);
    let (mut previous, mut q) = (0.0, [0.0; 3]);
    for (i, l) in [11.45, 11.20, 10.33].into_iter().enumerate() {
        // g(X) = |(X, y(X)) − p|² − l² is negative at X = px and positive at px + l.
        let g = |x: f64| (x - px).powi(2) + (y(x) - py).powi(2) - l * l;
        let (mut lo, mut hi) = (px, px + l);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        let (x, yx) = (0.5 * (lo + hi), y(0.5 * (lo + hi)));
        let theta = (yx - py).atan2(x - px);
        q[i] = theta - previous;
        previous = theta;
        (px, py) = (x, yx);
    }
    q
}

/// The joint angles the command writes are the chord fit of Barrett's wave, evaluated here
/// independently of `swim` (a quantity nobody tuned, unlike the tip excursion): at every
/// sample of one period, to 1e-8 rad (the series' truncation, which the command prints, is
/// below 1e-9 rad; the bisection is exact to rounding), and the peak |q_i| in the JSON is the
/// wave's (docs/model.md §14.2: 8.24°, 7.73°, 9.53°) to within the sampling of its crest.
#[test]
fn joint_angles_are_the_chord_fit_of_barretts_wave() {
    let dir = Scratch::new("kin-barrett");
    let stdout = fishdyn_ok(
        &dir.0,
        &[
            "kinematics",
            "--json",
            "--rate",
            "100",
            "--out",
            &dir.arg("out"),
        ],
    );
    let v: Value = serde_json::from_str(&stdout).expect("JSON");
    let (_, rows) = read_csv(&dir.join("out/kinematics.csv"));
    assert_eq!(rows.len(), 101);
    for row in &rows {
        let q = barrett_chord_angles(row[0]);
        for j in 0..3 {
            assert!(
                (row[1 + j] - q[j]).abs() < 1e-8,
                "t = {}, q{}: {} vs the wave's {}",
                row[0],
                j + 1,
                row[1 + j],
                q[j]
            );
        }
    }
    // 4000 instants: the sampled crest is within (π/4000)²/2 ≈ 3e-7 of the peak.
    let mut peak = [0.0_f64; 3];
    for k in 0..4000 {
        let q = barrett_chord_angles(k as f64 / 4000.0);
        for j in 0..3 {
            peak[j] = peak[j].max(q[j].abs());
        }
    }
    let amplitudes = &v["amplitude_rad"];
    for j in 0..3 {
        let a = amplitudes[j].as_f64().unwrap();
        assert!(
            (a / peak[j] - 1.0).abs() < 1e-6,
            "joint {}: {a} vs {}",
            j + 1,
            peak[j]
        );
        let degrees = [8.24, 7.73, 9.53][j];
        assert!(
            (peak[j].to_degrees() - degrees).abs() <= 0.005,
            "{}",
            peak[j].to_degrees()
        );
    }
}
