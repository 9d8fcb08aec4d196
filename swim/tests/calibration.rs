//! The calibrated gait of the embedded VCUUV (docs/model.md §14.2) recomputed from the thesis
//! figures that fixed it: the envelope scale κ from Fig. 2-14's joint angles (7–10° at
//! joints 1–3, their mean peak at the band's middle, 8.5°) and the fin amplitude θ0 from
//! §2.5's "16°" at the caudal fin. The file writes the values rounded; each is checked to
//! that rounding, and the figures' ranges are checked on the file's own values.

use geometry::Vehicle;
use swim::gait::{JointTrajectory, amplitude_scale_for_joint_peaks, theta0_for_fin_peak};

/// Fig. 2-14 / §2.5: joints 1–3 swing 7–10°.
const FIG_2_14_JOINTS_DEG: (f64, f64) = (7.0, 10.0);
/// §2.5: the caudal fin swings 16°.
const FIG_2_14_FIN_DEG: f64 = 16.0;

fn peaks_deg(v: &Vehicle) -> Vec<f64> {
    JointTrajectory::from_gait(&v.links, &v.gait)
        .unwrap()
        .amplitudes()
        .iter()
        .map(|a| a.to_degrees())
        .collect()
}

#[test]
fn the_files_envelope_scale_is_fig_2_14s() {
    let v = Vehicle::vcuuv();
    let target = 0.5 * (FIG_2_14_JOINTS_DEG.0 + FIG_2_14_JOINTS_DEG.1);
    let kappa = amplitude_scale_for_joint_peaks(&v.links, &v.gait, target.to_radians()).unwrap();
    // The file writes κ with four decimals.
    assert!((kappa - v.gait.amplitude_scale).abs() <= 0.5e-4, "{kappa}");
    // With the computed κ the mean peak of joints 1–3 is the target to the fixed point's
    // precision.
    let mut g = v.gait.clone();
    g.amplitude_scale = kappa;
    let q = JointTrajectory::from_gait(&v.links, &g).unwrap();
    let mean = q.amplitudes()[..3].iter().sum::<f64>() / 3.0;
    assert!((mean.to_degrees() - target).abs() < 1e-9, "{mean}");
}

#[test]
fn the_files_fin_amplitude_is_the_16_degrees_of_section_2_5() {
    let v = Vehicle::vcuuv();
    let theta0 = theta0_for_fin_peak(&v.links, &v.gait, FIG_2_14_FIN_DEG.to_radians()).unwrap();
    // The file writes θ0 in degrees with two decimals; the feathering branch is negative.
    assert!(theta0 < 0.0);
    assert!(
        (theta0.to_degrees() - v.gait.theta0.to_degrees()).abs() <= 0.005,
        "{theta0}"
    );
}

#[test]
fn every_joint_of_the_calibrated_gait_lies_in_fig_2_14s_range() {
    let p = peaks_deg(&Vehicle::vcuuv());
    for (j, a) in p[..3].iter().enumerate() {
        assert!(
            (FIG_2_14_JOINTS_DEG.0..=FIG_2_14_JOINTS_DEG.1).contains(a),
            "joint {}: {a}°",
            j + 1
        );
    }
    assert!((p[3] - FIG_2_14_FIN_DEG).abs() < 0.05, "{}", p[3]);
}

/// Twin: Table 2.1 read literally (the as-printed file) misses Fig. 2-14 at every inner joint,
/// and the calibrated envelope without its scale (κ = 1) overshoots it: the range check above
/// can fail, in both directions.
#[test]
fn twin_the_as_printed_and_the_unscaled_gaits_miss_fig_2_14() {
    let printed = peaks_deg(&Vehicle::vcuuv_as_printed());
    assert!(
        printed[..3].iter().all(|a| *a < FIG_2_14_JOINTS_DEG.0),
        "{printed:?}"
    );
    let mut unscaled = Vehicle::vcuuv();
    unscaled.gait.amplitude_scale = 1.0;
    let p = peaks_deg(&unscaled);
    assert!(p[..3].iter().all(|a| *a > FIG_2_14_JOINTS_DEG.1), "{p:?}");
}

/// With the envelope origin at joint 1 and κ = 1 the spine is eq. 2.1 as printed: the
/// calibrated reading's extra terms vanish exactly.
#[test]
fn the_as_printed_spine_is_eq_2_1() {
    let v = Vehicle::vcuuv_as_printed();
    assert_eq!((v.gait.envelope_origin, v.gait.amplitude_scale), (0.0, 1.0));
    let spine = swim::gait::Spine::new(&v.gait).unwrap();
    let (k, w) = (spine.wavenumber(), spine.angular_frequency());
    for (x, t) in [(0.1, 0.13), (0.5, 0.77), (1.2, 0.31)] {
        let a = v.gait.c1 * x + v.gait.c2 * x * x;
        let expected = a * (k * x - w * t).sin();
        assert!(
            (spine.displacement(x, t) - expected).abs() < 1e-15,
            "{x} {t}"
        );
    }
    assert_eq!(spine.bridge_heave(), 0.0);
}

/// The calibrated spine keeps joint 1 still and its chord angles are the wave's: y(0, t) = 0
/// and y(x, t) − y(x', t) is the travelling wave's difference.
#[test]
fn the_calibrated_spine_removes_only_the_bridges_heave() {
    let v = Vehicle::vcuuv();
    let g = &v.gait;
    let spine = swim::gait::Spine::new(g).unwrap();
    let (k, w) = (spine.wavenumber(), spine.angular_frequency());
    let wave = |x: f64, t: f64| {
        let xi = x + g.envelope_origin;
        g.amplitude_scale * (g.c1 * xi + g.c2 * xi * xi) * (k * x - w * t).sin()
    };
    for t in [0.0, 0.21, 0.5, 0.93] {
        assert!(spine.displacement(0.0, t).abs() < 1e-15);
        for (x, x2) in [(0.1, 0.4), (0.3, 1.1)] {
            let d = spine.displacement(x2, t) - spine.displacement(x, t);
            assert!((d - (wave(x2, t) - wave(x, t))).abs() < 1e-14, "{t}");
        }
    }
}
