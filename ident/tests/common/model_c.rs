//! The model-C round trip (docs/model.md §12.11): torques of a vehicle whose water load is
//! Lighthill's *continuous* elongated-body theory (block C, `swim::lighthill`) along the
//! swimming body, identified with the *discrete* EBT regressor (model D) and validated on a
//! swimming trajectory the fit never saw.
//!
//! The data are block E of the thesis, A + C: the rigid chain (`models::AnyChain`, block A)
//! along the joint trajectories q_d(t) of Barrett's gait, plus the continuous EBT along the
//! gait's spine y(x, t) and the fin (`swim::lighthill::PrescribedBody`), with the same added
//! mass m_a(x) the discrete model's moments are integrated from. The two water models differ
//! only in the body they see: the continuous spine, or the polygon of the links through the
//! chord fit. That is the mismatch a real robot has with any discrete model: its skin is
//! not the polygon of its links.
//!
//! The excitation is swimming itself (docs/model.md §12.8 offers it beside the Fourier
//! designs): gaits at two frequencies, two speeds and two wavelengths, because the speed
//! separates the damping and stiffness parameters from the added inertia and the wavelength
//! changes the phase between the joints. The validation trajectory is the vehicle's own gait.
//! The torque noise is Gaussian with 1 % of each joint's RMS torque over the training data
//! (one sensor, one noise level), on the training and the validation torques alike.

use super::{model_d, normal};
use dynamics::Dynamics;
use geometry::{Gait, Vehicle};
use ident::NumericRegressor;
use ident::consistency;
use ident::data::Sample;
use ident::fit::{self, Fit};
use rand::SeedableRng;
use rand::rngs::StdRng;
use swim::gait::JointTrajectory;
use swim::lighthill::{AddedMass, ContinuousEbt, PrescribedBody, Quadrature};
use symbolic::mechanics::regressor::standard_values;

/// Which water model makes the torques.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Water {
    /// Block C along the continuous body (the data of a "real" vehicle).
    Continuous,
    /// Block D, the discrete EBT of the regressor itself (the control: only noise is left).
    Discrete,
}

/// What one round trip found.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The fit on the training gaits.
    pub fit: Fit,
    /// Training samples.
    pub samples: usize,
    /// The validation RMS of τ − Y_B β̂ over the RMS of the measured (noisy) validation
    /// torques: what `fishdyn identify --validate` reports.
    pub validation: f64,
    /// The same against the noise-free validation torques: the model error alone.
    pub validation_model: f64,
    /// The prior (the depth profile's β, unfitted) against the noise-free validation
    /// torques: the error before identification.
    pub prior: f64,
    /// Per joint, the fitted model's validation RMS error over that joint's RMS torque
    /// (noise-free), joints 1 … N.
    pub per_joint: Vec<f64>,
    /// The base parameters whose fitted value lies more than 3σ from the depth profile's
    /// (name, z = (β̂ − β_prior)/σ).
    pub shifted: Vec<(String, f64)>,
    /// The physical-consistency rules (docs/model.md §12.7) the fit breaks by more than 3σ,
    /// as `name: rule`.
    pub violations: Vec<String>,
    /// The depth profile's base parameters β (the prior), SI.
    pub prior_beta: Vec<f64>,
    /// The measured (noisy) validation samples.
    pub measured: Vec<Sample>,
    /// The same samples without their noise.
    pub clean: Vec<Sample>,
    /// The standard deviation of the torque noise per joint, N·m.
    pub sigma: Vec<f64>,
}

/// The training gaits: the vehicle's gait at 0.6 and 1.4 times its frequency, 0.5 and 1.25
/// times its speed, 0.8 and 1.25 times its wavelength (eight gaits).
pub fn training_gaits(g: &Gait) -> Vec<Gait> {
    let mut out = Vec::new();
    for f in [0.6, 1.4] {
        for u in [0.5, 1.25] {
            for l in [0.8, 1.25] {
                out.push(Gait {
                    frequency: g.frequency * f,
                    speed: g.speed * u,
                    wavelength: g.wavelength * l,
                    ..g.clone()
                });
            }
        }
    }
    out
}

/// Noise-free samples of `vehicle` swimming `gait` for `periods` periods at `rate` Hz:
/// q, q̇, q̈ of the gait's joint trajectories and τ = block A + the water model.
pub fn swim(
    vehicle: &Vehicle,
    gait: &Gait,
    water: Water,
    rate: f64,
    periods: usize,
) -> Vec<Sample> {
    let links = &vehicle.links;
    let n = links.len();
    let trajectory = JointTrajectory::from_gait(links, gait).expect("a valid gait");
    let rigid = model_d(links, &vehicle.link_moments(), gait.speed);
    let lengths: Vec<f64> = links.iter().map(|l| l.length).collect();
    let continuous = ContinuousEbt::new(
        PrescribedBody::new(links, gait).expect("a valid gait"),
        &AddedMass::from_profile(&vehicle.depth, vehicle.added_mass_density())
            .expect("a valid profile"),
        &lengths,
        gait.speed,
        Quadrature::default(),
    )
    .expect("block C sets up");
    let count = (periods as f64 * rate / gait.frequency).round() as usize;
    (0..count)
        .map(|k| {
            let t = k as f64 / rate;
            let s = trajectory.eval(t).expect("finite time");
            let mut tau = vec![0.0; n];
            match water {
                Water::Continuous => {
                    rigid.inverse_dynamics(&s.q, &s.qd, &s.qdd, &mut tau);
                    let water = continuous.torques(t).expect("finite time");
                    for (t, w) in tau.iter_mut().zip(water) {
                        *t += w;
                    }
                }
                Water::Discrete => rigid.inverse_dynamics_hydro(&s.q, &s.qd, &s.qdd, &mut tau),
            }
            Sample {
                t,
                q: s.q,
                qd: s.qd,
                qdd: s.qdd,
                u: gait.speed,
                tau,
            }
        })
        .collect()
}

