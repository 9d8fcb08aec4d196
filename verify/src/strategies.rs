//! Proptest strategies for random chains, depth profiles and joint states, shared by the
//! property tests of this crate and of crates that check generated code against it.
//!
//! Every generated value is valid by construction (positive masses, inertias and lengths,
//! centroids within their links, positive depths covering the tail), so the reference
//! functions never reject them. Ranges are physical and span the VCUUV (thesis Table 2.2:
//! 0.77–26.6 kg, 2.3e-3–0.23 kg·m², 0.26–0.39 m) by well over an order of magnitude.

use std::ops::RangeInclusive;

use nalgebra::DVector;
use proptest::prelude::*;

use crate::reference::chain::{Chain, LinkParams};
use crate::reference::depth::Depth;

/// A joint-space state: angles q (rad), rates q̇ (rad/s) and accelerations q̈ (rad/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Relative joint angles q, rad.
    pub q: DVector<f64>,
    /// Joint rates q̇, rad/s.
    pub qd: DVector<f64>,
    /// Joint accelerations q̈, rad/s².
    pub qdd: DVector<f64>,
}

/// Log-uniform values in [lo, hi] (both > 0): every decade equally likely.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..=hi.ln()).prop_map(f64::exp)
}

/// One random link: mass 0.05–50 kg, centroidal inertia 1e-4–0.5 kg·m², length 0.05–0.6 m
/// (all log-uniform), centroid uniform over [0, L] m.
pub fn link() -> impl Strategy<Value = LinkParams> {
    (
        log_uniform(0.05, 50.0),
        log_uniform(1e-4, 0.5),
        log_uniform(0.05, 0.6),
        0.0..=1.0_f64,
    )
        .prop_map(|(mass, inertia, length, fraction)| LinkParams {
            mass,
            inertia,
            length,
            centroid: fraction * length,
        })
}

/// A random valid chain whose number of links is drawn from `links` (use a sub-range of
/// 1..=16; counts outside it are rejected by [`Chain::new`] and filtered out).
pub fn chain(links: RangeInclusive<usize>) -> impl Strategy<Value = Chain> {
    proptest::collection::vec(link(), links).prop_filter_map("valid chain", |v| Chain::new(v).ok())
}

/// Relative joint angles of `n` joints, uniform in [−1, 1] rad.
pub fn angles(n: usize) -> impl Strategy<Value = DVector<f64>> {
    proptest::collection::vec(-1.0..=1.0_f64, n).prop_map(DVector::from_vec)
}

/// Joint rates of `n` joints, uniform in [−3, 3] rad/s.
pub fn rates(n: usize) -> impl Strategy<Value = DVector<f64>> {
    proptest::collection::vec(-3.0..=3.0_f64, n).prop_map(DVector::from_vec)
}

/// Joint accelerations of `n` joints, uniform in [−20, 20] rad/s².
pub fn accelerations(n: usize) -> impl Strategy<Value = DVector<f64>> {
    proptest::collection::vec(-20.0..=20.0_f64, n).prop_map(DVector::from_vec)
}

/// A random joint state of `n` joints (see [`angles`], [`rates`], [`accelerations`]).
pub fn state(n: usize) -> impl Strategy<Value = JointState> {
    (angles(n), rates(n), accelerations(n)).prop_map(|(q, qd, qdd)| JointState { q, qd, qdd })
}

/// A random chain (links drawn from `links`) together with a random state of its joints.
pub fn chain_and_state(links: RangeInclusive<usize>) -> impl Strategy<Value = (Chain, JointState)> {
    chain(links).prop_flat_map(|c| {
        let n = c.joints();
        (Just(c), state(n))
    })
}

/// Largest number of interior knots [`depth_for`] places at random positions.
const MAX_RANDOM_KNOTS: usize = 6;

/// A random positive depth profile covering the straight tail of `chain`: end knots at 0
/// and at Σ L (or, half the time, overhanging each end by up to 10 % of the tail), up to six
/// interior knots at random positions, half the time also knots exactly at the joints (as
/// in the VCUUV profile), and depths log-uniform in 0.005–0.5 m.
pub fn depth_for(chain: &Chain) -> impl Strategy<Value = Depth> + use<> {
    let tail = chain.tail_length();
    let joints: Vec<f64> = chain.joint_offsets().into_iter().skip(1).collect();
    let max_knots = 2 + MAX_RANDOM_KNOTS + joints.len();
    let overhang = prop_oneof![Just(0.0), 0.0..=0.1_f64];
    (
        overhang.clone(),
        overhang,
        proptest::collection::vec(0.0..1.0_f64, 0..=MAX_RANDOM_KNOTS),
        any::<bool>(),
        proptest::collection::vec(log_uniform(0.005, 0.5), max_knots),
    )
        .prop_filter_map(
            "distinct knots",
            move |(front, back, fractions, at_joints, depths)| {
                let mut x = vec![-front * tail, tail * (1.0 + back)];
                x.extend(fractions.iter().map(|f| f * tail));
                if at_joints {
                    x.extend(joints.iter().copied());
                }
                x.sort_by(f64::total_cmp);
                let s = depths[..x.len()].to_vec();
                Depth::new(x, s).ok()
            },
        )
}

/// A random chain (links drawn from `links`) with a random depth profile covering its tail.
pub fn chain_with_depth(links: RangeInclusive<usize>) -> impl Strategy<Value = (Chain, Depth)> {
    chain(links).prop_flat_map(|c| {
        let d = depth_for(&c);
        (Just(c), d)
    })
}

/// Water density, uniform in 990–1030 kg/m³ (fresh to sea water).
pub fn density() -> impl Strategy<Value = f64> {
    990.0..=1030.0_f64
}

/// Forward swimming speed U, uniform in 0–3 m/s (the VCUUV swims at about 1.4 m/s).
pub fn speed() -> impl Strategy<Value = f64> {
    0.0..=3.0_f64
}

/// A proptest configuration running `default` cases unless the environment variable
/// `PROPTEST_CASES` asks for another count (so CI can raise every property test at once).
///
/// # Panics
///
/// When `PROPTEST_CASES` is set but is not a whole number: a mistyped count must not
/// silently run the default.
pub fn config(default: u32) -> ProptestConfig {
    ProptestConfig {
        cases: cases(default),
        ..ProptestConfig::default()
    }
}

/// The number of property-test cases: `PROPTEST_CASES` when set, else `default`.
///
/// # Panics
///
/// When `PROPTEST_CASES` is set but is not a whole number.
pub fn cases(default: u32) -> u32 {
    match std::env::var("PROPTEST_CASES") {
        Ok(v) => v
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("PROPTEST_CASES = {v:?} is not a number of cases")),
        Err(_) => default,
    }
}
