//! The emitted derivatives (`general = [derivatives]`, docs/model.md §15) held to the
//! symbolic reference: ∂τ/∂q and ∂τ/∂q̇, rigid and with the EBT, of the baked VCUUV and of
//! the run-time chains of 1 to 8 links (through `generated::Precompiled`, the modules
//! `fishdyn eval` runs) against `models::SymbolicChain`'s differentiated series evaluated
//! term by term, to 1e-12 of the largest entry (the sums are the same series associated
//! differently, as in `general.rs`); and the forward-dynamics derivatives against the
//! reference's, solved by the same formulas in nalgebra, to 1e-10 (the solve's loss of
//! κ(H) ≲ 1e2 on these chains on top of that), their q̈ bit for bit the module's
//! `forward_dynamics` (`_hydro`), whose factorization they share.

use dynamics::{Dynamics, Link, Moments};
use generated::Precompiled;
use models::{Parameters, SymbolicChain};
use proptest::prelude::*;

#[track_caller]
fn close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    let scale = want.iter().fold(1e-300_f64, |m, x| m.max(x.abs()));
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol * scale,
            "{what}[{i}]: generated {g:e}, reference {w:e}"
        );
    }
}

fn check(model: &dyn Dynamics, r: &SymbolicChain, q: &[f64], qd: &[f64], qdd: &[f64]) {
    let n = q.len();
    for hydro in [false, true] {
        let inv = |m: &dyn Dynamics| {
            let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
            if hydro {
                m.inverse_dynamics_hydro_derivatives(q, qd, qdd, &mut a, &mut b);
            } else {
                m.inverse_dynamics_derivatives(q, qd, qdd, &mut a, &mut b);
            }
            (a, b)
        };
        let ((ga, gb), (ra, rb)) = (inv(model), inv(r));
        close(&ga, &ra, 1e-12, &format!("dtau_dq (hydro {hydro})"));
        close(&gb, &rb, 1e-12, &format!("dtau_dqd (hydro {hydro})"));
        let mut tau = vec![0.0; n];
        r.inverse_dynamics(q, qd, qdd, &mut tau);
        let fwd = |m: &dyn Dynamics| {
            let mut x = vec![0.0; n];
            let (mut a, mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            if hydro {
                m.forward_dynamics_hydro_derivatives(q, qd, &tau, &mut x, &mut a, &mut b, &mut c);
            } else {
                m.forward_dynamics_derivatives(q, qd, &tau, &mut x, &mut a, &mut b, &mut c);
            }
            [x, a, b, c]
        };
        let got = fwd(model);
        for (k, (g, w)) in got.iter().zip(fwd(r).iter()).enumerate() {
            close(g, w, 1e-10, &format!("forward part {k} (hydro {hydro})"));
        }
        // The emitted derivatives solve with the forward dynamics' own factorization:
        // their q̈ is that function's, bit for bit.
        let mut plain = vec![0.0; n];
        if hydro {
            model.forward_dynamics_hydro(q, qd, &tau, &mut plain);
        } else {
            model.forward_dynamics(q, qd, &tau, &mut plain);
        }
        assert_eq!(
            got[0], plain,
            "q̈ of the derivatives (hydro {hydro}) is the forward dynamics'"
        );
    }
}

fn link() -> impl Strategy<Value = Link> {
    (0.5..20.0f64, 0.005..0.5f64, 0.1..0.5f64, 0.1..0.9f64).prop_map(
        |(mass, inertia, length, f)| Link {
            mass,
            inertia,
            length,
            centroid: f * length,
            lateral_centroid: 0.0,
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(16, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    #[test]
    fn runtime_derivatives_agree_with_the_reference(
        n in 1usize..=8,
        links in prop::collection::vec(link(), 8),
        ends in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 8),
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 8),
        speed in 0.0..2.0f64,
    ) {
        let links = &links[..n];
        let moments: Vec<Moments> = links
            .iter()
            .zip(&ends)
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
            .collect();
        let model = Precompiled::runtime(links, &moments, speed).unwrap();
        let r = SymbolicChain::new(&Parameters::try_new(links.to_vec(), moments, speed).unwrap()).unwrap();
        let q: Vec<f64> = state[..n].iter().map(|s| s.0).collect();
        let qd: Vec<f64> = state[..n].iter().map(|s| s.1).collect();
        let qdd: Vec<f64> = state[..n].iter().map(|s| s.2).collect();
        check(&model, &r, &q, &qd, &qdd);
    }

    #[test]
    fn baked_derivatives_agree_with_the_reference(
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 4),
    ) {
        let r = SymbolicChain::new(&Parameters::from_vehicle(&geometry::Vehicle::vcuuv())).unwrap();
        let q: Vec<f64> = state.iter().map(|s| s.0).collect();
        let qd: Vec<f64> = state.iter().map(|s| s.1).collect();
        let qdd: Vec<f64> = state.iter().map(|s| s.2).collect();
        check(&generated::vcuuv::Model, &r, &q, &qd, &qdd);
    }
}
