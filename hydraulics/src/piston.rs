//! Piston kinematics: extension, extension rate and moment arm of each cylinder as exact
//! functions of the joint state (docs/model.md §9, thesis §2.4).
//!
//! **Frames.** Cylinder i spans joint i. Its proximal point `p` is fixed to body i−1 (the
//! bridge for i = 1) and its distal point `d` to link i, each in the frame of its own body:
//! x along the body from that body's proximal joint (the bridge's points from joint 1), y
//! lateral. In the frame of body i−1, joint i sits at `J = (L_(i−1), 0)` (`J = 0` for the
//! bridge, whose origin is joint 1), and link i is rotated by the relative angle `q_i`. The
//! piston's axis is therefore
//!
//! ```text
//! r(q_i) = J + R(q_i) d − p,      ℓ(q_i) = |r(q_i)|,      s_i = ℓ(q_i) − ℓ(0),
//! ```
//!
//! which depends on `q_i` only. With `w = J − p` and `u = R(q_i) d`,
//! `ℓ² = |w|² + |d|² + 2 w·u`, and differentiating (chain rule, `∂u/∂q = (−u_y, u_x)`):
//!
//! ```text
//! ∂s_i/∂q_i = (u_x w_y − u_y w_x) / ℓ,      ṡ_i = (∂s_i/∂q_i) q̇_i.
//! ```
//!
//! `∂s_i/∂q_i` is the signed perpendicular distance from joint i to the piston's line of
//! action: the **moment arm**. By virtual work (`F ṡ = τ q̇` for every `q̇`), the piston
//! force along the extension that produces the joint torque `τ_i` is
//! `F_i = τ_i / (∂s_i/∂q_i)`, and its magnitude is `|τ_i| / d_i` with `d_i = |∂s_i/∂q_i|`.
//! The thesis instead uses a constant moment arm, the lateral offset of the distal
//! attachment (Table 2.3's y of B, D, F, H: 2.3, 2.144, 1.19, 0.953 in). The exact arm at
//! rest is that offset times the cosine of the piston's inclination to the link, e.g.
//! 0.953·9.23/9.279 = 0.948 in for the caudal-fin cylinder; see [`crate::limits`].

use geometry::{Attachment, Cylinder, Vehicle};

use crate::error::{HydraulicsError, finite, positive};

/// Smallest piston length, as a fraction of the rest length, below which the axis is taken
/// to be undefined (the attachment points coincide to rounding).
const DEGENERATE_FRACTION: f64 = 1e-12;

/// The kinematics of one cylinder across its joint, SI (m, rad).
#[derive(Debug, Clone, PartialEq)]
pub struct Piston {
    /// 1-based joint number i the cylinder spans.
    joint: usize,
    /// `w = J − p`: from the proximal attachment to joint i, in the proximal body's frame, m.
    w: [f64; 2],
    /// Distal attachment in link i's frame, m.
    d: [f64; 2],
    /// Attachment-to-attachment length at `q_i = 0`, m (> 0).
    rest: f64,
    /// Lateral offset |y| of the distal attachment: the thesis's constant moment arm, m.
    lateral_offset: f64,
}

impl Piston {
    /// The cylinder spanning 1-based joint `joint`, from `proximal` on a body whose
    /// proximal joint is `proximal_body_length` (m) before joint `joint` (0 for the bridge)
    /// to `distal` on link `joint`.
    ///
    /// Fails if a coordinate is not finite, the body length is negative, or the two points
    /// coincide at `q = 0`.
    pub fn new(
        joint: usize,
        proximal: Attachment,
        distal: Attachment,
        proximal_body_length: f64,
    ) -> Result<Self, HydraulicsError> {
        let name = |what: &str| format!("cylinder {joint} {what}");
        let px = finite(name("proximal x"), proximal.x)?;
        let py = finite(name("proximal y"), proximal.y)?;
        let dx = finite(name("distal x"), distal.x)?;
        let dy = finite(name("distal y"), distal.y)?;
        let length = finite(name("proximal body length"), proximal_body_length)?;
        if length < 0.0 {
            return Err(HydraulicsError::Parameter {
                what: name("proximal body length"),
                problem: format!("must not be negative, got {length} m"),
            });
        }
        let w = [length - px, -py];
        let d = [dx, dy];
        let rest = (w[0] + d[0]).hypot(w[1] + d[1]);
        let scale = w[0].hypot(w[1]).max(d[0].hypot(d[1]));
        if rest <= DEGENERATE_FRACTION * scale {
            return Err(HydraulicsError::Degenerate {
                cylinder: joint,
                q: 0.0,
            });
        }
        Ok(Self {
            joint,
            w,
            d,
            rest,
            lateral_offset: dy.abs(),
        })
    }

