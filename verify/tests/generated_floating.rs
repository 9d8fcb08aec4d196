//! The floating-base functions `planar_chain!{…, base = floating}` emits (docs/model.md
//! §11.3), baked and with run-time parameters, against `freeswim`'s numeric rigid-body model
//! (Kane's form of Newton–Euler) and the independent floating-base CRBA/RNEA of
//! `verify::FloatingChain`, at random states and random geometries, to 1e-12 relative.

use freeswim::FreeBody;
use geometry::{Forebody, Link, Vehicle};
use nalgebra::{DMatrix, DVector};
use verify::{FloatingChain, LinkParams};

planar_chain::planar_chain! {
    name = vcuuv_floating,
    geometry = "../geometry/vcuuv.toml",
    functions = [inertia],
    base = floating,
}
planar_chain::planar_chain! { name = floating1, links = 1, functions = [inertia], base = floating }
planar_chain::planar_chain! { name = floating3, links = 3, functions = [inertia], base = floating }

/// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A random forebody and `n` random links (SI, within the ranges the validation accepts).
fn random_geometry(rng: &mut Lcg, n: usize) -> (Forebody, Vec<Link>) {
    let forebody = Forebody {
        mass: rng.range(5.0, 120.0),
        inertia: rng.range(0.2, 10.0),
        centroid: rng.range(0.0, 0.8),
    };
    let links = (0..n)
        .map(|_| {
            let length = rng.range(0.05, 0.6);
            Link {
                mass: rng.range(0.2, 30.0),
                inertia: rng.range(0.005, 2.0),
                length,
                centroid: rng.range(0.0, length),
                lateral_centroid: 0.0,
            }
        })
        .collect();
    (forebody, links)
}

/// The two numeric references, M and c at (Q, Q̇): freeswim's and the CRBA/RNEA's.
fn references(
    forebody: Forebody,
    links: &[Link],
    q: &[f64],
    qd: &[f64],
) -> [(DMatrix<f64>, DVector<f64>); 2] {
    let dof = links.len() + 3;
    let body = FreeBody::from_parts(forebody, links.to_vec());
    let (mut m, mut c) = (vec![0.0; dof * dof], vec![0.0; dof]);
    body.rigid(&body.frame(q, qd), &mut m, &mut c);
    let crba = FloatingChain {
        base_mass: forebody.mass,
        base_inertia: forebody.inertia,
        base_centroid: forebody.centroid,
        links: links
            .iter()
            .map(|l| LinkParams {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
            })
            .collect(),
    };
    [
        (DMatrix::from_row_slice(dof, dof, &m), DVector::from_vec(c)),
        (
            crba.mass_matrix(q),
            crba.inverse_dynamics(q, qd, &vec![0.0; dof]),
        ),
    ]
}

/// Largest disagreement of generated (H_f, c_f) with both references: H_f relative to the
/// reference's largest entry, c_f relative to the size of its terms, the larger of its
/// largest entry and |H_f|max |Q̇|max² (c_f = Σ h_ijk Q̇_j Q̇_k with |h_ijk| of the order of
/// H_f's entries; at states where the terms cancel, the two references themselves differ by
/// rounding of that size, not of |c_f|'s).
fn disagreement<const D: usize>(
    generated: ([[f64; D]; D], [f64; D]),
    forebody: Forebody,
    links: &[Link],
    q: &[f64; D],
    qd: &[f64; D],
) -> f64 {
    let h = DMatrix::from_fn(D, D, |i, j| generated.0[i][j]);
    let c = DVector::from_column_slice(&generated.1);
    let rate = qd.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    references(forebody, links, q, qd)
        .iter()
        .map(|(m, cr)| {
            let c_scale = cr.amax().max(m.amax() * rate * rate);
            ((&h - m).amax() / m.amax()).max((&c - cr).amax() / c_scale)
        })
        .fold(0.0, f64::max)
}

/// A random state: positions up to ±5 m, angles up to ±3 rad, rates up to ±4.
fn random_state<const D: usize>(rng: &mut Lcg) -> ([f64; D], [f64; D]) {
    let q = core::array::from_fn(|i| if i < 2 { 5.0 } else { 3.0 } * rng.range(-1.0, 1.0));
    let qd = core::array::from_fn(|_| 4.0 * rng.range(-1.0, 1.0));
    (q, qd)
}

