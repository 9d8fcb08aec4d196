//! `[environment] gravity` and the links' joint and buoyancy keys: units, defaults, range
//! errors with file, line and field, and the writer's round trip.

mod common;

use common::{BASE, SOURCE, assert_fails, edit, line_of};
use geometry::{Environment, LinkTerms, Vehicle, units};

fn read(text: &str) -> Vehicle {
    Vehicle::from_toml_str(text, SOURCE).unwrap()
}

const TERMS: &str = "centroid = 3.0\nlateral_centroid = 0.5\njoint_damping = 2.0\n\
                     joint_friction = 3.0\narmature = 40.0\ndisplaced_volume = 100.0\n\
                     buoyancy_centroid = [2.0, -0.5]";

#[test]
fn absent_keys_are_the_neutral_environment() {
    let v = read(BASE);
    assert_eq!(v.environment, Environment::none());
    assert!(v.environment.is_none());
    assert!(Vehicle::vcuuv().environment.is_none());
}

#[test]
fn keys_are_read_in_the_files_units() {
    // The rig is in lbm, in, lbm·in², deg and (by default) N·m of torque.
    let text = format!(
        "{}\n[environment]\ngravity = [0.0, -386.088]\n",
        edit("centroid = 3.0", TERMS)
    );
    let v = read(&text);
    let g = v.environment.gravity;
    assert_eq!(g[0], 0.0);
    assert!((g[1] + 386.088 * units::INCH).abs() < 1e-12);
    assert_eq!(v.environment.links.len(), 2);
    assert_eq!(v.environment.links[0].displaced_volume, 0.0);
    // Link 1's buoyancy centre defaults to its centroid.
    assert_eq!(
        v.environment.links[0].buoyancy_centroid,
        [4.0 * units::INCH, 0.0]
    );
    let t = v.environment.links[1];
    let expect = LinkTerms {
        damping: 2.0,
        friction: 3.0,
        armature: 40.0 * units::LBM_IN2,
        displaced_volume: 100.0 * units::INCH.powi(3),
        buoyancy_centroid: [2.0 * units::INCH, -0.5 * units::INCH],
    };
    for (a, b) in [
        (t.damping, expect.damping),
        (t.friction, expect.friction),
        (t.armature, expect.armature),
        (t.displaced_volume, expect.displaced_volume),
        (t.buoyancy_centroid[0], expect.buoyancy_centroid[0]),
        (t.buoyancy_centroid[1], expect.buoyancy_centroid[1]),
    ] {
        assert!((a - b).abs() <= 1e-15 * b.abs(), "{a} vs {b}");
    }
    // In in·lbf the friction and damping convert.
    let text = edit("current = \"mA\"", "current = \"mA\"\ntorque = \"in*lbf\"");
    let v = read(
        &edit("centroid = 3.0", TERMS)
            .replace("current = \"mA\"", "current = \"mA\"\ntorque = \"in*lbf\""),
    );
    assert!(text.contains("in*lbf"));
    assert!((v.environment.links[1].friction - 3.0 * units::IN_LBF).abs() < 1e-15);
    assert!((v.environment.links[1].damping - 2.0 * units::IN_LBF).abs() < 1e-15);
}

#[test]
fn bad_values_name_file_line_and_field() {
    for (key, shown) in [
        (
            "joint_damping = -1.0",
            "links[1].joint_damping: must not be negative, got -1 N*m*s/rad",
        ),
        (
            "joint_friction = -2.0",
            "links[1].joint_friction: must not be negative, got -2 N*m",
        ),
        (
            "armature = -3.0",
            "links[1].armature: must not be negative, got -3 lbm*in^2",
        ),
        (
            "displaced_volume = -4.0",
            "links[1].displaced_volume: must not be negative, got -4 in^3",
        ),
        (
            "buoyancy_centroid = [1.0]",
            "links[1].buoyancy_centroid: must be a point [x, y], got 1 numbers",
        ),
    ] {
        let text = edit("centroid = 3.0", &format!("centroid = 3.0\n{key}"));
        let line = line_of(&text, key, 0);
        assert_fails(&text, &format!("rig.toml:{line}: {shown}"));
    }
    let text = format!("{BASE}\n[environment]\ngravity = [0.0, nan]\n");
    let line = line_of(&text, "gravity", 0);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: environment.gravity[1]: must be a finite number, got NaN"),
    );
    let text = format!("{BASE}\n[environment]\ngravity = -9.8\n");
    assert!(Vehicle::from_toml_str(&text, SOURCE).is_err());
    let text = format!("{BASE}\n[environment]\ndensity = 1.0\n");
    let line = line_of(&text, "density", 0);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{line}: environment.density: unknown field `density`, expected `gravity`"
        ),
    );
}

#[test]
fn the_writer_round_trips_the_environment() {
    let text = format!(
        "{}\n[environment]\ngravity = [1.5, -386.088]\n",
        edit("centroid = 3.0", TERMS)
    );
    let v = Vehicle {
        hydraulics: None,
        ..read(&text)
    };
    let back = read(&v.to_toml());
    assert_eq!(back, v);
    // The twin: the neutral environment writes none of the keys.
    let bare = Vehicle {
        environment: Environment::none(),
        ..v.clone()
    };
    let mut bare = bare;
    bare.links[1].lateral_centroid = 0.0;
    let written = bare.to_toml();
    assert!(!written.contains("[environment]") && !written.contains("joint_damping"));
    assert!(!written.contains("lateral_centroid"));
    assert_eq!(read(&written), bare);
}

#[test]
fn a_placeholder_length_is_read_kept_and_refused_by_the_hydrodynamics() {
    // `fishdyn import` marks a last length nothing in the URDF states.
    let v = read(&edit(
        "centroid = 3.0",
        "centroid = 3.0\nlength_placeholder = true",
    ));
    assert_eq!(v.length_placeholder, Some(1));
    let e = v.require_real_lengths().unwrap_err();
    assert_eq!(e.link, 2);
    assert!(
        e.to_string().starts_with("link 2: length is a placeholder"),
        "{e}"
    );
    // The writer keeps the mark, so a written file is refused the same way.
    let back = read(
        &Vehicle {
            hydraulics: None,
            ..v.clone()
        }
        .to_toml(),
    );
    assert_eq!(back.length_placeholder, Some(1));
    // The twin: the same file without the mark (or with it false) has real lengths.
    assert_eq!(read(BASE).require_real_lengths(), Ok(()));
    let explicit = read(&edit(
        "centroid = 3.0",
        "centroid = 3.0\nlength_placeholder = false",
    ));
    assert_eq!(explicit.length_placeholder, None);
}
