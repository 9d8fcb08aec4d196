//! `fishdyn thesis --json` (docs/model.md §14.8): the side-by-side table of the thesis's
//! published numbers, and the added-mass coefficient of the calibrated VCUUV recomputed from
//! Fig. 2-17 (docs/model.md §14.3).

use serde_json::Value;
use std::collections::HashSet;
use std::process::Command;

fn thesis_json() -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_fishdyn"))
        .args(["thesis", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_table_names_every_number_once_with_its_source_and_set() {
    let j = thesis_json();
    let numbers = j["numbers"].as_array().unwrap();
    assert!(numbers.len() >= 30, "{}", numbers.len());
    let mut ids = HashSet::new();
    for n in numbers {
        for key in ["id", "source", "unit"] {
            assert!(n[key].is_string(), "{n}");
        }
        assert!(!n["source"].as_str().unwrap().is_empty());
        for key in ["fishdyn", "as_printed"] {
            assert!(n[key].as_f64().is_some_and(f64::is_finite), "{n}");
        }
        assert!(n["holds"].is_boolean());
        let thesis = &n["thesis"];
        let ok = thesis.is_f64()
            || thesis
                .as_array()
                .is_some_and(|r| r.len() == 2 && r[0].as_f64() <= r[1].as_f64());
        assert!(ok, "{n}");
        assert!(
            ids.insert(n["id"].as_str().unwrap().to_owned()),
            "duplicate {n}"
        );
    }
    let set = |key: &str| -> HashSet<String> {
        j[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap().to_owned())
            .collect()
    };
    let (calibration, validation) = (set("calibration"), set("validation"));
    assert!(calibration.is_disjoint(&validation));
    let union: HashSet<String> = calibration.union(&validation).cloned().collect();
    assert_eq!(union, ids);
    assert!(calibration.len() >= 5 && validation.len() >= 25);
}

/// Every number of the calibration set holds on the calibrated vehicle (each fixed one of its
/// values), and none of the gait's and Fig. 2-17's holds on the as-printed one: the `holds`
/// flag can fail.
#[test]
fn the_calibration_set_holds_on_the_calibrated_vehicle_only() {
    let j = thesis_json();
    let numbers = j["numbers"].as_array().unwrap();
    let get = |id: &str| numbers.iter().find(|n| n["id"] == id).unwrap().clone();
    for id in j["calibration"].as_array().unwrap() {
        let n = get(id.as_str().unwrap());
        assert_eq!(n["holds"], true, "{n}");
    }
    for id in [
        "fig2_14_joint1",
        "fig2_14_joint2",
        "fig2_14_joint3",
        "fig2_17_C_joint1",
    ] {
        assert_eq!(get(id)["as_printed_holds"], false, "{id}");
    }
    // Fig. 2-15's model-A level (validation) from Table 2.2's masses at Fig. 2-14's angles.
    let a = get("fig2_15_A_joint1");
    assert_eq!(a["holds"], true, "{a}");
}

/// The added-mass coefficient C_a of the embedded file is the middle of the band that
/// Fig. 2-17's axis allows: both model C's and model D's joint-1 peaks in (300, 400] in·lbf
/// (docs/model.md §14.3). The hydrodynamic torques are linear in C_a, so the band is
/// recomputed from the peaks at C_a = 1.
#[test]
fn the_added_mass_coefficient_is_the_middle_of_fig_2_17s_band() {
    let mut v = geometry::Vehicle::vcuuv();
    let file = v.added_mass_coefficient;
    v.added_mass_coefficient = 1.0;
    let r = study::thesis::Readings::of(&v).unwrap();
    let (c, d) = (
        r.peak_in_lbf[study::torques::C][0],
        r.peak_in_lbf[study::torques::D][0],
    );
    let low = (300.0 / c).max(300.0 / d);
    let high = (400.0 / c).min(400.0 / d);
    assert!(low < high, "{low} {high}");
    assert!(
        (file - 0.5 * (low + high)).abs() <= 0.5e-3,
        "{file} vs [{low}, {high}]"
    );
    let band = study::thesis::ADDED_MASS_BAND;
    assert!(
        (band[0] - low).abs() <= 0.5e-3 && (band[2] - high).abs() <= 0.5e-3,
        "{band:?}"
    );
    // Twin: strip theory (C_a = 1) is far outside the figure's axis.
    assert!(c > 2000.0 && d > 2000.0, "{c} {d}");
}
