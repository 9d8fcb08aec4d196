//! Lighthill's elongated-body theory evaluated along a prescribed continuous body motion:
//! block C of the thesis (docs/model.md §5, thesis eqs 2.17–2.19, Figs 2-6 and 2-17).
//!
//! # Model
//!
//! * Added mass per unit length `m_a(x) = (π/4) ρ s(x)²`, `s` the dorso-ventral depth (fin
//!   span on the last link), piecewise linear through the knots of the depth profile
//!   ([`AddedMass`]). `m_a` is piecewise quadratic and `m_a'` jumps at the knots.
//! * Relative lateral velocity of a water slice `w = ∂y/∂t + U ∂y/∂x` (2.17).
//! * Force per unit length the body exerts on the water
//!   `f = (∂/∂t + U ∂/∂x)[m_a w] = m_a (∂²y/∂t² + 2U ∂²y/∂x∂t + U² ∂²y/∂x²) + U m_a' (∂y/∂t + U ∂y/∂x)`.
//! * Torque the actuator at joint `J` supplies against the water,
//!   `τ_J = ∫_(x_J)^(x_tip) (x − x_J) f(x,t) dx` (small angles: `x_J` is the joint's station along
//!   the straight tail). Positive torques turn from `+x` towards `+y`, the sense of the joint
//!   angles, so a pure angular acceleration `θ̈ > 0` needs `τ > 0` (positive added inertia), as
//!   docs/model.md §5 requires.
//!
//! The lateral motion is a [`BodyMotion`]; block C uses [`PrescribedBody`]: the gait's
//! continuous spine `y(x,t)` on links 1..N−1 and, on the fin, the rigid segment
//! `y(x_p,t) + θ_tail(t)(x − x_p)` through the pivot (small-angle form, as in block D).
//!
//! `f` is integrated as the piecewise-smooth function it is between breakpoints. A slope
//! discontinuity (at the fin pivot, where `θ_tail ≠ ∂y/∂x`) carries in addition the concentrated
//! force `U m_a(x_p) [w(x_p⁺) − w(x_p⁻)] = U² m_a(x_p) [∂y/∂x]` of the convective derivative:
//! the joint term, which fishdyn keeps in block C, in block D and in the free model alike
//! (docs/model.md §5.3, §5.4, §14.7; [`ContinuousEbt::point_forces`]).
//!
//! # Quadrature
//!
//! `[0, x_tip]` is split at every depth knot, every joint and every breakpoint of the motion
//! (the fin pivot), so that on each piece `m_a`, `m_a'` and the kinematics are smooth
//! (polynomial × trigonometric). Each piece is divided into equal panels no wider than
//! [`Quadrature::max_panel`], each integrated with the [`Quadrature::points`]-point
//! Gauss–Legendre rule. On a panel of width `h` the rule's error is of order
//! `(kh/2)^(2p)/(2p)!` relative for the spine's wavenumber `k`; the default (8 points, 5 cm
//! panels) is at rounding level, which the tests confirm by halving the panels.

use geometry::added_mass::{added_mass, added_mass_gradient};
use geometry::{DepthProfile, Gait, Link, Outside, Vehicle};
use thiserror::Error;

use crate::gait::{FinMotion, GaitError, LateralKinematics, Spine};
use crate::quadrature::gauss_legendre;

/// How far (m) the depth profile may fall short of the body's ends: conversions of the same
/// inch figures summed in different orders differ by a few ulps.
const COVERAGE_SLACK: f64 = 1e-9;
/// Breakpoints closer than this (m) are merged.
const BREAKPOINT_MERGE: f64 = 1e-12;
/// Largest Gauss–Legendre order accepted.
const MAX_POINTS: usize = 64;

/// Why the continuous EBT torques could not be set up or evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LighthillError {
    /// The gait or the chain is invalid.
    #[error(transparent)]
    Gait(#[from] GaitError),
    /// The depth profile violates an invariant.
    #[error("invalid depth profile: {0}")]
    InvalidDepthProfile(&'static str),
    /// The depth profile does not span the body from joint 1 to the tip.
    #[error("the depth profile spans {start} m to {end} m but the body spans 0 m to {tip} m")]
    DepthCoverage {
        /// First knot, m.
        start: f64,
        /// Last knot, m.
        end: f64,
        /// Tip station, m.
        tip: f64,
    },
    /// The water density is not positive and finite.
    #[error("water density {0} kg/m³ must be positive and finite")]
    InvalidDensity(f64),
    /// The swimming speed is negative or not finite.
    #[error("swimming speed {0} m/s must be non-negative and finite")]
    InvalidSpeed(f64),
    /// The quadrature settings are out of range.
    #[error(
        "quadrature needs 1..=64 Gauss–Legendre points and a positive panel width, \
         got {points} points and {max_panel} m"
    )]
    InvalidQuadrature {
        /// Points per panel requested.
        points: usize,
        /// Maximum panel width requested, m.
        max_panel: f64,
    },
    /// A time argument is not finite.
    #[error("time {0} s is not finite")]
    InvalidTime(f64),
    /// A station lies outside the body.
    #[error("station {x} m lies outside the body (0 m to {tip} m)")]
    Station {
        /// Requested station, m.
        x: f64,
        /// Tip station, m.
        tip: f64,
    },
    /// An output buffer has the wrong number of entries.
    #[error("output buffer has {found} entries, the chain has {expected} joints")]
    BufferLength {
        /// Number of joints.
        expected: usize,
        /// Length of the buffer passed in.
        found: usize,
    },
}

