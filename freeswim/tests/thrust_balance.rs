//! The free swimmer's mean axial force balance against an estimate that shares nothing with
//! its equations (docs/model.md §11.5): Lighthill's small-amplitude thrust of the trailing
//! edge, the cross-flow drag's axial pull integrated along the body, and the axial friction
//! drag, all from the recorded base motion, the prescribed joint motion and the geometry.
//!
//! Over whole periods of a periodic motion the fluid momentum on the body returns to its
//! value, so the mean reactive force is what the trailing edge sheds: for a body whose nose
//! has no added mass (the VCUUV's depth is 0 there), Lighthill (1960, 1970) gives the mean
//! thrust T̄ = ½ m_a(L) ⟨ḣ² − U² h'²⟩, ḣ the trailing edge's lateral velocity across the
//! mean path, h' the tail's slope to it, U the mean speed, m_a(L) = C_a (π/4) ρ s(L)². The
//! resistive forces are the `[drag]` table's: the axial ½ ρ C_D S u₀|u₀| on the forebody's
//! axial speed u₀, and ½ ρ C_Dc s |w| w across every section, whose component along the
//! path is of third order in the amplitude. In steady swimming they balance:
//! T̄ + F̄_cross = D̄. A wrong sign or factor in a reactive term, the trailing-edge force or
//! the joints' kink flux moves the swimmer's thrust off Lighthill's (the twin drops the
//! kink flux: the thesis's treatment, which is not a consistent slender body).
//!
//! The cross-flow drag is not only a loss: on a body carrying a travelling wave it pushes
//! forward (the resistive thrust of Taylor 1952), so F̄_cross comes out positive.

use freeswim::swimming::{Outcome, SAMPLES_PER_PERIOD, Settings, swim};
use freeswim::{JointTerms, Medium};
use geometry::Vehicle;
use std::f64::consts::FRAC_PI_4;
use swim::gait::JointTrajectory;

/// Gait periods averaged over, at the end of the run.
const PERIODS: usize = 10;

/// Points per link (and on the forebody) of the cross-flow integral (composite Simpson).
const POINTS: usize = 400;

/// The mean forces along the mean path over the last [`PERIODS`] periods of `o`, N.
#[derive(Debug)]
struct Balance {
    /// Lighthill's trailing-edge thrust T̄.
    thrust: f64,
    /// The cross-flow drag's component along the path, F̄_cross (positive: a push forward).
    crossflow: f64,
    /// The axial friction drag D̄ (positive: against the motion).
    drag: f64,
    /// Mean speed U along the path, m/s.
    #[allow(dead_code)] // printed with the balance when a check fails
    speed: f64,
}

impl Balance {
    /// (T̄ + F̄_cross) / D̄: 1 in steady swimming.
    fn ratio(&self) -> f64 {
        (self.thrust + self.crossflow) / self.drag
    }
}

/// Velocity of the point `d` aft of a body's proximal point moving at `v` (m/s), the body at
/// world angle φ turning at φ̇: bodies point aft along −(cos φ, sin φ).
fn point_velocity(v: [f64; 2], d: f64, phi: f64, phi_rate: f64) -> [f64; 2] {
    [
        v[0] + d * phi_rate * phi.sin(),
        v[1] - d * phi_rate * phi.cos(),
    ]
}

/// The cross-flow force's component along `path` (a unit vector) on the stretch of a body
/// from `a` to `b` (m aft of its proximal point, which is `x0` aft of joint 1 on the depth
/// profile's axis), moving at `v` with angle φ and rate φ̇: −½ ρ C_Dc ∫ s |w| w (n·path),
/// n = (sin φ, −cos φ), w = v·n.
#[allow(clippy::too_many_arguments)]
fn crossflow(
    vehicle: &Vehicle,
    coefficient: f64,
    (a, b, x0): (f64, f64, f64),
    v: [f64; 2],
    phi: f64,
    phi_rate: f64,
    path: [f64; 2],
) -> f64 {
    let n = [phi.sin(), -phi.cos()];
    let along = n[0] * path[0] + n[1] * path[1];
    let h = (b - a) / POINTS as f64;
    let mut sum = 0.0;
    for i in 0..=POINTS {
        let d = a + i as f64 * h;
        let p = point_velocity(v, d, phi, phi_rate);
        let w = p[0] * n[0] + p[1] * n[1];
        let weight = match i {
            0 => 1.0,
            i if i == POINTS => 1.0,
            i if i % 2 == 1 => 4.0,
            _ => 2.0,
        };
        sum += weight * vehicle.depth.depth_at(x0 + d) * w.abs() * w;
    }
    -0.5 * vehicle.rho * coefficient * along * sum * h / 3.0
}

