//! The default vehicle (docs/model.md §2), converted to SI, as fixed reference data for tests.
//!
//! The chain is Table 2.2 of the thesis. The depth profile is docs/model.md §2's *estimated*
//! default (yellowfin-tuna proportions pinned to the VCUUV's 19.54 in maximum depth), not a
//! measurement; it is used here only to exercise the reference model on a realistic shape.

use crate::error::Result;
use crate::reference::chain::{Chain, LinkParams};
use crate::reference::depth::Depth;

/// One pound-mass in kilograms (docs/model.md §1).
pub const LBM: f64 = 0.453_592_37;
/// One inch in metres (docs/model.md §1).
pub const INCH: f64 = 0.0254;
/// One lbm·in² in kg·m² (docs/model.md §1).
pub const LBM_IN2: f64 = 2.926_397e-4;
/// Sea-water density, kg/m³ (docs/model.md §2).
pub const SEA_WATER: f64 = 1025.0;

/// Table 2.2 rows: mass (lbm), inertia about the centroid (lbm·in²), length (in),
/// centroid from the proximal joint (in).
const TABLE_2_2: [[f64; 4]; 4] = [
    [58.6, 787.0, 11.45, 5.01],
    [18.2, 185.0, 11.20, 4.18],
    [4.32, 44.0, 10.33, 4.47],
    [1.69, 8.00, 15.50, 4.72],
];

/// docs/model.md §2 default depth profile: knot positions aft of joint 1 (in).
const DEPTH_X_IN: [f64; 14] = [
    0.0, 5.5, 11.45, 14.1, 18.4, 22.65, 27.0, 31.3, 32.98, 35.6, 38.2, 41.6, 45.1, 48.48,
];
/// docs/model.md §2 default depth profile: depths (in).
const DEPTH_S_IN: [f64; 14] = [
    18.5, 17.2, 15.1, 13.8, 11.2, 8.6, 6.0, 3.6, 3.0, 2.4, 8.6, 15.5, 19.8, 21.5,
];

/// The VCUUV's four-link tail (thesis Table 2.2), SI.
pub fn chain() -> Result<Chain> {
    Chain::new(
        TABLE_2_2
            .iter()
            .map(|&[m, ic, l, lc]| LinkParams {
                mass: m * LBM,
                inertia: ic * LBM_IN2,
                length: l * INCH,
                centroid: lc * INCH,
            })
            .collect(),
    )
}

/// The estimated default depth profile of docs/model.md §2 (an estimate, not a measurement), SI.
pub fn depth() -> Result<Depth> {
    Depth::new(
        DEPTH_X_IN.iter().map(|x| x * INCH).collect(),
        DEPTH_S_IN.iter().map(|s| s * INCH).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The profile ends at the tail tip 48.48 in = 11.45 + 11.20 + 10.33 + 15.50 in, and
    /// its knots include the joints 11.45, 22.65, 32.98 in (docs/model.md §2).
    #[test]
    fn profile_matches_chain() {
        let chain = chain().unwrap();
        let depth = depth().unwrap();
        assert!(depth.check_covers(chain.tail_length()).is_ok());
        for (offset, knot_in) in chain.joint_offsets().iter().zip([0.0, 11.45, 22.65, 32.98]) {
            // Tolerance: decimal inputs summed and scaled, a few ulps of 1 m.
            assert!((offset - knot_in * INCH).abs() < 1e-15);
        }
    }
}
