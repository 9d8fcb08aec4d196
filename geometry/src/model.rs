//! The validated, SI-unit description of a vehicle. Every value here has been
//! checked by the parser; consumers may rely on the invariants stated per field.

/// One rigid link of the planar serial chain, SI: the one link-parameter type of the
/// workspace, defined by the `dynamics` crate that every model is built from.
pub use dynamics::Link;

/// Barrett's carangiform gait (docs/model.md §3, Table 2.1), SI.
///
/// Spine: y(x,t) = a(x) sin(kx − ωt), a(x) = c1·x + c2·x², x measured aft of joint 1.
/// Caudal fin: θ_tail(t) = θ0 sin(ωt + φ) with φ = (π − k·x_p) + ψ, x_p the fin pivot.
#[derive(Debug, Clone, PartialEq)]
pub struct Gait {
    /// Tail-beat frequency f, Hz (> 0).
    pub frequency: f64,
    /// Forward swimming speed U, m/s (≥ 0).
    pub speed: f64,
    /// Linear amplitude coefficient c1 of a(x), dimensionless.
    pub c1: f64,
    /// Quadratic amplitude coefficient c2 of a(x), 1/m.
    pub c2: f64,
    /// Propulsive wavelength λ, m (> 0).
    pub wavelength: f64,
    /// Body length, m (> 0); used to express U and amplitudes in body lengths.
    pub body_length: f64,
    /// Caudal-fin pitch amplitude θ0, rad.
    pub theta0: f64,
    /// Caudal-fin pitch phase ψ ahead of the pivot's heave, rad.
    pub psi: f64,
}

/// Dorso-ventral depth s(x) of the body (fin span on the last link), piecewise linear
/// through the knots, x measured aft of joint 1 along the straight tail. SI (m).
///
/// Invariants: at least two knots, x strictly increasing, `x[0] ≤ 0`, the last x at or
/// beyond the tail tip, all s ≥ 0 and finite.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthProfile {
    /// Knot positions aft of joint 1, m.
    pub x: Vec<f64>,
    /// Depth at each knot, m.
    pub s: Vec<f64>,
}

/// A point fixed to one body, in that body's frame: x along the body from the
/// proximal joint (or from joint 1 for the bridge), y lateral. m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// Along-body coordinate, m.
    pub x: f64,
    /// Lateral coordinate, m.
    pub y: f64,
}

/// Which chamber a cylinder pushes with when it extends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Orientation {
    /// The full bore area faces the proximal attachment: extension is driven on the bore side.
    BoreProximal,
    /// Reversed mounting: extension is driven on the rod-side annulus.
    RodProximal,
}

/// One hydraulic cylinder spanning joint i: proximal point on body i−1 (the bridge for
/// joint 1), distal point on link i. Each point is given in the frame of the body it is
/// fixed to, measured from that body's proximal joint (the bridge's points from joint 1).
/// The moment arm is not stored: it follows from these points and the joint state. SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Cylinder {
    /// Attachment on the proximal body, m.
    pub proximal: Attachment,
    /// Attachment on the distal link, m.
    pub distal: Attachment,
    /// Piston (bore) diameter, m (> 0).
    pub bore: f64,
    /// Rod diameter, m (0 ≤ rod < bore).
    pub rod: f64,
    /// Mounting orientation.
    pub orientation: Orientation,
}

/// The hydraulic plant (docs/model.md §9), SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Hydraulics {
    /// One cylinder per joint, in joint order.
    pub cylinders: Vec<Cylinder>,
    /// Supply (header) pressure, Pa (> 0).
    pub system_pressure: f64,
    /// Servovalve flow gain K = flow / current at the reference pressure drop, (m³/s)/A (> 0).
    pub valve_gain: f64,
    /// Reference pressure drop at which the valve gain is rated, Pa (> 0).
    pub valve_reference_pressure: f64,
    /// Rated maximum servovalve current, A (> 0).
    pub valve_max_current: f64,
}

/// The actuators' stated capabilities (`[actuators]` of the geometry file), SI.
///
/// Electric servos, or any actuator described by its ratings rather than by a hydraulic
/// plant. Where the file also has `[hydraulics]`, a stated `torque_limit` wins over the limits
/// the cylinders imply (see FORMAT.md, `[actuators]`).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuators {
    /// Largest torque each actuator can apply, one per joint in joint order, N·m (each > 0;
    /// symmetric, `|u_i| ≤ torque_limit[i]`). `None` only when the file has `[hydraulics]`,
    /// whose cylinders then give the limits.
    pub torque_limit: Option<Vec<f64>>,
    /// Small-signal bandwidth of each actuator, one per joint, Hz (each > 0): the frequency
    /// up to which it follows a commanded torque (its −3 dB corner, read as a first-order
    /// lag). `None` when the file does not state it.
    pub bandwidth: Option<Vec<f64>>,
}

/// A complete vehicle: the chain, the water, the gait, the depth profile and optionally
/// the hydraulics and the actuators' ratings.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    /// Human-readable name of the geometry (e.g. "VCUUV").
    pub name: String,
    /// Links from the bridge aft, at least one.
    pub links: Vec<Link>,
    /// Water density ρ, kg/m³ (> 0).
    pub rho: f64,
    /// Prescribed swimming motion.
    pub gait: Gait,
    /// Depth profile for the added mass.
    pub depth: DepthProfile,
    /// Hydraulic plant, if the file describes one.
    pub hydraulics: Option<Hydraulics>,
    /// Actuator ratings, if the file states them.
    pub actuators: Option<Actuators>,
}
