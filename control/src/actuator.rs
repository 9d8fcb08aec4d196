//! Actuator torque limits `u_max` (docs/model.md §7), their source, the actuators' bandwidths, and
//! saturation.
//!
//! [`ActuatorLimits::of_vehicle`] takes a vehicle's limits from its geometry file: the
//! `[actuators]` table's `torque_limit` when it has one (electric servos, or limits that
//! override the cylinders'), otherwise its `[hydraulics]` cylinders at the file's own
//! `system_pressure`; with neither it fails and names both ways to supply them. The stated
//! limit wins because it is the more specific statement: the cylinder formula below is an
//! idealisation (full bore area, a constant moment arm, no valve or relief limits) that a
//! designer who knows the real limit overrides by writing it down. [`LimitSource`] records
//! which source was used, so that every printed label comes from the same place as the
//! numbers.
//!
//! The thesis's limits are those of the hydraulic cylinders at 700 psi system pressure:
//! `u_max,i = P_system × (π/4) d_i² × r_i`, with `d_i` the piston (bore) diameter and `r_i` the
//! moment arm, taken as the lateral (y) offset of the cylinder's distal attachment point
//! (Table 2.3: 2.3, 2.144, 1.19, 0.953 in). [`ActuatorLimits::from_hydraulics`] evaluates that
//! formula from a vehicle's geometry; [`ActuatorLimits::thesis`] is the thesis's printed table
//! (docs/model.md §7), kept as the reference the formula is checked against. The formula is
//! written once, `hydraulics::limits::torque_limit`, which `hydraulics::actuator_limits` shares
//! (it also gives the exact moment arm at rest and the rod-side limit); the constant moment arm
//! `|y_distal|` of docs/model.md §7 is used here.

use geometry::units::{IN_LBF, PSI};
use geometry::{Hydraulics, Vehicle};
use nalgebra::DMatrix;

use crate::lqr::{LqrError, bryson_weight};

/// The thesis's actuator limits at 700 psi (docs/model.md §7 table), in·lbf, joints 1–4.
pub const THESIS_U_MAX_IN_LBF: [f64; 4] = [1265.0, 661.8, 163.6, 131.0];

/// Why a set of actuator limits was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ActuatorError {
    /// No limits were given.
    #[error("at least one actuator limit is required")]
    Empty,
    /// A limit is not a finite positive torque.
    #[error("actuator limit #{index} is {value} N·m; limits must be finite and > 0")]
    InvalidLimit {
        /// 0-based joint index.
        index: usize,
        /// The offending value, N·m.
        value: f64,
    },
    /// A cylinder's distal attachment lies on the link axis, so it has no moment arm.
    #[error("cylinder {joint} has a zero moment arm (distal attachment y = 0)")]
    ZeroMomentArm {
        /// 1-based joint number.
        joint: usize,
    },
    /// The vehicle states no torque limits, neither directly nor through cylinders.
    #[error(
        "{vehicle} states no actuator torque limits: add an [actuators] table with \
         torque_limit = [...] (one per joint, in the [units] torque unit, N*m unless \
         torque = \"in*lbf\"), or a [hydraulics] table whose cylinders give the limits at \
         its system_pressure"
    )]
    NoLimits {
        /// The vehicle's name.
        vehicle: String,
    },
    /// The vehicle's link count differs from the number of limits its tables give.
    #[error("{limits} actuator limits for {joints} joints")]
    JointMismatch {
        /// Number of limits.
        limits: usize,
        /// Number of joints.
        joints: usize,
    },
    /// A bandwidth is not a finite positive frequency, or there is not one per limit.
    #[error(
        "actuator bandwidth #{index} is {value} Hz; one finite bandwidth > 0 per joint is needed"
    )]
    InvalidBandwidth {
        /// 0-based joint index (the count of limits when the lengths differ).
        index: usize,
        /// The offending value, Hz (NaN when the lengths differ).
        value: f64,
    },
}

/// Where a set of actuator limits came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LimitSource {
    /// Given directly to [`ActuatorLimits::new`].
    Given,
    /// The `[actuators]` table's `torque_limit`.
    Table,
    /// The `[hydraulics]` cylinders: `system_pressure × (π/4) bore² × |y_distal|`.
    Hydraulics {
        /// The supply pressure the limits were computed at, Pa.
        pressure: f64,
    },
    /// The thesis's printed table ([`THESIS_U_MAX_IN_LBF`]).
    Thesis,
}

