//! The continuous algebraic Riccati equation (CARE)
//!
//! ```text
//! AᵀP + PA + Q − PBR⁻¹BᵀP = 0,        K = R⁻¹BᵀP,
//! ```
//!
//! of the infinite-horizon LQR problem `min ∫ (xᵀQx + uᵀRu) dt` subject to `ẋ = Ax + Bu`,
//! whose optimal control is `u = −Kx` (docs/model.md §7, thesis eqs 3.6–3.9; the thesis's OCR
//! prints the gain as `K = −PBR⁻¹`, docs/model.md's `K = R⁻¹BᵀP` with `u = −Kx` is used here).
//!
//! `P` is the unique symmetric positive semidefinite *stabilizing* solution: all eigenvalues of
//! `A − BK` have negative real part. `xᵀPx` is the optimal cost from the initial state `x`, so
//! `P` carries the units of the cost `J` divided by the squared state units, and `K` maps state
//! units to input units (for joint-space models, N·m/rad, N·m·s/rad, N·m/(rad·s); see
//! [`crate::lqr`]).
//!
//! # Methods
//!
//! [`Care::try_new`] (the production solver):
//!
//! 1. Validate shapes and finiteness (and that `‖A‖_F²` does not overflow, without which
//!    balancing would not terminate), `R = Rᵀ ≻ 0`, `Q = Qᵀ ⪰ 0`, and test stabilizability of
//!    `(A, B)` and detectability of `(Q^{1/2}, A)` by the PBH rank test at every eigenvalue of
//!    `A` with `Re λ ≥ 0` (see [`PBH_TOLERANCE`], [`MARGINAL_EIGENVALUE_TOLERANCE`]).
//! 2. Scale: Parlett–Reinsch balancing of `A` (a diagonal change of state coordinates by powers
//!    of two, exact in floating point), then the cost scaling `Q → αQ`, `R → αR` (so
//!    `G = BR⁻¹Bᵀ → G/α`, `P → αP`, `K` unchanged; on the Hamiltonian the similarity
//!    `diag(I, αI)`) with `α` the power of two nearest `√(‖G‖/‖Q‖)`, so that the off-diagonal
//!    blocks of the Hamiltonian have equal norms.
//! 3. Matrix sign function of the Hamiltonian `H = [[A, −G], [−Q, −Aᵀ]]` by the Newton
//!    iteration `Z ← (μZ + (μZ)⁻¹)/2` with determinant scaling `μ = |det Z|^{−1/2n}` (Byers
//!    1987; Kenney & Laub 1991), switched off once the iteration is in its quadratic regime.
//!    The stable invariant subspace spanned by `[I; P]` is the null space of `sign(H) + I`, so
//!    `P` is the (consistent) least-squares solution of `[S₁₂; S₂₂ + I] P = −[S₁₁ + I; S₂₁]`
//!    (Roberts 1971; Gardiner & Laub 1986), computed by Householder QR.
//! 4. Newton refinement (Kleinman's iteration in correction form): solve the Lyapunov equation
//!    `(A − GP)ᵀΔ + Δ(A − GP) + 𝓡(P) = 0` for the correction `Δ`, where
//!    `𝓡(P) = AᵀP + PA + Q − PGP`; accept while the residual drops. One or two steps take the
//!    sign-function result to round-off level.
//! 5. Undo the scaling, refine once more in the caller's coordinates (where the residual is
//!    judged), then verify: relative residual ≤ [`MAX_RELATIVE_RESIDUAL`], or within the
//!    rounding error of its own evaluation ([`ROUNDING_FLOOR_FACTOR`]), and `A − BK` Hurwitz.
//!    Failing either gives an error, never a wrong gain.
//!
//! [`Care::try_new_newton_kleinman`] (the independent cross-check): Kleinman's original
//! iteration `P_{k+1}` from `(A − BK_k)ᵀP + P(A − BK_k) + Q + K_kᵀRK_k = 0`,
//! `K_{k+1} = R⁻¹BᵀP_{k+1}` from a caller-supplied stabilizing `K₀`, in the original coordinates
//! and without the Hamiltonian. [`bass_stabilizing_gain`] supplies a `K₀` independently of
//! the Riccati equation (Bass's method, via a shifted controllability Gramian). Convergence
//! is monotone and ultimately quadratic (Kleinman, IEEE TAC 13(1), 1968).
//!
//! The Lyapunov solves use [`crate::lyapunov::solve_continuous`] (Bartels–Stewart).

use nalgebra::{Cholesky, Complex, ComplexField, DMatrix, Dyn, SVD, SymmetricEigen};

use crate::lyapunov::{self, BadMatrix, LyapunovError, check_finite, check_norm, check_shape};
use crate::spectrum;

/// Largest accepted relative asymmetry `‖M − Mᵀ‖_F / ‖M‖_F` of `Q` and `R`. Weights assembled
/// in floating point (e.g. `CᵀC`) are symmetric to a few ε; anything above 1e-10 is a modelling
/// mistake, not round-off. Accepted matrices are symmetrised.
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// `Q` is accepted as positive semidefinite when its smallest eigenvalue is at least
/// `−SEMIDEFINITE_TOLERANCE · max|λ(Q)|` (round-off in a computed PSD matrix is a few
/// ε·‖Q‖; genuinely indefinite weights are far beyond 1e-10).
pub const SEMIDEFINITE_TOLERANCE: f64 = 1e-10;

/// PBH rank test threshold: `[A − λI, B R^{−1/2}]` (resp. `[A − λI; Q^{1/2}]`) is declared rank
/// deficient when its smallest singular value is at most `PBH_TOLERANCE` times its Frobenius
/// norm (on the balanced system). The value is ≈ √ε: a defective eigenvalue is only determined
/// to O(√ε), and a mode that is controllable only at that level would give a Riccati solution
/// too ill-conditioned to be meaningful.
pub const PBH_TOLERANCE: f64 = 1e-8;

/// Eigenvalues of `A` with `Re λ ≥ −MARGINAL_EIGENVALUE_TOLERANCE · ‖A‖_F` (balanced) are
/// PBH-tested, so that eigenvalues on the imaginary axis perturbed slightly to the left by
/// round-off (up to O(√ε) for defective ones) are still tested.
pub const MARGINAL_EIGENVALUE_TOLERANCE: f64 = 1e-6;

/// Largest accepted relative residual ([`Care::residual`]). With Newton refinement the residual
/// reaches a small multiple of ε (≈ 1e-16); 1e-10 leaves room for ill-conditioned but valid
/// problems while refusing anything that is not a solution to at least ten digits.
pub const MAX_RELATIVE_RESIDUAL: f64 = 1e-10;

/// A residual is also accepted when `‖𝓡(P)‖_F ≤ ROUNDING_FLOOR_FACTOR · ε · (‖|Aᵀ||P|‖_F +
/// ‖|P||A|‖_F + ‖Q‖_F + ‖|P||G||P|‖_F)`: the size of the rounding error of evaluating `𝓡(P)`
/// itself in floating point (Higham, *Accuracy and Stability of Numerical Algorithms*, §3.5:
/// a product's error is bounded by `nε` times the product of the absolute values; one `ε`
/// without the `n` is its typical size, errors adding like a random walk). Near that level the
/// residual no longer tells a better `P` from a worse one. It matters only for badly scaled
/// loops: for a stiff 8-link vehicle whose poles span −1 to −7·10⁵ rad/s the products inside
/// `AᵀP` cancel eight digits, the refined relative residual stops at ≈ 1e-9 and this bound sits
/// near 4e-8 (a solution wrong in its seventh digit, 6e-7, is still refused); for the VCUUV
/// the first test decides (residual ≈ 1e-16).
pub const ROUNDING_FLOOR_FACTOR: f64 = 1.0;

/// The rounding floor ([`ROUNDING_FLOOR_FACTOR`]) excuses a relative residual only up to this
/// bound. Where `P` is huge and `PGP` cancels (an uncontrollable mode with a time constant of
/// days beside a fast one), the floor itself grows without limit and would accept a `P` wrong
/// by orders of magnitude (relative residual O(1)); the stiff loops the floor exists for stop
/// near 1e-9.
pub const MAX_FLOOR_RELATIVE_RESIDUAL: f64 = 1e-6;

/// Upper bound on sign-function Newton iterations. With determinant scaling the problems of
/// this crate's tests (Hamiltonian eigenvalues spread over four decades) take 3–8; reaching
/// 100 means the Hamiltonian has (nearly) imaginary eigenvalues.
const MAX_SIGN_ITERATIONS: usize = 100;

/// Relative step size below which determinant scaling is switched off: scaling only helps far
/// from convergence and can disturb the final quadratic phase (Higham, *Functions of
/// Matrices*, 2008, ch. 5).
const SIGN_UNSCALED_BELOW: f64 = 1e-2;

/// Relative step size at which the sign iteration is considered converged; one more
/// (quadratically convergent) unscaled step is then taken, bringing the error to ≈ ε.
const SIGN_CONVERGED_BELOW: f64 = 1e-8;

