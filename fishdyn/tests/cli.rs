//! The command line's contract: `geometry`, `derive`, `eval`, `codegen`, and one
//! readable line with exit status 2 for every bad input.

mod common;

use std::process::Command;

use common::{fails_with, json, nine_link_si_toml, run as fishdyn, stderr, stdout, temp_dir};

/// `eval` through each evaluator: the baked module, the loop model and the symbolic
/// reference give the same numbers for the VCUUV (the symbolic path is the one a chain
/// without a precompiled module once took), and each names itself.
#[test]
fn eval_agrees_across_evaluators() {
    let state = [
        "--q",
        "0.2,-0.4,0.3,0.5",
        "--qd",
        "1,-2,0.5,3",
        "--qdd",
        "2,1,-4,6",
    ];
    let run = |evaluator: &str| {
        let mut args = vec!["eval", "--evaluator", evaluator];
        args.extend(state);
        json(&fishdyn(&args))
    };
    let (fast, looped, symbolic) = (run("fastest"), run("loop"), run("symbolic"));
    assert!(
        fast["evaluator"].as_str().unwrap().contains("`vcuuv`"),
        "{}",
        fast["evaluator"]
    );
    assert!(
        looped["evaluator"]
            .as_str()
            .unwrap()
            .starts_with("loop model")
    );
    assert!(
        symbolic["evaluator"]
            .as_str()
            .unwrap()
            .starts_with("symbolic reference")
    );
    for key in ["H", "c", "C", "tau", "Lambda", "Omega", "E", "M", "A", "B"] {
        let flat = |v: &serde_json::Value| -> Vec<f64> {
            match v {
                serde_json::Value::Array(a) => a
                    .iter()
                    .flat_map(|x| match x {
                        serde_json::Value::Array(r) => {
                            r.iter().map(|y| y.as_f64().unwrap()).collect()
                        }
                        y => vec![y.as_f64().unwrap()],
                    })
                    .collect(),
                _ => panic!("{key} is not an array"),
            }
        };
        let want = flat(&symbolic[key]);
        let scale = want.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
        for other in [&fast, &looped] {
            let got = flat(&other[key]);
            assert_eq!(got.len(), want.len(), "{key}");
            for (g, w) in got.iter().zip(&want) {
                // A and B pass through M⁻¹ (κ(M) ≈ 1e2): 1e-10 of the largest entry.
                assert!(
                    (g - w).abs() <= 1e-10 * scale,
                    "{key}: {g} vs {w} ({})",
                    other["evaluator"]
                );
            }
        }
    }
}

#[test]
fn geometry_prints_the_embedded_file_verbatim() {
    let o = fishdyn(&["geometry"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o), geometry::VCUUV_TOML);
}

#[test]
fn derive_symbolic_two_links_has_the_hand_derived_inertia() {
    let o = fishdyn(&["derive", "--links", "2", "--format", "json"]);
    let v = json(&o);
    assert_eq!(v["parameters"], "symbolic");
    // Spong §7.4: H22 = Ic2 + m2 Lc2², c2 = m2 L1 Lc2 sin q2 q̇1².
    assert_eq!(v["text"]["H"][1][1], "Ic2 + Lc2^2*m2");
    assert_eq!(v["text"]["c"][1], "L1*Lc2*m2*qd1^2*sin(q2)");
    assert!(
        v["latex"]["H"][0][0]
            .as_str()
            .unwrap()
            .contains(r"\cos(q_{2})")
    );
    for key in ["J_L", "J_A", "H", "h", "c", "Lambda", "Omega", "E"] {
        assert!(v["text"].get(key).is_some(), "{key}");
    }
}