/// The run-time modules at random geometries, and what a wrong geometry gives (the twin).
fn worst_runtime<const N: usize, const D: usize>(
    eval: impl Fn(Forebody, &[Link; N], &[f64; D], &[f64; D]) -> ([[f64; D]; D], [f64; D]),
    seed: u64,
) -> (f64, f64) {
    let mut rng = Lcg(seed);
    let (mut worst, mut twin) = (0.0_f64, f64::INFINITY);
    for _ in 0..40 {
        let (forebody, links) = random_geometry(&mut rng, N);
        let links: [Link; N] = links.try_into().unwrap();
        for _ in 0..10 {
            let (q, qd) = random_state::<D>(&mut rng);
            let g = eval(forebody, &links, &q, &qd);
            worst = worst.max(disagreement(g, forebody, &links, &q, &qd));
            // The twin: the references on a forebody whose centroid is 1 % further forward.
            let shifted = Forebody {
                centroid: forebody.centroid * 1.01 + 1e-3,
                ..forebody
            };
            twin = twin.min(disagreement(g, shifted, &links, &q, &qd));
        }
    }
    (worst, twin)
}

#[test]
fn runtime_floating_functions_agree_with_both_references_at_random_geometries() {
    let (worst, twin) = worst_runtime::<1, 4>(
        |f, l, q, qd| {
            let p = floating1::FloatingParams::new(&f, l).unwrap();
            (p.floating_inertia(q), p.floating_coriolis(q, qd))
        },
        3,
    );
    eprintln!("1 link: worst {worst:e}, twin {twin:e}");
    assert!(worst < 1e-12, "1 link: {worst:e}");
    assert!(twin > 1e-6, "1 link twin: {twin:e}");
    let (worst, twin) = worst_runtime::<3, 6>(
        |f, l, q, qd| {
            let p = floating3::FloatingParams::new(&f, l).unwrap();
            (p.floating_inertia(q), p.floating_coriolis(q, qd))
        },
        11,
    );
    eprintln!("3 links: worst {worst:e}, twin {twin:e}");
    assert!(worst < 1e-12, "3 links: {worst:e}");
    assert!(twin > 1e-6, "3 links twin: {twin:e}");
}

#[test]
fn baked_vcuuv_floating_functions_agree_with_both_references() {
    let v = Vehicle::vcuuv();
    let forebody = v.forebody.expect("the VCUUV geometry has a forebody");
    let mut other = forebody;
    other.mass *= 1.001;
    let mut rng = Lcg(29);
    let (mut worst, mut twin) = (0.0_f64, f64::INFINITY);
    for _ in 0..300 {
        let (q, qd) = random_state::<{ vcuuv_floating::FLOATING_DOF }>(&mut rng);
        let g = (
            vcuuv_floating::floating_inertia(&q),
            vcuuv_floating::floating_coriolis(&q, &qd),
        );
        worst = worst.max(disagreement(g, forebody, &v.links, &q, &qd));
        twin = twin.min(disagreement(g, other, &v.links, &q, &qd));
    }
    eprintln!("VCUUV: worst {worst:e}, twin {twin:e}");
    assert!(worst < 1e-12, "{worst:e}");
    // The twin: a forebody 0.1 % heavier is told apart.
    assert!(twin > 1e-5, "twin: {twin:e}");
}

#[test]
fn floating_params_reject_a_bad_forebody_naming_the_field() {
    let link = Link {
        mass: 1.0,
        inertia: 0.1,
        length: 0.3,
        centroid: 0.1,
        lateral_centroid: 0.0,
    };
    let bad = Forebody {
        mass: 10.0,
        inertia: -1.0,
        centroid: 0.2,
    };
    assert_eq!(
        floating1::FloatingParams::new(&bad, &[link]),
        Err(dynamics::ParamsError::Forebody {
            field: "inertia",
            value: -1.0
        })
    );
}

