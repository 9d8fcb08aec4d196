//! One sample's model error: an independent factor on every physical parameter of the chain.
//!
//! The parameters are, per link (docs/model.md §3–§5), its mass (kg), its moment of inertia
//! about the centroid (kg·m²) and the distance of its centroid from its proximal joint (m), and
//! the five added-mass moments of its depth profile, `m0` (kg), `m1` (kg·m), `m2` (kg·m²),
//! `start` and `end` (kg/m). The joint-to-joint lengths and the swimming speed are not
//! perturbed: they are measured, not estimated. Each factor is `1 + δ` with `δ` uniform in
//! `[−spread, spread]`, drawn independently of every other, so the thesis's ±25 % study
//! (§3.6.2, every matrix of the model scaled by 1.25 or 0.75 at once) is two corners of the
//! cube this samples.

use dynamics::{Link, Moments, ParamsError};
use models::Parameters;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The per-link link quantities that are perturbed, with their SI units.
const LINK_FIELDS: [(&str, &str); 3] = [("mass", "kg"), ("inertia", "kg·m²"), ("centroid", "m")];

/// The per-link added-mass moments that are perturbed, with their SI units.
const MOMENT_FIELDS: [(&str, &str); 5] = [
    ("m0", "kg"),
    ("m1", "kg·m"),
    ("m2", "kg·m²"),
    ("start", "kg/m"),
    ("end", "kg/m"),
];

/// Number of perturbed parameters of an `links`-link chain (8 per link).
pub fn parameter_count(links: usize) -> usize {
    links * (LINK_FIELDS.len() + MOMENT_FIELDS.len())
}

/// The name (`link2.inertia`, `link4.m1`) and SI unit of each perturbed parameter, in the
/// order [`Perturbation::factors`] holds them: every link's mass, inertia and centroid,
/// link by link, then every link's five added-mass moments.
pub fn parameter_names(links: usize) -> Vec<(String, &'static str)> {
    let mut names = Vec::with_capacity(parameter_count(links));
    for j in 1..=links {
        for (field, unit) in LINK_FIELDS {
            names.push((format!("link{j}.{field}"), unit));
        }
    }
    for j in 1..=links {
        for (field, unit) in MOMENT_FIELDS {
            names.push((format!("link{j}.{field}"), unit));
        }
    }
    names
}

/// Why a perturbation cannot be applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PerturbationError {
    /// The number of factors does not match the chain.
    #[error("{found} parameter factors for a chain that has {expected} parameters")]
    Count {
        /// Parameters of the chain (8 per link).
        expected: usize,
        /// Factors given.
        found: usize,
    },
    /// The perturbed parameters are not a valid chain.
    #[error("perturbed parameters: {0}")]
    Params(#[from] ParamsError),
}

/// The multiplicative errors of one sample, one per parameter in [`parameter_names`] order
/// (dimensionless; 1 is the true value).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Perturbation {
    factors: Vec<f64>,
}

impl Perturbation {
    /// Draws sample `index` of the sweep seeded by `seed`: `parameter_count(links)` factors
    /// `1 + U[−spread, spread]`. The generator is ChaCha8 keyed by `seed` on stream `index`,
    /// so a sample depends on nothing but `(seed, index)`: not on the thread that draws it,
    /// the order of drawing, or the shard it belongs to.
    pub fn draw(links: usize, spread: f64, seed: u64, index: u64) -> Self {
        Self::draws(links, spread, seed, index)
            .next()
            .expect("the draws never end")
    }

