//! URDFs written as public planar-robot descriptions are written: a double pendulum in a
//! vertical plane (continuous joints about y, box and cylinder shapes, a massless `Tip`
//! frame, joint damping), a horizontal 2-DoF arm with axes along z, the same arm on a
//! pitched base, centroids off the links' lines and fixed links folded into their parent.
//! Every expected number is computed here by hand from the file's values (rotations,
//! parallel-axis theorem), and the written TOML is checked as TOML.

use import::urdf::{self, Options, STANDARD_GRAVITY};
use import::{PlanarChain, Tip};

/// Relative rounding of values the reduction reaches through a few rotations and
/// subtractions of exact decimals.
const ROUNDING: f64 = 1e-14;

#[track_caller]
fn close(got: f64, want: f64, what: &str) {
    let scale = want.abs().max(1e-300);
    assert!(
        (got - want).abs() <= ROUNDING * scale.max(1.0),
        "{what}: got {got}, want {want}"
    );
}

fn import(text: &str, options: &Options) -> PlanarChain {
    urdf::read_str(text, "robot.urdf", options).expect("the robot imports")
}

fn table(chain: &PlanarChain) -> toml::Table {
    chain
        .to_geometry_toml()
        .parse()
        .expect("the written file is TOML")
}

fn float(v: &toml::Value) -> f64 {
    v.as_float().expect("a float")
}

fn gravity_of(t: &toml::Table) -> Option<[f64; 2]> {
    let g = t.get("environment")?["gravity"].as_array()?;
    Some([float(&g[0]), float(&g[1])])
}

/// Inertia tensor of a solid box m, sides (a, b, c) along x, y, z, about its centre:
/// (m/12)(b² + c², a² + c², a² + b²).
fn box_inertia(m: f64, a: f64, b: f64, c: f64) -> [f64; 3] {
    [
        m / 12.0 * (b * b + c * c),
        m / 12.0 * (a * a + c * c),
        m / 12.0 * (a * a + b * b),
    ]
}

// ---------------------------------------------------------------------------------------
// A double pendulum hanging from a world-fixed base, as robot-description collections write
// it: joints about y, links down −z, shapes as boxes and cylinders, a `Tip` link with an
// all-zero <inertial>, <dynamics damping="0.05" friction="0"/>.

const L: f64 = 1.0;
const M1: f64 = 1.0;
const M2: f64 = 0.8;

fn double_pendulum() -> String {
    let i1 = box_inertia(M1, 0.05, 0.05, L);
    // A solid cylinder r = 0.025 along z: (m/12)(3r² + l²) about x and y.
    let r: f64 = 0.025;
    let i2 = M2 / 12.0 * (3.0 * r * r + L * L);
    format!(
        r#"<?xml version="1.0"?>
<robot name="double_pendulum">
  <link name="world"/>
  <joint name="base_weld" type="fixed">
    <parent link="world"/><child link="base_link"/>
    <origin xyz="0 0 2.5" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="10"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><box size="0.2 0.2 0.2"/></geometry></visual>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base_link"/><child link="upper_link"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="upper_link">
    <inertial><origin xyz="0 0 -0.5" rpy="0 0 0"/><mass value="{M1}"/>
      <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>
    <visual><origin xyz="0 0 -0.5"/><geometry><box size="0.05 0.05 1"/></geometry>
      <material name="blue"><color rgba="0 0 1 1"/></material></visual>
    <collision><origin xyz="0 0 -0.5"/><geometry><box size="0.05 0.05 1"/></geometry></collision>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="upper_link"/><child link="lower_link"/>
    <origin xyz="0 0.1 -1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.05" friction="0"/>
  </joint>
  <link name="lower_link">
    <inertial><origin xyz="0 0 -0.5" rpy="0 0 0"/><mass value="{M2}"/>
      <inertia ixx="{i2}" ixy="0" ixz="0" iyy="{i2}" iyz="0" izz="{}"/></inertial>
    <visual><origin xyz="0 0 -0.5"/><geometry><cylinder radius="0.025" length="1"/></geometry></visual>
    <collision><origin xyz="0 0 -0.5"/><geometry><cylinder radius="0.025" length="1"/></geometry></collision>
  </link>
  <joint name="tip_weld" type="fixed">
    <parent link="lower_link"/><child link="Tip"/>
    <origin xyz="0 0 -1" rpy="0 0 0"/>
  </joint>
  <link name="Tip">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
</robot>
"#,
        i1[0],
        i1[1],
        i1[2],
        M2 * r * r / 2.0,
    )
}

