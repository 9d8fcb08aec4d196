//! The validated, SI-unit description of a vehicle. Every value here has been
//! checked by the parser; consumers may rely on the invariants stated per field.

/// One rigid link of the planar serial chain, SI: the one link-parameter type of the
/// workspace, defined by the `dynamics` crate that every model is built from.
pub use dynamics::{Link, LinkTerms};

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
    /// Distance from the origin of the amplitude envelope forward to joint 1, m (≥ 0): the
    /// envelope is a(ξ) with ξ = x + `envelope_origin` measured from that origin (the nose
    /// when the gait is read as the thesis's figures draw it, docs/model.md §14.2); 0 puts
    /// the origin at joint 1, Table 2.1 read literally.
    pub envelope_origin: f64,
    /// Factor κ on the amplitude envelope, dimensionless (> 0): a(ξ) = κ (c1 ξ + c2 ξ²);
    /// 1 keeps Table 2.1's coefficients as printed (docs/model.md §14.2).
    pub amplitude_scale: f64,
}

impl Gait {
    /// This gait scaled geometrically by `k` (a length ratio, > 0): the wavelength and the
    /// body length times k, the quadratic amplitude coefficient c2 (1/m) divided by k so that
    /// a(x) = c1·x + c2·x² scales with the body, and the speed times k, so that the speed in
    /// body lengths per second stays. The frequency, c1, θ0 and ψ are dimensionless or in
    /// Hz and rad and stay. Table 2.1 states the gait in body lengths, so this is the gait of
    /// a geometrically similar swimmer k times as long; `k = 1` returns the gait unchanged.
    #[must_use]
    pub fn scaled(&self, k: f64) -> Gait {
        if k == 1.0 {
            return self.clone();
        }
        Gait {
            speed: self.speed * k,
            c2: self.c2 / k,
            wavelength: self.wavelength * k,
            envelope_origin: self.envelope_origin * k,
            body_length: self.body_length * k,
            ..self.clone()
        }
    }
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
    /// Joint velocity limit of each joint, rad/s (> 0), if the file states one
    /// (`velocity_limit`).
    pub velocity_limit: Option<Vec<f64>>,
}

/// The rigid forebody the tail hangs from (docs/model.md §11.2), SI: what a floating-base
/// (free-swimming) model needs beyond the tail, defined by the `dynamics` crate like
/// [`Link`] so that generated floating-base code takes it too. Its extent is the part of the
/// depth profile forward of joint 1, from the nose (the profile's first knot, x < 0) to
/// joint 1, and the reader keeps the centroid between joint 1 and the nose.
pub use dynamics::Forebody;

/// The resistive (viscous) drag of the free-swimming body (docs/model.md §11.4), SI and
/// dimensionless.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drag {
    /// Axial drag coefficient C_D on the wetted area: the axial drag is
    /// ½ ρ C_D S U|U| along the forebody's axis (≥ 0).
    pub axial_coefficient: f64,
    /// Wetted area S of the whole body, fin included, m² (> 0).
    pub wetted_area: f64,
    /// Cross-flow drag coefficient C_Dc: a slice of depth s moving sideways through the water
    /// at w feels ½ ρ C_Dc s |w| w per unit length (≥ 0).
    pub crossflow_coefficient: f64,
}

