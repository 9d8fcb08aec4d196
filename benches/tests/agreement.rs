//! The benchmarks compare like with like: on the benchmark inputs, the generated modules and
//! the CRBA/RNEA baseline (itself checked against `verify` in its unit tests) compute the
//! same H, c and forward dynamics.

use benches::baseline::Baseline;
use benches::fixtures::{StateRing, tapered_chain, vcuuv};
use benches::reference::SympyForm;
use nalgebra::SVector;

/// Relative max-norm difference.
fn rel(got: &[f64], want: &[f64]) -> f64 {
    let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    got.iter()
        .zip(want)
        .fold(0.0_f64, |m, (g, w)| m.max((g - w).abs()))
        / scale
}

// Two backward-stable evaluations of sums of O(N²) terms of similar size: 1e-12 relative
// (see the baseline's unit tests); forward dynamics loses a further cond(H) ≈ 1e2.
const REL: f64 = 1e-12;
const REL_FD: f64 = 1e-10;

#[test]
fn vcuuv_generated_matches_baseline() {
    let v = vcuuv();
    let (lambda, omega, stiffness) = generated::vcuuv::hydro();
    let bl = Baseline::<4>::new(&v.links)
        .unwrap()
        .with_hydrodynamics(&lambda, &omega, &stiffness)
        .unwrap();
    for s in StateRing::<4>::new(64, 0x5EED).states() {
        let (q, qd, tau) = (
            SVector::from(s.q),
            SVector::from(s.qd),
            SVector::from(s.tau),
        );
        let h: Vec<f64> = generated::vcuuv::inertia(&s.q).concat();
        assert!(rel(&h, bl.mass_matrix(&q).transpose().as_slice()) < REL);
        assert!(
            rel(
                &generated::vcuuv::coriolis(&s.q, &s.qd),
                bl.bias(&q, &qd).as_slice()
            ) < REL
        );
        let fd = generated::vcuuv::forward_dynamics_hydro(&s.q, &s.qd, &s.tau);
        assert!(
            rel(
                &fd,
                bl.forward_dynamics_hydro(&q, &qd, &tau).unwrap().as_slice()
            ) < REL_FD
        );
    }
}

macro_rules! chain_agrees {
    ($name:ident, $m:ident, $n:literal) => {
        #[test]
        fn $name() {
            use generated::$m as m;
            let links = tapered_chain($n);
            let params = m::Params::new(
                &core::array::from_fn(|i| links[i]),
                &[dynamics::Moments::default(); $n],
                0.0,
            )
            .unwrap();
            let bl = Baseline::<$n>::new(&links).unwrap();
            for s in StateRing::<$n>::new(16, $n).states() {
                let (q, qd, tau) = (
                    SVector::from(s.q),
                    SVector::from(s.qd),
                    SVector::from(s.tau),
                );
                let h: Vec<f64> = params.inertia(&s.q).concat();
                assert!(rel(&h, bl.mass_matrix(&q).transpose().as_slice()) < REL);
                assert!(rel(&params.coriolis(&s.q, &s.qd), bl.bias(&q, &qd).as_slice()) < REL);
                let fd = params.forward_dynamics(&s.q, &s.qd, &s.tau);
                assert!(rel(&fd, bl.forward_dynamics(&q, &qd, &tau).unwrap().as_slice()) < REL_FD);
            }
        }
    };
}

chain_agrees!(chain2_matches_baseline, chain2, 2);
chain_agrees!(chain4_matches_baseline, chain4, 4);
chain_agrees!(chain8_matches_baseline, chain8, 8);
chain_agrees!(chain12_matches_baseline, chain12, 12);
chain_agrees!(chain16_matches_baseline, chain16, 16);

/// Both SymPy C references compute the same H and c as the generated VCUUV module (and so,
/// by the test above, as the baseline): the performance comparison is like for like.
#[test]
fn sympy_references_match_generated() {
    for form in SympyForm::ALL {
        for s in StateRing::<4>::new(64, 0x5EED).states() {
            let (h_ref, c_ref) = form.inertia_and_coriolis(&s.q, &s.qd);
            let (h, c) = generated::vcuuv::inertia_and_coriolis(&s.q, &s.qd);
            assert!(
                rel(&h_ref.concat(), &h.concat()) < REL,
                "{form:?}: H at {s:?}"
            );
            assert!(rel(&c_ref, &c) < REL, "{form:?}: c at {s:?}");
        }
    }
}

/// The twin of the test above: the comparison detects a reference that is wrong by a
/// relative 1e-10 in one H entry or one c component.
#[test]
fn sympy_reference_check_detects_a_perturbed_entry() {
    let ring = StateRing::<4>::new(1, 0x5EED);
    let s = ring.get(0);
    let (h, c) = generated::vcuuv::inertia_and_coriolis(&s.q, &s.qd);
    let (mut h_bad, mut c_bad) = SympyForm::Lagranges.inertia_and_coriolis(&s.q, &s.qd);
    h_bad[1][2] *= 1.0 + 1e-10;
    assert!(rel(&h_bad.concat(), &h.concat()) > REL);
    c_bad[3] += 1e-10 * c.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(rel(&c_bad, &c) > REL);
}
