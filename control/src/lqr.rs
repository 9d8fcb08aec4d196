//! LQR designs for joint-space linkage models (docs/model.md §6–§7, thesis §3.3–§3.5).
//!
//! The plant is the linear model of docs/model.md §6, `M q̈ + Ω q̇ + E q = u` with `N` joint angles
//! `q` (rad) and joint torques `u` (N·m), in state-space form with `x = [q; q̇]`:
//!
//! ```text
//! ẋ = A x + B u,   A = [[0, I], [−M⁻¹E, −M⁻¹Ω]] (2N×2N, 1/s),   B = [0; M⁻¹] (2N×N).
//! ```
//!
//! Two designs minimise `J = ∫ (xᵀQx + uᵀRu) dt` (see [`crate::riccati`]):
//!
//! - [`Lqr`]: full-state feedback `u = −K x = −K_p q − K_d q̇` on the 2N states, with `K_p` in
//!   N·m/rad and `K_d` in N·m·s/rad (the gains used by the computed-torque controller of
//!   docs/model.md §8).
//! - [`IntegralLqr`]: the integrator augmentation of the thesis's eqs 3.15–3.16
//!   ([`AugmentedSystem`]), feedback `u = −K_p q − K_d q̇ − K_I q_I` on 3N states, with `K_I` in
//!   N·m/(rad·s). See [`AugmentedSystem`] for the sign convention and the reference input.
//!
//! Weights come from Bryson's rule ([`bryson_weight`], [`JointErrorBounds`]):
//! `Q_ii = 1/(largest acceptable error of state i)²`, `R_ii = 1/(u_max,i)²`. (The thesis's
//! OCR text swaps the two; docs/model.md §7's reading is used.) With these weights the integrand
//! `xᵀQx + uᵀRu` is dimensionless, so `J` is in seconds and `P` in seconds per squared state
//! unit.

use nalgebra::{Complex, DMatrix};

use crate::riccati::{Care, RiccatiError};

/// Why an LQR design failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// Bryson's rule needs at least one bound (or a model at least one joint).
    #[error("at least one bound / joint is required")]
    Empty,
    /// A Bryson bound is not a finite positive number.
    #[error("Bryson bound #{index} is {value}; bounds must be finite and > 0")]
    InvalidBound {
        /// Position of the offending bound (0-based).
        index: usize,
        /// Its value.
        value: f64,
    },
    /// `A` and `B` are not a joint-space model (`A` 2N×2N, `B` 2N×N for some N ≥ 1).
    #[error(
        "A is {a_rows}×{a_cols} and B is {b_rows}×{b_cols}; a model of N joints needs A 2N×2N and B 2N×N"
    )]
    NotJointSpace {
        /// Rows of A.
        a_rows: usize,
        /// Columns of A.
        a_cols: usize,
        /// Rows of B.
        b_rows: usize,
        /// Columns of B.
        b_cols: usize,
    },
    /// The Riccati solve failed (shapes of Q and R, weights, stabilizability, numerics).
    #[error("Riccati solve failed: {0}")]
    Riccati(#[from] RiccatiError),
    /// The closed-loop matrix is singular to working precision, so there is no DC gain.
    #[error("closed-loop matrix is singular; no steady state")]
    SingularClosedLoop,
}

/// Bryson's rule: the diagonal weight `diag(1/bᵢ²)` for the largest acceptable magnitudes `bᵢ`
/// of the weighted quantities (docs/model.md §7).
///
/// For a state weight `Q`, `bᵢ` is the largest acceptable error of state `i` (rad, rad/s or
/// rad·s), giving `Q_ii` in rad⁻², (rad/s)⁻², (rad·s)⁻². For an input weight `R`, `bᵢ` is the
/// actuator limit `u_max,i` in N·m, giving `R_ii` in (N·m)⁻². The thesis's limits at 700 psi
/// are 1265, 661.8, 163.6 and 131.0 in·lbf (docs/model.md §7), i.e. 142.93, 74.77, 18.48 and
/// 14.80 N·m after conversion at the edge.
///
/// # Errors
///
/// [`LqrError::Empty`] for no bounds, [`LqrError::InvalidBound`] for a bound that is not finite
/// and positive.
pub fn bryson_weight(bounds: &[f64]) -> Result<DMatrix<f64>, LqrError> {
    if bounds.is_empty() {
        return Err(LqrError::Empty);
    }
    if let Some((index, &value)) = bounds
        .iter()
        .enumerate()
        .find(|&(_, &v)| !(v.is_finite() && v > 0.0))
    {
        return Err(LqrError::InvalidBound { index, value });
    }
    let diagonal: Vec<f64> = bounds.iter().map(|b| 1.0 / (b * b)).collect();
    Ok(DMatrix::from_diagonal(&nalgebra::DVector::from_vec(
        diagonal,
    )))
}

