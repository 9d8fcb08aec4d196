//! URDF import: the hand-written VCUUV reproduces geometry/vcuuv.toml, a CAD-exporter-style
//! arm reduces to the values derived by hand below, and every refusal names its element.

use std::path::{Path, PathBuf};

use geometry::Vehicle;
use import::urdf::{self, Options};
use import::{JointKind, PlanarChain, Tip};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

#[track_caller]
fn rel_close(got: f64, want: f64, rtol: f64, what: &str) {
    let err = if got == want {
        0.0
    } else {
        (got - want).abs() / want.abs()
    };
    assert!(
        err <= rtol,
        "{what}: got {got}, want {want} (relative error {err:e} > {rtol:e})"
    );
}

/// Link parameters `(mass, inertia, length, centroid)` equal to `want` within `rtol`.
#[track_caller]
fn params_close(p: &geometry::Link, want: (f64, f64, f64, f64), rtol: f64, what: &str) {
    rel_close(p.mass, want.0, rtol, &format!("{what} mass"));
    rel_close(p.inertia, want.1, rtol, &format!("{what} inertia"));
    rel_close(p.length, want.2, rtol, &format!("{what} length"));
    rel_close(p.centroid, want.3, rtol, &format!("{what} centroid"));
}

/// Relative tolerance for values that are exact decimals in the file, which the reduction
/// reaches through a few roundings of rotation and subtraction (0.8 − 0.5 =
/// 0.30000000000000004); points a few metres from the root frame round to ~1e-15 m.
const ROUNDING: f64 = 1e-14;

fn vcuuv_chain() -> PlanarChain {
    urdf::read_path(&data("vcuuv.urdf"), &Options::default()).expect("the VCUUV URDF imports")
}

// ---------------------------------------------------------------------------------------
// The VCUUV, written by hand from thesis Table 2.2 in SI.

/// Each link's mass, inertia, length and centroid equal those geometry/vcuuv.toml gives
/// (Table 2.2 in lbm, lbm·in², in, converted by `geometry`), to 1e-12 relative: the URDF
/// holds the exact decimal conversions, so only the last bits of the arithmetic differ.
#[test]
fn the_vcuuv_urdf_has_the_links_of_table_2_2() {
    let chain = vcuuv_chain();
    let vcuuv = Vehicle::vcuuv();
    assert_eq!(chain.links.len(), 4);
    for (i, (got, want)) in chain.links.iter().zip(&vcuuv.links).enumerate() {
        let p = &got.params;
        rel_close(p.mass, want.mass, 1e-12, &format!("link {} mass", i + 1));
        rel_close(
            p.inertia,
            want.inertia,
            1e-12,
            &format!("link {} inertia", i + 1),
        );
        rel_close(
            p.length,
            want.length,
            1e-12,
            &format!("link {} length", i + 1),
        );
        rel_close(
            p.centroid,
            want.centroid,
            1e-12,
            &format!("link {} centroid", i + 1),
        );
        assert_eq!(got.kind, JointKind::Continuous);
        assert!(!got.reversed);
    }
    let names: Vec<_> = chain.links.iter().map(|l| l.link.as_str()).collect();
    assert_eq!(names, ["link_1", "link_2", "link_3", "caudal_fin"]);
    assert_eq!(
        (chain.root.as_str(), chain.base.as_str()),
        ("forebody", "forebody")
    );
    assert_eq!(chain.name, "VCUUV");
    assert_eq!(
        chain.tip,
        Tip::Frame {
            joint: "fin_tip_joint".into(),
            link: "fin_tip".into()
        }
    );
    // Joints turn about z and the tail runs aft, along -x of the forebody.
    assert_eq!(chain.normal, [0.0, 0.0, 1.0]);
    assert_eq!(chain.direction, [-1.0, 0.0, 0.0]);
}