/// Maximum Newton refinement steps after the sign function (one or two are used in practice).
const MAX_REFINEMENT_STEPS: usize = 8;

/// Maximum iterations of the stand-alone Newton–Kleinman solver. Its convergence is monotone
/// but only linear far from the solution, e.g. from Bass's aggressive initial gain (10–20
/// iterations in this crate's tests).
const MAX_NEWTON_KLEINMAN_ITERATIONS: usize = 200;

/// Newton–Kleinman stops when the relative change of `P` falls below this ...
const NEWTON_KLEINMAN_CONVERGED_BELOW: f64 = 1e-13;

/// ... or, once it is below this, stops decreasing (round-off floor reached).
const NEWTON_KLEINMAN_STAGNATION_BELOW: f64 = 1e-8;

/// Why a Riccati equation was not solved (no gain is returned rather than a wrong one).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// There are no states or no inputs.
    #[error(
        "the Riccati equation needs at least one state and one input (got {states} states, {inputs} inputs)"
    )]
    Empty {
        /// Number of states (rows of A).
        states: usize,
        /// Number of inputs (columns of B).
        inputs: usize,
    },
    /// A matrix has the wrong shape for the problem (`A` n×n, `B` n×m, `Q` n×n, `R` m×m,
    /// gain m×n).
    #[error("{matrix} must be {expected_rows}×{expected_cols}, got {rows}×{cols}")]
    ShapeMismatch {
        /// Which argument.
        matrix: &'static str,
        /// Rows it should have.
        expected_rows: usize,
        /// Columns it should have.
        expected_cols: usize,
        /// Rows it has.
        rows: usize,
        /// Columns it has.
        cols: usize,
    },
    /// A matrix holds NaN or ±∞.
    #[error("{matrix} contains a non-finite entry")]
    NonFinite {
        /// Which argument.
        matrix: &'static str,
    },
    /// A state matrix has entries so large (above about 1e154) that the sum of their squares
    /// overflows, so it can be neither balanced nor have its eigenvalues computed.
    #[error("{matrix} is too large: the sum of its squared entries overflows")]
    Overflow {
        /// Which matrix (`"A"`, or `"A − BK₀"` for the initial closed loop of Newton–Kleinman).
        matrix: &'static str,
    },
    /// `R` is not symmetric (relative asymmetry above [`SYMMETRY_TOLERANCE`]).
    #[error("R is not symmetric (relative asymmetry {relative_asymmetry:e})")]
    RNotSymmetric {
        /// `‖R − Rᵀ‖_F / ‖R‖_F`.
        relative_asymmetry: f64,
    },
    /// `R` is symmetric but not positive definite (its Cholesky factorization fails).
    #[error("R is not positive definite")]
    RNotPositiveDefinite,
    /// `Q` is not symmetric (relative asymmetry above [`SYMMETRY_TOLERANCE`]).
    #[error("Q is not symmetric (relative asymmetry {relative_asymmetry:e})")]
    QNotSymmetric {
        /// `‖Q − Qᵀ‖_F / ‖Q‖_F`.
        relative_asymmetry: f64,
    },
    /// `Q` has a clearly negative eigenvalue (beyond [`SEMIDEFINITE_TOLERANCE`]).
    #[error("Q is not positive semidefinite (smallest eigenvalue {min_eigenvalue:e})")]
    QNotPositiveSemidefinite {
        /// The smallest eigenvalue of the symmetrised `Q`.
        min_eigenvalue: f64,
    },
    /// `(A, B)` is not stabilizable: a mode of `A` with `Re λ ≥ 0` cannot be moved by the
    /// inputs (PBH test).
    #[error(
        "(A, B) is not stabilizable: mode λ = {eigenvalue} is uncontrollable (relative σ_min {relative_singular_value:e})"
    )]
    NotStabilizable {
        /// The offending eigenvalue of `A` (1/s for a state matrix in 1/s).
        eigenvalue: Complex<f64>,
        /// Smallest singular value of `[A − λI, BR^{−1/2}]` relative to its Frobenius norm.
        relative_singular_value: f64,
    },
    /// `(Q^{1/2}, A)` is not detectable: a mode of `A` with `Re λ ≥ 0` is not seen by the cost,
    /// so the optimal control would leave it alone and the LQR would not stabilize.
    #[error(
        "(Q^1/2, A) is not detectable: mode λ = {eigenvalue} is unobserved by the cost (relative σ_min {relative_singular_value:e})"
    )]
    NotDetectable {
        /// The offending eigenvalue of `A`.
        eigenvalue: Complex<f64>,
        /// Smallest singular value of `[A − λI; Q^{1/2}]` relative to its Frobenius norm.
        relative_singular_value: f64,
    },
    /// `(A, B)` is not controllable, so [`bass_stabilizing_gain`]'s Gramian is singular.
    #[error("(A, B) is not controllable: Bass's shifted Gramian is not positive definite")]
    NotControllable,
    /// An eigenvalue, singular-value or Schur decomposition from nalgebra did not converge.
    #[error("the {what} decomposition did not converge")]
    DecompositionFailed {
        /// Which decomposition.
        what: &'static str,
    },
    /// A sign-function iterate was singular: the Hamiltonian has an eigenvalue at (or
    /// numerically at) zero.
    #[error("sign-function iterate {iteration} is singular (Hamiltonian eigenvalue near 0)")]
    SingularSignIterate {
        /// Iteration at which it happened (1-based).
        iteration: usize,
    },
    /// The sign-function iteration did not converge: the Hamiltonian has eigenvalues on or
    /// very near the imaginary axis.
    #[error(
        "matrix sign iteration did not converge in {iterations} iterations (last relative step {relative_step:e})"
    )]
    SignIterationNotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Last relative change `‖Z_{k+1} − Z_k‖_F / ‖Z_{k+1}‖_F`.
        relative_step: f64,
    },
    /// The stable invariant subspace is not of the form `[I; P]` to working precision.
    #[error("the stable invariant subspace of the Hamiltonian is rank deficient")]
    SubspaceRankDeficient,
    /// A Lyapunov solve inside Newton–Kleinman or [`bass_stabilizing_gain`] failed.
    #[error("Lyapunov solve failed: {0}")]
    Lyapunov(#[from] LyapunovError),
    /// The supplied initial gain of Newton–Kleinman does not stabilize `A − BK₀`.
    #[error("initial gain is not stabilizing (spectral abscissa {spectral_abscissa:e})")]
    InitialGainNotStabilizing {
        /// Largest real part of the eigenvalues of `A − BK₀`.
        spectral_abscissa: f64,
    },
    /// Newton–Kleinman did not converge.
    #[error(
        "Newton–Kleinman did not converge in {iterations} iterations (last relative change {relative_change:e})"
    )]
    NewtonKleinmanNotConverged {
        /// Iterations performed.
        iterations: usize,
        /// Last relative change of `P`.
        relative_change: f64,
    },
    /// The final relative residual exceeds [`MAX_RELATIVE_RESIDUAL`] (or is NaN).
    #[error("relative Riccati residual {residual:e} exceeds {tolerance:e}")]
    ResidualTooLarge {
        /// Relative residual reached.
        residual: f64,
        /// Threshold it had to meet.
        tolerance: f64,
    },
    /// The computed `P` satisfies the equation but `A − BK` is not Hurwitz.
    #[error(
        "the computed solution is not stabilizing (closed-loop spectral abscissa {spectral_abscissa:e})"
    )]
    NotStabilizing {
        /// Largest real part of the closed-loop eigenvalues.
        spectral_abscissa: f64,
    },
}

/// Solution of a continuous algebraic Riccati equation: the stabilizing `P`, the LQR gain
/// `K = R⁻¹BᵀP` (control law `u = −Kx`), and the verification data.
#[derive(Debug, Clone)]
pub struct Care {
    p: DMatrix<f64>,
    gain: DMatrix<f64>,
    residual: f64,
    poles: Vec<Complex<f64>>,
}

impl Care {
    /// Solves `AᵀP + PA + Q − PBR⁻¹BᵀP = 0` by the scaled matrix sign function with Newton
    /// refinement (module docs, steps 1–5).
    ///
    /// `a`: n×n state matrix (1/s); `b`: n×m input matrix (state units per input unit per
    /// second); `q`: n×n symmetric PSD state weight (cost per squared state unit per second);
    /// `r`: m×m symmetric positive definite input weight (cost per squared input unit per
    /// second).
    ///
    /// # Errors
    ///
    /// Any [`RiccatiError`]: invalid input, unstabilizable / undetectable problems, numerical
    /// failure, or a solution failing verification.
    pub fn try_new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, RiccatiError> {
        let problem = Problem::validate(a, b, q, r)?;
        let p = problem.solve_by_sign_function()?;
        problem.verify(p)
    }

