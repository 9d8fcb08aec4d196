//! `fishdyn report`: every listed file is written and non-empty, the PNGs decode, the HTML is
//! self-contained, and a chain of another length gets a complete report too.

mod common;

use common::{Scratch, assert_flag_error, fishdyn, fishdyn_ok};
use std::path::Path;

/// The computed-torque runs and whether each has a noise and a disturbance figure.
const RUNS: [(&str, bool, bool); 8] = [
    ("simulate_nominal", false, false),
    ("simulate_nominal_nonlinear", false, false),
    ("simulate_noise-disturbance", true, true),
    ("simulate_high-noise", true, false),
    ("simulate_model-over", false, false),
    ("simulate_model-under", false, false),
    ("simulate_saturation", false, false),
    // The digital controller's quantizer and differenced velocity are measurement errors.
    ("simulate_digital", true, false),
];

/// The hydraulic figures, with the prefixes `gait_` and `appendix_c_`.
const HYDRAULIC_FIGURES: [&str; 6] = [
    "fig_c1_piston_displacement_velocity.png",
    "fig_c2_pressure_drops.png",
    "fig_c3_flow_current.png",
    "fig_c4_force_moment.png",
    "fig_c5_power_efficiency.png",
    "fig_c6_total_flow_current.png",
];

/// Every file the report promises: tail motion and joint angles, torque comparisons A–F, LQR step
/// and tracking, computed torque in every scenario, hydraulics, each with its CSV, and the
/// two documents.
fn expected_files() -> Vec<String> {
    let mut files: Vec<String> = [
        "kinematics.csv",
        "tail_shape.csv",
        "fig2-2_tail_shape.png",
        "fig2-14_joint_angles.png",
        "compare.csv",
        "fig2-15_A_vs_B.png",
        "fig2-16_coriolis.png",
        "fig2-17_C_vs_D.png",
        "fig2-18_E_vs_F.png",
        "lqr_step.csv",
        "fig3-2_lqr_step.png",
        "lqr_tracking.csv",
        "fig3-3_lqr_positions.png",
        "fig3-4_lqr_velocities.png",
        "fig3-5_lqr_efforts.png",
        "fig3-6_lqr_errors.png",
        "report.md",
        "report.html",
    ]
    .map(String::from)
    .to_vec();
    for (stem, noise, disturbance) in RUNS {
        files.push(format!("{stem}.csv"));
        for what in ["positions", "velocities", "errors", "efforts", "feedback"] {
            files.push(format!("{stem}_{what}.png"));
        }
        if noise {
            files.push(format!("{stem}_noise.png"));
        }
        if disturbance {
            files.push(format!("{stem}_disturbance.png"));
        }
    }
    // Beyond the thesis: the Monte-Carlo model-error sweep and the free-swimming vehicle.
    for f in [
        "sweep.csv",
        "sweep_samples.json",
        "sweep_histogram.png",
        "free_gait.csv",
        "free_bias_plus10.csv",
        "free_bias_minus10.csv",
        "free_heading_step.csv",
        "free_paths.png",
        "free_heading_speed.png",
        "free_recoil.png",
        "free_heading_step.png",
    ] {
        files.push(f.to_owned());
    }
    for prefix in ["gait_", "appendix_c_"] {
        files.push(format!("{prefix}hydraulics.csv"));
        for f in HYDRAULIC_FIGURES {
            files.push(format!("{prefix}{f}"));
        }
    }
    files
}

/// Checks a finished report folder against [`expected_files`] and the document rules;
/// `links` is the chain's link count.
fn check_report(dir: &Path, links: usize) {
    let expected = expected_files();
    for name in &expected {
        let path = dir.join(name);
        let len = std::fs::metadata(&path)
            .unwrap_or_else(|e| panic!("{name} missing: {e}"))
            .len();
        assert!(len > 0, "{name} is empty");
        if name.ends_with(".png") {
            let image = image::load_from_memory_with_format(
                &std::fs::read(&path).unwrap(),
                image::ImageFormat::Png,
            )
            .unwrap_or_else(|e| panic!("{name} does not decode: {e}"));
            assert!(
                image.width() >= 800 && image.height() >= 500,
                "{name} is tiny"
            );
        }
        if name == "sweep.csv" {
            // One row per sample; its `failure` column is text (empty when the run completed).
            let mut reader = csv::Reader::from_path(&path).unwrap();
            let header = reader.headers().unwrap().clone();
            assert!(header.iter().any(|h| h == "meets_spec"), "{header:?}");
            assert!(
                reader.records().count() >= 100,
                "sweep.csv: too few samples"
            );
        } else if name.ends_with(".csv") {
            let (header, rows) = common::read_csv_loose(&path);
            assert!(header.len() >= 2, "{name}: {header:?}");
            assert!(rows.len() >= 10, "{name} has {} rows", rows.len());
        }
    }
    // Nothing else is written (a stray or misnamed file would mean the list above is stale).
    let mut present: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    let mut sorted = expected.clone();
    sorted.sort();
    assert_eq!(present, sorted);

    // The per-joint CSV columns follow the chain's length.
    let (header, _) = common::read_csv_loose(&dir.join("kinematics.csv"));
    assert_eq!(header.len(), 1 + 3 * links, "{header:?}");

    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    // Every PNG is shown in both documents, and every figure link of report.md resolves.
    let pngs: Vec<&String> = expected.iter().filter(|f| f.ends_with(".png")).collect();
    for png in &pngs {
        assert!(
            md.contains(&format!("]({png})")),
            "report.md does not show {png}"
        );
        assert!(
            html.contains(&format!("<code>{png}</code>")),
            "report.html lacks {png}"
        );
    }
    assert_eq!(html.matches("<img ").count(), pngs.len());
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        pngs.len()
    );
    // Self-contained: no source other than embedded data, no script, no stylesheet or font
    // fetched from elsewhere.
    assert_eq!(html.matches("src=").count(), pngs.len());
    for forbidden in ["<link", "<script", "@import", "url(", "http://", "https://"] {
        assert!(
            !html.contains(forbidden),
            "report.html contains {forbidden}"
        );
    }
    // Its only links are the contents list's anchors into the page itself.
    let links = html.matches("href=").count();
    assert!(links >= 8, "a contents list of the sections");
    assert_eq!(html.matches("href=\"#section-").count(), links);
    for k in 1..=links {
        assert!(
            html.contains(&format!("id=\"section-{k}\"")),
            "anchor {k} missing"
        );
    }
    // The tables the report promises.
    for section in [
        "Model matrices",
        "Computed-torque feedback gains",
        "Tracking metrics per run",
        "Digital computed torque against its sample rate",
        "Table C.2",
        "Operation counts per call",
        "Interpretations and choices",
        "Monte-Carlo model error",
        "Mean |position error| per joint",
        "Mean |velocity error| per joint",
        "swimming free and turning",
        "Speed and turning beside the published figures",
        "Heading control",
        "The clamped forebody, checked",
        "clamped against free forebody",
        "The thesis's claims at its own load scale",
    ] {
        assert!(md.contains(section), "report.md lacks {section}");
        assert!(html.contains(section), "report.html lacks {section}");
    }
    // No number failed: the text (outside the embedded images' base64) has no NaN or inf.
    let text: String = html
        .split("base64,")
        .map(|part| part.split_once('"').map_or(part, |(_, rest)| rest))
        .collect();
    for doc in [&md, &text] {
        for bad in ["NaN", " inf", "-inf", "|inf"] {
            assert!(!doc.contains(bad), "a non-finite number: {bad}");
        }
    }
}