    /// The successive draws of sample `index` from the same stream as [`Perturbation::draw`]
    /// (which is the first): a sample whose draw is not a physical model is drawn again from
    /// the next one, so the accepted draw still depends on `(seed, index)` alone.
    pub fn draws(
        links: usize,
        spread: f64,
        seed: u64,
        index: u64,
    ) -> impl Iterator<Item = Perturbation> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        std::iter::repeat_with(move || Self {
            factors: (0..parameter_count(links))
                .map(|_| 1.0 + rng.random_range(-spread..=spread))
                .collect(),
        })
    }

    /// The thesis's model-error case (§3.6.2; docs/model.md §8.4, scenario 4) as a corner of
    /// the cube: every mass, inertia and added-mass moment of an `links`-link chain × `factor`
    /// (1.25 for the model 25 % over, 0.75 for 25 % under), every centroid kept. H(0), Λ, Ω
    /// and E then all scale by `factor`, which is how control scales the model in those
    /// scenarios (docs/sweep.md §1).
    pub fn thesis_case(links: usize, factor: f64) -> Self {
        Self {
            factors: parameter_names(links)
                .iter()
                .map(|(name, _)| {
                    if name.ends_with(".centroid") {
                        1.0
                    } else {
                        factor
                    }
                })
                .collect(),
        }
    }

    /// The factors as given (for instance read back from a sweep file).
    pub fn from_factors(factors: Vec<f64>) -> Self {
        Self { factors }
    }

    /// The factors, in [`parameter_names`] order.
    pub fn factors(&self) -> &[f64] {
        &self.factors
    }

    /// `nominal` with every parameter multiplied by its factor.
    ///
    /// # Errors
    ///
    /// [`PerturbationError::Count`] if the factor count is not [`parameter_count`] of
    /// `nominal`'s links; [`PerturbationError::Params`] with the first invalid value otherwise
    /// (a centroid moved beyond its link's length).
    pub fn apply(&self, nominal: &Parameters) -> Result<Parameters, PerturbationError> {
        let n = nominal.len();
        if self.factors.len() != parameter_count(n) {
            return Err(PerturbationError::Count {
                expected: parameter_count(n),
                found: self.factors.len(),
            });
        }
        let (link_f, moment_f) = self.factors.split_at(n * LINK_FIELDS.len());
        let links = nominal
            .links()
            .iter()
            .zip(link_f.chunks_exact(LINK_FIELDS.len()))
            .map(|(l, f)| Link {
                mass: l.mass * f[0],
                inertia: l.inertia * f[1],
                length: l.length,
                centroid: l.centroid * f[2],
                lateral_centroid: 0.0,
            })
            .collect();
        let moments = nominal
            .moments()
            .iter()
            .zip(moment_f.chunks_exact(MOMENT_FIELDS.len()))
            .map(|(m, f)| {
                let mut values = m.to_array();
                for (v, f) in values.iter_mut().zip(f) {
                    *v *= f;
                }
                Moments::from_array(values)
            })
            .collect();
        Ok(Parameters::try_new(links, moments, nominal.speed())?)
    }

    /// The nominal value of every parameter of `nominal`, in [`parameter_names`] order, SI.
    pub fn nominal_values(nominal: &Parameters) -> Vec<f64> {
        let mut v: Vec<f64> = nominal
            .links()
            .iter()
            .flat_map(|l| [l.mass, l.inertia, l.centroid])
            .collect();
        v.extend(nominal.moments().iter().flat_map(|m| m.to_array()));
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::Vehicle;

    #[test]
    fn draws_depend_only_on_seed_and_index_and_stay_within_the_spread() {
        let a = Perturbation::draw(4, 0.25, 7, 123);
        assert_eq!(a, Perturbation::draw(4, 0.25, 7, 123));
        assert_ne!(a, Perturbation::draw(4, 0.25, 7, 124));
        assert_ne!(a, Perturbation::draw(4, 0.25, 8, 123));
        assert_eq!(a.factors().len(), 32);
        // Over many draws every factor stays in [0.75, 1.25] and both ends are approached.
        let all: Vec<f64> = (0..500)
            .flat_map(|i| Perturbation::draw(4, 0.25, 1, i).factors)
            .collect();
        assert!(all.iter().all(|f| (0.75..=1.25).contains(f)));
        let (lo, hi) = all
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &f| (l.min(f), h.max(f)));
        // 16000 uniform draws: the extremes lie within 1e-3 of the ends with probability
        // 1 − 2·(1 − 0.002)^16000 ≈ 1 − 2.5e-14.
        assert!(lo < 0.751 && hi > 1.249, "{lo} {hi}");
        // Zero spread is the true model.
        assert!(
            Perturbation::draw(4, 0.0, 1, 0)
                .factors()
                .iter()
                .all(|&f| f == 1.0)
        );
    }

    #[test]
    fn apply_scales_each_parameter_by_its_own_factor() {
        let nominal = Parameters::from_vehicle(&Vehicle::vcuuv());
        let n = nominal.len();
        let mut factors = vec![1.0; parameter_count(n)];
        factors[0] = 1.2; // link1.mass
        factors[3 * 2 + 1] = 0.8; // link3.inertia
        factors[3 * n + 5 * 3 + 2] = 1.1; // link4.m2
        let p = Perturbation::from_factors(factors).apply(&nominal).unwrap();
        let names = parameter_names(n);
        assert_eq!(names[0].0, "link1.mass");
        assert_eq!(names[7].0, "link3.inertia");
        assert_eq!(names[3 * n + 17].0, "link4.m2");
        assert_eq!(p.links()[0].mass, nominal.links()[0].mass * 1.2);
        assert_eq!(p.links()[2].inertia, nominal.links()[2].inertia * 0.8);
        assert_eq!(p.moments()[3].m2, nominal.moments()[3].m2 * 1.1);
        // Everything else untouched, lengths and speed included.
        assert_eq!(p.links()[1], nominal.links()[1]);
        assert_eq!(p.moments()[0], nominal.moments()[0]);
        assert_eq!(p.speed(), nominal.speed());
        let values = Perturbation::nominal_values(&nominal);
        assert_eq!(values.len(), names.len());
        assert_eq!(values[3 * n + 17], nominal.moments()[3].m2);
    }

    #[test]
    fn a_negative_inertia_and_a_wrong_count_are_errors() {
        let nominal = Parameters::from_vehicle(&Vehicle::vcuuv());
        let mut factors = vec![1.0; parameter_count(4)];
        factors[1] = -1.0; // link1.inertia negative
        assert!(matches!(
            Perturbation::from_factors(factors).apply(&nominal),
            Err(PerturbationError::Params(ParamsError::Link {
                link: 0,
                field: "inertia",
                ..
            }))
        ));
        assert_eq!(
            Perturbation::from_factors(vec![1.0; 3]).apply(&nominal),
            Err(PerturbationError::Count {
                expected: 32,
                found: 3
            })
        );
    }
}
