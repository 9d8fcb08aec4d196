//! Every kind of invalid geometry file gives one readable, located error (FORMAT.md,
//! "Errors"). Expected line numbers are found by searching the text, not by the parser.

mod common;

use std::path::Path;

use common::{BASE, assert_fails, edit, fail, line_of};
use geometry::{Problem, Vehicle};

#[test]
fn fixture_is_valid() {
    Vehicle::from_toml_str(BASE, "rig.toml").expect("the fixture parses");
}

#[test]
fn malformed_toml() {
    let text = edit("c1 = 0.01", "c1 = ");
    let e = fail(&text);
    assert!(matches!(e.problem, Problem::Syntax(_)), "{e:?}");
    assert_eq!(e.line, Some(line_of(&text, "c1 = ", 0)));
    assert_eq!(e.field, "");
    assert!(
        e.to_string().starts_with(&format!(
            "rig.toml:{}: invalid TOML: ",
            line_of(&text, "c1 =", 0)
        )),
        "{e}"
    );
}

#[test]
fn duplicate_key_is_malformed() {
    let text = edit("c1 = 0.01", "c1 = 0.01\nc1 = 0.02");
    let e = fail(&text);
    assert_eq!(
        e.to_string(),
        format!(
            "rig.toml:{}: invalid TOML: duplicate key",
            line_of(&text, "c1 = 0.02", 0)
        )
    );
}

#[test]
fn missing_field_in_a_link() {
    // The line of a missing key is that of its table's header: the second [[links]].
    let text = edit("inertia = 50.0\n", "");
    let line = line_of(&text, "[[links]]", 1);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: links[1].inertia: missing (required)"),
    );
}

#[test]
fn missing_top_level_keys() {
    let text = edit("name = \"test rig\"\n", "");
    assert_fails(&text, "rig.toml: name: missing (required)");
    let text = "name = \"x\"\n";
    assert_fails(text, "rig.toml: links: missing (required)");
}

#[test]
fn missing_field_in_gait_and_cylinder() {
    let text = edit("psi = 80.0\n", "");
    let line = line_of(&text, "[gait]", 0);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: gait.psi: missing (required)"),
    );
    let text = edit("orientation = \"rod-proximal\"\n", "");
    let line = line_of(&text, "[[hydraulics.cylinders]]", 1);
    assert_fails(
        &text,
        &format!("rig.toml:{line}: hydraulics.cylinders[1].orientation: missing (required)"),
    );
}

#[test]
fn unknown_field_at_top_level() {
    let text = edit(
        "name = \"test rig\"",
        "name = \"test rig\"\ncolour = \"red\"",
    );
    let e = fail(&text);
    assert!(matches!(e.problem, Problem::Schema(_)));
    assert_eq!(
        e.to_string(),
        format!(
            "rig.toml:{}: colour: unknown field `colour`, expected one of `name`, `units`, \
             `water`, `links`, `gait`, `depth`, `hydraulics`, `actuators`, `forebody`, `drag`, \
             `environment`",
            line_of(&text, "colour", 0)
        )
    );
}

#[test]
fn unknown_field_inside_tables() {
    let text = edit("centroid = 3.0", "centroid = 3.0\nmasss = 1.0");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: links[1].masss: unknown field `masss`, expected one of `mass`, \
             `inertia`, `length`, `centroid`, `added_mass`, `lateral_centroid`, `joint_damping`, \
             `joint_friction`, `armature`, `displaced_volume`, `buoyancy_centroid`, `length_placeholder`",
            line_of(&text, "masss", 0)
        ),
    );
    let text = edit("rho = 1000.0", "rho = 1000.0\ntemperature = 15.0");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: water.temperature: unknown field `temperature`, expected `rho`",
            line_of(&text, "temperature", 0)
        ),
    );
    let text = edit("bore = 0.75", "bore = 0.75\nstroke = 3.0");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[1].stroke: unknown field `stroke`, expected one \
             of `proximal`, `distal`, `bore`, `rod`, `orientation`",
            line_of(&text, "stroke", 0)
        ),
    );
}

