//! URDF → planar chain: parsing by `urdf_rs`, then the tree check and the planar
//! reduction described in the crate documentation ([`crate`]).

use std::collections::{HashMap, HashSet};
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use urdf_rs::{Joint, JointType, Link, Robot};

use crate::error::{Element, ImportError, Problem};
use crate::locate::Index;
use crate::planar::{JointKind, PlanarChain, PlanarLink, Tip};

/// The default relative tolerance of the reduction: 1e-4, in rad for the angle between
/// joint axes and as a fraction of the chain's length for offsets off its line. CAD
/// exporters commonly print five significant figures (`rpy="1.5708 0 0"` is π/2 to
/// 3.7e-6 rad), which this accepts; a real tilt or offset of 0.01 % is refused.
pub const DEFAULT_TOLERANCE: f64 = 1e-4;

/// Choices of an import that the description cannot make.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The last link's length, m, when no fixed tip frame marks its far end. It replaces
    /// the tip frame when both are present.
    pub tip_length: Option<f64>,
    /// Relative tolerance of the reduction (see [`DEFAULT_TOLERANCE`]), > 0.
    pub tolerance: f64,
    /// The magnitude of the world's gravity, m/s² (≥ 0), pointing along the root frame's
    /// −z, the convention of URDF tools (a URDF states no gravity; Pinocchio's default is
    /// (0, 0, −9.81)). Default [`STANDARD_GRAVITY`]; 0 for a robot without gravity.
    pub gravity: f64,
}

/// Standard gravity, m/s² (CGPM 1901), the default magnitude of [`Options::gravity`].
pub const STANDARD_GRAVITY: f64 = 9.806_65;

impl Default for Options {
    fn default() -> Options {
        Options {
            tip_length: None,
            tolerance: DEFAULT_TOLERANCE,
            gravity: STANDARD_GRAVITY,
        }
    }
}

/// Reads a URDF file and reduces it to a planar chain, as [`read_str`] with the path as
/// the source name.
///
/// # Errors
/// [`Problem::Unreadable`] if the file cannot be read as UTF-8 text, otherwise as
/// [`read_str`].
pub fn read_path(path: &Path, options: &Options) -> Result<PlanarChain, ImportError> {
    let source_name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(text) => read_str(&text, &source_name, options),
        Err(io) => Err(ImportError {
            source_name,
            line: None,
            element: None,
            problem: Box::new(Problem::Unreadable(io)),
        }),
    }
}

/// Parses URDF text and reduces it to a planar chain. `source_name` names the text in
/// errors and in the written file (typically its path).
///
/// # Errors
/// The first problem found, naming the link or joint and its line: text that is not URDF;
/// a tree that is not one serial chain; a joint that is not revolute or continuous, mimics
/// another or has damping or friction; axes that are not parallel; a chain that is not
/// straight at zero angles; a moving link without positive mass and inertia or with its
/// centroid off its axis; a last link whose far end is unknown.
///
/// # Examples
/// ```
/// let urdf = r#"<robot name="pendulum">
///   <link name="base"/>
///   <joint name="hinge" type="continuous">
///     <parent link="base"/><child link="rod"/><axis xyz="0 0 1"/>
///   </joint>
///   <link name="rod">
///     <inertial>
///       <origin xyz="0.25 0 0"/><mass value="2"/>
///       <inertia ixx="0" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/>
///     </inertial>
///   </link>
/// </robot>"#;
/// let options = import::urdf::Options { tip_length: Some(0.5), ..Default::default() };
/// let chain = import::urdf::read_str(urdf, "pendulum.urdf", &options)?;
/// let rod = &chain.links[0].params;
/// assert_eq!((rod.mass, rod.inertia, rod.length, rod.centroid), (2.0, 0.04, 0.5, 0.25));
/// # Ok::<(), import::ImportError>(())
/// ```
pub fn read_str(
    text: &str,
    source_name: &str,
    options: &Options,
) -> Result<PlanarChain, ImportError> {
    let whole = |problem| ImportError {
        source_name: source_name.to_owned(),
        line: None,
        element: None,
        problem: Box::new(problem),
    };
    for (option, value) in [
        ("--tolerance", Some(options.tolerance)),
        ("--tip-length", options.tip_length),
    ] {
        if let Some(value) = value.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(whole(Problem::InvalidOption { option, value }));
        }
    }
    if !(options.gravity.is_finite() && options.gravity >= 0.0) {
        return Err(whole(Problem::InvalidGravity(options.gravity)));
    }
    let robot =
        urdf_rs::read_from_string(text).map_err(|e| whole(Problem::Parse(e.to_string())))?;
    let index = Index::new(text).map_err(|e| whole(Problem::Parse(e)))?;
    let ctx = Context { source_name, index };
    let walk = ctx.walk(&robot)?;
    ctx.reduce(&robot, &walk, options)
}

