//! The embedded VCUUV geometry parses to the thesis's numbers in SI. Expected values are
//! products of the thesis's figures (Tables 2.1–2.3, docs/model.md §2, §7, §9) with the
//! conversion factors printed in docs/model.md §1, written out here rather than taken from the
//! crate's `units` module.

use std::f64::consts::PI;

use geometry::{Orientation, VCUUV_SOURCE_NAME, VCUUV_TOML, Vehicle};

/// docs/model.md §1 factors, as printed there.
const LBM: f64 = 0.45359237;
const INCH: f64 = 0.0254;
const LBM_IN2: f64 = 2.926397e-4;
const PSI: f64 = 6894.757;
const GPM: f64 = 6.30901964e-5;
const IN_LBF: f64 = 0.112984829;

/// Relative difference |a − b| / |b|.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Tolerance against exact factors (lbm, in, gpm are exact in docs/model.md): rounding only.
const EXACT: f64 = 1e-14;
/// Tolerance against docs/model.md's rounded lbm·in² (7 significant figures; the exact value
/// differs by 1.6e-7 relative) and psi (6894.757 vs 6894.757293: 4.3e-8 relative).
const ROUNDED: f64 = 2e-7;

#[test]
fn links_match_table_2_2() {
    let v = Vehicle::vcuuv();
    assert_eq!(v.name, "VCUUV");
    let table_2_2 = [
        (58.6, 787.0, 11.45, 5.01),
        (18.2, 185.0, 11.20, 4.18),
        (4.32, 44.0, 10.33, 4.47),
        (1.69, 8.00, 15.50, 4.72),
    ];
    assert_eq!(v.links.len(), 4);
    for (link, (m, ic, l, lc)) in v.links.iter().zip(table_2_2) {
        assert!(rel(link.mass, m * LBM) < EXACT);
        assert!(rel(link.inertia, ic * LBM_IN2) < ROUNDED);
        assert!(rel(link.length, l * INCH) < EXACT);
        assert!(rel(link.centroid, lc * INCH) < EXACT);
    }
    // A spot value by hand: 58.6 lbm × 0.45359237 kg/lbm = 26.580513 kg (8 figures).
    assert!((v.links[0].mass - 26.580513).abs() < 5e-7);
}

#[test]
fn water_and_gait_match_table_2_1() {
    let v = Vehicle::vcuuv();
    assert_eq!(v.rho, 1025.0);
    let g = &v.gait;
    assert_eq!(g.frequency, 1.0);
    // The calibrated reading (docs/model.md §14.2): a 2.4 m (94.5 in) body, §1.3.
    assert!(rel(g.speed, 0.656 * 94.5 * INCH) < EXACT); // 1.5745968 m/s
    assert_eq!(g.c1, 0.00372);
    assert!(rel(g.c2, 0.002 / INCH) < EXACT); // 0.0787 /m
    assert!(rel(g.wavelength, 109.2 * INCH) < EXACT);
    assert!(rel(g.body_length, 94.5 * INCH) < EXACT);
    // The envelope from the nose, 94.5 − 48.48 = 46.02 in forward of joint 1, scaled by the
    // κ and with the θ0 fitted to Fig. 2-14 (swim/tests/calibration.rs recomputes both).
    assert!(rel(g.envelope_origin, 46.02 * INCH) < EXACT);
    assert_eq!(g.amplitude_scale, 0.3873);
    assert!(rel(g.theta0, -14.98 * PI / 180.0) < EXACT);
    assert!(rel(g.psi, 85.0 * PI / 180.0) < EXACT);
    assert_eq!(v.added_mass_coefficient, 0.134);
    // The as-printed reading (§14.4): λ = 1.27 body lengths (Table 2.1), 109.2 / 86 = 1.2698.
    let p = Vehicle::vcuuv_as_printed();
    assert!(rel(p.gait.body_length, 86.0 * INCH) < EXACT);
    assert!((p.gait.wavelength / p.gait.body_length - 1.27).abs() < 0.005);
    assert!(rel(p.gait.theta0, -17.19 * PI / 180.0) < EXACT);
    assert_eq!(
        (
            p.gait.envelope_origin,
            p.gait.amplitude_scale,
            p.added_mass_coefficient
        ),
        (0.0, 1.0, 1.0)
    );
}

/// docs/model.md §3: with x in inches aft of joint 1, a(48.48 in) = 4.88 in, the reading that
/// reproduces Table 2.1's tip amplitude. Evaluating a(x) = c1 x + c2 x² in SI from the
/// parsed (converted) coefficients must give the same length: this checks that c2 was
/// converted as 1/length. Tolerance: docs/model.md quotes 3 significant figures.
#[test]
fn tip_amplitude_reproduces_model_section_3() {
    let v = Vehicle::vcuuv_as_printed();
    let tip: f64 = v.links.iter().map(|l| l.length).sum();
    let a = v.gait.c1 * tip + v.gait.c2 * tip * tip;
    assert!((a / INCH - 4.88).abs() < 0.005, "a(tip) = {} in", a / INCH);
}

