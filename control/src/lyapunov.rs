//! The continuous-time Lyapunov equation AᵀX + XA + Q = 0.
//!
//! This is the "observability" form: for a stable state matrix `A` (1/s) and a weight `Q`,
//! `X = ∫₀^∞ e^{Aᵀt} Q e^{At} dt`, so `xᵀXx` is the cost `∫ xᵀQx dt` accumulated from the initial
//! state `x` (X has the units of Q times seconds). The controllability form `AX + XAᵀ + Q = 0` is
//! the same equation with `Aᵀ` in place of `A`.
//!
//! # Method
//!
//! Bartels–Stewart (Bartels & Stewart, CACM 15(9), 1972):
//!
//! 1. Parlett–Reinsch balancing `Ã = D⁻¹AD` (D diagonal, powers of two, so exact); the balanced
//!    equation is `ÃᵀX̃ + X̃Ã + DQD = 0` with `X = D⁻¹X̃D⁻¹`.
//! 2. Real Schur form `Ã = U T Uᵀ`, `T` upper quasi-triangular.
//! 3. With `Y = UᵀX̃U` and `F = −UᵀQ̃U` the equation becomes `TᵀY + YT = F`; partitioning `T`
//!    into its 1×1 / 2×2 diagonal blocks, block `(k, l)` satisfies
//!    `T_kkᵀ Y_kl + Y_kl T_ll = F_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl`,
//!    a linear system of order at most 4 solved by Gaussian elimination with partial
//!    pivoting, sweeping `k` and `l` upwards.
//! 4. `X̃ = U Y Uᵀ`, unbalance, and check the residual.
//!
//! Cost is O(n³), dominated by the Schur form; a 12-state solve takes about 0.1 ms.
//!
//! The solution is unique iff no two eigenvalues of `A` satisfy `λᵢ + λⱼ = 0`; that holds in
//! particular whenever `A` is Hurwitz (all Re λ < 0), which is the case in every use in this
//! crate.

use nalgebra::DMatrix;

use crate::spectrum;

/// Largest accepted relative residual `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`.
///
/// Bartels–Stewart keeps this ratio a modest multiple of the unit round-off (≈ 1e-16) however
/// ill-conditioned the equation (Higham, *Accuracy and Stability of Numerical Algorithms*,
/// ch. 16), so 1e-10 only trips on a broken Schur form, not on a hard but solvable equation.
pub const MAX_RELATIVE_RESIDUAL: f64 = 1e-10;

/// A diagonal-block system is declared singular when its largest available pivot is below
/// this multiple of `ε·max|T_ij|`: then `λᵢ + λⱼ` is zero to working precision.
const SINGULAR_PIVOT_FACTOR: f64 = 16.0;

/// Why a Lyapunov equation could not be solved.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LyapunovError {
    /// The equation has no unknowns (`A` is 0×0).
    #[error("the Lyapunov equation needs at least one state (A is 0×0)")]
    Empty,
    /// A matrix has the wrong shape.
    #[error("{matrix} must be {expected_rows}×{expected_cols}, got {rows}×{cols}")]
    ShapeMismatch {
        /// Which argument ("A" or "Q").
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
        /// Which argument ("A" or "Q").
        matrix: &'static str,
    },
    /// The entries of a matrix are so large that the sum of their squares overflows (above
    /// about 1e154): it cannot be balanced or its norms formed.
    #[error("{matrix} is too large: the sum of its squared entries overflows")]
    Overflow {
        /// Which argument ("A").
        matrix: &'static str,
    },
    /// nalgebra's QR iteration for the real Schur form of `A` did not converge.
    #[error("the real Schur decomposition of A did not converge")]
    SchurNotConverged,
    /// `A` has eigenvalues with `λᵢ + λⱼ ≈ 0` (for instance one on the imaginary axis, or a
    /// pair ±λ), so the solution is not unique.
    #[error("A has eigenvalues with λᵢ + λⱼ ≈ 0; the Lyapunov equation is singular")]
    Singular,
    /// The computed solution does not satisfy the equation to [`MAX_RELATIVE_RESIDUAL`].
    #[error("relative Lyapunov residual {residual:e} exceeds {tolerance:e}")]
    ResidualTooLarge {
        /// Relative residual reached.
        residual: f64,
        /// Threshold it had to meet.
        tolerance: f64,
    },
}