#[test]
fn wrong_type() {
    let text = edit("mass = 5.0", "mass = \"five\"");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: links[1].mass: invalid type: string \"five\", expected f64",
            line_of(&text, "five", 0)
        ),
    );
    let text = edit("proximal = [1.0, -1.5]", "proximal = [1.0, -1.5, 0.0]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[1].proximal: must be a point [x, y], got 3 numbers",
            line_of(&text, "proximal = [1.0", 0)
        ),
    );
    let text = edit("distal = [8.0, 2.0]", "distal = 8.0");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[0].distal: invalid type: floating point `8.0`, \
             expected a sequence",
            line_of(&text, "distal = 8.0", 0)
        ),
    );
}

#[test]
fn non_positive_mass_inertia_length() {
    for (from, to, field, shown) in [
        ("mass = 5.0", "mass = -1", "links[1].mass", "-1 lbm"),
        ("mass = 10.0", "mass = 0.0", "links[0].mass", "0 lbm"),
        (
            "inertia = 50.0",
            "inertia = 0",
            "links[1].inertia",
            "0 lbm*in^2",
        ),
        (
            "inertia = 100.0",
            "inertia = -3.5",
            "links[0].inertia",
            "-3.5 lbm*in^2",
        ),
        ("length = 8.0", "length = 0.0", "links[1].length", "0 in"),
        ("length = 10.0", "length = -2.0", "links[0].length", "-2 in"),
    ] {
        let text = edit(from, to);
        assert_fails(
            &text,
            &format!(
                "rig.toml:{}: {field}: must be positive, got {shown}",
                line_of(&text, to, 0)
            ),
        );
    }
}

#[test]
fn a_centroid_may_lie_anywhere_in_the_links_plane() {
    // Behind the proximal joint, beyond the distal one, and across the line (8 in link).
    for to in [
        "centroid = -0.5",
        "centroid = 8.5",
        "centroid = 3.0\nlateral_centroid = -0.25",
    ] {
        let v = Vehicle::from_toml_str(&edit("centroid = 3.0", to), "rig.toml").unwrap();
        assert!(v.links[1].centroid.is_finite());
    }
    let v = Vehicle::from_toml_str(
        &edit("centroid = 3.0", "centroid = 3.0\nlateral_centroid = -0.25"),
        "rig.toml",
    )
    .unwrap();
    assert!((v.links[1].lateral_centroid + 0.25 * 0.0254).abs() < 1e-15);
    assert_eq!(v.links[0].lateral_centroid, 0.0);
    let text = edit("centroid = 3.0", "centroid = 3.0\nlateral_centroid = inf");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: links[1].lateral_centroid: must be a finite number, got inf",
            line_of(&text, "lateral_centroid", 0)
        ),
    );
}

#[test]
fn unknown_unit() {
    let text = edit("mass = \"lbm\"", "mass = \"lb\"");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: units.mass: \"lb\" is not one of \"kg\" or \"lbm\"",
            line_of(&text, "\"lb\"", 0)
        ),
    );
    let text = edit("inertia = \"lbm*in^2\"", "inertia = \"lbm*ft^2\"");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: units.inertia: \"lbm*ft^2\" is not one of \"kg*m^2\" or \"lbm*in^2\"",
            line_of(&text, "ft^2", 0)
        ),
    );
    let text = edit(
        "orientation = \"rod-proximal\"",
        "orientation = \"sideways\"",
    );
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[1].orientation: \"sideways\" is not one of \
             \"bore-proximal\" or \"rod-proximal\"",
            line_of(&text, "sideways", 0)
        ),
    );
}

#[test]
fn no_links() {
    let text = "name = \"empty\"\nlinks = []\n";
    assert_fails(
        text,
        "rig.toml:2: links: the vehicle needs at least one link",
    );
}

#[test]
fn empty_name() {
    assert_fails(
        &edit("\"test rig\"", "\"  \""),
        "rig.toml:1: name: must not be empty",
    );
}

#[test]
fn non_finite_numbers() {
    for (from, to, field, shown) in [
        ("mass = 5.0", "mass = nan", "links[1].mass", "NaN"),
        ("c1 = 0.01", "c1 = inf", "gait.c1", "inf"),
        ("theta0 = 15.0", "theta0 = -inf", "gait.theta0", "-inf"),
        ("rho = 1000.0", "rho = +nan", "water.rho", "NaN"),
    ] {
        let text = edit(from, to);
        assert_fails(
            &text,
            &format!(
                "rig.toml:{}: {field}: must be a finite number, got {shown}",
                line_of(&text, to, 0)
            ),
        );
    }
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [0.0, nan, 18.0]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.x[1]: must be a finite number, got NaN",
            line_of(&text, "nan", 0)
        ),
    );
    let text = edit("distal = [8.0, 2.0]", "distal = [8.0, inf]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[0].distal[1]: must be a finite number, got inf",
            line_of(&text, "inf", 0)
        ),
    );
}