/// A complete vehicle: the chain, the water, the gait, the depth profile and optionally
/// the hydraulics, the actuators' ratings, and the forebody and drag of the free-swimming body.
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
    /// Added-mass coefficient C_a, dimensionless (> 0): the ratio of a section's sway added
    /// mass to strip theory's (π/4) ρ s², applied along the whole body (`[depth]
    /// added_mass_coefficient`, 1 when absent; docs/model.md §14.3).
    pub added_mass_coefficient: f64,
    /// Hydraulic plant, if the file describes one.
    pub hydraulics: Option<Hydraulics>,
    /// Actuator ratings, if the file states them.
    pub actuators: Option<Actuators>,
    /// Per-link added-mass moments stated in the file (`added_mass` on every link, e.g.
    /// written by `fishdyn identify --out`); when present they replace the moments of the
    /// depth profile in the discrete model (block D), and the depth profile serves the
    /// continuous model (block C) only.
    pub added_mass: Option<Vec<dynamics::Moments>>,
    /// The rigid forebody, if the file describes one (needed to swim free).
    pub forebody: Option<Forebody>,
    /// The body's resistive drag, if the file describes it (needed to swim free in water).
    pub drag: Option<Drag>,
    /// Gravity in the chain's plane and the links' joint friction, armature and buoyancy
    /// (`[environment]` and the optional link keys; [`Environment::none`] when absent).
    pub environment: Environment,
    /// The index of the first link whose `length` the file marks as a placeholder
    /// (`length_placeholder = true`, written by `fishdyn import` when nothing in a URDF gives
    /// the last link's length): rigid-body dynamics, gravity and friction do not depend on
    /// the last link's length, but everything hydrodynamic does and refuses such a vehicle
    /// ([`Vehicle::require_real_lengths`]). `None` for every length stated.
    pub length_placeholder: Option<usize>,
}

/// A hydrodynamic computation asked of a vehicle whose link length is a placeholder.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "link {link}: length is a placeholder (length_placeholder = true): give the link's real \
     length before any hydrodynamic computation"
)]
pub struct PlaceholderLength {
    /// The link, counted from 1.
    pub link: usize,
}

impl Vehicle {
    /// `Ok` when every link length is stated, so that the hydrodynamics (the added mass of
    /// the body sections, Λ, Ω, E, the gait's chord fit) may use them.
    ///
    /// # Errors
    ///
    /// [`PlaceholderLength`] naming the first link whose length is a placeholder.
    pub fn require_real_lengths(&self) -> Result<(), PlaceholderLength> {
        match self.length_placeholder {
            Some(k) => Err(PlaceholderLength { link: k + 1 }),
            None => Ok(()),
        }
    }
}

/// Gravity in the chain's plane and the per-link joint and buoyancy terms, SI
/// (docs/model.md §13). The default, [`Environment::none`], is the horizontal chain of the
/// thesis: no gravity, no friction, no armature, no buoyancy.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Environment {
    /// Gravitational acceleration in the base frame (x along the straight chain at q = 0,
    /// from joint 1 toward the tip; y 90° counter-clockwise from x), m/s².
    pub gravity: [f64; 2],
    /// One [`LinkTerms`] per link (joint damping, Coulomb friction, armature, displaced
    /// volume and centre of buoyancy), or empty when no link has any.
    pub links: Vec<LinkTerms>,
}

impl Environment {
    /// No gravity and no joint or buoyancy terms.
    #[must_use]
    pub fn none() -> Environment {
        Environment::default()
    }

    /// Whether there is no gravity and no link term: the rigid-body (and hydrodynamic)
    /// dynamics are then the whole model.
    #[must_use]
    pub fn is_none(&self) -> bool {
        self.gravity == [0.0; 2] && self.links.iter().all(LinkTerms::is_zero)
    }
}

