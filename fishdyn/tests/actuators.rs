//! Controllers and simulation for any vehicle: actuator limits from `[actuators]`
//! without hydraulics, the error when a file has neither table, the stiff VCUUV (depth × 0.385,
//! poles to −18191 rad/s) through every scenario and the whole report, random 2- to 8-link
//! vehicles with depth profiles scaled 0.1× to 2×, and divergence messages that say whether the
//! closed loop or only its integration diverged.
//!
//! Stabilizing gains are checked independently of `lqr`'s own pole list: the eigenvalues of
//! `A − BK` are computed here from the JSON matrices.

mod common;

use common::{Scratch, assert_flag_error, fishdyn, fishdyn_ok};
use nalgebra::DMatrix;
use std::path::Path;

/// docs/model.md §8's 1 % specification at the gait frequency: mean |position error|, rad.
const SPEC_POSITION: f64 = 0.003;
/// ... mean |velocity error|, rad/s.
const SPEC_VELOCITY: f64 = 0.019;

/// Every `--scenario` value.
const SCENARIOS: [&str; 7] = [
    "nominal",
    "noise-disturbance",
    "high-noise",
    "model-over",
    "model-under",
    "saturation",
    "digital",
];

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).expect("one JSON object")
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn matrix(v: &serde_json::Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(numbers).collect();
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

/// `fishdyn lqr --json` on `geometry`; asserts the gain stabilizes the model, with the
/// eigenvalues of `A − BK` computed here, and returns the JSON.
fn assert_stabilizing_lqr(dir: &Path, geometry: &str) -> serde_json::Value {
    let v = json(&fishdyn_ok(dir, &["lqr", "--geometry", geometry, "--json"]));
    let (a, b, k) = (matrix(&v["A"]), matrix(&v["B"]), matrix(&v["K"]));
    let n = b.ncols();
    assert_eq!((a.shape(), k.shape()), ((2 * n, 2 * n), (n, 2 * n)));
    let closed = &a - &b * &k;
    let eig = closed.clone().complex_eigenvalues();
    let abscissa = eig.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    assert!(abscissa < 0.0, "{geometry}: A − BK has {eig}");
    v
}

/// Runs `simulate --json` for `scenario`: `Ok(json)` on success, `Err(stderr)` on exit 2, which
/// must be one line naming a physical cause (a numerical failure is a defect of the step
/// choice).
fn simulate(
    dir: &Path,
    geometry: &str,
    scenario: &str,
    extra: &[&str],
) -> Result<serde_json::Value, String> {
    let mut args = vec![
        "simulate",
        "--geometry",
        geometry,
        "--scenario",
        scenario,
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = fishdyn(dir, &args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if out.status.success() {
        return Ok(json(&String::from_utf8(out.stdout).unwrap()));
    }
    assert_eq!(
        out.status.code(),
        Some(2),
        "{geometry} {scenario}: {stderr}"
    );
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("; physical: ") && !stderr.contains("numerical"),
        "{geometry} {scenario}: exit 2 without a physical reason: {stderr}"
    );
    Err(stderr)
}

fn assert_meets_spec(v: &serde_json::Value, what: &str) {
    for (p, q) in numbers(&v["mean_pos_err"])
        .iter()
        .zip(numbers(&v["mean_vel_err"]))
    {
        assert!(*p <= SPEC_POSITION && q <= SPEC_VELOCITY, "{what}: {v}");
    }
}

/// The embedded as-printed VCUUV file (docs/model.md §14.4, strip theory's added mass, on
/// which the stiff variants' numbers were derived) with its depth profile multiplied by
/// `factor`.
fn vcuuv_with_depth(factor: f64) -> String {
    let text = geometry::VCUUV_AS_PRINTED_TOML;
    let start = text.find("\ns = [").expect("depth s") + 1;
    let end = start + text[start..].find('\n').unwrap();
    let open = text[start..].find('[').unwrap() + start + 1;
    let close = text[start..].find(']').unwrap() + start;
    let scaled: Vec<String> = text[open..close]
        .split(',')
        .map(|v| format!("{}", v.trim().parse::<f64>().unwrap() * factor))
        .collect();
    format!(
        "{}s = [{}]{}",
        &text[..start],
        scaled.join(", "),
        &text[end..]
    )
}

/// The VCUUV file without `[hydraulics]`, with `actuators` (TOML text) appended.
fn vcuuv_with_actuators(actuators: &str) -> String {
    format!("{}\n{actuators}\n", common::vcuuv_copy_toml())
}

#[test]
fn a_servo_robot_without_hydraulics_is_designed_for_and_simulated() {
    let dir = Scratch::new("servo");
    let text = fishdyn_ok(&dir.0, &["geometry", "--example", "servo-robot"]);
    assert_eq!(text, geometry::SERVO_ROBOT_TOML);
    let geometry = dir.arg("servo.toml");
    std::fs::write(&geometry, &text).unwrap();

    let v = assert_stabilizing_lqr(&dir.0, &geometry);
    assert_eq!(numbers(&v["u_max"]), [0.8, 0.5, 0.25]);
    assert_eq!(v["u_max_source"], "[actuators] torque_limit");
    // Bryson's weights make the loop far faster than 5 Hz servos: flagged, with the lagged
    // loop judged too, and the 100 Hz digital loop unstable.
    let r = &v["realism"];
    let two_pi = 2.0 * std::f64::consts::PI;
    for (w, f) in numbers(&r["actuator_bandwidth_rad_s"])
        .iter()
        .zip([5.0, 5.0, 8.0])
    {
        assert!((w - two_pi * f).abs() < 1e-12);
    }
    assert!(r["closed_loop_bandwidth_rad_s"].as_f64().unwrap() > 1e3);
    assert_eq!(r["followable"], false);
    assert!(r["lagged_stable"].is_boolean());
    assert_eq!(r["digital"]["stable"], false);
    assert!(
        !r["digital"]["poles_beyond_nyquist"]
            .as_array()
            .unwrap()
            .is_empty()
    );
    let text = fishdyn_ok(&dir.0, &["lqr", "--geometry", &geometry]);
    assert!(text.contains("from [actuators] torque_limit"), "{text}");
    assert!(text.contains("CANNOT follow"), "{text}");
    assert!(text.contains("Nyquist"), "{text}");

    for plant in ["linear", "nonlinear"] {
        let v = simulate(&dir.0, &geometry, "nominal", &["--plant", plant]).unwrap();
        assert_meets_spec(&v, plant);
        assert_eq!(v["step_rule"], "stable");
        let (step, grid) = (
            v["step_s"].as_f64().unwrap(),
            v["step_grid_s"].as_f64().unwrap(),
        );
        let k = v["step_divisions"].as_f64().unwrap();
        assert!((grid / step - k).abs() < 1e-9 && k >= 1.0, "{v}");
        assert!(v["step_reason"].as_str().unwrap().contains("RK4"), "{v}");
        if plant == "linear" {
            // A linear loop: exact steps at the 0.25 ms grid, however stiff.
            assert_eq!(
                (v["integrator"].as_str(), k),
                (Some("exponential"), 1.0),
                "{v}"
            );
        } else {
            // RK4 keeps the limiting pole within half of its real-axis boundary 2.785.
            assert_eq!(v["integrator"], "rk4");
            assert!(v["step_h_lambda"].as_f64().unwrap() <= 0.5 * 2.7853, "{v}");
        }
    }
    let text = fishdyn_ok(
        &dir.0,
        &["simulate", "--geometry", &geometry, "--seconds", "1"],
    );
    assert!(
        text.contains("step 250.0 µs, the grid step, integrated exactly"),
        "{text}"
    );
    assert!(text.contains("from [actuators] torque_limit"), "{text}");
}

#[test]
fn neither_table_is_refused_naming_both_ways() {
    let dir = Scratch::new("neither");
    let geometry = dir.arg("bare.toml");
    std::fs::write(&geometry, common::vcuuv_copy_toml()).unwrap();
    for args in [
        vec!["lqr", "--geometry", &geometry],
        vec!["simulate", "--geometry", &geometry],
        vec!["report", "--geometry", &geometry, "--out", "r"],
    ] {
        let out = fishdyn(&dir.0, &args);
        assert_flag_error(&out, "--geometry");
        let stderr = String::from_utf8_lossy(&out.stderr);
        for way in [
            "[actuators]",
            "torque_limit",
            "[hydraulics]",
            "system_pressure",
        ] {
            assert!(
                stderr.contains(way),
                "{args:?}: {way} missing from {stderr}"
            );
        }
    }
    assert!(!dir.join("r").exists(), "nothing is written on failure");
}

#[test]
fn stated_limits_win_over_the_cylinders_and_the_label_follows_the_pressure() {
    let dir = Scratch::new("precedence");
    // The VCUUV file declares torque = "in*lbf": [actuators] values are in·lbf.
    let both = format!(
        "{}\n[actuators]\ntorque_limit = [100.0, 50.0, 20.0, 10.0]\n",
        geometry::VCUUV_TOML
    );
    let geometry = dir.arg("both.toml");
    std::fs::write(&geometry, both).unwrap();
    let v = assert_stabilizing_lqr(&dir.0, &geometry);
    let in_lbf = 0.0254 * 4.4482216152605;
    for (u, s) in numbers(&v["u_max"]).iter().zip([100.0, 50.0, 20.0, 10.0]) {
        assert!((u / (s * in_lbf) - 1.0).abs() < 1e-14, "{u}");
    }
    assert_eq!(v["u_max_source"], "[actuators] torque_limit");
    let text = fishdyn_ok(&dir.0, &["hydraulics", "--geometry", &geometry]);
    assert!(
        text.contains("the controller uses the [actuators] torque_limit"),
        "{text}"
    );

    // Half the supply pressure: half the cylinders' limits, and every label says 350 psi.
    let half = geometry::VCUUV_TOML.replace("system_pressure = 700.0", "system_pressure = 350.0");
    let geometry = dir.arg("half.toml");
    std::fs::write(&geometry, half).unwrap();
    let v = json(&fishdyn_ok(
        &dir.0,
        &["lqr", "--geometry", &geometry, "--json"],
    ));
    for (u, t) in numbers(&v["u_max"])
        .iter()
        .zip([1264.5, 663.0, 163.6, 131.0])
    {
        // Hand values at 700 psi (docs/model.md §7), rounded to 0.1 in·lbf.
        assert!((2.0 * u / in_lbf - t).abs() < 0.1, "{u}");
    }
    assert!(
        v["u_max_source"].as_str().unwrap().starts_with("350 psi"),
        "{v}"
    );
    let text = fishdyn_ok(&dir.0, &["lqr", "--geometry", &geometry]);
    assert!(
        text.contains("350 psi") && !text.contains("700 psi ×"),
        "{text}"
    );
    let h = json(&fishdyn_ok(
        &dir.0,
        &["hydraulics", "--geometry", &geometry, "--json"],
    ));
    for (u, t) in numbers(&h["umax_inlbf"])
        .iter()
        .zip([1264.5, 663.0, 163.6, 131.0])
    {
        assert!((2.0 * u - t).abs() < 0.1, "{u}");
    }
    let text = fishdyn_ok(&dir.0, &["hydraulics", "--geometry", &geometry]);
    assert!(text.contains("actuator limits at 350 psi"), "{text}");
}

#[test]
fn the_stiff_vcuuv_runs_every_scenario_with_a_step_it_can_bear() {
    // Depth × 0.385: model C peaks at ≈ 400 in·lbf (the ±400 in·lbf scale of the thesis's
    // Fig. 2-17) and the closed loop reaches −18191 rad/s; RK4 at the 0.25 ms grid step would
    // have h|λ| = 4.5 and diverge numerically at t ≈ 0.08 s, so the chosen step is finer.
    let dir = Scratch::new("stiff");
    let geometry = dir.arg("v0385.toml");
    std::fs::write(&geometry, vcuuv_with_depth(0.385)).unwrap();
    assert_stabilizing_lqr(&dir.0, &geometry);
    let mut diverged = Vec::new();
    for scenario in SCENARIOS {
        match simulate(&dir.0, &geometry, scenario, &[]) {
            Ok(v) => {
                // RK4 (saturation) needs 0.25 ms / 4 for −18191 rad/s; the linear loops are
                // integrated exactly at 0.25 ms.
                let expected = if scenario == "saturation" {
                    ("rk4", 4)
                } else {
                    ("exponential", 1)
                };
                let got = (
                    v["integrator"].as_str().unwrap(),
                    v["step_divisions"].as_u64().unwrap(),
                );
                assert_eq!(got, expected, "{scenario}: {v}");
                if scenario == "nominal" {
                    assert_meets_spec(&v, scenario);
                }
            }
            Err(stderr) => diverged.push((scenario, stderr)),
        }
    }
    // Only the 100 Hz digital controller diverges, and for its physical reason: the sampled
    // loop is unstable, the fast poles lie beyond the Nyquist frequency.
    assert_eq!(diverged.len(), 1, "{diverged:?}");
    let (scenario, stderr) = &diverged[0];
    assert_eq!(*scenario, "digital");
    assert!(
        stderr.contains("sampled loop is unstable") && stderr.contains("Nyquist"),
        "{stderr}"
    );
    let v = simulate(&dir.0, &geometry, "nominal", &["--plant", "nonlinear"]).unwrap();
    assert_meets_spec(&v, "nonlinear");
    assert_eq!(v["integrator"], "rk4");
    assert_eq!(v["step_divisions"], 4);
}

#[test]
fn the_stiff_vcuuv_gets_the_whole_report() {
    let dir = Scratch::new("stiff-report");
    let geometry = dir.arg("v0385.toml");
    std::fs::write(&geometry, vcuuv_with_depth(0.385)).unwrap();
    let out = dir.arg("report");
    let stdout = fishdyn_ok(&dir.0, &["report", "--geometry", &geometry, "--out", &out]);
    assert!(stdout.contains("(4 links"), "{stdout}");
    let md = std::fs::read_to_string(dir.join("report").join("report.md")).unwrap();
    assert!(dir.join("report").join("report.html").exists());
    // Every computed-torque run and the hydraulic study wrote its CSV; the digital run is
    // shown up to its divergence, whose physical cause the report states.
    for csv in [
        "simulate_nominal.csv",
        "simulate_nominal_nonlinear.csv",
        "simulate_noise-disturbance.csv",
        "simulate_saturation.csv",
        "simulate_digital.csv",
        "gait_hydraulics.csv",
        "appendix_c_hydraulics.csv",
    ] {
        assert!(dir.join("report").join(csv).exists(), "{csv} missing");
    }
    assert!(md.contains("Realism: can the hardware run this design?"));
    assert!(md.contains("This run diverged at t = "), "digital run");
    assert!(md.contains("physical: the 100 Hz sampled loop is unstable"));
    assert!(md.contains("62.50 µs"), "the step of the stiff runs");
    assert!(!md.contains("numerical, not the closed loop"));
}

/// A small deterministic generator (xorshift64*), so that the random vehicles are the same in
/// every run.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// A random `links`-link vehicle in SI with an `[actuators]` table, no `[hydraulics]`, the
/// default gait, and a VCUUV-shaped depth profile over its own tail scaled by `depth_scale`.
fn random_vehicle(rng: &mut Rng, links: usize, depth_scale: f64) -> String {
    let tail = rng.between(0.3, 1.2);
    let weights: Vec<f64> = (0..links).map(|_| rng.between(0.6, 1.4)).collect();
    let total: f64 = weights.iter().sum();
    let mut text = format!("name = \"random {links}-link\"\n\n");
    let mut masses = Vec::new();
    for w in &weights {
        let length = tail * w / total;
        let mass = rng.between(0.5, 2.0) * 60.0 * length * length;
        let inertia = mass * length * length / 12.0 * rng.between(0.5, 2.0);
        let centroid = length * rng.between(0.3, 0.6);
        masses.push(mass);
        text += &format!(
            "[[links]]\nmass = {mass}\ninertia = {inertia}\nlength = {length}\ncentroid = {centroid}\n\n"
        );
    }
    let shape = [0.38, 0.3, 0.18, 0.06, 0.3, 0.44];
    let x: Vec<String> = (0..shape.len())
        .map(|i| format!("{}", tail * i as f64 / (shape.len() - 1) as f64 * 1.000001))
        .collect();
    let s: Vec<String> = shape
        .iter()
        .map(|f| format!("{}", f * tail * depth_scale))
        .collect();
    text += &format!(
        "[depth]\nx = [{}]\ns = [{}]\n\n",
        x.join(", "),
        s.join(", ")
    );
    // Limits of the order of the torque that swings the tail aft of each joint.
    let limits: Vec<String> = (0..links)
        .map(|i| {
            let aft: f64 = masses[i..].iter().sum();
            format!("{}", rng.between(5.0, 40.0) * aft * tail)
        })
        .collect();
    text += &format!("[actuators]\ntorque_limit = [{}]\n", limits.join(", "));
    if links.is_multiple_of(2) {
        let hz: Vec<String> = (0..links)
            .map(|_| format!("{}", rng.between(2.0, 50.0)))
            .collect();
        text += &format!("bandwidth_hz = [{}]\n", hz.join(", "));
    }
    text
}

#[test]
fn random_vehicles_get_stabilizing_gains_and_honest_runs() {
    let dir = Scratch::new("random");
    let mut rng = Rng(0x1998_0522);
    let scales = [0.1, 2.0, 0.385, 1.0, 0.2, 1.5, 0.7];
    for (links, scale) in (2..=8).zip(scales) {
        let geometry = dir.arg(&format!("random{links}.toml"));
        std::fs::write(&geometry, random_vehicle(&mut rng, links, scale)).unwrap();
        let v = assert_stabilizing_lqr(&dir.0, &geometry);
        assert_eq!(numbers(&v["u_max"]).len(), links);
        for scenario in SCENARIOS {
            let what = format!("{links} links, depth × {scale}, {scenario}");
            match simulate(&dir.0, &geometry, scenario, &["--seconds", "2"]) {
                Ok(v) => {
                    assert_eq!(numbers(&v["mean_pos_err"]).len(), links);
                    if scenario == "nominal" {
                        assert_meets_spec(&v, &what);
                    }
                }
                // The nominal and noisy runs are the linear plant under the continuous
                // controller without saturation: A − BK is stable (checked above) and the
                // inputs bounded, so they cannot diverge. Each other scenario has its own
                // physical ways to: a controller designed on a model 25 % off can leave the
                // true loop unstable, saturation can lose an unstable plant, and the 100 Hz
                // sampled loop (saturated too) can be unstable or lose it.
                Err(stderr) => {
                    let cause = match scenario {
                        "model-over" | "model-under" => "physical: the closed loop is unstable",
                        "saturation" => "physical: saturation lost control",
                        // Saturated too.
                        "digital" if stderr.contains("physical: saturation lost control") => {
                            "physical: saturation lost control"
                        }
                        "digital" => "physical: the 100 Hz sampled loop is unstable",
                        _ => panic!("{what}: a stable linear loop diverged: {stderr}"),
                    };
                    assert!(
                        stderr.contains(cause),
                        "{what}: expected `{cause}`: {stderr}"
                    );
                }
            }
        }
    }
}

#[test]
fn a_step_beyond_rk4s_region_is_numerical_and_saturation_far_too_low_is_physical() {
    let dir = Scratch::new("divergence");
    // 0.5 ms against the as-printed VCUUV's −6604 rad/s pole: h|λ| = 3.3, outside RK4's region
    // (RK4 runs the nonlinear plant; the linear loop is integrated exactly and would not
    // diverge).
    let printed = dir.arg("as-printed.toml");
    std::fs::write(&printed, geometry::VCUUV_AS_PRINTED_TOML).unwrap();
    let out = fishdyn(
        &dir.0,
        &[
            "simulate",
            "--step",
            "5e-4",
            "--plant",
            "nonlinear",
            "--geometry",
            &printed,
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("numerical, not the closed loop"),
        "{stderr}"
    );
    assert!(stderr.contains("RK4's stability region"), "{stderr}");
    assert!(
        stderr.contains("421.7 µs"),
        "the largest stable step: {stderr}"
    );
    // 421.7 µs recomputed: RK4's boundary on the negative real axis (|R(x)| = 1, R the
    // degree-4 Taylor polynomial of eˣ, found by bisection on [−3, −2.5]: x = −2.7853) over the
    // fastest eigenvalue of A − BK from `lqr --json` (−6604.4 rad/s, real).
    let lqr = json(&fishdyn_ok(
        &dir.0,
        &["lqr", "--json", "--geometry", &printed],
    ));
    let (a, b, k) = (matrix(&lqr["A"]), matrix(&lqr["B"]), matrix(&lqr["K"]));
    let fastest = (&a - &b * &k)
        .complex_eigenvalues()
        .iter()
        .copied()
        .max_by(|x, y| x.norm().total_cmp(&y.norm()))
        .unwrap();
    assert!(
        fastest.im.abs() < 1e-6 && (fastest.re + 6604.4).abs() < 0.05,
        "{fastest}"
    );
    let r = |x: f64| (1.0 + x + x * x / 2.0 + x.powi(3) / 6.0 + x.powi(4) / 24.0).abs();
    let (mut lo, mut hi) = (-3.0_f64, -2.5_f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if r(mid) > 1.0 { lo = mid } else { hi = mid }
    }
    let largest = -hi / fastest.norm();
    assert!(
        stderr.contains(&format!("{:.1} µs", largest * 1e6)),
        "the largest stable step {:.1} µs: {stderr}",
        largest * 1e6
    );
    assert!(!stderr.contains("physical"), "{stderr}");
    // The same step inside the region (0.125 ms) runs and says it was given.
    let v = json(&fishdyn_ok(
        &dir.0,
        &[
            "simulate",
            "--step",
            "1.25e-4",
            "--seconds",
            "1",
            "--plant",
            "nonlinear",
            "--json",
            "--geometry",
            &printed,
        ],
    ));
    assert_eq!(
        (v["step_rule"].as_str(), v["step_s"].as_f64()),
        (Some("fixed"), Some(1.25e-4))
    );
    // A step that does not divide the record interval is refused against a flag.
    let out = fishdyn(&dir.0, &["simulate", "--step", "3e-4", "--seconds", "0.6"]);
    assert_flag_error(&out, "--step");

    // 0.1 in·lbf per joint cannot hold the VCUUV, whose open loop is unstable (Munk moment).
    let geometry = dir.arg("weak.toml");
    std::fs::write(
        &geometry,
        vcuuv_with_actuators("[actuators]\ntorque_limit = [0.1, 0.1, 0.1, 0.1]"),
    )
    .unwrap();
    let err = simulate(&dir.0, &geometry, "saturation", &[]).unwrap_err();
    assert!(err.contains("physical: saturation lost control"), "{err}");
    assert!(err.contains("uncontrolled plant is unstable"), "{err}");
}
