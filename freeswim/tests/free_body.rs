//! The floating-base model against the fixed-base ones, and its conservation laws.

use dynamics::Dynamics;
use freeswim::swimming::{Settings, Steering, swim};
use freeswim::{Medium, Swimmer};
use geometry::Vehicle;
use models::{AnyChain, Parameters};

const STATES: [[f64; 4]; 3] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.12, -0.3, 0.45, -0.7],
    [-0.5, 0.25, -0.1, 1.1],
];
const RATES: [[f64; 4]; 3] = [
    [0.0, 0.0, 0.0, 0.0],
    [0.8, -1.2, 2.0, -3.1],
    [-1.5, 0.4, 1.7, 2.2],
];

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// With the base clamped (its rates zero), the joint rows of M and c are the fixed-base H(q)
/// and c(q, q̇) of the generated VCUUV module and of the loop model, at any base pose.
#[test]
fn clamping_the_base_recovers_the_fixed_base_h_and_c() {
    let v = Vehicle::vcuuv();
    let s = Swimmer::new(&v, Medium::Vacuum).unwrap();
    let any = AnyChain::new(&Parameters::from_vehicle(&v)).unwrap();
    let baked = generated::vcuuv::Model;
    let models: [&dyn Dynamics; 2] = [&any, &baked];
    for (pose, (q, qd)) in [[0.0, 0.0, 0.0], [1.3, -0.4, 2.1], [-3.0, 7.0, -0.9]]
        .iter()
        .zip(STATES.iter().zip(&RATES))
    {
        let mut big_q = pose.to_vec();
        big_q.extend_from_slice(q);
        let mut big_qd = vec![0.0; 3];
        big_qd.extend_from_slice(qd);
        let e = s.equations(&big_q, &big_qd);
        for model in models {
            let mut h = [0.0; 16];
            let mut c = [0.0; 4];
            model.inertia_and_coriolis(q, qd, &mut h, &mut c);
            let hs = h.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let cs = c.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
            for i in 0..4 {
                for j in 0..4 {
                    let d = rel(e.mass[(3 + i, 3 + j)], h[i * 4 + j], hs);
                    assert!(d < 1e-13, "{}: H[{i}][{j}] {d}", model.evaluator());
                }
                // force = −c in vacuum.
                let d = rel(-e.force[3 + i], c[i], cs);
                assert!(
                    d < 1e-13,
                    "{}: c[{i}] {} vs {}",
                    model.evaluator(),
                    -e.force[3 + i],
                    c[i]
                );
            }
        }
    }
}

/// The twin: a forebody centroid moved changes the base rows but not the clamped joint rows,
/// while a tail link's mass changed by 1 % breaks the agreement the test above checks.
#[test]
fn clamping_check_has_teeth() {
    let v = Vehicle::vcuuv();
    let mut wrong = v.clone();
    wrong.links[2].mass *= 1.01;
    let s = Swimmer::new(&wrong, Medium::Vacuum).unwrap();
    let any = AnyChain::new(&Parameters::from_vehicle(&v)).unwrap();
    let mut q = vec![0.0; 3];
    q.extend_from_slice(&STATES[1]);
    let e = s.equations(&q, &[0.0; 7]);
    let mut h = [0.0; 16];
    any.inertia(&STATES[1], &mut h);
    let worst = (0..16)
        .map(|k| (e.mass[(3 + k / 4, 3 + k % 4)] - h[k]).abs() / h[0])
        .fold(0.0_f64, f64::max);
    assert!(worst > 1e-4, "{worst}");

    // The forebody half: its centroid 5 cm further forward moves the base rows of M (the
    // forebody's mass now sits farther from joint 1) and leaves the clamped joint rows the
    // fixed-base H, since the joints do not move the forebody.
    let mut forward = v.clone();
    forward
        .forebody
        .as_mut()
        .expect("the VCUUV has a forebody")
        .centroid += 0.05;
    let moved = Swimmer::new(&forward, Medium::Vacuum).unwrap();
    let right = Swimmer::new(&v, Medium::Vacuum).unwrap();
    let (e_moved, e_right) = (
        moved.equations(&q, &[0.0; 7]),
        right.equations(&q, &[0.0; 7]),
    );
    let scale = e_right.mass.amax();
    let joints = (0..16)
        .map(|k| (e_moved.mass[(3 + k / 4, 3 + k % 4)] - h[k]).abs() / h[0])
        .fold(0.0_f64, f64::max);
    assert!(joints < 1e-13, "clamped joint rows moved: {joints}");
    let base = (0..3)
        .flat_map(|i| (0..7).map(move |j| (i, j)))
        .map(|(i, j)| (e_moved.mass[(i, j)] - e_right.mass[(i, j)]).abs() / scale)
        .fold(0.0_f64, f64::max);
    assert!(
        base > 1e-3,
        "the base rows did not see the forebody centroid: {base}"
    );
}