#[test]
fn derive_text_and_latex_render() {
    let t = fishdyn(&["derive"]);
    assert!(t.status.success());
    assert!(stdout(&t).contains("H[1,1] = "));
    let l = fishdyn(&["derive", "--links", "3", "--format", "latex"]);
    assert!(stdout(&l).contains(r"\begin{align*}"));
    // The text and LaTeX listings print the expressions of the JSON listing of the same
    // command: every entry of H and c, by name.
    let text = stdout(&t);
    let v = json(&fishdyn(&["derive", "--format", "json"]));
    for i in 0..4 {
        for j in 0..4 {
            let entry = v["text"]["H"][i][j].as_str().unwrap();
            let line = format!("H[{},{}] = {entry}", i + 1, j + 1);
            assert!(text.contains(&line), "`{line}` not in the text listing");
        }
        let entry = v["text"]["c"][i].as_str().unwrap();
        assert!(
            text.contains(&format!("c[{}] = {entry}", i + 1)),
            "c[{}] = {entry} not in the text listing",
            i + 1
        );
    }
    let latex = stdout(&l);
    let v3 = json(&fishdyn(&["derive", "--links", "3", "--format", "json"]));
    for i in 0..3 {
        let entry = v3["latex"]["H"][i][i].as_str().unwrap();
        assert!(latex.contains(entry), "`{entry}` not in the LaTeX listing");
    }
}

#[test]
fn eval_json_contract_and_negative_values_in_both_syntaxes() {
    let a = json(&fishdyn(&[
        "eval",
        "--q=-0.1,0.2,0.1,0",
        "--qd",
        "0.1,-0.2,0.3,0.4",
        "--qdd",
        "1,0,-1,0",
    ]));
    let b = json(&fishdyn(&[
        "eval",
        "--q",
        "-0.1,0.2,0.1,0",
        "--qd=0.1,-0.2,0.3,0.4",
        "--qdd=1,0,-1,0",
    ]));
    assert_eq!(a, b);
    for (key, rows, cols) in [
        ("H", 4, 4),
        ("C", 4, 4),
        ("Lambda", 4, 4),
        ("Omega", 4, 4),
        ("E", 4, 4),
        ("M", 4, 4),
        ("A", 8, 8),
        ("B", 8, 4),
    ] {
        let m = a[key].as_array().unwrap_or_else(|| panic!("{key}"));
        assert_eq!(m.len(), rows, "{key}");
        assert!(
            m.iter().all(|r| r.as_array().unwrap().len() == cols),
            "{key}"
        );
    }
    for key in ["c", "tau"] {
        assert_eq!(a[key].as_array().unwrap().len(), 4, "{key}");
    }
    assert_eq!(a["moments"].as_array().unwrap().len(), 4);
    assert!(a["U"].as_f64().unwrap() > 0.0 && a["rho"].as_f64().unwrap() == 1025.0);
    assert_eq!(
        a["depth"]["x"].as_array().unwrap().len(),
        a["depth"]["s"].as_array().unwrap().len()
    );
    // τ = H q̈ + c with q̈ = (1, 0, −1, 0).
    let h = |i: usize, j: usize| a["H"][i][j].as_f64().unwrap();
    for i in 0..4 {
        let want = h(i, 0) - h(i, 2) + a["c"][i].as_f64().unwrap();
        let got = a["tau"][i].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "tau[{i}]"
        );
    }
    // Without --qdd there is no "tau".
    assert!(
        json(&fishdyn(&["eval", "--q", "0,0,0,0"]))
            .get("tau")
            .is_none()
    );
}

#[test]
fn eval_rejects_bad_vectors() {
    fails_with(&fishdyn(&["eval", "--q", "1,2"]), &["--q", "expected 4"]);
    fails_with(
        &fishdyn(&["eval", "--q", "0,0,0,0", "--qd", "0,0,0,nan"]),
        &["--qd", "finite"],
    );
}

#[test]
fn bad_geometry_files_fail_with_one_line_naming_file_and_field() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "negative_mass.toml",
            geometry::VCUUV_TOML.replacen("mass = 58.6", "mass = -58.6", 1),
            vec!["negative_mass.toml", "links[0].mass", "positive"],
        ),
        (
            "malformed.toml",
            "name = \"x\"\n[[links]\nmass = 1".to_string(),
            vec!["malformed.toml"],
        ),
        (
            "unknown_field.toml",
            geometry::VCUUV_TOML.replacen("mass = 58.6", "mass = 58.6\ncolour = 3", 1),
            vec!["unknown_field.toml", "colour"],
        ),
    ];
    for (name, text, needles) in cases {
        assert_ne!(text, geometry::VCUUV_TOML);
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap();
        fails_with(
            &fishdyn(&["eval", "--geometry", p, "--q", "0,0,0,0"]),
            &needles,
        );
        fails_with(&fishdyn(&["derive", "--geometry", p]), &needles);
    }
    fails_with(
        &fishdyn(&["derive", "--geometry", "/no/such/file.toml"]),
        &["/no/such/file.toml"],
    );
    fails_with(
        &fishdyn(&["derive", "--links", "0"]),
        &["at least one link"],
    );
}

