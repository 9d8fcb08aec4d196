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
}

impl Default for Options {
    fn default() -> Options {
        Options {
            tip_length: None,
            tolerance: DEFAULT_TOLERANCE,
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
/// (in the root frame).
struct Moving<'r> {
    joint: &'r Joint,
    link: &'r Link,
    frame: Isometry3<f64>,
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

/// The mass data of one moving link, reduced to the plane.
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
    /// joints up to the first moving joint (their links are the fixed base), then one
    /// moving joint per link, then optionally one fixed joint to a tip frame.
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
                    if children
                        .get(child.name.as_str())
                        .is_some_and(|k| !k.is_empty())
                    {
                        let problem = Problem::FixedInChain(child.name.clone());
                        return Err(self.at_joint(&joint.name, problem));
                    }
                    if self.index.has_inertial(&child.name) {
                        let problem = Problem::FixedWithMass(child.name.clone());
                        return Err(self.at_joint(&joint.name, problem));
                    }
                    walk.tip = Some(TipFrame {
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
                    });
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
        Ok(walk)
    }

    /// Refuses what a moving joint may declare but the geometry format cannot hold.
    fn check_moving(&self, joint: &Joint) -> Result<(), ImportError> {
        if let Some(mimic) = &joint.mimic {
            return Err(self.at_joint(&joint.name, Problem::Mimic(mimic.joint.clone())));
        }
        if let Some(d) = &joint.dynamics
            && (d.damping != 0.0 || d.friction != 0.0)
        {
            let problem = Problem::JointDynamics {
                damping: d.damping,
                friction: d.friction,
            };
            return Err(self.at_joint(&joint.name, problem));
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

    /// A moving link's mass, centroid and inertia about `normal` through the centroid.
    fn mass(&self, m: &Moving<'_>, normal: &Vector3<f64>) -> Result<Mass, ImportError> {
        let name = m.link.name.as_str();
        if !self.index.has_inertial(name) {
            return Err(self.at_link(name, Problem::MissingInertial));
        }
        let inertial = &m.link.inertial;
        let [x, y, z] = *inertial.origin.xyz;
        let rpy = *inertial.origin.rpy;
        if ![x, y, z].iter().chain(&rpy).all(|v| v.is_finite()) {
            return Err(self.at_link(name, Problem::NotFinite("inertial origin")));
        }
        let mass = inertial.mass.value;
        if !mass.is_finite() {
            return Err(self.at_link(name, Problem::NotFinite("mass")));
        }
        if mass <= 0.0 {
            return Err(self.at_link(name, Problem::NotPositiveMass(mass)));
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
        let rotation = m.frame.rotation * rigid([0.0; 3], rpy).rotation;
        let n = rotation.inverse() * normal;
        let inertia = n.dot(&(tensor * n));
        if inertia <= 0.0 {
            return Err(self.at_link(name, Problem::NotPositiveInertia(inertia)));
        }
        Ok(Mass {
            mass,
            inertia,
            centroid: m.frame * Point3::new(x, y, z),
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

        // 2. Mass, centroid and inertia of every moving link.
        let masses = moving
            .iter()
            .map(|m| self.mass(m, &normal))
            .collect::<Result<Vec<_>, _>>()?;

        // 3. Points in the plane through joint 1, relative to it.
        let joint1 = Point3::from(first.frame.translation.vector);
        let plane = |p: &Point3<f64>| {
            let v = p - joint1;
            v - normal * v.dot(&normal)
        };
        let joints: Vec<Vector3<f64>> = moving
            .iter()
            .map(|m| plane(&Point3::from(m.frame.translation.vector)))
            .collect();
        let tip_frame = match (&walk.tip, options.tip_length) {
            (Some(tip), None) => Some((tip, plane(&Point3::from(tip.frame.translation.vector)))),
            _ => None,
        };
        let last = moving.len() - 1;
        if tip_frame.is_none() && options.tip_length.is_none() {
            return Err(self.at_link(&moving[last].link.name, Problem::NoTip));
        }

        // 4. The chain's line: from joint 1 towards joint 2 (or the tip frame, or the
        //    centroid of a single link whose tip is only a length).
        let toward = if moving.len() > 1 {
            Some((joints[1], moving[1].joint.name.as_str()))
        } else {
            tip_frame
                .as_ref()
                .map(|(tip, p)| (*p, tip.joint.name.as_str()))
        };
        let direction = match toward {
            Some((point, joint)) if point.norm() == 0.0 => {
                let problem = Problem::NotBeyond {
                    previous: first.joint.name.clone(),
                    link: first.link.name.clone(),
                    distance: 0.0,
                };
                return Err(self.at_joint(joint, problem));
            }
            Some((point, _)) => point.normalize(),
            None => {
                let centroid = plane(&masses[0].centroid);
                if centroid.norm() == 0.0 {
                    return Err(self.at_link(&first.link.name, Problem::NoDirection));
                }
                centroid.normalize()
            }
        };

        // 5. The chain's length in the plane (path length), the scale of the offsets.
        let mut scale: f64 = joints.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
        scale += match (&tip_frame, options.tip_length) {
            (Some((_, point)), _) => (point - joints[last]).norm(),
            (None, Some(length)) => length,
            (None, None) => 0.0,
        };
        let offset_tol = tol * scale;

        // Along-chain coordinate and in-plane distance from the line.
        let along = |v: &Vector3<f64>| v.dot(&direction);
        let off = |v: &Vector3<f64>| (v - direction * along(v)).norm();

        // 6. Joints and the tip frame on the line, each beyond the one before: the
        //    lengths. A tip given as a length is the last link's length.
        let mut lengths = Vec::with_capacity(moving.len());
        for i in 0..moving.len() {
            let distal = if i < last {
                Some((moving[i + 1].joint.name.as_str(), joints[i + 1]))
            } else {
                tip_frame
                    .as_ref()
                    .map(|(tip, p)| (tip.joint.name.as_str(), *p))
            };
            let Some((joint, point)) = distal else {
                lengths.push(options.tip_length.unwrap_or_default());
                continue;
            };
            let offset = off(&point);
            if offset > offset_tol {
                let problem = Problem::OffLine {
                    offset,
                    tolerance: offset_tol,
                };
                return Err(self.at_joint(joint, problem));
            }
            let distance = along(&point) - along(&joints[i]);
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

        // 7. Centroids on their link's line, within the link.
        let mut links = Vec::with_capacity(moving.len());
        for (i, (m, mass)) in moving.iter().zip(&masses).enumerate() {
            let c = plane(&mass.centroid);
            let offset = off(&c);
            if offset > offset_tol {
                let problem = Problem::CentroidOffLine {
                    offset,
                    tolerance: offset_tol,
                };
                return Err(self.at_link(&m.link.name, problem));
            }
            let centroid = along(&c) - along(&joints[i]);
            let length = lengths[i];
            if centroid < -offset_tol || centroid > length + offset_tol {
                let problem = Problem::CentroidOutside { centroid, length };
                return Err(self.at_link(&m.link.name, problem));
            }
            let kind = match m.joint.joint_type {
                JointType::Continuous => JointKind::Continuous,
                _ => JointKind::Revolute {
                    lower: m.joint.limit.lower,
                    upper: m.joint.limit.upper,
                },
            };
            links.push(PlanarLink {
                link: m.link.name.clone(),
                joint: m.joint.name.clone(),
                kind,
                reversed: reversed[i],
                params: geometry::Link {
                    mass: mass.mass,
                    inertia: mass.inertia,
                    length,
                    // Within the tolerance, a centroid just outside the link is on its end.
                    centroid: centroid.clamp(0.0, length),
                    lateral_centroid: 0.0,
                },
            });
        }

        let tip = match (tip_frame, &walk.tip) {
            (Some((tip, _)), _) => Tip::Frame {
                joint: tip.joint.name.clone(),
                link: tip.link.name.clone(),
            },
            (None, unused) => Tip::Length {
                unused_frame: unused.as_ref().map(|t| t.link.name.clone()),
            },
        };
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
        })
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
