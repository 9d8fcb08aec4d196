//! Inputs of the benchmarks: the VCUUV, generic tapered chains of any length, and rings of
//! precomputed joint states that the timing loops cycle through so that the optimizer can
//! neither hoist a call out of the loop nor specialise it to one input.

use geometry::{Link, Vehicle};

/// The VCUUV of the thesis (Table 2.2 links, docs/model.md §2 water and depth), SI.
pub fn vcuuv() -> Vehicle {
    Vehicle::vcuuv()
}

/// A generic fish-like chain of `n` links (n ≥ 1, SI): one metre long in total, equal link
/// lengths, the mass halving every quarter of the body from 40 kg for the whole chain,
/// centroids at 40 % of each link, and each link's centroidal inertia that of a uniform rod
/// of its mass and length. It stands in for an N-link design whose numbers do not matter
/// to the timing but must be physically sensible (positive definite H, conditioning
/// comparable to the VCUUV's).
pub fn tapered_chain(n: usize) -> Vec<Link> {
    let length = 1.0 / n as f64;
    let weights: Vec<f64> = (0..n)
        .map(|i| 0.5_f64.powf(4.0 * (i as f64 + 0.5) / n as f64))
        .collect();
    let total: f64 = weights.iter().sum();
    weights
        .iter()
        .map(|w| {
            let mass = 40.0 * w / total;
            Link {
                mass,
                inertia: mass * length * length / 12.0,
                length,
                centroid: 0.4 * length,
                lateral_centroid: 0.0,
            }
        })
        .collect()
}

/// One joint state of an N-link chain: angles q (rad), rates q̇ (rad/s), accelerations q̈
/// (rad/s²) and a torque τ (N·m) to feed forward dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState<const N: usize> {
    /// Joint angles, rad.
    pub q: [f64; N],
    /// Joint rates, rad/s.
    pub qd: [f64; N],
    /// Joint accelerations, rad/s².
    pub qdd: [f64; N],
    /// Joint torques, N·m.
    pub tau: [f64; N],
}

/// A fixed ring of pseudo-random joint states in the range a swimming tail visits
/// (|q| ≤ 0.6 rad, |q̇| ≤ 3 rad/s, |q̈| ≤ 20 rad/s², |τ| ≤ 20 N·m), reproducible from a seed.
/// Its length is a power of two so that stepping through it costs one AND, not a division.
#[derive(Debug, Clone, PartialEq)]
pub struct StateRing<const N: usize> {
    states: Vec<JointState<N>>,
}

/// SplitMix64 (Steele, Lea & Flood 2014): a tiny, well-distributed deterministic generator,
/// enough for benchmark inputs (no statistical claims rest on it).
fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    // Uniform in [−1, 1) from the top 53 bits.
    (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

impl<const N: usize> StateRing<N> {
    /// At least `len` states (rounded up to a power of two) from `seed`.
    pub fn new(len: usize, seed: u64) -> Self {
        let mut s = seed;
        let mut draw =
            |scale: f64| -> [f64; N] { core::array::from_fn(|_| scale * splitmix(&mut s)) };
        let states = (0..len.max(1).next_power_of_two())
            .map(|_| JointState {
                q: draw(0.6),
                qd: draw(3.0),
                qdd: draw(20.0),
                tau: draw(20.0),
            })
            .collect();
        StateRing { states }
    }

    /// The states, in ring order.
    pub fn states(&self) -> &[JointState<N>] {
        &self.states
    }

    /// State number `i` modulo the ring length.
    #[inline(always)]
    pub fn get(&self, i: usize) -> &JointState<N> {
        &self.states[i & (self.states.len() - 1)]
    }

    /// Number of states in the ring.
    pub fn len(&self) -> usize {
        self.states.len()
    }

    /// Always false: a ring holds at least one state.
    pub fn is_empty(&self) -> bool {
        self.states.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tapered_chain_is_valid_and_one_metre_long() {
        for n in [1, 2, 4, 8, 12, 16] {
            let links = tapered_chain(n);
            assert_eq!(links.len(), n);
            let length: f64 = links.iter().map(|l| l.length).sum();
            let mass: f64 = links.iter().map(|l| l.mass).sum();
            // Sums of n ≤ 16 positive terms: round-off is a few ulp.
            assert!((length - 1.0).abs() < 1e-14);
            assert!((mass - 40.0).abs() < 1e-12);
            assert!(links.windows(2).all(|w| w[1].mass < w[0].mass));
            assert!(
                links
                    .iter()
                    .all(|l| l.inertia > 0.0 && l.centroid < l.length)
            );
        }
    }

    #[test]
    fn ring_is_reproducible_bounded_and_wraps() {
        let a = StateRing::<4>::new(32, 1);
        assert_eq!(a, StateRing::<4>::new(32, 1));
        assert_ne!(a, StateRing::<4>::new(32, 2));
        assert_eq!(a.len(), 32);
        assert_eq!(a.get(33), a.get(1));
        for s in a.states() {
            assert!(s.q.iter().all(|x| x.abs() <= 0.6));
            assert!(s.qd.iter().all(|x| x.abs() <= 3.0));
        }
        assert_eq!(StateRing::<2>::new(0, 5).len(), 1);
        assert_eq!(StateRing::<2>::new(5, 5).len(), 8);
    }
}