/// The written file is a geometry file: read back by `geometry`, it has the VCUUV's links
/// and, since its placeholders are the VCUUV's tables scaled by k = 1, the VCUUV's water,
/// gait and depth profile; it has no hydraulics.
#[test]
fn the_imported_vcuuv_file_reads_back_as_the_vcuuv_without_hydraulics() {
    let toml = vcuuv_chain().to_geometry_toml();
    let got = Vehicle::from_toml_str(&toml, "imported.toml").expect("a valid geometry file");
    let want = Vehicle::vcuuv();
    assert_eq!(got.name, "VCUUV");
    assert_eq!(got.rho, want.rho);
    for (g, w) in got.links.iter().zip(&want.links) {
        params_close(g, (w.mass, w.inertia, w.length, w.centroid), 1e-12, "link");
    }
    let (g, w) = (&got.gait, &want.gait);
    for (what, a, b) in [
        ("frequency", g.frequency, w.frequency),
        ("speed", g.speed, w.speed),
        ("c1", g.c1, w.c1),
        ("c2", g.c2, w.c2),
        ("wavelength", g.wavelength, w.wavelength),
        ("body_length", g.body_length, w.body_length),
        ("theta0", g.theta0, w.theta0),
        ("psi", g.psi, w.psi),
    ] {
        rel_close(a, b, 1e-12, what);
    }
    assert_eq!(got.depth.x.len(), want.depth.x.len());
    for (a, b) in got.depth.x.iter().zip(&want.depth.x).skip(1) {
        rel_close(*a, *b, 1e-12, "depth.x");
    }
    for (a, b) in got.depth.s.iter().zip(&want.depth.s) {
        rel_close(*a, *b, 1e-12, "depth.s");
    }
    assert!(got.hydraulics.is_none());
}

/// Nothing the URDF cannot supply is passed off as its content: the placeholder tables say
/// so on their header lines, and the file says where each link's numbers came from.
#[test]
fn the_written_file_marks_its_placeholders_and_sources() {
    let toml = vcuuv_chain().to_geometry_toml();
    for table in ["[water]", "[gait]", "[depth]"] {
        let header = toml
            .lines()
            .find(|l| l.starts_with(table))
            .unwrap_or_else(|| panic!("{table} missing"));
        assert!(header.contains("PLACEHOLDER"), "{header}");
    }
    assert!(!toml.lines().any(|l| l.starts_with("[hydraulics")));
    assert!(toml.contains("# link 1: 'link_1', moved by joint 'joint_1' (continuous)"));
    assert!(toml.contains("to the tip frame 'fin_tip' (fixed joint 'fin_tip_joint')"));
    assert!(toml.contains("vcuuv.urdf"));
}

// ---------------------------------------------------------------------------------------
// A CAD exporter's file.

fn cad_options() -> Options {
    Options {
        tip_length: Some(0.2),
        ..Options::default()
    }
}

/// The arm of tests/data/cad_arm.urdf, reduced by hand.
///
/// Joint 1's frame is the base's rotated by roll 1.5708 ≈ π/2 about x, which takes local z
/// to base −y; its axis `0 0 -1` is therefore base +y (the normal n), and the arm moves in
/// the base's x-z plane. Link 1's local x is base x; local z is −n, local y is in the
/// plane, across the arm.
/// - Joint 2 sits at local (0.3, 0, 0.015): 0.3 along x, 0.015 along the axis (dropped by
///   the projection). So d = base x and link 1 is 0.3 m long. Its yaw 3.1416 ≈ π about
///   local z, the axis, turns link 2's x to −d; its axis `0 0 1` is local z = −n, so joint 2
///   is reversed.
/// - Joint 3 sits at link 2's local (−0.25, 0, 0), 0.25 further along d: link 2 is 0.25 m
///   long. Its roll 3.1416 ≈ π about local x (= −d) turns z back to +n: axis `0 0 1` is
///   +n, not reversed, tilted from n by 3.1416 − π = 7.3e-6 rad, within the tolerance.
/// - Link 3's length is the option's 0.2 m.
///
/// Centroids: link 1's at local x 0.14122; link 2's at local x −0.11, i.e. 0.11 along d;
/// link 3's at local x −0.085, i.e. 0.085 along d. Their local y offsets (−2.1e-6, 4.6e-6,
/// 1.1e-5 m) are across the arm but within 1e-4 × 0.75 m, and are dropped; their local z
/// offsets are along the axis.
///
/// Inertias about n, n expressed in each inertial frame:
/// - link 1, inertial rpy 0: n = −z, so I = izz = 0.0087;
/// - link 2, inertial roll 0.5 about x: n = −(0, sin 0.5, cos 0.5), so
///   I = iyy sin²0.5 + izz cos²0.5 + 2 iyz sin 0.5 cos 0.5 with iyy = 0.0052, izz = 0.0049,
///   iyz = 0.00023;
/// - link 3, inertial roll π/2 about x and n = +z of the link: n = +y, so I = iyy = 0.0016.
///
/// The five-figure angles (1.5708 = π/2 − 3.7e-6, 3.1416 = π + 7.3e-6) move these values by
/// at most about 2e-9 relative (link 3's inertia: 2·iyz·7.3e-6 / iyy = 1.4e-9); hence 1e-8.
#[test]
fn a_cad_exporter_style_arm_reduces_to_the_hand_derived_values() {
    let chain = urdf::read_path(&data("cad_arm.urdf"), &cad_options()).expect("the arm imports");
    let (s, c) = 0.5_f64.sin_cos();
    let want = [
        // mass, inertia, length, centroid
        (0.61832, 0.0087, 0.3, 0.14122),
        (
            0.41207,
            0.0052 * s * s + 0.0049 * c * c + 2.0 * 0.00023 * s * c,
            0.25,
            0.11,
        ),
        (0.17735, 0.0016, 0.2, 0.085),
    ];
    assert_eq!(chain.links.len(), 3);
    for (i, (link, want)) in chain.links.iter().zip(want).enumerate() {
        params_close(&link.params, want, 1e-8, &format!("link {}", i + 1));
    }
    let reversed: Vec<bool> = chain.links.iter().map(|l| l.reversed).collect();
    assert_eq!(reversed, [false, true, false]);
    assert_eq!(chain.base, "base_link");
    assert_eq!(
        chain.links[0].kind,
        JointKind::Revolute {
            lower: -2.618,
            upper: 2.618
        }
    );
    assert_eq!(chain.tip, Tip::Length { unused_frame: None });
    let n = chain.normal;
    assert!((n[1] - 1.0).abs() < 1e-10 && n[0].abs() < 1e-10 && n[2].abs() < 1e-5);
}