/// Two-dimensional added mass per unit length `m_a(x) = (π/4) ρ s(x)²` of a body whose depth
/// `s(x)` (m) is piecewise linear through knots `x` (m aft of joint 1), in water of density `ρ`.
#[derive(Debug, Clone, PartialEq)]
pub struct AddedMass {
    profile: DepthProfile,
    rho: f64,
}

impl AddedMass {
    /// Added mass from knots `x` (m, strictly increasing, at least two), depths `s` (m, ≥ 0,
    /// one per knot) and density `rho` (kg/m³, > 0).
    pub fn new(x: &[f64], s: &[f64], rho: f64) -> Result<Self, LighthillError> {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(LighthillError::InvalidDensity(rho));
        }
        if x.len() < 2 {
            return Err(LighthillError::InvalidDepthProfile("fewer than two knots"));
        }
        if x.len() != s.len() {
            return Err(LighthillError::InvalidDepthProfile(
                "different numbers of stations and depths",
            ));
        }
        if x.iter().chain(s).any(|v| !v.is_finite()) {
            return Err(LighthillError::InvalidDepthProfile("non-finite value"));
        }
        if x.windows(2).any(|w| w[1] <= w[0]) {
            return Err(LighthillError::InvalidDepthProfile(
                "stations not strictly increasing",
            ));
        }
        if s.iter().any(|&v| v < 0.0) {
            return Err(LighthillError::InvalidDepthProfile("negative depth"));
        }
        Ok(Self {
            profile: DepthProfile {
                x: x.to_vec(),
                s: s.to_vec(),
            },
            rho,
        })
    }

    /// Added mass of a vehicle's depth profile in water of density `rho` (kg/m³).
    pub fn from_profile(depth: &DepthProfile, rho: f64) -> Result<Self, LighthillError> {
        Self::new(&depth.x, &depth.s, rho)
    }

    /// Knot stations, m aft of joint 1.
    pub fn knots(&self) -> &[f64] {
        &self.profile.x
    }

    /// Water density ρ, kg/m³.
    pub fn density(&self) -> f64 {
        self.rho
    }

    /// Depth `s(x)` at station `x` (m), m (linear interpolation; linear extrapolation of the
    /// end intervals outside the knots, [`Outside::Extrapolate`]).
    pub fn depth(&self, x: f64) -> f64 {
        self.profile.depth(x, Outside::Extrapolate)
    }

    /// Index of the knot interval used at `x` ([`DepthProfile::interval`]: the end intervals
    /// outside the knots, for linear extrapolation).
    fn segment(&self, x: f64) -> usize {
        self.profile.interval(x)
    }

    /// `(m_a, m_a')` at `x` using the depth line of interval `i`
    /// ([`geometry::added_mass::added_mass`] and its gradient).
    fn on_segment(&self, i: usize, x: f64) -> (f64, f64) {
        let (s, slope) = self.profile.line_on(i, x);
        (
            added_mass(self.rho, s),
            added_mass_gradient(self.rho, s, slope),
        )
    }

    /// Added mass per unit length `m_a(x)`, kg/m.
    pub fn per_length(&self, x: f64) -> f64 {
        self.on_segment(self.segment(x), x).0
    }

    /// Gradient `m_a'(x) = (π/2) ρ s s'`, kg/m²; at a knot, the value of the interval aft of it.
    pub fn slope(&self, x: f64) -> f64 {
        self.on_segment(self.segment(x), x).1
    }
}

/// A prescribed lateral motion of the body centre line, `y(x,t)` for `x` in `[0, x_tip]`.
pub trait BodyMotion {
    /// Displacement and partial derivatives at station `x` (m aft of joint 1) and time `t` (s).
    /// Never called exactly at a breakpoint.
    fn kinematics(&self, x: f64, t: f64) -> LateralKinematics;

    /// Stations (m) where the motion or its slope may be discontinuous; the quadrature splits
    /// there.
    fn breakpoints(&self) -> Vec<f64>;

    /// The jump `∂y/∂x(x⁺) − ∂y/∂x(x⁻)` of the centre line's slope (rad) at breakpoint `x`
    /// (m) and time `t` (s); the lateral velocity `∂y/∂t` must be continuous there (the body
    /// does not tear). Zero where the slope is continuous.
    fn slope_jump(&self, x: f64, t: f64) -> f64;
}

/// Block C's body motion: the gait's continuous spine on links 1..N−1 and the rigid fin at the
/// prescribed angle through the pivot, `y(x_p,t) + θ_tail(t)(x − x_p)` for `x > x_p`.
#[derive(Debug, Clone, PartialEq)]
pub struct PrescribedBody {
    spine: Spine,
    fin: FinMotion,
    pivot: f64,
}

impl PrescribedBody {
    /// The prescribed motion of a chain of `links` (lengths only) swimming `gait`.
    pub fn new(links: &[Link], gait: &Gait) -> Result<Self, GaitError> {
        let lengths = crate::gait::link_lengths(links)?;
        let pivot: f64 = lengths[..lengths.len() - 1].iter().sum();
        Ok(Self {
            spine: Spine::new(gait)?,
            fin: FinMotion::new(gait, pivot)?,
            pivot,
        })
    }

