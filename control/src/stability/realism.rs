//! How a design compares with the hardware that must run it.
//!
//! [`sampled_loop_eigenvalues`] gives the eigenvalues of the digital controller's loop (zero-
//! order hold, velocity by backward difference) and [`lagged_loop_eigenvalues`] those of the
//! continuous loop with a first-order lag of each actuator's bandwidth in front of every
//! joint: the two ways in which poles far beyond the hardware's speed show up.

use nalgebra::{Complex, DMatrix};

use super::eigenvalues::{
    lagged_loop_eigenvalues, lowest_stable_rate, rightmost, sampled_loop_eigenvalues,
    spectral_radius,
};
use super::format::{complex, trim};

/// A sampled loop's stability at one rate ([`sampled_loop_eigenvalues`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledLoop {
    /// Sample rate, Hz.
    pub rate: f64,
    /// Its eigenvalue of largest modulus (dimensionless).
    pub eigenvalue: Complex<f64>,
    /// `|eigenvalue|`: the loop is stable when it is below 1.
    pub radius: f64,
    /// The continuous closed-loop poles (rad/s, upper half-plane) beyond `π·rate`.
    pub beyond_nyquist: Vec<Complex<f64>>,
    /// Lowest rate (Hz) at which the sampled loop is stable ([`lowest_stable_rate`]).
    pub stable_from: Option<f64>,
}

impl SampledLoop {
    /// The loop `u = −Kx` of `ẋ = Ax + Bu` sampled at `rate` Hz, with the continuous
    /// closed-loop poles `poles` (rad/s) for the Nyquist comparison. `None` if an eigenvalue
    /// iteration fails.
    pub fn assess(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        poles: &[Complex<f64>],
        rate: f64,
    ) -> Option<Self> {
        let z = sampled_loop_eigenvalues(a, b, k, rate)?;
        let (eigenvalue, radius) = spectral_radius(&z)?;
        let nyquist = std::f64::consts::PI * rate;
        let mut beyond_nyquist: Vec<Complex<f64>> = poles
            .iter()
            .filter(|l| l.norm() > nyquist && l.im >= 0.0)
            .copied()
            .collect();
        beyond_nyquist.sort_by(|x, y| y.re.total_cmp(&x.re));
        Some(Self {
            rate,
            eigenvalue,
            radius,
            beyond_nyquist,
            stable_from: lowest_stable_rate(a, b, k, rate),
        })
    }

    /// Whether the sampled loop is stable.
    pub fn is_stable(&self) -> bool {
        self.radius < 1.0
    }
}

/// How a design compares with the hardware that must run it: the closed loop's bandwidth
/// against the actuators' (when the vehicle states them) and against a digital controller's
/// sample rate. Bryson's cheap-control weights put poles at 10³–10⁴ rad/s, far beyond any
/// servovalve or servo motor; the same poles lie beyond a 100 Hz controller's Nyquist
/// frequency, which is why its sampled loop is unstable.
#[derive(Debug, Clone, PartialEq)]
pub struct Realism {
    /// The fastest closed-loop pole, rad/s.
    pub fastest: Complex<f64>,
    /// `|fastest|`: the design's closed-loop bandwidth, rad/s.
    pub closed_loop_bandwidth: f64,
    /// Each actuator's bandwidth `2π f`, rad/s, if stated.
    pub actuator_bandwidth: Option<Vec<f64>>,
    /// Eigenvalues of the loop with a first-order lag of each actuator's bandwidth
    /// ([`lagged_loop_eigenvalues`]), rad/s, if bandwidths are stated.
    pub lagged: Option<Vec<Complex<f64>>>,
    /// The loop sampled by a digital controller.
    pub digital: SampledLoop,
}

