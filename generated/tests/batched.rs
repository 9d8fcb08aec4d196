//! The eight-state (`_x8`) functions against their scalar twins (docs/generator.md §16):
//! lane k of `inertia_and_coriolis_x8`, `forward_dynamics_x8`, `forward_dynamics_hydro_x8`
//! and of the derivatives (`inverse_dynamics_derivatives_x8`,
//! `forward_dynamics_derivatives_x8`, each also `_hydro`) equals the scalar function on state k, for the baked VCUUV
//! and the run-time modules, at random states. The generator lifts the scalar statement
//! list lane by lane without re-association, so the expected agreement is bit for bit;
//! the assertion allows 1e-15 relative to the quantity's size (a few roundings of headroom) and a
//! second check counts how many entries differ in any bit at all (none expected).
//!
//! Angles are drawn both inside ±π/4 (the batch's fast sine/cosine path) and beyond it in
//! one lane only (the path where one state forces the whole batch through the reduction),
//! and well beyond (several turns).

use dynamics::{Link, Moments};
use generated::{chain1, chain3, chain4, chain8, vcuuv};

const REL: f64 = 1e-15;
const LANES: usize = 8;

/// A deterministic xorshift64 stream: uniform draws in [−scale, scale).
struct Draw(u64);

impl Draw {
    fn next(&mut self, scale: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        scale * ((self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0)
    }
    fn states<const N: usize>(&mut self, scale: f64) -> [[f64; LANES]; N] {
        core::array::from_fn(|_| core::array::from_fn(|_| self.next(scale)))
    }
}

/// Lane k of `got` (per entry: `got[e][k]`) against `want[k]` (flat entries of state k):
/// within `REL` of the largest entry of state k, and returns how many entries differ in
/// any bit.
#[track_caller]
fn agree(got: &[[f64; LANES]], want: &[Vec<f64>; LANES], what: &str) -> usize {
    let mut differing = 0;
    for (k, want) in want.iter().enumerate() {
        assert_eq!(got.len(), want.len());
        let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs())).max(1e-300);
        for (e, w) in want.iter().enumerate() {
            let g = got[e][k];
            assert!(
                (g - w).abs() <= REL * scale,
                "{what}[{e}] of state {k}: batched {g:e}, scalar {w:e} (scale {scale:e})"
            );
            differing += usize::from(g.to_bits() != w.to_bits());
        }
    }
    differing
}

/// State k of a structure-of-arrays input.
fn state<const N: usize>(x: &[[f64; LANES]; N], k: usize) -> [f64; N] {
    core::array::from_fn(|i| x[i][k])
}

/// Checks one module's three batched functions (`$batched`: H + c, FD, FD + EBT) against
/// its scalar ones (`$scalar`, the same order) at states drawn from `$draw`; returns how
/// many entries differ in any bit.
macro_rules! check_module {
    ($n:expr, $scalar:expr, $batched:expr, $draw:expr, $what:expr) => {{
        let draw: &mut Draw = $draw;
        let (ic, fd, fdh) = $scalar;
        let (ic_x8, fd_x8, fdh_x8) = $batched;
        let mut differing = 0;
        // Inside ±π/4, one lane beyond, and several turns.
        for (case, scale) in [(0, core::f64::consts::FRAC_PI_4), (1, 0.7), (2, 20.0)] {
            let mut q: [[f64; LANES]; $n] = draw.states(scale);
            if case == 1 {
                q[$n - 1][5] = 2.5;
            }
            let qd: [[f64; LANES]; $n] = draw.states(3.0);
            let tau: [[f64; LANES]; $n] = draw.states(50.0);
            let (h8, c8) = ic_x8(&q, &qd);
            let (fd8, fdh8) = (fd_x8(&q, &qd, &tau), fdh_x8(&q, &qd, &tau));
            let mut want_h: [Vec<f64>; LANES] = Default::default();
            let mut want_c: [Vec<f64>; LANES] = Default::default();
            let mut want_fd: [Vec<f64>; LANES] = Default::default();
            let mut want_fdh: [Vec<f64>; LANES] = Default::default();
            for k in 0..LANES {
                let (qk, qdk, tk) = (state(&q, k), state(&qd, k), state(&tau, k));
                let (h, c) = ic(&qk, &qdk);
                want_h[k] = h.iter().flatten().copied().collect();
                want_c[k] = c.to_vec();
                want_fd[k] = fd(&qk, &qdk, &tk).to_vec();
                want_fdh[k] = fdh(&qk, &qdk, &tk).to_vec();
            }
            let h8: Vec<[f64; LANES]> = h8.iter().flatten().copied().collect();
            differing += agree(&h8, &want_h, concat!($what, " H"));
            differing += agree(&c8, &want_c, concat!($what, " c"));
            differing += agree(&fd8, &want_fd, concat!($what, " forward_dynamics"));
            differing += agree(&fdh8, &want_fdh, concat!($what, " forward_dynamics_hydro"));
        }
        differing
    }};
}

