//! Every declared unit is applied to the keys FORMAT.md says it governs. Expected values are
//! the fixture's numbers times factors written out by hand (docs/model.md §1).

mod common;

use std::f64::consts::PI;

use common::{BASE, SOURCE};
use geometry::{Orientation, Vehicle};

/// Relative difference |a − b| / |b|.
fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// The factors used (lbm, in, gpm exactly as defined; lbm·in² and psi from their exact
/// definitions 0.45359237 × 0.0254² and 4.4482216152605 / 0.0254²), so only floating-point
/// rounding separates the parser's results: tolerance 1e-14.
const TOL: f64 = 1e-14;
const LBM: f64 = 0.45359237;
const INCH: f64 = 0.0254;
const LBM_IN2: f64 = 0.45359237 * 0.0254 * 0.0254;
const PSI: f64 = 4.4482216152605 / (0.0254 * 0.0254);
const GPM: f64 = 6.30901964e-5;

#[test]
fn fixture_converts_to_si() {
    let v = Vehicle::from_toml_str(BASE, SOURCE).unwrap();
    assert_eq!(v.name, "test rig");
    assert_eq!(v.rho, 1000.0);
    assert!(rel(v.links[0].mass, 10.0 * LBM) < TOL);
    assert!(rel(v.links[0].inertia, 100.0 * LBM_IN2) < TOL);
    assert!(rel(v.links[1].length, 8.0 * INCH) < TOL);
    assert!(rel(v.links[1].centroid, 3.0 * INCH) < TOL);

    let g = &v.gait;
    assert_eq!(g.frequency, 1.5);
    assert!(rel(g.speed, 0.5 * 40.0 * INCH) < TOL);
    assert_eq!(g.c1, 0.01);
    assert!(rel(g.c2, 0.001 / INCH) < TOL);
    assert!(rel(g.wavelength, 30.0 * INCH) < TOL);
    assert!(rel(g.body_length, 40.0 * INCH) < TOL);
    assert!(rel(g.theta0, 15.0 * PI / 180.0) < TOL);
    assert!(rel(g.psi, 80.0 * PI / 180.0) < TOL);

    assert!(rel(v.depth.x[1], 9.0 * INCH) < TOL);
    assert!(rel(v.depth.s[2], 5.0 * INCH) < TOL);

    let h = v.hydraulics.unwrap();
    assert!(rel(h.system_pressure, 500.0 * PSI) < TOL);
    assert!(rel(h.valve_gain, 0.01 * GPM / 1e-3) < TOL);
    assert!(rel(h.valve_reference_pressure, 1000.0 * PSI) < TOL);
    assert!(rel(h.valve_max_current, 40.0e-3) < TOL);
    let c = &h.cylinders[1];
    assert!(rel(c.proximal.x, 1.0 * INCH) < TOL);
    assert!(rel(c.proximal.y, -1.5 * INCH) < TOL);
    assert_eq!(c.distal.x, 0.0);
    assert!(rel(c.bore, 0.75 * INCH) < TOL);
    assert!(rel(c.rod, 0.375 * INCH) < TOL);
    assert_eq!(c.orientation, Orientation::RodProximal);
}

/// With no [units] table every number is SI and passes through unchanged.
#[test]
fn si_file_passes_through() {
    let start = BASE.find("[units]").unwrap();
    let end = BASE.find("[water]").unwrap();
    let text = format!("{}{}", &BASE[..start], &BASE[end..]);
    let v = Vehicle::from_toml_str(&text, SOURCE).unwrap();
    assert_eq!(v.links[0].mass, 10.0);
    assert_eq!(v.links[0].inertia, 100.0);
    assert_eq!(v.links[1].length, 8.0);
    assert_eq!(v.gait.c2, 0.001);
    assert_eq!(v.gait.speed, 0.5 * 40.0);
    assert_eq!(v.gait.theta0, 15.0);
    let h = v.hydraulics.unwrap();
    assert_eq!(h.system_pressure, 500.0);
    assert_eq!(h.valve_gain, 0.01);
    assert_eq!(h.valve_max_current, 40.0);
}
