//! A file without `[gait]` takes the VCUUV's gait (thesis Table 2.1, stated in body lengths,
//! in the calibrated reading of docs/model.md §14.2) scaled to its own chain length. Expected
//! values are those documents' numbers times the scale written out here: k = L / 48.48 in,
//! with 1 in = 0.0254 m.

use geometry::Vehicle;

const INCH: f64 = 0.0254;

/// A 12-link chain 7 m long (links of 7/12 m), SI, with its own depth profile and no `[gait]`.
pub fn twelve_links_seven_metres() -> String {
    let mut text = String::from(
        "name = \"eel\"\n[units]\nmass = \"kg\"\nlength = \"m\"\ninertia = \"kg*m^2\"\nangle = \"rad\"\n",
    );
    for _ in 0..12 {
        text.push_str(&format!(
            "[[links]]\nmass = 2.0\ninertia = 0.05\nlength = {}\ncentroid = 0.25\n",
            7.0 / 12.0
        ));
    }
    text.push_str("[depth]\nx = [0.0, 7.0]\ns = [0.3, 0.1]\n");
    text
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn a_chain_without_gait_takes_the_vcuuv_gait_scaled_to_its_length() {
    let v = Vehicle::from_toml_str(&twelve_links_seven_metres(), "eel.toml").unwrap();
    let k = 7.0 / (48.48 * INCH);
    let g = &v.gait;
    assert!(
        rel(g.wavelength, 109.2 * INCH * k) < 1e-14,
        "{}",
        g.wavelength
    );
    assert!(
        rel(g.body_length, 94.5 * INCH * k) < 1e-14,
        "{}",
        g.body_length
    );
    assert!(rel(g.c2, 0.002 / INCH / k) < 1e-14, "{}", g.c2);
    assert!(rel(g.speed / g.body_length, 0.656) < 1e-14, "{}", g.speed);
    assert_eq!(g.frequency, 1.0);
    assert_eq!(g.c1, 0.00372);
    assert!(rel(g.theta0, -14.98_f64.to_radians()) < 1e-14);
    assert!(rel(g.envelope_origin, 46.02 * INCH * k) < 1e-14);
    assert_eq!(g.amplitude_scale, 0.3873);
    assert!(rel(g.psi, 85.0_f64.to_radians()) < 1e-14);
    // Twin: the absolute gait (k = 1) is not what was read.
    assert!(rel(Vehicle::vcuuv().gait.wavelength, g.wavelength) > 0.5);
}

#[test]
fn the_vcuuv_chain_without_gait_takes_the_vcuuv_gait_unchanged() {
    let vcuuv = Vehicle::vcuuv();
    let text = vcuuv.to_toml();
    let start = text.find("[gait]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap_or(text.len() - start);
    let without = format!("{}{}", &text[..start], &text[end..]);
    assert!(!without.contains("[gait]"));
    let v = Vehicle::from_toml_str(&without, "vcuuv-without-gait.toml").unwrap();
    assert_eq!(v.gait, vcuuv.gait);
}
