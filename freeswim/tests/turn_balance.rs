//! The free swimmer's turning against the momentum balances of the body and the water it
//! carries, computed from the recorded motion, the prescribed joints and the geometry alone
//! (docs/model.md §11.3–§11.5), none of the model's equations.
//!
//! Lighthill's elongated-body water carries the momentum `m_a w n` per unit length of the
//! body (`m_a` the section's added mass, `w` its lateral velocity through the water, `n` its
//! normal). The body and that water form one system whose only outside forces are those the
//! water cannot carry along the body: the momentum shed into the wake at the trailing edge,
//! `F_TE = −[m_a w u n − ½ m_a w² τ]` at the tip (`u` the tangential velocity, `τ` the
//! forward tangent), the axial friction drag at joint 1 and the cross-flow drag along every
//! section. The joints' actuators are internal. So, over any stretch of time, the system's
//! linear momentum P and its angular momentum L about the world's origin change by the
//! impulse of those forces and of their moments:
//!
//! `ΔP = ∫ F dt`, `ΔL = ∫ r × F dt`.
//!
//! **The turn rate.** Written in a frame that turns with the mean path at the rate Ω, the
//! lateral component of the first reads `∫ F·n̂ dt = Δp_lat + Ω ∫ p_ax dt`: the lateral push
//! the water gives is what turns the forward momentum (the centripetal balance). So
//! `Ω_est = (∫ F·n̂ dt − Δp_lat) / ∫ p_ax dt` is the turn rate the forces demand, and it must
//! equal the rate at which the heading turns. A wrong sign or factor in a reactive term, the
//! kinks' flux or the trailing-edge force moves Ω_est off the swimmer's own rate (the twin
//! drops the joints' kink flux, as the thesis's block D does).

use freeswim::swimming::{Outcome, SAMPLES_PER_PERIOD, Settings, Steering, swim};
use freeswim::{JointTerms, Medium};
use geometry::Vehicle;
use std::f64::consts::FRAC_PI_4;
use swim::gait::JointTrajectory;

/// Gait periods integrated over, at the end of the run.
const PERIODS: usize = 10;

/// Simpson panels per body (forebody and each link) for the water's momentum and the
/// cross-flow drag.
const PANELS: usize = 400;

/// Relative tolerance of the turn rate against the centripetal balance.
const RATE_TOLERANCE: f64 = 1e-4;

/// Tolerance of the angular-momentum balance, relative to ∫ |M| dt.
const ANGULAR_TOLERANCE: f64 = 1e-4;

/// The tail bias of the runs, degrees.
const BIAS_DEG: f64 = 10.0;

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// One rigid body of the swimmer at one instant: its proximal point, that point's velocity,
/// its world angle and rate. Its points lie `d` aft along `−(cos φ, sin φ)`.
#[derive(Debug, Clone, Copy)]
struct Body {
    origin: [f64; 2],
    velocity: [f64; 2],
    phi: f64,
    rate: f64,
}

impl Body {
    fn position(&self, d: f64) -> [f64; 2] {
        [
            self.origin[0] - d * self.phi.cos(),
            self.origin[1] - d * self.phi.sin(),
        ]
    }

    fn point_velocity(&self, d: f64) -> [f64; 2] {
        [
            self.velocity[0] + d * self.rate * self.phi.sin(),
            self.velocity[1] - d * self.rate * self.phi.cos(),
        ]
    }

    /// The lateral unit normal `n = (−sin φ, cos φ)` and the forward tangent `τ`.
    fn axes(&self) -> ([f64; 2], [f64; 2]) {
        (
            [-self.phi.sin(), self.phi.cos()],
            [self.phi.cos(), self.phi.sin()],
        )
    }
}

/// The system's momentum and the outside forces on it at one instant, world frame.
#[derive(Debug, Clone, Copy, Default)]
struct Instant {
    /// Linear momentum of the bodies and their water, kg·m/s.
    momentum: [f64; 2],
    /// Angular momentum about the world's origin, kg·m²/s.
    angular: f64,
    /// The outside force, N.
    force: [f64; 2],
    /// Its moment about the world's origin, N·m.
    moment: f64,
}

/// The bodies at sample `i` of `o`: the forebody, then the links.
fn bodies(v: &Vehicle, o: &Outcome, gait: &JointTrajectory, i: usize) -> Vec<Body> {
    let tr = &o.trace;
    let n = v.links.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    gait.eval_into(tr.time[i], &mut q, &mut qd, &mut qdd)
        .unwrap();
    let psi = tr.heading[i];
    let mut body = Body {
        origin: [tr.x[i], tr.y[i]],
        velocity: [
            tr.surge[i] * psi.cos() - tr.sway[i] * psi.sin(),
            tr.surge[i] * psi.sin() + tr.sway[i] * psi.cos(),
        ],
        phi: psi,
        rate: tr.yaw_rate[i],
    };
    let mut out = vec![body];
    // The bias is shared equally by the joints and is constant over the window (checked by
    // the caller), so it adds to the angles only.
    for k in 0..n {
        let previous = if k == 0 { 0.0 } else { v.links[k - 1].length };
        body = Body {
            origin: body.position(previous),
            velocity: body.point_velocity(previous),
            phi: body.phi + q[k] + tr.bias[i] / n as f64,
            rate: body.rate + qd[k],
        };
        out.push(body);
    }
    out
}