    /// Fin pivot station `x_p`, m.
    pub fn pivot(&self) -> f64 {
        self.pivot
    }

    /// The spine wave.
    pub fn spine(&self) -> &Spine {
        &self.spine
    }

    /// The fin's pitch law.
    pub fn fin(&self) -> &FinMotion {
        &self.fin
    }
}

impl BodyMotion for PrescribedBody {
    fn kinematics(&self, x: f64, t: f64) -> LateralKinematics {
        if x < self.pivot {
            return self.spine.kinematics(x, t);
        }
        let p = self.spine.kinematics(self.pivot, t);
        let arm = x - self.pivot;
        let (theta, rate, acceleration) = (
            self.fin.angle(t),
            self.fin.rate(t),
            self.fin.acceleration(t),
        );
        LateralKinematics {
            y: p.y + theta * arm,
            dy_dt: p.dy_dt + rate * arm,
            dy_dx: theta,
            d2y_dt2: p.d2y_dt2 + acceleration * arm,
            d2y_dxdt: rate,
            d2y_dx2: 0.0,
        }
    }

    fn breakpoints(&self) -> Vec<f64> {
        vec![self.pivot]
    }

    /// At the pivot: the fin's angle less the spine's slope there; elsewhere 0.
    fn slope_jump(&self, x: f64, t: f64) -> f64 {
        if x == self.pivot {
            self.fin.angle(t) - self.spine.kinematics(self.pivot, t).dy_dx
        } else {
            0.0
        }
    }
}

/// Composite Gauss–Legendre settings for the torque integrals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Gauss–Legendre points per panel (1..=64).
    pub points: usize,
    /// Largest panel width, m.
    pub max_panel: f64,
}

impl Default for Quadrature {
    /// 8 points per panel, panels of at most 5 cm: rounding-level accuracy for the VCUUV.
    fn default() -> Self {
        Self {
            points: 8,
            max_panel: 0.05,
        }
    }
}

/// One quadrature node with the added mass precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    x: f64,
    weight: f64,
    added_mass: f64,
    added_mass_slope: f64,
}

/// A slope discontinuity of the body inside the tail, with the added mass there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kink {
    /// Station, m aft of joint 1.
    x: f64,
    /// m_a(x), kg/m.
    added_mass: f64,
}

/// Continuous elongated-body torques of a chain whose centre line follows a [`BodyMotion`].
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuousEbt<M> {
    motion: M,
    added_mass: AddedMass,
    speed: f64,
    joints: Vec<f64>,
    tip: f64,
    nodes: Vec<Node>,
    kinks: Vec<Kink>,
}

impl<M: BodyMotion> ContinuousEbt<M> {
    /// Sets up the quadrature for a chain of link lengths `lengths` (m) moving with `motion`
    /// at forward speed `speed` (m/s) through water with added mass `added_mass`.
    pub fn new(
        motion: M,
        added_mass: &AddedMass,
        lengths: &[f64],
        speed: f64,
        quadrature: Quadrature,
    ) -> Result<Self, LighthillError> {
        if lengths.is_empty() {
            return Err(GaitError::NoLinks.into());
        }
        if let Some((i, &l)) = lengths
            .iter()
            .enumerate()
            .find(|(_, l)| !(l.is_finite() && **l > 0.0))
        {
            return Err(GaitError::InvalidLinkLength {
                index: i + 1,
                value: l,
            }
            .into());
        }
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(LighthillError::InvalidSpeed(speed));
        }
        let valid_points = (1..=MAX_POINTS).contains(&quadrature.points);
        let valid_panel = quadrature.max_panel.is_finite() && quadrature.max_panel > 0.0;
        if !(valid_points && valid_panel) {
            return Err(LighthillError::InvalidQuadrature {
                points: quadrature.points,
                max_panel: quadrature.max_panel,
            });
        }
        let joints: Vec<f64> = lengths
            .iter()
            .scan(0.0, |station, l| {
                let here = *station;
                *station += l;
                Some(here)
            })
            .collect();
        let tip: f64 = lengths.iter().sum();
        let knots = added_mass.knots();
        let (start, end) = (knots[0], knots[knots.len() - 1]);
        if start > COVERAGE_SLACK || end < tip - COVERAGE_SLACK {
            return Err(LighthillError::DepthCoverage { start, end, tip });
        }

        let mut breaks: Vec<f64> = joints
            .iter()
            .copied()
            .chain(motion.breakpoints())
            .chain(knots.iter().copied())
            .chain([tip])
            .filter(|&b| b.is_finite() && (0.0..=tip).contains(&b))
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup_by(|b, a| *b - *a <= BREAKPOINT_MERGE);

