//! The emitted identification regressors (`general = [regressor, base_regressor]`,
//! docs/generator.md §14, docs/model.md §12) held to independent evaluations at random
//! states of random geometries, in both parameter modes:
//!
//! - Y against `ident::NumericRegressor` (the symbolic series with the lengths bound,
//!   evaluated term by term), to 1e-12 of each entry's size, measured as the sum of the
//!   magnitudes of its terms (the size rounding errors scale with, so an entry that
//!   cancels to nearly zero at some state is held to what its terms allow);
//! - Y π against the module's own `inverse_dynamics_hydro` (the hand-shaped template, a
//!   different form of the same torque), to 1e-12 of Σ_p |Y_ip π_p|;
//! - Y_B β against Y π, with β = K π from the exact base parameters (`ident`), likewise;
//! - Y against a regressor that shares nothing with the symbolic series: `verify`'s
//!   Newton–Euler and direct EBT integration, by the linearity of τ in π. For each link,
//!   three parameter changes (mass doubled at fixed centroid and inertia, centroid moved,
//!   inertia raised) span its (m, m·Lc, J) columns: Y Δπ must equal the difference of the
//!   Newton–Euler torques. For the water, τ_hydro = Y_h μ for the moments μ of random
//!   depth profiles (direct integration of the EBT force density); a continuous m_a has
//!   m_a(0) of link k+1 equal to m_a(l) of link k, so those two columns are held as their
//!   sum and the 4N + 1 other combinations one by one, by 4N + 1 random profiles.
//!
//! Each comparison has a twin showing that it fails on a wrong geometry or parameter.

use dynamics::{Link, Moments};
use generated::vcuuv_regressor;
use ident::NumericRegressor;
use proptest::prelude::*;
use std::sync::OnceLock;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::regressor::{Regressor, standard_values};

planar_chain::planar_chain! {
    name = chain2_regressor, links = 2,
    functions = [inverse_dynamics_hydro], general = [regressor, base_regressor],
}
planar_chain::planar_chain! {
    name = chain3_regressor, links = 3,
    functions = [inverse_dynamics_hydro], general = [regressor, base_regressor],
}
planar_chain::planar_chain! {
    name = chain5_regressor, links = 5,
    functions = [inverse_dynamics_hydro], general = [regressor, base_regressor],
}

/// Agreement tolerance, relative to the size of the compared quantity.
const REL: f64 = 1e-12;

/// The largest |got − want| / (REL · scale) over the entries: at most 1 when they agree.
#[track_caller]
fn worst(got: &[f64], want: &[f64], scale: &[f64]) -> f64 {
    assert!(got.len() == want.len() && want.len() == scale.len());
    got.iter()
        .zip(want)
        .zip(scale)
        .map(|((g, w), s)| {
            let d = (g - w).abs();
            if d == 0.0 { 0.0 } else { d / (REL * s) }
        })
        .fold(0.0, f64::max)
}

/// The symbolic regressor of `n` links, derived once per link count.
fn symbolic(n: usize) -> &'static Regressor {
    static DERIVED: OnceLock<Vec<Regressor>> = OnceLock::new();
    &DERIVED.get_or_init(|| {
        (1..=5)
            .map(|n| Regressor::derive(&Chain::new(n).unwrap()).unwrap())
            .collect()
    })[n - 1]
}

/// Σ |term| of every entry of Y (N × P row-major) at one state: the scale of its rounding.
fn magnitudes(lengths: &[f64], q: &[f64], qd: &[f64], qdd: &[f64], u: f64) -> Vec<f64> {
    let y = symbolic(lengths.len());
    let state = y.state();
    let z: Vec<f64> = qd.iter().chain(qdd).chain(q).chain([&u]).copied().collect();
    let length = |s: symbolic::Symbol| {
        y.chain
            .length
            .iter()
            .position(|&l| l == s)
            .map(|k| lengths[k])
    };
    y.matrix
        .iter()
        .map(|e| {
            e.bind(&length)
                .terms()
                .iter()
                .map(|t| {
                    let mut m = t.coeff.abs() * t.trig.eval(q).abs();
                    for (s, p) in t.mono.factors() {
                        let i = state.iter().position(|&x| x == s).unwrap();
                        m *= z[i].abs().powi(p as i32);
                    }
                    m
                })
                .sum::<f64>()
                .max(f64::MIN_POSITIVE)
        })
        .collect()
}