/// Composite Simpson weights for `PANELS` panels of width `h`.
fn simpson(j: usize, h: f64) -> f64 {
    let w = match j {
        0 => 1.0,
        j if j == PANELS => 1.0,
        j if j % 2 == 1 => 4.0,
        _ => 2.0,
    };
    w * h / 3.0
}

fn instant(v: &Vehicle, o: &Outcome, gait: &JointTrajectory, i: usize) -> Instant {
    let b = bodies(v, o, gait, i);
    let f = v.forebody.unwrap();
    let drag = v.drag.unwrap();
    let added = v.added_mass_density() * FRAC_PI_4;
    let mut s = Instant::default();
    let mut add_momentum = |at: [f64; 2], p: [f64; 2], spin: f64| {
        s.momentum[0] += p[0];
        s.momentum[1] += p[1];
        s.angular += cross(at, p) + spin;
    };
    // The rigid bodies: m v at the centroid, plus the spin I φ̇.
    add_momentum(
        b[0].position(-f.centroid),
        b[0].point_velocity(-f.centroid).map(|x| f.mass * x),
        f.inertia * b[0].rate,
    );
    for (k, link) in v.links.iter().enumerate() {
        assert_eq!(link.lateral_centroid, 0.0);
        let body = &b[k + 1];
        add_momentum(
            body.position(link.centroid),
            body.point_velocity(link.centroid).map(|x| link.mass * x),
            link.inertia * body.rate,
        );
    }
    // The water along each body: momentum m_a w n and the cross-flow drag −½ρC_Dc s|w|w n.
    let mut stretches = vec![(v.depth.x[0], 0.0, 0.0)];
    let mut x0 = 0.0;
    for link in &v.links {
        stretches.push((0.0, link.length, x0));
        x0 += link.length;
    }
    let (mut force, mut moment) = ([0.0; 2], 0.0);
    for (body, &(a, end, offset)) in b.iter().zip(&stretches) {
        let (n, _) = body.axes();
        let h = (end - a) / PANELS as f64;
        for j in 0..=PANELS {
            let d = a + j as f64 * h;
            let depth = v.depth.depth_at(offset + d);
            let r = body.position(d);
            let w = dot(body.point_velocity(d), n);
            let weight = simpson(j, h);
            let p = n.map(|x| weight * added * depth * depth * w * x);
            add_momentum(r, p, 0.0);
            let c = n.map(|x| {
                -0.5 * v.rho * drag.crossflow_coefficient * weight * depth * w.abs() * w * x
            });
            force = [force[0] + c[0], force[1] + c[1]];
            moment += cross(r, c);
        }
    }
    // The trailing edge sheds the water's momentum into the wake.
    let tail = b.last().unwrap();
    let tip = v.links.last().unwrap().length;
    let (n, tau) = tail.axes();
    let vt = tail.point_velocity(tip);
    let (w, u) = (dot(vt, n), dot(vt, tau));
    let s_tip = v.depth.depth_at(x0);
    let ma = added * s_tip * s_tip;
    let te = [0, 1].map(|k| -(ma * w * u * n[k] - 0.5 * ma * w * w * tau[k]));
    force = [force[0] + te[0], force[1] + te[1]];
    moment += cross(tail.position(tip), te);
    // The axial friction drag on the forebody's axial speed, at joint 1.
    let (_, tau0) = b[0].axes();
    let u0 = dot(b[0].velocity, tau0);
    let axial = -0.5 * v.rho * drag.axial_coefficient * drag.wetted_area * u0 * u0.abs();
    let ax = tau0.map(|x| axial * x);
    force = [force[0] + ax[0], force[1] + ax[1]];
    moment += cross(b[0].origin, ax);
    s.force = force;
    s.moment = moment;
    s
}

/// The balances over the last [`PERIODS`] periods of `o`.
#[derive(Debug)]
struct Turn {
    /// The heading's mean rate over the window, rad/s.
    measured: f64,
    /// The rate the centripetal balance demands, Ω_est, rad/s.
    estimated: f64,
    /// ΔL − ∫ M dt, kg·m²/s.
    angular_mismatch: f64,
    /// ∫ |M| dt, the scale of the moments' impulse, kg·m²/s.
    moment_scale: f64,
}

impl Turn {
    fn rate_error(&self) -> f64 {
        (self.estimated - self.measured).abs() / self.measured.abs()
    }
}