/// The tail's knots are docs/model.md §2.4's table; the forebody's (x < 0) are
/// docs/model.md §11.2's, an elliptical nose at −37.5 in rising to the 19.54 in maximum, in
/// the calibrated file stretched by 46.02/37.5 to the 2.4 m body (rounded to 0.01 in).
#[test]
fn depth_is_the_model_section_2_table() {
    let v = Vehicle::vcuuv();
    let fore = [-37.5, -36.0, -33.5, -29.5, -24.5, -18.5, -11.5, -4.8];
    let tail = [
        0.0, 5.5, 11.45, 14.1, 18.4, 22.65, 27.0, 31.3, 32.98, 35.6, 38.2, 41.6, 45.1, 48.48,
    ];
    let x: Vec<f64> = fore
        .iter()
        .map(|x| (x * 46.02 / 37.5 * 100.0_f64).round() / 100.0)
        .chain(tail)
        .collect();
    let s = [
        0.0, 5.85, 9.36, 12.80, 15.60, 17.74, 19.13, 19.54, 18.5, 17.2, 15.1, 13.8, 11.2, 8.6, 6.0,
        3.6, 3.0, 2.4, 8.6, 15.5, 19.8, 21.5,
    ];
    assert_eq!(v.depth.x.len(), x.len());
    for i in 0..x.len() {
        assert!((v.depth.x[i] - x[i] * INCH).abs() < 1e-15);
        assert!((v.depth.s[i] - s[i] * INCH).abs() < 1e-15);
    }
    // The body's maximum depth is the thesis's 19.54 in (§2.3), on the forebody (the fin's
    // 21.5 in span at the tip is not the body's depth).
    let max = v
        .depth
        .x
        .iter()
        .zip(&v.depth.s)
        .filter(|(x, _)| **x <= 0.0)
        .fold(0.0_f64, |m, (_, s)| m.max(*s));
    assert!(rel(max, 19.54 * INCH) < EXACT);
}

/// The forebody and drag tables are the documented estimates (geometry::estimate), to the
/// figures printed in the file: recomputed here from the depth profile, link 1 and the
/// formulas of docs/model.md §11.2 and §11.4.
#[test]
fn forebody_and_drag_are_the_documented_estimates() {
    use geometry::estimate::{
        SEA_WATER_VISCOSITY, form_factor, ittc_friction, neutral_buoyancy_forebody, wetted_area,
        width_ratio,
    };
    let v = Vehicle::vcuuv();
    let f = v.forebody.expect("the VCUUV has a forebody");
    let kappa = width_ratio(&v).unwrap();
    assert!((kappa - 0.609).abs() < 5e-4, "κ = {kappa}");
    // Printed to 4 significant figures: 216.6 lbm, 28580 lbm·in², 17.75 in.
    let e = neutral_buoyancy_forebody(&v.depth, v.rho, kappa).unwrap();
    assert!(rel(f.mass, e.mass) < 5e-4, "{} vs {}", f.mass, e.mass);
    assert!(
        rel(f.inertia, e.inertia) < 5e-4,
        "{} vs {}",
        f.inertia,
        e.inertia
    );
    assert!(
        rel(f.centroid, e.centroid) < 5e-4,
        "{} vs {}",
        f.centroid,
        e.centroid
    );
    let d = v.drag.expect("the VCUUV has drag coefficients");
    assert!(rel(d.wetted_area, wetted_area(&v, kappa)) < 5e-4);
    let re = v.gait.speed * v.gait.body_length / SEA_WATER_VISCOSITY;
    let cd = ittc_friction(re) * form_factor(19.54 / 94.5);
    assert!((d.axial_coefficient - cd).abs() < 5e-5, "{cd}");
    assert_eq!(d.crossflow_coefficient, 1.2);
}

#[test]
fn hydraulics_match_table_2_3_and_section_9() {
    let h = Vehicle::vcuuv()
        .hydraulics
        .expect("the VCUUV has hydraulics");
    assert!(rel(h.system_pressure, 700.0 * PSI) < ROUNDED);
    // HR Textron valve: 0.4 gpm at 50 mA and 1000 psi.
    assert!(rel(h.valve_gain, 0.4 * GPM / 0.050) < EXACT);
    assert!(rel(h.valve_reference_pressure, 1000.0 * PSI) < ROUNDED);
    assert!(rel(h.valve_max_current, 0.050) < EXACT);
    // Table 2.3 with docs/model.md §9's pairing: (A, B), (C, D), (E, F), (G, H).
    let points = [
        ((0.0, 2.3), (10.75, 2.3)),
        ((1.54, -2.144), (0.0, -2.144)),
        ((1.85, 1.5), (0.0, 1.19)),
        ((1.10, 0.0), (0.0, 0.953)),
    ];
    let bores = [1.0, 0.75, 0.5, 0.5];
    let rods = [0.5, 0.375, 0.243, 0.243];
    let orientations = [
        Orientation::BoreProximal,
        Orientation::RodProximal,
        Orientation::BoreProximal,
        Orientation::RodProximal,
    ];
    assert_eq!(h.cylinders.len(), 4);
    for (i, c) in h.cylinders.iter().enumerate() {
        let ((px, py), (dx, dy)) = points[i];
        assert!((c.proximal.x - px * INCH).abs() < 1e-15);
        assert!((c.proximal.y - py * INCH).abs() < 1e-15);
        assert!((c.distal.x - dx * INCH).abs() < 1e-15);
        assert!((c.distal.y - dy * INCH).abs() < 1e-15);
        assert!(rel(c.bore, bores[i] * INCH) < EXACT);
        assert!(rel(c.rod, rods[i] * INCH) < EXACT);
        assert_eq!(c.orientation, orientations[i]);
    }
}

