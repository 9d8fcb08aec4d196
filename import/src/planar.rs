//! The planar serial chain an import produces: each moving link's parameters in the form
//! of the geometry format, and where each came from in the source description.

/// A planar serial chain read from a robot description, in SI, ready to be written as a
/// geometry file ([`PlanarChain::to_geometry_toml`]).
///
/// Joint 1 turns about the unit vector [`normal`](Self::normal); every link moves in the
/// plane normal to it through joint 1. At zero joint angles the chain lies along the unit
/// vector [`direction`](Self::direction) in that plane. Both are expressed in the frame of
/// the description's root link.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarChain {
    /// The name of the source in messages and in the written file's header (its path).
    pub source_name: String,
    /// The robot's name, the geometry's `name`.
    pub name: String,
    /// The root link of the description, whose frame [`normal`](Self::normal) and
    /// [`direction`](Self::direction) are expressed in.
    pub root: String,
    /// The link joint 1 is mounted on, held fixed (the geometry format's bridge): the root
    /// or a link fixed to it.
    pub base: String,
    /// The common joint axis (the plane's normal), unit vector in the root frame.
    pub normal: [f64; 3],
    /// The chain's straight line at zero joint angles, unit vector in the root frame.
    pub direction: [f64; 3],
    /// What gave the last link's length.
    pub tip: Tip,
    /// The relative tolerance the reduction was checked with (angles in rad, offsets as a
    /// fraction of the chain's length).
    pub tolerance: f64,
    /// The moving links, from joint 1 outward; at least one.
    pub links: Vec<PlanarLink>,
}

/// Where the last link's far end came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Tip {
    /// A link without inertial data fixed to the last moving link.
    Frame {
        /// The fixed joint.
        joint: String,
        /// The frame link it places.
        link: String,
    },
    /// A length given as an option of the import.
    Length {
        /// A tip frame the description has but the option replaced.
        unused_frame: Option<String>,
    },
}

/// One moving link of the chain.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarLink {
    /// The link's name in the description.
    pub link: String,
    /// The joint that moves it (the link's proximal joint).
    pub joint: String,
    /// The joint's kind and range, as declared (not part of the geometry format).
    pub kind: JointKind,
    /// Whether the joint's axis points opposite to joint 1's: then its geometry-file angle
    /// (measured about joint 1's axis) is minus the description's joint angle.
    pub reversed: bool,
    /// Mass, centroidal inertia about the normal, length and centroid offset, SI.
    pub params: geometry::Link,
}

/// The kind of a moving joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// A revolute joint with its declared position limits, rad (possibly infinite).
    Revolute {
        /// Lower limit, rad.
        lower: f64,
        /// Upper limit, rad.
        upper: f64,
    },
    /// A continuous joint (unlimited rotation).
    Continuous,
}
