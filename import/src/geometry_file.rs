//! Writing a [`PlanarChain`] as a geometry file (geometry/FORMAT.md), with the tables a
//! robot description cannot supply filled with marked placeholders.

use std::fmt::Write as _;

use geometry::Vehicle;

use crate::planar::{JointKind, PlanarChain, PlanarLink, Tip};

/// Water density of the placeholder `[water]`, kg/m³: sea water, the format's default.
const SEA_WATER: f64 = 1025.0;

impl PlanarChain {
    /// The chain as the text of a geometry file in SI units, which
    /// `geometry::Vehicle::from_toml_str` reads back to these links.
    ///
    /// The `[[links]]` come from the description, each commented with the link and joint
    /// it was reduced from. A robot description has no water, gait or body depth, so
    /// `[water]`, `[gait]` and `[depth]` are written as placeholders, marked as such in
    /// the file: sea water (1025 kg/m³), and the VCUUV's gait and depth profile scaled
    /// geometrically by k = (this chain's length) / (the VCUUV's tail length): lengths
    /// (wavelength, body length, depth knots and depths) times k, the quadratic amplitude
    /// coefficient c2 divided by k, and the frequency, the speed in body lengths per
    /// second, c1, θ0 and ψ unchanged. For the VCUUV's own chain (k = 1) they are the
    /// VCUUV's tables. No `[hydraulics]` is written.
    ///
    /// Numbers are written rounded to 15 significant digits, below the rounding of any
    /// value a description holds and of the reduction's own arithmetic.
    #[must_use]
    pub fn to_geometry_toml(&self) -> String {
        let vcuuv = Vehicle::vcuuv();
        let vcuuv_tail: f64 = vcuuv.links.iter().map(|l| l.length).sum();
        let tail: f64 = self.links.iter().map(|l| l.params.length).sum();
        let k = tail / vcuuv_tail;

        let mut out = String::new();
        self.provenance(&mut out, tail, vcuuv_tail, k);
        self.name_units_and_water(&mut out);
        self.environment(&mut out);
        for (i, link) in self.links.iter().enumerate() {
            self.link_table(&mut out, i, link);
        }
        self.actuators(&mut out);
        placeholder_gait_and_depth(&mut out, &vcuuv, k);
        out
    }

    /// The file's opening comment: the URDF it came from, the plane's normal and the
    /// chain's direction, the base link held fixed, the tolerances (rad, m), and what is a
    /// placeholder, with the scale k = `tail` / `vcuuv_tail` (m / m) of the placeholders.
    fn provenance(&self, out: &mut String, tail: f64, vcuuv_tail: f64, k: f64) {
        let first_joint = self.links.first().map_or("", |l| l.joint.as_str());
        let mut line = lines(out);
        line(&format!(
            "# Geometry imported by `fishdyn import` from the URDF `{}`.",
            plain(&self.source_name)
        ));
        line("#");
        line("# FROM THE URDF: the [[links]], reduced to the plane the chain moves in (rules:");
        line(&format!(
            "# import/URDF.md). In the frame of the root link '{}':",
            plain(&self.root)
        ));
        line(&format!(
            "#   joint axis, the plane's normal     n = {}",
            vector(self.normal)
        ));
        line(&format!(
            "#   the chain at zero joint angles     d = {}",
            vector(self.direction)
        ));
        line(&format!(
            "# Link '{}' carries joint '{}' and is held fixed (the format's bridge): its",
            plain(&self.base),
            plain(first_joint)
        ));
        line("# inertial data, and those of the links fixed to it, are not used. Joint limits are");
        line("# listed in comments; the format has none. Tolerance (--tolerance):");
        line(&format!(
            "#   axes within {} rad of parallel; joints and centroids within {} m ({} of",
            short(self.tolerance),
            short(self.tolerance * tail),
            short(self.tolerance)
        ));
        line("#   the chain's length) of its line. Smaller offsets were projected away.");
        line("#");
        line("# NOT FROM THE URDF: a URDF describes no water, gait or body depth. [water], [gait]");
        line("# and [depth] below are PLACEHOLDERS: sea water, and the VCUUV's gait and depth");
        line(&format!(
            "# profile scaled geometrically to this chain's length: k = {} m / {} m = {};",
            short(tail),
            short(vcuuv_tail),
            short(k)
        ));
        line("# lengths and depths times k, c2 divided by k; frequency, speed in body lengths per");
        line(
            "# second, c1, the envelope's scale, theta0, psi and the added-mass coefficient as the",
        );
        line("# VCUUV's (docs/model.md §14). Replace them with this vehicle's own");
        line(
            "# before trusting a hydrodynamic result. There is no [hydraulics] table: the vehicle",
        );
        line("# has no hydraulic plant until one is added (geometry/FORMAT.md).");
        line("");
    }