/// Integrates the baked VCUUV's free base in vacuum with the emitted H_f and c_f along a
/// prescribed joint motion, by RK4 with `steps` steps over `duration` s; `with_coriolis`
/// false drops c_f (the twin). Returns the largest drift of the linear momentum
/// (P_X, P_Y) and of the angular momentum about the world origin, L_O = (H_f Q̇)_ψ + x P_Y −
/// y P_X, each relative to its initial size.
fn momentum_drift(steps: usize, duration: f64, with_coriolis: bool) -> (f64, f64) {
    const D: usize = vcuuv_floating::FLOATING_DOF;
    let (amplitude, omega) = ([0.1, 0.2, 0.3, 0.4], 2.0 * std::f64::consts::PI);
    let joints = |t: f64| -> ([f64; 4], [f64; 4], [f64; 4]) {
        let phase = |j: usize| omega * t - 0.8 * j as f64;
        (
            core::array::from_fn(|j| amplitude[j] * phase(j).sin()),
            core::array::from_fn(|j| amplitude[j] * omega * phase(j).cos()),
            core::array::from_fn(|j| -amplitude[j] * omega * omega * phase(j).sin()),
        )
    };
    let full = |base: &[f64; 6], t: f64| -> ([f64; D], [f64; D], [f64; 4]) {
        let (q, qd, qdd) = joints(t);
        let mut big_q = [0.0; D];
        let mut big_qd = [0.0; D];
        big_q[..3].copy_from_slice(&base[..3]);
        big_qd[..3].copy_from_slice(&base[3..]);
        big_q[3..].copy_from_slice(&q);
        big_qd[3..].copy_from_slice(&qd);
        (big_q, big_qd, qdd)
    };
    // d/dt (x, y, ψ, ẋ, ẏ, ψ̇): H_bb ü_b = −(H_bq q̈ + c_b).
    let rate = |base: &[f64; 6], t: f64| -> [f64; 6] {
        let (q, qd, qdd) = full(base, t);
        let h = vcuuv_floating::floating_inertia(&q);
        let c = if with_coriolis {
            vcuuv_floating::floating_coriolis(&q, &qd)
        } else {
            [0.0; D]
        };
        let hbb = nalgebra::Matrix3::from_fn(|i, j| h[i][j]);
        let rhs = nalgebra::Vector3::from_fn(|i, _| {
            -c[i] - (0..4).map(|j| h[i][3 + j] * qdd[j]).sum::<f64>()
        });
        let a = hbb
            .lu()
            .solve(&rhs)
            .expect("the base's mass is positive definite");
        [base[3], base[4], base[5], a[0], a[1], a[2]]
    };
    let momentum = |base: &[f64; 6], t: f64| -> [f64; 3] {
        let (q, qd, _) = full(base, t);
        let h = vcuuv_floating::floating_inertia(&q);
        let p: [f64; 3] = core::array::from_fn(|i| (0..D).map(|j| h[i][j] * qd[j]).sum());
        [p[0], p[1], p[2] + base[0] * p[1] - base[1] * p[0]]
    };
    // Moving and turning at the start, so that both momenta are far from zero.
    let mut base = [0.3, -0.2, 0.5, 0.8, 0.1, 0.4];
    let p0 = momentum(&base, 0.0);
    let dt = duration / steps as f64;
    let (mut linear, mut angular) = (0.0_f64, 0.0_f64);
    for k in 0..steps {
        let t = k as f64 * dt;
        let add = |y: &[f64; 6], d: &[f64; 6], s: f64| -> [f64; 6] {
            core::array::from_fn(|i| y[i] + s * d[i])
        };
        let k1 = rate(&base, t);
        let k2 = rate(&add(&base, &k1, dt / 2.0), t + dt / 2.0);
        let k3 = rate(&add(&base, &k2, dt / 2.0), t + dt / 2.0);
        let k4 = rate(&add(&base, &k3, dt), t + dt);
        base = core::array::from_fn(|i| {
            base[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        });
        let p = momentum(&base, t + dt);
        let size = p0[0].hypot(p0[1]);
        linear = linear.max((p[0] - p0[0]).hypot(p[1] - p0[1]) / size);
        angular = angular.max((p[2] - p0[2]).abs() / p0[2].abs());
    }
    (linear, angular)
}

/// Issue 16's vacuum property on the emitted model: with no external force, the linear and
/// angular momentum stay constant along a prescribed joint motion, to the integrator's order
/// (halving the step divides the drift by about 2⁴); without c_f they do not.
#[test]
fn emitted_floating_model_conserves_momentum_in_vacuum() {
    let coarse = momentum_drift(500, 2.0, true);
    let fine = momentum_drift(1000, 2.0, true);
    eprintln!("momentum drift: dt = 4 ms {coarse:?}, dt = 2 ms {fine:?}");
    assert!(fine.0 < 1e-8 && fine.1 < 1e-8, "{fine:?}");
    for (c, f) in [(coarse.0, fine.0), (coarse.1, fine.1)] {
        assert!(c / f > 8.0, "fourth order: {c:e} → {f:e}");
    }
    let wrong = momentum_drift(1000, 2.0, false);
    assert!(wrong.0 > 1e-3 && wrong.1 > 1e-3, "without c_f: {wrong:?}");
}