#[test]
fn depth_unsorted() {
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [0.0, 9.0, 9.0, 18.0]");
    let text = text.replacen("s = [6.0, 4.0, 5.0]", "s = [6.0, 4.0, 4.5, 5.0]", 1);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.x[2]: knot positions must be strictly increasing, got 9 in \
             after 9 in",
            line_of(&text, "x = [", 0)
        ),
    );
}

#[test]
fn depth_negative() {
    let text = edit("s = [6.0, 4.0, 5.0]", "s = [6.0, -4.0, 5.0]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.s[1]: must not be negative, got -4 in",
            line_of(&text, "s = [", 0)
        ),
    );
}

#[test]
fn depth_length_mismatch() {
    let text = edit("s = [6.0, 4.0, 5.0]", "s = [6.0, 4.0]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.s: depth.x has 3 entries but depth.s has 2; they must pair up",
            line_of(&text, "s = [", 0)
        ),
    );
}

#[test]
fn depth_too_few_knots() {
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [0.0]");
    let text = text.replacen("s = [6.0, 4.0, 5.0]", "s = [6.0]", 1);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.x: the depth table needs at least two knots, got 1",
            line_of(&text, "x = [", 0)
        ),
    );
}

#[test]
fn depth_not_covering_the_tail() {
    // Starts aft of joint 1.
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [0.5, 9.0, 18.0]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.x[0]: the first knot must be at or before joint 1 (x ≤ 0) to \
             cover the tail, got 0.5 in",
            line_of(&text, "x = [", 0)
        ),
    );
    // Ends before the tip at 10 + 8 = 18 in.
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [0.0, 9.0, 17.9]");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: depth.x[2]: the last knot must be at or beyond the tail tip at 18 in \
             (the sum of the link lengths), got 17.9 in",
            line_of(&text, "x = [", 0)
        ),
    );
    // Starting before joint 1 and ending past the tip is fine.
    Vehicle::from_toml_str(&edit("x = [0.0, 9.0, 18.0]", "x = [-3.0, 9.0, 25.0]"), "r").unwrap();
}

#[test]
fn wrong_number_of_cylinders() {
    let second = "\n[[hydraulics.cylinders]]\nproximal = [1.0, -1.5]";
    let start = BASE.find(second).unwrap();
    let text = &BASE[..start + 1];
    assert_fails(
        text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders: there must be one cylinder per link: 2 links \
             but 1 cylinders",
            line_of(text, "[[hydraulics.cylinders]]", 0)
        ),
    );
}

#[test]
fn rod_not_thinner_than_bore() {
    for to in ["rod = 0.75", "rod = 0.9"] {
        let text = edit("rod = 0.375", to);
        let rod = &to[6..];
        assert_fails(
            &text,
            &format!(
                "rig.toml:{}: hydraulics.cylinders[1].rod: the rod must be thinner than the \
                 bore 0.75 in, got {rod} in",
                line_of(&text, to, 0)
            ),
        );
    }
    let text = edit("rod = 0.375", "rod = -0.1");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.cylinders[1].rod: must not be negative, got -0.1 in",
            line_of(&text, "rod = -0.1", 0)
        ),
    );
}

#[test]
fn non_positive_pressures_gains_and_current() {
    for (from, to, field, shown) in [
        (
            "system_pressure = 500.0",
            "system_pressure = 0",
            "hydraulics.system_pressure",
            "0 psi",
        ),
        (
            "valve_gain = 0.01",
            "valve_gain = -0.01",
            "hydraulics.valve_gain",
            "-0.01 gpm/mA",
        ),
        (
            "valve_reference_pressure = 1000.0",
            "valve_reference_pressure = -1",
            "hydraulics.valve_reference_pressure",
            "-1 psi",
        ),
        (
            "valve_max_current = 40.0",
            "valve_max_current = 0.0",
            "hydraulics.valve_max_current",
            "0 mA",
        ),
        ("rho = 1000.0", "rho = 0.0", "water.rho", "0 kg/m^3"),
        (
            "bore = 0.75",
            "bore = 0",
            "hydraulics.cylinders[1].bore",
            "0 in",
        ),
    ] {
        let text = edit(from, to);
        assert_fails(
            &text,
            &format!(
                "rig.toml:{}: {field}: must be positive, got {shown}",
                line_of(&text, to, 0)
            ),
        );
    }
}