    /// The vehicle's `name`, the `[units]` (SI) and the placeholder `[water]` (sea water).
    fn name_units_and_water(&self, out: &mut String) {
        let mut line = lines(out);
        let name = if self.name.trim().is_empty() {
            format!("imported from {}", plain(&self.source_name))
        } else {
            self.name.clone()
        };
        line(&format!("name = {}", string(&name)));
        line("");
        line("[units]                # those of URDF: SI");
        line("mass = \"kg\"");
        line("length = \"m\"");
        line("inertia = \"kg*m^2\"");
        line("angle = \"rad\"");
        line("");
        line("[water]                # PLACEHOLDER: sea water");
        line(&format!("rho = {}", num(SEA_WATER)));
    }

    /// The `[environment]` table with the world's gravity in the chain's plane (m/s²), or
    /// a comment saying why there is none.
    fn environment(&self, out: &mut String) {
        let mut line = lines(out);
        let [gx, gy] = self.gravity;
        line("");
        if gx != 0.0 || gy != 0.0 {
            line(&format!(
                "# The world's gravity, {} m/s^2 along the root frame's -z (a URDF states none;",
                short(self.gravity_magnitude)
            ));
            line("# --gravity sets it), in the base frame: x along d, y = n x d.");
            line("[environment]");
            line(&format!("gravity = [{}, {}]", num(gx), num(gy)));
        } else if self.gravity_magnitude > 0.0 {
            line(&format!(
                "# The world's gravity, {} m/s^2 along the root frame's -z, is along n: none in",
                short(self.gravity_magnitude)
            ));
            line("# the chain's plane, so no [environment].");
        } else {
            line("# No gravity (--gravity 0), so no [environment].");
        }
    }

    /// The `[[links]]` table of link `i`, `link`, with comments naming the URDF link and
    /// joint it came from, its joint's kind and limits, and what ends its length: mass
    /// (kg), inertia about the normal (kg·m²), length and centroid (m), and the joint's
    /// damping and friction when stated.
    fn link_table(&self, out: &mut String, i: usize, link: &PlanarLink) {
        let mut line = lines(out);
        line("");
        let kind = match link.kind {
            JointKind::Continuous => "continuous".to_owned(),
            // Limits are shown when the file declares a finite range (URDF before 1.2
            // reads an absent <limit> as 0 to 0).
            JointKind::Revolute { lower, upper }
                if lower.is_finite() && upper.is_finite() && lower < upper =>
            {
                format!("revolute, limits {} to {} rad", num(lower), num(upper))
            }
            JointKind::Revolute { .. } => "revolute".to_owned(),
        };
        line(&format!(
            "# link {}: '{}', moved by joint '{}' ({kind})",
            i + 1,
            plain(&link.link),
            plain(&link.joint)
        ));
        if link.reversed {
            line(&format!(
                "# joint '{}' turns about -n: its angle here is minus its URDF angle",
                plain(&link.joint)
            ));
        }
        let distal = self.distal_comment(i);
        if !link.folded.is_empty() {
            let names: Vec<String> = link
                .folded
                .iter()
                .map(|n| format!("'{}'", plain(n)))
                .collect();
            line(&format!(
                "# with the links fixed to it folded in (parallel-axis theorem): {}",
                names.join(", ")
            ));
        }
        let p = &link.params;
        line("[[links]]");
        line(&format!("mass = {}", num(p.mass)));
        line(&format!(
            "inertia = {}   # about n through the centroid",
            num(p.inertia)
        ));
        line(&format!("length = {}   # {distal}", num(p.length)));
        if self.tip == Tip::Placeholder && i + 1 == self.links.len() {
            line("length_placeholder = true   # hydrodynamics refuse this length");
        }
        line(&format!(
            "centroid = {}   # from joint '{}' along d",
            num(p.centroid),
            plain(&link.joint)
        ));
        if link.lateral_centroid != 0.0 {
            line(&format!(
                "lateral_centroid = {}   # across the link, toward n x d",
                num(link.lateral_centroid)
            ));
        }
        if link.damping != 0.0 {
            line(&format!(
                "joint_damping = {}   # N*m*s/rad, <dynamics damping>",
                num(link.damping)
            ));
        }
        if link.friction != 0.0 {
            line(&format!(
                "joint_friction = {}   # N*m, <dynamics friction>",
                num(link.friction)
            ));
        }
    }

    /// What ends link `i`'s length, for its comment: the next joint, the tip frame,
    /// `--tip-length`, a shape's far end, or a placeholder.
    fn distal_comment(&self, i: usize) -> String {
        match (self.links.get(i + 1), &self.tip) {
            (Some(next), _) => format!("to joint '{}'", plain(&next.joint)),
            (None, Tip::Frame { joint, link }) => format!(
                "to the tip frame '{}' (fixed joint '{}')",
                plain(link),
                plain(joint)
            ),
            (None, Tip::Length { unused_frame: None }) => "given by --tip-length".to_owned(),
            (
                None,
                Tip::Length {
                    unused_frame: Some(frame),
                },
            ) => format!(
                "given by --tip-length (replacing the tip frame '{}')",
                plain(frame)
            ),
            (None, Tip::Shape { link, shape }) => format!(
                "to the far end of the {} of link '{}'",
                plain(shape),
                plain(link)
            ),
            (None, Tip::Placeholder) => "PLACEHOLDER: nothing in the URDF marks the tip".to_owned(),
        }
    }