#[test]
fn codegen_stats_json_contract() {
    let v = json(&fishdyn(&["codegen", "--stats", "--json"]));
    for f in [
        "inertia",
        "coriolis",
        "coriolis_matrix",
        "inverse_dynamics",
        "forward_dynamics",
    ] {
        for k in ["add", "mul", "div", "trig"] {
            assert!(v[f][k].is_u64(), "{f}.{k}");
        }
    }
    // The identification regressors, which only the general path emits, under their own
    // names with their expansions.
    for f in ["regressor", "base_regressor"] {
        for k in ["add", "mul", "div", "trig"] {
            assert!(v[f][k].is_u64(), "{f}.{k}");
            assert!(v[f]["expanded"][k].is_u64(), "{f}.expanded.{k}");
        }
        assert!(
            v[f]["mul"].as_u64() < v[f]["expanded"]["mul"].as_u64(),
            "{f}"
        );
    }
    // The optimized code is cheaper than the term-by-term expansion.
    let e = &v["inertia"]["expanded"];
    assert!(v["inertia"]["mul"].as_u64() < e["mul"].as_u64());
    assert!(v["coriolis"]["trig"].as_u64() < v["coriolis"]["expanded"]["trig"].as_u64());
}

/// README's operation-count table is what `fishdyn codegen --stats` computes: every row's
/// template, expanded and general-path counts (the README's numbers are not typed by hand
/// but checked here).
#[test]
fn readme_operation_counts_are_the_generators() {
    let v = json(&fishdyn(&["codegen", "--stats", "--json"]));
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md")).unwrap();
    let mut rows = 0;
    for line in readme.lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let name = cells[0].trim_matches('`');
        let Some(counts) = v.get(name) else { continue };
        if cells.len() < 5 || !counts.is_object() {
            continue;
        }
        rows += 1;
        let want = |c: &serde_json::Value| {
            [
                c["add"].as_u64(),
                c["mul"].as_u64(),
                c["div"].as_u64(),
                c["trig"].as_u64(),
            ]
            .map(|x| x.unwrap().to_string())
        };
        assert_eq!(&cells[1..5], &want(counts)[..], "README row `{name}`");
        let triple = |c: &serde_json::Value| format!("{} / {} / {}", c["add"], c["mul"], c["trig"]);
        if let Some(e) = counts.get("expanded") {
            assert_eq!(cells[5], triple(e), "README expansion of `{name}`");
        }
        if let Some(g) = counts.get("general") {
            assert_eq!(cells[6], triple(g), "README general path of `{name}`");
        }
    }
    assert_eq!(
        rows, 11,
        "README's table lists the nine evaluated functions and the two regressors"
    );
}