        let rule = gauss_legendre(quadrature.points);
        let mut nodes = Vec::new();
        for piece in breaks.windows(2) {
            let (a, b) = (piece[0], piece[1]);
            let segment = added_mass.segment(0.5 * (a + b));
            let panels = ((b - a) / quadrature.max_panel).ceil().max(1.0) as usize;
            let h = (b - a) / panels as f64;
            for p in 0..panels {
                let centre = a + (p as f64 + 0.5) * h;
                for &(u, w) in &rule {
                    let x = centre + 0.5 * h * u;
                    let (added, slope) = added_mass.on_segment(segment, x);
                    nodes.push(Node {
                        x,
                        weight: 0.5 * h * w,
                        added_mass: added,
                        added_mass_slope: slope,
                    });
                }
            }
        }
        let kinks = motion
            .breakpoints()
            .into_iter()
            .filter(|&x| x.is_finite() && 0.0 < x && x < tip)
            .map(|x| Kink {
                x,
                added_mass: added_mass.per_length(x),
            })
            .collect();
        Ok(Self {
            motion,
            added_mass: added_mass.clone(),
            speed,
            joints,
            tip,
            nodes,
            kinks,
        })
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.joints.len()
    }

    /// Joint stations `x_J` along the straight tail, m.
    pub fn joint_stations(&self) -> &[f64] {
        &self.joints
    }

    /// The body motion.
    pub fn motion(&self) -> &M {
        &self.motion
    }

    /// Number of quadrature nodes along the body.
    pub fn nodes(&self) -> usize {
        self.nodes.len()
    }

    fn force(&self, added_mass: f64, slope: f64, k: &LateralKinematics) -> f64 {
        let u = self.speed;
        added_mass * (k.d2y_dt2 + 2.0 * u * k.d2y_dxdt + u * u * k.d2y_dx2)
            + u * slope * (k.dy_dt + u * k.dy_dx)
    }

    /// Lateral force per unit length `f(x,t)` the body exerts on the water at station `x` (m)
    /// and time `t` (s), N/m (at a depth knot, `m_a'` of the interval aft of it).
    pub fn force_per_length(&self, x: f64, t: f64) -> Result<f64, LighthillError> {
        if !t.is_finite() {
            return Err(LighthillError::InvalidTime(t));
        }
        if !(x.is_finite() && (0.0..=self.tip).contains(&x)) {
            return Err(LighthillError::Station { x, tip: self.tip });
        }
        let k = self.motion.kinematics(x, t);
        Ok(self.force(self.added_mass.per_length(x), self.added_mass.slope(x), &k))
    }

    /// Joint torques `τ_1..τ_N` (N·m) the actuators supply against the water at time `t` (s).
    pub fn torques(&self, t: f64) -> Result<Vec<f64>, LighthillError> {
        let mut out = vec![0.0; self.joints()];
        self.torques_into(t, &mut out)?;
        Ok(out)
    }

    /// Joint torques (N·m) at time `t` (s) written into `out` (length N); does not allocate.
    pub fn torques_into(&self, t: f64, out: &mut [f64]) -> Result<(), LighthillError> {
        if !t.is_finite() {
            return Err(LighthillError::InvalidTime(t));
        }
        if out.len() != self.joints() {
            return Err(LighthillError::BufferLength {
                expected: self.joints(),
                found: out.len(),
            });
        }
        out.fill(0.0);
        let mut active = 0;
        for node in &self.nodes {
            while active < self.joints.len() && self.joints[active] < node.x {
                active += 1;
            }
            let k = self.motion.kinematics(node.x, t);
            let df = node.weight * self.force(node.added_mass, node.added_mass_slope, &k);
            for (tau, &station) in out[..active].iter_mut().zip(&self.joints) {
                *tau += (node.x - station) * df;
            }
        }
        for (x, force) in self.point_forces(t) {
            for (tau, &station) in out.iter_mut().zip(&self.joints) {
                if station < x {
                    *tau += (x - station) * force;
                }
            }
        }
        Ok(())
    }

    /// The joint terms at time `t` (s): at each slope discontinuity x_b inside the tail (the
    /// fin pivot of [`PrescribedBody`]) w = ∂y/∂t + U ∂y/∂x jumps by U Δ(∂y/∂x), and the
    /// convective derivative U ∂(m_a w)/∂x is the point force `U² m_a(x_b) Δ(∂y/∂x)` (N) the
    /// body exerts on the water there (docs/model.md §5.3). Pairs (x_b in m, force in N);
    /// [`Self::torques`] includes them.
    pub fn point_forces(&self, t: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let u2 = self.speed * self.speed;
        self.kinks
            .iter()
            .map(move |k| (k.x, u2 * k.added_mass * self.motion.slope_jump(k.x, t)))
    }
}

impl ContinuousEbt<PrescribedBody> {
    /// Block C of a vehicle: its links, gait, depth profile and water density.
    pub fn from_vehicle(vehicle: &Vehicle, quadrature: Quadrature) -> Result<Self, LighthillError> {
        let motion = PrescribedBody::new(&vehicle.links, &vehicle.gait)?;
        let added_mass = AddedMass::from_profile(&vehicle.depth, vehicle.added_mass_density())?;
        let lengths: Vec<f64> = vehicle.links.iter().map(|l| l.length).collect();
        Self::new(
            motion,
            &added_mass,
            &lengths,
            vehicle.gait.speed,
            quadrature,
        )
    }
}