#[test]
fn baked_vcuuv_lanes_are_the_scalar_results() {
    let mut draw = Draw(0x9E37_79B9_7F4A_7C15);
    let mut differing = 0;
    for _ in 0..200 {
        differing += check_module!(
            4,
            (
                vcuuv::inertia_and_coriolis,
                vcuuv::forward_dynamics,
                vcuuv::forward_dynamics_hydro
            ),
            (
                vcuuv::inertia_and_coriolis_x8,
                vcuuv::forward_dynamics_x8,
                vcuuv::forward_dynamics_hydro_x8
            ),
            &mut draw,
            "vcuuv"
        );
    }
    assert_eq!(differing, 0, "entries differing from the scalar bits");
}

/// Random links and the moments of a physical added mass linear along each link (as in
/// `agreement.rs`), so that H + Λ is positive definite.
fn random_chain<const N: usize>(draw: &mut Draw) -> ([Link; N], [Moments; N], f64) {
    let links: [Link; N] = core::array::from_fn(|_| {
        let length = 0.275 + draw.next(0.225);
        Link {
            mass: 15.05 + draw.next(14.95),
            inertia: 0.2505 + draw.next(0.2495),
            length,
            centroid: (0.5 + draw.next(0.5)) * length,
            lateral_centroid: 0.0,
        }
    });
    let moments = links.map(|l| {
        let (a, e) = (15.0 + draw.next(15.0), 15.0 + draw.next(15.0));
        let (len, b) = (l.length, (e - a) / l.length);
        Moments::from_array([
            a * len + b * len.powi(2) / 2.0,
            a * len.powi(2) / 2.0 + b * len.powi(3) / 3.0,
            a * len.powi(3) / 3.0 + b * len.powi(4) / 4.0,
            a,
            e,
        ])
    });
    (links, moments, 1.0 + draw.next(1.0))
}

macro_rules! check_runtime {
    ($module:ident, $n:expr, $draw:expr) => {{
        let draw: &mut Draw = $draw;
        let (links, moments, speed) = random_chain::<$n>(draw);
        let p = $module::Params::new(&links, &moments, speed).expect("a valid random chain");
        check_module!(
            $n,
            (
                |q: &[f64; $n], qd: &[f64; $n]| p.inertia_and_coriolis(q, qd),
                |q: &[f64; $n], qd: &[f64; $n], t: &[f64; $n]| p.forward_dynamics(q, qd, t),
                |q: &[f64; $n], qd: &[f64; $n], t: &[f64; $n]| p.forward_dynamics_hydro(q, qd, t)
            ),
            (
                |q: &[[f64; LANES]; $n], qd: &[[f64; LANES]; $n]| p.inertia_and_coriolis_x8(q, qd),
                |q: &[[f64; LANES]; $n], qd: &[[f64; LANES]; $n], t: &[[f64; LANES]; $n]| p
                    .forward_dynamics_x8(q, qd, t),
                |q: &[[f64; LANES]; $n], qd: &[[f64; LANES]; $n], t: &[[f64; LANES]; $n]| p
                    .forward_dynamics_hydro_x8(q, qd, t)
            ),
            draw,
            stringify!($module)
        )
    }};
}

