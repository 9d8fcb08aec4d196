//! The gait a chain without `[gait]` gets (the VCUUV's, scaled to its length) is one the
//! chord fit accepts, on a 12-link chain 7 m long; the VCUUV's absolute gait is not.

use geometry::Vehicle;
use swim::gait::{ChordFit, GaitError};

fn eel() -> Vehicle {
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
    Vehicle::from_toml_str(&text, "eel.toml").unwrap()
}

/// The slope bound sqrt(a'(x)² + (2π/λ)² a(x)²) at the fin pivot x_p, by hand, for the
/// VCUUV's Table 2.1 gait scaled by k (c1 = 0.00372, c2 = 0.002 /in / k, λ = 109.2 in · k).
fn slope_bound(k: f64, x_p: f64) -> f64 {
    let (c1, c2, wavelength) = (0.00372, 0.002 / 0.0254 / k, 109.2 * 0.0254 * k);
    let a = c1 * x_p + c2 * x_p * x_p;
    let da = c1 + 2.0 * c2 * x_p;
    da.hypot(2.0 * std::f64::consts::PI / wavelength * a)
}

#[test]
fn the_default_gait_of_a_seven_metre_chain_is_chord_fitted() {
    let v = eel();
    let x_p = 7.0 * 11.0 / 12.0;
    let k = 7.0 / (48.48 * 0.0254);
    let bound = slope_bound(k, x_p);
    assert!(bound < 1.0, "{bound}");
    let fit = ChordFit::new(&v.links, &v.gait).expect("the scaled gait fits");
    let q = fit
        .shape(0.3)
        .expect("the chord fit solves")
        .relative_angles();
    assert_eq!(q.len(), 12);
    assert!(q.iter().all(|x| x.is_finite() && x.abs() < 1.0), "{q:?}");
    // Twin: the as-printed VCUUV's absolute gait (Table 2.1 read literally, the hand formula's)
    // on the same chain is refused, with the bound of the hand formula at k = 1 (2.8663).
    match ChordFit::new(&v.links, &Vehicle::vcuuv_as_printed().gait) {
        Err(GaitError::SpineTooSteep { slope_bound: s }) => {
            assert!((s - slope_bound(1.0, x_p)).abs() < 1e-12 * s, "{s}");
            assert!(s > 1.0);
        }
        other => panic!("{other:?}"),
    }
}