/// Each joint's RMS torque over `samples`, N·m.
pub fn rms(samples: &[Sample]) -> Vec<f64> {
    let n = samples[0].tau.len();
    (0..n)
        .map(|i| {
            (samples.iter().map(|s| s.tau[i].powi(2)).sum::<f64>() / samples.len() as f64).sqrt()
        })
        .collect()
}

/// `samples` with Gaussian noise of standard deviation `sigma[i]` added to joint i's torque.
pub fn noisy(samples: &[Sample], sigma: &[f64], rng: &mut StdRng) -> Vec<Sample> {
    samples
        .iter()
        .map(|s| {
            let mut s = s.clone();
            for (t, sd) in s.tau.iter_mut().zip(sigma) {
                *t += sd * normal(rng);
            }
            s
        })
        .collect()
}

/// The round trip on `vehicle` with torques from `water`, 1 % noise, seeded.
pub fn round_trip(vehicle: &Vehicle, water: Water, seed: u64) -> Outcome {
    let (rate, periods) = (100.0, 4);
    let mut rng = StdRng::seed_from_u64(seed);
    let training: Vec<Sample> = training_gaits(&vehicle.gait)
        .iter()
        .flat_map(|g| swim(vehicle, g, water, rate, periods))
        .collect();
    let sigma: Vec<f64> = rms(&training).iter().map(|r| 0.01 * r).collect();
    let data = noisy(&training, &sigma, &mut rng);
    let clean = swim(vehicle, &vehicle.gait, water, rate, periods);
    let validation = noisy(&clean, &sigma, &mut rng);

    let lengths: Vec<f64> = vehicle.links.iter().map(|l| l.length).collect();
    let y = NumericRegressor::new(&lengths).expect("a valid chain");
    let f = fit::fit(&y, &data).expect("the swimming gaits determine every base parameter");
    let prior = y.base_values(&standard_values(&vehicle.links, &vehicle.link_moments()));
    let per_joint = {
        let n = lengths.len();
        let scale = rms(&clean);
        (0..n)
            .map(|i| {
                let e: f64 = clean
                    .iter()
                    .map(|s| {
                        let p = y.torque(&f.beta, &s.q, &s.qd, &s.qdd, s.u);
                        (p[i] - s.tau[i]).powi(2)
                    })
                    .sum::<f64>()
                    / clean.len() as f64;
                e.sqrt() / scale[i]
            })
            .collect()
    };
    let shifted = (0..y.base_count())
        .filter_map(|b| {
            let z = (f.beta[b] - prior[b]) / f.std[b];
            (z.abs() > 3.0).then(|| (y.base_parameters()[b].name.clone(), z))
        })
        .collect();
    let violations = consistency::check(&y, &f.beta, &f.std)
        .into_iter()
        .filter(|v| v.significant)
        .map(|v| format!("{}: {}", v.name, v.rule))
        .collect();
    Outcome {
        prior_beta: prior.clone(),
        sigma: sigma.clone(),
        violations,
        samples: data.len(),
        validation: fit::predict(&y, &f.beta, &validation).relative,
        validation_model: fit::predict(&y, &f.beta, &clean).relative,
        prior: fit::predict(&y, &prior, &clean).relative,
        per_joint,
        shifted,
        fit: f,
        measured: validation,
        clean,
    }
}

/// The training fit of [`round_trip`] repeated over `draws` independent noise draws of the
/// same noise level (seeds `seed`, `seed + 1`, …) on the same noise-free training torques:
/// the scatter of β̂ over the draws is what the fit's own σ claims to be.
pub fn noise_draws(vehicle: &Vehicle, water: Water, draws: usize, seed: u64) -> Vec<Fit> {
    let (rate, periods) = (100.0, 4);
    let training: Vec<Sample> = training_gaits(&vehicle.gait)
        .iter()
        .flat_map(|g| swim(vehicle, g, water, rate, periods))
        .collect();
    let sigma: Vec<f64> = rms(&training).iter().map(|r| 0.01 * r).collect();
    let lengths: Vec<f64> = vehicle.links.iter().map(|l| l.length).collect();
    let y = NumericRegressor::new(&lengths).expect("a valid chain");
    (0..draws as u64)
        .map(|k| {
            let mut rng = StdRng::seed_from_u64(seed + k);
            let data = noisy(&training, &sigma, &mut rng);
            fit::fit(&y, &data).expect("the swimming gaits determine every base parameter")
        })
        .collect()
}
