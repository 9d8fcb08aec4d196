//! The generated module of this crate's own geometry against an independent rigid-body
//! computation written here, from the same file's link parameters: H = Σ mᵢ JᵢᵀJᵢ + Iᵢ aᵢᵀaᵢ
//! from the centroid Jacobians Jᵢ and the absolute-angle rows aᵢ, and c = Σ mᵢ Jᵢᵀ (J̇ᵢ q̇), the
//! centripetal acceleration of each centroid (a horizontal planar chain: no gravity, and a
//! planar body's angular momentum has no velocity-product term).

use fish_controller::{JOINTS, robot};

/// One link's parameters, SI.
struct Link {
    mass: f64,
    inertia: f64,
    length: f64,
    centroid: f64,
}

fn links() -> Vec<Link> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml");
    let v = geometry::Vehicle::from_path(path.as_ref()).unwrap();
    v.links
        .iter()
        .map(|l| Link {
            mass: l.mass,
            inertia: l.inertia,
            length: l.length,
            centroid: l.centroid,
        })
        .collect()
}

/// H and c of the chain `links` at (q, q̇), by centroid Jacobians.
fn reference(links: &[Link], q: &[f64], qd: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let n = links.len();
    let theta: Vec<f64> = q
        .iter()
        .scan(0.0, |s, x| {
            *s += x;
            Some(*s)
        })
        .collect();
    let omega: Vec<f64> = qd
        .iter()
        .scan(0.0, |s, x| {
            *s += x;
            Some(*s)
        })
        .collect();
    let mut h = vec![vec![0.0; n]; n];
    let mut c = vec![0.0; n];
    for (i, link) in links.iter().enumerate() {
        // Lever arm of absolute angle k in link i's centroid position.
        let arm = |k: usize| {
            if k < i {
                links[k].length
            } else {
                link.centroid
            }
        };
        // Column j of the centroid Jacobian: Σ over angles k ≥ j (up to i) of ∂p/∂θ_k.
        let column = |j: usize| {
            (j..=i).fold([0.0, 0.0], |acc, k| {
                [
                    acc[0] - arm(k) * theta[k].sin(),
                    acc[1] + arm(k) * theta[k].cos(),
                ]
            })
        };
        let jac: Vec<[f64; 2]> = (0..n)
            .map(|j| if j <= i { column(j) } else { [0.0, 0.0] })
            .collect();
        // J̇ q̇: −Σ_k arm_k ω_k² (cos θ_k, sin θ_k).
        let accel = (0..=i).fold([0.0, 0.0], |acc, k| {
            [
                acc[0] - arm(k) * omega[k].powi(2) * theta[k].cos(),
                acc[1] - arm(k) * omega[k].powi(2) * theta[k].sin(),
            ]
        });
        for r in 0..n {
            for s in 0..n {
                let rot = if r <= i && s <= i { link.inertia } else { 0.0 };
                h[r][s] += link.mass * (jac[r][0] * jac[s][0] + jac[r][1] * jac[s][1]) + rot;
            }
            c[r] += link.mass * (jac[r][0] * accel[0] + jac[r][1] * accel[1]);
        }
    }
    (h, c)
}

/// Largest difference between the generated (H, c) and `links`' reference, relative to the
/// largest entry, over a grid of states.
fn worst_difference(links: &[Link]) -> f64 {
    let mut worst: f64 = 0.0;
    for k in 0..50 {
        let x = k as f64;
        let q: [f64; JOINTS] = core::array::from_fn(|i| (1.3 * x + 0.7 * i as f64).sin() * 1.2);
        let qd: [f64; JOINTS] = core::array::from_fn(|i| (0.9 * x - 1.1 * i as f64).cos() * 3.0);
        let (h, c) = robot::inertia_and_coriolis(&q, &qd);
        let (h_ref, c_ref) = reference(links, &q, &qd);
        let scale_h = h_ref.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        let scale_c = c_ref
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()))
            .max(1e-300);
        for i in 0..JOINTS {
            worst = worst.max((c[i] - c_ref[i]).abs() / scale_c);
            for j in 0..JOINTS {
                worst = worst.max((h[i][j] - h_ref[i][j]).abs() / scale_h);
            }
        }
    }
    worst
}

#[test]
fn generated_h_and_c_equal_an_independent_rigid_body_computation() {
    let worst = worst_difference(&links());
    assert!(worst <= 1e-12, "relative difference {worst}");
}

/// The twin: the same comparison notices a 1 % error in one link's mass or inertia.
#[test]
fn the_comparison_sees_a_one_percent_parameter_error() {
    for (link, inertia) in [(0, false), (2, false), (1, true)] {
        let mut wrong = links();
        if inertia {
            wrong[link].inertia *= 1.01;
        } else {
            wrong[link].mass *= 1.01;
        }
        let worst = worst_difference(&wrong);
        assert!(worst > 1e-5, "link {link}: {worst}");
    }
}