/// Builds errors located at the element they are about.
struct Context<'a> {
    source_name: &'a str,
    index: Index,
}

/// A moving joint and the link it moves, with that link's frame at zero joint angles
/// (in the root frame), and the links fixed to it that move with it.
struct Moving<'r> {
    joint: &'r Joint,
    link: &'r Link,
    frame: Isometry3<f64>,
    /// The links after this joint held by fixed joints, with their frames (root frame).
    fixed: Vec<(&'r Link, Isometry3<f64>)>,
}

/// The fixed joint and frame link that mark the last link's far end.
struct TipFrame<'r> {
    joint: &'r Joint,
    link: &'r Link,
    frame: Isometry3<f64>,
}

/// The chain found by walking the tree from its root.
struct Walk<'r> {
    root: &'r Link,
    /// The link joint 1 is mounted on.
    base: &'r Link,
    moving: Vec<Moving<'r>>,
    tip: Option<TipFrame<'r>>,
}

/// The mass data of one moving link (with its fixed children), reduced to the plane.
#[derive(Clone, Copy)]
struct Mass {
    mass: f64,
    /// Inertia about the normal through the centroid, kg·m².
    inertia: f64,
    /// The centroid, root frame.
    centroid: Point3<f64>,
}

impl Context<'_> {
    fn error(&self, element: Element, problem: Problem) -> ImportError {
        let line = match &element {
            Element::Link(name) => self.index.link_line(name),
            Element::Joint(name) => self.index.joint_line(name),
            Element::Robot => self.index.robot_line(),
        };
        ImportError {
            source_name: self.source_name.to_owned(),
            line,
            element: Some(element),
            problem: Box::new(problem),
        }
    }

    fn at_link(&self, link: &str, problem: Problem) -> ImportError {
        self.error(Element::Link(link.to_owned()), problem)
    }

    fn at_joint(&self, joint: &str, problem: Problem) -> ImportError {
        self.error(Element::Joint(joint.to_owned()), problem)
    }

    /// Checks that the links and joints form one tree and walks it from the root: fixed
    /// joints up to the first moving joint (their links are the fixed base), then moving
    /// joints, each link possibly followed by fixed joints to links that move with it. A
    /// massless link at the end, fixed to the last moving link, is the tip frame.
    fn walk<'r>(&self, robot: &'r Robot) -> Result<Walk<'r>, ImportError> {
        let mut links: HashMap<&str, &Link> = HashMap::new();
        for link in &robot.links {
            if links.insert(link.name.as_str(), link).is_some() {
                return Err(self.at_link(&link.name, Problem::DuplicateName));
            }
        }
        let mut joint_names = HashSet::new();
        let mut parent_of: HashMap<&str, &Joint> = HashMap::new();
        let mut children: HashMap<&str, Vec<&Joint>> = HashMap::new();
        for joint in &robot.joints {
            if !joint_names.insert(joint.name.as_str()) {
                return Err(self.at_joint(&joint.name, Problem::DuplicateName));
            }
            for (role, link) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !links.contains_key(link.as_str()) {
                    let problem = Problem::UnknownLink {
                        role,
                        link: link.clone(),
                    };
                    return Err(self.at_joint(&joint.name, problem));
                }
            }
            if let Some(first) = parent_of.insert(joint.child.link.as_str(), joint) {
                let problem = Problem::TwoParents {
                    first: first.name.clone(),
                    second: joint.name.clone(),
                };
                return Err(self.at_link(&joint.child.link, problem));
            }
            children
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        let roots: Vec<&Link> = robot
            .links
            .iter()
            .filter(|l| !parent_of.contains_key(l.name.as_str()))
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => return Err(self.error(Element::Robot, Problem::NoRoot)),
            several => {
                let names = several.iter().map(|l| l.name.clone()).collect();
                return Err(self.error(Element::Robot, Problem::SeveralRoots(names)));
            }
        };

        let mut walk = Walk {
            root,
            base: root,
            moving: Vec::new(),
            tip: None,
        };
        let mut link = root;
        let mut frame = Isometry3::identity();
        let mut visited = HashSet::from([root.name.as_str()]);
        // The last link, when a fixed joint after the last moving joint reached it.
        let mut last_fixed: Option<TipFrame<'r>> = None;
        loop {
            let joint = match children.get(link.name.as_str()).map(Vec::as_slice) {
                None | Some([]) => break,
                Some([joint]) => *joint,
                Some(several) => {
                    let names = several.iter().map(|j| j.name.clone()).collect();
                    return Err(self.at_link(&link.name, Problem::Branch(names)));
                }
            };
            let child = links[joint.child.link.as_str()];
            let origin = self.origin(joint)?;
            let child_frame = frame * origin;
            visited.insert(child.name.as_str());
            match joint.joint_type {
                JointType::Fixed if walk.moving.is_empty() => walk.base = child,
                JointType::Fixed => {
                    if let Some(last) = walk.moving.last_mut() {
                        last.fixed.push((child, child_frame));
                    }
                    last_fixed = Some(TipFrame {
                        joint,
                        link: child,
                        frame: child_frame,
                    });
                }
                JointType::Revolute | JointType::Continuous => {
                    self.check_moving(joint)?;
                    walk.moving.push(Moving {
                        joint,
                        link: child,
                        frame: child_frame,
                        fixed: Vec::new(),
                    });
                    last_fixed = None;
                }
                ref other => {
                    let kind = match other {
                        JointType::Prismatic => "prismatic",
                        JointType::Floating => "floating",
                        JointType::Planar => "planar",
                        _ => "spherical",
                    };
                    return Err(self.at_joint(&joint.name, Problem::UnsupportedJoint(kind)));
                }
            }
            link = child;
            frame = child_frame;
        }
        if visited.len() < robot.links.len() {
            // One root, one parent per other link, and yet not every link is below the
            // root: the others hang in a loop of joints.
            let detached = robot
                .links
                .iter()
                .filter(|l| !visited.contains(l.name.as_str()))
                .map(|l| l.name.clone())
                .collect();
            let problem = Problem::Detached {
                root: root.name.clone(),
                links: detached,
            };
            return Err(self.error(Element::Robot, problem));
        }
        if walk.moving.is_empty() {
            return Err(self.error(Element::Robot, Problem::NoJoints));
        }
        // A massless end link only marks the tip (its mass data, if any, are zero).
        walk.tip = last_fixed.filter(|t| {
            !self.index.has_inertial(&t.link.name) || t.link.inertial.mass.value == 0.0
        });
        Ok(walk)
    }

    /// Refuses what a moving joint may declare but the geometry format cannot hold: a
    /// mimic, negative or non-finite damping or friction, non-finite limits.
    fn check_moving(&self, joint: &Joint) -> Result<(), ImportError> {
        if let Some(mimic) = &joint.mimic {
            return Err(self.at_joint(&joint.name, Problem::Mimic(mimic.joint.clone())));
        }
        if let Some(d) = &joint.dynamics {
            for (what, value) in [("damping", d.damping), ("friction", d.friction)] {
                if !value.is_finite() {
                    return Err(self.at_joint(&joint.name, Problem::NotFinite(what)));
                }
                if value < 0.0 {
                    let problem = Problem::NegativeJointDynamics { what, value };
                    return Err(self.at_joint(&joint.name, problem));
                }
            }
        }
        let limit = &joint.limit;
        for (what, value) in [
            ("limit effort", limit.effort),
            ("limit velocity", limit.velocity),
        ] {
            if !value.is_finite() {
                return Err(self.at_joint(&joint.name, Problem::NotFinite(what)));
            }
        }
        Ok(())
    }

    /// A joint's `<origin>` as a rigid transform, [`rigid`].
    fn origin(&self, joint: &Joint) -> Result<Isometry3<f64>, ImportError> {
        let (xyz, rpy) = (*joint.origin.xyz, *joint.origin.rpy);
        if !xyz.iter().all(|v| v.is_finite()) {
            return Err(self.at_joint(&joint.name, Problem::NotFinite("origin xyz")));
        }
        if !rpy.iter().all(|v| v.is_finite()) {
            return Err(self.at_joint(&joint.name, Problem::NotFinite("origin rpy")));
        }
        Ok(rigid(xyz, rpy))
    }

    /// A moving joint's axis as a unit vector in the root frame.
    fn axis(&self, m: &Moving<'_>) -> Result<Vector3<f64>, ImportError> {
        let a = Vector3::from(*m.joint.axis.xyz);
        if !a.iter().all(|v| v.is_finite()) {
            return Err(self.at_joint(&m.joint.name, Problem::NotFinite("axis")));
        }
        let norm = a.norm();
        if norm == 0.0 {
            return Err(self.at_joint(&m.joint.name, Problem::ZeroAxis));
        }
        Ok(m.frame.rotation * (a / norm))
    }

    /// The mass, centroid and inertia about `normal` through the centroid of one link's
    /// `<inertial>` (zero when it has none, as URDF reads it), its frame `frame`.
    fn part(
        &self,
        link: &Link,
        frame: &Isometry3<f64>,
        normal: &Vector3<f64>,
    ) -> Result<Mass, ImportError> {
        let name = link.name.as_str();
        let inertial = &link.inertial;
        let [x, y, z] = *inertial.origin.xyz;
        let rpy = *inertial.origin.rpy;
        if ![x, y, z].iter().chain(&rpy).all(|v| v.is_finite()) {
            return Err(self.at_link(name, Problem::NotFinite("inertial origin")));
        }
        let mass = inertial.mass.value;
        if !mass.is_finite() {
            return Err(self.at_link(name, Problem::NotFinite("mass")));
        }
        if mass < 0.0 {
            return Err(self.at_link(name, Problem::NegativeMass(mass)));
        }
        let i = &inertial.inertia;
        #[rustfmt::skip]
        let tensor = Matrix3::new(
            i.ixx, i.ixy, i.ixz,
            i.ixy, i.iyy, i.iyz,
            i.ixz, i.iyz, i.izz,
        );
        if !tensor.iter().all(|v| v.is_finite()) {
            return Err(self.at_link(name, Problem::NotFinite("inertia")));
        }
        // The tensor is given in the inertial frame, rotated by the inertial rpy from the
        // link frame; the normal in that frame is R⁻¹ n, and the moment about it nᵀ I n.
        let rotation = frame.rotation * rigid([0.0; 3], rpy).rotation;
        let n = rotation.inverse() * normal;
        let inertia = n.dot(&(tensor * n));
        if inertia < 0.0 {
            return Err(self.at_link(name, Problem::NegativeInertia(inertia)));
        }
        Ok(Mass {
            mass,
            inertia,
            centroid: frame * Point3::new(x, y, z),
        })
    }

    /// A moving link's mass, centroid and inertia about `normal` through the centroid,
    /// with the links fixed to it folded in: masses add, the centroid is the mass-weighted
    /// mean, and each part's inertia is moved to the common centroid by the parallel-axis
    /// theorem, I = Σ (I_k + m_k |r_k|²), r_k the in-plane offset of part k's centroid.
    fn mass(&self, m: &Moving<'_>, normal: &Vector3<f64>) -> Result<Mass, ImportError> {
        let mut parts = vec![self.part(m.link, &m.frame, normal)?];
        for (link, frame) in &m.fixed {
            parts.push(self.part(link, frame, normal)?);
        }
        // Massless frames add nothing; a link alone keeps its own numbers exactly.
        parts.retain(|p| p.mass > 0.0 || p.inertia > 0.0);
        if let [only] = parts.as_slice()
            && only.mass > 0.0
            && only.inertia > 0.0
        {
            return Ok(*only);
        }
        let total: f64 = parts.iter().map(|p| p.mass).sum();
        if total <= 0.0 {
            let problem = Problem::NoMass {
                folded: m.fixed.len(),
            };
            return Err(self.at_link(&m.link.name, problem));
        }
        let centroid = Point3::from(
            parts
                .iter()
                .map(|p| p.centroid.coords * p.mass)
                .sum::<Vector3<f64>>()
                / total,
        );
        let inertia: f64 = parts
            .iter()
            .map(|p| {
                let r = p.centroid - centroid;
                let r = r - normal * r.dot(normal);
                p.inertia + p.mass * r.norm_squared()
            })
            .sum();
        if inertia <= 0.0 {
            return Err(self.at_link(&m.link.name, Problem::NotPositiveInertia(inertia)));
        }
        Ok(Mass {
            mass: total,
            inertia,
            centroid,
        })
    }

    /// The planar reduction: parallel axes, a straight chain at zero angles, lengths and
    /// centroids along it, inertias about the normal.
    fn reduce(
        &self,
        robot: &Robot,
        walk: &Walk<'_>,
        options: &Options,
    ) -> Result<PlanarChain, ImportError> {
        let tol = options.tolerance;
        let moving = &walk.moving;
        let first = &moving[0];

        // 1. The normal is joint 1's axis; every other axis is parallel or anti-parallel.
        let (normal, reversed) = self.axes(moving, tol)?;

        // 2. Mass, centroid and inertia of every moving link.
        let masses = moving
            .iter()
            .map(|m| self.mass(m, &normal))
            .collect::<Result<Vec<_>, _>>()?;

        // 3. Points in the plane through joint 1, relative to it.
        let plane = Plane {
            joint1: Point3::from(first.frame.translation.vector),
            normal,
        };
        let joints: Vec<Vector3<f64>> = moving
            .iter()
            .map(|m| plane.project(&Point3::from(m.frame.translation.vector)))
            .collect();
        let tip_frame = match (&walk.tip, options.tip_length) {
            (Some(tip), None) => Some((
                tip,
                plane.project(&Point3::from(tip.frame.translation.vector)),
            )),
            _ => None,
        };
        let last = moving.len() - 1;

        // 4. The chain's line: from joint 1 towards joint 2 (or the tip frame, or the
        //    centroid of a single link whose tip is not a frame).
        let toward = if moving.len() > 1 {
            Some((joints[1], moving[1].joint.name.as_str()))
        } else {
            tip_frame
                .as_ref()
                .map(|(tip, p)| (*p, tip.joint.name.as_str()))
        };
        let direction = self.direction(first, toward, &plane.project(&masses[0].centroid))?;
        // The in-plane axis 90° counter-clockwise from the chain about the normal.
        let across_axis = normal.cross(&direction);

        // 5. The last link's length when no tip frame or option gives it: the furthest
        //    reach of its shapes along the chain, else a placeholder.
        let end = plane.joint1.coords + joints[last];
        let centroid = along(&plane.project(&masses[last].centroid), &direction)
            - along(&joints[last], &direction);
        let (tip, last_length) =
            self.last_tip(walk, options, &end, centroid, &joints, &direction)?;

        // 6. The chain's length in the plane (path length), the scale of the offsets.
        let mut scale: f64 = joints.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        scale += match (&tip_frame, last_length) {
            (Some((_, point)), _) => (point - joints[last]).norm(),
            (None, Some(length)) => length,
            (None, None) => 0.0,
        };

        // 7. Joints and the tip frame on the line, each beyond the one before: the
        //    lengths. A tip given as a length is the last link's length.
        let distal = |i: usize| {
            if i < last {
                Some((moving[i + 1].joint.name.as_str(), joints[i + 1]))
            } else {
                tip_frame
                    .as_ref()
                    .map(|(tip, p)| (tip.joint.name.as_str(), *p))
            }
        };
        let distal: Vec<_> = (0..moving.len()).map(distal).collect();
        let lengths = self.lengths(
            moving,
            &joints,
            &distal,
            &direction,
            tol * scale,
            last_length,
        )?;

        // 8. Centroids along and across their link's line, anywhere in the plane.
        let links = moving
            .iter()
            .zip(&masses)
            .enumerate()
            .map(|(i, (m, mass))| {
                let c = plane.project(&mass.centroid) - joints[i];
                let (centroid, lateral) = centroid_on_line(&c, &direction, &across_axis, scale);
                planar_link(m, mass, reversed[i], lengths[i], centroid, lateral)
            })
            .collect();

        // 9. The world's gravity, along the root frame's −z, in the base frame.
        let gravity = gravity_in_plane(options.gravity, &direction, &across_axis);

        Ok(PlanarChain {
            source_name: self.source_name.to_owned(),
            name: robot.name.clone(),
            root: walk.root.name.clone(),
            base: walk.base.name.clone(),
            normal: normal.into(),
            direction: direction.into(),
            tip,
            tolerance: tol,
            links,
            gravity_magnitude: options.gravity,
            gravity,
        })
    }

    /// The plane's normal, joint 1's axis, and for each moving joint whether its axis is
    /// anti-parallel to it (joint 1's is not); refuses an axis more than `tol` rad from
    /// parallel.
    fn axes(
        &self,
        moving: &[Moving<'_>],
        tol: f64,
    ) -> Result<(Vector3<f64>, Vec<bool>), ImportError> {
        let first = &moving[0];
        let normal = self.axis(first)?;
        let mut reversed = vec![false];
        for m in &moving[1..] {
            let a = self.axis(m)?;
            let cos = a.dot(&normal);
            let angle = a.cross(&normal).norm().atan2(cos.abs());
            if angle > tol {
                let problem = Problem::NotParallel {
                    reference: first.joint.name.clone(),
                    angle,
                    tolerance: tol,
                };
                return Err(self.at_joint(&m.joint.name, problem));
            }
            reversed.push(cos < 0.0);
        }
        Ok((normal, reversed))
    }

    /// The unit direction of the chain's line in the plane, from joint 1 towards `toward`
    /// (a point relative to joint 1 and the joint that marks it), or, without one, towards
    /// the first link's `centroid` (relative to joint 1, in the plane).
    fn direction(
        &self,
        first: &Moving<'_>,
        toward: Option<(Vector3<f64>, &str)>,
        centroid: &Vector3<f64>,
    ) -> Result<Vector3<f64>, ImportError> {
        match toward {
            Some((point, joint)) if point.norm() == 0.0 => {
                let problem = Problem::NotBeyond {
                    previous: first.joint.name.clone(),
                    link: first.link.name.clone(),
                    distance: 0.0,
                };
                Err(self.at_joint(joint, problem))
            }
            Some((point, _)) => Ok(point.normalize()),
            None => {
                if centroid.norm() == 0.0 {
                    return Err(self.at_link(&first.link.name, Problem::NoDirection));
                }
                Ok(centroid.normalize())
            }
        }
    }

    /// What marks the last link's far end, and its length (m) when no tip frame does: the
    /// tip frame, `--tip-length`, the furthest reach of the shapes of the last link beyond
    /// its joint at `end` (root frame) along `direction`, or else a placeholder length from
    /// its centroid's distance `centroid` (m) beyond its joint or the other links' lengths
    /// (`joints`: the joints relative to joint 1, in the plane).
    fn last_tip(
        &self,
        walk: &Walk<'_>,
        options: &Options,
        end: &Vector3<f64>,
        centroid: f64,
        joints: &[Vector3<f64>],
        direction: &Vector3<f64>,
    ) -> Result<(Tip, Option<f64>), ImportError> {
        let last = &walk.moving[walk.moving.len() - 1];
        let mut tip = match (&walk.tip, options.tip_length) {
            (Some(tip), None) => Tip::Frame {
                joint: tip.joint.name.clone(),
                link: tip.link.name.clone(),
            },
            (unused, Some(_)) => Tip::Length {
                unused_frame: unused.as_ref().map(|t| t.link.name.clone()),
            },
            (None, None) => Tip::Placeholder,
        };
        let mut last_length = options.tip_length;
        if tip == Tip::Placeholder
            && let Some((distance, link, shape)) = self.farthest_shape(last, end, direction)?
            && distance > 0.0
        {
            last_length = Some(distance);
            tip = Tip::Shape { link, shape };
        }
        if tip == Tip::Placeholder {
            last_length = Some(self.placeholder_length(last, centroid, joints, direction)?);
        }
        Ok((tip, last_length))
    }

    /// The furthest reach along `direction` of the `<visual>` and `<collision>` shapes of
    /// the last link `end` and the links fixed to it, as the distance (m) beyond the last
    /// joint at `joint` (root frame), with the link and shape that reach it; `None` when
    /// no shape has a reach (meshes only, or no shapes).
    fn farthest_shape(
        &self,
        end: &Moving<'_>,
        joint: &Vector3<f64>,
        direction: &Vector3<f64>,
    ) -> Result<Option<(f64, String, String)>, ImportError> {
        let bodies = std::iter::once((end.link, end.frame)).chain(end.fixed.iter().copied());
        let mut best: Option<(f64, String, String)> = None;
        for (link, frame) in bodies {
            let shapes = link
                .visual
                .iter()
                .map(|v| ("visual", &v.origin, &v.geometry))
                .chain(
                    link.collision
                        .iter()
                        .map(|c| ("collision", &c.origin, &c.geometry)),
                );
            for (element, origin, shape) in shapes {
                let (xyz, rpy) = (*origin.xyz, *origin.rpy);
                if !xyz.iter().chain(&rpy).all(|v| v.is_finite()) {
                    return Err(self.at_link(&link.name, Problem::NotFinite("shape origin")));
                }
                let placed = frame * rigid(xyz, rpy);
                let Some((reach, kind)) = reach(shape, &placed, direction) else {
                    continue;
                };
                let distance = reach - joint.dot(direction);
                if !distance.is_finite() {
                    return Err(self.at_link(&link.name, Problem::NotFinite("shape size")));
                }
                if best.as_ref().is_none_or(|b| distance > b.0) {
                    best = Some((distance, link.name.clone(), format!("{element} {kind}")));
                }
            }
        }
        Ok(best)
    }

    /// The placeholder length (m) of the last link `end` when nothing marks its tip: twice
    /// its centroid's distance `c` along the chain beyond its joint, else the mean of the
    /// other links' lengths along `direction`, else twice |c|.
    fn placeholder_length(
        &self,
        end: &Moving<'_>,
        c: f64,
        joints: &[Vector3<f64>],
        direction: &Vector3<f64>,
    ) -> Result<f64, ImportError> {
        let others: Vec<f64> = joints
            .windows(2)
            .map(|w| along(&w[1], direction) - along(&w[0], direction))
            .collect();
        let length = if c > 0.0 {
            2.0 * c
        } else if !others.is_empty() {
            others.iter().sum::<f64>() / others.len() as f64
        } else {
            2.0 * c.abs()
        };
        if !(length.is_finite() && length > 0.0) {
            return Err(self.at_link(&end.link.name, Problem::NoTip));
        }
        Ok(length)
    }

    /// Each link's length (m): the distance along `direction` from its joint to the
    /// `distal` point that ends it (the next joint or the tip frame, relative to joint 1,
    /// with the joint that marks it), or `last_length` when none does; refuses a point more
    /// than `offset_tol` (m) off the line or not beyond the joint before it.
    fn lengths(
        &self,
        moving: &[Moving<'_>],
        joints: &[Vector3<f64>],
        distal: &[Option<(&str, Vector3<f64>)>],
        direction: &Vector3<f64>,
        offset_tol: f64,
        last_length: Option<f64>,
    ) -> Result<Vec<f64>, ImportError> {
        let mut lengths = Vec::with_capacity(moving.len());
        for (i, distal) in distal.iter().enumerate() {
            let Some((joint, point)) = distal else {
                lengths.push(last_length.unwrap_or_default());
                continue;
            };
            let offset = off(point, direction);
            if offset > offset_tol {
                let problem = Problem::OffLine {
                    offset,
                    tolerance: offset_tol,
                };
                return Err(self.at_joint(joint, problem));
            }
            let distance = along(point, direction) - along(&joints[i], direction);
            if distance <= offset_tol {
                let problem = Problem::NotBeyond {
                    previous: moving[i].joint.name.clone(),
                    link: moving[i].link.name.clone(),
                    distance,
                };
                return Err(self.at_joint(joint, problem));
            }
            lengths.push(distance);
        }
        Ok(lengths)
    }
}

/// The plane the chain moves in: through joint 1 (root frame), with the joints' common
/// axis as its normal.
struct Plane {
    joint1: Point3<f64>,
    normal: Vector3<f64>,
}

impl Plane {
    /// The point `p` (root frame) projected into the plane, relative to joint 1, m.
    fn project(&self, p: &Point3<f64>) -> Vector3<f64> {
        let v = p - self.joint1;
        v - self.normal * v.dot(&self.normal)
    }
}

/// The coordinate of `v` along the chain's unit `direction`, m.
fn along(v: &Vector3<f64>, direction: &Vector3<f64>) -> f64 {
    v.dot(direction)
}

/// The distance of `v` from the chain's line through joint 1 along `direction`, m.
fn off(v: &Vector3<f64>, direction: &Vector3<f64>) -> f64 {
    (v - direction * along(v, direction)).norm()
}

/// A centroid `c` relative to its link's joint (in the plane, m) as its coordinates along
/// the chain's `direction` and across it along `across`, m. Rotations by rounded angles
/// leave offsets of order 1e-16 of the chain's length `scale` where the file states none;
/// below 1e-12 of it an offset is zero.
fn centroid_on_line(
    c: &Vector3<f64>,
    direction: &Vector3<f64>,
    across: &Vector3<f64>,
    scale: f64,
) -> (f64, f64) {
    let centroid = along(c, direction);
    let lateral = c.dot(across);
    let lateral = if lateral.abs() <= 1e-12 * scale {
        0.0
    } else {
        lateral
    };
    (centroid, lateral)
}

/// The planar link of the moving joint and link `m`: its reduced `mass`, whether its
/// joint is `reversed`, its `length`, its centroid `centroid` along and `lateral` across
/// its line (m), the joint's kind, damping, friction and limits.
fn planar_link(
    m: &Moving<'_>,
    mass: &Mass,
    reversed: bool,
    length: f64,
    centroid: f64,
    lateral: f64,
) -> PlanarLink {
    let kind = match m.joint.joint_type {
        JointType::Continuous => JointKind::Continuous,
        _ => JointKind::Revolute {
            lower: m.joint.limit.lower,
            upper: m.joint.limit.upper,
        },
    };
    let (damping, friction) = m
        .joint
        .dynamics
        .as_ref()
        .map_or((0.0, 0.0), |d| (d.damping, d.friction));
    let positive = |x: f64| (x > 0.0).then_some(x);
    PlanarLink {
        link: m.link.name.clone(),
        joint: m.joint.name.clone(),
        kind,
        reversed,
        params: geometry::Link {
            mass: mass.mass,
            inertia: mass.inertia,
            length,
            centroid,
            lateral_centroid: lateral,
        },
        lateral_centroid: lateral,
        damping,
        friction,
        effort: positive(m.joint.limit.effort),
        velocity: positive(m.joint.limit.velocity),
        folded: m.fixed.iter().map(|(l, _)| l.name.clone()).collect(),
    }
}

/// The world's gravity of magnitude `magnitude` (m/s²) along the root frame's −z, in the
/// base frame: its components along the chain's `direction` and the in-plane `across`
/// axis, each below 1e-12 of the magnitude set to zero.
fn gravity_in_plane(magnitude: f64, direction: &Vector3<f64>, across: &Vector3<f64>) -> [f64; 2] {
    let g = Vector3::new(0.0, 0.0, -magnitude);
    let small = 1e-12 * magnitude;
    let component = |axis: &Vector3<f64>| {
        let x = g.dot(axis);
        if x.abs() <= small { 0.0 } else { x }
    };
    [component(direction), component(across)]
}

/// The furthest point of a `<visual>` or `<collision>` shape along the unit vector `d`,
/// as its coordinate `p·d` (root frame, m), and the shape's kind; `None` for a mesh, whose
/// file is not read. The shape's frame is `placed`: a box is centred on its origin with
/// edges along the frame's axes, a cylinder (and a capsule, a cylinder with hemispherical
/// ends) has its axis along the frame's z, a sphere is centred on the origin.
fn reach(
    shape: &urdf_rs::Geometry,
    placed: &Isometry3<f64>,
    d: &Vector3<f64>,
) -> Option<(f64, &'static str)> {
    let centre = placed.translation.vector.dot(d);
    // `d` in the shape's frame.
    let local = placed.rotation.inverse() * d;
    let radial = |r: f64| r * (1.0 - local.z * local.z).max(0.0).sqrt();
    match shape {
        urdf_rs::Geometry::Box { size } => {
            let half: f64 = (0..3).map(|k| local[k].abs() * size[k] / 2.0).sum();
            Some((centre + half, "box"))
        }
        urdf_rs::Geometry::Cylinder { radius, length } => Some((
            centre + local.z.abs() * length / 2.0 + radial(*radius),
            "cylinder",
        )),
        urdf_rs::Geometry::Capsule { radius, length } => {
            Some((centre + local.z.abs() * length / 2.0 + radius, "capsule"))
        }
        urdf_rs::Geometry::Sphere { radius } => Some((centre + radius, "sphere")),
        urdf_rs::Geometry::Mesh { .. } => None,
    }
}

/// A URDF `<origin>` as a rigid transform. URDF's rpy are fixed-axis angles: roll about
/// x, then pitch about y, then yaw about z, R = Rz(yaw)·Ry(pitch)·Rx(roll), which is the
/// order of `UnitQuaternion::from_euler_angles`.
fn rigid(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[track_caller]
    fn close(a: Vector3<f64>, b: [f64; 3]) {
        assert!((a - Vector3::from(b)).norm() < 1e-15, "{a} != {b:?}");
    }

    #[test]
    fn rpy_is_roll_then_pitch_then_yaw_about_fixed_axes() {
        // Yaw alone turns x into y; roll alone turns y into z.
        close(
            rigid([0.0; 3], [0.0, 0.0, FRAC_PI_2]).rotation * Vector3::x(),
            [0.0, 1.0, 0.0],
        );
        close(
            rigid([0.0; 3], [FRAC_PI_2, 0.0, 0.0]).rotation * Vector3::y(),
            [0.0, 0.0, 1.0],
        );
        // Roll then yaw (Rz·Rx): y -> z (roll) -> z (yaw); x -> x (roll) -> y (yaw).
        // The other order (Rx·Rz) would send x to z and y to -x.
        let r = rigid([0.0; 3], [FRAC_PI_2, 0.0, FRAC_PI_2]).rotation;
        close(r * Vector3::y(), [0.0, 0.0, 1.0]);
        close(r * Vector3::x(), [0.0, 1.0, 0.0]);
        // Pitch turns z into x.
        close(
            rigid([0.0; 3], [0.0, FRAC_PI_2, 0.0]).rotation * Vector3::z(),
            [1.0, 0.0, 0.0],
        );
    }

    #[test]
    fn the_translation_is_applied_after_the_rotation() {
        let t = rigid([1.0, 2.0, 3.0], [0.0, 0.0, FRAC_PI_2]);
        close((t * Point3::new(1.0, 0.0, 0.0)).coords, [1.0, 3.0, 3.0]);
    }
}
