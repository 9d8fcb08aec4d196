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
