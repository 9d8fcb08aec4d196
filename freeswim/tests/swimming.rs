//! The free body swimming in water (docs/model.md §11.5): speed, turning and recoil against the published ranges.

use freeswim::Medium;
use freeswim::swimming::{Settings, Steering, swim};
use geometry::Vehicle;

/// The VCUUV gait drives the body forward, straight (no mean turn without a bias), with the
/// forebody recoiling in yaw and sway. How fast is `thrust_balance.rs`'s question: there the
/// speed is held to Lighthill's thrust against the drag, to 0.5 %.
#[test]
fn the_gait_swims_forward_and_straight() {
    let v = Vehicle::vcuuv();
    let s = Settings::of_vehicle(&v, Medium::Water);
    let o = swim(&v, &s).unwrap();
    let m = &o.summary;
    assert!(m.speed > 0.0, "{} m/s", m.speed);
    assert_eq!(m.speed_body_lengths, m.speed / v.gait.body_length);
    assert!(
        m.turn_rate.to_degrees().abs() < 0.5,
        "{}",
        m.turn_rate.to_degrees()
    );
    assert!(m.yaw_recoil > 0.0 && m.sway_recoil > 0.0);
}

/// A tail bias of +10° and one of −10° turn the as-printed vehicle opposite ways, a positive
/// one clockwise. How fast is `turn_balance.rs`'s question: there the turn rate is held to the
/// centripetal balance of the water's forces, to 1e-4.
#[test]
fn opposite_biases_turn_opposite_ways() {
    let v = Vehicle::vcuuv_as_printed();
    let mut rates = Vec::new();
    for b in [10.0_f64, -10.0] {
        let mut s = Settings::of_vehicle(&v, Medium::Water);
        s.steering = Steering::Bias(b.to_radians());
        let o = swim(&v, &s).unwrap();
        rates.push(o.summary.turn_rate.to_degrees());
    }
    assert!(rates[0] * rates[1] < 0.0, "{rates:?}");
    // A positive bias turns clockwise (docs/model.md §11.5).
    assert!(rates[0] < 0.0);
}

/// At the calibrated default, too, opposite biases turn opposite ways, a positive one
/// clockwise.
#[test]
fn opposite_biases_turn_the_calibrated_vehicle_opposite_ways() {
    let v = Vehicle::vcuuv();
    let rates: Vec<f64> = [10.0_f64, -10.0]
        .iter()
        .map(|b| {
            let mut s = Settings::of_vehicle(&v, Medium::Water);
            s.steering = Steering::Bias(b.to_radians());
            swim(&v, &s).unwrap().summary.turn_rate.to_degrees()
        })
        .collect();
    assert!(rates[0] < -1.0 && rates[1] > 1.0, "{rates:?}");
}

/// A 30° heading step settles within 2° (steady state), the controller holding the bias
/// within its limit.
#[test]
fn a_heading_step_settles() {
    let v = Vehicle::vcuuv();
    let mut s = Settings::of_vehicle(&v, Medium::Water);
    s.steering = Steering::HeadingStep {
        step: 30f64.to_radians(),
        at: 2.0,
    };
    s.duration = 30.0;
    let o = swim(&v, &s).unwrap();
    let h = o.summary.heading.unwrap();
    assert!(h.error.to_degrees() < 2.0, "{}", h.error.to_degrees());
    assert!(h.rise.is_some());
    println!("{h:?}");
}