/// docs/model.md §7: u_max = 700 psi × piston area × moment arm, with the moment arms the
/// y-offsets 2.3, 2.144, 1.19, 0.953 in (the distal points B, D, F, H) gives
/// 1265, 661.8, 163.6, 131.0 in·lbf. Recomputed from the parsed SI plant and converted back.
/// Tolerance 0.2%: the table's 661.8 corresponds to an arm of 2.14 in rather than 2.144
/// (663.0 in·lbf); the others agree to their printed 4 figures.
#[test]
fn actuator_limits_reproduce_model_section_7() {
    let h = Vehicle::vcuuv().hydraulics.unwrap();
    let u_max = [1265.0, 661.8, 163.6, 131.0];
    for (c, expected) in h.cylinders.iter().zip(u_max) {
        let area = PI / 4.0 * c.bore * c.bore;
        let u = h.system_pressure * area * c.distal.y.abs() / IN_LBF;
        assert!(rel(u, expected) < 2e-3, "{u} in·lbf vs {expected}");
    }
}

/// The tip (sum of the Table 2.2 lengths) is exactly where the depth table ends, 48.48 in.
#[test]
fn links_reach_the_end_of_the_depth_table() {
    let v = Vehicle::vcuuv();
    let tip: f64 = v.links.iter().map(|l| l.length).sum();
    assert!(rel(tip, 48.48 * INCH) < EXACT);
}

/// What `fishdyn geometry` prints can be fed back as a user file and gives the same vehicle.
#[test]
fn embedded_text_round_trips_as_a_user_file() {
    let v = Vehicle::from_toml_str(VCUUV_TOML, "my-tuna.toml").unwrap();
    assert_eq!(v, Vehicle::vcuuv());
    assert_eq!(VCUUV_SOURCE_NAME, "<embedded VCUUV>");
    // The file names its sources and says the depth table is an estimate.
    for needle in [
        "Table 2.2",
        "Table 2.1",
        "Table 2.3",
        "docs/model.md",
        "NOT A MEASUREMENT",
    ] {
        assert!(VCUUV_TOML.contains(needle), "{needle}");
    }
}

/// Leaving out [water], [gait] and [depth] takes the VCUUV's values (the gait scaled to
/// the chain's length); leaving out
/// [hydraulics] means none. Also with a number of links other than four.
#[test]
fn absent_tables_take_documented_defaults() {
    let text = r#"
name = "three links"
[units]
length = "in"
[[links]]
mass = 3.0
inertia = 0.02
length = 12.0
centroid = 6.0
[[links]]
mass = 2.0
inertia = 0.01
length = 12.0
centroid = 6.0
[[links]]
mass = 1.0
inertia = 0.005
length = 12.0
centroid = 6.0
"#;
    let v = Vehicle::from_toml_str(text, "three.toml").unwrap();
    let d = Vehicle::vcuuv();
    assert_eq!(v.links.len(), 3);
    assert_eq!(v.rho, 1025.0);
    // The VCUUV's gait scaled to this 36 in chain (Table 2.1 is in body lengths):
    // k = 36 / 48.48, lengths times k, c2 divided by k, speed 0.656 body lengths/s.
    let k = 36.0 / 48.48;
    assert!(rel(v.gait.wavelength, 109.2 * INCH * k) < 1e-14);
    assert!(rel(v.gait.body_length, 94.5 * INCH * k) < 1e-14);
    assert!(rel(v.gait.c2, d.gait.c2 / k) < 1e-14);
    assert!(rel(v.gait.speed, 0.656 * 94.5 * INCH * k) < 1e-14);
    assert_eq!(
        (v.gait.frequency, v.gait.c1, v.gait.theta0, v.gait.psi),
        (d.gait.frequency, d.gait.c1, d.gait.theta0, d.gait.psi)
    );
    assert_eq!(v.depth, d.depth);
    assert_eq!(v.hydraulics, None);
    assert_eq!(v.forebody, None);
    assert_eq!(v.drag, None);
    // SI by default for the keys [units] leaves out: mass in kg, inertia in kg·m².
    assert_eq!(v.links[0].mass, 3.0);
    assert_eq!(v.links[0].inertia, 0.02);
    assert!(rel(v.links[0].length, 12.0 * INCH) < EXACT);
}