/// The arm's file reads back through `geometry`, and its comments carry the joint limits,
/// the reversed joint and the length option. The arm moves in a vertical plane and its
/// centroids lie micrometres off the links' lines, so the file has `[environment]` and
/// `lateral_centroid`.
#[test]
fn the_cad_arm_file_is_a_geometry_file_with_its_provenance() {
    let chain = urdf::read_path(&data("cad_arm.urdf"), &cad_options()).unwrap();
    let toml = chain.to_geometry_toml();
    let v = Vehicle::from_toml_str(&toml, "cad_arm.toml").expect("a valid geometry file");
    assert_eq!(v.name, "cad_arm");
    assert_eq!(v.links.len(), 3);
    assert!(
        toml.contains("(revolute, limits -2.618 to 2.618 rad)"),
        "{toml}"
    );
    assert!(
        toml.contains("# joint 'joint_2' turns about -n: its angle here is minus its URDF angle")
    );
    assert!(toml.contains("length = 0.2   # given by --tip-length"));
    // The placeholders are scaled to this arm's length (0.75 m, see above): k = tail /
    // 48.48 in, the VCUUV's tail.
    let tail: f64 = v.links.iter().map(|l| l.length).sum();
    rel_close(tail, 0.75, 1e-8, "tail");
    let k = tail / (48.48 * 0.0254);
    rel_close(v.gait.body_length, 94.5 * 0.0254 * k, 1e-12, "body length");
    rel_close(v.gait.wavelength, 109.2 * 0.0254 * k, 1e-12, "wavelength");
    rel_close(v.gait.c2, 0.002 / 0.0254 / k, 1e-12, "c2");
    rel_close(
        *v.depth.x.last().unwrap(),
        tail,
        1e-12,
        "depth reaches the tip",
    );
    rel_close(
        *v.depth.s.last().unwrap(),
        21.5 * 0.0254 * k,
        1e-12,
        "fin span",
    );
}

// ---------------------------------------------------------------------------------------
// What is accepted beyond the plain chain.

/// A two-link rig with a tip frame; the refusals below edit one line of it.
const RIG: &str = r#"<robot name="rig">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <origin xyz="0 0 0"/>
    <parent link="base"/><child link="l1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <origin xyz="0.5 0 0"/>
    <parent link="l1"/><child link="l2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <origin xyz="0.3 0 0"/>
    <parent link="l2"/><child link="tip"/>
  </joint>
  <link name="tip"/>
</robot>
"#;

/// RIG with line `line` (1-based) having `from` replaced by `to` (which must occur there).
fn edit(line: usize, from: &str, to: &str) -> String {
    let mut lines: Vec<String> = RIG.lines().map(str::to_owned).collect();
    let l = &mut lines[line - 1];
    assert!(l.contains(from), "line {line} `{l}` has no `{from}`");
    *l = l.replacen(from, to, 1);
    lines.join("\n")
}