/// Largest acceptable tracking errors, the same for every joint, used with Bryson's rule to
/// build the state weight of a joint-space design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointErrorBounds {
    /// Largest acceptable joint-angle error, rad.
    pub position: f64,
    /// Largest acceptable joint-rate error, rad/s.
    pub velocity: f64,
    /// Largest acceptable integrated angle error `q_I = ∫(q_r − q) dt`, rad·s.
    pub integral: f64,
}

impl JointErrorBounds {
    /// The thesis's choice (docs/model.md §7): 0.1 rad, 0.1 rad/s and 0.1 for the integral state.
    /// The thesis quotes the integral bound as "0.1 rad"; since `q_I` is a time integral of an
    /// angle it is taken here as 0.1 rad·s.
    pub const THESIS: Self = Self {
        position: 0.1,
        velocity: 0.1,
        integral: 0.1,
    };

    /// Bryson state weight `Q = diag(1/position² ·I_N, 1/velocity² ·I_N)` (2N×2N) for the
    /// state `x = [q; q̇]` of `joints` joints.
    ///
    /// # Errors
    ///
    /// [`LqrError::Empty`] for zero joints, [`LqrError::InvalidBound`] for a bound that is
    /// not finite and positive (index 0 position, 1 velocity).
    pub fn state_weight(&self, joints: usize) -> Result<DMatrix<f64>, LqrError> {
        self.weight(joints, &[self.position, self.velocity])
    }

    /// Bryson state weight `Q = diag(1/position² ·I_N, 1/velocity² ·I_N, 1/integral² ·I_N)`
    /// (3N×3N) for the augmented state `[q; q̇; q_I]` of [`AugmentedSystem`].
    ///
    /// # Errors
    ///
    /// As [`JointErrorBounds::state_weight`] (index 2 for the integral bound).
    pub fn augmented_state_weight(&self, joints: usize) -> Result<DMatrix<f64>, LqrError> {
        self.weight(joints, &[self.position, self.velocity, self.integral])
    }

    fn weight(&self, joints: usize, per_block: &[f64]) -> Result<DMatrix<f64>, LqrError> {
        if joints == 0 {
            return Err(LqrError::Empty);
        }
        // Validate per block so the error index names the field, then expand.
        bryson_weight(per_block)?;
        let bounds: Vec<f64> = per_block
            .iter()
            .flat_map(|&b| std::iter::repeat_n(b, joints))
            .collect();
        bryson_weight(&bounds)
    }
}