/// The joints turn about n = +y, the chain hangs along d = −z, so n × d = y × (−z) = −x.
/// World gravity (0, 0, −g) in the base frame is [g·d, g·(n × d)] = [+g, 0]: along the
/// chain, toward its tip. The links' inertias about n are their iyy; the massless `Tip`
/// only marks link 2's far end.
#[test]
fn the_double_pendulum_imports_with_gravity_along_the_chain() {
    let chain = import(&double_pendulum(), &Options::default());
    assert_eq!(chain.links.len(), 2);
    assert_eq!(
        chain.tip,
        Tip::Frame {
            joint: "tip_weld".into(),
            link: "Tip".into()
        }
    );
    let r: f64 = 0.025;
    let want = [
        (M1, box_inertia(M1, 0.05, 0.05, L)[1]),
        (M2, M2 / 12.0 * (3.0 * r * r + L * L)),
    ];
    for (link, (m, i)) in chain.links.iter().zip(want) {
        close(link.params.mass, m, "mass");
        close(link.params.inertia, i, "inertia");
        close(link.params.length, 1.0, "length");
        close(link.params.centroid, 0.5, "centroid");
        assert_eq!(link.lateral_centroid, 0.0);
        assert_eq!((link.damping, link.friction), (0.05, 0.0));
        assert!(!link.reversed);
    }
    assert_eq!(chain.gravity, [STANDARD_GRAVITY, 0.0]);

    let t = table(&chain);
    assert_eq!(gravity_of(&t), Some([9.80665, 0.0]));
    let links = t["links"].as_array().unwrap();
    for link in links {
        assert_eq!(float(&link["joint_damping"]), 0.05);
        assert!(
            link.get("joint_friction").is_none(),
            "friction 0 adds no key"
        );
        assert!(link.get("lateral_centroid").is_none());
        assert!(link.get("length_placeholder").is_none());
    }
    // Continuous joints without <limit>: no actuator ratings.
    assert!(t.get("actuators").is_none());
}

