//! # freeswim — the free-swimming, turning fish (docs/model.md §11)
//!
//! The thesis clamps the forebody and assumes the speed U. Here the forebody floats: the
//! coordinates are `(x, y, ψ, q_1..q_N)` ([`body`]), the water acts on the whole body, nose
//! to tail, through Lighthill's large-amplitude reactive forces and a resistive drag
//! ([`hydro`]), and the vehicle's speed, heading and recoil follow from a prescribed joint
//! motion — the gait plus a tail bias, or a heading controller that sets the bias
//! ([`swimming`]).
//!
//! The derivation here is numeric (Kane's form of Newton–Euler, evaluated per state):
//! `verify` checks it against an independent floating-base CRBA/RNEA, and its clamped-base
//! rows against the fixed-base models. The rigid-body part is also derived symbolically
//! (`symbolic::mechanics::floating`, docs/model.md §11.6) and emitted by
//! `planar_chain!{…, base = floating}`; `verify` holds that code to the same references. The
//! water (added mass, Lighthill's reactive forces, drag) is numeric only, here.
//!
//! ```
//! use freeswim::{Medium, Swimmer};
//! let vcuuv = geometry::Vehicle::vcuuv();
//! let swimmer = Swimmer::new(&vcuuv, Medium::Water).unwrap();
//! assert_eq!(swimmer.body().dof(), 7);
//! ```

#![warn(missing_docs)]

pub mod body;
pub mod hydro;
pub mod swimming;

use geometry::Vehicle;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use thiserror::Error;

pub use body::{Frame, FreeBody};
pub use hydro::{JointTerms, Water};

/// Why a free-swimming model or run could not be set up.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FreeSwimError {
    /// The geometry has no `[forebody]`.
    #[error("{vehicle}: the geometry has no [forebody] table, which a free-swimming model needs")]
    NoForebody {
        /// Vehicle name.
        vehicle: String,
    },
    /// The geometry has no `[drag]` and the default cannot be formed.
    #[error(
        "{vehicle}: the geometry has no [drag] table and no default drag can be estimated \
         (it needs a gait speed above zero and link 1's mass)"
    )]
    NoDrag {
        /// Vehicle name.
        vehicle: String,
    },
    /// The gait could not be turned into joint trajectories.
    #[error("gait: {0}")]
    Gait(#[from] swim::gait::GaitError),
    /// A run setting is out of range.
    #[error("{name} = {value}: must be {expected}")]
    Setting {
        /// The setting's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// The base's mass matrix is singular (a body without mass).
    #[error("the base's mass matrix is singular at t = {time} s")]
    Singular {
        /// Time, s.
        time: f64,
    },
    /// The state stopped being finite.
    #[error("the free body diverged at t = {time} s")]
    Diverged {
        /// Time, s.
        time: f64,
    },
}

/// Where the body swims.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Medium {
    /// No water: no added mass, no wake, no drag; momentum is conserved.
    Vacuum,
    /// The vehicle's water (density ρ, depth profile, drag).
    Water,
}

/// The free-swimming vehicle: rigid bodies and, in water, the water.
#[derive(Debug, Clone, PartialEq)]
pub struct Swimmer {
    body: FreeBody,
    water: Option<Water>,
}

/// The generalized equations at one state, `M Q̈ = f + [0; τ]` with `f = Q_ext − c`.
#[derive(Debug, Clone, PartialEq)]
pub struct Equations {
    /// Total generalized mass, bodies and water, (3+N)².
    pub mass: DMatrix<f64>,
    /// External generalized forces minus the velocity-product terms, 3+N (N, N, N·m, N·m…).
    pub force: DVector<f64>,
}

impl Swimmer {
    /// The vehicle in `medium`.
    ///
    /// # Errors
    ///
    /// [`FreeSwimError::NoForebody`], and in water [`FreeSwimError::NoDrag`].
    pub fn new(vehicle: &Vehicle, medium: Medium) -> Result<Self, FreeSwimError> {
        let body = FreeBody::new(vehicle)?;
        let water = match medium {
            Medium::Vacuum => None,
            Medium::Water => Some(Water::new(vehicle)?),
        };
        Ok(Self { body, water })
    }

    /// The same swimmer with the joints' kink flux treated as `terms` says (no effect in
    /// vacuum; docs/model.md §11.3).
    #[must_use]
    pub fn with_joint_terms(mut self, terms: JointTerms) -> Self {
        self.water = self.water.map(|w| w.with_joint_terms(terms));
        self
    }

    /// The rigid bodies.
    #[must_use]
    pub fn body(&self) -> &FreeBody {
        &self.body
    }

    /// The water, `None` in vacuum.
    #[must_use]
    pub fn water(&self) -> Option<&Water> {
        self.water.as_ref()
    }

    /// The generalized equations at `(Q, Q̇)`.
    #[track_caller]
    #[must_use]
    pub fn equations(&self, q: &[f64], qd: &[f64]) -> Equations {
        let n = self.body.dof();
        let frame = self.body.frame(q, qd);
        let mut m = vec![0.0; n * n];
        let mut c = vec![0.0; n];
        let mut external = vec![0.0; n];
        self.body.rigid(&frame, &mut m, &mut c);
        if let Some(w) = &self.water {
            w.add(&self.body, &frame, &mut m, &mut c, &mut external);
        }
        Equations {
            mass: DMatrix::from_row_slice(n, n, &m),
            force: DVector::from_iterator(n, external.iter().zip(&c).map(|(e, c)| e - c)),
        }
    }

    /// With the joints' motion prescribed (`q̈` given in `qdd[3..]`), the base's accelerations
    /// `(ẍ, ÿ, ψ̈)` written into `qdd[..3]` and the joint torques τ (N·m) returned.
    ///
    /// # Errors
    ///
    /// [`FreeSwimError::Singular`] (reported at `time`) when the base's mass is singular.
    #[track_caller]
    pub fn prescribed(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &mut [f64],
        time: f64,
    ) -> Result<Vec<f64>, FreeSwimError> {
        let n = self.body.dof();
        assert_eq!(qdd.len(), n, "accelerations Q̈ have 3 + N entries");
        let e = self.equations(q, qd);
        let mbb = Matrix3::from_fn(|i, j| e.mass[(i, j)]);
        let mut rhs = Vector3::from_fn(|i, _| e.force[i]);
        for i in 0..3 {
            for (j, a) in qdd.iter().enumerate().skip(3) {
                rhs[i] -= e.mass[(i, j)] * a;
            }
        }
        let base = mbb
            .lu()
            .solve(&rhs)
            .ok_or(FreeSwimError::Singular { time })?;
        qdd[..3].copy_from_slice(base.as_slice());
        let accel = DVector::from_column_slice(qdd);
        let lhs = &e.mass * accel;
        Ok((3..n).map(|i| lhs[i] - e.force[i]).collect())
    }
}