    /// Solves the same equation by Kleinman's Newton iteration from the stabilizing gain
    /// `initial_gain` (m×n, same units as [`Care::gain`]), without the Hamiltonian or any
    /// rescaling: the independent method used to cross-check [`Care::try_new`].
    /// [`bass_stabilizing_gain`] provides a suitable `initial_gain`.
    ///
    /// # Errors
    ///
    /// As [`Care::try_new`], plus [`RiccatiError::InitialGainNotStabilizing`],
    /// [`RiccatiError::Lyapunov`] and [`RiccatiError::NewtonKleinmanNotConverged`].
    pub fn try_new_newton_kleinman(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        initial_gain: &DMatrix<f64>,
    ) -> Result<Self, RiccatiError> {
        let problem = Problem::validate(a, b, q, r)?;
        let p = problem.solve_by_newton_kleinman(initial_gain)?;
        problem.verify(p)
    }

    /// The stabilizing solution `P` (n×n, symmetric positive semidefinite); `xᵀPx` is the
    /// optimal cost from state `x` (cost units per squared state unit).
    pub fn p(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// The optimal gain `K = R⁻¹BᵀP` (m×n) of the control law `u = −Kx` (input units per state
    /// unit, e.g. N·m/rad).
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// Relative Frobenius residual of the returned `P`,
    /// `‖AᵀP + PA + Q − PGP‖_F / (‖AᵀP‖_F + ‖PA‖_F + ‖Q‖_F + ‖PGP‖_F)` with `G = BR⁻¹Bᵀ`,
    /// evaluated in the caller's coordinates; at most [`MAX_RELATIVE_RESIDUAL`] (dimensionless).
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// Eigenvalues of the closed-loop matrix `A − BK` (1/s for `A` in 1/s), sorted by
    /// decreasing real part, so the first is the slowest; all have negative real part.
    pub fn closed_loop_poles(&self) -> &[Complex<f64>] {
        &self.poles
    }
}

/// A stabilizing state-feedback gain `K₀` (m×n, `u = −K₀x`) by Bass's method, independent of
/// the Riccati equation: with `β > max(−Re λ(A))` (here `β = 1.5‖A‖_F`, or 1 s⁻¹ if `A = 0`)
/// solve `(A + βI)W + W(A + βI)ᵀ = 2BBᵀ`; `W ≻ 0` for controllable `(A, B)`, and
/// `K₀ = 2BᵀW⁻¹` places every eigenvalue of `A − BK₀` left of `−β`, because
/// `A + βI − 2BBᵀW⁻¹ = −W(A + βI)ᵀW⁻¹` (Armstrong, IEEE TAC 20(1), 1975).
///
/// Intended as the starting point of [`Care::try_new_newton_kleinman`]. The gain is
/// aggressive (poles left of `−β`), so Newton–Kleinman needs a few more iterations from it.
///
/// # Errors
///
/// Shape / finiteness errors, [`RiccatiError::NotControllable`] when the Gramian is not
/// positive definite, or a Lyapunov failure.
pub fn bass_stabilizing_gain(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
) -> Result<DMatrix<f64>, RiccatiError> {
    let n = a.nrows();
    let m = b.ncols();
    if n == 0 || m == 0 {
        return Err(RiccatiError::Empty {
            states: n,
            inputs: m,
        });
    }
    check_shape("A", a, n, n)?;
    check_shape("B", b, n, m)?;
    check_finite("A", a)?;
    check_finite("B", b)?;
    check_norm("A", a)?;
    let norm_a = a.norm();
    let beta = if norm_a > 0.0 { 1.5 * norm_a } else { 1.0 };
    // solve_continuous solves ÂᵀW + WÂ + Q = 0; Â = −(A + βI)ᵀ gives the equation above.
    let shifted = -(a + DMatrix::identity(n, n) * beta).transpose();
    let w = lyapunov::solve_continuous(&shifted, &(b * b.transpose() * 2.0))?;
    let chol = Cholesky::new(w).ok_or(RiccatiError::NotControllable)?;
    Ok(chol.solve(b).transpose() * 2.0)
}

/// A validated problem in the caller's coordinates.
struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    r_chol: Cholesky<f64, Dyn>,
    /// G = B R⁻¹ Bᵀ (symmetric PSD).
    g: DMatrix<f64>,
    /// Q^{1/2} (symmetric PSD square root).
    q_sqrt: DMatrix<f64>,
    /// Smallest eigenvalue of Q.
    q_min_eigenvalue: f64,
}

