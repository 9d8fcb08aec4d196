//! Excitation design (docs/model.md §12.8): a periodic finite-Fourier trajectory
//! ([`crate::trajectory::Fourier`]) whose stacked base regressor is as well conditioned
//! as the search finds, within joint-angle, rate and torque limits.
//!
//! The criterion is the condition number of the stacked base regressor with unit-norm
//! columns (the same matrix the fit solves, [`crate::fit::condition_number`]). It bounds
//! how much a relative torque error can be amplified into a relative parameter error,
//! and the column scaling makes it independent of the parameters' units; D-optimality
//! (maximizing det AᵀA) would instead reward large excitation of whichever parameters
//! have large columns, and says nothing about the worst-determined one.
//!
//! The search is a seeded (1 + 1) evolution strategy over the sine and cosine
//! amplitudes: a candidate perturbs the incumbent, is scaled down until it satisfies
//! every limit (angle and rate bounds from the harmonics' magnitudes, which are exact
//! upper bounds; torque checked on the evaluation grid with the prior's parameters), and
//! replaces the incumbent if its condition number is lower. The same joint trajectory
//! is swum at each of the given speeds, because the speed dependence is what separates
//! the damping Ω and stiffness E parameters from the added inertia Λ.

use crate::data::Sample;
use crate::fit::condition_number;
use crate::regressor::NumericRegressor;
use crate::trajectory::Fourier;
use thiserror::Error;

/// Why no excitation could be designed.
#[derive(Debug, Error, PartialEq)]
pub enum ExciteError {
    /// A limit or setting is not finite and positive, or has the wrong length.
    #[error("{what}: {problem}")]
    Setting {
        /// The setting.
        what: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// No candidate satisfied the limits with a regular regressor.
    #[error(
        "no excitation within the limits determines every base parameter (best condition number {best})"
    )]
    Infeasible {
        /// The best condition number seen.
        best: f64,
    },
}

/// Limits the trajectory must respect, per joint, SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// |q_i| ≤ angle_i, rad.
    pub angle: Vec<f64>,
    /// |q̇_i| ≤ rate_i, rad/s.
    pub rate: Vec<f64>,
    /// |τ_i| ≤ torque_i with the prior's parameters, N·m (none: unchecked).
    pub torque: Option<Vec<f64>>,
}

/// Settings of the search.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// Base frequency f, Hz.
    pub frequency: f64,
    /// Number of harmonics H.
    pub harmonics: usize,
    /// The speeds the trajectory is swum at, m/s.
    pub speeds: Vec<f64>,
    /// Evaluation points per period for the criterion and the torque check.
    pub grid: usize,
    /// Candidates tried.
    pub iterations: usize,
    /// Seed of the search.
    pub seed: u64,
}

/// A designed excitation.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// The trajectory.
    pub trajectory: Fourier,
    /// The speeds it is swum at, m/s.
    pub speeds: Vec<f64>,
    /// Condition number of the stacked base regressor on the evaluation grid.
    pub condition_number: f64,
}

impl Excitation {
    /// The trajectory sampled at `rate` Hz over `periods` periods at each speed in turn,
    /// time running on across speeds; torques zero (to be measured).
    pub fn samples(&self, rate: f64, periods: usize) -> Vec<Sample> {
        let n = self.trajectory.joints();
        let span = periods as f64 / self.trajectory.frequency;
        let mut out = Vec::new();
        for (k, &u) in self.speeds.iter().enumerate() {
            for (t, [q, qd, qdd]) in self.trajectory.sample(rate, periods) {
                out.push(Sample {
                    t: t + k as f64 * span,
                    q,
                    qd,
                    qdd,
                    u,
                    tau: vec![0.0; n],
                });
            }
        }
        out
    }
}

/// A small deterministic generator (SplitMix64): the search needs reproducible
/// uniform deviates only.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn positive(what: &'static str, v: &[f64], n: usize) -> Result<(), ExciteError> {
    if v.len() != n {
        return Err(ExciteError::Setting {
            what,
            problem: format!("expected {n} values (one per joint), got {}", v.len()),
        });
    }
    match v.iter().find(|x| !(x.is_finite() && **x > 0.0)) {
        Some(x) => Err(ExciteError::Setting {
            what,
            problem: format!("limits must be finite and > 0, got {x}"),
        }),
        None => Ok(()),
    }
}