#[test]
fn non_positive_frequency_wavelength_and_body_length() {
    for (from, to, field, shown) in [
        (
            "frequency_hz = 1.5",
            "frequency_hz = 0.0",
            "gait.frequency_hz",
            "0 Hz",
        ),
        (
            "frequency_hz = 1.5",
            "frequency_hz = -1.0",
            "gait.frequency_hz",
            "-1 Hz",
        ),
        (
            "wavelength = 30.0",
            "wavelength = 0",
            "gait.wavelength",
            "0 in",
        ),
        (
            "wavelength = 30.0",
            "wavelength = -30.0",
            "gait.wavelength",
            "-30 in",
        ),
        (
            "body_length = 40.0",
            "body_length = 0.0",
            "gait.body_length",
            "0 in",
        ),
    ] {
        let text = edit(from, to);
        assert_fails(
            &text,
            &format!(
                "rig.toml:{}: {field}: must be positive, got {shown}",
                line_of(&text, to, 0)
            ),
        );
    }
    let text = edit(
        "speed_body_lengths_per_s = 0.5",
        "speed_body_lengths_per_s = -0.5",
    );
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: gait.speed_body_lengths_per_s: must not be negative, got -0.5 body \
             lengths/s",
            line_of(&text, "speed", 0)
        ),
    );
}

#[test]
fn unreadable_file() {
    let path = Path::new("/nonexistent/fishdyn/geometry.toml");
    let e = Vehicle::from_path(path).unwrap_err();
    assert!(matches!(e.problem, Problem::Unreadable(_)));
    assert_eq!(e.line, None);
    assert!(
        e.to_string()
            .starts_with("/nonexistent/fishdyn/geometry.toml: cannot read the file: "),
        "{e}"
    );
}

#[test]
fn from_path_reads_and_names_the_file() {
    let dir = std::env::temp_dir().join(format!("geometry-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.toml");
    std::fs::write(&good, BASE).unwrap();
    let v = Vehicle::from_path(&good).unwrap();
    assert_eq!(v.name, "test rig");
    let bad = dir.join("bad.toml");
    let text = edit("mass = 5.0", "mass = -1");
    std::fs::write(&bad, &text).unwrap();
    let e = Vehicle::from_path(&bad).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:{}: links[1].mass: must be positive, got -1 lbm",
            bad.display(),
            line_of(&text, "mass = -1", 0)
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn default_depth_must_cover_the_links() {
    // Without [depth], the VCUUV profile (48.48 in) is used: fine for this 18 in tail ...
    let start = BASE.find("[depth]").unwrap();
    let end = BASE.find("[hydraulics]").unwrap();
    let text = format!("{}{}", &BASE[..start], &BASE[end..]);
    Vehicle::from_toml_str(&text, "rig.toml").unwrap();
    // ... but not for a tail reaching 10 + 48 = 58 in.
    let text = text.replacen("length = 8.0", "length = 48.0", 1);
    assert_fails(
        &text,
        "rig.toml: depth: no [depth] table, and the default VCUUV depth profile covers only \
         48.48 in aft of joint 1 while the links reach 58 in; add a [depth] table",
    );
}

#[test]
fn overflow_on_conversion() {
    // 1e306 psi is finite but 6.9e309 Pa is not.
    let text = edit("system_pressure = 500.0", "system_pressure = 1e306");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: hydraulics.system_pressure: is too large: its SI value overflows, \
             got 1e306 psi",
            line_of(&text, "1e306", 0)
        ),
    );
}

#[test]
fn overflow_of_the_speed() {
    // U = speed in body lengths/s × body length: each finite, the product not.
    let text = edit(
        "speed_body_lengths_per_s = 0.5",
        "speed_body_lengths_per_s = 1e300",
    );
    let text = text.replacen("body_length = 40.0", "body_length = 1e300", 1);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: gait.speed_body_lengths_per_s: is too large: its SI value overflows, \
             got 1e300 body lengths/s",
            line_of(&text, "speed_body", 0)
        ),
    );
}

