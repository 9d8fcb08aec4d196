//! The Riccati solver against constructed inputs: every [`RiccatiError`] variant forced, the
//! hard cases of the LQR (an uncontrollable mode on the imaginary axis, a nearly
//! uncontrollable pair with a closed-form solution, the VCUUV's Bryson weights with
//! R ≈ 5e-5 … 5e-3 (N·m)⁻²), and the VCUUV's real 8-state and 12-state (integrator) designs
//! cross-checked by Newton–Kleinman from two independent stabilizing gains.
//!
//! Tolerances on `P` are a posteriori error bounds, not tuned constants: for a computed `P̂`
//! with residual `𝓡(P̂) = AᵀP̂ + P̂A + Q − P̂GP̂` (`G = BR⁻¹Bᵀ`), the error `Δ = P̂ − P` from the
//! stabilizing solution satisfies `L(Δ) + ΔGΔ = 𝓡(P̂)` with `L(X) = ÂᵀX + XÂ`,
//! `Â = A − GP̂`. Hence `‖Δ‖_F ≤ 2‖𝓡‖_F / sep` whenever `4‖G‖‖𝓡‖ ≤ sep²`, where
//! `sep = σ_min(I⊗Âᵀ + Âᵀ⊗I)` (the Lyapunov operator's smallest singular value) and `‖𝓡‖`
//! includes the rounding of its own evaluation ([`error_bound`]).

use std::collections::BTreeSet;
use std::sync::mpsc;
use std::time::Duration;

use control::actuator::ActuatorLimits;
use control::lqr::{IntegralLqr, JointErrorBounds, Lqr};
use control::lyapunov::{self, LyapunovError};
use control::plant::LinearModel;
use control::riccati::{
    Care, MAX_RELATIVE_RESIDUAL, PBH_TOLERANCE, RiccatiError, bass_stabilizing_gain,
};
use nalgebra::{Cholesky, Complex, DMatrix, DVector};

fn mat(rows: usize, cols: usize, data: &[f64]) -> DMatrix<f64> {
    DMatrix::from_row_slice(rows, cols, data)
}

fn diag(values: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(values))
}

fn scalar(v: f64) -> DMatrix<f64> {
    mat(1, 1, &[v])
}

/// The name of a variant. The match is exhaustive on purpose: a new variant does not compile
/// here until it is added to [`VARIANTS`] and forced below.
fn variant(e: &RiccatiError) -> &'static str {
    match e {
        RiccatiError::Empty { .. } => "Empty",
        RiccatiError::ShapeMismatch { .. } => "ShapeMismatch",
        RiccatiError::NonFinite { .. } => "NonFinite",
        RiccatiError::Overflow { .. } => "Overflow",
        RiccatiError::RNotSymmetric { .. } => "RNotSymmetric",
        RiccatiError::RNotPositiveDefinite => "RNotPositiveDefinite",
        RiccatiError::QNotSymmetric { .. } => "QNotSymmetric",
        RiccatiError::QNotPositiveSemidefinite { .. } => "QNotPositiveSemidefinite",
        RiccatiError::NotStabilizable { .. } => "NotStabilizable",
        RiccatiError::NotDetectable { .. } => "NotDetectable",
        RiccatiError::NotControllable => "NotControllable",
        RiccatiError::DecompositionFailed { .. } => "DecompositionFailed",
        RiccatiError::SingularSignIterate { .. } => "SingularSignIterate",
        RiccatiError::SignIterationNotConverged { .. } => "SignIterationNotConverged",
        RiccatiError::SubspaceRankDeficient => "SubspaceRankDeficient",
        RiccatiError::Lyapunov(_) => "Lyapunov",
        RiccatiError::InitialGainNotStabilizing { .. } => "InitialGainNotStabilizing",
        RiccatiError::NewtonKleinmanNotConverged { .. } => "NewtonKleinmanNotConverged",
        RiccatiError::ResidualTooLarge { .. } => "ResidualTooLarge",
        RiccatiError::NotStabilizing { .. } => "NotStabilizing",
    }
}

/// Every variant of [`RiccatiError`].
const VARIANTS: [&str; 20] = [
    "Empty",
    "ShapeMismatch",
    "NonFinite",
    "Overflow",
    "RNotSymmetric",
    "RNotPositiveDefinite",
    "QNotSymmetric",
    "QNotPositiveSemidefinite",
    "NotStabilizable",
    "NotDetectable",
    "NotControllable",
    "DecompositionFailed",
    "SingularSignIterate",
    "SignIterationNotConverged",
    "SubspaceRankDeficient",
    "Lyapunov",
    "InitialGainNotStabilizing",
    "NewtonKleinmanNotConverged",
    "ResidualTooLarge",
    "NotStabilizing",
];

/// The one variant the public API cannot reach, with the reason; it is forced on the private
/// sign iteration by `riccati::tests::sign_iteration_reports_imaginary_eigenvalues`.
const UNREACHABLE: &str = "SignIterationNotConverged";

/// Runs `f` on a thread and fails the test if it has not returned within `seconds` (so that a
/// solver that loops forever fails instead of hanging the test run).
fn within<T: Send + 'static>(seconds: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(seconds))
        .unwrap_or_else(|_| panic!("did not return within {seconds} s (hang)"))
}

