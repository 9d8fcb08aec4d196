//! The computed-torque controller of docs/model.md §8 (thesis §3.6, Fig. 3-7):
//!
//! ```text
//! u = τ_ff + K_p (q_d − q) + K_d (q̇_d − q̇),      τ_ff = M q̈_d + Ω q̇_d + E q_d,
//! ```
//!
//! with `[K_p, K_d] = K` the LQR gain of the 8-state (2N-state) model F, no integrator, Bryson
//! weights: `Q = diag(1/0.1² …)` (0.1 rad, 0.1 rad/s, [`JointErrorBounds::THESIS`]) and
//! `R = diag(1/u_max,i²)`. Subtracting the plant `M q̈ + Ω q̇ + E q = u` from the feedforward
//! shows that for an exact model the tracking error `e = x_d − x` obeys the LQR closed loop
//! `ė = (A − BK) e`, so it decays from any initial error at the LQR's pole rates.

use nalgebra::DMatrix;

use crate::actuator::ActuatorLimits;
use crate::lqr::{JointErrorBounds, Lqr, LqrError};
use crate::plant::LinearModel;

/// The thesis's proportional gains `K_prop` (in·lbf/rad; rows = actuators, columns = joint
/// errors), as printed in §3.6 (docs/model.md §8; the OCR's row order is uncertain).
pub const THESIS_K_PROP_IN_LBF: [[f64; 4]; 4] = [
    [11591.0, -5561.0, -1613.0, 385.0],
    [2241.0, 5209.0, -3828.0, 596.0],
    [899.0, 1068.0, 1520.0, 252.0],
    [175.0, 161.0, 248.0, 1519.0],
];

/// The thesis's derivative gains `K_deriv` (in·lbf·s/rad), as printed in §3.6 (docs/model.md §8).
pub const THESIS_K_DERIV_IN_LBF: [[f64; 4]; 4] = [
    [11026.0, -5938.0, -1972.0, 38.0],
    [1991.0, 4859.0, -4130.0, 246.0],
    [767.0, 874.0, 1266.0, -35.0],
    [87.0, 30.0, 75.0, 1308.0],
];

/// Why a computed-torque controller could not be designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComputedTorqueError {
    /// The model and the actuator limits have different joint counts.
    #[error("the model has {model} joints but {limits} actuator limits were given")]
    JointMismatch {
        /// Joints of the model.
        model: usize,
        /// Number of limits.
        limits: usize,
    },
    /// The LQR design failed.
    #[error("LQR design failed: {0}")]
    Lqr(#[from] LqrError),
}

/// Computed-torque tracking controller for a model of N joints.
#[derive(Debug, Clone)]
pub struct ComputedTorque {
    model: LinearModel,
    lqr: Lqr,
    /// `K_p` row-major N×N, N·m/rad.
    kp: Vec<f64>,
    /// `K_d` row-major N×N, N·m·s/rad.
    kd: Vec<f64>,
}