/// The fixture with a forebody (the depth table reaching forward to a nose at −12 in) and
/// the drag of the free-swimming body.
fn with_forebody(forebody: &str, drag: &str) -> String {
    let text = edit("x = [0.0, 9.0, 18.0]", "x = [-12.0, 0.0, 9.0, 18.0]");
    let text = text.replacen("s = [6.0, 4.0, 5.0]", "s = [0.0, 6.0, 4.0, 5.0]", 1);
    format!("{text}\n[forebody]\n{forebody}\n\n[drag]\n{drag}\n")
}

const FOREBODY: &str = "mass = 20.0\ninertia = 400.0\ncentroid = 5.0";
const DRAG: &str = "axial_coefficient = 0.005\nwetted_area = 900.0\ncrossflow_coefficient = 1.0";

#[test]
fn forebody_and_drag_in_file_units() {
    let v = Vehicle::from_toml_str(&with_forebody(FOREBODY, DRAG), "rig.toml").unwrap();
    let f = v.forebody.unwrap();
    assert!((f.mass - 20.0 * 0.45359237).abs() < 1e-12);
    assert!((f.inertia - 400.0 * 0.45359237 * 0.0254 * 0.0254).abs() < 1e-12);
    assert!((f.centroid - 5.0 * 0.0254).abs() < 1e-15);
    let d = v.drag.unwrap();
    assert_eq!(d.axial_coefficient, 0.005);
    assert!((d.wetted_area - 900.0 * 0.0254 * 0.0254).abs() < 1e-15);
    assert_eq!(d.crossflow_coefficient, 1.0);
}

#[test]
fn forebody_needs_a_nose() {
    // The fixture's own depth table starts at joint 1.
    let text = format!("{BASE}\n[forebody]\n{FOREBODY}\n");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: forebody: a forebody needs the depth table to reach forward to the \
             nose (depth.x[0] < 0), but its first knot is at 0 in",
            line_of(&text, "[forebody]", 0)
        ),
    );
}

#[test]
fn forebody_values_are_checked() {
    let text = with_forebody("mass = 20.0\ninertia = 400.0\ncentroid = 12.5", DRAG);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: forebody.centroid: must lie between joint 1 and the nose, 0 to 12 in \
             forward of joint 1, got 12.5 in",
            line_of(&text, "centroid = 12.5", 0)
        ),
    );
    let text = with_forebody("mass = -1.0\ninertia = 400.0\ncentroid = 5.0", DRAG);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: forebody.mass: must be positive, got -1 lbm",
            line_of(&text, "mass = -1.0", 0)
        ),
    );
    let text = with_forebody("mass = 20.0\ncentroid = 5.0", DRAG);
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: forebody.inertia: missing (required)",
            line_of(&text, "[forebody]", 0)
        ),
    );
    let text = with_forebody(&format!("{FOREBODY}\nlength = 3.0"), DRAG);
    let e = fail(&text);
    assert_eq!(e.field, "forebody.length", "{e}");
    assert!(matches!(e.problem, Problem::Schema(_)), "{e}");
}

#[test]
fn drag_values_are_checked() {
    let text = with_forebody(
        FOREBODY,
        "axial_coefficient = 0.005\nwetted_area = 0.0\ncrossflow_coefficient = 1.0",
    );
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: drag.wetted_area: must be positive, got 0 in^2",
            line_of(&text, "wetted_area = 0.0", 0)
        ),
    );
    let text = with_forebody(
        FOREBODY,
        "axial_coefficient = -0.005\nwetted_area = 900.0\ncrossflow_coefficient = 1.0",
    );
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: drag.axial_coefficient: must not be negative, got -0.005",
            line_of(&text, "axial_coefficient = -0.005", 0)
        ),
    );
    let text = with_forebody(FOREBODY, "axial_coefficient = 0.005\nwetted_area = 900.0");
    assert_fails(
        &text,
        &format!(
            "rig.toml:{}: drag.crossflow_coefficient: missing (required)",
            line_of(&text, "[drag]", 0)
        ),
    );
}