/// A 3-state plant: an undamped oscillator at ±jω (states 1, 2) beside an unstable mode at
/// +1 s⁻¹ (state 3), with one input entering as `b`.
fn oscillator_and_unstable_mode(omega: f64, b: [f64; 3]) -> (DMatrix<f64>, DMatrix<f64>) {
    let a = mat(3, 3, &[0.0, omega, 0.0, -omega, 0.0, 0.0, 0.0, 0.0, 1.0]);
    (a, mat(3, 1, &b))
}

/// The variants seen so far.
#[derive(Default)]
struct Forced(BTreeSet<&'static str>);

impl Forced {
    /// Asserts that `result` is the error variant `name` and records it.
    #[track_caller]
    fn expect<T: std::fmt::Debug>(
        &mut self,
        name: &str,
        result: Result<T, RiccatiError>,
    ) -> RiccatiError {
        let e = result.expect_err(name);
        assert_eq!(variant(&e), name, "{e:?}");
        self.0.insert(variant(&e));
        e
    }
}

/// Forces every reachable variant from constructed inputs and asserts the exact variant (and
/// its fields where they are determined). The inputs and why each fails:
///
/// Fails if a check is removed or reordered so that another variant (or `Ok`, or a hang)
/// comes out, or if a variant is added without a case here (then [`variant`] does not
/// compile).
#[test]
fn every_variant_is_forced_by_a_constructed_input() {
    let mut forced = Forced::default();
    let i2 = DMatrix::<f64>::identity(2, 2);
    let r1 = scalar(1.0);
    let double_integrator = mat(2, 2, &[0.0, 1.0, 0.0, 0.0]);
    let b2 = mat(2, 1, &[0.0, 1.0]);

    // Empty: no states, or no inputs.
    let e = forced.expect(
        "Empty",
        Care::try_new(
            &DMatrix::zeros(0, 0),
            &DMatrix::zeros(0, 1),
            &DMatrix::zeros(0, 0),
            &r1,
        ),
    );
    assert_eq!(
        e,
        RiccatiError::Empty {
            states: 0,
            inputs: 1
        }
    );
    assert_eq!(
        bass_stabilizing_gain(&i2, &DMatrix::zeros(2, 0)),
        Err(RiccatiError::Empty {
            states: 2,
            inputs: 0
        })
    );

    // ShapeMismatch: each argument in turn has the wrong shape.
    let shape = |matrix: &'static str, rows: usize, cols: usize, expected: (usize, usize)| {
        RiccatiError::ShapeMismatch {
            matrix,
            expected_rows: expected.0,
            expected_cols: expected.1,
            rows,
            cols,
        }
    };
    let a_wrong = DMatrix::zeros(2, 3);
    let e = forced.expect("ShapeMismatch", Care::try_new(&a_wrong, &b2, &i2, &r1));
    assert_eq!(e, shape("A", 2, 3, (2, 2)));
    let e = forced.expect(
        "ShapeMismatch",
        Care::try_new(&double_integrator, &DMatrix::zeros(3, 1), &i2, &r1),
    );
    assert_eq!(e, shape("B", 3, 1, (2, 1)));
    let e = forced.expect(
        "ShapeMismatch",
        Care::try_new(&double_integrator, &b2, &DMatrix::identity(3, 3), &r1),
    );
    assert_eq!(e, shape("Q", 3, 3, (2, 2)));
    let e = forced.expect(
        "ShapeMismatch",
        Care::try_new(&double_integrator, &b2, &i2, &i2),
    );
    assert_eq!(e, shape("R", 2, 2, (1, 1)));
    let e = forced.expect(
        "ShapeMismatch",
        Care::try_new_newton_kleinman(&double_integrator, &b2, &i2, &r1, &DMatrix::zeros(2, 1)),
    );
    assert_eq!(e, shape("initial gain", 2, 1, (1, 2)));

    // NonFinite: NaN or ±∞ in each argument.
    let with = |m: &DMatrix<f64>, v: f64| {
        let mut m = m.clone();
        m[(0, 0)] = v;
        m
    };
    for (matrix, result) in [
        (
            "A",
            Care::try_new(&with(&double_integrator, f64::NAN), &b2, &i2, &r1),
        ),
        (
            "B",
            Care::try_new(&double_integrator, &with(&b2, f64::INFINITY), &i2, &r1),
        ),
        (
            "Q",
            Care::try_new(&double_integrator, &b2, &with(&i2, f64::NAN), &r1),
        ),
        (
            "R",
            Care::try_new(&double_integrator, &b2, &i2, &with(&r1, f64::NEG_INFINITY)),
        ),
        (
            "initial gain",
            Care::try_new_newton_kleinman(
                &double_integrator,
                &b2,
                &i2,
                &r1,
                &mat(1, 2, &[f64::NAN, 1.0]),
            ),
        ),
    ] {
        let e = forced.expect("NonFinite", result);
        assert_eq!(e, RiccatiError::NonFinite { matrix });
    }

    // Overflow: a state matrix whose squared entries overflow (entries 1e200). Before this
    // check existed, balancing looped forever on it; `within` turns a hang into a failure.
    let huge = mat(2, 2, &[1e200, 1e200, 0.0, -1e200]);
    let (huge_c, b2_c, i2_c, r1_c) = (huge.clone(), b2.clone(), i2.clone(), r1.clone());
    let e = forced.expect(
        "Overflow",
        within(30, move || Care::try_new(&huge_c, &b2_c, &i2_c, &r1_c)),
    );
    assert_eq!(e, RiccatiError::Overflow { matrix: "A" });
    let (huge_c, b2_c) = (huge.clone(), b2.clone());
    assert_eq!(
        within(30, move || bass_stabilizing_gain(&huge_c, &b2_c)),
        Err(RiccatiError::Overflow { matrix: "A" })
    );
    // ... and a finite initial gain whose closed loop A − BK₀ overflows.
    let (di, b2_c, i2_c, r1_c) = (
        double_integrator.clone(),
        b2.clone(),
        i2.clone(),
        r1.clone(),
    );
    let e = forced.expect(
        "Overflow",
        within(30, move || {
            Care::try_new_newton_kleinman(&di, &b2_c, &i2_c, &r1_c, &mat(1, 2, &[1e200, 1e200]))
        }),
    );
    assert_eq!(
        e,
        RiccatiError::Overflow {
            matrix: "A − BK₀"
        }
    );
    // A Lyapunov equation with such an A is refused the same way.
    let huge_c = huge.clone();
    assert_eq!(
        within(30, move || lyapunov::solve_continuous(
            &huge_c,
            &DMatrix::identity(2, 2)
        )),
        Err(LyapunovError::Overflow { matrix: "A" })
    );

    // RNotSymmetric: ‖R − Rᵀ‖_F/‖R‖_F = ‖[[0, .5], [−.5, 0]]‖/‖[[1, .5], [0, 1]]‖ = √.5/1.5.
    let b22 = DMatrix::<f64>::identity(2, 2);
    let e = forced.expect(
        "RNotSymmetric",
        Care::try_new(
            &double_integrator,
            &b22,
            &i2,
            &mat(2, 2, &[1.0, 0.5, 0.0, 1.0]),
        ),
    );
    let RiccatiError::RNotSymmetric { relative_asymmetry } = e else {
        unreachable!()
    };
    assert!((relative_asymmetry - 0.5_f64.sqrt() / 1.5).abs() <= 1e-15);

    // RNotPositiveDefinite: a zero and a negative input weight.
    for r in [diag(&[1.0, 0.0]), diag(&[1.0, -1.0])] {
        let e = forced.expect(
            "RNotPositiveDefinite",
            Care::try_new(&double_integrator, &b22, &i2, &r),
        );
        assert_eq!(e, RiccatiError::RNotPositiveDefinite);
    }

    // QNotSymmetric.
    forced.expect(
        "QNotSymmetric",
        Care::try_new(
            &double_integrator,
            &b2,
            &mat(2, 2, &[1.0, 0.3, 0.0, 1.0]),
            &r1,
        ),
    );

    // QNotPositiveSemidefinite: eigenvalues of [[1, 2], [2, 1]] are 3 and −1 (not diagonal,
    // so the eigen-decomposition path runs).
    let e = forced.expect(
        "QNotPositiveSemidefinite",
        Care::try_new(
            &double_integrator,
            &b2,
            &mat(2, 2, &[1.0, 2.0, 2.0, 1.0]),
            &r1,
        ),
    );
    let RiccatiError::QNotPositiveSemidefinite { min_eigenvalue } = e else {
        unreachable!()
    };
    assert!((min_eigenvalue + 1.0).abs() <= 1e-14);

    // NotStabilizable: the oscillator at ±3j cannot be reached by an input that drives only
    // the unstable state (more cases in the dedicated tests below).
    let (a, b) = oscillator_and_unstable_mode(3.0, [0.0, 0.0, 1.0]);
    let e = forced.expect(
        "NotStabilizable",
        Care::try_new(&a, &b, &DMatrix::identity(3, 3), &r1),
    );
    let RiccatiError::NotStabilizable { eigenvalue, .. } = e else {
        unreachable!()
    };
    assert!((eigenvalue - Complex::new(0.0, 3.0)).norm() <= 1e-12);

    // NotDetectable: the same oscillator, now controllable, is unseen by the cost.
    let (a, b) = oscillator_and_unstable_mode(3.0, [1.0, 0.0, 1.0]);
    let e = forced.expect(
        "NotDetectable",
        Care::try_new(&a, &b, &diag(&[0.0, 0.0, 1.0]), &r1),
    );
    let RiccatiError::NotDetectable { eigenvalue, .. } = e else {
        unreachable!()
    };
    assert!((eigenvalue - Complex::new(0.0, 3.0)).norm() <= 1e-12);

    // NotControllable: Bass's Gramian of a pair with an unreachable (here stable) mode.
    let e = forced.expect(
        "NotControllable",
        bass_stabilizing_gain(&diag(&[-1.0, 2.0]), &mat(2, 1, &[0.0, 1.0])),
    );
    assert_eq!(e, RiccatiError::NotControllable);

    // DecompositionFailed: the 6×6 cyclic shift (eigenvalues the sixth roots of unity), fully
    // actuated, is a well-posed CARE, but nalgebra's Francis QR has no exceptional shifts and
    // makes no progress on it (dimforge/nalgebra#611); its eigenvalues cannot be computed.
    let n = 6;
    let cyclic = DMatrix::from_fn(n, n, |i, j| {
        if i == j + 1 || (i == 0 && j == n - 1) {
            1.0
        } else {
            0.0
        }
    });
    let e = forced.expect(
        "DecompositionFailed",
        Care::try_new(
            &cyclic,
            &DMatrix::identity(n, n),
            &DMatrix::identity(n, n),
            &DMatrix::identity(n, n),
        ),
    );
    assert_eq!(
        e,
        RiccatiError::DecompositionFailed {
            what: "Schur (eigenvalues of A)"
        }
    );

    // SingularSignIterate: a = 1e-150, b = 1e150, q = 1e150, r = 1. The cost scaling balances
    // G = b²/r = 1e300 against Q to ≈ 1e225 each, and the first Gauss–Jordan inversion of the
    // Hamiltonian overflows to ∞, which the iteration reports as a singular iterate. (The
    // answer, p = √(qr)/b ≈ 1e-75, is representable: pre-scaling H by its norm would solve
    // this input, and then this case needs another trigger.)
    let e = forced.expect(
        "SingularSignIterate",
        Care::try_new(&scalar(1e-150), &scalar(1e150), &scalar(1e150), &r1),
    );
    assert_eq!(e, RiccatiError::SingularSignIterate { iteration: 1 });

    // SubspaceRankDeficient: a = q = r = 1, b = 1e-160. The stabilizing solution
    // p = (a + √(a² + b²q/r)) r/b² ≈ 2e320 exceeds f64::MAX, so the stable subspace [I; P] has
    // no representable P: its basis [S₁₂; S₂₂ + I] is zero to working precision.
    let e = forced.expect(
        "SubspaceRankDeficient",
        Care::try_new(&scalar(1.0), &scalar(1e-160), &scalar(1.0), &r1),
    );
    assert_eq!(e, RiccatiError::SubspaceRankDeficient);

    // Lyapunov: Newton–Kleinman from K₀ = [1 + 1e-14, 0] on A = diag(1, −10), B = [1; 1].
    // A − BK₀ has eigenvalues −1e-14 and −10: stable, so K₀ is accepted, but
    // λ₁ + λ₁ = −2e-14 is below the Lyapunov solver's singularity floor 16ε·‖T‖_max ≈ 3.6e-14.
    let e = forced.expect(
        "Lyapunov",
        Care::try_new_newton_kleinman(
            &diag(&[1.0, -10.0]),
            &mat(2, 1, &[1.0, 1.0]),
            &i2,
            &r1,
            &mat(1, 2, &[1.0 + 1e-14, 0.0]),
        ),
    );
    assert_eq!(e, RiccatiError::Lyapunov(LyapunovError::Singular));

    // InitialGainNotStabilizing: K₀ = 0 leaves the mode at +1 of diag(1, −1) in place.
    let e = forced.expect(
        "InitialGainNotStabilizing",
        Care::try_new_newton_kleinman(
            &diag(&[1.0, -1.0]),
            &mat(2, 1, &[1.0, 1.0]),
            &i2,
            &r1,
            &DMatrix::zeros(1, 2),
        ),
    );
    assert_eq!(
        e,
        RiccatiError::InitialGainNotStabilizing {
            spectral_abscissa: 1.0
        }
    );

    // NewtonKleinmanNotConverged: a = b = q = r = 1 from k₀ = 1e80. Kleinman's step is
    // k ← (q + rk²)/(2(bk − a))·b/r ≈ k/2 for large k, so reaching the solution k = 1 + √2
    // takes log₂(1e80) ≈ 266 halvings, more than the 200 iterations allowed, with a relative
    // change of P near 1 at each. From k₀ = 1e40 (133 halvings) the same iteration converges.
    let e = forced.expect(
        "NewtonKleinmanNotConverged",
        Care::try_new_newton_kleinman(&r1, &r1, &r1, &r1, &scalar(1e80)),
    );
    let RiccatiError::NewtonKleinmanNotConverged {
        iterations,
        relative_change,
    } = e
    else {
        unreachable!()
    };
    assert_eq!(iterations, 200);
    assert!((relative_change - 1.0).abs() < 0.1, "{relative_change}");
    let converged = Care::try_new_newton_kleinman(&r1, &r1, &r1, &r1, &scalar(1e40)).unwrap();
    assert!((converged.p()[(0, 0)] - (1.0 + 2.0_f64.sqrt())).abs() <= 1e-13);

    // ResidualTooLarge, twice.
    // (1) a = 1e150, b = 1e-10, q = r = 1: p ≈ 2ar/b² = 2e170 is representable, but the
    // residual's terms a·p ≈ 2e320 overflow, ∞ − ∞ = NaN, and a NaN residual is refused.
    let e = forced.expect(
        "ResidualTooLarge",
        Care::try_new(&scalar(1e150), &scalar(1e-10), &r1, &r1),
    );
    let RiccatiError::ResidualTooLarge {
        residual,
        tolerance,
    } = e
    else {
        unreachable!()
    };
    assert!(residual.is_nan() && tolerance == MAX_RELATIVE_RESIDUAL);
    // (2) An ill-conditioned but finite problem: an uncontrollable stable mode at −1e-5 s⁻¹
    // (just outside the PBH band of 1e-6‖A‖, so it is legitimately accepted) beside an
    // unstable controllable one, in rotated coordinates, with Q = 1e16·I. P's entry on the
    // slow mode is ≈ q/(2·1e-5) = 5e20 beside ≈ 1e8 on the fast one; the sign function loses
    // every digit and Newton refinement cannot recover, so the residual stays O(1).
    let (c, s) = (0.6_f64.cos(), 0.6_f64.sin());
    let u = mat(2, 2, &[c, -s, s, c]);
    let a = u.transpose() * mat(2, 2, &[-1e-5, 0.0, 1.0, 1.0]) * &u;
    let b = u.transpose() * &b2;
    let e = forced.expect(
        "ResidualTooLarge",
        Care::try_new(&a, &b, &(&i2 * 1e16), &r1),
    );
    let RiccatiError::ResidualTooLarge { residual, .. } = e else {
        unreachable!()
    };
    assert!(residual > 1e-3, "{residual}");

    // NotStabilizing: the oscillator at ±3j reached only weakly (b₁ = 1e-6) beside the unstable
    // mode weighted 1e12. The exact closed loop leaves the oscillator damped by only
    // ≈ 2e-12 s⁻¹ (the slow pole's real part falls as Q₃₃^{-1/2}: −2.2e-8 at 1e4, −2.2e-10 at
    // 1e8, checked below), far below the ≈ ε‖A − BK‖ ≈ 2e-10 resolution of any eigenvalue
    // computation on a closed loop with gains ≈ √Q₃₃ = 1e6. The computed abscissa comes out
    // positive, and the solver refuses to return a gain it cannot certify as stabilizing.
    let (a, b) = oscillator_and_unstable_mode(3.0, [1e-6, 0.0, 1.0]);
    let slow = |q33: f64| {
        Care::try_new(&a, &b, &diag(&[1.0, 1.0, q33]), &r1).map(|c| c.closed_loop_poles()[0].re)
    };
    let (at_1e4, at_1e8) = (slow(1e4).unwrap(), slow(1e8).unwrap());
    assert!(at_1e4 < 0.0 && at_1e8 < 0.0);
    assert!(
        (at_1e4 / at_1e8 / 100.0 - 1.0).abs() < 0.01,
        "{at_1e4} {at_1e8}"
    );
    let e = forced.expect(
        "NotStabilizing",
        Care::try_new(&a, &b, &diag(&[1.0, 1.0, 1e12]), &r1),
    );
    let RiccatiError::NotStabilizing { spectral_abscissa } = e else {
        unreachable!()
    };
    assert!(
        spectral_abscissa > 0.0 && spectral_abscissa < 1e-9,
        "{spectral_abscissa}"
    );

    let missing: Vec<_> = VARIANTS
        .iter()
        .filter(|v| !forced.0.contains(*v) && **v != UNREACHABLE)
        .collect();
    assert!(missing.is_empty(), "variants not forced: {missing:?}");
}