#[test]
fn the_vcuuv_report_is_complete_and_self_contained() {
    let dir = Scratch::new("report-vcuuv");
    let out = dir.arg("report");
    let stdout = fishdyn_ok(&dir.0, &["report", "--out", &out]);
    assert!(stdout.contains("VCUUV (4 links"), "{stdout}");
    assert!(stdout.contains("report.html"), "{stdout}");
    // Not a terminal: no progress bar on standard error.
    let run = fishdyn(&dir.0, &["report", "--out", &out]);
    assert!(run.status.success());
    assert!(
        run.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    check_report(&dir.join("report"), 4);
    // The thesis's values stand beside ours for its own vehicle: Table 2.2, K_prop's first
    // entry (docs/model.md §8), Table C.2's 39 % efficiency.
    let md = std::fs::read_to_string(dir.join("report").join("report.md")).unwrap();
    // Beside the free-swimming results: Dewar and Graham's speed, the VCUUV's trials; beside
    // the sweep: the thesis's two cases.
    for thesis in [
        "Table 2.2",
        "11591",
        "| efficiency avg (%) | 39 |",
        "0.656 at 1 Hz",
        "up to 1.2 (",
        "up to 75 |",
        "model +25 % (thesis)",
        "model −25 % (thesis)",
        // The thesis-scale VCUUV: Table C.2's four maxima and the side-by-side scenarios.
        "| 1 | 950 |",
        "| 4 | 150 |",
        "fitted to Table C.2",
        "at the three load scales",
        "Fig. 2-17 scale",
    ] {
        assert!(md.contains(thesis), "report.md lacks {thesis}");
    }
}

/// The VCUUV without its caudal fin (link 4 and cylinder 4 removed), hydraulics kept.
fn three_link_with_hydraulics() -> String {
    let text = geometry::VCUUV_TOML;
    let link4 = text
        .find("[[links]]              # link 4")
        .expect("link 4");
    let gait = text.find("# Barrett").expect("gait comment");
    let cylinder4 = text
        .find("[[hydraulics.cylinders]]   # joint 4")
        .expect("cylinder 4");
    format!("{}{}", &text[..link4], &text[gait..cylinder4])
}

#[test]
fn a_three_link_chain_gets_a_complete_report() {
    let dir = Scratch::new("report-3");
    let geometry = dir.join("three.toml");
    std::fs::write(&geometry, three_link_with_hydraulics()).unwrap();
    let out = dir.arg("report");
    let stdout = fishdyn_ok(
        &dir.0,
        &[
            "report",
            "--geometry",
            &geometry.display().to_string(),
            "--out",
            &out,
        ],
    );
    assert!(stdout.contains("(3 links"), "{stdout}");
    check_report(&dir.join("report"), 3);
}

#[test]
fn a_geometry_without_hydraulics_is_refused_in_one_line() {
    let dir = Scratch::new("report-nohyd");
    let geometry = dir.join("bare.toml");
    std::fs::write(&geometry, common::vcuuv_copy_toml()).unwrap();
    let out = fishdyn(
        &dir.0,
        &[
            "report",
            "--geometry",
            &geometry.display().to_string(),
            "--out",
            &dir.arg("report"),
        ],
    );
    assert_flag_error(&out, "--geometry");
    assert!(String::from_utf8_lossy(&out.stderr).contains("[hydraulics]"));
    assert!(
        !dir.join("report").exists(),
        "nothing is written on failure"
    );
}