fn balance(v: &Vehicle, o: &Outcome) -> Balance {
    let tr = &o.trace;
    let last = tr.time.len() - 1;
    let first = last - PERIODS * SAMPLES_PER_PERIOD;
    // The mean path: joint 1's displacement over whole periods.
    let (dx, dy) = (tr.x[last] - tr.x[first], tr.y[last] - tr.y[first]);
    let speed = dx.hypot(dy) / (tr.time[last] - tr.time[first]);
    let alpha = dy.atan2(dx);
    let (path, normal) = ([alpha.cos(), alpha.sin()], [-alpha.sin(), alpha.cos()]);
    let n = v.links.len();
    let gait = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let tip = v.links.iter().map(|l| l.length).sum::<f64>();
    let s_tip = v.depth.depth_at(tip);
    let m_tip = v.added_mass_density() * FRAC_PI_4 * s_tip * s_tip;
    let nose = v.depth.x[0];
    let d = v.drag.unwrap();
    let (mut thrust, mut cross, mut drag) = (0.0, 0.0, 0.0);
    // Trapezoid over whole periods of periodic signals: every sample but the last, once.
    for i in first..last {
        let (t, psi, r) = (tr.time[i], tr.heading[i], tr.yaw_rate[i]);
        gait.eval_into(t, &mut q, &mut qd, &mut qdd).unwrap();
        let mut joint = [
            tr.surge[i] * psi.cos() - tr.sway[i] * psi.sin(),
            tr.surge[i] * psi.sin() + tr.sway[i] * psi.cos(),
        ];
        cross += crossflow(
            v,
            d.crossflow_coefficient,
            (nose, 0.0, 0.0),
            joint,
            psi,
            r,
            path,
        );
        let (mut phi, mut phi_rate, mut x0) = (psi, r, 0.0);
        for (k, link) in v.links.iter().enumerate() {
            phi += q[k];
            phi_rate += qd[k];
            let stretch = (0.0, link.length, x0);
            cross += crossflow(
                v,
                d.crossflow_coefficient,
                stretch,
                joint,
                phi,
                phi_rate,
                path,
            );
            joint = point_velocity(joint, link.length, phi, phi_rate);
            x0 += link.length;
        }
        let h_dot = joint[0] * normal[0] + joint[1] * normal[1];
        let slope = (phi - alpha).tan();
        thrust += 0.5 * m_tip * (h_dot * h_dot - speed * speed * slope * slope);
        let u0 = tr.surge[i];
        drag +=
            0.5 * v.rho * d.axial_coefficient * d.wetted_area * u0 * u0.abs() * (psi - alpha).cos();
    }
    let samples = (last - first) as f64;
    Balance {
        thrust: thrust / samples,
        crossflow: cross / samples,
        drag: drag / samples,
        speed,
    }
}

/// The calibrated VCUUV swum for `duration` s from `start` m/s, its kink flux as `terms`.
fn run(v: &Vehicle, duration: f64, start: f64, terms: JointTerms) -> Outcome {
    let mut s = Settings::of_vehicle(v, Medium::Water);
    s.duration = duration;
    s.initial_speed = start;
    s.joint_terms = terms;
    swim(v, &s).unwrap()
}

/// The VCUUV without cross-flow drag: the trailing edge's thrust alone balances the
/// friction drag, to 0.5 % (measured 0.13 % after 60 s from near the steady 0.927 m/s; the
/// rest is the slow approach to the steady speed and the amplitude's higher orders).
#[test]
fn without_cross_flow_lighthills_thrust_balances_the_friction_drag() {
    let mut v = Vehicle::vcuuv();
    let mut d = v.drag.unwrap();
    d.crossflow_coefficient = 0.0;
    v.drag = Some(d);
    let b = balance(&v, &run(&v, 60.0, 0.93, JointTerms::Kept));
    println!("{b:?}, ratio {}", b.ratio());
    assert_eq!(b.crossflow, 0.0);
    assert!(
        (b.ratio() - 1.0).abs() < 0.005,
        "{b:?}: ratio {}",
        b.ratio()
    );
}

/// The calibrated VCUUV as it swims (both drags), its default run: thrust plus the
/// cross-flow push balance the friction drag to 0.5 % (measured 0.1 %).
#[test]
fn the_calibrated_vehicle_balances_thrust_against_both_drags() {
    let v = Vehicle::vcuuv();
    let s = Settings::of_vehicle(&v, Medium::Water);
    let b = balance(&v, &swim(&v, &s).unwrap());
    println!("{b:?}, ratio {}", b.ratio());
    assert!(b.crossflow > 0.0, "{b:?}");
    assert!(
        (b.ratio() - 1.0).abs() < 0.005,
        "{b:?}: ratio {}",
        b.ratio()
    );
}

/// Twin: without the joints' kink flux the swimmer's thrust is no longer a slender body's,
/// and the balance misses by more than four times the tolerances above (measured 3.7 %).
#[test]
fn dropping_the_kink_flux_breaks_the_balance() {
    let mut v = Vehicle::vcuuv();
    let mut d = v.drag.unwrap();
    d.crossflow_coefficient = 0.0;
    v.drag = Some(d);
    let b = balance(&v, &run(&v, 60.0, 0.93, JointTerms::Dropped));
    println!("{b:?}, ratio {}", b.ratio());
    assert!((b.ratio() - 1.0).abs() > 0.02, "{b:?}: ratio {}", b.ratio());
}
