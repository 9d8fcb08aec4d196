//! Actuator torque limits `u_max` (docs/model.md §7) and saturation.
//!
//! The thesis's limits are those of the hydraulic cylinders at 700 psi system pressure:
//! `u_max,i = P_system × (π/4) d_i² × r_i`, with `d_i` the piston (bore) diameter and `r_i` the
//! moment arm, taken as the lateral (y) offset of the cylinder's distal attachment point
//! (Table 2.3: 2.3, 2.144, 1.19, 0.953 in). [`ActuatorLimits::from_hydraulics`] evaluates that
//! formula from a vehicle's geometry; [`ActuatorLimits::thesis`] is the thesis's printed table
//! (docs/model.md §7), kept as the reference the formula is checked against. A separate `hydraulics`
//! crate will compute the moment arms from the full cylinder geometry; until then the constant
//! moment arm `|y_distal|` of docs/model.md §7 is used.

use geometry::Hydraulics;
use geometry::units::IN_LBF;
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
}

/// Largest torque each actuator can apply, N·m (symmetric: `|u_i| ≤ u_max,i`).
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorLimits {
    u_max: Vec<f64>,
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
        Ok(Self { u_max })
    }

    /// The thesis's table (docs/model.md §7, [`THESIS_U_MAX_IN_LBF`]) converted to N·m
    /// (142.93, 74.77, 18.48, 14.80 N·m).
    pub fn thesis() -> Self {
        Self {
            u_max: THESIS_U_MAX_IN_LBF.iter().map(|u| u * IN_LBF).collect(),
        }
    }

    /// docs/model.md §7's formula `u_max,i = P_system × (π/4) bore_i² × |y_distal,i|` (N·m) from a
    /// vehicle's hydraulic plant. For the VCUUV this gives 1264.5, 663.0, 163.6, 131.0 in·lbf,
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
                    let area = std::f64::consts::FRAC_PI_4 * c.bore * c.bore;
                    Ok(hydraulics.system_pressure * area * arm)
                } else {
                    Err(ActuatorError::ZeroMomentArm { joint: i + 1 })
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(u_max)
    }

    /// Number of actuators (joints).
    pub fn joints(&self) -> usize {
        self.u_max.len()
    }

    /// The limits `u_max,i`, N·m.
    pub fn u_max(&self) -> &[f64] {
        &self.u_max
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