    /// The cylinders of `vehicle`, one per joint, in joint order.
    ///
    /// Fails if the vehicle has no hydraulic plant, the cylinder count differs from the
    /// joint count, or a cylinder is degenerate.
    pub fn for_vehicle(vehicle: &Vehicle) -> Result<Vec<Self>, HydraulicsError> {
        let plant = vehicle
            .hydraulics
            .as_ref()
            .ok_or_else(|| HydraulicsError::NoPlant(vehicle.name.clone()))?;
        if plant.cylinders.len() != vehicle.links.len() {
            return Err(HydraulicsError::CylinderCount {
                cylinders: plant.cylinders.len(),
                joints: vehicle.links.len(),
            });
        }
        plant
            .cylinders
            .iter()
            .enumerate()
            .map(|(k, c): (usize, &Cylinder)| {
                let body = if k == 0 {
                    0.0
                } else {
                    vehicle.links[k - 1].length
                };
                Self::new(k + 1, c.proximal, c.distal, body)
            })
            .collect()
    }

    /// 1-based joint number the cylinder spans.
    pub fn joint(&self) -> usize {
        self.joint
    }

    /// Attachment-to-attachment length at `q_i = 0`, m.
    pub fn rest_length(&self) -> f64 {
        self.rest
    }

    /// Lateral offset |y| of the distal attachment, m: the constant moment arm the thesis
    /// uses (Table 2.3).
    pub fn lateral_offset(&self) -> f64 {
        self.lateral_offset
    }

    /// `u = R(q) d` and `ℓ = |w + u|` at joint angle `q` (rad).
    fn axis(&self, q: f64) -> Result<([f64; 2], f64), HydraulicsError> {
        let q = finite(format!("joint {} angle", self.joint), q)?;
        let (s, c) = q.sin_cos();
        let u = [self.d[0] * c - self.d[1] * s, self.d[0] * s + self.d[1] * c];
        let length = (self.w[0] + u[0]).hypot(self.w[1] + u[1]);
        if length <= DEGENERATE_FRACTION * self.rest {
            return Err(HydraulicsError::Degenerate {
                cylinder: self.joint,
                q,
            });
        }
        Ok((u, length))
    }

    /// Attachment-to-attachment length ℓ at joint angle `q` (rad), m.
    pub fn length(&self, q: f64) -> Result<f64, HydraulicsError> {
        Ok(self.axis(q)?.1)
    }

    /// Piston extension `s = ℓ(q) − ℓ(0)` at joint angle `q` (rad), m (positive = longer).
    pub fn extension(&self, q: f64) -> Result<f64, HydraulicsError> {
        Ok(self.length(q)? - self.rest)
    }

    /// Signed moment arm `∂s/∂q` at joint angle `q` (rad), m: the rate of extension per unit
    /// joint rate, equal to the signed perpendicular distance from the joint to the piston's
    /// axis. The piston force (along the extension) that produces a joint torque τ is
    /// τ / (∂s/∂q).
    pub fn moment_arm(&self, q: f64) -> Result<f64, HydraulicsError> {
        let (u, length) = self.axis(q)?;
        Ok((u[0] * self.w[1] - u[1] * self.w[0]) / length)
    }

