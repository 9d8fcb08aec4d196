//! Eigenvalues and real Schur forms of real square matrices, shared by the solvers.
//!
//! Both go through nalgebra's Francis double-shift QR. Its default constructor iterates
//! without bound, so every call here passes an explicit sweep budget and reports failure as
//! `None` instead of hanging.

use nalgebra::linalg::balancing::balance_parlett_reinsch;
use nalgebra::{Complex, DMatrix, DVector, Schur};

/// QR sweeps allowed per row of the matrix (LAPACK's `dhseqr` allows 30 per eigenvalue;
/// nalgebra's iteration has no exceptional shifts, so it gets a wider margin).
const SWEEPS_PER_ROW: usize = 100;

/// Parlett–Reinsch balancing of `m` in place, `m ← D⁻¹mD` (nalgebra's
/// `balance_parlett_reinsch`), returning the diagonal of `D` (powers of two), or `None`,
/// leaving `m` untouched, when the sum of the squared entries of `m` is not finite (NaN, or
/// overflow from entries above about 1e154). nalgebra's loop compares squared row and column
/// norms and never terminates once they are infinite, so every balancing in this crate goes
/// through here. Each balancing step lowers the sum of the squared off-diagonal entries, so a
/// finite start keeps every later row and column norm finite.
pub(crate) fn balance(m: &mut DMatrix<f64>) -> Option<DVector<f64>> {
    if m.norm_squared().is_finite() {
        Some(balance_parlett_reinsch(m))
    } else {
        None
    }
}

/// The budget of a second attempt when the first runs out. Without exceptional shifts the
/// iteration converges only linearly on a tight cluster: the N cheap-control poles at
/// ≈ −1 rad/s of a stiff loop whose fastest pole is 10⁵–10⁶ rad/s sit within 1e-10 of each
/// other relative to the matrix norm, and a 12-state example needed ≈ 400 sweeps per row.
const RETRY_SWEEPS_PER_ROW: usize = 5000;

/// Real Schur form with the usual budget, then the retry budget.
fn schur(m: DMatrix<f64>) -> Option<Schur<f64, nalgebra::Dyn>> {
    let n = m.nrows().max(1);
    Schur::try_new(m.clone(), f64::EPSILON, SWEEPS_PER_ROW * n)
        .or_else(|| Schur::try_new(m, f64::EPSILON, RETRY_SWEEPS_PER_ROW * n))
}

/// Real Schur decomposition `m = U T Uᵀ` (`U` orthogonal, `T` upper quasi-triangular with 1×1
/// and 2×2 diagonal blocks, the latter holding complex-conjugate pairs), or `None` if the QR
/// iteration did not converge within its budget.
pub(crate) fn real_schur(m: DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    schur(m).map(Schur::unpack)
}

/// Eigenvalues of the square matrix `m` (same units as the entries of `m`, e.g. rad/s for a
/// state matrix), computed after Parlett–Reinsch balancing, sorted by decreasing real part
/// (ties by decreasing imaginary part), so the first entry's real part is the spectral
/// abscissa. `None` if the QR iteration did not converge, or if `m` cannot be balanced
/// (non-finite entries or a squared norm that overflows, see [`balance`]).
pub(crate) fn eigenvalues(m: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if m.nrows() == 0 {
        return Some(Vec::new());
    }
    let mut balanced = m.clone();
    balance(&mut balanced)?;
    let schur = schur(balanced)?;
    let mut values: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    values.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    Some(values)
}

/// Largest real part of a set of eigenvalues (−∞ for an empty set).
pub(crate) fn spectral_abscissa(values: &[Complex<f64>]) -> f64 {
    values
        .iter()
        .map(|v| v.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_companion_matrix_match_polynomial_roots() {
        // Companion matrix of (s + 1)(s² + 2s + 5) = s³ + 3s² + 7s + 5: roots −1, −1 ± 2j.
        let m = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, 0.0, 1.0, -5.0, -7.0, -3.0]);
        let ev = eigenvalues(&m).unwrap();
        let expected = [
            Complex::new(-1.0, 2.0),
            Complex::new(-1.0, 0.0),
            Complex::new(-1.0, -2.0),
        ];
        // Simple roots of a well-conditioned cubic: a few ulps of error, 1e-12 leaves margin.
        let mut sorted = ev.clone();
        sorted.sort_by(|x, y| y.im.total_cmp(&x.im));
        for (got, want) in sorted.iter().zip(expected) {
            assert!((got - want).norm() < 1e-12, "{got} vs {want}");
        }
        assert!((spectral_abscissa(&ev) + 1.0).abs() < 1e-12);
    }

    #[test]
    fn real_schur_reconstructs_the_matrix() {
        let m = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 2.0, -3.0, 0.5, -2.0, 0.3, 1.0, 4.0, 0.7, -1.0, 2.0, 1.5, 3.0, 0.2, -0.4, -1.0,
            ],
        );
        let (u, t) = real_schur(m.clone()).unwrap();
        let recon = &u * &t * u.transpose();
        // Backward-stable QR: ‖U T Uᵀ − M‖ is a small multiple of ε‖M‖.
        assert!((recon - &m).norm() < 1e-13 * m.norm());
        assert!((u.transpose() * &u - DMatrix::identity(4, 4)).norm() < 1e-13);
        for j in 0..4 {
            for i in j + 2..4 {
                assert_eq!(t[(i, j)], 0.0, "T must be quasi-triangular");
            }
        }
    }
}