/// A matrix as its rows laid end to end.
fn flat<const C: usize>(m: &[[f64; C]]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// One evaluation of an emitted module: Y, Y_B (row-major) and `inverse_dynamics_hydro`.
struct Emitted {
    y: Vec<f64>,
    yb: Vec<f64>,
    tau: Vec<f64>,
}

/// The emitted functions at one state: `$call` is `module $m` (baked) or `params $p`.
macro_rules! emitted {
    (@call $f:ident, params $p:expr, $($a:expr),*) => { $p.$f($($a),*) };
    (@call $f:ident, module $m:ident, $($a:expr),*) => { $m::$f($($a),*) };
    ($kind:ident $m:tt, $q:expr, $qd:expr, $qdd:expr, $u:expr) => {{
        let (q, qd, qdd, u) = (&$q, &$qd, &$qdd, $u);
        Emitted {
            y: flat(&emitted!(@call regressor, $kind $m, q, qd, qdd, u)),
            yb: flat(&emitted!(@call base_regressor, $kind $m, q, qd, qdd, u)),
            tau: emitted!(@call inverse_dynamics_hydro, $kind $m, q, qd, qdd).to_vec(),
        }
    }};
}

/// What a comparison found: the worst ratio to the tolerance of each of the three checks.
#[derive(Debug)]
struct Agreement {
    /// Y against the numeric regressor.
    y: f64,
    /// Y π against `inverse_dynamics_hydro`.
    y_pi: f64,
    /// Y_B β against Y π.
    yb_beta: f64,
}

/// Compares an emitted evaluation at one state with the references for `lengths`, π and
/// β (π order and β order, SI).
#[allow(clippy::too_many_arguments)]
fn compare(
    e: &Emitted,
    reference: &NumericRegressor,
    pi: &[f64],
    beta: &[f64],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    u: f64,
) -> Agreement {
    let n = q.len();
    let (p, b) = (reference.standard_count(), reference.base_count());
    let mut y_ref = vec![0.0; n * p];
    reference.standard(q, qd, qdd, u, &mut y_ref);
    let y_scale = magnitudes(reference.lengths(), q, qd, qdd, u);
    let y_pi: Vec<f64> = (0..n)
        .map(|i| (0..p).map(|c| e.y[i * p + c] * pi[c]).sum())
        .collect();
    let y_pi_scale: Vec<f64> = (0..n)
        .map(|i| (0..p).map(|c| (e.y[i * p + c] * pi[c]).abs()).sum::<f64>())
        .collect();
    let yb_beta: Vec<f64> = (0..n)
        .map(|i| (0..b).map(|c| e.yb[i * b + c] * beta[c]).sum())
        .collect();
    let yb_scale: Vec<f64> = (0..n)
        .map(|i| {
            let s: f64 = (0..b).map(|c| (e.yb[i * b + c] * beta[c]).abs()).sum();
            s.max(y_pi_scale[i])
        })
        .collect();
    Agreement {
        y: worst(&e.y, &y_ref, &y_scale),
        y_pi: worst(&y_pi, &e.tau, &y_pi_scale),
        yb_beta: worst(&yb_beta, &y_pi, &yb_scale),
    }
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

/// The run-time module of `n` links (2, 3 or 5) at one state.
fn runtime(
    links: &[Link],
    moments: &[Moments],
    speed: f64,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    u: f64,
) -> Emitted {
    macro_rules! at {
        ($m:ident, $n:literal) => {{
            let p = $m::Params::new(
                links.try_into().unwrap(),
                moments.try_into().unwrap(),
                speed,
            )
            .unwrap();
            let arr = |v: &[f64]| <[f64; $n]>::try_from(v).unwrap();
            emitted!(params p, arr(q), arr(qd), arr(qdd), u)
        }};
    }
    match links.len() {
        2 => at!(chain2_regressor, 2),
        3 => at!(chain3_regressor, 3),
        5 => at!(chain5_regressor, 5),
        n => panic!("no {n}-link regressor module in this test"),
    }
}

/// The references of a geometry: the numeric regressor at its lengths, π and β.
fn references(links: &[Link], moments: &[Moments]) -> (NumericRegressor, Vec<f64>, Vec<f64>) {
    let lengths: Vec<f64> = links.iter().map(|l| l.length).collect();
    let reference = NumericRegressor::new(&lengths).unwrap();
    let pi = standard_values(links, moments);
    let beta = reference.base_values(&pi);
    (reference, pi, beta)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(24, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    /// Run-time modules of 2, 3 and 5 links: random links, added masses, speeds and states.
    #[test]
    fn runtime_regressors_agree_with_the_references(
        links in prop::collection::vec(link(), 5),
        ends in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 5),
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 5),
        speed in 0.0..2.0f64,
    ) {
        for n in [2usize, 3, 5] {
            let (links, mom) = (&links[..n], moments(&links[..n], &ends[..n]));
            let q: Vec<f64> = state[..n].iter().map(|s| s.0).collect();
            let qd: Vec<f64> = state[..n].iter().map(|s| s.1).collect();
            let qdd: Vec<f64> = state[..n].iter().map(|s| s.2).collect();
            let e = runtime(links, &mom, speed, &q, &qd, &qdd, speed);
            let (reference, pi, beta) = references(links, &mom);
            let a = compare(&e, &reference, &pi, &beta, &q, &qd, &qdd, speed);
            prop_assert!(a.y <= 1.0 && a.y_pi <= 1.0 && a.yb_beta <= 1.0, "n = {}: {:?}", n, a);
        }
    }

    /// The baked VCUUV module of `generated` at random states.
    #[test]
    fn baked_vcuuv_regressors_agree_with_the_references(
        state in prop::collection::vec((-1.5..1.5f64, -3.0..3.0f64, -10.0..10.0f64), 4),
    ) {
        let v = geometry::Vehicle::vcuuv();
        let moments = v.link_moments();
        let (reference, pi, beta) = references(&v.links, &moments);
        let q: [f64; 4] = core::array::from_fn(|j| state[j].0);
        let qd: [f64; 4] = core::array::from_fn(|j| state[j].1);
        let qdd: [f64; 4] = core::array::from_fn(|j| state[j].2);
        let u = v.gait.speed;
        let e = emitted!(module vcuuv_regressor, q, qd, qdd, u);
        let a = compare(&e, &reference, &pi, &beta, &q, &qd, &qdd, u);
        prop_assert!(a.y <= 1.0 && a.y_pi <= 1.0 && a.yb_beta <= 1.0, "{:?}", a);
    }
}

/// The baked module's constants are the geometry's: the names in π and β order, U, π and
/// β (computed here from the geometry and the exact base parameters).
#[test]
fn baked_constants_are_the_geometrys() {
    use vcuuv_regressor as m;
    let v = geometry::Vehicle::vcuuv();
    let moments = v.link_moments();
    let (reference, pi, beta) = references(&v.links, &moments);
    assert_eq!(m::REGRESSOR_PARAMETERS.to_vec(), reference.standard_names());
    let names: Vec<&str> = reference
        .base_parameters()
        .iter()
        .map(|b| b.name.as_str())
        .collect();
    assert_eq!(m::BASE_PARAMETERS.to_vec(), names);
    assert_eq!(m::BASE_FORMULAS[0], reference.base_parameters()[0].formula);
    assert_eq!(m::SPEED, v.gait.speed);
    assert_eq!(m::STANDARD_VALUES.to_vec(), pi);
    for (got, want) in m::BASE_VALUES.iter().zip(&beta) {
        assert!((got - want).abs() <= 1e-14 * want.abs(), "{got} vs {want}");
    }
}

/// The twins: each of the three comparisons fails when the reference is wrong by a little,
/// so the agreement above is not vacuous. A module evaluated against the reference of
/// lengths 0.1 % off fails the Y check; π with one inertia 0.1 % off fails Y π; β from K at
/// lengths 0.1 % off (its regrouped masses weighted by the wrong L²) fails Y_B β.
#[test]
fn the_comparisons_can_fail() {
    let links = [
        Link {
            mass: 4.0,
            inertia: 0.05,
            length: 0.3,
            centroid: 0.12,
            lateral_centroid: 0.0,
        },
        Link {
            mass: 2.5,
            inertia: 0.02,
            length: 0.25,
            centroid: 0.1,
            lateral_centroid: 0.0,
        },
        Link {
            mass: 1.5,
            inertia: 0.01,
            length: 0.2,
            centroid: 0.08,
            lateral_centroid: 0.0,
        },
    ];
    let mom = moments(&links, &[(20.0, 15.0), (15.0, 8.0), (8.0, 12.0)]);
    let (q, qd, qdd, u) = ([0.3, -0.5, 0.7], [1.1, -0.4, 2.0], [-3.0, 5.0, 1.5], 0.9);
    let e = runtime(&links, &mom, u, &q, &qd, &qdd, u);
    let (reference, pi, beta) = references(&links, &mom);
    let right = compare(&e, &reference, &pi, &beta, &q, &qd, &qdd, u);
    assert!(
        right.y <= 1.0 && right.y_pi <= 1.0 && right.yb_beta <= 1.0,
        "{right:?}"
    );

    let mut longer = links;
    longer[1].length *= 1.001;
    let (other, _, other_beta) = references(&longer, &mom);
    assert!(compare(&e, &other, &pi, &beta, &q, &qd, &qdd, u).y > 1.0);
    assert!(compare(&e, &reference, &pi, &other_beta, &q, &qd, &qdd, u).yb_beta > 1.0);

    let mut wrong_pi = pi.clone();
    let j2 = reference
        .standard_names()
        .iter()
        .position(|p| p == "J2")
        .unwrap();
    wrong_pi[j2] *= 1.001;
    assert!(compare(&e, &reference, &wrong_pi, &beta, &q, &qd, &qdd, u).y_pi > 1.0);
}

/// Gauss–Legendre nodes on [−1, 1], three points (exact to degree 5).
const GAUSS: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// The reference chain of `links`.
fn reference_chain(links: &[Link]) -> verify::Chain {
    verify::Chain::new(
        links
            .iter()
            .map(|l| verify::LinkParams {
                mass: l.mass,
                inertia: l.inertia,
                length: l.length,
                centroid: l.centroid,
            })
            .collect(),
    )
    .unwrap()
}

/// Per-link moments [∫ m_a, ∫ x m_a, ∫ x² m_a, m_a(0), m_a(l)] of a depth profile (x local
/// to each link), exact: m_a is quadratic between breakpoints, xⁿ m_a of degree ≤ 4.
fn profile_moments(links: &[Link], depth: &verify::Depth, rho: f64) -> Vec<Moments> {
    let ma = |x: f64| {
        let p = depth.positions();
        depth
            .added_mass_at(x.clamp(p[0], p[p.len() - 1]), rho)
            .unwrap()
    };
    let mut start = 0.0;
    links
        .iter()
        .map(|l| {
            let end = start + l.length;
            let mut cuts = vec![start];
            cuts.extend(
                depth
                    .positions()
                    .iter()
                    .copied()
                    .filter(|&k| k > start && k < end),
            );
            cuts.push(end);
            let mut m = [0.0; 5];
            for w in cuts.windows(2) {
                let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
                for (node, weight) in GAUSS {
                    let x = mid + half * node;
                    let f = weight * half * ma(x);
                    let local = x - start;
                    m[0] += f;
                    m[1] += f * local;
                    m[2] += f * local * local;
                }
            }
            m[3] = ma(start);
            m[4] = ma(end);
            start = end;
            Moments::from_array(m)
        })
        .collect()
}

/// The worst ratio to its tolerance of Y (N × P row-major, π order) held to Newton–Euler and
/// direct EBT integration (`verify`) for `links` at one state; at most 1 when they agree.
///
/// Mechanics: for link k and each change Δπ of its (m, m·Lc, J), Y Δπ against
/// τ_NE(changed) − τ_NE(links). Both sides are exact formulas in floating point, each
/// within 1e-12 of the size of its terms, Σ_p |Y_ip π_p| of each chain, so the tolerance is
/// 1e-12 of the sum of the two chains' sizes, twice (both sides). Water: Y_h μ against the
/// direct EBT torque of random depth profiles, to 1e-12 of Σ_p |Y_ip μ_p|, twice.
#[allow(clippy::too_many_arguments)]
fn against_independent(
    y: &[f64],
    links: &[Link],
    profiles: &[verify::Depth],
    rho: f64,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    u: f64,
) -> f64 {
    let n = links.len();
    let p = 8 * n;
    let vec = |v: &[f64]| nalgebra::DVector::from_column_slice(v);
    let (qv, qdv, qddv) = (vec(q), vec(qd), vec(qdd));
    let newton_euler =
        |l: &[Link]| verify::inverse_dynamics(&reference_chain(l), &qv, &qdv, &qddv).unwrap();
    let size = |pi: &[f64], i: usize| (0..p).map(|c| (y[i * p + c] * pi[c]).abs()).sum::<f64>();
    let none = vec![Moments::from_array([0.0; 5]); n];
    let base_pi = standard_values(links, &none);
    let base_tau = newton_euler(links);
    let mut worst_ratio = 0.0_f64;
    for k in 0..n {
        let l = links[k];
        let changes = [
            Link {
                mass: 2.0 * l.mass,
                ..l
            },
            Link {
                centroid: 0.5 * l.centroid + 0.25 * l.length,
                ..l
            },
            Link {
                inertia: 1.5 * l.inertia,
                ..l
            },
        ];
        for change in changes {
            let mut other = links.to_vec();
            other[k] = change;
            let pi = standard_values(&other, &none);
            let tau = newton_euler(&other);
            for i in 0..n {
                let y_dpi: f64 = (0..p).map(|c| y[i * p + c] * (pi[c] - base_pi[c])).sum();
                let want = tau[i] - base_tau[i];
                let tol = 2.0 * REL * (size(&pi, i) + size(&base_pi, i));
                worst_ratio = worst_ratio.max((y_dpi - want).abs() / tol);
            }
        }
    }
    let chain = reference_chain(links);
    for depth in profiles {
        let mu = standard_values(
            &vec![
                Link {
                    mass: 0.0,
                    inertia: 0.0,
                    length: 1.0,
                    centroid: 0.0,
                    lateral_centroid: 0.0,
                };
                n
            ],
            &profile_moments(links, depth, rho),
        );
        let tau = verify::ebt_torque(&chain, depth, rho, u, &qv, &qdv, &qddv).unwrap();
        for i in 0..n {
            let y_mu: f64 = (0..p).map(|c| y[i * p + c] * mu[c]).sum();
            let tol = 2.0 * REL * size(&mu, i);
            worst_ratio = worst_ratio.max((y_mu - tau[i]).abs() / tol);
        }
    }
    worst_ratio
}

/// 4N + 1 depth profiles over the tail of `links`: knots at the joints, at the tip and at
/// two points inside each link, depths from a fixed pseudo-random sequence. The m_a they
/// give span 6N + 1 functions (the squares and neighbouring products of the 3N + 1 hat
/// functions of s), so their per-link moments reach every combination a continuous m_a
/// can.
fn profiles(links: &[Link], seed: f64) -> Vec<verify::Depth> {
    let mut x = Vec::new();
    let mut start = 0.0;
    for l in links {
        x.extend([start, start + 0.34 * l.length, start + 0.7 * l.length]);
        start += l.length;
    }
    x.push(start);
    let n = links.len();
    (0..4 * n + 1)
        .map(|j| {
            let s = (0..x.len())
                .map(|k| 0.05 + 0.2 * (0.5 + 0.5 * ((j * x.len() + k) as f64 * 1.618 + seed).sin()))
                .collect();
            verify::Depth::new(x.clone(), s).unwrap()
        })
        .collect()
}

/// The emitted Y of the run-time modules of 2, 3 and 5 links against Newton–Euler and the
/// direct EBT integration, at a few random geometries and states.
#[test]
fn y_agrees_with_newton_euler_and_direct_ebt() {
    let mut seed = 0.37_f64;
    let mut next = || {
        seed = (seed * 9301.0 + 0.4927).fract();
        seed
    };
    for n in [2usize, 3, 5] {
        for _ in 0..3 {
            let links: Vec<Link> = (0..n)
                .map(|_| {
                    let length = 0.05 + 0.45 * next();
                    Link {
                        mass: 0.1 + 30.0 * next(),
                        inertia: 0.001 + 0.5 * next(),
                        length,
                        centroid: length * next(),
                        lateral_centroid: 0.0,
                    }
                })
                .collect();
            let mom = moments(&links, &vec![(10.0, 5.0); n]);
            let q: Vec<f64> = (0..n).map(|_| 3.0 * next() - 1.5).collect();
            let qd: Vec<f64> = (0..n).map(|_| 6.0 * next() - 3.0).collect();
            let qdd: Vec<f64> = (0..n).map(|_| 20.0 * next() - 10.0).collect();
            let u = 2.0 * next();
            let e = runtime(&links, &mom, u, &q, &qd, &qdd, u);
            let ratio = against_independent(
                &e.y,
                &links,
                &profiles(&links, next()),
                1000.0 + 30.0 * next(),
                &q,
                &qd,
                &qdd,
                u,
            );
            assert!(ratio <= 1.0, "n = {n}: {ratio} × the tolerance");
        }
    }
}

/// The twin: Y of the same module held to the references of a chain with one link 0.1 %
/// longer, or at a speed 1 % off, fails the independent comparison.
#[test]
fn the_independent_comparison_can_fail() {
    let links = [
        Link {
            mass: 4.0,
            inertia: 0.05,
            length: 0.3,
            centroid: 0.12,
            lateral_centroid: 0.0,
        },
        Link {
            mass: 2.5,
            inertia: 0.02,
            length: 0.25,
            centroid: 0.1,
            lateral_centroid: 0.0,
        },
        Link {
            mass: 1.5,
            inertia: 0.01,
            length: 0.2,
            centroid: 0.08,
            lateral_centroid: 0.0,
        },
    ];
    let mom = moments(&links, &[(20.0, 15.0), (15.0, 8.0), (8.0, 12.0)]);
    let (q, qd, qdd, u) = ([0.3, -0.5, 0.7], [1.1, -0.4, 2.0], [-3.0, 5.0, 1.5], 0.9);
    let e = runtime(&links, &mom, u, &q, &qd, &qdd, u);
    let right = against_independent(
        &e.y,
        &links,
        &profiles(&links, 0.2),
        1025.0,
        &q,
        &qd,
        &qdd,
        u,
    );
    assert!(right <= 1.0, "{right}");
    let mut longer = links;
    longer[1].length *= 1.001;
    let wrong = against_independent(
        &e.y,
        &longer,
        &profiles(&longer, 0.2),
        1025.0,
        &q,
        &qd,
        &qdd,
        u,
    );
    assert!(wrong > 1.0, "a 0.1 % longer link 2 passed: {wrong}");
    let fast = against_independent(
        &e.y,
        &links,
        &profiles(&links, 0.2),
        1025.0,
        &q,
        &qd,
        &qdd,
        1.01 * u,
    );
    assert!(fast > 1.0, "a speed 1 % off passed: {fast}");
}
