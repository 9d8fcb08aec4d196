//! The `[actuators]` table (FORMAT.md, `[actuators]`): torque limits in the declared torque
//! unit, optional bandwidths in Hz, one per joint, required limits without `[hydraulics]`,
//! and located errors. The servo-robot example of FORMAT.md is the embedded file verbatim.

mod common;

use common::{BASE, SOURCE, assert_fails, line_of};
use geometry::{SERVO_ROBOT_TOML, Vehicle};

/// 1 in·lbf = 0.0254 m × 4.4482216152605 N (exact definitions of the inch and the
/// pound-force), written out by hand.
const IN_LBF: f64 = 0.0254 * 4.4482216152605;

/// `BASE` without its `[hydraulics]` tables.
fn without_hydraulics() -> String {
    let cut = BASE.find("[hydraulics]").expect("fixture has hydraulics");
    BASE[..cut].to_owned()
}

#[test]
fn the_servo_robot_parses_in_si_without_hydraulics() {
    let v = Vehicle::from_toml_str(SERVO_ROBOT_TOML, "servo-robot.toml").unwrap();
    assert_eq!(v.links.len(), 3);
    assert!(v.hydraulics.is_none());
    let a = v.actuators.expect("[actuators]");
    // SI file: the numbers as typed.
    assert_eq!(a.torque_limit, Some(vec![0.8, 0.5, 0.25]));
    assert_eq!(a.bandwidth, Some(vec![5.0, 5.0, 8.0]));
    // Its own depth table reaches the tip at 0.08 + 0.07 + 0.06 = 0.21 m.
    assert_eq!(v.depth.x.last(), Some(&0.21));
    assert_eq!(v.rho, 1000.0);
}

#[test]
fn format_md_shows_the_servo_robot_verbatim() {
    let format = include_str!("../FORMAT.md");
    assert!(
        format.contains(&format!("```toml\n{SERVO_ROBOT_TOML}```")),
        "FORMAT.md's servo-robot example differs from geometry/servo-robot.toml"
    );
}

#[test]
fn torque_limits_take_the_declared_unit() {
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [100.0, 50.0]\nbandwidth_hz = [2.0, 3.5]\n",
        without_hydraulics().replace("current = \"mA\"", "current = \"mA\"\ntorque = \"in*lbf\"")
    );
    let v = Vehicle::from_toml_str(&text, SOURCE).unwrap();
    let a = v.actuators.unwrap();
    let limits = a.torque_limit.unwrap();
    assert!((limits[0] - 100.0 * IN_LBF).abs() <= 1e-14 * limits[0]);
    assert!((limits[1] - 50.0 * IN_LBF).abs() <= 1e-14 * limits[1]);
    // Bandwidths are always Hz, whatever [units] declares.
    assert_eq!(a.bandwidth, Some(vec![2.0, 3.5]));
    // SI by default.
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [100.0, 50.0]\n",
        without_hydraulics()
    );
    let a = Vehicle::from_toml_str(&text, SOURCE)
        .unwrap()
        .actuators
        .unwrap();
    assert_eq!(a.torque_limit, Some(vec![100.0, 50.0]));
    assert_eq!(a.bandwidth, None);
}

#[test]
fn with_hydraulics_the_torque_limit_may_be_left_to_the_cylinders() {
    let text = format!("{BASE}\n[actuators]\nbandwidth_hz = [10.0, 12.0]\n");
    let v = Vehicle::from_toml_str(&text, SOURCE).unwrap();
    assert!(v.hydraulics.is_some());
    let a = v.actuators.unwrap();
    assert_eq!(a.torque_limit, None);
    assert_eq!(a.bandwidth, Some(vec![10.0, 12.0]));
}

#[test]
fn without_hydraulics_the_torque_limit_is_required() {
    let text = format!(
        "{}\n[actuators]\nbandwidth_hz = [10.0, 12.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "[actuators]", 0);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{line}: actuators.torque_limit: missing (required without a [hydraulics] \
             table, whose cylinders would otherwise give the torque limits)"
        ),
    );
}

#[test]
fn one_value_per_joint() {
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "torque_limit", 0);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{line}: actuators.torque_limit: there must be one value per joint: 2 \
             links but 1 values"
        ),
    );
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0, 2.0]\nbandwidth_hz = [1.0, 2.0, 3.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "bandwidth_hz", 0);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{line}: actuators.bandwidth_hz: there must be one value per joint: 2 \
             links but 3 values"
        ),
    );
}

#[test]
fn values_must_be_positive_and_keys_known() {
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0, -2.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "torque_limit", 0);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: actuators.torque_limit[1]: must be positive, got -2 N*m"),
    );
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0, 2.0]\nbandwidth_hz = [0.0, 2.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "bandwidth_hz", 0);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: actuators.bandwidth_hz[0]: must be positive, got 0 Hz"),
    );
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0, 2.0]\nrate_limit = [1.0, 2.0]\n",
        without_hydraulics()
    );
    let line = line_of(&text, "rate_limit", 0);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{line}: actuators.rate_limit: unknown field `rate_limit`, expected \
             one of `torque_limit`, `bandwidth_hz`, `velocity_limit`"
        ),
    );
    let text = format!(
        "{}\n[actuators]\ntorque_limit = [1.0, 2.0]\n",
        without_hydraulics().replace("current = \"mA\"", "current = \"mA\"\ntorque = \"ft*lbf\"")
    );
    let line = line_of(&text, "ft*lbf", 0);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: units.torque: \"ft*lbf\" is not one of \"N*m\" or \"in*lbf\""),
    );
}

#[test]
fn the_vcuuv_states_no_actuators_but_documents_the_table() {
    let v = Vehicle::vcuuv();
    assert!(v.actuators.is_none());
    assert!(geometry::VCUUV_TOML.contains("# [actuators]"));
    assert!(geometry::VCUUV_TOML.contains("# torque_limit = "));
}