/// Number of joints `N` of a joint-space model, checking `A` 2N×2N and `B` 2N×N.
fn joints_of(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<usize, LqrError> {
    let n = b.ncols();
    if n >= 1 && a.nrows() == 2 * n && a.ncols() == 2 * n && b.nrows() == 2 * n {
        Ok(n)
    } else {
        Err(LqrError::NotJointSpace {
            a_rows: a.nrows(),
            a_cols: a.ncols(),
            b_rows: b.nrows(),
            b_cols: b.ncols(),
        })
    }
}

/// LQR full-state feedback `u = −K x`, `x = [q; q̇]`, for a joint-space model of N joints.
#[derive(Debug, Clone)]
pub struct Lqr {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    joints: usize,
    care: Care,
}

impl Lqr {
    /// Designs the LQR for `ẋ = Ax + Bu` (`a` 2N×2N in 1/s, `b` 2N×N in rad/(N·m·s²) in its
    /// lower block) with state weight `q` (2N×2N, e.g. [`JointErrorBounds::state_weight`])
    /// and input weight `r` (N×N, (N·m)⁻², e.g. [`bryson_weight`] of the actuator limits).
    ///
    /// # Errors
    ///
    /// [`LqrError::NotJointSpace`] for wrong `A`/`B` shapes, [`LqrError::Riccati`] for anything
    /// the Riccati solver rejects.
    pub fn design(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, LqrError> {
        let joints = joints_of(a, b)?;
        let care = Care::try_new(a, b, q, r)?;
        Ok(Self {
            a: a.clone(),
            b: b.clone(),
            joints,
            care,
        })
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// The gain `K = [K_p, K_d]` (N×2N) of `u = −Kx`: columns 0..N in N·m/rad, N..2N in
    /// N·m·s/rad.
    pub fn gain(&self) -> &DMatrix<f64> {
        self.care.gain()
    }

    /// Proportional block `K_p` (N×N, N·m/rad): torque at joint i per radian of angle at
    /// joint j.
    pub fn position_gain(&self) -> DMatrix<f64> {
        self.gain().columns(0, self.joints).into_owned()
    }

    /// Derivative block `K_d` (N×N, N·m·s/rad): torque at joint i per rad/s of rate at
    /// joint j.
    pub fn velocity_gain(&self) -> DMatrix<f64> {
        self.gain().columns(self.joints, self.joints).into_owned()
    }

    /// Closed-loop state matrix `A − BK` (2N×2N, 1/s).
    pub fn closed_loop_matrix(&self) -> DMatrix<f64> {
        &self.a - &self.b * self.gain()
    }

    /// Closed-loop eigenvalues (rad/s), slowest first; all have negative real part.
    pub fn closed_loop_poles(&self) -> &[Complex<f64>] {
        self.care.closed_loop_poles()
    }

    /// The underlying Riccati solution (P, residual).
    pub fn riccati(&self) -> &Care {
        &self.care
    }
}

/// The integrator augmentation of docs/model.md §6 (thesis eqs 3.15–3.16): N extra states
/// `q_I = ∫ (q_r − q) dt` (rad·s) for a joint-space model of N joints.
///
/// Sign convention: `q̇_I = q_r − q` (reference minus measurement). With
/// `x_aug = [q; q̇; q_I]` (3N states),
///
/// ```text
/// ẋ_aug = A_aug x_aug + B_aug u + B_r q_r,
/// A_aug = [[A, 0], [−C, 0]],   C = [I 0] (N×2N),   B_aug = [B; 0],   B_r = [0; 0; I],
/// q = C_aug x_aug,   C_aug = [I 0 0].
/// ```
///
/// The thesis drops `B_r q_r` for the design (the reference is "unchanging with time"), which
/// does not affect `K`; it is kept here so closed-loop responses and DC gains can be computed.
/// Under `u = −K x_aug` the reference enters only through the integrator, so at any
/// equilibrium `q̇_I = 0` forces `q = q_r` exactly: zero steady-state error to steps, whatever
/// constant disturbance torques act. Because `q_I` grows when `q < q_r`, the integral block
/// `K_I` of a working design typically has negative diagonal entries (`−K_I q_I` pushes `q`
/// up toward `q_r`).
#[derive(Debug, Clone, PartialEq)]
pub struct AugmentedSystem {
    joints: usize,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    reference_input: DMatrix<f64>,
    output: DMatrix<f64>,
}

impl AugmentedSystem {
    /// Builds the augmented system from the joint-space `a` (2N×2N, 1/s) and `b` (2N×N).
    ///
    /// # Errors
    ///
    /// [`LqrError::NotJointSpace`] for wrong shapes.
    pub fn new(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<Self, LqrError> {
        let n = joints_of(a, b)?;
        let mut a_aug = DMatrix::<f64>::zeros(3 * n, 3 * n);
        a_aug.view_mut((0, 0), (2 * n, 2 * n)).copy_from(a);
        for i in 0..n {
            a_aug[(2 * n + i, i)] = -1.0; // q̇_I = −q (+ q_r)
        }
        let mut b_aug = DMatrix::<f64>::zeros(3 * n, n);
        b_aug.view_mut((0, 0), (2 * n, n)).copy_from(b);
        let mut reference_input = DMatrix::<f64>::zeros(3 * n, n);
        let mut output = DMatrix::<f64>::zeros(n, 3 * n);
        for i in 0..n {
            reference_input[(2 * n + i, i)] = 1.0;
            output[(i, i)] = 1.0;
        }
        Ok(Self {
            joints: n,
            a: a_aug,
            b: b_aug,
            reference_input,
            output,
        })
    }

    /// Number of joints N.
    pub fn joints(&self) -> usize {
        self.joints
    }

    /// Number of augmented states, 3N.
    pub fn states(&self) -> usize {
        3 * self.joints
    }

    /// `A_aug = [[A, 0], [−C, 0]]` (3N×3N, 1/s).
    pub fn a(&self) -> &DMatrix<f64> {
        &self.a
    }

    /// `B_aug = [B; 0]` (3N×N): effect of the joint torques (N·m).
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// `B_r = [0; 0; I]` (3N×N): effect of the joint-angle reference `q_r` (rad), which drives
    /// only `q̇_I`.
    pub fn reference_input(&self) -> &DMatrix<f64> {
        &self.reference_input
    }

    /// `C_aug = [I 0 0]` (N×3N): the joint angles `q` (rad) as outputs.
    pub fn output_matrix(&self) -> &DMatrix<f64> {
        &self.output
    }
}

/// LQR with integral action on the [`AugmentedSystem`]: `u = −K x_aug =
/// −K_p q − K_d q̇ − K_I q_I`.
#[derive(Debug, Clone)]
pub struct IntegralLqr {
    system: AugmentedSystem,
    care: Care,
}

impl IntegralLqr {
    /// Builds the augmented system of `a` (2N×2N) and `b` (2N×N) and designs the LQR with
    /// state weight `q` (3N×3N, e.g. [`JointErrorBounds::augmented_state_weight`]) and input
    /// weight `r` (N×N, (N·m)⁻²).
    ///
    /// # Errors
    ///
    /// [`LqrError::NotJointSpace`] for wrong `A`/`B` shapes, [`LqrError::Riccati`] for anything
    /// the Riccati solver rejects (e.g. a plant with a transmission zero at s = 0, which makes
    /// the integrator modes unstabilizable).
    pub fn design(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, LqrError> {
        let system = AugmentedSystem::new(a, b)?;
        let care = Care::try_new(system.a(), system.b(), q, r)?;
        Ok(Self { system, care })
    }

    /// The augmented plant the gain was designed for.
    pub fn system(&self) -> &AugmentedSystem {
        &self.system
    }

    /// The gain `K = [K_p, K_d, K_I]` (N×3N) of `u = −K x_aug`.
    pub fn gain(&self) -> &DMatrix<f64> {
        self.care.gain()
    }

    /// Proportional block `K_p` (N×N, N·m/rad).
    pub fn position_gain(&self) -> DMatrix<f64> {
        let n = self.system.joints;
        self.gain().columns(0, n).into_owned()
    }

    /// Derivative block `K_d` (N×N, N·m·s/rad).
    pub fn velocity_gain(&self) -> DMatrix<f64> {
        let n = self.system.joints;
        self.gain().columns(n, n).into_owned()
    }

    /// Integral block `K_I` (N×N, N·m/(rad·s)), multiplying `q_I = ∫(q_r − q) dt` in
    /// `u = −K x_aug` (see [`AugmentedSystem`] for the sign).
    pub fn integral_gain(&self) -> DMatrix<f64> {
        let n = self.system.joints;
        self.gain().columns(2 * n, n).into_owned()
    }

    /// Closed-loop matrix `A_aug − B_aug K` (3N×3N, 1/s); the closed loop is
    /// `ẋ_aug = (A_aug − B_aug K) x_aug + B_r q_r`.
    pub fn closed_loop_matrix(&self) -> DMatrix<f64> {
        self.system.a() - self.system.b() * self.gain()
    }

    /// Closed-loop eigenvalues (rad/s), slowest first; all have negative real part.
    pub fn closed_loop_poles(&self) -> &[Complex<f64>] {
        self.care.closed_loop_poles()
    }

    /// Steady-state joint angles per unit constant reference, `−C_aug (A_aug − B_aug K)⁻¹ B_r`
    /// (N×N, rad/rad); the identity for this structure (see [`AugmentedSystem`]), up to
    /// round-off.
    ///
    /// # Errors
    ///
    /// [`LqrError::SingularClosedLoop`] if the closed-loop matrix cannot be factored (not
    /// possible for a verified stabilizing design, reported rather than assumed).
    pub fn dc_gain(&self) -> Result<DMatrix<f64>, LqrError> {
        let steady = self
            .closed_loop_matrix()
            .lu()
            .solve(self.system.reference_input())
            .ok_or(LqrError::SingularClosedLoop)?;
        Ok(-(self.system.output_matrix() * steady))
    }

    /// The underlying Riccati solution (P, residual).
    pub fn riccati(&self) -> &Care {
        &self.care
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::riccati::bass_stabilizing_gain;
    use nalgebra::{Cholesky, DVector};

    fn mat(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(rows, cols, data)
    }

    /// docs/model.md §6 state space of `M q̈ + Ω q̇ + E q = u`: A = [[0, I], [−M⁻¹E, −M⁻¹Ω]],
    /// B = [0; M⁻¹].
    fn joint_space(
        m: &DMatrix<f64>,
        omega: &DMatrix<f64>,
        e: &DMatrix<f64>,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = m.nrows();
        let m_inv = m.clone().cholesky().expect("M is SPD").inverse();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n))
            .copy_from(&DMatrix::identity(n, n));
        a.view_mut((n, 0), (n, n)).copy_from(&(-(&m_inv * e)));
        a.view_mut((n, n), (n, n)).copy_from(&(-(&m_inv * omega)));
        let mut b = DMatrix::zeros(2 * n, n);
        b.view_mut((n, 0), (n, n)).copy_from(&m_inv);
        (a, b)
    }

    /// Two links with a negative-stiffness (Munk-moment-like) entry in E:
    /// M in kg·m², Ω in N·m·s/rad, E in N·m/rad. det(E) = −12.5 < 0.
    fn two_link() -> (DMatrix<f64>, DMatrix<f64>) {
        let m = mat(2, 2, &[0.8, 0.25, 0.25, 0.3]);
        let omega = mat(2, 2, &[1.2, 0.4, -0.3, 0.6]);
        let e = mat(2, 2, &[-6.0, 1.0, 0.5, 2.0]);
        joint_space(&m, &omega, &e)
    }

    /// A four-link, VCUUV-sized synthetic model (the real one comes from the symbolic
    /// derivation elsewhere): SPD inertia, nonsymmetric damping and stiffness with negative
    /// stiffness on the forward joints.
    fn four_link() -> (DMatrix<f64>, DMatrix<f64>) {
        let m = mat(
            4,
            4,
            &[
                1.10, 0.42, 0.15, 0.03, 0.42, 0.55, 0.20, 0.05, 0.15, 0.20, 0.22, 0.06, 0.03, 0.05,
                0.06, 0.08,
            ],
        );
        let omega = mat(
            4,
            4,
            &[
                3.0, 1.2, 0.5, 0.1, 0.4, 2.0, 0.8, 0.2, -0.2, 0.3, 1.1, 0.4, -0.1, 0.0, 0.2, 0.6,
            ],
        );
        let e = mat(
            4,
            4,
            &[
                -4.0, 1.2, 0.5, 0.1, 0.8, -2.5, 0.7, 0.2, 0.3, 0.4, -0.9, 0.3, 0.05, 0.1, 0.2, 0.4,
            ],
        );
        joint_space(&m, &omega, &e)
    }

    /// docs/model.md §7 actuator limits at 700 psi, in·lbf, converted with docs/model.md §1's factor.
    fn thesis_torque_limits() -> Vec<f64> {
        [1265.0, 661.8, 163.6, 131.0]
            .iter()
            .map(|u| u * 0.112984829)
            .collect()
    }

    /// Lyapunov's theorem, independent of any eigenvalue routine: P ≻ 0 and
    /// A_clᵀP + PA_cl ≺ 0 imply every eigenvalue of A_cl has Re < 0.
    fn assert_certified_stable(a_cl: &DMatrix<f64>, p: &DMatrix<f64>) {
        assert!(Cholesky::new(p.clone()).is_some(), "P must be ≻ 0");
        let derivative = a_cl.transpose() * p + p * a_cl;
        assert!(
            Cholesky::new(-derivative).is_some(),
            "A_clᵀP + PA_cl must be ≺ 0"
        );
    }

    #[test]
    fn bryson_rule_numbers() {
        // Q_ii = 1/0.1² = 100 (docs/model.md §7's 0.1 rad, 0.1 rad/s).
        let q = bryson_weight(&[0.1, 0.1]).unwrap();
        // 1/(0.1·0.1) rounds within 2 ulps of 100.
        assert!((q[(0, 0)] - 100.0).abs() <= 1e-12 && (q[(1, 1)] - 100.0).abs() <= 1e-12);
        assert_eq!(q[(0, 1)], 0.0);
        // R_ii = 1/u_max², u_max = 1265, 661.8, 163.6, 131.0 in·lbf × 0.112984829 N·m/(in·lbf)
        // = 142.925808685, 74.7733598322, 18.4843180244, 14.801012599 N·m; reciprocals of
        // the squares evaluated independently (Python, double precision).
        let r = bryson_weight(&thesis_torque_limits()).unwrap();
        let expected = [
            4.895292918245298e-05,
            1.7885710998765796e-04,
            2.926800604259853e-03,
            4.564751535516043e-03,
        ];
        for (i, want) in expected.iter().enumerate() {
            // Same operations in the same precision: agreement to a few ulps.
            assert!(
                (r[(i, i)] - want).abs() <= 1e-14 * want,
                "R_{i}{i} = {}",
                r[(i, i)]
            );
        }
        // Thesis bounds for the four-link tail: 100 on all 8 (or 12) diagonal entries.
        let q8 = JointErrorBounds::THESIS.state_weight(4).unwrap();
        let q12 = JointErrorBounds::THESIS.augmented_state_weight(4).unwrap();
        assert_eq!(q8.shape(), (8, 8));
        assert_eq!(q12.shape(), (12, 12));
        assert!(
            q12.diagonal().iter().all(|v| (v - 100.0).abs() <= 1e-12)
                && (q12.sum() - q12.trace()).abs() == 0.0
        );
        // Distinct bounds land in the right blocks: [q; q̇; q_I] for 2 joints.
        let bounds = JointErrorBounds {
            position: 0.5,
            velocity: 2.0,
            integral: 4.0,
        };
        let q6 = bounds.augmented_state_weight(2).unwrap();
        assert_eq!(
            q6.diagonal().as_slice(),
            &[4.0, 4.0, 0.25, 0.25, 0.0625, 0.0625]
        );
    }

    #[test]
    fn invalid_bryson_bounds_are_rejected() {
        assert_eq!(bryson_weight(&[]), Err(LqrError::Empty));
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            match bryson_weight(&[1.0, bad]) {
                Err(LqrError::InvalidBound { index: 1, value }) => {
                    assert!(value.is_nan() == bad.is_nan() && (bad.is_nan() || value == bad))
                }
                other => panic!("expected InvalidBound, got {other:?}"),
            }
        }
        assert_eq!(
            JointErrorBounds::THESIS.state_weight(0),
            Err(LqrError::Empty)
        );
        let bad = JointErrorBounds {
            integral: -0.1,
            ..JointErrorBounds::THESIS
        };
        assert!(bad.state_weight(2).is_ok(), "integral bound unused for 2N");
        assert_eq!(
            bad.augmented_state_weight(2),
            Err(LqrError::InvalidBound {
                index: 2,
                value: -0.1
            })
        );
    }

    #[test]
    fn augmentation_has_the_thesis_structure() {
        let (a, b) = two_link();
        let sys = AugmentedSystem::new(&a, &b).unwrap();
        assert_eq!((sys.joints(), sys.states()), (2, 6));
        // A_aug = [[A, 0], [−C, 0]] with C = [I 0], eqs 3.15: exact copies and ±1 entries.
        let expected_a = DMatrix::from_fn(6, 6, |i, j| match (i, j) {
            (i, j) if i < 4 && j < 4 => a[(i, j)],
            (4, 0) | (5, 1) => -1.0,
            _ => 0.0,
        });
        assert_eq!(sys.a(), &expected_a);
        let expected_b = DMatrix::from_fn(6, 2, |i, j| if i < 4 { b[(i, j)] } else { 0.0 });
        assert_eq!(sys.b(), &expected_b);
        let expected_br = DMatrix::from_fn(6, 2, |i, j| if i == j + 4 { 1.0 } else { 0.0 });
        assert_eq!(sys.reference_input(), &expected_br);
        let expected_c = DMatrix::from_fn(2, 6, |i, j| if i == j { 1.0 } else { 0.0 });
        assert_eq!(sys.output_matrix(), &expected_c);

        assert!(matches!(
            AugmentedSystem::new(&DMatrix::zeros(3, 3), &DMatrix::zeros(3, 1)),
            Err(LqrError::NotJointSpace { .. })
        ));
        assert!(matches!(
            AugmentedSystem::new(&DMatrix::zeros(4, 4), &DMatrix::zeros(4, 0)),
            Err(LqrError::NotJointSpace { .. })
        ));
    }

    #[test]
    fn two_link_state_feedback_stabilizes_the_unstable_plant() {
        let (a, b) = two_link();
        // Open-loop instability without an eigenvalue routine: det A = det(M⁻¹E) =
        // det E / det M < 0, and a real matrix of even order with negative determinant has a
        // real positive eigenvalue (complex pairs contribute |λ|² > 0 to the product).
        assert!(a.clone().lu().determinant() < 0.0);
        let q = JointErrorBounds::THESIS.state_weight(2).unwrap();
        let r = bryson_weight(&[50.0, 20.0]).unwrap();
        let lqr = Lqr::design(&a, &b, &q, &r).unwrap();
        assert_eq!(lqr.joints(), 2);
        assert!(lqr.closed_loop_poles().iter().all(|p| p.re < 0.0));
        assert_certified_stable(&lqr.closed_loop_matrix(), lqr.riccati().p());
        assert_eq!(lqr.closed_loop_matrix(), &a - &b * lqr.gain());
        assert_eq!(lqr.position_gain(), lqr.gain().columns(0, 2));
        assert_eq!(lqr.velocity_gain(), lqr.gain().columns(2, 2));
        assert!(matches!(
            Lqr::design(&a, &b.columns(0, 1).into_owned(), &q, &r),
            Err(LqrError::NotJointSpace { .. })
        ));
    }

    #[test]
    fn two_link_integral_design_stabilizes_and_tracks_steps_exactly() {
        let (a, b) = two_link();
        let q = JointErrorBounds::THESIS.augmented_state_weight(2).unwrap();
        let r = bryson_weight(&[50.0, 20.0]).unwrap();
        let lqr = IntegralLqr::design(&a, &b, &q, &r).unwrap();
        assert!(lqr.closed_loop_poles().iter().all(|p| p.re < 0.0));
        let a_cl = lqr.closed_loop_matrix();
        assert_certified_stable(&a_cl, lqr.riccati().p());

        // Steady state for a constant reference: 0 = A_cl x + B_r q_r ⇒ q = −C A_cl⁻¹ B_r q_r.
        let sys = lqr.system();
        let x_ss = a_cl.clone().lu().solve(sys.reference_input()).unwrap();
        let dc = -(sys.output_matrix() * &x_ss);
        // The integrator rows make q = q_r exact in exact arithmetic; the LU solve adds an
        // error ≈ κ(A_cl)·ε (κ ≈ 1e3 here), so 1e-10 is a conservative bound.
        assert!(
            (&dc - DMatrix::<f64>::identity(2, 2)).norm() <= 1e-10,
            "DC gain {dc}"
        );
        assert!((lqr.dc_gain().unwrap() - DMatrix::<f64>::identity(2, 2)).norm() <= 1e-10);

        // A constant torque disturbance d entering with u (ẋ = … + B_aug d) leaves no
        // steady-state angle error: −C A_cl⁻¹ B_aug = 0.
        let x_d = a_cl.lu().solve(sys.b()).unwrap();
        let dist_gain = sys.output_matrix() * x_d;
        // Entries are rad per N·m; the plant's static compliance is O(1) rad/(N·m), so 1e-10
        // is again round-off level.
        assert!(dist_gain.norm() <= 1e-10, "disturbance gain {dist_gain}");

        // Block accessors match the gain layout [K_p, K_d, K_I].
        assert_eq!(lqr.position_gain(), lqr.gain().columns(0, 2));
        assert_eq!(lqr.velocity_gain(), lqr.gain().columns(2, 2));
        assert_eq!(lqr.integral_gain(), lqr.gain().columns(4, 2));
    }

    #[test]
    fn four_link_designs_at_thesis_weights() {
        let (a, b) = four_link();
        let open = crate::spectrum::eigenvalues(&a).unwrap();
        assert!(
            crate::spectrum::spectral_abscissa(&open) > 0.0,
            "open loop unstable"
        );
        let r = bryson_weight(&thesis_torque_limits()).unwrap();

        let q8 = JointErrorBounds::THESIS.state_weight(4).unwrap();
        let lqr8 = Lqr::design(&a, &b, &q8, &r).unwrap();
        assert_certified_stable(&lqr8.closed_loop_matrix(), lqr8.riccati().p());

        let q12 = JointErrorBounds::THESIS.augmented_state_weight(4).unwrap();
        let lqr12 = IntegralLqr::design(&a, &b, &q12, &r).unwrap();
        assert_certified_stable(&lqr12.closed_loop_matrix(), lqr12.riccati().p());
        assert!((lqr12.dc_gain().unwrap() - DMatrix::<f64>::identity(4, 4)).norm() <= 1e-10);

        // Cross-check the 12-state Riccati solution by Newton–Kleinman from Bass's gain.
        let sys = lqr12.system();
        let k0 = bass_stabilizing_gain(sys.a(), sys.b()).unwrap();
        let nk = Care::try_new_newton_kleinman(sys.a(), sys.b(), &q12, &r, &k0).unwrap();
        let p = lqr12.riccati().p();
        // Independent methods, each accurate to ≈ κ·ε; 1e-9 relative is far above that and
        // far below any real disagreement.
        assert!((nk.p() - p).norm() <= 1e-9 * p.norm());
        assert!((nk.gain() - lqr12.gain()).norm() <= 1e-9 * lqr12.gain().norm());
        // Newton refinement takes the sign-function result (relative residual ≈ 2e-14 for
        // this problem) to round-off level: ≈ 2e-16 measured, 2e-15 ≈ 10ε allowed.
        assert!(lqr12.riccati().residual() <= 2e-15);
    }

    #[test]
    fn designs_for_one_to_eight_links() {
        for links in 1..=8 {
            // Deterministic chain-like model: M symmetric with Gershgorin-dominant diagonal
            // (so SPD), negative stiffness on the forward half of the joints, skew couplings.
            let m = DMatrix::from_fn(links, links, |i, j| {
                if i == j {
                    0.5 / (1.0 + i as f64) + 0.3
                } else {
                    0.02 / (1.0 + (i + j) as f64)
                }
            });
            let coupling = |i: usize, j: usize| i as f64 - j as f64;
            let omega = DMatrix::from_fn(links, links, |i, j| {
                if i == j { 1.0 } else { 0.1 * coupling(i, j) }
            });
            let e = DMatrix::from_fn(links, links, |i, j| match (i == j, 2 * i < links) {
                (true, true) => -3.0,
                (true, false) => 2.0,
                _ => 0.2 * coupling(i, j),
            });
            let (a, b) = joint_space(&m, &omega, &e);
            let open = crate::spectrum::eigenvalues(&a).unwrap();
            assert!(
                crate::spectrum::spectral_abscissa(&open) > 0.0,
                "N = {links}: unstable"
            );
            let r = bryson_weight(&vec![50.0; links]).unwrap();
            let bounds = JointErrorBounds::THESIS;

            let lqr = Lqr::design(&a, &b, &bounds.state_weight(links).unwrap(), &r).unwrap();
            assert_certified_stable(&lqr.closed_loop_matrix(), lqr.riccati().p());

            let q = bounds.augmented_state_weight(links).unwrap();
            let lqr_i = IntegralLqr::design(&a, &b, &q, &r).unwrap();
            assert_certified_stable(&lqr_i.closed_loop_matrix(), lqr_i.riccati().p());
            let dc_error =
                (lqr_i.dc_gain().unwrap() - DMatrix::<f64>::identity(links, links)).norm();
            // Round-off of the steady-state solve, as in the two-link test.
            assert!(dc_error <= 1e-10, "N = {links}: DC gain error {dc_error:e}");
            // Same bound as the Riccati module's random-problem test.
            assert!(lqr_i.riccati().residual() <= 1e-12);
        }
    }

    #[test]
    fn unstabilizable_integrator_is_reported() {
        // A plant whose torque cannot move joint 2 at all (B row zero, no coupling):
        // the joint-2 modes, including its integrator, are uncontrollable.
        let a = mat(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -1.0,
            ],
        );
        let b = mat(4, 2, &[0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
        let q = JointErrorBounds::THESIS.augmented_state_weight(2).unwrap();
        let r = bryson_weight(&[1.0, 1.0]).unwrap();
        assert!(matches!(
            IntegralLqr::design(&a, &b, &q, &r),
            Err(LqrError::Riccati(RiccatiError::NotStabilizable { .. }))
        ));
    }

    #[test]
    fn input_weight_shape_is_checked_by_the_riccati_layer() {
        let (a, b) = two_link();
        let q = JointErrorBounds::THESIS.state_weight(2).unwrap();
        let r = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 1.0, 1.0]));
        assert!(matches!(
            Lqr::design(&a, &b, &q, &r),
            Err(LqrError::Riccati(RiccatiError::ShapeMismatch {
                matrix: "R",
                ..
            }))
        ));
    }
}
