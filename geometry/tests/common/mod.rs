//! Shared test fixtures: a complete, valid geometry file in thesis units whose lines the
//! tests edit one at a time, and helpers to locate lines independently of the parser.

#![allow(dead_code)]

use geometry::{GeometryError, Vehicle};

/// Source name used for the fixture in error messages.
pub const SOURCE: &str = "rig.toml";

/// A valid two-link geometry using every table, in lbm/in/deg/psi/gpm/mA. Each value line
/// is unique so a test can replace it by exact text.
pub const BASE: &str = r#"name = "test rig"

[units]
mass = "lbm"
length = "in"
inertia = "lbm*in^2"
angle = "deg"
pressure = "psi"
flow = "gpm"
current = "mA"

[water]
rho = 1000.0

[[links]]
mass = 10.0
inertia = 100.0
length = 10.0
centroid = 4.0

[[links]]
mass = 5.0
inertia = 50.0
length = 8.0
centroid = 3.0

[gait]
frequency_hz = 1.5
speed_body_lengths_per_s = 0.5
c1 = 0.01
c2 = 0.001
wavelength = 30.0
body_length = 40.0
theta0 = 15.0
psi = 80.0

[depth]
x = [0.0, 9.0, 18.0]
s = [6.0, 4.0, 5.0]

[hydraulics]
system_pressure = 500.0
valve_gain = 0.01
valve_reference_pressure = 1000.0
valve_max_current = 40.0

[[hydraulics.cylinders]]
proximal = [0.0, 2.0]
distal = [8.0, 2.0]
bore = 1.0
rod = 0.5
orientation = "bore-proximal"

[[hydraulics.cylinders]]
proximal = [1.0, -1.5]
distal = [0.0, -1.5]
bore = 0.75
rod = 0.375
orientation = "rod-proximal"
"#;

/// `BASE` with the exact text `from` (which must occur exactly once) replaced by `to`.
pub fn edit(from: &str, to: &str) -> String {
    assert_eq!(
        BASE.matches(from).count(),
        1,
        "fixture text {from:?} must be unique"
    );
    BASE.replacen(from, to, 1)
}

/// 1-based number of the `nth` (0-based) line of `text` that contains `needle`, found by
/// plain text search (independent of the parser's span arithmetic).
pub fn line_of(text: &str, needle: &str, nth: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(nth)
        .map(|(i, _)| i + 1)
        .unwrap_or_else(|| panic!("{needle:?} not in text"))
}

/// Parses `text` expecting failure, and returns the error.
pub fn fail(text: &str) -> GeometryError {
    match Vehicle::from_toml_str(text, SOURCE) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    }
}

/// Asserts that `text` fails with exactly `message`.
pub fn assert_fails(text: &str, message: &str) {
    assert_eq!(fail(text).to_string(), message);
}
