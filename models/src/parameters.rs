//! The inputs every model is built from.

use dynamics::{Link, Moments, ParamsError};

/// A validated parameter set of an N-link chain: the links, their added-mass moments and
/// the swimming speed U (m/s), SI. Built by [`Parameters::try_new`] (which runs
/// [`dynamics::validate`]) or [`Parameters::from_vehicle`].
#[derive(Debug, Clone, PartialEq)]
pub struct Parameters {
    links: Vec<Link>,
    moments: Vec<Moments>,
    speed: f64,
}

impl Parameters {
    /// Validates and wraps the links, one row of moments per link and the speed U (m/s).
    ///
    /// # Errors
    ///
    /// The first violation [`dynamics::validate`] finds; an empty chain is
    /// [`ParamsError::Shape`] with zero links.
    pub fn try_new(
        links: Vec<Link>,
        moments: Vec<Moments>,
        speed: f64,
    ) -> Result<Parameters, ParamsError> {
        dynamics::validate(&links, &moments, speed)?;
        if links.is_empty() {
            return Err(ParamsError::Shape {
                links: 0,
                moments: moments.len(),
            });
        }
        Ok(Parameters {
            links,
            moments,
            speed,
        })
    }

    /// The parameters of a validated vehicle: its links, the exact added-mass moments of its
    /// depth profile and its gait speed.
    ///
    /// # Panics
    ///
    /// Never for a [`geometry::Vehicle`] the reader produced (it validates the same ranges);
    /// a hand-built vehicle with invalid values panics with the offending field.
    #[must_use]
    pub fn from_vehicle(vehicle: &geometry::Vehicle) -> Parameters {
        match Parameters::try_new(
            vehicle.links.clone(),
            vehicle.link_moments(),
            vehicle.gait.speed,
        ) {
            Ok(p) => p,
            Err(e) => panic!("vehicle `{}` is not valid: {e}", vehicle.name),
        }
    }

    /// The links, from the bridge aft.
    #[must_use]
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The added-mass moments, one row per link.
    #[must_use]
    pub fn moments(&self) -> &[Moments] {
        &self.moments
    }

    /// The swimming speed U, m/s.
    #[must_use]
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// The link count N.
    #[must_use]
    pub fn len(&self) -> usize {
        self.links.len()
    }

    /// Always false: a parameter set has at least one link.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.links.is_empty()
    }
}