impl Problem {
    fn validate(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<Self, RiccatiError> {
        let n = a.nrows();
        let m = b.ncols();
        if n == 0 || m == 0 {
            return Err(RiccatiError::Empty {
                states: n,
                inputs: m,
            });
        }
        check_shape("A", a, n, n)?;
        check_shape("B", b, n, m)?;
        check_shape("Q", q, n, n)?;
        check_shape("R", r, m, m)?;
        check_finite("A", a)?;
        check_finite("B", b)?;
        check_finite("Q", q)?;
        check_finite("R", r)?;
        check_norm("A", a)?;

        let r = symmetrised(r)
            .map_err(|relative_asymmetry| RiccatiError::RNotSymmetric { relative_asymmetry })?;
        let r_chol = Cholesky::new(r.clone()).ok_or(RiccatiError::RNotPositiveDefinite)?;

        let q = symmetrised(q)
            .map_err(|relative_asymmetry| RiccatiError::QNotSymmetric { relative_asymmetry })?;
        let is_diagonal = q
            .iter()
            .enumerate()
            .all(|(k, &v)| k % n == k / n || v == 0.0);
        let (q_eigenvalues, q_sqrt) = if is_diagonal {
            // Diagonal weights (Bryson's rule): eigenvalues and square root are exact.
            let diagonal = q.diagonal();
            let root = diagonal.map(|v| v.max(0.0).sqrt());
            (diagonal, DMatrix::from_diagonal(&root))
        } else {
            let eig = SymmetricEigen::try_new(q.clone(), f64::EPSILON, 100 * n)
                .ok_or(RiccatiError::DecompositionFailed { what: "Q eigen" })?;
            let root = eig.eigenvalues.map(|v| v.max(0.0).sqrt());
            let q_sqrt =
                &eig.eigenvectors * DMatrix::from_diagonal(&root) * eig.eigenvectors.transpose();
            (eig.eigenvalues, q_sqrt)
        };
        let q_min_eigenvalue = q_eigenvalues.min();
        if q_min_eigenvalue < -SEMIDEFINITE_TOLERANCE * q_eigenvalues.amax() {
            return Err(RiccatiError::QNotPositiveSemidefinite {
                min_eigenvalue: q_min_eigenvalue,
            });
        }

        let g_half = r_chol.solve(&b.transpose()); // R⁻¹Bᵀ
        let g = b * g_half;
        let g = (&g + g.transpose()) * 0.5;

        let problem = Problem {
            a: a.clone(),
            b: b.clone(),
            q,
            r,
            r_chol,
            g,
            q_sqrt,
            q_min_eigenvalue,
        };
        problem.check_stabilizable_detectable()?;
        Ok(problem)
    }

    /// PBH tests on the balanced system `(D⁻¹AD, D⁻¹BL⁻ᵀ, Q^{1/2}D)`, `R = LLᵀ`, at each
    /// distinct eigenvalue with `Re λ ≥ −MARGINAL_EIGENVALUE_TOLERANCE·‖Ã‖_F` (one of each
    /// conjugate pair; eigenvalues closer than `PBH_TOLERANCE·‖Ã‖_F` to an already tested one
    /// are skipped, since an uncontrollable left eigenvector at λ₁ already makes
    /// `σ_min([Ã − λ₂I, B̃]) ≤ |λ₁ − λ₂|`).
    fn check_stabilizable_detectable(&self) -> Result<(), RiccatiError> {
        let n = self.a.nrows();
        let mut a_bal = self.a.clone();
        let d = spectrum::balance(&mut a_bal).ok_or(RiccatiError::Overflow { matrix: "A" })?;
        let l = self.r_chol.l();
        let b_norm = l
            .solve_lower_triangular(&self.b.transpose())
            .ok_or(RiccatiError::RNotPositiveDefinite)?
            .transpose(); // B L⁻ᵀ
        let b_bal = DMatrix::from_fn(n, b_norm.ncols(), |i, j| b_norm[(i, j)] / d[i]);
        let c_bal = DMatrix::from_fn(n, n, |i, j| self.q_sqrt[(i, j)] * d[j]);

        let eigenvalues =
            spectrum::eigenvalues(&a_bal).ok_or(RiccatiError::DecompositionFailed {
                what: "Schur (eigenvalues of A)",
            })?;
        let a_norm = a_bal.norm();
        let c_norm = c_bal.norm();
        // σ_min(Q^{1/2}D) ≥ √λ_min(Q)·min dᵢ bounds σ_min([Ã − λI; C̃]) from below; when it
        // clears the threshold the detectability SVD is unnecessary (always so for Q ≻ 0
        // unless Q is nearly singular).
        let c_sigma_floor = self.q_min_eigenvalue.max(0.0).sqrt() * d.min();
        let re_floor = -MARGINAL_EIGENVALUE_TOLERANCE * a_norm;
        let cluster = PBH_TOLERANCE * a_norm;
        let mut tested: Vec<Complex<f64>> = Vec::new();
        for &lambda in eigenvalues
            .iter()
            .filter(|l| l.re >= re_floor && l.im >= 0.0)
        {
            // A nearly real eigenvalue is tested at its real part (real arithmetic; the
            // shift changes σ_min by at most |Im λ| ≤ the cluster radius).
            let lambda = if lambda.im.abs() <= cluster {
                Complex::new(lambda.re, 0.0)
            } else {
                lambda
            };
            if tested.iter().any(|t| (t - lambda).norm() <= cluster) {
                continue;
            }
            tested.push(lambda);
            let sigma = pbh_relative_sigma(&a_bal, lambda, &b_bal, false)?;
            if sigma <= PBH_TOLERANCE {
                return Err(RiccatiError::NotStabilizable {
                    eigenvalue: lambda,
                    relative_singular_value: sigma,
                });
            }
            let norm_bound = (a_norm + (n as f64).sqrt() * lambda.norm()).hypot(c_norm);
            if c_sigma_floor > PBH_TOLERANCE * norm_bound {
                continue;
            }
            let sigma = pbh_relative_sigma(&a_bal, lambda, &c_bal, true)?;
            if sigma <= PBH_TOLERANCE {
                return Err(RiccatiError::NotDetectable {
                    eigenvalue: lambda,
                    relative_singular_value: sigma,
                });
            }
        }
        Ok(())
    }

    /// Steps 2–4 of the module docs; returns `P` in the caller's coordinates.
    fn solve_by_sign_function(&self) -> Result<DMatrix<f64>, RiccatiError> {
        let n = self.a.nrows();
        // Balancing: Ã = D⁻¹AD, G̃ = D⁻¹GD⁻¹, Q̃ = DQD, P̃ = DPD.
        let mut a_w = self.a.clone();
        let d = spectrum::balance(&mut a_w).ok_or(RiccatiError::Overflow { matrix: "A" })?;
        let g_bal = DMatrix::from_fn(n, n, |i, j| self.g[(i, j)] / (d[i] * d[j]));
        let q_bal = DMatrix::from_fn(n, n, |i, j| self.q[(i, j)] * d[i] * d[j]);
        // Cost scaling by a power of two α ≈ √(‖G̃‖/‖Q̃‖): P̂ = αP̃.
        let (g_norm, q_norm) = (g_bal.norm(), q_bal.norm());
        let alpha = if g_norm > 0.0 && q_norm > 0.0 {
            (0.5 * (g_norm / q_norm).log2()).round().exp2()
        } else {
            1.0
        };
        let g_w = g_bal / alpha;
        let q_w = q_bal * alpha;

        let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
        h.view_mut((0, 0), (n, n)).copy_from(&a_w);
        h.view_mut((0, n), (n, n)).copy_from(&(-&g_w));
        h.view_mut((n, 0), (n, n)).copy_from(&(-&q_w));
        h.view_mut((n, n), (n, n)).copy_from(&(-a_w.transpose()));

        let sign = matrix_sign(h)?;
        let p_w = stable_subspace_solution(&sign, n)?;
        let p_w = refine(&a_w, &g_w, &q_w, p_w);
        Ok(DMatrix::from_fn(n, n, |i, j| {
            p_w[(i, j)] / (alpha * d[i] * d[j])
        }))
    }

    /// Kleinman's iteration from `k0` in the caller's coordinates.
    fn solve_by_newton_kleinman(&self, k0: &DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
        let (n, m) = (self.a.nrows(), self.b.ncols());
        check_shape("initial gain", k0, m, n)?;
        check_finite("initial gain", k0)?;
        let initial_closed_loop = &self.a - &self.b * k0;
        check_norm("A − BK₀", &initial_closed_loop)?;
        let initial_poles = spectrum::eigenvalues(&initial_closed_loop).ok_or(
            RiccatiError::DecompositionFailed {
                what: "Schur (initial closed loop)",
            },
        )?;
        let spectral_abscissa = spectrum::spectral_abscissa(&initial_poles);
        let stable = spectral_abscissa < 0.0; // false for NaN
        if !stable {
            return Err(RiccatiError::InitialGainNotStabilizing { spectral_abscissa });
        }

        let mut k = k0.clone();
        let mut previous: Option<DMatrix<f64>> = None;
        let mut previous_change = f64::INFINITY;
        for _ in 0..MAX_NEWTON_KLEINMAN_ITERATIONS {
            let a_cl = &self.a - &self.b * &k;
            let weight = &self.q + k.transpose() * &self.r * &k;
            let p = lyapunov::solve_continuous(&a_cl, &weight)?;
            k = self.r_chol.solve(&(self.b.transpose() * &p));
            if let Some(prev) = previous.as_ref() {
                let diff = (&p - prev).norm();
                let change = if diff == 0.0 { 0.0 } else { diff / p.norm() };
                if change <= NEWTON_KLEINMAN_CONVERGED_BELOW
                    || (change <= NEWTON_KLEINMAN_STAGNATION_BELOW && change >= previous_change)
                {
                    return Ok(p);
                }
                previous_change = change;
            }
            previous = Some(p);
        }
        Err(RiccatiError::NewtonKleinmanNotConverged {
            iterations: MAX_NEWTON_KLEINMAN_ITERATIONS,
            relative_change: previous_change,
        })
    }

    /// Step 5: residual and closed-loop stability, in the caller's coordinates.
    fn verify(&self, p: DMatrix<f64>) -> Result<Care, RiccatiError> {
        let p = (&p + p.transpose()) * 0.5;
        // The sign function and its refinement work in balanced, cost-scaled coordinates; the
        // residual is judged in the caller's, where one more refinement can still help.
        let p = refine(&self.a, &self.g, &self.q, p);
        let (residual, within_tolerance) = verified_residual(&self.a, &self.g, &self.q, &p);
        if !within_tolerance {
            return Err(RiccatiError::ResidualTooLarge {
                residual,
                tolerance: MAX_RELATIVE_RESIDUAL,
            });
        }
        let gain = self.r_chol.solve(&(self.b.transpose() * &p));
        let poles = spectrum::eigenvalues(&(&self.a - &self.b * &gain)).ok_or(
            RiccatiError::DecompositionFailed {
                what: "Schur (closed loop)",
            },
        )?;
        let spectral_abscissa = spectrum::spectral_abscissa(&poles);
        let stable = spectral_abscissa < 0.0; // false for NaN
        if !stable {
            return Err(RiccatiError::NotStabilizing { spectral_abscissa });
        }
        Ok(Care {
            p,
            gain,
            residual,
            poles,
        })
    }
}

/// Newton iteration for the matrix sign function with determinant scaling.
fn matrix_sign(mut z: DMatrix<f64>) -> Result<DMatrix<f64>, RiccatiError> {
    let dim = z.nrows() as f64;
    let mut inverse = z.clone();
    let mut pivots = Vec::with_capacity(z.nrows());
    let mut scaled = true;
    let mut step = f64::INFINITY;
    for iteration in 1..=MAX_SIGN_ITERATIONS {
        inverse.copy_from(&z);
        let log_abs_det = invert_in_place(&mut inverse, &mut pivots)
            .ok_or(RiccatiError::SingularSignIterate { iteration })?;
        // μ = |det Z|^{−1/dim}, from log|det Z| (det itself over/underflows).
        let mu = if scaled {
            (-log_abs_det / dim).exp()
        } else {
            1.0
        };
        if !(mu.is_finite() && mu > 0.0) {
            return Err(RiccatiError::SingularSignIterate { iteration });
        }
        // Z ← (μZ + Z⁻¹/μ)/2 in place, accumulating ‖ΔZ‖_F and ‖Z_new‖_F.
        let (mut diff2, mut norm2) = (0.0, 0.0);
        for (zv, &iv) in z.iter_mut().zip(inverse.iter()) {
            let next = 0.5 * (mu * *zv + iv / mu);
            diff2 += (next - *zv) * (next - *zv);
            norm2 += next * next;
            *zv = next;
        }
        step = (diff2 / norm2).sqrt();
        if !step.is_finite() {
            return Err(RiccatiError::SingularSignIterate { iteration });
        }
        if step <= SIGN_CONVERGED_BELOW {
            // One final unscaled step: quadratic convergence squares the remaining error.
            inverse.copy_from(&z);
            invert_in_place(&mut inverse, &mut pivots).ok_or(
                RiccatiError::SingularSignIterate {
                    iteration: iteration + 1,
                },
            )?;
            return Ok((z + inverse) * 0.5);
        }
        if step <= SIGN_UNSCALED_BELOW {
            scaled = false;
        }
    }
    Err(RiccatiError::SignIterationNotConverged {
        iterations: MAX_SIGN_ITERATIONS,
        relative_step: step,
    })
}

/// In-place inverse of the square matrix `m` by Gauss–Jordan elimination with partial (row)
/// pivoting, returning `log |det m|`, or `None` if a pivot is zero or anything non-finite
/// appears. `pivots` is scratch space.
///
/// This is the inner kernel of the sign iteration (about ten inverses of the 2n×2n
/// Hamiltonian iterate per solve). Gauss–Jordan with partial pivoting is as accurate as
/// LU-based inversion in practice (Higham, *Accuracy and Stability of Numerical Algorithms*,
/// §14.4) and, written on the contiguous column-major storage, several times faster than
/// nalgebra's generic `LU::try_inverse` at these sizes.
fn invert_in_place(m: &mut DMatrix<f64>, pivots: &mut Vec<usize>) -> Option<f64> {
    let n = m.nrows();
    pivots.clear();
    let a = m.as_mut_slice(); // column-major: entry (i, j) at i + n·j
    let mut column_k = vec![0.0; n];
    let mut log_abs_det = 0.0;
    for k in 0..n {
        // Pivot: largest |a_ik| among the rows not yet used.
        let col = &a[n * k..n * (k + 1)];
        let (p, &pivot) = col[k..]
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))
            .map(|(i, v)| (i + k, v))?;
        if pivot == 0.0 || !pivot.is_finite() {
            return None;
        }
        pivots.push(p);
        if p != k {
            for j in 0..n {
                a.swap(k + n * j, p + n * j);
            }
        }
        log_abs_det += pivot.abs().ln();
        // Save the multipliers of column k, then form the new column k.
        column_k.copy_from_slice(&a[n * k..n * (k + 1)]);
        let inv_pivot = 1.0 / pivot;
        for (i, v) in a[n * k..n * (k + 1)].iter_mut().enumerate() {
            *v = if i == k {
                inv_pivot
            } else {
                -column_k[i] * inv_pivot
            };
        }
        // Every other column: scale the pivot row, eliminate it from the other rows. The
        // update runs over all rows (branch-free, vectorizable) and row k is then overwritten
        // with its scaled value.
        for j in (0..n).filter(|&j| j != k) {
            let col_j = &mut a[n * j..n * (j + 1)];
            let akj = col_j[k] * inv_pivot;
            if akj != 0.0 {
                for (v, &c) in col_j.iter_mut().zip(column_k.iter()) {
                    *v -= c * akj;
                }
            }
            col_j[k] = akj;
        }
    }
    // Undo the row interchanges as column interchanges, in reverse order.
    for (k, &p) in pivots.iter().enumerate().rev() {
        if p != k {
            for i in 0..n {
                a.swap(i + n * k, i + n * p);
            }
        }
    }
    if a.iter().all(|v| v.is_finite()) {
        Some(log_abs_det)
    } else {
        None
    }
}

