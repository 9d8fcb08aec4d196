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

/// u_max by hand, docs/model.md §7's convention: 700 psi × bore area × the lateral offset of
/// the distal attachment, with the VCUUV's bores (1, 0.75, 0.5, 0.5 in) and offsets (2.3,
/// 2.144, 1.19, 0.953 in, geometry/vcuuv.toml's points after thesis Table 2.3). Exact
/// arithmetic on exact inputs: 1e-9 relative is rounding.
#[test]
fn actuator_limits_are_pressure_times_area_times_offset() {
    let v = json(&["hydraulics", "--json"]);
    let umax = numbers(&v["umax_inlbf"]);
    let area = |bore: f64| std::f64::consts::FRAC_PI_4 * bore * bore;
    let hand = [
        700.0 * area(1.0) * 2.3,
        700.0 * area(0.75) * 2.144,
        700.0 * area(0.5) * 1.19,
        700.0 * area(0.5) * 0.953,
    ];
    assert_eq!(umax.len(), 4);
    for (u, h) in umax.iter().zip(hand) {
        assert!((u / h - 1.0).abs() < 1e-9, "{u} vs {h} by hand");
    }
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("{v} is not an array"))
        .iter()
        .map(|x| x.as_f64().expect("numbers"))
        .collect()
}

/// Trapp 1998, Table C.2 ("Hydraulic Plant Final Summary"), as printed: flow 0.46 gpm max,
/// 0.35 gpm average; input power 64.5 W peak, 48.7 W average; output power 23.5 W peak,
/// 18.7 W average; average efficiency 39 %; control current 136 mA peak, 110 mA average.
const TABLE_C2: [(&str, f64); 9] = [
    ("flow_gpm_max", 0.46),
    ("flow_gpm_avg", 0.35),
    ("power_in_w_peak", 64.5),
    ("power_in_w_avg", 48.7),
    ("power_out_w_peak", 23.5),
    ("power_out_w_avg", 18.7),
    ("efficiency_avg", 0.39),
    ("current_ma_peak", 136.0),
    ("current_ma_avg", 110.0),
];

