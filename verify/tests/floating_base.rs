//! The free-swimming model's rigid-body equations (freeswim, docs/model.md §11.3) against the
//! independent floating-base CRBA and RNEA of `verify::FloatingChain`, to 1e-12.

use freeswim::{Medium, Swimmer};
use geometry::Vehicle;
use verify::{FloatingChain, LinkParams};

fn reference(v: &Vehicle) -> FloatingChain {
    let f = v.forebody.expect("a forebody");
    FloatingChain {
        base_mass: f.mass,
        base_inertia: f.inertia,
        base_centroid: f.centroid,
        links: v
            .links
            .iter()
            .map(|l| LinkParams {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
            })
            .collect(),
    }
}

/// Deterministic pseudo-random numbers in [−1, 1) (a 64-bit LCG), so the states are varied
/// but reproducible.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Largest disagreement between freeswim's M and c and the reference's, relative to the
/// largest entry of each, over `count` states.
fn worst(v: &Vehicle, r: &FloatingChain, count: usize) -> f64 {
    let s = Swimmer::new(v, Medium::Vacuum).unwrap();
    let dof = s.body().dof();
    let mut rng = Lcg(17);
    let mut worst = 0.0_f64;
    for _ in 0..count {
        let q: Vec<f64> = (0..dof)
            .map(|i| if i < 2 { 5.0 } else { 3.0 } * rng.next())
            .collect();
        let qd: Vec<f64> = (0..dof).map(|_| 4.0 * rng.next()).collect();
        let qdd: Vec<f64> = (0..dof).map(|_| 10.0 * rng.next()).collect();
        let e = s.equations(&q, &qd);
        let m = r.mass_matrix(&q);
        let ms = m.amax();
        worst = worst.max((&e.mass - &m).amax() / ms);
        // Inverse dynamics: M Q̈ + c, with c = −force in vacuum.
        let id = r.inverse_dynamics(&q, &qd, &qdd);
        let ours = &e.mass * nalgebra::DVector::from_vec(qdd) - &e.force;
        worst = worst.max((&ours - &id).amax() / id.amax().max(ms));
    }
    worst
}

#[test]
fn freeswim_agrees_with_the_floating_base_crba_and_rnea() {
    let v = Vehicle::vcuuv();
    let w = worst(&v, &reference(&v), 200);
    assert!(w < 1e-12, "{w:e}");
    // And on a 2-link chain with a heavy, long forebody.
    let mut two = v.clone();
    two.links.truncate(2);
    let mut f = two.forebody.unwrap();
    f.mass *= 3.0;
    f.centroid *= 2.0;
    two.forebody = Some(f);
    let w = worst(&two, &reference(&two), 200);
    assert!(w < 1e-12, "{w:e}");
}

/// The twin: the reference with the forebody's centroid aft of joint 1 instead of forward
/// (a sign slip) is told apart, and so is one with link 2's inertia 1 % off.
#[test]
fn the_comparison_fails_on_a_wrong_reference() {
    let v = Vehicle::vcuuv();
    let mut r = reference(&v);
    r.base_centroid = -r.base_centroid;
    assert!(worst(&v, &r, 20) > 1e-3);
    let mut r = reference(&v);
    r.links[1].inertia *= 1.01;
    assert!(worst(&v, &r, 20) > 1e-5);
}
