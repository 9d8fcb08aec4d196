//! Shared fixtures: random chains the other tests never see, trajectories, and the
//! independent model-D torques (the loop model `models::AnyChain`, absolute-angle form).

#![allow(dead_code)]

use dynamics::{Dynamics, Link, Moments};
use ident::data::Sample;
use ident::trajectory::Fourier;
use models::{AnyChain, Parameters};
use rand::Rng;
use rand::rngs::StdRng;

/// A random chain of `n` links: links and moments of a linearly tapering added mass.
pub fn random_chain(rng: &mut StdRng, n: usize) -> (Vec<Link>, Vec<Moments>) {
    let mut links = Vec::new();
    let mut moments = Vec::new();
    for _ in 0..n {
        let length = rng.random_range(0.1..0.5);
        let mass = rng.random_range(1.0..10.0);
        links.push(Link {
            mass,
            inertia: mass * length * length / 12.0 * rng.random_range(0.5..1.5),
            length,
            centroid: length * rng.random_range(0.2..0.8),
            lateral_centroid: 0.0,
        });
        let (a, b): (f64, f64) = (rng.random_range(1.0..30.0), rng.random_range(1.0..30.0));
        let l = length;
        moments.push(Moments {
            m0: l * (a + b) / 2.0,
            m1: l * l * (a / 6.0 + b / 3.0),
            m2: l.powi(3) * (a / 12.0 + b / 4.0),
            start: a,
            end: b,
        });
    }
    (links, moments)
}

/// The loop model at speed `u`.
pub fn model_d(links: &[Link], moments: &[Moments], u: f64) -> AnyChain {
    AnyChain::new(&Parameters::try_new(links.to_vec(), moments.to_vec(), u).unwrap()).unwrap()
}

/// A random Fourier trajectory: `h` harmonics at `f` Hz, amplitudes up to `amp` rad.
pub fn random_fourier(rng: &mut StdRng, n: usize, h: usize, f: f64, amp: f64) -> Fourier {
    let r = |rng: &mut StdRng| rng.random_range(-amp..amp) / h as f64;
    Fourier {
        frequency: f,
        offset: (0..n).map(|_| rng.random_range(-0.1..0.1)).collect(),
        sine: (0..n * h).map(|_| r(rng)).collect(),
        cosine: (0..n * h).map(|_| r(rng)).collect(),
        harmonics: h,
    }
}

/// A standard normal deviate (Box–Muller).
pub fn normal(rng: &mut StdRng) -> f64 {
    let (u1, u2): (f64, f64) = (rng.random_range(f64::EPSILON..1.0), rng.random());
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Samples of `traj` at `rate` Hz over `periods` periods at speed `u`, with torques of
/// model D plus Gaussian noise of `noise` × each joint's RMS torque.
pub fn simulate(
    model: &AnyChain,
    traj: &Fourier,
    rate: f64,
    periods: usize,
    u: f64,
    noise: f64,
    rng: &mut StdRng,
) -> Vec<Sample> {
    let n = traj.joints();
    let mut samples: Vec<Sample> = traj
        .sample(rate, periods)
        .into_iter()
        .map(|(t, [q, qd, qdd])| {
            let mut tau = vec![0.0; n];
            model.inverse_dynamics_hydro(&q, &qd, &qdd, &mut tau);
            Sample {
                t,
                q,
                qd,
                qdd,
                u,
                tau,
            }
        })
        .collect();
    let rms: Vec<f64> = (0..n)
        .map(|i| {
            (samples.iter().map(|s| s.tau[i].powi(2)).sum::<f64>() / samples.len() as f64).sqrt()
        })
        .collect();
    for s in &mut samples {
        for (t, r) in s.tau.iter_mut().zip(&rms) {
            *t += noise * r * normal(rng);
        }
    }
    samples
}

pub mod model_c;

/// The complementary error function erfc(x), by the Chebyshev fit of Press et al.,
/// *Numerical Recipes* (2nd ed., §6.2, `erfcc`): fractional error below 1.2e-7 for every x,
/// far finer than the thresholds it sets here.
pub fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

/// The two-sided normal threshold z with P(|Z| > z) = `p` (Z standard normal), by
/// bisection on [`erfc`]: P(|Z| > z) = erfc(z/√2).
pub fn two_sided_z(p: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, 40.0_f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if erfc(mid / std::f64::consts::SQRT_2) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The family-wise false-alarm probability of one two-sided 3σ test, P(|Z| > 3) = 0.27 %:
/// the level every multiple-parameter check here is held to as a family.
pub fn three_sigma_level() -> f64 {
    erfc(3.0 / std::f64::consts::SQRT_2)
}

/// Šidák's threshold for `m` two-sided z-tests that together raise a false alarm with
/// probability `family` when every null holds and the tests are independent (for
/// dependent tests it is conservative for the usual positively dependent estimates, and
/// Bonferroni's α/m, which holds for any dependence, differs from it by under 0.1 % of z
/// here): each test runs at α' = 1 − (1 − family)^(1/m).
pub fn sidak_z(family: f64, m: usize) -> f64 {
    let per_test = 1.0 - (1.0 - family).powf(1.0 / m as f64);
    two_sided_z(per_test)
}

/// Wilson and Hilferty's approximation to the chi-square quantile with `k` degrees of
/// freedom at standard-normal deviate `z`: k (1 − 2/(9k) + z √(2/(9k)))³ (relative
/// error under 1 % for k ≥ 20 and |z| ≤ 4, Johnson, Kotz and Balakrishnan, *Continuous
/// Univariate Distributions*, vol. 1, §18.8).
pub fn chi_square_quantile(k: usize, z: f64) -> f64 {
    let k = k as f64;
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + z * a.sqrt()).powi(3)
}