/// Designs an excitation for `model` within `limits`; `prior` (standard parameters, π
/// order) gives the torques the limits are checked with.
///
/// # Errors
///
/// [`ExciteError::Setting`] for bad limits or settings, [`ExciteError::Infeasible`].
pub fn design(
    model: &NumericRegressor,
    prior: &[f64],
    limits: &Limits,
    settings: &Settings,
) -> Result<Excitation, ExciteError> {
    let n = model.links();
    positive("angle limit", &limits.angle, n)?;
    positive("rate limit", &limits.rate, n)?;
    if let Some(t) = &limits.torque {
        positive("torque limit", t, n)?;
    }
    let bad = |what: &'static str, problem: &str| ExciteError::Setting {
        what,
        problem: problem.to_string(),
    };
    if !(settings.frequency.is_finite() && settings.frequency > 0.0) {
        return Err(bad("frequency", "must be finite and > 0 Hz"));
    }
    if settings.harmonics == 0 || settings.grid < 4 || settings.speeds.is_empty() {
        return Err(bad(
            "settings",
            "need ≥ 1 harmonic, ≥ 4 grid points and ≥ 1 speed",
        ));
    }
    if settings
        .speeds
        .iter()
        .any(|u| !(u.is_finite() && *u >= 0.0))
    {
        return Err(bad("speed", "speeds must be finite and ≥ 0 m/s"));
    }
    let beta = model.base_values(prior);
    let h = settings.harmonics;
    let rate = settings.grid as f64 * settings.frequency;
    let mut rng = SplitMix(settings.seed);
    let evaluate = |traj: &Fourier| -> (Fourier, f64) {
        let traj = feasible(traj, limits);
        let mut ex = Excitation {
            trajectory: traj,
            speeds: settings.speeds.clone(),
            condition_number: 0.0,
        };
        // Torque limits: shrink until every grid point is within them.
        if let Some(tmax) = &limits.torque {
            for _ in 0..40 {
                let over = ex.samples(rate, 1).iter().any(|s| {
                    let tau = model.torque(&beta, &s.q, &s.qd, &s.qdd, s.u);
                    tau.iter().zip(tmax).any(|(t, m)| t.abs() > *m)
                });
                if !over {
                    break;
                }
                let t = &mut ex.trajectory;
                t.sine
                    .iter_mut()
                    .chain(t.cosine.iter_mut())
                    .for_each(|a| *a *= 0.8);
            }
        }
        let cond = condition_number(model, &ex.samples(rate, 1));
        (ex.trajectory, cond)
    };
    let start = Fourier {
        frequency: settings.frequency,
        offset: vec![0.0; n],
        sine: (0..n * h).map(|_| rng.uniform()).collect(),
        cosine: (0..n * h).map(|_| rng.uniform()).collect(),
        harmonics: h,
    };
    let (mut best, mut best_cond) = evaluate(&start);
    let mut step = 0.5;
    for _ in 0..settings.iterations {
        let mut c = best.clone();
        let size = c
            .sine
            .iter()
            .chain(&c.cosine)
            .fold(0.0f64, |m, x| m.max(x.abs()))
            .max(1e-6);
        for a in c.sine.iter_mut().chain(c.cosine.iter_mut()) {
            *a += step * size * rng.uniform();
        }
        let (cand, cond) = evaluate(&c);
        if cond < best_cond {
            best = cand;
            best_cond = cond;
            step = (step * 1.5).min(1.0);
        } else {
            step = (step * 0.9).max(0.02);
        }
    }
    if !best_cond.is_finite() || best_cond > 1.0 / crate::fit::RANK_TOLERANCE {
        return Err(ExciteError::Infeasible { best: best_cond });
    }
    Ok(Excitation {
        trajectory: best,
        speeds: settings.speeds.clone(),
        condition_number: best_cond,
    })
}

/// `traj` scaled (all joint i's amplitudes by one factor) so that its exact angle and
/// rate bounds are within the limits, using the largest such scale.
fn feasible(traj: &Fourier, limits: &Limits) -> Fourier {
    let mut t = traj.clone();
    let h = t.harmonics;
    for i in 0..t.joints() {
        let (a, r, _) = t.bounds(i);
        let s = if a > 0.0 && r > 0.0 {
            (limits.angle[i] / a).min(limits.rate[i] / r)
        } else {
            1.0
        };
        for l in 0..h {
            t.sine[i * h + l] *= s;
            t.cosine[i * h + l] *= s;
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> Settings {
        Settings {
            frequency: 0.5,
            harmonics: 3,
            speeds: vec![0.5, 1.0],
            grid: 40,
            iterations: 60,
            seed: 1,
        }
    }

    /// The design respects the angle and rate limits, improves on its starting point,
    /// and its trajectory identifies every base parameter.
    #[test]
    fn a_design_within_limits_is_well_conditioned() {
        let y = NumericRegressor::new(&[0.3, 0.25]).unwrap();
        let prior = vec![1.0; y.standard_count()];
        let limits = Limits {
            angle: vec![0.4, 0.5],
            rate: vec![2.0, 3.0],
            torque: None,
        };
        let ex = design(&y, &prior, &limits, &settings()).unwrap();
        let few = design(
            &y,
            &prior,
            &limits,
            &Settings {
                iterations: 0,
                ..settings()
            },
        )
        .unwrap();
        assert!(ex.condition_number <= few.condition_number);
        for s in ex.samples(200.0, 1) {
            for i in 0..2 {
                assert!(s.q[i].abs() <= limits.angle[i] + 1e-12);
                assert!(s.qd[i].abs() <= limits.rate[i] + 1e-12);
            }
        }
        assert!(ex.condition_number.is_finite());
    }

    #[test]
    fn torque_limits_are_respected_on_the_grid() {
        let y = NumericRegressor::new(&[0.3, 0.25]).unwrap();
        let prior = vec![1.0; y.standard_count()];
        let beta = y.base_values(&prior);
        let limits = Limits {
            angle: vec![0.4, 0.5],
            rate: vec![2.0, 3.0],
            torque: Some(vec![0.5, 0.2]),
        };
        let ex = design(&y, &prior, &limits, &settings()).unwrap();
        for s in ex.samples(40.0 * 0.5, 1) {
            let tau = y.torque(&beta, &s.q, &s.qd, &s.qdd, s.u);
            assert!(tau[0].abs() <= 0.5 && tau[1].abs() <= 0.2, "{tau:?}");
        }
        let e = design(
            &y,
            &prior,
            &Limits {
                angle: vec![0.4],
                ..limits
            },
            &settings(),
        );
        assert!(matches!(e, Err(ExciteError::Setting { .. })));
    }
}