impl Realism {
    /// Assesses the design `u = −Kx` of `ẋ = Ax + Bu` with closed-loop poles `poles`
    /// (rad/s), actuator bandwidths `bandwidth_hz` (Hz, one per joint) if stated, and a
    /// digital controller at `rate` Hz. `None` if an eigenvalue iteration fails or there are
    /// no poles.
    pub fn assess(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        poles: &[Complex<f64>],
        bandwidth_hz: Option<&[f64]>,
        rate: f64,
    ) -> Option<Self> {
        let fastest = poles
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)))?;
        let actuator_bandwidth: Option<Vec<f64>> =
            bandwidth_hz.map(|hz| hz.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect());
        let lagged = match &actuator_bandwidth {
            Some(w) => Some(lagged_loop_eigenvalues(a, b, k, w)?),
            None => None,
        };
        Some(Self {
            fastest,
            closed_loop_bandwidth: fastest.norm(),
            actuator_bandwidth,
            lagged,
            digital: SampledLoop::assess(a, b, k, poles, rate)?,
        })
    }

    /// The slowest actuator: `(0-based joint, bandwidth in rad/s)`, if stated.
    pub fn slowest_actuator(&self) -> Option<(usize, f64)> {
        self.actuator_bandwidth.as_ref().and_then(|w| {
            w.iter()
                .copied()
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(&y.1))
        })
    }

    /// Whether the loop with the actuators' lags is stable (`None` without bandwidths).
    pub fn lagged_stable(&self) -> Option<bool> {
        self.lagged
            .as_ref()
            .map(|l| rightmost(l).is_none_or(|r| r.re < 0.0))
    }

    /// Whether the actuators can follow the design: its fastest pole within the slowest
    /// actuator's bandwidth and the lagged loop stable (`None` without bandwidths).
    pub fn followable(&self) -> Option<bool> {
        let (_, slowest) = self.slowest_actuator()?;
        Some(self.closed_loop_bandwidth <= slowest && self.lagged_stable() == Some(true))
    }

    /// The assessment in sentences (rad/s and Hz), for `fishdyn lqr` and the report.
    pub fn findings(&self) -> Vec<String> {
        let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
        let mut out = vec![format!(
            "Closed-loop bandwidth: the fastest pole is {} rad/s, |λ| = {:.0} rad/s ({:.0} Hz).",
            complex(self.fastest),
            self.closed_loop_bandwidth,
            hz(self.closed_loop_bandwidth)
        )];
        match (self.slowest_actuator(), &self.lagged) {
            (Some((joint, slowest)), Some(lagged)) => {
                let lag = match rightmost(lagged) {
                    Some(r) if r.re >= 0.0 => format!(
                        "with a first-order lag of each actuator's bandwidth in the loop it is \
                         UNSTABLE (eigenvalue {} rad/s)",
                        complex(r)
                    ),
                    Some(r) => format!(
                        "with a first-order lag of each actuator's bandwidth in the loop it \
                         stays stable (rightmost eigenvalue {} rad/s)",
                        complex(r)
                    ),
                    None => String::new(),
                };
                if self.closed_loop_bandwidth > slowest {
                    out.push(format!(
                        "The actuators CANNOT follow this design: it is {:.0}× faster than the \
                         slowest actuator (joint {}, {:.1} rad/s = {} Hz), and {lag}. Slower \
                         poles (larger Bryson error bounds, or a bandwidth-limited design) are \
                         needed.",
                        self.closed_loop_bandwidth / slowest,
                        joint + 1,
                        slowest,
                        trim(hz(slowest))
                    ));
                } else {
                    out.push(format!(
                        "The actuators can follow it: the slowest (joint {}, {:.1} rad/s = {} \
                         Hz) is faster than the fastest pole, and {lag}.",
                        joint + 1,
                        slowest,
                        trim(hz(slowest))
                    ));
                }
            }
            _ => out.push(
                "No actuator bandwidth is stated ([actuators] bandwidth_hz), so whether the \
                 hardware can follow the design is not judged."
                    .into(),
            ),
        }
        let d = &self.digital;
        let nyquist = std::f64::consts::PI * d.rate;
        let poles = d
            .beyond_nyquist
            .iter()
            .map(|p| complex(*p))
            .collect::<Vec<_>>()
            .join(", ");
        out.push(if d.is_stable() {
            format!(
                "A {} Hz digital controller (zero-order hold, differenced velocity) keeps the \
                 loop stable: its sampled loop has |z| = {:.3} < 1{}.",
                trim(d.rate),
                d.radius,
                if poles.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", although the poles {poles} rad/s lie beyond its Nyquist frequency \
                         {nyquist:.0} rad/s"
                    )
                }
            )
        } else {
            format!(
                "The same fast poles are why a {} Hz digital controller fails: {} lie beyond \
                 its Nyquist frequency π·{} = {nyquist:.0} rad/s, and its sampled loop \
                 (zero-order hold, differenced velocity) has the eigenvalue z = {} with \
                 |z| = {:.3} > 1: unstable{}.",
                trim(d.rate),
                if poles.is_empty() {
                    "none of them".to_owned()
                } else {
                    format!("the poles {poles} rad/s")
                },
                trim(d.rate),
                complex(d.eigenvalue),
                d.radius,
                match d.stable_from {
                    Some(r) => format!("; it becomes stable from about {r:.0} Hz"),
                    None => String::new(),
                }
            )
        });
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realism_flags_a_design_faster_than_its_actuators() {
        // q̈ = u, K = [1e4, 200]: s² + 200 s + 1e4 = (s + 100)², a double pole at −100 rad/s.
        // An actuator of 5 Hz (31.4 rad/s) cannot follow it, and by Routh (stable iff
        // ω k_d > k_p; 31.4 · 200 = 6283 < 1e4) the lagged loop is unstable; at 1 kHz
        // (6283 rad/s) it can, and the lagged loop is stable.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let k = DMatrix::from_row_slice(1, 2, &[1e4, 200.0]);
        let poles = crate::spectrum::eigenvalues(&(&a - &b * &k)).unwrap();
        let slow = Realism::assess(&a, &b, &k, &poles, Some(&[5.0]), 100.0).unwrap();
        assert!((slow.closed_loop_bandwidth - 100.0).abs() < 1e-3);
        assert_eq!(slow.followable(), Some(false));
        assert_eq!(slow.lagged_stable(), Some(false));
        assert!(
            slow.findings()[1].contains("CANNOT follow"),
            "{:?}",
            slow.findings()
        );
        let fast = Realism::assess(&a, &b, &k, &poles, Some(&[1000.0]), 100.0).unwrap();
        assert_eq!(fast.followable(), Some(true));
        let none = Realism::assess(&a, &b, &k, &poles, None, 100.0).unwrap();
        assert_eq!(none.followable(), None);
        assert!(none.findings()[1].contains("No actuator bandwidth"));
        // 100 rad/s inside the 314 rad/s Nyquist of 100 Hz: nothing beyond it.
        assert!(none.digital.beyond_nyquist.is_empty());
    }
}