/// Block C joint torques (N·m, the torque each actuator supplies against the water) of
/// `vehicle` at time `t` (s), with the default [`Quadrature`]. Sets the quadrature up on every
/// call; build a [`ContinuousEbt`] once to evaluate many instants.
pub fn continuous_torques(vehicle: &Vehicle, t: f64) -> Result<Vec<f64>, LighthillError> {
    ContinuousEbt::from_vehicle(vehicle, Quadrature::default())?.torques(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::JointTrajectory;
    use crate::gait::fixtures::{IN, THETA0, gait, links};
    use std::f64::consts::PI;

    /// docs/model.md §2 default depth profile (an estimate, not a measurement), inches.
    const DEPTH_X_IN: [f64; 14] = [
        0.0, 5.5, 11.45, 14.1, 18.4, 22.65, 27.0, 31.3, 32.98, 35.6, 38.2, 41.6, 45.1, 48.48,
    ];
    const DEPTH_S_IN: [f64; 14] = [
        18.5, 17.2, 15.1, 13.8, 11.2, 8.6, 6.0, 3.6, 3.0, 2.4, 8.6, 15.5, 19.8, 21.5,
    ];
    /// Sea water, docs/model.md §2.
    const RHO: f64 = 1025.0;
    /// in·lbf in N·m (docs/model.md §1).
    const IN_LBF: f64 = 0.112984829;

    fn added_mass() -> AddedMass {
        let x: Vec<f64> = DEPTH_X_IN.iter().map(|v| v * IN).collect();
        let s: Vec<f64> = DEPTH_S_IN.iter().map(|v| v * IN).collect();
        AddedMass::new(&x, &s, RHO).unwrap()
    }

    fn lengths() -> Vec<f64> {
        links().iter().map(|l| l.length).collect()
    }

    fn block_c(quadrature: Quadrature) -> ContinuousEbt<PrescribedBody> {
        let g = gait(THETA0);
        let motion = PrescribedBody::new(&links(), &g).unwrap();
        ContinuousEbt::new(motion, &added_mass(), &lengths(), g.speed, quadrature).unwrap()
    }

    fn vehicle() -> Vehicle {
        let m = added_mass();
        Vehicle {
            name: "VCUUV".into(),
            links: links(),
            rho: RHO,
            gait: gait(THETA0),
            depth: DepthProfile {
                x: m.knots().to_vec(),
                s: DEPTH_S_IN.iter().map(|v| v * IN).collect(),
            },
            added_mass_coefficient: 1.0,
            hydraulics: None,
            actuators: None,
            added_mass: None,
            forebody: None,
            drag: None,
            environment: geometry::Environment::none(),
            length_placeholder: None,
        }
    }

    #[test]
    fn added_mass_follows_the_depth_table() {
        // m_a = (π/4)ρs² at the knots; m_a' = (π/2)ρ s s' checked against a central
        // difference inside an interval (m_a is quadratic there, so the difference is exact
        // up to rounding, ~1e-16·m_a/h).
        let m = added_mass();
        for (x, s) in DEPTH_X_IN.iter().zip(DEPTH_S_IN) {
            let expected = 0.25 * PI * RHO * (s * IN).powi(2);
            assert!((m.per_length(x * IN) - expected).abs() < 1e-12 * expected);
            assert!((m.depth(x * IN) - s * IN).abs() < 1e-15);
        }
        let (x, h) = (20.0 * IN, 1e-6);
        let fd = (m.per_length(x + h) - m.per_length(x - h)) / (2.0 * h);
        assert!((m.slope(x) - fd).abs() < 1e-7 * m.slope(x).abs());
        // The jump of m_a' at a knot: right-continuous value.
        let knot = 35.6 * IN;
        assert!(m.slope(knot) > 0.0 && m.slope(knot - 1e-9) < 0.0);
    }

    #[test]
    fn bad_depth_profiles_are_rejected() {
        assert!(matches!(
            AddedMass::new(&[0.0], &[0.1], RHO),
            Err(LighthillError::InvalidDepthProfile(_))
        ));
        assert!(AddedMass::new(&[0.0, 0.0], &[0.1, 0.1], RHO).is_err());
        assert!(AddedMass::new(&[0.0, 1.0], &[0.1, -0.1], RHO).is_err());
        assert!(AddedMass::new(&[0.0, 1.0], &[0.1, f64::NAN], RHO).is_err());
        assert!(AddedMass::new(&[0.0, 1.0], &[0.1], RHO).is_err());
        assert!(matches!(
            AddedMass::new(&[0.0, 1.0], &[0.1, 0.1], 0.0),
            Err(LighthillError::InvalidDensity(_))
        ));
        // Too short for the body.
        let short = AddedMass::new(&[0.0, 1.0], &[0.1, 0.1], RHO).unwrap();
        let g = gait(THETA0);
        let motion = PrescribedBody::new(&links(), &g).unwrap();
        assert!(matches!(
            ContinuousEbt::new(motion, &short, &lengths(), g.speed, Quadrature::default()),
            Err(LighthillError::DepthCoverage { .. })
        ));
    }

    #[test]
    fn bad_settings_and_queries_are_rejected() {
        let g = gait(THETA0);
        let motion = PrescribedBody::new(&links(), &g).unwrap();
        let bad = Quadrature {
            points: 0,
            max_panel: 0.05,
        };
        assert!(matches!(
            ContinuousEbt::new(motion.clone(), &added_mass(), &lengths(), g.speed, bad),
            Err(LighthillError::InvalidQuadrature { .. })
        ));
        assert!(matches!(
            ContinuousEbt::new(
                motion,
                &added_mass(),
                &lengths(),
                -1.0,
                Quadrature::default()
            ),
            Err(LighthillError::InvalidSpeed(_))
        ));
        let c = block_c(Quadrature::default());
        assert!(matches!(
            c.torques(f64::NAN),
            Err(LighthillError::InvalidTime(_))
        ));
        assert!(matches!(
            c.torques_into(0.0, &mut [0.0; 3]),
            Err(LighthillError::BufferLength { .. })
        ));
        assert!(matches!(
            c.force_per_length(2.0, 0.0),
            Err(LighthillError::Station { .. })
        ));
        let mut v = vehicle();
        v.links.clear();
        assert!(matches!(
            continuous_torques(&v, 0.0),
            Err(LighthillError::Gait(GaitError::NoLinks))
        ));
    }

    /// A single rigid link (the fin alone, pivot at joint 1) of length `l` with depth
    /// `s(x) = s0 + s1·x`: hand-integrated torque. With y = θx, f = m_a(θ̈x + 2Uθ̇) +
    /// U m_a'(θ̇x + Uθ) and τ = θ̈∫x²m_a + 2Uθ̇∫x m_a + Uθ̇∫x²m_a' + U²θ∫x m_a', where
    /// ∫_0^l xⁿ m_a = (π/4)ρ[s0² lⁿ⁺¹/(n+1) + 2s0s1 lⁿ⁺²/(n+2) + s1² lⁿ⁺³/(n+3)] and
    /// ∫_0^l xⁿ m_a' = (π/2)ρ s1[s0 lⁿ⁺¹/(n+1) + s1 lⁿ⁺²/(n+2)].
    #[test]
    fn rigid_tapered_plate_matches_hand_integration() {
        let (l, s0, s1) = (0.4, 0.05, 0.3);
        let fin = vec![geometry::Link {
            mass: 1.0,
            inertia: 0.01,
            length: l,
            centroid: 0.1,
            lateral_centroid: 0.0,
        }];
        let g = gait(0.25);
        let motion = PrescribedBody::new(&fin, &g).unwrap();
        let depth = AddedMass::new(
            &[0.0, 0.5 * l, l],
            &[s0, s0 + s1 * 0.5 * l, s0 + s1 * l],
            RHO,
        )
        .unwrap();
        let ebt = ContinuousEbt::new(motion, &depth, &[l], g.speed, Quadrature::default()).unwrap();
        let ma = |n: i32| {
            let n1 = n as f64 + 1.0;
            0.25 * PI
                * RHO
                * (s0 * s0 * l.powf(n1) / n1
                    + 2.0 * s0 * s1 * l.powf(n1 + 1.0) / (n1 + 1.0)
                    + s1 * s1 * l.powf(n1 + 2.0) / (n1 + 2.0))
        };
        let dma = |n: i32| {
            let n1 = n as f64 + 1.0;
            0.5 * PI * RHO * s1 * (s0 * l.powf(n1) / n1 + s1 * l.powf(n1 + 1.0) / (n1 + 1.0))
        };
        let u = g.speed;
        for t in [0.0, 0.17, 0.61] {
            let fm = ebt.motion().fin();
            let (th, thd, thdd) = (fm.angle(t), fm.rate(t), fm.acceleration(t));
            let expected =
                thdd * ma(2) + 2.0 * u * thd * ma(1) + u * thd * dma(2) + u * u * th * dma(1);
            let tau = ebt.torques(t).unwrap()[0];
            // The integrand is a polynomial of degree 4 per piece: the 8-point rule is exact,
            // leaving rounding (1e-15 relative to the largest term).
            assert!(
                (tau - expected).abs() < 1e-12 * expected.abs().max(1.0),
                "{tau} {expected}"
            );
        }
        // Positive added inertia: a pure angular acceleration needs a torque of its sign.
        let still = Gait { speed: 0.0, ..g };
        let motion = PrescribedBody::new(&fin, &still).unwrap();
        let ebt = ContinuousEbt::new(motion, &depth, &[l], 0.0, Quadrature::default()).unwrap();
        let t = 0.1;
        let thdd = ebt.motion().fin().acceleration(t);
        assert!(ebt.torques(t).unwrap()[0] * thdd > 0.0);
    }

    /// The chord-fitted polyline, linearized as in block D (docs/model.md §5, eq. 2.21):
    /// y = Y_(k−1) + θ_k (x − x_k) on link k, Y_(k−1) = Σ_(j<k) l_j θ_j.
    struct Polyline {
        trajectory: JointTrajectory,
        stations: Vec<f64>,
        lengths: Vec<f64>,
    }

    impl Polyline {
        /// Absolute angles, rates, accelerations from the fitted series.
        fn absolute(&self, t: f64) -> [Vec<f64>; 3] {
            let s = self.trajectory.eval(t).unwrap();
            let cumulative = |v: &[f64]| {
                v.iter()
                    .scan(0.0, |acc, q| {
                        *acc += q;
                        Some(*acc)
                    })
                    .collect::<Vec<f64>>()
            };
            [cumulative(&s.q), cumulative(&s.qd), cumulative(&s.qdd)]
        }
    }

    impl BodyMotion for Polyline {
        fn kinematics(&self, x: f64, t: f64) -> LateralKinematics {
            let [th, thd, thdd] = self.absolute(t);
            let k = self.stations.partition_point(|&s| s < x).saturating_sub(1);
            let (mut y, mut yd, mut ydd) = (0.0, 0.0, 0.0);
            for j in 0..k {
                y += self.lengths[j] * th[j];
                yd += self.lengths[j] * thd[j];
                ydd += self.lengths[j] * thdd[j];
            }
            let arm = x - self.stations[k];
            LateralKinematics {
                y: y + th[k] * arm,
                dy_dt: yd + thd[k] * arm,
                dy_dx: th[k],
                d2y_dt2: ydd + thdd[k] * arm,
                d2y_dxdt: thd[k],
                d2y_dx2: 0.0,
            }
        }

        fn breakpoints(&self) -> Vec<f64> {
            self.stations.clone()
        }

        fn slope_jump(&self, x: f64, t: f64) -> f64 {
            let [th, _, _] = self.absolute(t);
            match self.stations.iter().position(|&s| s == x) {
                Some(k) if k > 0 => th[k] - th[k - 1],
                _ => 0.0,
            }
        }
    }

    /// `∫_(u0)^(u1) uⁿ (c0 + c1 u + c2 u²) du` exactly.
    fn poly_moment(n: i32, c: [f64; 3], u0: f64, u1: f64) -> f64 {
        (0..3)
            .map(|i| {
                let p = (n + i + 1) as f64;
                c[i as usize] * (u1.powf(p) - u0.powf(p)) / p
            })
            .sum()
    }

    /// Block D numerically (docs/model.md §5): per-link moments M_n = ∫_0^(l_k) uⁿ m_a du and
    /// N_n = ∫_0^(l_k) uⁿ m_a' du computed exactly from the piecewise-linear depth, then
    /// τ_i = Σ_(k≥i) [(Ÿ + 2Uθ̇_k)(M1 + dM0) + θ̈_k(M2 + dM1) + U(Ẏ + Uθ_k)(N1 + dN0) +
    /// Uθ̇_k(N2 + dN1)] + Σ_(k>i) d U² m_a(x_k) q_k (the joint terms, §5.4), where d = d_ik
    /// and Y = Y_(k−1).
    fn block_d(
        polyline: &Polyline,
        depth: &AddedMass,
        x_knots: &[f64],
        s_knots: &[f64],
        u: f64,
        t: f64,
    ) -> Vec<f64> {
        let n = polyline.lengths.len();
        let [th, thd, thdd] = polyline.absolute(t);
        let rho = depth.density();
        let mut moments = vec![[0.0f64; 6]; n];
        for (k, moment) in moments.iter_mut().enumerate() {
            let (a, b) = (
                polyline.stations[k],
                polyline.stations[k] + polyline.lengths[k],
            );
            for i in 0..x_knots.len() - 1 {
                let (lo, hi) = (x_knots[i].max(a), x_knots[i + 1].min(b));
                if hi <= lo {
                    continue;
                }
                let sigma = (s_knots[i + 1] - s_knots[i]) / (x_knots[i + 1] - x_knots[i]);
                let alpha = s_knots[i] + sigma * (a - x_knots[i]);
                let m = [
                    0.25 * PI * rho * alpha * alpha,
                    0.25 * PI * rho * 2.0 * alpha * sigma,
                    0.25 * PI * rho * sigma * sigma,
                ];
                let dm = [
                    0.5 * PI * rho * sigma * alpha,
                    0.5 * PI * rho * sigma * sigma,
                    0.0,
                ];
                for p in 0..3 {
                    moment[p] += poly_moment(p as i32, m, lo - a, hi - a);
                    moment[3 + p] += poly_moment(p as i32, dm, lo - a, hi - a);
                }
            }
        }
        (0..n)
            .map(|i| {
                (i..n)
                    .map(|k| {
                        let d = polyline.stations[k] - polyline.stations[i];
                        let [m0, m1, m2, n0, n1, n2] = moments[k];
                        // Ẏ_(k−1), Ÿ_(k−1) of joint k (Y itself does not enter f_k).
                        let lateral = |rates: &[f64]| -> f64 {
                            (0..k).map(|j| polyline.lengths[j] * rates[j]).sum()
                        };
                        let (yd, ydd) = (lateral(&thd), lateral(&thdd));
                        let joint = if k > i {
                            let x = polyline.stations[k];
                            d * u * u * depth.per_length(x) * (th[k] - th[k - 1])
                        } else {
                            0.0
                        };
                        (ydd + 2.0 * u * thd[k]) * (m1 + d * m0)
                            + thdd[k] * (m2 + d * m1)
                            + u * (yd + u * th[k]) * (n1 + d * n0)
                            + u * thd[k] * (n2 + d * n1)
                            + joint
                    })
                    .sum()
            })
            .collect()
    }

    #[test]
    fn continuous_torques_of_the_linearized_polyline_converge_to_block_d() {
        let g = gait(THETA0);
        let l = lengths();
        let polyline = || Polyline {
            trajectory: JointTrajectory::from_gait(&links(), &g).unwrap(),
            stations: l
                .iter()
                .scan(0.0, |s, v| {
                    let here = *s;
                    *s += v;
                    Some(here)
                })
                .collect(),
            lengths: l.clone(),
        };
        let x_knots: Vec<f64> = DEPTH_X_IN.iter().map(|v| v * IN).collect();
        let s_knots: Vec<f64> = DEPTH_S_IN.iter().map(|v| v * IN).collect();
        let depth = added_mass();
        let reference = polyline();
        let instants = [0.05, 0.33, 0.71];
        let expected: Vec<Vec<f64>> = instants
            .iter()
            .map(|&t| block_d(&reference, &depth, &x_knots, &s_knots, g.speed, t))
            .collect();
        let scale = expected
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        let error = |quadrature: Quadrature| {
            let ebt = ContinuousEbt::new(polyline(), &depth, &l, g.speed, quadrature).unwrap();
            instants
                .iter()
                .zip(&expected)
                .map(|(&t, e)| {
                    ebt.torques(t)
                        .unwrap()
                        .iter()
                        .zip(e)
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max)
                })
                .fold(0.0, f64::max)
        };
        // Midpoint rule (1 point per panel): the integrand is a degree-4 polynomial per piece,
        // so the error falls as h²; successive halvings must cut it by 4 (allow 3.6–4.4: each
        // piece gets ⌈width/h⌉ panels, so the panels only halve exactly in the limit).
        let errors: Vec<f64> = [0.01, 0.005, 0.0025, 0.00125]
            .iter()
            .map(|&h| {
                error(Quadrature {
                    points: 1,
                    max_panel: h,
                })
            })
            .collect();
        for pair in errors.windows(2) {
            let ratio = pair[0] / pair[1];
            assert!((3.6..=4.4).contains(&ratio), "{errors:?}");
        }
        // 3 points per panel integrate degree 5 exactly: agreement to rounding (1e-13 of the
        // peak torque, a few hundred nodes each carrying ~1e-16 relative error).
        let exact = error(Quadrature {
            points: 3,
            max_panel: 0.05,
        });
        assert!(exact < 1e-13 * scale, "{exact} vs scale {scale}");
        assert!(error(Quadrature::default()) < 1e-13 * scale);
    }

    #[test]
    fn block_c_quadrature_converges() {
        // Default rule: halving the panels changes the torques by less than 1e-12 of the peak
        // torque (the rule's truncation error is below rounding). A 2-point rule shows the
        // design order h⁴: successive changes shrink by 16 (allow 12–20).
        let instants = [0.0, 0.21, 0.58, 0.9];
        let run = |q: Quadrature| -> Vec<f64> {
            let c = block_c(q);
            instants
                .iter()
                .flat_map(|&t| c.torques(t).unwrap())
                .collect()
        };
        let coarse = run(Quadrature::default());
        let fine = run(Quadrature {
            points: 8,
            max_panel: 0.025,
        });
        let scale = coarse.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let change = coarse
            .iter()
            .zip(&fine)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(change < 1e-12 * scale, "{change} vs {scale}");
        let two_point: Vec<Vec<f64>> = [0.1, 0.05, 0.025]
            .iter()
            .map(|&h| {
                run(Quadrature {
                    points: 2,
                    max_panel: h,
                })
            })
            .collect();
        let diff = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        let ratio = diff(&two_point[0], &two_point[1]) / diff(&two_point[1], &two_point[2]);
        assert!((12.0..=20.0).contains(&ratio), "{ratio}");
    }

    #[test]
    fn block_c_is_periodic_and_odd_under_half_period_shift() {
        // f is linear in y, and y(x, t + T/2) = −y(x, t) on the spine and the fin alike.
        let c = block_c(Quadrature::default());
        for t in [0.07, 0.4, 0.66] {
            let a = c.torques(t).unwrap();
            let b = c.torques(t + 0.5).unwrap();
            let d = c.torques(t + 3.0).unwrap();
            for j in 0..4 {
                assert!((a[j] + b[j]).abs() < 1e-12 * a[j].abs().max(1.0));
                assert!((a[j] - d[j]).abs() < 1e-12 * a[j].abs().max(1.0));
            }
        }
    }

    #[test]
    fn prescribed_body_is_continuous_at_the_pivot() {
        let g = gait(THETA0);
        let body = PrescribedBody::new(&links(), &g).unwrap();
        let p = body.pivot();
        for t in [0.1, 0.5] {
            let before = body.kinematics(p - 1e-12, t);
            let after = body.kinematics(p + 1e-12, t);
            assert!((before.y - after.y).abs() < 1e-12);
            assert!((before.dy_dt - after.dy_dt).abs() < 1e-11);
            assert_eq!(after.dy_dx, body.fin().angle(t));
        }
    }

    #[test]
    fn vehicle_entry_point_matches_the_explicit_setup() {
        let v = vehicle();
        let c = block_c(Quadrature::default());
        for t in [0.0, 0.3] {
            assert_eq!(continuous_torques(&v, t).unwrap(), c.torques(t).unwrap());
        }
        // Report the peaks over a period (printed with --nocapture).
        let mut peaks = [0.0f64; 4];
        for j in 0..1000 {
            for (p, tau) in peaks.iter_mut().zip(c.torques(j as f64 / 1000.0).unwrap()) {
                *p = p.max(tau.abs());
            }
        }
        println!(
            "block C peaks: {peaks:?} N·m = {:?} in·lbf, nodes = {}",
            peaks.iter().map(|p| p / IN_LBF).collect::<Vec<_>>(),
            c.nodes()
        );
    }
}
