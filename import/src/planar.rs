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
    /// The magnitude of the world's gravity the import assumed, m/s², pointing along the
    /// root frame's −z (a URDF states none: standard gravity 9.80665 m/s² unless the import
    /// was told otherwise; 0 for none).
    pub gravity_magnitude: f64,
    /// That gravity in the chain's plane, m/s², in the base frame: `[g·d, g·(n × d)]`,
    /// x along [`direction`](Self::direction) and y 90° counter-clockwise from it about
    /// [`normal`](Self::normal). Its component along the normal does no work on the chain.
    pub gravity: [f64; 2],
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
    /// The far end of the last link's `<visual>` or `<collision>` shapes along the chain.
    Shape {
        /// The link whose shape reaches furthest (the last moving link or a link fixed to it).
        link: String,
        /// The element and shape, e.g. `visual box`.
        shape: String,
    },
    /// Nothing marks the far end: the length is a placeholder (twice the centroid's
    /// distance from the joint, or the mean of the other links' lengths), written marked as
    /// such. Rigid-body dynamics do not depend on it; hydrodynamics refuse it.
    Placeholder,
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
    /// Mass, centroidal inertia about the normal, length and centroid offset along the
    /// chain, SI. With fixed children folded in: their masses added, the centroid the
    /// combined one and the inertia about it by the parallel-axis theorem. The centroid
    /// may lie outside `[0, length]`.
    pub params: geometry::Link,
    /// The centroid's offset across the link, m, positive toward n × d (90°
    /// counter-clockwise from the link's axis about joint 1's axis).
    pub lateral_centroid: f64,
    /// Viscous damping of the link's joint (`<dynamics damping>`), N·m·s/rad (≥ 0).
    pub damping: f64,
    /// Coulomb friction torque of the link's joint (`<dynamics friction>`), N·m (≥ 0).
    pub friction: f64,
    /// The joint's `<limit effort>`, N·m, when stated and positive.
    pub effort: Option<f64>,
    /// The joint's `<limit velocity>`, rad/s, when stated and positive.
    pub velocity: Option<f64>,
    /// The fixed links folded into this one (their mass data added), in chain order.
    pub folded: Vec<String>,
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
