//! The thesis's special case: the forebody clamped and towed at the fixed speed U
//! (docs/model.md §11.3). At small amplitude the free model's joint torques are then the
//! fixed-base rigid torques plus the thesis's discrete elongated-body load Λ q̈ + Ω q̇ + E q
//! (docs/model.md §5.4), up to one documented difference: block D integrates by parts link
//! by link, so at every joint j the jump U q_j of the lateral velocity w enters through the
//! links' end values; the section-by-section theory has no such end terms. The free model's
//! stiffness is E + K with K_ij = U² m_a(x_j) (x_j − x_i) for i < j (zero otherwise), x the
//! joints' stations: Λ and Ω agree exactly.

use dynamics::Dynamics;
use freeswim::{Medium, Swimmer};
use geometry::Vehicle;

/// The joint torques of the free model with the base at joint 1 moving at `speed` along its
/// heading (ψ = 0), no base acceleration, and joint state (q, q̇, q̈).
fn towed(s: &Swimmer, speed: f64, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = q.len();
    let mut big_q = vec![0.0; 3];
    big_q.extend_from_slice(q);
    let mut big_qd = vec![speed, 0.0, 0.0];
    big_qd.extend_from_slice(qd);
    let e = s.equations(&big_q, &big_qd);
    (0..n)
        .map(|i| (0..n).map(|j| e.mass[(3 + i, 3 + j)] * qdd[j]).sum::<f64>() - e.force[3 + i])
        .collect()
}

/// Central difference in the amplitude ε of the towed torques: the linear part, to O(ε²).
fn linear(s: &Swimmer, speed: f64, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let eps = 1e-4;
    let scale = |v: &[f64], k: f64| v.iter().map(|x| k * x).collect::<Vec<f64>>();
    let plus = towed(s, speed, &scale(q, eps), &scale(qd, eps), &scale(qdd, eps));
    let minus = towed(
        s,
        speed,
        &scale(q, -eps),
        &scale(qd, -eps),
        &scale(qdd, -eps),
    );
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * eps))
        .collect()
}

fn setup() -> (Vehicle, Swimmer) {
    let mut v = Vehicle::vcuuv();
    // The thesis has no resistive drag; the towing force on the base does not reach the
    // joint rows, the cross-flow drag would (at second order in ε, odd in ε).
    let mut d = v.drag.unwrap();
    d.crossflow_coefficient = 0.0;
    v.drag = Some(d);
    let s = Swimmer::new(&v, Medium::Water).unwrap();
    (v, s)
}

#[test]
fn towed_at_fixed_speed_the_load_is_the_thesis_discrete_ebt() {
    let (v, s) = setup();
    let model = generated::vcuuv::Model;
    let n = 4;
    let u = v.gait.speed;
    let mut lambda = vec![0.0; n * n];
    let mut omega = vec![0.0; n * n];
    let mut stiff = vec![0.0; n * n];
    model.hydro(&mut lambda, &mut omega, &mut stiff);
    let mut h0 = vec![0.0; n * n];
    model.inertia(&[0.0; 4], &mut h0);
    // The concentrated jump terms of block D, from the added mass at each joint.
    let moments = v.link_moments();
    let mut stations = vec![0.0];
    for l in &v.links {
        stations.push(stations.last().unwrap() + l.length);
    }
    let mut kink = vec![0.0; n * n];
    for j in 1..n {
        let ma = moments[j].start;
        for i in 0..=j {
            kink[i * n + j] = u * u * ma * (stations[j] - stations[i]);
        }
    }
    let lscale = lambda
        .iter()
        .chain(&h0)
        .fold(0.0_f64, |m, x| m.max(x.abs()));
    let oscale = omega.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let escale = stiff.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    for j in 0..n {
        let mut unit = [0.0; 4];
        unit[j] = 1.0;
        let z = [0.0; 4];
        let a = linear(&s, u, &z, &z, &unit);
        let b = linear(&s, u, &z, &unit, &z);
        let c = linear(&s, u, &unit, &z, &z);
        for i in 0..n {
            let m = lambda[i * n + j] + h0[i * n + j];
            assert!(
                (a[i] - m).abs() / lscale < 1e-7,
                "Λ+H [{i}][{j}]: {} vs {m}",
                a[i]
            );
            let o = omega[i * n + j];
            assert!(
                (b[i] - o).abs() / oscale < 1e-7,
                "Ω [{i}][{j}]: {} vs {o}",
                b[i]
            );
            let e = stiff[i * n + j] + kink[i * n + j];
            assert!(
                (c[i] - e).abs() / escale < 1e-7,
                "E [{i}][{j}]: {} vs {e} (E {})",
                c[i],
                stiff[i * n + j]
            );
        }
    }
}

/// The twin: at another speed the thesis's matrices (built at the gait's U) no longer match.
#[test]
fn the_fixed_speed_check_sees_the_speed() {
    let (v, s) = setup();
    let model = generated::vcuuv::Model;
    let n = 4;
    let mut lambda = vec![0.0; n * n];
    let mut omega = vec![0.0; n * n];
    let mut stiff = vec![0.0; n * n];
    model.hydro(&mut lambda, &mut omega, &mut stiff);
    let z = [0.0; 4];
    let b = linear(&s, 0.5 * v.gait.speed, &z, &[0.0, 0.0, 0.0, 1.0], &z);
    let oscale = omega.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let worst = (0..n)
        .map(|i| (b[i] - omega[i * n + 3]).abs() / oscale)
        .fold(0.0_f64, f64::max);
    assert!(worst > 1e-2, "{worst}");
}
