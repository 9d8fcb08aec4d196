//! The general emission path (`codegen::general`) held to the symbolic reference: H, c, C
//! and inverse dynamics with and without the EBT, emitted from the relative-angle series as
//! plain sums of products (not the hand-shaped templates), agree with the series evaluated
//! term by term to 1e-12 relative, in both parameter modes, at random states and random
//! geometries.

use dynamics::{Dynamics, Link, Moments};
use models::{Parameters, SymbolicChain};
use proptest::prelude::*;

planar_chain::planar_chain! {
    name = vcuuv_general, geometry = "../geometry/vcuuv.toml", params = baked,
    functions = [inertia],
    general = [inertia, coriolis, coriolis_matrix, inverse_dynamics, inverse_dynamics_hydro],
}
planar_chain::planar_chain! {
    name = chain3_general, links = 3, functions = [inertia],
    general = [inertia, coriolis, coriolis_matrix, inverse_dynamics, inverse_dynamics_hydro],
}
planar_chain::planar_chain! {
    name = chain5_general, links = 5, functions = [inertia],
    general = [inertia, coriolis, coriolis_matrix, inverse_dynamics, inverse_dynamics_hydro],
}

#[track_caller]
fn close(got: &[f64], want: &[f64], what: &str) {
    let scale = want.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * scale,
            "{what}[{i}]: general path {g:e}, reference {w:e}"
        );
    }
}

/// The general path's five functions (as row-major vectors) against the reference.
fn check(general: [Vec<f64>; 5], r: &SymbolicChain, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = q.len();
    let (mut h, mut c, mut cm) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n * n]);
    let (mut tau, mut tau_h) = (vec![0.0; n], vec![0.0; n]);
    r.inertia(q, &mut h);
    r.coriolis(q, qd, &mut c);
    r.coriolis_matrix(q, qd, &mut cm);
    r.inverse_dynamics(q, qd, qdd, &mut tau);
    r.inverse_dynamics_hydro(q, qd, qdd, &mut tau_h);
    let [gh, gc, gcm, gtau, gtau_h] = general;
    close(&gh, &h, "H");
    close(&gc, &c, "c");
    close(&gcm, &cm, "C");
    close(&gtau, &tau, "τ");
    close(&gtau_h, &tau_h, "τ + EBT");
}

/// The five general-path functions at one state, as row-major vectors: `$($f)::*` is the
/// module path (baked) or `$p.` the `Params` value (run time).
macro_rules! general_of {
    (@call $f:ident, params $p:expr, $($a:expr),*) => { $p.$f($($a),*) };
    (@call $f:ident, module $m:ident, $($a:expr),*) => { $m::$f($($a),*) };
    ($kind:ident $m:tt, $q:expr, $qd:expr, $qdd:expr) => {{
        let (q, qd, qdd) = (&$q, &$qd, &$qdd);
        let flat = |m: &[[f64; _]]| m.iter().flatten().copied().collect::<Vec<f64>>();
        [
            flat(&general_of!(@call inertia_general, $kind $m, q, qd, qdd)),
            general_of!(@call coriolis_general, $kind $m, q, qd, qdd).to_vec(),
            flat(&general_of!(@call coriolis_matrix_general, $kind $m, q, qd, qdd)),
            general_of!(@call inverse_dynamics_general, $kind $m, q, qd, qdd).to_vec(),
            general_of!(@call inverse_dynamics_hydro_general, $kind $m, q, qd, qdd).to_vec(),
        ]
    }};
}

fn link() -> impl Strategy<Value = Link> {
    (0.1..30.0f64, 0.001..0.5f64, 0.05..0.5f64, 0.0..1.0f64).prop_map(
        |(mass, inertia, length, f)| Link {
            mass,
            inertia,
            length,
            centroid: f * length,
            lateral_centroid: 0.0,
        },
    )
}

/// Moments of an added mass linear along each link, m_a(0) = a, m_a(l) = e.
fn moments(links: &[Link], ends: &[(f64, f64)]) -> Vec<Moments> {
    links
        .iter()
        .zip(ends)
        .map(|(l, &(a, e))| {
            let (len, b) = (l.length, (e - a) / l.length);
            Moments::from_array([
                a * len + b * len.powi(2) / 2.0,
                a * len.powi(2) / 2.0 + b * len.powi(3) / 3.0,
                a * len.powi(3) / 3.0 + b * len.powi(4) / 4.0,
                a,
                e,
            ])
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(32, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    #[test]
    fn runtime_general_path_agrees_with_the_reference(
        links in prop::collection::vec(link(), 5),
        ends in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 5),
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 5),
        speed in 0.0..2.0f64,
    ) {
        for n in [3usize, 5] {
            let (links, mom) = (&links[..n], moments(&links[..n], &ends[..n]));
            let r = SymbolicChain::new(&Parameters::try_new(links.to_vec(), mom.clone(), speed).unwrap()).unwrap();
            let q: Vec<f64> = state[..n].iter().map(|s| s.0).collect();
            let qd: Vec<f64> = state[..n].iter().map(|s| s.1).collect();
            let qdd: Vec<f64> = state[..n].iter().map(|s| s.2).collect();
            let general = if n == 3 {
                let p = chain3_general::Params::new(links.try_into().unwrap(), mom.as_slice().try_into().unwrap(), speed).unwrap();
                let arr = |v: &[f64]| <[f64; 3]>::try_from(v).unwrap();
                general_of!(params p, arr(&q), arr(&qd), arr(&qdd))
            } else {
                let p = chain5_general::Params::new(links.try_into().unwrap(), mom.as_slice().try_into().unwrap(), speed).unwrap();
                let arr = |v: &[f64]| <[f64; 5]>::try_from(v).unwrap();
                general_of!(params p, arr(&q), arr(&qd), arr(&qdd))
            };
            check(general, &r, &q, &qd, &qdd);
        }
    }

    #[test]
    fn baked_general_path_agrees_with_the_reference(
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 4),
    ) {
        let r = SymbolicChain::new(&Parameters::from_vehicle(&geometry::Vehicle::vcuuv())).unwrap();
        let q: [f64; 4] = core::array::from_fn(|j| state[j].0);
        let qd: [f64; 4] = core::array::from_fn(|j| state[j].1);
        let qdd: [f64; 4] = core::array::from_fn(|j| state[j].2);
        check(general_of!(module vcuuv_general, q, qd, qdd), &r, &q, &qd, &qdd);
    }
}