/// The Appendix C study against Trapp 1998, Table C.2, and against the table's inputs worked
/// through by hand.
///
/// Table C.2's inputs: 0.5 Hz, maximum torques 950, 500, 200, 150 in·lbf, moment arms 4.76,
/// 4.76, 3.18, 1.59 in, bores 1 in (hip) and 0.75 in, alternating orientation, 320 psi; C.3:
/// 30° lag between joints, piston stroke = arm × sin(maximum joint angle), force = moment /
/// arm, pressure = force / the driving chamber's area; the valve 0.4 gpm at 50 mA and
/// 1000 psi with Darcy's square root. docs/hydraulics.md's readings: sinusoids, torque leading
/// the stroke by ψ = 45°, rods 3/8 in (hip) and 5/16 in, amplitudes the gait's peak joint
/// angles, hip bore-proximal then alternating, current the total Σ|I|.
///
/// With s_i = d_i sin θ_i sin x_i, x_i = ωt − (i−1)·30°, and F_i = (τ_i/d_i) sin(x_i + ψ):
/// * peak force τ_i/d_i (lbf); peak pressure F_i/A_annulus (the driving side reaches the full
///   force on both strokes when ψ = 45°, and the annulus is the smaller area);
/// * mean Σ|f| = Σ d_i sin θ_i ω (A_bore + A_annulus)/π (each chamber drives half a period,
///   mean |cos| over a half period = 2/π);
/// * mean output power Σ F ṡ = (ω/2) sin ψ Σ τ_i sin θ_i (mean of sin(x + ψ) cos x);
/// * mean input power 320 psi × mean flow, efficiency = output / input;
/// * peaks of Σ F ṡ, Σ|f| and Σ|I| and the mean of Σ|I| on a 20 000-point grid of one period.
///
/// Tolerance 1e-4 relative: the program samples 4001 instants of 2 s (a peak sampled off its
/// crest errs by (ω h/2)²/2 ≈ 3e-7; the trapezoid rule on these continuous waveforms by
/// O(h²) ≈ 1e-7), while a wrong area, rod or arm moves these numbers by a percent or more.
#[test]
fn appendix_c_matches_table_c2_and_the_hand_computation() {
    use std::f64::consts::PI;
    // On the as-printed VCUUV, whose joint amplitudes docs/hydraulics.md quotes (§14.4 of
    // docs/model.md; the calibrated gait's larger strokes give a higher efficiency).
    let dir = scratch("appendix-c");
    let printed = dir.join("as-printed.toml");
    std::fs::write(&printed, geometry::VCUUV_AS_PRINTED_TOML).unwrap();
    let v = json(&[
        "hydraulics",
        "--study",
        "appendix-c",
        "--json",
        "--geometry",
        printed.to_str().unwrap(),
    ]);
    let t = &v["table_c2"];
    let get = |k: &str| t[k].as_f64().unwrap_or_else(|| panic!("table_c2.{k}"));

    // The thesis's table, as the program carries it, and the percentages against it.
    for (key, printed) in TABLE_C2 {
        assert_eq!(v["thesis_table_c2"][key].as_f64(), Some(printed), "{key}");
        let percent = v["difference"][format!("{key}_percent")].as_f64().unwrap();
        let want = 100.0 * (get(key) - printed) / printed;
        assert!((percent - want).abs() < 1e-9, "{key}: {percent} vs {want}");
    }
    // Table C.2 prints the efficiency to two digits, 39 %: the study reproduces it at that
    // precision (±0.5 percentage points). The other entries differ by the amounts
    // docs/hydraulics.md states and explains (flows 20 % low); they are held to the hand
    // computation below instead.
    assert!(
        (get("efficiency_avg") - 0.39).abs() <= 0.005,
        "{}",
        get("efficiency_avg")
    );

    // The study's inputs (Table C.2 and docs/hydraulics.md), thesis units.
    let gait = geometry::Vehicle::vcuuv_as_printed();
    let amplitudes = swim::gait::JointTrajectory::from_gait(&gait.links, &gait.gait)
        .unwrap()
        .amplitudes()
        .to_vec();
    let assumed = numbers(&v["assumptions"]["joint_amplitudes_deg"]);
    for (a, d) in amplitudes.iter().zip(&assumed) {
        assert!((a.to_degrees() - d).abs() < 1e-12, "{a} rad vs {d}°");
    }
    // docs/hydraulics.md's 1.524°, 3.696°, 6.138°, 16.466°.
    for (a, d) in amplitudes.iter().zip([1.524, 3.696, 6.138, 16.466]) {
        assert!(
            (a.to_degrees() - d).abs() < 5e-4,
            "{}° vs {d}°",
            a.to_degrees()
        );
    }
    let torque = [950.0, 500.0, 200.0, 150.0]; // in·lbf
    let arm = [4.76, 4.76, 3.18, 1.59]; // in
    let bore = [1.0, 0.75, 0.75, 0.75]; // in
    let rod = [0.375, 0.3125, 0.3125, 0.3125]; // in
    let bore_proximal = [true, false, true, false];
    let (omega, lag, psi) = (2.0 * PI * 0.5, 30f64.to_radians(), 45f64.to_radians());
    let (supply_psi, gain, reference_psi) = (320.0, 0.4 / 50.0, 1000.0); // gpm/mA
    let area = |d: f64| PI / 4.0 * d * d;
    let a_bore: Vec<f64> = bore.iter().map(|&b| area(b)).collect();
    let a_annulus: Vec<f64> = bore
        .iter()
        .zip(&rod)
        .map(|(&b, &r)| area(b) - area(r))
        .collect();
    // Units: 1 gal = 231 in³; 1 in·lbf/s = 0.112984829 W; 1 psi·gpm = 6894.757 × 6.30901964e-5 W.
    let gpm_per_in3_s = 60.0 / 231.0;
    let watt_per_inlbf_s = 0.112_984_829;
    let watt_per_psi_gpm = 6894.757 * 6.309_019_64e-5;
    let stroke: Vec<f64> = (0..4).map(|i| arm[i] * amplitudes[i].sin()).collect(); // in

    let close = |what: &str, got: f64, want: f64| {
        assert!(
            (got / want - 1.0).abs() < 1e-4,
            "{what}: program {got}, by hand {want}"
        );
    };
    let summary = &v["summary"];
    let force = numbers(&summary["cylinder_force_lbf_peak"]);
    let pressure = numbers(&summary["cylinder_pressure_psi_peak"]);
    for i in 0..4 {
        close(
            &format!("peak force {}", i + 1),
            force[i],
            torque[i] / arm[i],
        );
        close(
            &format!("peak pressure {}", i + 1),
            pressure[i],
            torque[i] / arm[i] / a_annulus[i],
        );
    }
    let flow_avg = (0..4)
        .map(|i| stroke[i] * omega * (a_bore[i] + a_annulus[i]) / PI)
        .sum::<f64>()
        * gpm_per_in3_s;
    close("mean flow", get("flow_gpm_avg"), flow_avg);
    let out_avg = omega / 2.0
        * psi.sin()
        * (0..4).map(|i| torque[i] * amplitudes[i].sin()).sum::<f64>()
        * watt_per_inlbf_s;
    close("mean output power", get("power_out_w_avg"), out_avg);
    let in_avg = supply_psi * flow_avg * watt_per_psi_gpm;
    close("mean input power", get("power_in_w_avg"), in_avg);
    close("mean efficiency", get("efficiency_avg"), out_avg / in_avg);

    // Peaks and the current on a fine grid of one period.
    let points = 20_000;
    let (mut flow_peak, mut out_peak, mut current_peak, mut current_sum) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..points {
        let t = (k as f64 + 0.5) / points as f64 * 2.0;
        let (mut flow, mut out, mut current) = (0.0, 0.0, 0.0);
        for i in 0..4 {
            let x = omega * t - i as f64 * lag;
            let rate = stroke[i] * omega * x.cos(); // in/s
            let f = torque[i] / arm[i] * (x + psi).sin(); // lbf
            let bore_side = (rate >= 0.0) == bore_proximal[i];
            let a = if bore_side { a_bore[i] } else { a_annulus[i] };
            let q = a * rate.abs() * gpm_per_in3_s; // gpm
            let p = f * rate.signum() / a; // psi
            flow += q;
            out += f * rate * watt_per_inlbf_s;
            current += q / gain * (reference_psi / (supply_psi - p)).sqrt();
        }
        flow_peak = f64::max(flow_peak, flow);
        out_peak = f64::max(out_peak, out);
        current_peak = f64::max(current_peak, current);
        current_sum += current;
    }
    close("peak flow", get("flow_gpm_max"), flow_peak);
    close("peak output power", get("power_out_w_peak"), out_peak);
    close(
        "peak input power",
        get("power_in_w_peak"),
        supply_psi * flow_peak * watt_per_psi_gpm,
    );
    close("peak current", get("current_ma_peak"), current_peak);
    close(
        "mean current",
        get("current_ma_avg"),
        current_sum / points as f64,
    );
}
