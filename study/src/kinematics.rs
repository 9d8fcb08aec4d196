//! The published values of the gait's desired joint trajectories (docs/model.md §3, thesis
//! §2.2 and Table 2.1), to set beside the trajectories the gait gives
//! ([`swim::gait::JointTrajectory`]).

/// The thesis's stated joint amplitudes (text of §2.2: "7–10° and 16°"), degrees, as text.
pub const THESIS_STATED_DEG: [&str; 4] = ["7–10", "7–10", "7–10", "16"];
/// Table 2.1: peak-to-peak caudal fin tip amplitude, body lengths.
pub const TABLE_2_1_TIP: f64 = 0.115;
/// Table 2.1: maximum angle of attack of the caudal fin, degrees.
pub const TABLE_2_1_ALPHA_DEG: f64 = 16.2;

/// The sample instants `t_k = k / rate` (s) for `k = 0, 1, …` up to and including `cycles`
/// periods of length `period` (s), to within a part in 10⁹ of a sample interval. The inputs
/// are not checked: the command line checks its flags first (`--cycles`, `--rate`, the sample
/// limit).
#[must_use]
pub fn samples(period: f64, cycles: f64, rate: f64) -> Vec<f64> {
    let intervals = (cycles * period * rate + 1e-9).floor() as usize;
    (0..=intervals).map(|k| k as f64 / rate).collect()
}