// ---------------------------------------------------------------------------------------
// A posteriori error bounds.

/// The terms of the Riccati residual and the residual itself, with `R⁻¹` by LU (not the
/// solver's Cholesky), and `G = BR⁻¹Bᵀ`.
struct Residual {
    /// `‖AᵀP + PA + Q − PGP‖_F` as computed.
    raw: f64,
    /// `raw` plus a bound on its own rounding, `4nε` times the sum of the terms' norms (each
    /// entry is a sum of `O(n)` products of those terms): a bound on the true residual.
    norm: f64,
    /// The closed loop `A − GP`.
    closed_loop: DMatrix<f64>,
    /// `‖G‖_F`.
    g_norm: f64,
}

fn residual(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> Residual {
    let n = a.nrows() as f64;
    let g = b * r.clone().lu().try_inverse().unwrap() * b.transpose();
    let terms = [a.transpose() * p, p * a, q.clone(), p * &g * p];
    let res = &terms[0] + &terms[1] + &terms[2] - &terms[3];
    let rounding = 4.0 * n * f64::EPSILON * terms.iter().map(DMatrix::norm).sum::<f64>();
    Residual {
        raw: res.norm(),
        norm: res.norm() + rounding,
        closed_loop: a - &g * p,
        g_norm: g.norm(),
    }
}

/// `σ_min(I⊗Aᵀ + Aᵀ⊗I)`: the smallest singular value of `X ↦ AᵀX + XA` in the Frobenius norm.
fn lyapunov_sep(a: &DMatrix<f64>) -> f64 {
    let n = a.nrows();
    let at = a.transpose();
    let eye = DMatrix::<f64>::identity(n, n);
    let op = eye.kronecker(&at) + at.kronecker(&eye);
    op.singular_values().min()
}

/// A bound on `‖P̂ − P‖_F` for the computed `p` (module docs), checked to be in its range of
/// validity `4‖G‖‖𝓡‖ ≤ sep²`.
fn error_bound(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    p: &DMatrix<f64>,
) -> f64 {
    let res = residual(a, b, q, r, p);
    let sep = lyapunov_sep(&res.closed_loop);
    assert!(
        4.0 * res.g_norm * res.norm <= sep * sep,
        "error bound not applicable: ‖G‖ = {:e}, ‖𝓡‖ = {:e}, sep = {sep:e}",
        res.g_norm,
        res.norm
    );
    2.0 * res.norm / sep
}

/// Lyapunov's theorem, independent of any eigenvalue routine: P ≻ 0 and
/// (A − BK)ᵀP + P(A − BK) ≺ 0 make every closed-loop eigenvalue negative in real part.
fn assert_certified_stable(a: &DMatrix<f64>, b: &DMatrix<f64>, care: &Care) {
    let a_cl = a - b * care.gain();
    let derivative = a_cl.transpose() * care.p() + care.p() * &a_cl;
    assert!(Cholesky::new(care.p().clone()).is_some(), "P must be ≻ 0");
    assert!(
        Cholesky::new(-derivative).is_some(),
        "(A − BK)ᵀP + P(A − BK) must be ≺ 0"
    );
}

// ---------------------------------------------------------------------------------------
// Hard cases.

/// An uncontrollable oscillator on the imaginary axis at ±jω, for ω from 0.01 to 100 rad/s
/// and in rotated coordinates, is rejected as not stabilizable at exactly that eigenvalue; the
/// same oscillator unseen by the cost is rejected as not detectable; once it is both reached
/// and weighted, the problem solves.
///
/// Fails if the PBH test skips the imaginary axis (a marginal mode taken as stable), tests
/// only real eigenvalues, or reports the wrong mode.
#[test]
fn uncontrollable_mode_on_the_imaginary_axis_is_rejected() {
    let r = scalar(1.0);
    let q = DMatrix::identity(3, 3);
    for omega in [0.01, 1.0, 3.0, 100.0] {
        let (a, b) = oscillator_and_unstable_mode(omega, [0.0, 0.0, 1.0]);
        // x = Uz with a rotation U mixing all three states: the structure is hidden.
        let (c1, s1, c2, s2) = (0.7_f64.cos(), 0.7_f64.sin(), 0.4_f64.cos(), 0.4_f64.sin());
        let u = mat(3, 3, &[c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0])
            * mat(3, 3, &[1.0, 0.0, 0.0, 0.0, c2, -s2, 0.0, s2, c2]);
        for (a, b) in [
            (a.clone(), b.clone()),
            (u.transpose() * &a * &u, u.transpose() * &b),
        ] {
            match Care::try_new(&a, &b, &q, &r) {
                Err(RiccatiError::NotStabilizable {
                    eigenvalue,
                    relative_singular_value,
                }) => {
                    // The eigenvalue to the accuracy of a simple eigenvalue of a normal block
                    // (a few ε·‖A‖); the structural rank deficiency to a few ε.
                    assert!(
                        (eigenvalue - Complex::new(0.0, omega)).norm() <= 1e-12 * (1.0 + omega),
                        "ω = {omega}: {eigenvalue}"
                    );
                    assert!(
                        relative_singular_value <= 1e-14,
                        "{relative_singular_value:e}"
                    );
                }
                other => panic!("ω = {omega}: expected NotStabilizable, got {other:?}"),
            }
        }
        let (a, b) = oscillator_and_unstable_mode(omega, [1.0, 0.0, 1.0]);
        assert!(matches!(
            Care::try_new(&a, &b, &diag(&[0.0, 0.0, 1.0]), &r),
            Err(RiccatiError::NotDetectable { eigenvalue, .. })
                if (eigenvalue - Complex::new(0.0, omega)).norm() <= 1e-12 * (1.0 + omega)
        ));
        let care = Care::try_new(&a, &b, &q, &r).unwrap();
        assert_certified_stable(&a, &b, &care);
    }
}

/// A nearly uncontrollable pair with a closed form: the undamped oscillator
/// `A = [[0, ω], [−ω, 0]]`, `B = [ε; 0]`, `Q = I`, `R = 1`. Writing s = ε², the CARE's
/// (2,2) entry `2ωp₁₂ + 1 − sp₁₂² = 0` gives `p₁₂ = −1/(ω + √(ω² + s))`, the (1,1) entry
/// `p₁₁ = √((1 − 2ωp₁₂)/s)`, the (1,2) entry `p₂₂ = p₁₁ − s p₁₁p₁₂/ω`; the closed loop
/// `s² + εk₁ s + ω(ω − εk₂)`, `K = ε[p₁₁, p₁₂]`, has poles with real part `−ε²p₁₁/2 ≈ −ε/√2`.
/// The PBH matrix `[A − jωI, B]` has σ_min ≈ ε/√2 against a Frobenius norm of 2ω, so the pair
/// is accepted while ε/(2√2 ω) > [`PBH_TOLERANCE`] and refused below.
///
/// Fails if the solver loses accuracy on the ill-conditioned end (P ≈ √2/ε up to 1.4e7), if
/// the closed loop is not the LQR's, or if the PBH threshold moves.
#[test]
fn nearly_uncontrollable_pair_matches_its_closed_form() {
    let omega = 3.0;
    let a = mat(2, 2, &[0.0, omega, -omega, 0.0]);
    let q = DMatrix::identity(2, 2);
    let r = scalar(1.0);
    for eps in [1e-1, 1e-3, 1e-5, 1e-7] {
        let b = mat(2, 1, &[eps, 0.0]);
        let s = eps * eps;
        let p12 = -1.0 / (omega + (omega * omega + s).sqrt());
        let p11 = ((1.0 - 2.0 * omega * p12) / s).sqrt();
        let p22 = p11 - s * p11 * p12 / omega;
        let exact = mat(2, 2, &[p11, p12, p12, p22]);
        let care = Care::try_new(&a, &b, &q, &r).unwrap();
        // The solver's error is bounded a posteriori; the closed form carries a few ε of
        // relative rounding of its own.
        let bound = error_bound(&a, &b, &q, &r, care.p()) + 8.0 * f64::EPSILON * exact.norm();
        let err = (care.p() - &exact).norm();
        assert!(err <= bound, "ε = {eps:e}: ‖ΔP‖ = {err:e} > {bound:e}");
        let re = -s * p11 / 2.0;
        for pole in care.closed_loop_poles() {
            // Poles of a 2×2 to a few ε·‖A − BK‖ ≈ ε·ω.
            assert!((pole.re - re).abs() <= 1e-13 * omega, "{pole} vs {re:e}");
        }
        assert!((re + eps / 2.0_f64.sqrt()).abs() <= eps * eps, "{re:e}");
        assert_certified_stable(&a, &b, &care);
        // Newton–Kleinman agrees within the two bounds.
        let k0 = bass_stabilizing_gain(&a, &b).unwrap();
        let nk = Care::try_new_newton_kleinman(&a, &b, &q, &r, &k0).unwrap();
        let bound_nk = error_bound(&a, &b, &q, &r, nk.p());
        assert!((nk.p() - care.p()).norm() <= bound + bound_nk);
    }
    // The PBH threshold: relative σ_min = ε/(2√2 ω)·(1 + O(ε²)).
    for (eps, accepted) in [(1e-7, true), (5e-8, false), (1e-9, false)] {
        let b = mat(2, 1, &[eps, 0.0]);
        let predicted = eps / (2.0 * 2.0_f64.sqrt() * omega);
        assert_eq!(predicted > PBH_TOLERANCE, accepted);
        match Care::try_new(&a, &b, &q, &r) {
            Ok(_) => assert!(accepted, "ε = {eps:e} accepted"),
            Err(RiccatiError::NotStabilizable {
                eigenvalue,
                relative_singular_value,
            }) => {
                assert!(!accepted, "ε = {eps:e} refused");
                assert!((eigenvalue.im.abs() - omega).abs() <= 1e-12 * omega);
                assert!(
                    (relative_singular_value / predicted - 1.0).abs() <= 1e-6,
                    "{relative_singular_value:e} vs {predicted:e}"
                );
            }
            Err(e) => panic!("ε = {eps:e}: {e:?}"),
        }
    }
}

// ---------------------------------------------------------------------------------------
// The VCUUV.

/// The VCUUV's linear model F, its actuator limits (700 psi, Table 2.3 moment arms) and the
/// thesis's Bryson bounds: `R = diag(1/u_max²)` = 4.9e-5 … 4.6e-3 (N·m)⁻², `Q = 100·I`.
fn vcuuv() -> (LinearModel, DMatrix<f64>) {
    let model = LinearModel::from_dynamics(&generated::vcuuv::Model).unwrap();
    let vehicle = geometry::Vehicle::vcuuv();
    let limits = ActuatorLimits::from_hydraulics(vehicle.hydraulics.as_ref().unwrap()).unwrap();
    let r = limits.input_weight().unwrap();
    // Input weights of order 1e-5 to 1e-3: the hip's 1/142.9² and the fin's 1/14.80² (N·m)⁻².
    assert!((r[(0, 0)] / 4.9e-5 - 1.0).abs() < 0.01 && (r[(3, 3)] / 4.56e-3 - 1.0).abs() < 0.01);
    (model, r)
}

/// A stabilizing gain by a variant of Bass's method, written here from its definition so
/// that it shares nothing with [`bass_stabilizing_gain`] but the Lyapunov solver: with
/// β > max(−Re λ(A)), `(A + βI)W + W(A + βI)ᵀ = 2BBᵀ` has `W ≻ 0`, and `K₀ = c·BᵀW⁻¹`
/// stabilizes for every `c ≥ 1`, since `(A − BK₀)W + W(A − BK₀)ᵀ = −2βW − 2(c − 1)BBᵀ ≺ 0`.
///
/// Armstrong's `c = 2` (the library's) mirrors the spectrum, λ ↦ −λ − 2β, so the augmented
/// system's four integrator poles at 0 become a quadruple (defective) pole at −2β; nalgebra's
/// Francis QR, which has no exceptional shifts, then needs more than its 100n sweeps for about
/// one shift β in five (measured over 2000 shifts in [11, 38] s⁻¹ for the 12-state VCUUV; none
/// for the 8-state). `c = 3/2` keeps the poles apart (0 failures in 300 shifts).
fn bass_like_gain(a: &DMatrix<f64>, b: &DMatrix<f64>, beta: f64, c: f64) -> DMatrix<f64> {
    let n = a.nrows();
    let min_re = a
        .clone()
        .complex_eigenvalues()
        .iter()
        .map(|l| l.re)
        .fold(f64::INFINITY, f64::min);
    assert!(beta > -min_re, "β = {beta} must exceed {}", -min_re);
    assert!(c >= 1.0);
    let shifted = -(a + DMatrix::identity(n, n) * beta).transpose();
    let w = lyapunov::solve_continuous(&shifted, &(b * b.transpose() * 2.0)).unwrap();
    Cholesky::new(w).unwrap().solve(b).transpose() * c
}

/// Cross-checks one design: the sign-function `P` against Newton–Kleinman from the
/// library's Bass gain (β = 1.5‖A‖_F, c = 2) and from [`bass_like_gain`] with a gentler
/// β = 2.5·max(−Re λ(A)) and c = 3/2,
/// each within the sum of the two a posteriori bounds; the residual relative to ‖Q‖; and
/// Lyapunov's certificate for every solution.
fn cross_check(
    label: &str,
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    care: &Care,
) {
    let gentle = 2.5
        * a.clone()
            .complex_eigenvalues()
            .iter()
            .map(|l| -l.re)
            .fold(1.0, f64::max);
    let starts = [
        bass_stabilizing_gain(a, b).unwrap(),
        bass_like_gain(a, b, gentle, 1.5),
    ];
    // The two starts are genuinely different gains.
    assert!(
        (&starts[0] - &starts[1]).norm() > 0.5 * starts[1].norm(),
        "{label}: the starts coincide"
    );
    let bound = error_bound(a, b, q, r, care.p());
    let res = residual(a, b, q, r, care.p());
    eprintln!(
        "{label}: ‖P‖ = {:.3e}, ‖𝓡‖/‖Q‖ = {:.2e}, bound ‖ΔP‖/‖P‖ ≤ {:.2e}",
        care.p().norm(),
        res.raw / q.norm(),
        bound / care.p().norm()
    );
    // The residual is at the floor set by P's own representation: rounding P to doubles
    // (δP ≈ ε‖P‖) changes 𝓡 by L(δP), up to 2‖Â‖_F ε‖P‖_F; 4× that is allowed. Relative to the
    // weight it reproduces, the residual is below 1e-9‖Q‖_F, nine digits of the weight (measured
    // 1.6e-12 for 8 states, 4.0e-11 for 12).
    let floor =
        |p: &DMatrix<f64>, res: &Residual| 8.0 * f64::EPSILON * res.closed_loop.norm() * p.norm();
    assert!(
        res.raw <= floor(care.p(), &res),
        "{label}: ‖𝓡‖ = {:e}",
        res.raw
    );
    assert!(res.raw <= 1e-9 * q.norm(), "{label}: ‖𝓡‖ = {:e}", res.raw);
    assert_certified_stable(a, b, care);
    for k0 in &starts {
        let nk = Care::try_new_newton_kleinman(a, b, q, r, k0).unwrap();
        let bound_nk = error_bound(a, b, q, r, nk.p());
        let diff = (nk.p() - care.p()).norm();
        eprintln!(
            "{label}: Newton–Kleinman from ‖K₀‖ = {:.3e}: ‖ΔP‖/‖P‖ = {:.2e} ≤ {:.2e}",
            k0.norm(),
            diff / care.p().norm(),
            (bound + bound_nk) / care.p().norm()
        );
        assert!(diff <= bound + bound_nk, "{label}: ‖ΔP‖ = {diff:e}");
        // K = R⁻¹BᵀP is linear in P: its difference follows from ‖ΔP‖.
        let k_bound =
            (r.clone().lu().try_inverse().unwrap() * b.transpose()).norm() * (bound + bound_nk);
        assert!((nk.gain() - care.gain()).norm() <= k_bound);
        let res_nk = residual(a, b, q, r, nk.p());
        assert!(res_nk.raw <= floor(nk.p(), &res_nk) && res_nk.raw <= 1e-9 * q.norm());
        assert_certified_stable(a, b, &nk);
    }
}

/// The VCUUV's 8-state computed-torque LQR (`generated::vcuuv::Model`, thesis weights).
///
/// Fails if the sign-function solution is off by more than its a posteriori bound (a wrong
/// sign convention, a lost scaling factor, a stable subspace taken for the unstable one) or
/// its residual is not small against Q.
#[test]
fn vcuuv_8_state_design_agrees_with_newton_kleinman() {
    let (model, r) = vcuuv();
    let q = JointErrorBounds::THESIS.state_weight(4).unwrap();
    let lqr = Lqr::design(model.a(), model.b(), &q, &r).unwrap();
    cross_check("8-state", model.a(), model.b(), &q, &r, lqr.riccati());
}

/// The VCUUV's 12-state integrator LQR (thesis eqs 3.15–3.16, bounds 0.1 rad, 0.1 rad/s,
/// 0.1 rad·s).
///
/// Fails as the 8-state test does, for the augmented system.
#[test]
fn vcuuv_12_state_integral_design_agrees_with_newton_kleinman() {
    let (model, r) = vcuuv();
    let q = JointErrorBounds::THESIS.augmented_state_weight(4).unwrap();
    let lqr = IntegralLqr::design(model.a(), model.b(), &q, &r).unwrap();
    let sys = lqr.system();
    cross_check("12-state", sys.a(), sys.b(), &q, &r, lqr.riccati());
}

/// With weights like the VCUUV's, scaling Q and R together by α leaves the gain unchanged and
/// scales P by α (the cost is only rescaled). Checked for α from 1e-6 to 1e6, i.e. R from
/// 5e-11 to 5e3 (N·m)⁻² with Q from 1e-4 to 1e8: every solution within its a posteriori bound
/// of α times the unscaled one.
///
/// Fails if the solver's internal cost scaling or its PBH tests depended on the overall size
/// of the weights within that range.
#[test]
fn vcuuv_weights_scale_covariantly() {
    let (model, r) = vcuuv();
    let (a, b) = (model.a(), model.b());
    let q = JointErrorBounds::THESIS.state_weight(4).unwrap();
    let base = Care::try_new(a, b, &q, &r).unwrap();
    let base_bound = error_bound(a, b, &q, &r, base.p());
    for k in -6..=6 {
        let alpha = 10f64.powi(k);
        let (qa, ra) = (&q * alpha, &r * alpha);
        let care = Care::try_new(a, b, &qa, &ra).unwrap_or_else(|e| panic!("α = {alpha:e}: {e}"));
        let bound = error_bound(a, b, &qa, &ra, care.p()) + alpha * base_bound;
        let diff = (care.p() - base.p() * alpha).norm();
        assert!(diff <= bound, "α = {alpha:e}: ‖ΔP‖ = {diff:e} > {bound:e}");
        let k_bound = (ra.clone().lu().try_inverse().unwrap() * b.transpose()).norm() * bound;
        assert!(
            (care.gain() - base.gain()).norm() <= k_bound,
            "α = {alpha:e}"
        );
    }
}
