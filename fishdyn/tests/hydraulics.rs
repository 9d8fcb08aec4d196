//! `fishdyn hydraulics` end to end: the JSON contract (`umax_inlbf`, `table_c2`), the
//! figures, and a recorded CSV history.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn fishdyn(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(args)
        .output()
        .expect("the fishdyn binary runs");
    assert!(
        out.status.success(),
        "fishdyn {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

fn json(args: &[&str]) -> Value {
    serde_json::from_str(&fishdyn(args)).expect("one JSON object")
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("fishdyn-hydraulics-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary directory");
    dir
}

/// docs/model.md §7: 1265, 661.8, 163.6, 131.0 in·lbf at 700 psi, to 0.5 % (the thesis rounded).
fn check_umax(v: &Value) {
    let umax: Vec<f64> = v["umax_inlbf"]
        .as_array()
        .expect("umax_inlbf is an array")
        .iter()
        .map(|x| x.as_f64().expect("numbers"))
        .collect();
    let printed = [1265.0, 661.8, 163.6, 131.0];
    assert_eq!(umax.len(), printed.len());
    for (u, p) in umax.iter().zip(printed) {
        assert!(((u - p) / p).abs() < 0.005, "{u} vs {p}");
    }
}

#[test]
fn default_gait_json_has_the_limits_and_a_summary() {
    let v = json(&["hydraulics", "--json"]);
    check_umax(&v);
    let s = &v["summary"];
    for key in [
        "flow_gpm_peak",
        "flow_gpm_mean",
        "current_ma_peak",
        "current_ma_mean",
        "power_in_w_peak",
        "power_in_w_mean",
        "power_out_w_peak",
        "power_out_w_mean",
    ] {
        assert!(s[key].as_f64().is_some_and(f64::is_finite), "summary.{key}");
    }
    assert!(v["source"].as_str().unwrap().contains("feedforward"));
}

/// The nine Table C.2 keys are present and finite, and the input power is the header
/// pressure times the total flow (320 psi × gpm → W with docs/model.md §1's factors), peak and
/// mean, an identity the thesis's own table satisfies to 1 % (0.46 gpm → 64.0 W vs 64.5 W).
#[test]
fn appendix_c_json_has_table_c2() {
    let v = json(&["hydraulics", "--study", "appendix-c", "--json"]);
    check_umax(&v);
    let t = &v["table_c2"];
    let get = |k: &str| {
        t[k].as_f64()
            .filter(|x| x.is_finite())
            .unwrap_or_else(|| panic!("table_c2.{k}"))
    };
    for key in [
        "flow_gpm_max",
        "flow_gpm_avg",
        "power_in_w_peak",
        "power_in_w_avg",
        "power_out_w_peak",
        "power_out_w_avg",
        "efficiency_avg",
        "current_ma_peak",
        "current_ma_avg",
    ] {
        get(key);
    }
    let watts_per_gpm = 320.0 * 6894.757 * 6.30901964e-5;
    // Rounded factors of docs/model.md §1 (7 significant figures): 1e-6 relative.
    assert!((get("power_in_w_peak") / (get("flow_gpm_max") * watts_per_gpm) - 1.0).abs() < 1e-6);
    assert!((get("power_in_w_avg") / (get("flow_gpm_avg") * watts_per_gpm) - 1.0).abs() < 1e-6);
    let e = get("power_out_w_avg") / get("power_in_w_avg");
    assert!((get("efficiency_avg") - e).abs() < 1e-12);
    assert_eq!(
        v["thesis_table_c2"]["current_ma_peak"].as_f64(),
        Some(136.0)
    );
}

#[test]
fn figures_c1_to_c6_are_written() {
    let dir = scratch("figures");
    let text = fishdyn(&[
        "hydraulics",
        "--study",
        "appendix-c",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(text.contains("Table C.2"));
    let mut pngs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name != "hydraulics.csv")
        .collect();
    pngs.sort();
    assert_eq!(pngs.len(), 6, "{pngs:?}");
    // The data behind the figures: 2 s at 4000 steps (docs/hydraulics.md), in thesis units.
    let csv = std::fs::read_to_string(dir.join("hydraulics.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,extension1_in,rate1_in_s,pressure1_psi"),
        "{header}"
    );
    assert!(header.ends_with("total_flow_gpm,total_current_mA,power_in_W,power_out_W"));
    assert_eq!(csv.lines().count(), 1 + 4001);
    for (k, name) in pngs.iter().enumerate() {
        assert!(name.starts_with(&format!("fig_c{}_", k + 1)), "{name}");
        let bytes = std::fs::read(dir.join(name)).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A recorded history: the hip moving at q̇1 = −0.1 rad/s at q = 0 against −100 in·lbf
/// (−11.2984829 N·m). By hand (bore 1 in, arm 2.3 in, 700 psi, 0.008 gpm/mA at 1000 psi):
/// flow π/4 · 0.23 in³/s = 0.046920 gpm, pressure 55.358 psi, current 7.3049 mA.
/// Tolerance 1e-4 relative: the hand values are rounded to 5 significant figures.
#[test]
fn a_csv_history_drives_the_plant() {
    let dir = scratch("history");
    let path = dir.join("history.csv");
    let mut csv = String::from(
        "t_s,q1_rad,q2_rad,q3_rad,q4_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,qd4_rad_s,tau1_nm,tau2_nm,tau3_nm,tau4_nm\n",
    );
    for t in ["0.0", "0.5", "1.0"] {
        csv.push_str(&format!("{t},0,0,0,0,-0.1,0,0,0,-11.2984829,0,0,0\n"));
    }
    std::fs::write(&path, csv).unwrap();
    let v = json(&["hydraulics", "--json", "--history", path.to_str().unwrap()]);
    let s = &v["summary"];
    let close = |k: &str, want: f64| {
        let got = s[k].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 1e-4, "{k}: {got} vs {want}");
    };
    close("flow_gpm_mean", 0.046920);
    close("current_ma_peak", 7.3049);
    assert!((s["cylinder_pressure_psi_peak"][0].as_f64().unwrap() / 55.358 - 1.0).abs() < 1e-4);
    assert_eq!(s["over_pressure_samples"].as_u64(), Some(0));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_history_is_one_error_line() {
    let out = Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(["hydraulics", "--history", "/nonexistent/history.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("fishdyn: error: cannot read /nonexistent/history.csv"),
        "{err}"
    );
}