/// Twins: the same pendulum standing up (links along +z) has gravity against the chain,
/// [−g, 0]; `--gravity 0` writes no `[environment]`; `--gravity 1.62` scales it.
#[test]
fn gravity_follows_the_chain_and_the_option() {
    let up = double_pendulum()
        .replace(r#"xyz="0 0 -0.5""#, r#"xyz="0 0 0.5""#)
        .replace(r#"xyz="0 0.1 -1""#, r#"xyz="0 0.1 1""#)
        .replace(r#"xyz="0 0 -1""#, r#"xyz="0 0 1""#);
    let chain = import(&up, &Options::default());
    // n = y, d = +z: n × d = +x, so g·(n × d) = 0 and g·d = −g.
    assert_eq!(chain.gravity, [-STANDARD_GRAVITY, 0.0]);
    close(chain.links[1].params.centroid, 0.5, "centroid");

    let none = Options {
        gravity: 0.0,
        ..Options::default()
    };
    let t = table(&import(&double_pendulum(), &none));
    assert_eq!(gravity_of(&t), None);
    let moon = Options {
        gravity: 1.62,
        ..Options::default()
    };
    assert_eq!(import(&double_pendulum(), &moon).gravity, [1.62, 0.0]);
}

/// Without the `Tip` frame the last link's length is the furthest reach of its shapes
/// along the chain: a cylinder of length 1.1 centred 0.55 below the joint along its axis
/// (z, parallel to d) reaches 0.55 + 1.1/2 = 1.1 (its radius is across the chain); the
/// 1.0 m collision box reaches less. A sphere of radius 0.1 centred 1.05 below reaches 1.15.
#[test]
fn the_last_length_comes_from_the_shapes_when_no_frame_marks_it() {
    let without_tip = double_pendulum()
        .replace(
            r#"  <joint name="tip_weld" type="fixed">
    <parent link="lower_link"/><child link="Tip"/>
    <origin xyz="0 0 -1" rpy="0 0 0"/>
  </joint>
"#,
            "",
        )
        .replace(
            r#"<link name="Tip">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>"#,
            "",
        );
    let longer = without_tip.replacen(
        r#"<visual><origin xyz="0 0 -0.5"/><geometry><cylinder radius="0.025" length="1"/>"#,
        r#"<visual><origin xyz="0 0 -0.55"/><geometry><cylinder radius="0.025" length="1.1"/>"#,
        1,
    );
    assert_ne!(longer, without_tip);
    let chain = import(&longer, &Options::default());
    close(
        chain.links[1].params.length,
        1.1,
        "length from the cylinder",
    );
    assert_eq!(
        chain.tip,
        Tip::Shape {
            link: "lower_link".into(),
            shape: "visual cylinder".into()
        }
    );
    let text = chain.to_geometry_toml();
    assert!(
        text.contains("# to the far end of the visual cylinder of link 'lower_link'"),
        "{text}"
    );

    // The cylinder turned about x by π/2 lies across the chain: it reaches only its
    // radius beyond its centre, so the 1.0 m box wins.
    let across = without_tip.replacen(
        r#"<visual><origin xyz="0 0 -0.5"/><geometry><cylinder"#,
        r#"<visual><origin xyz="0 0 -0.5" rpy="1.5707963267948966 0 0"/><geometry><cylinder"#,
        1,
    );
    let chain = import(&across, &Options::default());
    close(chain.links[1].params.length, 1.0, "length from the box");

    let sphere = without_tip.replacen(
        r#"<collision><origin xyz="0 0 -0.5"/><geometry><cylinder radius="0.025" length="1"/></geometry></collision>"#,
        r#"<collision><origin xyz="0 0 -1.05"/><geometry><sphere radius="0.1"/></geometry></collision>"#,
        1,
    );
    let chain = import(&sphere, &Options::default());
    close(chain.links[1].params.length, 1.15, "length from the sphere");

    // Meshes only: the placeholder 2 × 0.5 m, marked in the file.
    let meshes = without_tip
        .replace(
            r#"<cylinder radius="0.025" length="1"/>"#,
            r#"<mesh filename="package://dp/lower.stl"/>"#,
        )
        .replace(
            r#"<box size="0.05 0.05 1"/>"#,
            r#"<mesh filename="package://dp/upper.stl"/>"#,
        );
    let chain = import(&meshes, &Options::default());
    assert_eq!(chain.tip, Tip::Placeholder);
    close(chain.links[1].params.length, 1.0, "placeholder");
    let t = table(&chain);
    let links = t["links"].as_array().unwrap();
    assert_eq!(links[1]["length_placeholder"].as_bool(), Some(true));
}

// ---------------------------------------------------------------------------------------
// A horizontal 2-DoF arm (axes along z, links along x), with effort and velocity limits.

fn arm(base_rpy: &str, axis: &str) -> String {
    format!(
        r#"<robot name="two_dof_arm">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="{base_rpy}"/>
    <axis xyz="{axis}"/>
    <limit lower="-3.14" upper="3.14" effort="5" velocity="2"/>
    <dynamics damping="0.01" friction="0.2"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.2 0.03 0.01"/><mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial>
    <visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.05 0.05"/></geometry></visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="{axis}"/>
    <limit lower="-3.14" upper="3.14" effort="3" velocity="4"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.7 0 0"/><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.04 0.04"/></geometry></visual>
  </link>
</robot>
"#
    )
}

/// Axes along z: the plane is horizontal, gravity is along −n and none of it lies in the
/// plane, so the file has no `[environment]`. Link 1's centroid (0.2, 0.03, 0.01) is 0.2
/// along the link and 0.03 across it toward n × d = z × x = +y (0.01 along n drops out);
/// link 2's centroid 0.7 lies beyond its 0.3 m length (the box's far end). The limits are
/// the actuators; the dynamics the joint keys.
#[test]
fn a_horizontal_arm_has_no_gravity_and_keeps_its_off_line_centroid() {
    let chain = import(&arm("0 0 0", "0 0 1"), &Options::default());
    assert_eq!(chain.gravity, [0.0, 0.0]);
    let l1 = &chain.links[0];
    close(l1.params.centroid, 0.2, "centroid 1");
    close(l1.lateral_centroid, 0.03, "lateral 1");
    close(l1.params.inertia, 0.02, "inertia 1");
    close(l1.params.length, 0.4, "length 1");
    let l2 = &chain.links[1];
    close(l2.params.centroid, 0.7, "centroid 2");
    close(l2.params.length, 0.3, "length 2 from the box");
    assert_eq!(l2.lateral_centroid, 0.0);

    let t = table(&chain);
    assert_eq!(gravity_of(&t), None);
    let text = chain.to_geometry_toml();
    assert!(text.contains("is along n: none in"), "{text}");
    let links = t["links"].as_array().unwrap();
    close(
        float(&links[0]["lateral_centroid"]),
        0.03,
        "written lateral",
    );
    close(float(&links[1]["centroid"]), 0.7, "written centroid");
    assert_eq!(float(&links[0]["joint_damping"]), 0.01);
    assert_eq!(float(&links[0]["joint_friction"]), 0.2);
    assert!(links[1].get("joint_damping").is_none());
    let list = |v: &toml::Value| -> Vec<f64> { v.as_array().unwrap().iter().map(float).collect() };
    assert_eq!(list(&t["actuators"]["torque_limit"]), [5.0, 3.0]);
    assert_eq!(list(&t["actuators"]["velocity_limit"]), [2.0, 4.0]);

    // A centroid behind the joint is kept too.
    let behind = arm("0 0 0", "0 0 1").replace(r#"xyz="0.7 0 0""#, r#"xyz="-0.1 0 0""#);
    close(
        import(&behind, &Options::default()).links[1]
            .params
            .centroid,
        -0.1,
        "centroid behind",
    );
}

/// The twin of the lateral offset: with both axes along −z the plane's normal is −z,
/// n × d = −y, and the same centroid is 0.03 across toward −(n × d): −0.03.
#[test]
fn a_flipped_axis_flips_the_lateral_centroid() {
    let chain = import(&arm("0 0 0", "0 0 -1"), &Options::default());
    close(chain.links[0].lateral_centroid, -0.03, "lateral");
    close(chain.links[0].params.centroid, 0.2, "centroid");
}

/// The arm on a base rolled by 0.3 rad about x: n = Rx(0.3) z = (0, −sin 0.3, cos 0.3),
/// d = x, n × d = Rx(0.3) y = (0, cos 0.3, sin 0.3). Gravity (0, 0, −g) gives
/// [0, −g sin 0.3]. With the axes flipped, n × d flips and so does the lateral gravity:
/// [0, +g sin 0.3]. Pitched by 0.3 about y instead: d = (cos 0.3, 0, −sin 0.3), so
/// g·d = g sin 0.3, and n × d = y, so [g sin 0.3, 0].
#[test]
fn a_pitched_base_turns_gravity_into_the_plane() {
    let g = STANDARD_GRAVITY;
    let s = 0.3_f64.sin();
    let rolled = import(&arm("0.3 0 0", "0 0 1"), &Options::default());
    close(rolled.gravity[0], 0.0, "rolled gx");
    close(rolled.gravity[1], -g * s, "rolled gy");
    let flipped = import(&arm("0.3 0 0", "0 0 -1"), &Options::default());
    close(flipped.gravity[1], g * s, "flipped gy");
    assert_eq!(flipped.gravity[0], 0.0);
    let pitched = import(&arm("0 0.3 0", "0 0 1"), &Options::default());
    close(pitched.gravity[0], g * s, "pitched gx");
    assert_eq!(pitched.gravity[1], 0.0);
    // The written file carries it.
    let t = table(&rolled);
    let [gx, gy] = gravity_of(&t).expect("[environment] gravity");
    assert_eq!(gx, 0.0);
    close(gy, -g * s, "written gy");
    // The links do not change with the base's attitude.
    close(rolled.links[0].lateral_centroid, 0.03, "lateral");
    close(rolled.links[1].params.centroid, 0.7, "centroid");
}

// ---------------------------------------------------------------------------------------
// Fixed links folded into the moving link they hang from.

/// A motor housing fixed to link 1 at its far end, with link 2 jointed to the housing,
/// and a payload fixed to link 2's tip. In the plane (x along the chain, y across):
/// - link 1: m = 1.5 at (0.2, 0.03), I = 0.02; housing (fixed at x = 0.4, its centroid
///   0.02 across): m = 0.6 at (0.4, 0.02), I = 0.0005. Together M = 2.1,
///   c = (1.5·(0.2, 0.03) + 0.6·(0.4, 0.02)) / 2.1, I = Σ I_k + m_k |r_k − c|².
/// - link 2 (joint at the housing's frame + 0.05 along x): m = 0.5 at 0.7, I = 0.01;
///   payload fixed at 0.3, its centroid 0.05 further: m = 0.2 at 0.35, I = 0.0002.
#[test]
fn fixed_links_fold_into_their_parent_by_the_parallel_axis_theorem() {
    let text = arm("0 0 0", "0 0 1")
        .replace(
            r#"  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.4 0 0"/>"#,
            r#"  <joint name="housing_weld" type="fixed">
    <parent link="link1"/><child link="housing"/>
    <origin xyz="0.4 0 0"/>
  </joint>
  <link name="housing">
    <inertial><origin xyz="0 0.02 0"/><mass value="0.6"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0005"/></inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="housing"/><child link="link2"/>
    <origin xyz="0.05 0 0"/>"#,
        )
        .replace(
            "</robot>",
            r#"  <joint name="payload_weld" type="fixed">
    <parent link="link2"/><child link="payload"/>
    <origin xyz="0.3 0 0"/>
  </joint>
  <link name="payload">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0002"/></inertial>
  </link>
</robot>"#,
        );
    let chain = import(&text, &Options::default());
    assert_eq!(chain.links.len(), 2);

    let fold = |parts: &[(f64, [f64; 2], f64)]| {
        let m: f64 = parts.iter().map(|p| p.0).sum();
        let cx = parts.iter().map(|p| p.0 * p.1[0]).sum::<f64>() / m;
        let cy = parts.iter().map(|p| p.0 * p.1[1]).sum::<f64>() / m;
        let i: f64 = parts
            .iter()
            .map(|p| p.2 + p.0 * ((p.1[0] - cx).powi(2) + (p.1[1] - cy).powi(2)))
            .sum();
        (m, cx, cy, i)
    };
    let (m1, c1, y1, i1) = fold(&[(1.5, [0.2, 0.03], 0.02), (0.6, [0.4, 0.02], 0.0005)]);
    let (m2, c2, y2, i2) = fold(&[(0.5, [0.7, 0.0], 0.01), (0.2, [0.35, 0.0], 0.0002)]);
    let l1 = &chain.links[0];
    close(l1.params.mass, m1, "mass 1");
    close(l1.params.centroid, c1, "centroid 1");
    close(l1.lateral_centroid, y1, "lateral 1");
    close(l1.params.inertia, i1, "inertia 1");
    close(l1.params.length, 0.45, "length 1");
    assert_eq!(l1.folded, ["housing"]);
    let l2 = &chain.links[1];
    close(l2.params.mass, m2, "mass 2");
    close(l2.params.centroid, c2, "centroid 2");
    assert_eq!(y2, 0.0);
    assert_eq!(l2.lateral_centroid, 0.0);
    close(l2.params.inertia, i2, "inertia 2");
    assert_eq!(l2.folded, ["payload"]);
    // The payload has mass, so it marks no tip: link 2's length is its box's reach.
    close(l2.params.length, 0.3, "length 2");
    assert!(matches!(chain.tip, Tip::Shape { .. }));
    // Twin: the same numbers without the parallel-axis terms are not what was read.
    assert!((l1.params.inertia - (0.02 + 0.0005)).abs() > 1e-3);
    let written = chain.to_geometry_toml();
    assert!(
        written.contains("folded in (parallel-axis theorem): 'housing'"),
        "{written}"
    );
}

/// A massless moving link cannot be written (the format needs mass > 0 per link): it is
/// refused naming the link, unless a fixed link gives it mass.
#[test]
fn a_massless_moving_link_is_refused_unless_a_fixed_child_gives_it_mass() {
    let massless =
        arm("0 0 0", "0 0 1").replacen(r#"<mass value="0.5"/>"#, r#"<mass value="0"/>"#, 1);
    let err = urdf::read_str(&massless, "robot.urdf", &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("robot.urdf:21: link 'link2': has no mass"),
        "{err}"
    );
    let carried = massless.replace(
        "</robot>",
        r#"  <joint name="payload_weld" type="fixed">
    <parent link="link2"/><child link="payload"/><origin xyz="0.3 0 0"/>
  </joint>
  <link name="payload">
    <inertial><mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.0002"/></inertial>
  </link>
</robot>"#,
    );
    let chain = import(&carried, &Options::default());
    close(chain.links[1].params.mass, 0.2, "mass");
    // Link 2's own inertia (0.01 about its centroid at 0.7) moves to the payload's
    // centroid at 0.3 with zero mass: no parallel-axis term, I = 0.01 + 0.0002.
    close(chain.links[1].params.inertia, 0.0102, "inertia");
    close(chain.links[1].params.centroid, 0.3, "centroid");
}

/// A genuinely non-planar arm is still refused, naming the joint.
#[test]
fn a_non_planar_arm_is_refused_naming_the_joint() {
    let text = arm("0 0 0", "0 0 1").replacen(
        r#"<origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/>"#,
        r#"<origin xyz="0.4 0 0"/>
    <axis xyz="0 1 0"/>"#,
        1,
    );
    let err = urdf::read_str(&text, "robot.urdf", &Options::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("joint 'joint2': turns about an axis 1.571 rad"),
        "{err}"
    );
}