#[test]
fn runtime_lanes_are_the_scalar_results() {
    let mut draw = Draw(0xD1B5_4A32_D192_ED03);
    let mut differing = 0;
    for _ in 0..50 {
        differing += check_runtime!(chain1, 1, &mut draw);
        differing += check_runtime!(chain3, 3, &mut draw);
        differing += check_runtime!(chain4, 4, &mut draw);
        differing += check_runtime!(chain8, 8, &mut draw);
    }
    assert_eq!(differing, 0, "entries differing from the scalar bits");
}

/// The run-time module with the VCUUV's numbers gives the baked module's batched results
/// to rounding (the two fold constants differently, as their scalar forms do).
#[test]
fn runtime_vcuuv_batch_is_the_baked_batch() {
    let p = models::Parameters::from_vehicle(&geometry::Vehicle::vcuuv());
    let links: [Link; 4] = p.links().try_into().expect("four links");
    let moments: [Moments; 4] = p.moments().try_into().expect("four links");
    let rt = chain4::Params::new(&links, &moments, p.speed()).expect("the VCUUV is valid");
    let mut draw = Draw(0x2545_F491_4F6C_DD1D);
    for _ in 0..50 {
        let q: [[f64; LANES]; 4] = draw.states(0.7);
        let qd: [[f64; LANES]; 4] = draw.states(3.0);
        let tau: [[f64; LANES]; 4] = draw.states(50.0);
        let (hb, cb) = vcuuv::inertia_and_coriolis_x8(&q, &qd);
        let (hr, cr) = rt.inertia_and_coriolis_x8(&q, &qd);
        let fb = vcuuv::forward_dynamics_hydro_x8(&q, &qd, &tau);
        let fr = rt.forward_dynamics_hydro_x8(&q, &qd, &tau);
        for k in 0..LANES {
            let lane = |x: &[[f64; LANES]]| x.iter().map(|v| v[k]).collect::<Vec<_>>();
            let hb: Vec<f64> = lane(&hb.concat());
            let hr: Vec<f64> = lane(&hr.concat());
            for (want, got, what) in [
                (hb, hr, "H"),
                (lane(&cb), lane(&cr), "c"),
                (lane(&fb), lane(&fr), "forward_dynamics_hydro"),
            ] {
                let scale = want.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
                for (w, g) in want.iter().zip(&got) {
                    assert!(
                        (w - g).abs() <= 1e-12 * scale,
                        "{what} of state {k}: {w} vs {g}"
                    );
                }
            }
        }
    }
}

/// The twin that shows the comparison can fail: one lane of the batched H perturbed by a
/// few ulps is caught.
#[test]
#[should_panic(expected = "batched")]
fn a_lane_off_by_a_few_ulps_is_caught() {
    let mut draw = Draw(7);
    let q: [[f64; LANES]; 4] = draw.states(0.7);
    let qd: [[f64; LANES]; 4] = draw.states(3.0);
    let (mut h8, _) = vcuuv::inertia_and_coriolis_x8(&q, &qd);
    h8[0][0][3] *= 1.0 + 64.0 * f64::EPSILON;
    let want: [Vec<f64>; LANES] = core::array::from_fn(|k| {
        let (h, _) = vcuuv::inertia_and_coriolis(&state(&q, k), &state(&qd, k));
        h.iter().flatten().copied().collect()
    });
    let h8: Vec<[f64; LANES]> = h8.iter().flatten().copied().collect();
    agree(&h8, &want, "H");
}