    /// The `[actuators]` table from the joints' effort (N·m) and velocity (rad/s) limits,
    /// or a comment saying why there is none.
    fn actuators(&self, out: &mut String) {
        let mut line = lines(out);
        let efforts: Option<Vec<f64>> = self.links.iter().map(|l| l.effort).collect();
        let velocities: Option<Vec<f64>> = self.links.iter().map(|l| l.velocity).collect();
        let list = |v: &[f64]| {
            let items: Vec<String> = v.iter().map(|x| num(*x)).collect();
            format!("[{}]", items.join(", "))
        };
        line("");
        match (&efforts, &velocities) {
            (Some(efforts), velocities) => {
                line(
                    "[actuators]            # from the joints' <limit effort> and <limit velocity>",
                );
                line(&format!("torque_limit = {}   # N*m", list(efforts)));
                match velocities {
                    Some(v) => line(&format!("velocity_limit = {}   # rad/s", list(v))),
                    None => line("# not every joint states <limit velocity>: no velocity_limit"),
                }
            }
            (None, _) => {
                line("# Not every joint states a positive <limit effort>: no [actuators].");
            }
        }
    }
}

/// A writer of lines into `out`: each call appends its text and a newline.
fn lines(out: &mut String) -> impl FnMut(&str) + '_ {
    move |text| {
        out.push_str(text);
        out.push('\n');
    }
}

/// The placeholder `[gait]` and `[depth]`: the `vcuuv`'s scaled geometrically by `k`.
fn placeholder_gait_and_depth(out: &mut String, vcuuv: &Vehicle, k: f64) {
    let mut line = lines(out);
    let g = vcuuv.gait.scaled(k);
    line("");
    line("[gait]                 # PLACEHOLDER: the VCUUV's gait scaled by k");
    line(&format!("frequency_hz = {}", num(g.frequency)));
    line(&format!(
        "speed_body_lengths_per_s = {}",
        num(g.speed / g.body_length)
    ));
    line(&format!("c1 = {}", num(g.c1)));
    line(&format!("c2 = {}", num(g.c2)));
    line(&format!("wavelength = {}", num(g.wavelength)));
    line(&format!("body_length = {}", num(g.body_length)));
    line(&format!("theta0 = {}", num(g.theta0)));
    line(&format!("psi = {}", num(g.psi)));
    line(&format!("envelope_origin = {}", num(g.envelope_origin)));
    line(&format!("amplitude_scale = {}", num(g.amplitude_scale)));
    line("");
    line("[depth]                # PLACEHOLDER: the VCUUV's depth profile scaled by k");
    let scaled = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| num(x * k)).collect();
        format!("[{}]", items.join(", "))
    };
    line(&format!("x = {}", scaled(&vcuuv.depth.x)));
    line(&format!("s = {}", scaled(&vcuuv.depth.s)));
    line(&format!(
        "added_mass_coefficient = {}",
        num(vcuuv.added_mass_coefficient)
    ));
}

/// A number as TOML: rounded to 15 significant digits, then in the shortest form that
/// reads back to that value (always with a `.` or an exponent, so TOML reads a float).
fn num(x: f64) -> String {
    let rounded: f64 = format!("{x:.14e}").parse().unwrap_or(x);
    format!("{rounded:?}")
}

/// A number in a comment: six significant digits.
fn short(x: f64) -> String {
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    format!("{rounded}")
}

/// `(x, y, z)` in a comment.
fn vector(v: [f64; 3]) -> String {
    format!("({}, {}, {})", short(v[0]), short(v[1]), short(v[2]))
}

/// A TOML basic string.
fn string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if c.is_control() => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Text safe inside a TOML comment: control characters (a newline in a name) become spaces.
fn plain(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_toml_floats_rounded_to_15_digits() {
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(0.284_480_000_000_000_04), "0.28448");
        assert_eq!(num(1025.0), "1025.0");
        assert_eq!(num(2.926_396_534_292e-4), "0.0002926396534292");
        assert_eq!(num(1e-20), "1e-20");
        assert_eq!(num(-0.5), "-0.5");
    }

    #[test]
    fn comments_carry_six_significant_digits() {
        assert_eq!(short(0.749_999_999_993_254), "0.75");
        assert_eq!(short(3.673_205_103_194_02e-6), "0.00000367321");
        assert_eq!(vector([0.0, 1.0, -0.5]), "(0, 1, -0.5)");
    }

    #[test]
    fn strings_are_escaped() {
        assert_eq!(string(r#"a "b" \c"#), r#""a \"b\" \\c""#);
        assert_eq!(string("a\nb"), "\"a\\u000Ab\"");
        assert_eq!(plain("a\nb"), "a b");
    }
}