fn turn(v: &Vehicle, o: &Outcome) -> Turn {
    let tr = &o.trace;
    let last = tr.time.len() - 1;
    let first = last - PERIODS * SAMPLES_PER_PERIOD;
    assert!(
        (tr.bias[last] - tr.bias[first]).abs() < 1e-12,
        "the bias has not settled"
    );
    let gait = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
    let span = tr.time[last] - tr.time[first];
    let measured = (tr.heading[last] - tr.heading[first]) / span;
    let at: Vec<Instant> = (first..=last).map(|i| instant(v, o, &gait, i)).collect();
    // The mean path's frame turns at the measured rate; its axes at sample i.
    let frame = |i: usize| {
        let alpha = tr.heading[first] + measured * (tr.time[first + i] - tr.time[first]);
        ([alpha.cos(), alpha.sin()], [-alpha.sin(), alpha.cos()])
    };
    // Trapezoid in time (the window is whole periods of the gait).
    let h = span / (last - first) as f64;
    let trapezoid = |f: &dyn Fn(usize) -> f64| {
        let inner: f64 = (1..at.len() - 1).map(f).sum();
        h * (inner + 0.5 * (f(0) + f(at.len() - 1)))
    };
    let lateral_impulse = trapezoid(&|i| dot(at[i].force, frame(i).1));
    let forward_momentum = trapezoid(&|i| dot(at[i].momentum, frame(i).0));
    let lateral = |i: usize| dot(at[i].momentum, frame(i).1);
    let estimated = (lateral_impulse - (lateral(at.len() - 1) - lateral(0))) / forward_momentum;
    let angular_change = at[at.len() - 1].angular - at[0].angular;
    let moment_impulse = trapezoid(&|i| at[i].moment);
    Turn {
        measured,
        estimated,
        angular_mismatch: angular_change - moment_impulse,
        moment_scale: trapezoid(&|i| at[i].moment.abs()),
    }
}

/// `v` swum with a constant tail bias of `bias_deg` for the default duration, its kink flux
/// as `terms`.
fn run(v: &Vehicle, bias_deg: f64, terms: JointTerms) -> Outcome {
    let mut s = Settings::of_vehicle(v, Medium::Water);
    s.steering = Steering::Bias(bias_deg.to_radians());
    s.joint_terms = terms;
    swim(v, &s).unwrap()
}

/// With a tail bias of ±10° the calibrated VCUUV turns at the rate its forces demand: the
/// centripetal balance gives the measured turn rate (3.235 °/s) to 1e-4 relative, for either
/// sign (measured 1.7e-6: the quadratures' and the integrator's error).
#[test]
fn the_turn_rate_is_the_one_the_water_forces_demand() {
    let v = Vehicle::vcuuv();
    for bias in [BIAS_DEG, -BIAS_DEG] {
        let t = turn(&v, &run(&v, bias, JointTerms::Kept));
        println!(
            "bias {bias}°: {t:?}, {:.3} °/s vs {:.3} °/s",
            t.measured.to_degrees(),
            t.estimated.to_degrees()
        );
        assert!(t.measured.to_degrees().abs() > 1.0, "{t:?}");
        assert!(t.rate_error() < RATE_TOLERANCE, "bias {bias}°: {t:?}");
    }
}

/// The same balance at the as-printed reading, which turns faster (8.41 °/s; measured
/// 2.1e-6 relative).
#[test]
fn the_as_printed_vehicle_turns_at_the_rate_its_forces_demand() {
    let v = Vehicle::vcuuv_as_printed();
    let t = turn(&v, &run(&v, BIAS_DEG, JointTerms::Kept));
    println!("{t:?}");
    assert!(t.rate_error() < RATE_TOLERANCE, "{t:?}");
}

/// The angular momentum of the bodies and their water about the world's origin changes by
/// the impulse of the outside moments, to 1e-4 of that impulse's scale ∫ |M| dt (measured
/// 1.2e-5).
#[test]
fn the_angular_momentum_changes_by_the_moments_impulse() {
    let v = Vehicle::vcuuv();
    let t = turn(&v, &run(&v, BIAS_DEG, JointTerms::Kept));
    println!("{t:?}");
    assert!(
        t.angular_mismatch.abs() < ANGULAR_TOLERANCE * t.moment_scale,
        "{t:?}"
    );
}

/// Twin: without the joints' kink flux (the thesis's block D) the swimmer turns at a rate
/// its forces do not demand (measured 26 % off), and the angular momentum drifts from the
/// moments' impulse (10 % of its scale): both over a hundred times the tolerances above.
#[test]
fn dropping_the_kink_flux_breaks_the_turn_balance() {
    let v = Vehicle::vcuuv();
    let t = turn(&v, &run(&v, BIAS_DEG, JointTerms::Dropped));
    println!("{t:?}");
    assert!(t.rate_error() > 100.0 * RATE_TOLERANCE, "{t:?}");
    assert!(
        t.angular_mismatch.abs() > 100.0 * ANGULAR_TOLERANCE * t.moment_scale,
        "{t:?}"
    );
}