/// The standalone file compiles with plain `rustc` (no dependency) and gives the same
/// numbers as the macro's output.
#[test]
fn standalone_codegen_file_compiles_and_matches_the_macro() {
    let dir = temp_dir("standalone");
    let src = dir.join("vcuuv_dynamics.rs");
    let o = fishdyn(&[
        "codegen",
        "--module",
        "dynamics",
        "-o",
        src.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let code = std::fs::read_to_string(&src).unwrap();
    assert!(code.starts_with("// Generated by fishdyn"));
    // A tiny program printing H and forward dynamics at one state.
    let main = dir.join("main.rs");
    std::fs::write(
        &main,
        format!(
            "{code}\nfn main() {{\n    let q = [0.1, -0.2, 0.3, -0.4];\n    let qd = [0.5, 0.1, -0.3, 0.8];\n    let h = dynamics::inertia(&q);\n    let a = dynamics::forward_dynamics(&q, &qd, &[1.0, 2.0, -1.0, 0.5]);\n    println!(\"{{:?}} {{:?}}\", h, a);\n}}\n"
        ),
    )
    .unwrap();
    let exe = dir.join("standalone");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    // The same SIMD features as the macro's code in this build (the workspace builds for the
    // host CPU), so that both take the same paths and give the same bits.
    let features: Vec<&str> = [
        ("+avx", cfg!(target_feature = "avx")),
        ("+fma", cfg!(target_feature = "fma")),
    ]
    .into_iter()
    .filter_map(|(f, on)| on.then_some(f))
    .collect();
    let mut c = Command::new(rustc);
    if !features.is_empty() {
        c.arg("-C")
            .arg(format!("target-feature={}", features.join(",")));
    }
    let c = c
        .args(["--edition", "2024", "-O", "-o"])
        .arg(&exe)
        .arg(&main)
        .output()
        .unwrap();
    assert!(
        c.status.success(),
        "rustc failed: {}",
        String::from_utf8_lossy(&c.stderr)
    );
    assert!(
        c.stderr.is_empty(),
        "warnings: {}",
        String::from_utf8_lossy(&c.stderr)
    );
    let run = Command::new(&exe).output().unwrap();
    let q = [0.1, -0.2, 0.3, -0.4];
    let qd = [0.5, 0.1, -0.3, 0.8];
    let want = format!(
        "{:?} {:?}\n",
        generated::vcuuv::inertia(&q),
        generated::vcuuv::forward_dynamics(&q, &qd, &[1.0, 2.0, -1.0, 0.5])
    );
    assert_eq!(String::from_utf8_lossy(&run.stdout), want);
}

/// `lqr` and `simulate` name the evaluator that ran: the baked VCUUV module for the embedded
/// vehicle, the loop model for a chain longer than the precompiled modules (9 links here).
#[test]
fn lqr_and_simulate_name_the_evaluator() {
    let dir = temp_dir("evaluator");
    let file = dir.join("nine.toml");
    std::fs::write(&file, nine_link_si_toml()).unwrap();
    let file = file.to_str().unwrap();
    for (geometry, expected) in [(None, "vcuuv"), (Some(file), "loop model")] {
        for command in [
            &["lqr", "--json"][..],
            // The integrator design's responses are integrated exactly: with RK4 at the
            // default step the nine-link loop (poles near −10⁶ rad/s) diverged at 7 ms.
            &["lqr", "--integrator", "--json"],
            &["simulate", "--scenario", "nominal", "--json"],
        ] {
            let mut args = command.to_vec();
            if let Some(g) = geometry {
                args.extend(["--geometry", g]);
            }
            if command[0] == "simulate" {
                args.extend(["--out", dir.to_str().unwrap()]);
            }
            let o = fishdyn(&args);
            assert!(o.status.success(), "{args:?}: {}", stderr(&o));
            let out = json(&o);
            if command[0] == "simulate" {
                assert_eq!(
                    out["meets_spec"], true,
                    "{args:?}: nominal meets the 1 % spec"
                );
                assert_spec_verdict(&out);
            }
            let evaluator = out["evaluator"].as_str().unwrap().to_owned();
            assert!(
                evaluator.contains(expected),
                "{args:?}: evaluator {evaluator:?}, expected {expected:?}"
            );
        }
    }
}

/// `simulate`'s `meets_spec` is the verdict of its own mean errors against its `spec`
/// (docs/model.md §8.3: 0.003 rad, 0.019 rad/s on every joint).
#[track_caller]
fn assert_spec_verdict(out: &serde_json::Value) {
    let (pos, vel) = (
        out["spec"]["mean_pos_err_rad"].as_f64().unwrap(),
        out["spec"]["mean_vel_err_rad_s"].as_f64().unwrap(),
    );
    assert_eq!((pos, vel), (0.003, 0.019));
    let within = |key: &str, bound: f64| {
        out[key]
            .as_array()
            .unwrap()
            .iter()
            .all(|e| e.as_f64().unwrap() <= bound)
    };
    let verdict = within("mean_pos_err", pos) && within("mean_vel_err", vel);
    assert_eq!(out["meets_spec"].as_bool(), Some(verdict), "{out}");
}

/// The twin of the nominal verdict: the increased-noise case (0.02 rad, 0.2 rad/s, thesis
/// Fig. 3-19, where "performance begins to degrade") misses the spec on the VCUUV (its mean
/// velocity errors are several times 0.019 rad/s), and says so.
#[test]
fn simulate_says_when_the_spec_is_missed() {
    let dir = temp_dir("spec");
    let o = fishdyn(&[
        "simulate",
        "--scenario",
        "high-noise",
        "--json",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let out = json(&o);
    assert_eq!(out["meets_spec"], false, "{out}");
    assert_spec_verdict(&out);
}

/// A geometry with gravity and damping (the double pendulum) is emitted with them folded in:
/// the standalone file compiles with plain `rustc` without a warning, and its inverse
/// dynamics and g equal what `fishdyn eval` computes for the same file with the loaded
/// loop model (docs/generator.md §18).
#[test]
fn standalone_codegen_of_a_loaded_geometry_carries_its_loads() {
    let dir = temp_dir("standalone-loads");
    let geometry = "../examples/double_pendulum/double_pendulum.toml";
    let src = dir.join("pendulum.rs");
    let o = fishdyn(&[
        "codegen",
        "--geometry",
        geometry,
        "--module",
        "pendulum",
        "-o",
        src.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let code = std::fs::read_to_string(&src).unwrap();
    assert!(code.contains("pub fn gravity(") && code.contains("pub const JOINT_DAMPING"));
    let main = dir.join("main.rs");
    std::fs::write(
        &main,
        format!(
            "{code}\nfn main() {{\n    let (q, qd, qdd) = ([0.4, -0.7], [1.3, -0.6], [0.2, 0.9]);\n    let t = pendulum::inverse_dynamics(&q, &qd, &qdd);\n    let g = pendulum::gravity(&q);\n    println!(\"{{:e}} {{:e}} {{:e}} {{:e}}\", t[0], t[1], g[0], g[1]);\n}}\n"
        ),
    )
    .unwrap();
    let exe = dir.join("pendulum");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let c = Command::new(rustc)
        .args(["--edition", "2024", "-O", "-o"])
        .arg(&exe)
        .arg(&main)
        .output()
        .unwrap();
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stderr));
    assert!(
        c.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&c.stderr)
    );
    let run = String::from_utf8(Command::new(&exe).output().unwrap().stdout).unwrap();
    let got: Vec<f64> = run.split_whitespace().map(|x| x.parse().unwrap()).collect();
    let v = json(&fishdyn(&[
        "eval",
        "--geometry",
        geometry,
        "--q",
        "0.4,-0.7",
        "--qd",
        "1.3,-0.6",
        "--qdd",
        "0.2,0.9",
    ]));
    let want: Vec<f64> = ["tau", "g"]
        .iter()
        .flat_map(|k| {
            v[*k]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
        })
        .collect();
    for (a, b) in got.iter().zip(&want) {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{got:?} vs {want:?}"
        );
    }
    // Without gravity the torques differ by g, tens of N·m: the comparison above sees it.
    assert!(want[2].abs() > 1.0);
}

/// Loads that run-time parameters cannot carry are refused in one line naming them; with
/// armature too the file is emitted baked, its H carrying the armature, and `--stats`
/// leaves out the general path's rigid H.
#[test]
fn codegen_refuses_loads_at_run_time_and_bakes_armature() {
    let dir = temp_dir("codegen-refusals");
    let o = fishdyn(&[
        "codegen",
        "--geometry",
        "../examples/double_pendulum/double_pendulum.toml",
        "--params",
        "runtime",
    ]);
    fails_with(&o, &["run-time parameters carry no gravity"]);
    let geared = dir.join("geared.toml");
    let text = std::fs::read_to_string("../examples/double_pendulum/double_pendulum.toml")
        .unwrap()
        .replacen(
            "joint_damping = 0.05",
            "joint_damping = 0.05\narmature = 0.02",
            1,
        );
    std::fs::write(&geared, text).unwrap();
    let geared = geared.to_str().unwrap();
    let o = fishdyn(&["codegen", "--geometry", geared]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = fishdyn(&["codegen", "--geometry", geared, "--stats", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stdout(&o).contains("inertia_general"));
}