/// In vacuum, with the joints moving along the gait and no external force, linear and angular
/// momentum stay at their initial values to RK4's accuracy over 5 s.
#[test]
fn vacuum_momentum_is_conserved_along_the_gait() {
    let v = Vehicle::vcuuv();
    let mut settings = Settings::of_vehicle(&v, Medium::Vacuum);
    settings.duration = 5.0;
    settings.steering = Steering::Bias(10f64.to_radians());
    let out = swim(&v, &settings).unwrap();
    assert!(
        out.summary.momentum_drift < 1e-6,
        "{}",
        out.summary.momentum_drift
    );
    // The check sees the motion: the parts carry momentum and the base recoils.
    assert!(out.trace.momentum_scale.iter().any(|s| *s > 1.0));
    assert!(out.summary.yaw_recoil > 1e-3);
    println!("vacuum drift {:e}", out.summary.momentum_drift);
}

/// The twin: an external force breaks the conservation, and the drift measure says so (water
/// with its drag and wake is such a force).
#[test]
fn momentum_drift_sees_an_external_force() {
    let v = Vehicle::vcuuv();
    let mut settings = Settings::of_vehicle(&v, Medium::Water);
    settings.duration = 2.0;
    let out = swim(&v, &settings).unwrap();
    assert!(
        out.summary.momentum_drift > 1e-3,
        "{}",
        out.summary.momentum_drift
    );
}

/// Linear-momentum drift `max |P(t) − P(0)| / max Σ m_k |v_k|` of the vacuum body along the gait for 2 s,
/// integrated here by RK4 from `Swimmer::equations` with the joints prescribed, the base
/// rows' velocity-product force multiplied by `coriolis` (1 for the true model).
fn vacuum_drift(coriolis: f64) -> f64 {
    let v = Vehicle::vcuuv();
    let s = Swimmer::new(&v, Medium::Vacuum).unwrap();
    let gait = swim::gait::JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
    let n = v.links.len();
    // y = [x, y, ψ, ẋ, ẏ, ψ̇]; the joints follow the gait.
    let full = |t: f64, y: &[f64; 6]| {
        let g = gait.eval(t).unwrap();
        let mut q = y[..3].to_vec();
        q.extend_from_slice(&g.q);
        let mut qd = y[3..].to_vec();
        qd.extend_from_slice(&g.qd);
        (q, qd, g.qdd)
    };
    let derivative = |t: f64, y: &[f64; 6]| -> [f64; 6] {
        let (q, qd, qdd) = full(t, y);
        let e = s.equations(&q, &qd);
        let mbb = nalgebra::Matrix3::from_fn(|i, j| e.mass[(i, j)]);
        let rhs = nalgebra::Vector3::from_fn(|i, _| {
            coriolis * e.force[i] - (0..n).map(|j| e.mass[(i, 3 + j)] * qdd[j]).sum::<f64>()
        });
        let a = mbb.lu().solve(&rhs).unwrap();
        [y[3], y[4], y[5], a[0], a[1], a[2]]
    };
    let momentum = |t: f64, y: &[f64; 6]| {
        let (q, qd, _) = full(t, y);
        let frame = s.body().frame(&q, &qd);
        s.body().momentum(&frame)
    };
    let h = 1e-3;
    let mut y = [0.0; 6];
    let p0 = momentum(0.0, &y);
    let (mut drift, mut scale) = (0.0_f64, 0.0_f64);
    for k in 0..2000 {
        let t = k as f64 * h;
        let add = |a: &[f64; 6], b: &[f64; 6], c: f64| -> [f64; 6] {
            std::array::from_fn(|i| a[i] + c * b[i])
        };
        let k1 = derivative(t, &y);
        let k2 = derivative(t + 0.5 * h, &add(&y, &k1, 0.5 * h));
        let k3 = derivative(t + 0.5 * h, &add(&y, &k2, 0.5 * h));
        let k4 = derivative(t + h, &add(&y, &k3, h));
        y = std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        let p = momentum(t + h, &y);
        let frame_scale = {
            let (q, qd, _) = full(t + h, &y);
            let frame = s.body().frame(&q, &qd);
            let f = s.body().forebody();
            let speed = |p: freeswim::body::Point| p.velocity[0].hypot(p.velocity[1]);
            let mut sc = f.mass * speed(frame.point(0, -f.centroid));
            for (k, l) in s.body().links().iter().enumerate() {
                sc += l.mass * speed(frame.point(k + 1, l.centroid));
            }
            sc
        };
        scale = scale.max(frame_scale);
        drift = drift.max((p[0] - p0[0]).hypot(p[1] - p0[1]));
    }
    drift / scale
}

/// The twin with a broken vacuum model: the same conservation check, on the body's own
/// equations integrated here, holds for the true model (to RK4's accuracy at 1 ms) and fails
/// when the base rows lose a tenth of their velocity-product force.
#[test]
fn momentum_drift_sees_a_broken_vacuum_model() {
    let right = vacuum_drift(1.0);
    assert!(right < 1e-6, "true model drifts: {right}");
    let broken = vacuum_drift(0.9);
    assert!(
        broken > 1e-3,
        "a broken velocity-product force conserves momentum: {broken}"
    );
    println!("vacuum drift: true {right:e}, broken {broken:e}");
}