/// Solves `AᵀX + XA + Q = 0` for `X` (n×n) by Bartels–Stewart (see the module docs).
///
/// `A` is n×n (typically a closed-loop state matrix, 1/s) and `Q` is n×n (any matrix; when it
/// is symmetric, so is `X`, and the result is symmetrised exactly). `X` has the units of `Q`
/// times seconds when `A` is in 1/s.
///
/// # Errors
///
/// Shape or finiteness problems, an `A` too large to balance, a Schur form that did not
/// converge, a singular equation (`λᵢ + λⱼ ≈ 0`), or a residual above
/// [`MAX_RELATIVE_RESIDUAL`].
pub fn solve_continuous(a: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<DMatrix<f64>, LyapunovError> {
    let n = a.nrows();
    if n == 0 && a.ncols() == 0 {
        return Err(LyapunovError::Empty);
    }
    check_shape("A", a, n, n)?;
    check_shape("Q", q, n, n)?;
    check_finite("A", a)?;
    check_finite("Q", q)?;

    // 1. Balance: Ã = D⁻¹AD, Q̃ = DQD.
    let mut a_bal = a.clone();
    let d = spectrum::balance(&mut a_bal).ok_or(LyapunovError::Overflow { matrix: "A" })?;
    let q_bal = DMatrix::from_fn(n, n, |i, j| q[(i, j)] * d[i] * d[j]);

    // 2. Real Schur form.
    let (u, t) = spectrum::real_schur(a_bal).ok_or(LyapunovError::SchurNotConverged)?;

    // 3. Quasi-triangular solve of TᵀY + YT = −UᵀQ̃U.
    let f = -(u.transpose() * &q_bal * &u);
    let y = solve_quasi_triangular(&t, &f)?;

    // 4. Back-transform and unbalance: X = D⁻¹ U Y Uᵀ D⁻¹.
    let x_bal = &u * y * u.transpose();
    let mut x = DMatrix::from_fn(n, n, |i, j| x_bal[(i, j)] / (d[i] * d[j]));
    if q == &q.transpose() {
        x = (&x + x.transpose()) * 0.5;
    }

    let residual = relative_residual(a, q, &x);
    if residual <= MAX_RELATIVE_RESIDUAL {
        Ok(x)
    } else {
        Err(LyapunovError::ResidualTooLarge {
            residual,
            tolerance: MAX_RELATIVE_RESIDUAL,
        })
    }
}

/// A matrix argument a solver cannot take: the wrong shape, a non-finite entry, or entries
/// whose squares overflow. The checks are written once, here, for the Lyapunov and the
/// Riccati solvers; [`LyapunovError`] and [`crate::riccati::RiccatiError`] convert it into
/// their variants of the same names (`ShapeMismatch`, `NonFinite`, `Overflow`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum BadMatrix {
    /// `matrix` is `rows`×`cols` instead of `expected_rows`×`expected_cols`.
    Shape {
        matrix: &'static str,
        expected_rows: usize,
        expected_cols: usize,
        rows: usize,
        cols: usize,
    },
    /// `matrix` holds NaN or ±∞.
    NonFinite { matrix: &'static str },
    /// The sum of the squared entries of `matrix` overflows.
    Overflow { matrix: &'static str },
}

/// [`BadMatrix::Shape`] unless `m` is `expected_rows`×`expected_cols`.
pub(crate) fn check_shape(
    matrix: &'static str,
    m: &DMatrix<f64>,
    expected_rows: usize,
    expected_cols: usize,
) -> Result<(), BadMatrix> {
    if m.nrows() == expected_rows && m.ncols() == expected_cols {
        Ok(())
    } else {
        Err(BadMatrix::Shape {
            matrix,
            expected_rows,
            expected_cols,
            rows: m.nrows(),
            cols: m.ncols(),
        })
    }
}

/// [`BadMatrix::NonFinite`] if any entry of `m` is NaN or ±∞.
pub(crate) fn check_finite(matrix: &'static str, m: &DMatrix<f64>) -> Result<(), BadMatrix> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(BadMatrix::NonFinite { matrix })
    }
}

/// [`BadMatrix::Overflow`] unless the sum of the squared entries of `m` is finite (the
/// precondition of [`spectrum::balance`]).
pub(crate) fn check_norm(matrix: &'static str, m: &DMatrix<f64>) -> Result<(), BadMatrix> {
    if m.norm_squared().is_finite() {
        Ok(())
    } else {
        Err(BadMatrix::Overflow { matrix })
    }
}

impl From<BadMatrix> for LyapunovError {
    fn from(bad: BadMatrix) -> Self {
        match bad {
            BadMatrix::Shape {
                matrix,
                expected_rows,
                expected_cols,
                rows,
                cols,
            } => LyapunovError::ShapeMismatch {
                matrix,
                expected_rows,
                expected_cols,
                rows,
                cols,
            },
            BadMatrix::NonFinite { matrix } => LyapunovError::NonFinite { matrix },
            BadMatrix::Overflow { matrix } => LyapunovError::Overflow { matrix },
        }
    }
}

/// `‖AᵀX + XA + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`, NaN-propagating, 0 for the all-zero equation.
fn relative_residual(a: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> f64 {
    let r = a.transpose() * x + x * a + q;
    let scale = 2.0 * a.norm() * x.norm() + q.norm();
    let num = r.norm();
    if num == 0.0 { 0.0 } else { num / scale }
}

/// Diagonal blocks of a quasi-triangular `T` as (first row, size ∈ {1, 2}).
fn diagonal_blocks(t: &DMatrix<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Solves `TᵀY + YT = F` for upper quasi-triangular `T` (step 3 of the module docs).
fn solve_quasi_triangular(
    t: &DMatrix<f64>,
    f: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LyapunovError> {
    let n = t.nrows();
    let blocks = diagonal_blocks(t);
    let pivot_floor = SINGULAR_PIVOT_FACTOR * f64::EPSILON * t.amax();
    let mut y = DMatrix::<f64>::zeros(n, n);

    for &(k0, p) in &blocks {
        for &(l0, q) in &blocks {
            // Unknown Y_kl (p×q) stored column-major: entry (i, j) at index i + p·j.
            let dim = p * q;
            let mut rhs = [0.0; 4];
            let mut m = [[0.0; 4]; 4];
            for j in 0..q {
                for i in 0..p {
                    let (row, col) = (k0 + i, l0 + j);
                    // F_kl − Σ_{i<k} T_ikᵀ Y_il − Σ_{j<l} Y_kj T_jl, entry (i, j).
                    let mut s = f[(row, col)];
                    for r in 0..k0 {
                        s -= t[(r, row)] * y[(r, col)];
                    }
                    for c in 0..l0 {
                        s -= y[(row, c)] * t[(c, col)];
                    }
                    let eq = i + p * j;
                    rhs[eq] = s;
                    // (T_kkᵀ Y)_ij = Σ_r T_kk[r, i] Y[r, j]
                    for r in 0..p {
                        m[eq][r + p * j] += t[(k0 + r, k0 + i)];
                    }
                    // (Y T_ll)_ij = Σ_c Y[i, c] T_ll[c, j]
                    for c in 0..q {
                        m[eq][i + p * c] += t[(l0 + c, l0 + j)];
                    }
                }
            }
            solve_small(&mut m, &mut rhs, dim, pivot_floor)?;
            for j in 0..q {
                for i in 0..p {
                    y[(k0 + i, l0 + j)] = rhs[i + p * j];
                }
            }
        }
    }
    Ok(y)
}

/// Gaussian elimination with partial pivoting on the leading `dim`×`dim` part of `m`
/// (`dim ≤ 4`); the solution overwrites `rhs`.
fn solve_small(
    m: &mut [[f64; 4]; 4],
    rhs: &mut [f64; 4],
    dim: usize,
    pivot_floor: f64,
) -> Result<(), LyapunovError> {
    for col in 0..dim {
        let pivot_row = (col..dim)
            .max_by(|&x, &y| m[x][col].abs().total_cmp(&m[y][col].abs()))
            .unwrap_or(col);
        if m[pivot_row][col].abs() <= pivot_floor {
            return Err(LyapunovError::Singular);
        }
        m.swap(col, pivot_row);
        rhs.swap(col, pivot_row);
        let pivot = m[col];
        for row in col + 1..dim {
            let factor = m[row][col] / pivot[col];
            for (x, p) in m[row][col..dim].iter_mut().zip(&pivot[col..dim]) {
                *x -= factor * p;
            }
            rhs[row] -= factor * rhs[col];
        }
    }
    for row in (0..dim).rev() {
        let mut s = rhs[row];
        for c in row + 1..dim {
            s -= m[row][c] * rhs[c];
        }
        rhs[row] = s / m[row][row];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Independent reference: the n²×n² Kronecker system
    /// `(I ⊗ Aᵀ + Aᵀ ⊗ I) vec X = −vec Q` solved by nalgebra's LU.
    fn kronecker_reference(a: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
        let n = a.nrows();
        let mut k = DMatrix::<f64>::zeros(n * n, n * n);
        for j in 0..n {
            for i in 0..n {
                let row = i + n * j;
                // (AᵀX)_ij = Σ_r A[r, i] X[r, j]
                for r in 0..n {
                    k[(row, r + n * j)] += a[(r, i)];
                }
                // (XA)_ij = Σ_c X[i, c] A[c, j]
                for c in 0..n {
                    k[(row, i + n * c)] += a[(c, j)];
                }
            }
        }
        let rhs = DMatrix::from_fn(n * n, 1, |idx, _| -q[(idx % n, idx / n)]);
        let v = k.lu().solve(&rhs).expect("reference system is regular");
        DMatrix::from_fn(n, n, |i, j| v[(i + n * j, 0)])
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

    #[test]
    fn scalar_equation_has_closed_form() {
        // 2aX + q = 0 ⇒ X = −q / (2a).
        for (a, q) in [(-2.0, 3.0), (-1e-3, 1.0), (-5e3, 7.0), (4.0, 1.0)] {
            let x = solve_continuous(
                &DMatrix::from_element(1, 1, a),
                &DMatrix::from_element(1, 1, q),
            )
            .unwrap();
            let exact = -q / (2.0 * a);
            // One division and one product: a couple of ulps.
            assert!((x[(0, 0)] - exact).abs() <= 4.0 * f64::EPSILON * exact.abs());
        }
    }

    #[test]
    fn damped_oscillator_matches_closed_form() {
        // A = [[0, 1], [−ω², −2ζω]], Q = diag(1, 0). Writing X = [[x11, x12], [x12, x22]],
        // the three scalar equations give x22 = 1/(4ζω³), x12 = 1/(2ω²),
        // x11 = ζ/ω + 1/(4ζω) (the textbook H2 norm calculation).
        let (omega, zeta) = (3.0_f64, 0.2_f64);
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, -2.0 * zeta * omega]);
        let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 0.0]);
        let x = solve_continuous(&a, &q).unwrap();
        let x22 = 1.0 / (4.0 * zeta * omega.powi(3));
        let x12 = 1.0 / (2.0 * omega * omega);
        let x11 = zeta / omega + 1.0 / (4.0 * zeta * omega);
        let exact = DMatrix::from_row_slice(2, 2, &[x11, x12, x12, x22]);
        // Condition number of this 2×2 equation is O(1/ζ) = 5: error ≤ 1e-14 relative is
        // ample margin over a few ε·κ.
        assert!(
            (&x - &exact).norm() <= 1e-14 * exact.norm(),
            "{x} vs {exact}"
        );
    }

    #[test]
    fn agrees_with_kronecker_reference_on_random_stable_systems() {
        for (n, seed) in [(3, 1), (6, 2), (9, 3), (12, 4)] {
            // Shift a random matrix left of its Gershgorin discs so it is Hurwitz, and keep
            // complex eigenvalue pairs (random nonsymmetric matrices have many).
            let r = pseudo_random(n, n, seed);
            let a = &r - DMatrix::identity(n, n) * (n as f64 + 0.5);
            let c = pseudo_random(n, n, seed + 100);
            let q = c.transpose() * &c;
            let x = solve_continuous(&a, &q).unwrap();
            let reference = kronecker_reference(&a, &q);
            // Both solvers are backward stable; the equation's condition number is
            // ‖(I⊗Aᵀ + Aᵀ⊗I)⁻¹‖·‖A‖ ≈ 1 here (spectrum well left of the axis), so they agree to
            // roughly n²·ε; 1e-12 allows for that.
            assert!(
                (&x - &reference).norm() <= 1e-12 * reference.norm(),
                "n = {n}: difference {}",
                (&x - &reference).norm()
            );
            assert_eq!(x, x.transpose(), "symmetric Q gives exactly symmetric X");
        }
    }

    #[test]
    fn nonsymmetric_right_hand_side_is_solved() {
        let a = pseudo_random(5, 5, 9) - DMatrix::identity(5, 5) * 6.0;
        let q = pseudo_random(5, 5, 10);
        let x = solve_continuous(&a, &q).unwrap();
        let reference = kronecker_reference(&a, &q);
        // Same justification as the symmetric random test.
        assert!((&x - &reference).norm() <= 1e-12 * reference.norm());
    }

    #[test]
    fn badly_scaled_system_is_solved_through_balancing() {
        // A = T⁻¹A₀T with T = diag(1e-3, 1, 1e3) spreads the entries over 1e-6 .. 1e6.
        // If A₀ᵀX₀ + X₀A₀ + Q₀ = 0 then X = TᵀX₀T solves the equation with Q = TᵀQ₀T.
        let a0 = DMatrix::from_row_slice(3, 3, &[-1.0, 2.0, 0.5, -2.0, -1.5, 1.0, 0.3, -0.4, -2.0]);
        let q0 = DMatrix::identity(3, 3);
        let t = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1e-3, 1.0, 1e3]));
        let t_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1e3, 1.0, 1e-3]));
        let a = &t_inv * &a0 * &t;
        let q = t.transpose() * &q0 * &t;
        let x = solve_continuous(&a, &q).unwrap();
        let x0 = kronecker_reference(&a0, &q0);
        let expected = t.transpose() * x0 * &t;
        // Balancing undoes T exactly (powers of two aside), so each entry is accurate to a
        // few ε relative to its own scale; compare entrywise relative to the diagonal scale.
        for i in 0..3 {
            for j in 0..3 {
                let scale = (expected[(i, i)] * expected[(j, j)]).sqrt();
                assert!(
                    (x[(i, j)] - expected[(i, j)]).abs() <= 1e-12 * scale,
                    "entry ({i},{j}): {} vs {}",
                    x[(i, j)],
                    expected[(i, j)]
                );
            }
        }
    }

    #[test]
    fn eigenvalues_summing_to_zero_are_rejected() {
        // λ = ±1: λ₁ + λ₂ = 0.
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        let q = DMatrix::identity(2, 2);
        assert_eq!(solve_continuous(&a, &q), Err(LyapunovError::Singular));
        // Eigenvalues ±2j on the imaginary axis.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 2.0, -2.0, 0.0]);
        assert_eq!(solve_continuous(&a, &q), Err(LyapunovError::Singular));
        // The zero matrix.
        let a = DMatrix::zeros(3, 3);
        assert_eq!(
            solve_continuous(&a, &DMatrix::identity(3, 3)),
            Err(LyapunovError::Singular)
        );
    }

    #[test]
    fn bad_input_is_reported() {
        let a = DMatrix::<f64>::identity(2, 2) * -1.0;
        assert_eq!(
            solve_continuous(&DMatrix::zeros(0, 0), &DMatrix::zeros(0, 0)),
            Err(LyapunovError::Empty)
        );
        assert!(matches!(
            solve_continuous(&DMatrix::zeros(2, 3), &DMatrix::zeros(2, 2)),
            Err(LyapunovError::ShapeMismatch { matrix: "A", .. })
        ));
        assert!(matches!(
            solve_continuous(&a, &DMatrix::zeros(3, 3)),
            Err(LyapunovError::ShapeMismatch { matrix: "Q", .. })
        ));
        let mut q = DMatrix::identity(2, 2);
        q[(0, 1)] = f64::NAN;
        assert_eq!(
            solve_continuous(&a, &q),
            Err(LyapunovError::NonFinite { matrix: "Q" })
        );
        let mut a_bad = a.clone();
        a_bad[(1, 1)] = f64::INFINITY;
        assert_eq!(
            solve_continuous(&a_bad, &DMatrix::identity(2, 2)),
            Err(LyapunovError::NonFinite { matrix: "A" })
        );
    }
}