/// Lane k of a batched derivative function's outputs (`v[i][k]`, `m[i][j][k]`, flattened
/// row-major per output) against the scalar function on state k: bit for bit.
macro_rules! check_derivatives {
    ($n:expr, $scalar:expr, $batched:expr, $draw:expr, $what:expr) => {{
        let draw: &mut Draw = $draw;
        let (fwd, fwd_x8, inv, inv_x8) = ($scalar.0, $batched.0, $scalar.1, $batched.1);
        let mut differing = 0;
        for scale in [core::f64::consts::FRAC_PI_4, 0.7, 20.0] {
            let q: [[f64; LANES]; $n] = draw.states(scale);
            let qd: [[f64; LANES]; $n] = draw.states(3.0);
            let x: [[f64; LANES]; $n] = draw.states(50.0);
            let flat =
                |m: &[[[f64; LANES]; $n]; $n]| m.iter().flatten().copied().collect::<Vec<_>>();
            let (v8, a8, b8, c8) = fwd_x8(&q, &qd, &x);
            let (d8, e8) = inv_x8(&q, &qd, &x);
            let got: [Vec<[f64; LANES]>; 6] = [
                v8.to_vec(),
                flat(&a8),
                flat(&b8),
                flat(&c8),
                flat(&d8),
                flat(&e8),
            ];
            let mut want: [[Vec<f64>; LANES]; 6] = Default::default();
            for k in 0..LANES {
                let (qk, qdk, xk) = (state(&q, k), state(&qd, k), state(&x, k));
                let (v, a, b, c) = fwd(&qk, &qdk, &xk);
                let (d, e) = inv(&qk, &qdk, &xk);
                want[0][k] = v.to_vec();
                for (slot, m) in [(1, a), (2, b), (3, c), (4, d), (5, e)] {
                    want[slot][k] = m.iter().flatten().copied().collect();
                }
            }
            for (g, w) in got.iter().zip(&want) {
                differing += agree(g, w, $what);
            }
        }
        differing
    }};
}

#[test]
fn derivative_lanes_are_the_scalar_results() {
    let mut draw = Draw(0x6A09_E667_F3BC_C909);
    let mut differing = 0;
    for _ in 0..50 {
        differing += check_derivatives!(
            4,
            (
                vcuuv::forward_dynamics_hydro_derivatives,
                vcuuv::inverse_dynamics_hydro_derivatives
            ),
            (
                vcuuv::forward_dynamics_hydro_derivatives_x8,
                vcuuv::inverse_dynamics_hydro_derivatives_x8
            ),
            &mut draw,
            "vcuuv hydro derivatives"
        );
        differing += check_derivatives!(
            4,
            (
                vcuuv::forward_dynamics_derivatives,
                vcuuv::inverse_dynamics_derivatives
            ),
            (
                vcuuv::forward_dynamics_derivatives_x8,
                vcuuv::inverse_dynamics_derivatives_x8
            ),
            &mut draw,
            "vcuuv rigid derivatives"
        );
        let (links, moments, speed) = random_chain::<3>(&mut draw);
        let p = chain3::Params::new(&links, &moments, speed).expect("a valid random chain");
        type V = [[f64; LANES]; 3];
        differing += check_derivatives!(
            3,
            (
                |q: &[f64; 3], qd: &[f64; 3], t: &[f64; 3]| p
                    .forward_dynamics_hydro_derivatives(q, qd, t),
                |q: &[f64; 3], qd: &[f64; 3], a: &[f64; 3]| p
                    .inverse_dynamics_hydro_derivatives(q, qd, a)
            ),
            (
                |q: &V, qd: &V, t: &V| p.forward_dynamics_hydro_derivatives_x8(q, qd, t),
                |q: &V, qd: &V, a: &V| p.inverse_dynamics_hydro_derivatives_x8(q, qd, a)
            ),
            &mut draw,
            "chain3 hydro derivatives"
        );
    }
    assert_eq!(differing, 0, "entries differing from the scalar bits");
}