fn import(text: &str, options: &Options) -> Result<PlanarChain, import::ImportError> {
    urdf::read_str(text, "rig.urdf", options)
}

#[test]
fn the_rig_imports() {
    let chain = import(RIG, &Options::default()).unwrap();
    params_close(
        &chain.links[0].params,
        (2.0, 0.03, 0.5, 0.2),
        ROUNDING,
        "l1",
    );
    params_close(
        &chain.links[1].params,
        (1.0, 0.01, 0.3, 0.1),
        ROUNDING,
        "l2",
    );
}

/// Offsets along the common axis change no planar quantity: joint 2 raised 0.1 m along z
/// and link 2's centroid lowered 0.05 m give the same links.
#[test]
fn offsets_along_the_axis_are_projected_away() {
    let raised = edit(17, r#"xyz="0.5 0 0""#, r#"xyz="0.5 0 0.1""#);
    let raised = raised.replacen(
        r#"<origin xyz="0.1 0 0"/>"#,
        r#"<origin xyz="0.1 0 -0.05"/>"#,
        1,
    );
    let chain = import(&raised, &Options::default()).unwrap();
    params_close(
        &chain.links[0].params,
        (2.0, 0.03, 0.5, 0.2),
        ROUNDING,
        "l1",
    );
    params_close(
        &chain.links[1].params,
        (1.0, 0.01, 0.3, 0.1),
        ROUNDING,
        "l2",
    );
}

/// A reversed axis is accepted and reported; a tilt within the tolerance is accepted.
#[test]
fn anti_parallel_and_nearly_parallel_axes_are_accepted() {
    let reversed = import(&edit(19, r#""0 0 1""#, r#""0 0 -1""#), &Options::default()).unwrap();
    assert!(reversed.links[1].reversed);
    let tilted = edit(19, r#""0 0 1""#, r#""0 0.00005 1""#);
    assert!(import(&tilted, &Options::default()).is_ok());
    let strict = Options {
        tolerance: 1e-5,
        ..Options::default()
    };
    assert!(
        import(&tilted, &strict).is_err(),
        "5e-5 rad exceeds a 1e-5 tolerance"
    );
}

/// `--tip-length` replaces a tip frame, and the chain records the frame it replaced.
#[test]
fn a_tip_length_replaces_the_tip_frame() {
    let options = Options {
        tip_length: Some(0.4),
        ..Options::default()
    };
    let chain = import(RIG, &options).unwrap();
    rel_close(chain.links[1].params.length, 0.4, ROUNDING, "l2 length");
    assert_eq!(
        chain.tip,
        Tip::Length {
            unused_frame: Some("tip".into())
        }
    );
    assert!(
        chain
            .to_geometry_toml()
            .contains("(replacing the tip frame 'tip')")
    );
}

/// Fixed joints before joint 1 make up the base: a world link fixed to `base` moves nothing.
#[test]
fn fixed_joints_before_joint_1_belong_to_the_base() {
    let with_world = RIG.replacen(
        "  <link name=\"base\"/>\n",
        "  <link name=\"world\"/>\n  <joint name=\"w\" type=\"fixed\"><origin xyz=\"1 2 3\" rpy=\"0 0 1\"/><parent link=\"world\"/><child link=\"base\"/></joint>\n  <link name=\"base\"/>\n",
        1,
    );
    let chain = import(&with_world, &Options::default()).unwrap();
    assert_eq!(
        (chain.root.as_str(), chain.base.as_str()),
        ("world", "base")
    );
    params_close(
        &chain.links[0].params,
        (2.0, 0.03, 0.5, 0.2),
        ROUNDING,
        "l1",
    );
    params_close(
        &chain.links[1].params,
        (1.0, 0.01, 0.3, 0.1),
        ROUNDING,
        "l2",
    );
}

// ---------------------------------------------------------------------------------------
// Refusals: each one line, naming the file, the line, the element and the reason.

#[test]
fn refusals_name_the_element_and_the_reason() {
    let branch = RIG.replacen(
        "  <link name=\"tip\"/>\n",
        "  <link name=\"tip\"/>\n  <joint name=\"cam_joint\" type=\"fixed\"><parent link=\"l1\"/><child link=\"camera\"/></joint>\n  <link name=\"camera\"/>\n",
        1,
    );
    let no_inertial = RIG.replacen(
        r#"  <link name="l2">
    <inertial>
      <origin xyz="0.1 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.01"/>
    </inertial>
  </link>"#,
        r#"  <link name="l2">
  </link>"#,
        1,
    );
    let stray = RIG.replacen("</robot>", "  <link name=\"stray\"/>\n</robot>", 1);
    let mimic = edit(20, "<limit", r#"<mimic joint="j1"/><limit"#);
    let all_fixed = edit(3, "revolute", "fixed").replacen(
        r#"<joint name="j2" type="revolute">"#,
        r#"<joint name="j2" type="fixed">"#,
        1,
    );
    let loop_ = RIG.replacen(
        "</robot>",
        "  <link name=\"a\"/><link name=\"b\"/>\n  <joint name=\"ab\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\n  <joint name=\"ba\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>",
        1,
    );
    let tail = "; the geometry format needs a positive mass for every moving link";
    let cases: Vec<(&str, String, Options, String)> = vec![
        (
            "prismatic joint",
            edit(16, "revolute", "prismatic"),
            Options::default(),
            "rig.urdf:16: joint 'j2': is a prismatic joint; only revolute and continuous joints can be imported".into(),
        ),
        (
            "floating joint",
            edit(3, "revolute", "floating"),
            Options::default(),
            "rig.urdf:3: joint 'j1': is a floating joint; only revolute and continuous joints can be imported".into(),
        ),
        (
            "axes not parallel",
            edit(19, r#""0 0 1""#, r#""0 1 1""#),
            Options::default(),
            "rig.urdf:16: joint 'j2': turns about an axis 0.7854 rad from joint 'j1''s (tolerance 0.0001 rad); a planar chain needs parallel joint axes".into(),
        ),
        (
            "zero axis",
            edit(19, r#""0 0 1""#, r#""0 0 0""#),
            Options::default(),
            "rig.urdf:16: joint 'j2': has a zero axis vector".into(),
        ),
        (
            "branch",
            branch,
            Options::default(),
            "rig.urdf:9: link 'l1': has 2 child joints ('j2', 'cam_joint'); only a serial chain without branches can be imported".into(),
        ),
        (
            "missing inertial",
            no_inertial,
            Options::default(),
            format!("rig.urdf:22: link 'l2': has no mass: its <inertial> is missing or of mass 0, and the links fixed to it (1) add none{tail}"),
        ),
        (
            "zero mass",
            edit(25, r#""1""#, r#""0""#),
            Options::default(),
            format!("rig.urdf:22: link 'l2': has no mass: its <inertial> is missing or of mass 0, and the links fixed to it (1) add none{tail}"),
        ),
        (
            "negative mass",
            edit(25, r#""1""#, r#""-1""#),
            Options::default(),
            "rig.urdf:22: link 'l2': has mass -1 kg; a mass cannot be negative".into(),
        ),
        (
            "negative damping",
            edit(20, "<limit", r#"<dynamics damping="-0.1"/><limit"#),
            Options::default(),
            "rig.urdf:16: joint 'j2': has damping -0.1; joint damping and friction must be >= 0".into(),
        ),
        (
            "negative gravity",
            RIG.to_owned(),
            Options {
                gravity: -9.8,
                ..Options::default()
            },
            "rig.urdf: --gravity must be a finite number >= 0 m/s^2, got -9.8".into(),
        ),
        (
            "NaN mass",
            edit(25, r#""1""#, r#""nan""#),
            Options::default(),
            "rig.urdf:22: link 'l2': mass is not a finite number".into(),
        ),
        (
            "zero inertia about the axis",
            edit(26, r#"izz="0.01""#, r#"izz="0""#),
            Options::default(),
            "rig.urdf:22: link 'l2': has inertia 0 kg*m^2 about the joint axis through its centroid; it must be positive".into(),
        ),
        (
            "infinite joint origin",
            edit(17, r#""0.5 0 0""#, r#""inf 0 0""#),
            Options::default(),
            "rig.urdf:16: joint 'j2': origin xyz is not a finite number".into(),
        ),
        (
            "tip off the line",
            edit(30, r#""0.3 0 0""#, r#""0.3 0.02 0""#),
            Options::default(),
            "rig.urdf:29: joint 'tip_joint': lies 0.02 m off the line of the chain at zero joint angles (tolerance 8.007e-5 m); the geometry format needs the chain straight when every joint angle is zero".into(),
        ),
        (
            "chain folds back",
            edit(30, r#""0.3 0 0""#, r#""-0.3 0 0""#),
            Options::default(),
            "rig.urdf:29: joint 'tip_joint': is -0.3 m along the chain from joint 'j2', so link 'l2' would have no positive length".into(),
        ),
        (
            "mimic joint",
            mimic,
            Options::default(),
            "rig.urdf:16: joint 'j2': mimics joint 'j1'; every joint of the chain must move independently".into(),
        ),
        (
            "no moving joint",
            all_fixed,
            Options::default(),
            "rig.urdf:1: robot: has no revolute or continuous joint; there is no chain to import".into(),
        ),
        (
            "two roots",
            stray,
            Options::default(),
            "rig.urdf:1: robot: has 2 root links ('base', 'stray'); a serial chain has one".into(),
        ),
        (
            "a loop beside the chain",
            loop_,
            Options::default(),
            "rig.urdf:1: robot: links 'a', 'b' are not below the root link 'base' (their joints form a loop)".into(),
        ),
        (
            "undeclared link",
            edit(18, r#"<child link="l2"/>"#, r#"<child link="l9"/>"#),
            Options::default(),
            "rig.urdf:16: joint 'j2': names child link 'l9', which the file does not declare".into(),
        ),
        (
            "duplicate joint name",
            edit(16, r#"name="j2""#, r#"name="j1""#),
            Options::default(),
            "rig.urdf:3: joint 'j1': is declared twice; names must be unique".into(),
        ),
        (
            "negative tip length",
            RIG.to_owned(),
            Options {
                tip_length: Some(-1.0),
                ..Options::default()
            },
            "rig.urdf: --tip-length must be a positive finite number, got -1".into(),
        ),
    ];
    for (what, text, options, want) in cases {
        let err = import(&text, &options).expect_err(what);
        assert_eq!(err.to_string(), want, "{what}");
        assert_eq!(err.to_string().lines().count(), 1, "{what}");
    }
}

#[test]
fn text_that_is_not_urdf_is_refused_as_such() {
    let err = import("<robot name=\"r\"><link name=\"a\">", &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("rig.urdf: not a readable URDF: "),
        "{err}"
    );
    let err =
        urdf::read_path(Path::new("/nonexistent/robot.urdf"), &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("/nonexistent/robot.urdf: cannot read the file: "),
        "{err}"
    );
}

/// The CAD arm without a length for its last link: its shapes are meshes, which are not
/// read, so the length is a placeholder, twice link 3's centroid distance 0.085 m (see
/// above), marked in the file.
#[test]
fn a_cad_file_without_a_tip_gets_a_marked_placeholder() {
    let chain = urdf::read_path(&data("cad_arm.urdf"), &Options::default()).unwrap();
    assert_eq!(chain.tip, Tip::Placeholder);
    rel_close(
        chain.links[2].params.length,
        2.0 * 0.085,
        1e-8,
        "placeholder",
    );
    let toml = chain.to_geometry_toml();
    assert!(
        toml.contains("PLACEHOLDER: nothing in the URDF marks the tip"),
        "{toml}"
    );
    let table: toml::Table = toml.parse().unwrap();
    let links = table["links"].as_array().unwrap();
    assert_eq!(links[2]["length_placeholder"].as_bool(), Some(true));
    assert!(links[0].get("length_placeholder").is_none());
    assert!(links[1].get("length_placeholder").is_none());
}

/// The arm's limits: `<limit effort>` becomes `[actuators] torque_limit`, `<limit
/// velocity>` its `velocity_limit`; the joint's `<dynamics damping="0" friction="0"/>` adds
/// no key.
#[test]
#[allow(clippy::approx_constant)] // 3.1416 and 6.2832 are the file's five-figure values
fn the_cad_arm_limits_are_its_actuators() {
    let chain = urdf::read_path(&data("cad_arm.urdf"), &cad_options()).unwrap();
    let table: toml::Table = chain.to_geometry_toml().parse().unwrap();
    let actuators = &table["actuators"];
    let floats = |v: &toml::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_float().unwrap())
            .collect()
    };
    assert_eq!(floats(&actuators["torque_limit"]), [12.0, 8.0, 4.0]);
    assert_eq!(
        floats(&actuators["velocity_limit"]),
        [3.1416, 3.1416, 6.2832]
    );
    for link in table["links"].as_array().unwrap() {
        assert!(link.get("joint_damping").is_none() && link.get("joint_friction").is_none());
    }
}
