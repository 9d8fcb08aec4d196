//! `fishdyn swim`: its JSON contract (the keys and units its module docs list), the files it
//! writes, its refusals.

mod common;

use common::*;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let dir = Scratch::new("swim-json");
    let mut all = vec!["swim", "--json"];
    all.extend_from_slice(args);
    serde_json::from_str(&fishdyn_ok(&dir.0, &all)).unwrap()
}

/// In vacuum over 5 s of gait the momentum drifts by at most 1e-6 of the momentum the parts
/// carry; the water keys are there too.
#[test]
fn vacuum_conserves_momentum() {
    let v = json(&["--vacuum", "--duration", "5"]);
    let drift = v["momentum_drift_relative"].as_f64().unwrap();
    assert!(drift <= 1e-6, "{drift}");
    for key in [
        "speed_m_s",
        "speed_body_lengths_per_s",
        "yaw_recoil_deg",
        "turn_rate_deg_s",
        "path_radius_m",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    assert_eq!(v["files"].as_array().unwrap().len(), 0);
}

/// In water the momentum key is absent (not a vacuum run), and the JSON reports the library's
/// run exactly: the same speed and torques as `freeswim::swimming::swim` with the same
/// settings. Whether that speed is right is `freeswim/tests/thrust_balance.rs`'s question
/// (Lighthill's thrust against the drag).
#[test]
fn water_swims_forward() {
    let v = json(&["--duration", "8"]);
    assert!(v.get("momentum_drift_relative").is_none());
    let vcuuv = geometry::Vehicle::vcuuv();
    let mut settings = freeswim::swimming::Settings::of_vehicle(&vcuuv, freeswim::Medium::Water);
    settings.duration = 8.0;
    let run = freeswim::swimming::swim(&vcuuv, &settings).unwrap().summary;
    assert_eq!(v["speed_m_s"].as_f64().unwrap(), run.speed);
    assert_eq!(
        v["speed_body_lengths_per_s"].as_f64().unwrap(),
        run.speed_body_lengths
    );
    assert!(run.speed > 0.0);
    let peaks: Vec<f64> = v["torque_peak_n_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(peaks, run.peak_torque);
}

/// The CSV and four figures land in --out.
#[test]
fn writes_csv_and_figures() {
    let dir = Scratch::new("swim-files");
    fishdyn_ok(
        &dir.0,
        &[
            "swim",
            "--vacuum",
            "--duration",
            "2",
            "--out",
            &dir.arg("out"),
        ],
    );
    let (header, rows) = read_csv(&dir.join("out/swim.csv"));
    assert_eq!(header[0], "t_s");
    assert_eq!(header.len(), 9 + 4);
    assert!(rows.len() > 50);
    for f in ["swim_path", "swim_heading", "swim_speed", "swim_recoil"] {
        assert_png(&dir.join(&format!("out/{f}.png")));
    }
}

/// A geometry without a [forebody] is refused in one line; so is a bad flag.
#[test]
fn refusals() {
    let dir = Scratch::new("swim-bad");
    let text = geometry::VCUUV_TOML;
    let start = text.find("[forebody]").expect("the VCUUV has a forebody");
    let end = start
        + text[start..]
            .find("# Resistive drag")
            .expect("drag comment");
    let clamped = format!("{}{}", &text[..start], &text[end..]);
    std::fs::write(dir.join("clamped.toml"), clamped).unwrap();
    let out = fishdyn(
        &dir.0,
        &["swim", "--geometry", &dir.arg("clamped.toml"), "--json"],
    );
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("[forebody]"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let out = fishdyn(&dir.0, &["swim", "--duration", "-1"]);
    assert_flag_error(&out, "--duration");
}