    /// Extension rate `ṡ = (∂s/∂q) q̇` at joint angle `q` (rad) and rate `qd` (rad/s), m/s.
    pub fn rate(&self, q: f64, qd: f64) -> Result<f64, HydraulicsError> {
        let qd = finite(format!("joint {} rate", self.joint), qd)?;
        Ok(self.moment_arm(q)? * qd)
    }
}

/// Validates a bore and rod diameter pair (m) and returns the bore area and the rod-side
/// annulus area, m².
pub(crate) fn areas(cylinder: usize, bore: f64, rod: f64) -> Result<(f64, f64), HydraulicsError> {
    let bore = positive(format!("cylinder {cylinder} bore"), bore)?;
    let rod = finite(format!("cylinder {cylinder} rod"), rod)?;
    if !(0.0..bore).contains(&rod) {
        return Err(HydraulicsError::Parameter {
            what: format!("cylinder {cylinder} rod"),
            problem: format!("must satisfy 0 ≤ rod < bore = {bore} m, got {rod} m"),
        });
    }
    let quarter_pi = std::f64::consts::FRAC_PI_4;
    Ok((
        crate::limits::bore_area(bore),
        quarter_pi * (bore * bore - rod * rod),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::units::INCH;

    fn vcuuv() -> Vec<Piston> {
        Piston::for_vehicle(&Vehicle::vcuuv()).expect("the VCUUV has four cylinders")
    }

    /// Hand computation from Table 2.3 and the link lengths (Table 2.2), in inches:
    /// w = J − p, u = d at q = 0, ℓ0 = |w + d|, arm = (d_x w_y − d_y w_x)/ℓ0.
    ///  1: w = (0, −2.3),       d = (10.75, 2.3):  ℓ0 = 10.75,  arm = (−24.725 + 0)/10.75 = −2.3
    ///  2: w = (9.91, 2.144),   d = (0, −2.144):   ℓ0 = 9.91,   arm = 2.144·9.91/9.91 = 2.144
    ///  3: w = (9.35, −1.5),    d = (0, 1.19):     ℓ0 = |(9.35, −0.31)|, arm = −1.19·9.35/ℓ0
    ///  4: w = (9.23, 0),       d = (0, 0.953):    ℓ0 = |(9.23, 0.953)|, arm = −0.953·9.23/ℓ0
    /// Tolerance 1e-12 relative: the same few arithmetic operations, rounding only.
    #[test]
    fn rest_lengths_and_arms_match_hand_computation_from_table_2_3() {
        let l3 = 9.35f64.hypot(0.31);
        let l4 = 9.23f64.hypot(0.953);
        let expected = [
            (10.75, -2.3),
            (9.91, 2.144),
            (l3, -1.19 * 9.35 / l3),
            (l4, -0.953 * 9.23 / l4),
        ];
        for (p, (length, arm)) in vcuuv().iter().zip(expected) {
            let got_l = p.rest_length() / INCH;
            let got_a = p.moment_arm(0.0).unwrap() / INCH;
            assert!(
                (got_l - length).abs() <= 1e-12 * length,
                "{got_l} vs {length}"
            );
            assert!((got_a - arm).abs() <= 1e-12 * arm.abs(), "{got_a} vs {arm}");
            assert_eq!(p.extension(0.0).unwrap(), 0.0);
        }
    }

    /// The moment arm equals the perpendicular distance from the joint to the piston line,
    /// computed independently from the two attachment points in the proximal body's frame:
    /// |(P_d − p) × (J − p)| / |P_d − p|, with P_d = J + R(q) d. Its sign says whether
    /// positive q lengthens the piston: checked against the sign of a small change of length.
    #[test]
    fn moment_arm_is_distance_from_joint_to_piston_axis() {
        let v = Vehicle::vcuuv();
        let h = v.hydraulics.as_ref().unwrap();
        for (k, (p, c)) in vcuuv().iter().zip(&h.cylinders).enumerate() {
            let jx = if k == 0 { 0.0 } else { v.links[k - 1].length };
            for q in [-0.6, -0.2, 0.0, 0.15, 0.5] {
                let (s, co) = f64::sin_cos(q);
                let pd = [
                    jx + c.distal.x * co - c.distal.y * s,
                    c.distal.x * s + c.distal.y * co,
                ];
                let a = [pd[0] - c.proximal.x, pd[1] - c.proximal.y];
                let b = [jx - c.proximal.x, -c.proximal.y];
                let distance = (a[0] * b[1] - a[1] * b[0]).abs() / a[0].hypot(a[1]);
                let arm = p.moment_arm(q).unwrap();
                // Rounding of a handful of operations on numbers of order 0.3 m.
                assert!((arm.abs() - distance).abs() < 1e-14, "{arm} vs {distance}");
                let grow = p.length(q + 1e-6).unwrap() - p.length(q - 1e-6).unwrap();
                assert_eq!(arm > 0.0, grow > 0.0);
            }
        }
    }

    /// ṡ from the chain rule equals the central finite difference of s along smooth
    /// two-harmonic joint trajectories q(t) = a sin ωt + b cos(3ωt + φ). The central
    /// difference errs by h²/6·|d³s/dt³|. Here |q̇| ≲ 4 rad/s, |q̈| ≲ 50 rad/s², |q'''| ≲ 750
    /// rad/s³ and |s'|, |s''|, |s'''| ≲ 0.1 m, so |d³s/dt³| = |s'''q̇³ + 3s''q̇q̈ + s'q'''| ≲
    /// 150 m/s³; h = 1e-5 s gives at most 2.5e-9 m/s, and rounding adds ε·ℓ/h ≈ 1e-11 m/s.
    /// 1e-8 m/s bounds both, against rates of order 0.1 m/s.
    #[test]
    fn rates_equal_finite_differences_of_extensions_along_trajectories() {
        let omega = std::f64::consts::TAU;
        let h = 1e-5;
        for p in vcuuv() {
            let (a, b, phase) = (0.3 + 0.05 * p.joint() as f64, 0.1, 0.4 * p.joint() as f64);
            let q = |t: f64| a * (omega * t).sin() + b * (3.0 * omega * t + phase).cos();
            let qd = |t: f64| {
                a * omega * (omega * t).cos() - 3.0 * omega * b * (3.0 * omega * t + phase).sin()
            };
            for k in 0..50 {
                let t = k as f64 * 0.021;
                let fd =
                    (p.extension(q(t + h)).unwrap() - p.extension(q(t - h)).unwrap()) / (2.0 * h);
                let rate = p.rate(q(t), qd(t)).unwrap();
                assert!(
                    (rate - fd).abs() < 1e-8,
                    "joint {} t {t}: {rate} vs {fd}",
                    p.joint()
                );
            }
        }
    }

    #[test]
    fn coincident_points_and_bad_numbers_are_errors() {
        let origin = Attachment { x: 0.0, y: 0.0 };
        assert!(matches!(
            Piston::new(1, origin, origin, 0.0),
            Err(HydraulicsError::Degenerate { cylinder: 1, .. })
        ));
        let p = Piston::new(1, origin, Attachment { x: 1.0, y: 0.0 }, 1.0).unwrap();
        // The distal point swings onto the proximal one at q = π.
        assert!(matches!(
            p.moment_arm(std::f64::consts::PI),
            Err(HydraulicsError::Degenerate { cylinder: 1, .. })
        ));
        assert!(p.extension(f64::NAN).is_err());
        assert!(p.rate(0.0, f64::INFINITY).is_err());
        assert!(
            Piston::new(
                1,
                origin,
                Attachment {
                    x: 1.0,
                    y: f64::NAN
                },
                0.0
            )
            .is_err()
        );
        assert!(Piston::new(2, origin, origin, -1.0).is_err());
        assert!(areas(1, 0.01, 0.01).is_err());
        assert!(areas(1, -0.01, 0.0).is_err());
        let (bore, annulus) = areas(1, 2.0, 1.0).unwrap();
        assert!((bore - std::f64::consts::PI).abs() < 1e-15);
        assert!((annulus - 0.75 * std::f64::consts::PI).abs() < 1e-15);
    }
}