/// `P` from `[S₁₂; S₂₂ + I] P = −[S₁₁ + I; S₂₁]` by Householder QR (2n×n least squares).
fn stable_subspace_solution(sign: &DMatrix<f64>, n: usize) -> Result<DMatrix<f64>, RiccatiError> {
    let identity = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&sign.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(sign.view((n, n), (n, n)) + &identity));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(sign.view((0, 0), (n, n)) + &identity)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-sign.view((n, 0), (n, n))));

    let qr = lhs.qr();
    let r = qr.r();
    let diag_max = r.diagonal().amax();
    let rank_floor = 2.0 * n as f64 * f64::EPSILON * diag_max;
    let full_rank = diag_max > 0.0 && r.diagonal().iter().all(|v| v.abs() > rank_floor);
    if !full_rank {
        return Err(RiccatiError::SubspaceRankDeficient);
    }
    qr.q_tr_mul(&mut rhs);
    let top = rhs.rows(0, n).into_owned();
    let p = r
        .solve_upper_triangular(&top)
        .ok_or(RiccatiError::SubspaceRankDeficient)?;
    Ok((&p + p.transpose()) * 0.5)
}

/// Newton refinement in correction form; keeps the best iterate (never makes `P` worse).
fn refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    mut p: DMatrix<f64>,
) -> DMatrix<f64> {
    let (mut res, mut rel) = residual(a, g, q, &p);
    for _ in 0..MAX_REFINEMENT_STEPS {
        if rel.is_nan() || rel <= f64::EPSILON {
            break;
        }
        let a_cl = a - g * &p;
        // A Lyapunov failure means P is far from stabilizing; stop and let verification
        // report the actual problem (residual or closed-loop stability).
        let Ok(delta) = lyapunov::solve_continuous(&a_cl, &res) else {
            break;
        };
        let candidate = &p + delta;
        let candidate = (&candidate + candidate.transpose()) * 0.5;
        let (res_c, rel_c) = residual(a, g, q, &candidate);
        let improved = rel_c < rel; // false for NaN
        if !improved {
            break;
        }
        let stalled = rel_c > 0.5 * rel;
        p = candidate;
        res = res_c;
        rel = rel_c;
        if stalled {
            break;
        }
    }
    p
}

/// The Riccati residual `𝓡(P) = AᵀP + PA + Q − PGP` and its relative Frobenius size (see
/// [`Care::residual`]); 0 when every term vanishes, NaN-propagating.
fn residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (DMatrix<f64>, f64) {
    let atp = a.transpose() * p;
    let pa = atp.transpose();
    let pgp = p * g * p;
    let res = &atp + &pa + q - &pgp;
    let num = res.norm();
    let den = atp.norm() + pa.norm() + q.norm() + pgp.norm();
    let rel = if num == 0.0 { 0.0 } else { num / den };
    let res = (&res + res.transpose()) * 0.5;
    (res, rel)
}

/// The relative residual of `p` and whether it passes: at most [`MAX_RELATIVE_RESIDUAL`], or
/// within the rounding error of its own evaluation ([`ROUNDING_FLOOR_FACTOR`]) and at most
/// [`MAX_FLOOR_RELATIVE_RESIDUAL`]. False for NaN.
fn verified_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> (f64, bool) {
    let (res, rel) = residual(a, g, q, p);
    let floor = ROUNDING_FLOOR_FACTOR * f64::EPSILON * componentwise_scale(a, g, q, p);
    (
        rel,
        rel <= MAX_RELATIVE_RESIDUAL || (rel <= MAX_FLOOR_RELATIVE_RESIDUAL && res.norm() <= floor),
    )
}

/// `‖|Aᵀ||P|‖_F + ‖|P||A|‖_F + ‖Q‖_F + ‖|P||G||P|‖_F`: the scale of the rounding error in
/// evaluating `𝓡(P)` ([`ROUNDING_FLOOR_FACTOR`]).
fn componentwise_scale(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let abs = |m: &DMatrix<f64>| m.map(f64::abs);
    let (a, g, p) = (abs(a), abs(g), abs(p));
    let atp = a.transpose() * &p;
    2.0 * atp.norm() + q.norm() + (&p * g * &p).norm()
}

impl From<BadMatrix> for RiccatiError {
    fn from(bad: BadMatrix) -> Self {
        match bad {
            BadMatrix::Shape {
                matrix,
                expected_rows,
                expected_cols,
                rows,
                cols,
            } => RiccatiError::ShapeMismatch {
                matrix,
                expected_rows,
                expected_cols,
                rows,
                cols,
            },
            BadMatrix::NonFinite { matrix } => RiccatiError::NonFinite { matrix },
            BadMatrix::Overflow { matrix } => RiccatiError::Overflow { matrix },
        }
    }
}

/// `(M + Mᵀ)/2`, or the relative asymmetry if it exceeds [`SYMMETRY_TOLERANCE`].
fn symmetrised(m: &DMatrix<f64>) -> Result<DMatrix<f64>, f64> {
    let asym = (m - m.transpose()).norm();
    if asym == 0.0 {
        return Ok(m.clone());
    }
    let relative = asym / m.norm();
    if relative <= SYMMETRY_TOLERANCE {
        Ok((m + m.transpose()) * 0.5)
    } else {
        Err(relative)
    }
}

/// Smallest singular value, relative to the Frobenius norm, of the PBH matrix
/// `[A − λI, other]` (`stack_rows == false`) or `[A − λI; other]` (`stack_rows == true`),
/// in real arithmetic for real λ and complex arithmetic otherwise.
fn pbh_relative_sigma(
    a: &DMatrix<f64>,
    lambda: Complex<f64>,
    other: &DMatrix<f64>,
    stack_rows: bool,
) -> Result<f64, RiccatiError> {
    if lambda.im == 0.0 {
        relative_min_singular_value(pbh_matrix(a, lambda.re, other, stack_rows))
    } else {
        relative_min_singular_value(pbh_matrix(a, lambda, other, stack_rows))
    }
}

fn pbh_matrix<T: ComplexField<RealField = f64>>(
    a: &DMatrix<f64>,
    lambda: T,
    other: &DMatrix<f64>,
    stack_rows: bool,
) -> DMatrix<T> {
    let n = a.nrows();
    let shifted = |i: usize, j: usize| {
        let v = T::from_real(a[(i, j)]);
        if i == j { v - lambda.clone() } else { v }
    };
    if stack_rows {
        DMatrix::from_fn(n + other.nrows(), n, |i, j| {
            if i < n {
                shifted(i, j)
            } else {
                T::from_real(other[(i - n, j)])
            }
        })
    } else {
        DMatrix::from_fn(n, n + other.ncols(), |i, j| {
            if j < n {
                shifted(i, j)
            } else {
                T::from_real(other[(i, j - n)])
            }
        })
    }
}