impl Vehicle {
    /// The vehicle as a geometry file in SI units that [`Vehicle::from_toml_str`] reads
    /// back to the same links, water, gait, depth, stated added-mass moments, actuator
    /// ratings, forebody and drag (geometry/FORMAT.md, "Writing a vehicle"). A `[hydraulics]`
    /// table is not written: its limits are carried over as a stated `torque_limit` by
    /// the caller if wanted.
    #[must_use]
    pub fn to_toml(&self) -> String {
        use std::fmt::Write;
        let list = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let mut out = String::new();
        let _ = writeln!(out, "name = {:?}\n", self.name);
        out.push_str(
            "[units]\nmass = \"kg\"\nlength = \"m\"\ninertia = \"kg*m^2\"\nangle = \"rad\"\ntorque = \"N*m\"\n\n",
        );
        let _ = writeln!(out, "[water]\nrho = {:e}\n", self.rho);
        for (k, l) in self.links.iter().enumerate() {
            let _ = writeln!(
                out,
                "[[links]]\nmass = {:e}\ninertia = {:e}\nlength = {:e}\ncentroid = {:e}",
                l.mass, l.inertia, l.length, l.centroid
            );
            if l.lateral_centroid != 0.0 {
                let _ = writeln!(out, "lateral_centroid = {:e}", l.lateral_centroid);
            }
            if self.length_placeholder == Some(k) {
                out.push_str("length_placeholder = true\n");
            }
            if let Some(t) = self.environment.links.get(k) {
                let _ = writeln!(
                    out,
                    "joint_damping = {:e}\njoint_friction = {:e}\narmature = {:e}\ndisplaced_volume = {:e}\nbuoyancy_centroid = [{}]",
                    t.damping,
                    t.friction,
                    t.armature,
                    t.displaced_volume,
                    list(&t.buoyancy_centroid)
                );
            }
            if let Some(m) = self.added_mass.as_ref().and_then(|m| m.get(k)) {
                let _ = writeln!(out, "added_mass = [{}]", list(&m.to_array()));
            }
            out.push('\n');
        }
        let g = &self.gait;
        let _ = writeln!(
            out,
            "[gait]\nfrequency_hz = {:e}\nspeed_body_lengths_per_s = {:e}\nc1 = {:e}\nc2 = {:e}\nwavelength = {:e}\nbody_length = {:e}\ntheta0 = {:e}\npsi = {:e}\nenvelope_origin = {:e}\namplitude_scale = {:e}\n",
            g.frequency,
            g.speed / g.body_length,
            g.c1,
            g.c2,
            g.wavelength,
            g.body_length,
            g.theta0,
            g.psi,
            g.envelope_origin,
            g.amplitude_scale
        );
        let _ = writeln!(
            out,
            "[depth]\nx = [{}]\ns = [{}]\nadded_mass_coefficient = {:e}",
            list(&self.depth.x),
            list(&self.depth.s),
            self.added_mass_coefficient
        );
        if let Some(a) = &self.actuators {
            out.push_str("\n[actuators]\n");
            if let Some(t) = &a.torque_limit {
                let _ = writeln!(out, "torque_limit = [{}]", list(t));
            }
            if let Some(b) = &a.bandwidth {
                let _ = writeln!(out, "bandwidth_hz = [{}]", list(b));
            }
            if let Some(v) = &a.velocity_limit {
                let _ = writeln!(out, "velocity_limit = [{}]", list(v));
            }
        }
        if self.environment.gravity != [0.0; 2] {
            let _ = writeln!(
                out,
                "\n[environment]\ngravity = [{}]",
                list(&self.environment.gravity)
            );
        }
        if let Some(f) = &self.forebody {
            let _ = writeln!(
                out,
                "\n[forebody]\nmass = {:e}\ninertia = {:e}\ncentroid = {:e}",
                f.mass, f.inertia, f.centroid
            );
        }
        if let Some(d) = &self.drag {
            let _ = writeln!(
                out,
                "\n[drag]\naxial_coefficient = {:e}\nwetted_area = {:e}\ncrossflow_coefficient = {:e}",
                d.axial_coefficient, d.wetted_area, d.crossflow_coefficient
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn to_toml_round_trips_the_forebody_and_the_drag() {
        // The VCUUV without its hydraulics (which the writer leaves out) reads back equal.
        let v = Vehicle {
            hydraulics: None,
            ..Vehicle::vcuuv()
        };
        assert!(v.forebody.is_some() && v.drag.is_some());
        let back = Vehicle::from_toml_str(&v.to_toml(), "written").unwrap();
        assert_eq!(back, v);
        // The twin: without them, neither table is written nor read back.
        let bare = Vehicle {
            forebody: None,
            drag: None,
            ..v.clone()
        };
        let text = bare.to_toml();
        assert!(!text.contains("[forebody]") && !text.contains("[drag]"));
        let back = Vehicle::from_toml_str(&text, "bare").unwrap();
        assert_eq!(back, bare);
        assert_ne!(back, v);
    }
}