impl ComputedTorque {
    /// Designs the controller on `model` (the controller's belief about the plant) with
    /// Bryson weights from `bounds` and the actuator limits `limits`.
    ///
    /// # Errors
    ///
    /// [`ComputedTorqueError::JointMismatch`], [`ComputedTorqueError::Lqr`].
    pub fn design(
        model: &LinearModel,
        limits: &ActuatorLimits,
        bounds: &JointErrorBounds,
    ) -> Result<Self, ComputedTorqueError> {
        let n = model.joints();
        if limits.joints() != n {
            return Err(ComputedTorqueError::JointMismatch {
                model: n,
                limits: limits.joints(),
            });
        }
        let q = bounds.state_weight(n)?;
        let r = limits.input_weight()?;
        let lqr = Lqr::design(model.a(), model.b(), &q, &r)?;
        let row_major = |m: DMatrix<f64>| -> Vec<f64> {
            (0..n)
                .flat_map(|i| (0..n).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, j)])
                .collect()
        };
        let kp = row_major(lqr.position_gain());
        let kd = row_major(lqr.velocity_gain());
        Ok(Self {
            model: model.clone(),
            lqr,
            kp,
            kd,
        })
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.model.joints()
    }

    /// The model the controller was designed on (its feedforward uses the same matrices).
    pub fn model(&self) -> &LinearModel {
        &self.model
    }

    /// The underlying LQR design (A, B, K, poles).
    pub fn lqr(&self) -> &Lqr {
        &self.lqr
    }

    /// `K_p` (N×N, N·m/rad).
    pub fn position_gain(&self) -> DMatrix<f64> {
        self.lqr.position_gain()
    }

    /// `K_d` (N×N, N·m·s/rad).
    pub fn velocity_gain(&self) -> DMatrix<f64> {
        self.lqr.velocity_gain()
    }

    /// Feedback torques `u_p = K_p (q_d − q)` and `u_d = K_d (q̇_d − q̇)` (N·m) from the desired
    /// `q_d` (rad), `q̇_d` (rad/s) and the measured `q`, `q̇`; all slices of length N.
    /// Does not allocate.
    pub fn feedback_into(
        &self,
        q_desired: &[f64],
        qd_desired: &[f64],
        q: &[f64],
        qd: &[f64],
        proportional: &mut [f64],
        derivative: &mut [f64],
    ) {
        let n = self.joints();
        for i in 0..n {
            let (mut p, mut d) = (0.0, 0.0);
            for j in 0..n {
                p += self.kp[i * n + j] * (q_desired[j] - q[j]);
                d += self.kd[i * n + j] * (qd_desired[j] - qd[j]);
            }
            proportional[i] = p;
            derivative[i] = d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn error_dynamics_are_the_lqr_closed_loop() {
        // With u = τ_ff + K_p(q_d − q) + K_d(q̇_d − q̇) on the exact plant
        // M q̈ + Ω q̇ + E q = u, the error e = x_d − x satisfies M ë + Ω ė + E e = −K_p e − K_d ė
        // (sign: u − τ_ff = K_p e + K_d ė, so M ë = −Ω ė − E e − K_p e − K_d ė). Check the
        // implied error acceleration against (A − BK) e from the LQR, independently assembled.
        let model = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
        let ct =
            ComputedTorque::design(&model, &ActuatorLimits::thesis(), &JointErrorBounds::THESIS)
                .unwrap();
        let n = 4;
        let e = [0.01, -0.02, 0.03, -0.015];
        let ed = [0.1, 0.05, -0.2, 0.3];
        // Desired = error, actual = 0: feedback = K_p e + K_d ė.
        let (mut p, mut d) = ([0.0; 4], [0.0; 4]);
        ct.feedback_into(&e, &ed, &[0.0; 4], &[0.0; 4], &mut p, &mut d);
        // Error acceleration: M ë = −(Ω ė + E e) − (K_p e + K_d ė).
        let mut rhs = nalgebra::DVector::zeros(n);
        for i in 0..n {
            let mut s = -(p[i] + d[i]);
            for j in 0..n {
                s -= model.damping()[(i, j)] * ed[j] + model.stiffness()[(i, j)] * e[j];
            }
            rhs[i] = s;
        }
        let edd = model.mass().clone().cholesky().unwrap().solve(&rhs);
        let x = nalgebra::DVector::from_iterator(2 * n, e.iter().chain(&ed).copied());
        let predicted = ct.lqr().closed_loop_matrix() * x;
        for i in 0..n {
            // Two assemblies of the same linear algebra: agreement to 1e-9 relative.
            let scale = predicted.amax();
            assert!((predicted[n + i] - edd[i]).abs() <= 1e-9 * scale);
            assert!((predicted[i] - ed[i]).abs() <= 1e-12 * scale);
        }
    }

    #[test]
    fn mismatched_limits_are_rejected() {
        let model = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
        let limits = ActuatorLimits::new(vec![1.0; 3]).unwrap();
        assert!(matches!(
            ComputedTorque::design(&model, &limits, &JointErrorBounds::THESIS),
            Err(ComputedTorqueError::JointMismatch {
                model: 4,
                limits: 3
            })
        ));
    }
}