impl std::fmt::Display for LimitSource {
    /// How the limits were obtained, for labels: e.g. `700 psi × bore area × |distal y|
    /// ([hydraulics])` or `[actuators] torque_limit`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitSource::Given => write!(f, "given"),
            LimitSource::Table => write!(f, "[actuators] torque_limit"),
            LimitSource::Hydraulics { pressure } => write!(
                f,
                "{} psi × bore area × |distal y| ([hydraulics] system_pressure and cylinders)",
                trim(pressure / PSI)
            ),
            LimitSource::Thesis => write!(f, "the thesis's table at 700 psi"),
        }
    }
}

/// `v` with at most four significant decimals and no trailing zeros (700, 612.5, 0.3).
fn trim(v: f64) -> String {
    let s = format!("{v:.4}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Largest torque each actuator can apply, N·m (symmetric: `|u_i| ≤ u_max,i`), where that
/// limit came from, and each actuator's bandwidth if stated.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorLimits {
    u_max: Vec<f64>,
    source: LimitSource,
    bandwidth: Option<Vec<f64>>,
}

impl ActuatorLimits {
    /// Limits `u_max` in N·m, one per joint.
    ///
    /// # Errors
    ///
    /// [`ActuatorError::Empty`] for no limits, [`ActuatorError::InvalidLimit`] for a limit that
    /// is not finite and positive.
    pub fn new(u_max: Vec<f64>) -> Result<Self, ActuatorError> {
        if u_max.is_empty() {
            return Err(ActuatorError::Empty);
        }
        if let Some((index, &value)) = u_max
            .iter()
            .enumerate()
            .find(|&(_, &v)| !(v.is_finite() && v > 0.0))
        {
            return Err(ActuatorError::InvalidLimit { index, value });
        }
        Ok(Self {
            u_max,
            source: LimitSource::Given,
            bandwidth: None,
        })
    }

    /// The limits of `vehicle`: its `[actuators]` `torque_limit` if stated (which wins over
    /// `[hydraulics]`, see the module docs), otherwise [`ActuatorLimits::from_hydraulics`] of
    /// its cylinders at its `system_pressure`; with the `[actuators]` bandwidths if stated.
    ///
    /// # Errors
    ///
    /// [`ActuatorError::NoLimits`] for a vehicle with neither table (the message names both
    /// ways to supply the limits), [`ActuatorError::JointMismatch`] if the tables do not give
    /// one limit per link, and the errors of [`ActuatorLimits::new`],
    /// [`ActuatorLimits::from_hydraulics`] and [`ActuatorLimits::with_bandwidth`].
    ///
    /// # Examples
    ///
    /// ```
    /// use control::actuator::{ActuatorLimits, LimitSource};
    /// use geometry::Vehicle;
    ///
    /// let robot = Vehicle::from_toml_str(geometry::SERVO_ROBOT_TOML, "servo-robot.toml")?;
    /// let limits = ActuatorLimits::of_vehicle(&robot)?;
    /// assert_eq!(limits.u_max(), &[0.8, 0.5, 0.25]); // N·m, from [actuators]
    /// assert_eq!(limits.source(), LimitSource::Table);
    /// assert_eq!(limits.bandwidth(), Some(&[5.0, 5.0, 8.0][..])); // Hz
    ///
    /// let vcuuv = ActuatorLimits::of_vehicle(&Vehicle::vcuuv())?; // from the cylinders
    /// assert!(matches!(vcuuv.source(), LimitSource::Hydraulics { .. }));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn of_vehicle(vehicle: &Vehicle) -> Result<Self, ActuatorError> {
        let stated = vehicle.actuators.as_ref();
        let limits = match (
            stated.and_then(|a| a.torque_limit.as_ref()),
            &vehicle.hydraulics,
        ) {
            (Some(u_max), _) => Self {
                source: LimitSource::Table,
                ..Self::new(u_max.clone())?
            },
            (None, Some(h)) => Self::from_hydraulics(h)?,
            (None, None) => {
                return Err(ActuatorError::NoLimits {
                    vehicle: vehicle.name.clone(),
                });
            }
        };
        if limits.joints() != vehicle.links.len() {
            return Err(ActuatorError::JointMismatch {
                limits: limits.joints(),
                joints: vehicle.links.len(),
            });
        }
        match stated.and_then(|a| a.bandwidth.as_ref()) {
            Some(b) => limits.with_bandwidth(b.clone()),
            None => Ok(limits),
        }
    }

    /// The same limits with the actuators' bandwidths `hz` (one per joint, Hz, each finite
    /// and > 0): the small-signal −3 dB corner of each actuator, read as a first-order lag.
    ///
    /// # Errors
    ///
    /// [`ActuatorError::InvalidBandwidth`] for a wrong count or a bad value.
    pub fn with_bandwidth(mut self, hz: Vec<f64>) -> Result<Self, ActuatorError> {
        if hz.len() != self.joints() {
            return Err(ActuatorError::InvalidBandwidth {
                index: self.joints(),
                value: f64::NAN,
            });
        }
        if let Some((index, &value)) = hz
            .iter()
            .enumerate()
            .find(|&(_, &v)| !(v.is_finite() && v > 0.0))
        {
            return Err(ActuatorError::InvalidBandwidth { index, value });
        }
        self.bandwidth = Some(hz);
        Ok(self)
    }

    /// The thesis's table (docs/model.md §7, [`THESIS_U_MAX_IN_LBF`]) converted to N·m
    /// (142.93, 74.77, 18.48, 14.80 N·m).
    pub fn thesis() -> Self {
        Self {
            u_max: THESIS_U_MAX_IN_LBF.iter().map(|u| u * IN_LBF).collect(),
            source: LimitSource::Thesis,
            bandwidth: None,
        }
    }

    /// docs/model.md §7's formula `u_max,i = P_system × (π/4) bore_i² × |y_distal,i|` (N·m) from a
    /// vehicle's hydraulic plant, at its own `system_pressure` (recorded in
    /// [`LimitSource::Hydraulics`]). For the VCUUV (700 psi) this gives 1264.5, 663.0, 163.6, 131.0 in·lbf,
    /// the thesis's table to 0.2 % (its 661.8 for joint 2 is the one value that differs in the
    /// fourth digit).
    ///
    /// # Errors
    ///
    /// [`ActuatorError::ZeroMomentArm`] if a distal attachment has `y = 0`,
    /// [`ActuatorError::Empty`] for a plant without cylinders.
    pub fn from_hydraulics(hydraulics: &Hydraulics) -> Result<Self, ActuatorError> {
        let u_max = hydraulics
            .cylinders
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let arm = c.distal.y.abs();
                if arm > 0.0 {
                    Ok(::hydraulics::limits::torque_limit(
                        hydraulics.system_pressure,
                        c.bore,
                        arm,
                    ))
                } else {
                    Err(ActuatorError::ZeroMomentArm { joint: i + 1 })
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            source: LimitSource::Hydraulics {
                pressure: hydraulics.system_pressure,
            },
            ..Self::new(u_max)?
        })
    }

    /// Number of actuators (joints).
    pub fn joints(&self) -> usize {
        self.u_max.len()
    }

    /// The limits `u_max,i`, N·m.
    pub fn u_max(&self) -> &[f64] {
        &self.u_max
    }

    /// Where the limits came from.
    pub fn source(&self) -> LimitSource {
        self.source
    }

    /// The actuators' bandwidths, Hz, one per joint, if stated.
    pub fn bandwidth(&self) -> Option<&[f64]> {
        self.bandwidth.as_deref()
    }

    /// Bryson input weight `R = diag(1/u_max,i²)`, (N·m)⁻².
    ///
    /// # Errors
    ///
    /// Never for validated limits; the [`LqrError`] of [`bryson_weight`] is passed on.
    pub fn input_weight(&self) -> Result<DMatrix<f64>, LqrError> {
        bryson_weight(&self.u_max)
    }

    /// Clamps each torque `u_i` (N·m) to `[−u_max,i, u_max,i]` in place; returns a bit mask of
    /// the joints that were clamped (bit `i` for joint `i`, 0-based; joints beyond 63 are
    /// clamped but not flagged). `u` must have one entry per joint (extra entries are left
    /// alone).
    pub fn saturate(&self, u: &mut [f64]) -> u64 {
        let mut clamped = 0u64;
        for (i, (ui, &limit)) in u.iter_mut().zip(&self.u_max).enumerate() {
            if ui.abs() > limit {
                *ui = ui.clamp(-limit, limit);
                if i < 64 {
                    clamped |= 1 << i;
                }
            }
        }
        clamped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formula_reproduces_the_thesis_table() {
        // docs/model.md §7: u_max = 700 psi × piston area × moment arm reproduces the table
        // 1265, 661.8, 163.6, 131.0 in·lbf. Hand values: 700 × π/4 × 1.0² × 2.3 = 1264.5;
        // 700 × π/4 × 0.75² × 2.144 = 663.0; 700 × π/4 × 0.5² × 1.19 = 163.6;
        // 700 × π/4 × 0.5² × 0.953 = 131.0 in·lbf. The thesis rounds to 4 digits and its
        // joint 2 differs by 0.18 %, so 0.2 % is the tolerance.
        let vehicle = geometry::Vehicle::vcuuv();
        let limits = ActuatorLimits::from_hydraulics(vehicle.hydraulics.as_ref().unwrap()).unwrap();
        let thesis = ActuatorLimits::thesis();
        for (computed, table) in limits.u_max().iter().zip(thesis.u_max()) {
            assert!(
                (computed / table - 1.0).abs() < 2e-3,
                "{computed} vs {table}"
            );
        }
        let hand = [1264.5, 663.0, 163.6, 131.0];
        for (computed, h) in limits.u_max().iter().zip(hand) {
            // Hand values rounded to 0.1 in·lbf: within 0.06 in·lbf.
            assert!(
                (computed / IN_LBF - h).abs() < 0.06,
                "{}",
                computed / IN_LBF
            );
        }
    }

    #[test]
    fn a_stated_limit_wins_over_the_cylinders_and_neither_is_an_error() {
        let mut v = geometry::Vehicle::vcuuv();
        let hydraulic = ActuatorLimits::of_vehicle(&v).unwrap();
        assert_eq!(
            hydraulic.source(),
            LimitSource::Hydraulics {
                pressure: 700.0 * PSI
            }
        );
        assert!(hydraulic.source().to_string().starts_with("700 psi"));
        // The file's own pressure, not a fixed 700 psi: limits scale with it.
        v.hydraulics.as_mut().unwrap().system_pressure = 350.0 * PSI;
        let half = ActuatorLimits::of_vehicle(&v).unwrap();
        for (h, f) in half.u_max().iter().zip(hydraulic.u_max()) {
            assert!((2.0 * h / f - 1.0).abs() < 1e-15);
        }
        assert!(half.source().to_string().starts_with("350 psi"));
        // [actuators] torque_limit wins; its bandwidth is kept.
        v.actuators = Some(geometry::Actuators {
            torque_limit: Some(vec![1.0, 2.0, 3.0, 4.0]),
            bandwidth: Some(vec![10.0; 4]),
            velocity_limit: None,
        });
        let stated = ActuatorLimits::of_vehicle(&v).unwrap();
        assert_eq!(stated.u_max(), &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(stated.source(), LimitSource::Table);
        assert_eq!(stated.bandwidth(), Some(&[10.0; 4][..]));
        // A bandwidth alone leaves the cylinders' limits.
        v.actuators.as_mut().unwrap().torque_limit = None;
        let mixed = ActuatorLimits::of_vehicle(&v).unwrap();
        assert_eq!(mixed.u_max(), half.u_max());
        assert_eq!(mixed.bandwidth(), Some(&[10.0; 4][..]));
        // Neither: the message names both tables.
        v.actuators = None;
        v.hydraulics = None;
        let e = ActuatorLimits::of_vehicle(&v).unwrap_err();
        assert!(matches!(e, ActuatorError::NoLimits { .. }));
        let text = e.to_string();
        assert!(
            text.contains("[actuators]") && text.contains("[hydraulics]"),
            "{text}"
        );
        assert!(
            text.contains("torque_limit") && text.contains("system_pressure"),
            "{text}"
        );
    }

    #[test]
    fn bad_bandwidths_are_rejected() {
        let limits = ActuatorLimits::new(vec![1.0, 2.0]).unwrap();
        assert!(matches!(
            limits.clone().with_bandwidth(vec![1.0]),
            Err(ActuatorError::InvalidBandwidth { index: 2, .. })
        ));
        assert!(matches!(
            limits.with_bandwidth(vec![1.0, 0.0]),
            Err(ActuatorError::InvalidBandwidth { index: 1, .. })
        ));
    }

    #[test]
    fn saturation_clamps_and_flags() {
        let limits = ActuatorLimits::new(vec![1.0, 2.0, 3.0]).unwrap();
        let mut u = [1.5, -2.5, 0.5];
        let mask = limits.saturate(&mut u);
        assert_eq!(u, [1.0, -2.0, 0.5]);
        assert_eq!(mask, 0b011);
    }

    #[test]
    fn bad_limits_are_rejected() {
        assert_eq!(ActuatorLimits::new(vec![]), Err(ActuatorError::Empty));
        assert!(matches!(
            ActuatorLimits::new(vec![1.0, f64::NAN]),
            Err(ActuatorError::InvalidLimit { index: 1, .. })
        ));
        assert!(matches!(
            ActuatorLimits::new(vec![0.0]),
            Err(ActuatorError::InvalidLimit { index: 0, .. })
        ));
    }
}