/// Smallest singular value of `m` divided by `‖m‖_F` (0 for the zero matrix).
fn relative_min_singular_value<T: ComplexField<RealField = f64>>(
    m: DMatrix<T>,
) -> Result<f64, RiccatiError> {
    let norm = m.norm();
    if norm == 0.0 {
        return Ok(0.0);
    }
    let max_iter = 100 * m.nrows().max(m.ncols());
    let svd = SVD::try_new_unordered(m, false, false, f64::EPSILON, max_iter).ok_or(
        RiccatiError::DecompositionFailed {
            what: "SVD (PBH test)",
        },
    )?;
    Ok(svd.singular_values.min() / norm)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mat(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(rows, cols, data)
    }

    fn diag(values: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(values))
    }

    /// Deterministic pseudo-random entries in [−1, 1) (64-bit LCG, Knuth's MMIX constants).
    fn pseudo_random(rows: usize, cols: usize, seed: u64) -> DMatrix<f64> {
        let mut state = seed;
        DMatrix::from_fn(rows, cols, |_, _| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        })
    }

    /// The test's own evaluation of the relative residual, with R⁻¹ by LU rather than the
    /// solver's Cholesky path.
    fn independent_residual(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        p: &DMatrix<f64>,
    ) -> f64 {
        let r_inv = r.clone().lu().try_inverse().unwrap();
        let terms = [
            a.transpose() * p,
            p * a,
            q.clone(),
            p * b * r_inv * b.transpose() * p,
        ];
        let res = &terms[0] + &terms[1] + &terms[2] - &terms[3];
        res.norm() / terms.iter().map(DMatrix::norm).sum::<f64>()
    }

    /// Lyapunov's theorem, independent of any eigenvalue routine: with P ≻ 0 and
    /// (A − BK)ᵀP + P(A − BK) ≺ 0, every closed-loop eigenvalue has Re < 0.
    fn assert_lyapunov_certificate(a: &DMatrix<f64>, b: &DMatrix<f64>, care: &Care) {
        let a_cl = a - b * care.gain();
        let derivative = a_cl.transpose() * care.p() + care.p() * &a_cl;
        assert!(Cholesky::new(care.p().clone()).is_some(), "P must be ≻ 0");
        assert!(
            Cholesky::new(-derivative).is_some(),
            "(A−BK)ᵀP + P(A−BK) must be ≺ 0"
        );
    }

    /// A random n-state, m-input problem whose open loop has eigenvalues in the right half
    /// plane (random entries, diagonal shifted right), with Q ≻ 0 and diagonal R.
    fn random_unstable_problem(
        n: usize,
        m: usize,
        seed: u64,
    ) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
        let a = pseudo_random(n, n, seed) * 2.0 + DMatrix::identity(n, n) * 0.5;
        let b = pseudo_random(n, m, seed + 1000);
        let c = pseudo_random(n, n, seed + 2000);
        let q = c.transpose() * &c + DMatrix::identity(n, n) * 0.1;
        let r = DMatrix::from_fn(m, m, |i, j| if i == j { 0.5 + i as f64 } else { 0.0 });
        (a, b, q, r)
    }

    #[test]
    fn sign_iteration_reports_imaginary_eigenvalues() {
        // RiccatiError::SignIterationNotConverged cannot be forced through `Care::try_new`:
        // the Hamiltonian has eigenvalues on the imaginary axis only for an uncontrollable or
        // unobservable imaginary-axis mode of A, which the PBH tests reject first, and
        // determinant scaling takes eigenvalues merely near the axis (the accepted nearly
        // uncontrollable ones) to the real axis in one step (control/tests/riccati.rs). So the
        // iteration is driven directly: for Z = diag([[0, 1], [−1, 0]], 2, −2) the eigenvalues
        // ±j stay on the imaginary axis, z = jy ↦ j(μy − 1/(μy))/2, and never converge.
        // Breaking it: an iteration that gave up silently (returned its last iterate) or
        // looped without bound would fail or hang here.
        let z = mat(
            4,
            4,
            &[
                0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, -2.0,
            ],
        );
        match matrix_sign(z) {
            Err(RiccatiError::SignIterationNotConverged { iterations, .. }) => {
                assert_eq!(iterations, MAX_SIGN_ITERATIONS)
            }
            other => panic!("expected SignIterationNotConverged, got {other:?}"),
        }
        // The same iteration converges when the pair is moved off the axis (±j → 0.5 ± j):
        // the sign is then diag(I₂, 1, −1) to round-off.
        let z = mat(
            4,
            4,
            &[
                0.5, 1.0, 0.0, 0.0, -1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, -2.0,
            ],
        );
        let sign = matrix_sign(z).unwrap();
        // Quadratic convergence ends at a few ε.
        assert!((sign - diag(&[1.0, 1.0, 1.0, -1.0])).norm() <= 1e-14);
    }

    #[test]
    fn gauss_jordan_inverse_and_log_determinant() {
        let mut pivots = Vec::new();
        for (n, seed) in [(1, 31), (3, 32), (7, 33), (24, 34)] {
            let m = pseudo_random(n, n, seed) + DMatrix::identity(n, n) * 0.1;
            let mut inv = m.clone();
            let log_det = invert_in_place(&mut inv, &mut pivots).unwrap();
            // Well-conditioned random matrices: ‖M M⁻¹ − I‖ is a small multiple of n·ε·κ.
            assert!((&m * &inv - DMatrix::identity(n, n)).norm() <= 1e-12);
            let det = m.clone().lu().determinant();
            assert!((log_det - det.abs().ln()).abs() <= 1e-12 * (1.0 + log_det.abs()));
        }
        // A matrix that needs pivoting (zero leading entry) and a singular one.
        let mut perm = mat(3, 3, &[0.0, 2.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 4.0]);
        let log_det = invert_in_place(&mut perm, &mut pivots).unwrap();
        assert_eq!(
            perm,
            mat(3, 3, &[0.0, 1.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.25])
        );
        assert!((log_det - 8.0_f64.ln()).abs() <= 1e-15);
        let mut singular = mat(2, 2, &[1.0, 2.0, 2.0, 4.0]);
        assert_eq!(invert_in_place(&mut singular, &mut pivots), None);
    }

    #[test]
    fn scalar_case_matches_closed_form() {
        // p = (a + s) r / b² = q / (s − a), s = √(a² + b²q/r); pole a − b²p/r = −s.
        for (a, b, q, r) in [
            (3.0_f64, 1.0_f64, 1.0_f64, 1.0_f64),
            (-2.0, 0.5, 4.0, 0.1),
            (1e-3, 2.0, 1e-2, 3.0),
            (50.0, 1e-2, 1e4, 1e-4),
            (-1.0, 1.0, 0.0, 1.0),
        ] {
            let s = (a * a + b * b * q / r).sqrt();
            // Use the cancellation-free form of the closed form for each sign of a.
            let p_exact = if a > 0.0 {
                (a + s) * r / (b * b)
            } else {
                q / (s - a)
            };
            let care = Care::try_new(
                &mat(1, 1, &[a]),
                &mat(1, 1, &[b]),
                &mat(1, 1, &[q]),
                &mat(1, 1, &[r]),
            )
            .unwrap();
            // A scalar quadratic with a simple root: the solver's error is a few ulps;
            // 1e-13 relative (absolute when p = 0) leaves margin.
            let tol = 1e-13 * p_exact.abs().max(1e-300);
            assert!(
                (care.p()[(0, 0)] - p_exact).abs() <= tol.max(1e-300),
                "a={a}: p = {} vs {p_exact}",
                care.p()[(0, 0)]
            );
            let k_exact = b * p_exact / r;
            assert!((care.gain()[(0, 0)] - k_exact).abs() <= 1e-13 * k_exact.abs().max(1e-300));
            let pole = care.closed_loop_poles()[0];
            assert!((pole.re + s).abs() <= 1e-13 * s && pole.im == 0.0);
        }
    }

    #[test]
    fn double_integrator_matches_closed_form() {
        // A = [[0,1],[0,0]], B = [0;1], Q = I, R = 1: P = [[√3,1],[1,√3]], K = [1, √3],
        // closed loop s² + √3 s + 1 = 0, poles (−√3 ± j)/2.
        let a = mat(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = mat(2, 1, &[0.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = mat(1, 1, &[1.0]);
        let care = Care::try_new(&a, &b, &q, &r).unwrap();
        let s3 = 3.0_f64.sqrt();
        let p_exact = mat(2, 2, &[s3, 1.0, 1.0, s3]);
        let k_exact = mat(1, 2, &[1.0, s3]);
        // Well-conditioned 2×2 problem: a few ulps; 1e-14 relative leaves margin.
        assert!((care.p() - &p_exact).norm() <= 1e-14 * p_exact.norm());
        assert!((care.gain() - &k_exact).norm() <= 1e-14 * k_exact.norm());
        let poles = care.closed_loop_poles();
        assert_eq!(poles.len(), 2);
        for pole in poles {
            assert!((pole.re + s3 / 2.0).abs() <= 1e-14 && (pole.im.abs() - 0.5).abs() <= 1e-14);
        }
        assert!(care.residual() <= 1e-15);
        assert_lyapunov_certificate(&a, &b, &care);
    }

    #[test]
    fn badly_scaled_double_integrator_matches_transformed_closed_form() {
        // The double integrator in states x = T x̃, T = diag(1e-2, 1e2), and input u = s ũ,
        // s = 1e-2: Ã = T⁻¹AT = [[0, 1e4], [0, 0]], B̃ = T⁻¹Bs = [0; 1e-4],
        // Q̃ = TᵀT = diag(1e-4, 1e4), R̃ = s² = 1e-4 (entries from 1e-4 to 1e4). The cost is
        // unchanged, so P̃ = TᵀPT = [[√3·1e-4, 1], [1, √3·1e4]] and K̃ = KT/s = [1, √3·1e4].
        let a = mat(2, 2, &[0.0, 1e4, 0.0, 0.0]);
        let b = mat(2, 1, &[0.0, 1e-4]);
        let q = diag(&[1e-4, 1e4]);
        let r = mat(1, 1, &[1e-4]);
        let care = Care::try_new(&a, &b, &q, &r).unwrap();
        let s3 = 3.0_f64.sqrt();
        let p_exact = mat(2, 2, &[s3 * 1e-4, 1.0, 1.0, s3 * 1e4]);
        let k_exact = mat(1, 2, &[1.0, s3 * 1e4]);
        // Entrywise relative accuracy: the scaling is exact up to the decimal inputs' own
        // rounding (≈ ε), so 1e-12 per entry is a conservative bound.
        for (got, want) in care.p().iter().zip(p_exact.iter()) {
            assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
        }
        for (got, want) in care.gain().iter().zip(k_exact.iter()) {
            assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
        }
        assert!(independent_residual(&a, &b, &q, &r, care.p()) <= 1e-14);
    }

    #[test]
    fn badly_scaled_system_is_coordinate_covariant() {
        // A random unstable 4-state problem in states x = T x̃ with T = diag(1e-2, 1e-1, 1e1,
        // 1e2) and inputs u = S ũ, S = diag(1e-2, 1e2): the entries of (Ã, B̃, Q̃, R̃) span
        // about 1e-4 to 1e4. The cost is unchanged, so P̃ = TᵀPT and K̃ = S⁻¹KT must hold.
        let (a, b, q, r) = random_unstable_problem(4, 2, 77);
        let t = diag(&[1e-2, 1e-1, 1e1, 1e2]);
        let t_inv = diag(&[1e2, 1e1, 1e-1, 1e-2]);
        let s = diag(&[1e-2, 1e2]);
        let s_inv = diag(&[1e2, 1e-2]);
        let a_s = &t_inv * &a * &t;
        let b_s = &t_inv * &b * &s;
        let q_s = t.transpose() * &q * &t;
        let r_s = s.transpose() * &r * &s;
        let care = Care::try_new(&a, &b, &q, &r).unwrap();
        let care_s = Care::try_new(&a_s, &b_s, &q_s, &r_s).unwrap();
        let p_expected = t.transpose() * care.p() * &t;
        let k_expected = &s_inv * care.gain() * &t;
        // Compare each entry relative to the natural scale of its row and column: √(P̃ᵢᵢP̃ⱼⱼ)
        // for P̃, and S⁻¹ᵢᵢ·‖row i of K‖·Tⱼⱼ for K̃. Balancing removes T up to powers of two,
        // so both are solved to round-off in these scales (measured ≤ 1.2e-15); 1e-10 is
        // conservative.
        for i in 0..4 {
            for j in 0..4 {
                let scale = (p_expected[(i, i)] * p_expected[(j, j)]).sqrt();
                assert!((care_s.p()[(i, j)] - p_expected[(i, j)]).abs() <= 1e-10 * scale);
            }
        }
        for i in 0..2 {
            for j in 0..4 {
                let scale = s_inv[(i, i)] * care.gain().row(i).norm() * t[(j, j)];
                assert!((care_s.gain()[(i, j)] - k_expected[(i, j)]).abs() <= 1e-10 * scale);
            }
        }
        assert!(independent_residual(&a_s, &b_s, &q_s, &r_s, care_s.p()) <= 1e-12);
    }

    /// An 8-link vehicle of 5–10 cm links with torque limits far above their size (a random
    /// vehicle of `fishdyn/tests/actuators.rs`, rounded): its LQR loop spans −1 to −7·10⁵ rad/s.
    const STIFF_EIGHT_LINKS: &str = r#"
name = "stiff 8-link"
[[links]]
mass = 1.155
inertia = 1.530e-3
length = 0.1021
centroid = 0.0389
[[links]]
mass = 0.391
inertia = 2.393e-4
length = 0.0792
centroid = 0.0283
[[links]]
mass = 0.228
inertia = 5.434e-5
length = 0.0483
centroid = 0.0273
[[links]]
mass = 0.347
inertia = 3.141e-4
length = 0.0863
centroid = 0.0478
[[links]]
mass = 0.247
inertia = 2.284e-4
length = 0.0763
centroid = 0.0356
[[links]]
mass = 0.279
inertia = 2.142e-4
length = 0.0720
centroid = 0.0423
[[links]]
mass = 1.033
inertia = 5.297e-4
length = 0.1082
centroid = 0.0382
[[links]]
mass = 1.066
inertia = 1.308e-3
length = 0.0987
centroid = 0.0460
[depth]
x = [0.0, 0.134, 0.268, 0.403, 0.537, 0.672]
s = [0.1785, 0.1409, 0.0846, 0.0282, 0.1409, 0.2067]
[actuators]
torque_limit = [72.7, 73.8, 46.7, 74.8, 64.0, 25.6, 25.0, 6.65]
"#;

    #[test]
    fn a_stiff_loop_is_accepted_at_the_rounding_floor_and_a_wrong_solution_is_not() {
        let v = geometry::Vehicle::from_toml_str(STIFF_EIGHT_LINKS, "stiff.toml").unwrap();
        let model = crate::plant::dynamics_for(&v).unwrap();
        let linear = crate::plant::LinearModel::from_dynamics(&model).unwrap();
        let limits = crate::actuator::ActuatorLimits::of_vehicle(&v).unwrap();
        let q = crate::lqr::JointErrorBounds::THESIS
            .state_weight(8)
            .unwrap();
        let r = limits.input_weight().unwrap();
        let (a, b) = (linear.a(), linear.b());
        let care = Care::try_new(a, b, &q, &r).unwrap();
        let fastest = care
            .closed_loop_poles()
            .iter()
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        assert!(fastest > 1e5, "{fastest}");
        // The relative residual is above 1e-10, so the rounding-floor test is what accepts it;
        // Lyapunov's theorem certifies the gain independently of any eigenvalue routine.
        assert!(
            care.residual() > MAX_RELATIVE_RESIDUAL,
            "{:e}",
            care.residual()
        );
        assert_lyapunov_certificate(a, b, &care);
        // The twin: a solution wrong in its seventh digit is refused by the same test.
        let g = b * r.clone().cholesky().unwrap().inverse() * b.transpose();
        let q_sym = q.clone();
        assert!(verified_residual(a, &g, &q_sym, care.p()).1);
        let wrong = care.p() * (1.0 + 1e-6);
        let (rel, accepted) = verified_residual(a, &g, &q_sym, &wrong);
        assert!(!accepted, "a 1e-6 error passed with residual {rel:e}");
    }

    #[test]
    fn residual_is_tiny_and_closed_loop_stable_on_random_problems() {
        for (n, m, seed) in [
            (2, 1, 1),
            (3, 2, 2),
            (5, 2, 3),
            (8, 4, 4),
            (12, 4, 5),
            (16, 3, 6),
        ] {
            let (a, b, q, r) = random_unstable_problem(n, m, seed);
            let open_loop = spectrum::eigenvalues(&a).unwrap();
            assert!(
                spectrum::spectral_abscissa(&open_loop) > 0.0,
                "open loop is unstable"
            );
            let care = Care::try_new(&a, &b, &q, &r).unwrap();
            // Bound 1e-12. Merely forming the terms in floating point leaves a residual of
            // about ε·(‖A‖‖P‖ + ‖P‖²‖G‖) / (sum of the term norms), which exceeds ε when the
            // terms cancel: for the 16-state, 3-input case (‖P‖ ≈ 6e3, ‖Q‖ ≈ 20) it is
            // ≈ 3e-14, and Newton–Kleinman reaches the same floor; 1e-12 leaves a factor 30.
            // Measured: ≤ 1.3e-15 for n ≤ 12, 3.3e-14 for n = 16.
            let res = independent_residual(&a, &b, &q, &r, care.p());
            assert!(res <= 1e-12, "n = {n}: residual {res:e}");
            assert!(care.residual() <= 1e-12);
            assert!(care.closed_loop_poles().iter().all(|p| p.re < 0.0));
            assert_eq!(care.closed_loop_poles().len(), n);
            assert_lyapunov_certificate(&a, &b, &care);
        }
    }

    #[test]
    fn sign_function_and_newton_kleinman_agree() {
        for (n, m, seed) in [(2, 1, 11), (4, 2, 12), (6, 3, 13), (8, 4, 14), (12, 4, 15)] {
            let (a, b, q, r) = random_unstable_problem(n, m, seed);
            let sign = Care::try_new(&a, &b, &q, &r).unwrap();
            let k0 = bass_stabilizing_gain(&a, &b).unwrap();
            let newton = Care::try_new_newton_kleinman(&a, &b, &q, &r, &k0).unwrap();
            // Two independent paths, each accurate to ≈ κ·ε with κ the CARE condition number
            // (modest for these random problems); 1e-10 relative is far above that and far
            // below any algorithmic mistake.
            let diff = (sign.p() - newton.p()).norm() / sign.p().norm();
            assert!(diff <= 1e-10, "n = {n}: relative difference {diff:e}");
            let diff_k = (sign.gain() - newton.gain()).norm() / sign.gain().norm();
            assert!(diff_k <= 1e-10, "n = {n}: gain difference {diff_k:e}");
        }
    }

    #[test]
    fn bass_gain_places_poles_left_of_the_shift() {
        let (a, b, _, _) = random_unstable_problem(6, 2, 21);
        let k0 = bass_stabilizing_gain(&a, &b).unwrap();
        let poles = spectrum::eigenvalues(&(&a - &b * &k0)).unwrap();
        let beta = 1.5 * a.norm();
        // Theory: every pole has Re < −β; allow round-off of a few ε·‖A − BK₀‖.
        let slack = 1e-10 * (&a - &b * &k0).norm();
        assert!(
            poles.iter().all(|p| p.re < -beta + slack),
            "{poles:?}, β = {beta}"
        );
    }

    #[test]
    fn stable_uncontrollable_mode_is_accepted() {
        // A = diag(−1, 2), B = [0; 1], Q = I, R = 1 decouples: p₁₂ = 0, p₁₁ = 1/2 from
        // −2p₁₁ + 1 = 0, and p₂₂ = 2 + √5 from 4p₂₂ + 1 − p₂₂² = 0.
        let a = diag(&[-1.0, 2.0]);
        let b = mat(2, 1, &[0.0, 1.0]);
        let care = Care::try_new(&a, &b, &DMatrix::identity(2, 2), &mat(1, 1, &[1.0])).unwrap();
        let exact = diag(&[0.5, 2.0 + 5.0_f64.sqrt()]);
        assert!((care.p() - &exact).norm() <= 1e-14 * exact.norm());
    }

    #[test]
    fn zero_input_matrix_with_stable_a_reduces_to_lyapunov() {
        // G = 0: AᵀP + PA + Q = 0 with A = diag(−1, −2), Q = I gives P = diag(1/2, 1/4), K = 0.
        let a = diag(&[-1.0, -2.0]);
        let b = DMatrix::zeros(2, 1);
        let care = Care::try_new(&a, &b, &DMatrix::identity(2, 2), &mat(1, 1, &[1.0])).unwrap();
        assert!((care.p() - diag(&[0.5, 0.25])).norm() <= 1e-15);
        assert_eq!(care.gain(), &DMatrix::zeros(1, 2));
    }

    #[test]
    fn unstabilizable_systems_are_rejected() {
        let q = DMatrix::identity(2, 2);
        let r = mat(1, 1, &[1.0]);
        // Mode +1 is not reached by the input.
        let a = diag(&[1.0, -1.0]);
        let b = mat(2, 1, &[0.0, 1.0]);
        match Care::try_new(&a, &b, &q, &r) {
            Err(RiccatiError::NotStabilizable { eigenvalue, .. }) => {
                assert!((eigenvalue - Complex::new(1.0, 0.0)).norm() < 1e-12);
            }
            other => panic!("expected NotStabilizable, got {other:?}"),
        }
        // The same system in rotated coordinates (x = Uz, U a rotation): still rejected.
        let (c, s) = (0.7_f64.cos(), 0.7_f64.sin());
        let u = mat(2, 2, &[c, -s, s, c]);
        let a_rot = u.transpose() * &a * &u;
        let b_rot = u.transpose() * &b;
        assert!(matches!(
            Care::try_new(&a_rot, &b_rot, &q, &r),
            Err(RiccatiError::NotStabilizable { .. })
        ));
        // An unstable oscillatory pair 0.5 ± 2j decoupled from the only input.
        let a = mat(3, 3, &[0.5, 2.0, 0.0, -2.0, 0.5, 0.0, 0.0, 0.0, -1.0]);
        let b = mat(3, 1, &[0.0, 0.0, 1.0]);
        match Care::try_new(&a, &b, &DMatrix::identity(3, 3), &r) {
            Err(RiccatiError::NotStabilizable { eigenvalue, .. }) => {
                assert!((eigenvalue - Complex::new(0.5, 2.0)).norm() < 1e-12);
            }
            other => panic!("expected NotStabilizable, got {other:?}"),
        }
        // Bass's method needs controllability.
        assert_eq!(
            bass_stabilizing_gain(&diag(&[1.0, -1.0]), &mat(2, 1, &[0.0, 1.0])),
            Err(RiccatiError::NotControllable)
        );
    }

    #[test]
    fn undetectable_systems_are_rejected() {
        // Scalar a = 1, q = 0: the cost never sees the unstable mode.
        assert!(matches!(
            Care::try_new(
                &mat(1, 1, &[1.0]),
                &mat(1, 1, &[1.0]),
                &mat(1, 1, &[0.0]),
                &mat(1, 1, &[1.0])
            ),
            Err(RiccatiError::NotDetectable { .. })
        ));
        // Two states, the unstable one unweighted.
        assert!(matches!(
            Care::try_new(
                &diag(&[1.0, -1.0]),
                &mat(2, 1, &[1.0, 1.0]),
                &diag(&[0.0, 1.0]),
                &mat(1, 1, &[1.0])
            ),
            Err(RiccatiError::NotDetectable { .. })
        ));
    }

    #[test]
    fn invalid_weights_and_shapes_are_rejected() {
        let a = mat(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = mat(2, 2, &[0.0, 0.0, 1.0, 1.0]);
        let q = DMatrix::identity(2, 2);
        let r = DMatrix::identity(2, 2);
        assert!(matches!(
            Care::try_new(&a, &b, &q, &mat(2, 2, &[1.0, 0.5, 0.0, 1.0])),
            Err(RiccatiError::RNotSymmetric { .. })
        ));
        assert_eq!(
            Care::try_new(&a, &b, &q, &mat(2, 2, &[1.0, 2.0, 2.0, 1.0])).unwrap_err(),
            RiccatiError::RNotPositiveDefinite
        );
        assert!(matches!(
            Care::try_new(&a, &b, &mat(2, 2, &[1.0, 0.3, 0.0, 1.0]), &r),
            Err(RiccatiError::QNotSymmetric { .. })
        ));
        match Care::try_new(&a, &b, &diag(&[1.0, -0.5]), &r) {
            Err(RiccatiError::QNotPositiveSemidefinite { min_eigenvalue }) => {
                assert!((min_eigenvalue + 0.5).abs() < 1e-15)
            }
            other => panic!("expected QNotPositiveSemidefinite, got {other:?}"),
        }
        assert_eq!(
            Care::try_new(&a, &b, &q, &DMatrix::identity(3, 3)).unwrap_err(),
            RiccatiError::ShapeMismatch {
                matrix: "R",
                expected_rows: 2,
                expected_cols: 2,
                rows: 3,
                cols: 3
            }
        );
        assert!(matches!(
            Care::try_new(&DMatrix::zeros(2, 3), &b, &q, &r),
            Err(RiccatiError::ShapeMismatch { matrix: "A", .. })
        ));
        assert!(matches!(
            Care::try_new(&a, &DMatrix::zeros(3, 2), &q, &r),
            Err(RiccatiError::ShapeMismatch { matrix: "B", .. })
        ));
        assert_eq!(
            Care::try_new(&a, &DMatrix::zeros(2, 0), &q, &DMatrix::zeros(0, 0)).unwrap_err(),
            RiccatiError::Empty {
                states: 2,
                inputs: 0
            }
        );
        let mut a_nan = a.clone();
        a_nan[(0, 0)] = f64::NAN;
        assert_eq!(
            Care::try_new(&a_nan, &b, &q, &r).unwrap_err(),
            RiccatiError::NonFinite { matrix: "A" }
        );
        // Newton–Kleinman: wrong gain shape, and a gain that does not stabilize.
        assert!(matches!(
            Care::try_new_newton_kleinman(&a, &b, &q, &r, &DMatrix::zeros(2, 3)),
            Err(RiccatiError::ShapeMismatch {
                matrix: "initial gain",
                ..
            })
        ));
        assert!(matches!(
            Care::try_new_newton_kleinman(&a, &b, &q, &r, &DMatrix::zeros(2, 2)),
            Err(RiccatiError::InitialGainNotStabilizing { .. })
        ));
    }
}
