//! A physical parameter set whose dynamics equal a fit (docs/model.md §12.9).
//!
//! The fit determines β only. Standard parameters that lead no base parameter (masses,
//! mLc_1, Ma1_1, m_a(0) of link 1, the Ma2_k merged into J_k) are taken from a prior π₀;
//! each leading parameter is then solved from its base parameter,
//! π_kept(b) = β_b − Σ_(p not kept) K_bp π₀_p, so that K π = β and Y π = Y_B β exactly.
//! J_k and Ma2_k enter only as their sum, so the split is a choice: the prior's
//! centroidal inertia Ic_k is kept and the rest goes to Ma2_k (unless that would be
//! negative, when the prior's Ma2_k is kept). The links follow as m, Lc = mLc/m and
//! Ic = J − m Lc², the moments as they are.

use crate::regressor::NumericRegressor;
use dynamics::{Link, Moments};
use thiserror::Error;

/// Why no physical parameter set carries the fit.
#[derive(Debug, Error, PartialEq)]
pub enum FittedError {
    /// The resulting link or moment is outside its physical range.
    #[error("the fitted parameters give {0}: no geometry file can carry them")]
    Unphysical(String),
}

/// Standard parameters (π order) with K π = `beta`, the others from `prior`.
///
/// # Panics
///
/// If `beta` or `prior` have the wrong length (a programming error).
#[track_caller]
pub fn standard_parameters(model: &NumericRegressor, beta: &[f64], prior: &[f64]) -> Vec<f64> {
    let (b, p) = (model.base_count(), model.standard_count());
    assert!(
        beta.len() == b && prior.len() == p,
        "β has B entries and π₀ P"
    );
    let mut pi = prior.to_vec();
    let kept = model.kept();
    for (row, &lead) in kept.iter().enumerate() {
        let others: f64 = (0..p)
            .filter(|c| !kept.contains(c))
            .map(|c| model.k()[row * p + c] * prior[c])
            .sum();
        pi[lead] = beta[row] - others;
    }
    // J_k and Ma2_k share one base parameter: keep the prior's centroidal inertia
    // Ic_k = J − m Lc² with the solved first moment, and give the rest to Ma2_k, unless
    // that would make Ma2_k negative.
    let n = model.links();
    for k in 0..n {
        let (m, mlc, j) = (3 * k, 3 * k + 1, 3 * k + 2);
        let ma2 = 3 * n + 5 * k + 2;
        let rows: Vec<usize> = (0..b).filter(|&r| model.k()[r * p + ma2] != 0.0).collect();
        let [row] = rows[..] else { continue };
        if kept[row] != j || kept.contains(&ma2) || prior[m] <= 0.0 || pi[m] <= 0.0 {
            continue;
        }
        let ic_prior = prior[j] - prior[mlc] * prior[mlc] / prior[m];
        let j_new = ic_prior + pi[mlc] * pi[mlc] / pi[m];
        let ma2_new = pi[ma2] + (pi[j] - j_new) / model.k()[row * p + ma2];
        if ma2_new >= 0.0 {
            pi[j] = j_new;
            pi[ma2] = ma2_new;
        }
    }
    pi
}

/// Links and moments of standard parameters `pi` with link lengths `lengths` (m).
///
/// # Errors
///
/// [`FittedError::Unphysical`] naming the link and quantity out of range.
pub fn physical(pi: &[f64], lengths: &[f64]) -> Result<(Vec<Link>, Vec<Moments>), FittedError> {
    let n = lengths.len();
    let mut links = Vec::with_capacity(n);
    for (k, &length) in lengths.iter().enumerate() {
        let (m, mlc, j) = (pi[3 * k], pi[3 * k + 1], pi[3 * k + 2]);
        let centroid = mlc / m;
        let link = Link {
            mass: m,
            inertia: j - m * centroid * centroid,
            length,
            centroid,
            lateral_centroid: 0.0,
        };
        links.push(link);
    }
    let moments: Vec<Moments> = (0..n)
        .map(|k| {
            let a = &pi[3 * n + 5 * k..3 * n + 5 * k + 5];
            Moments::from_array([a[0], a[1], a[2], a[3], a[4]])
        })
        .collect();
    dynamics::validate(&links, &moments, 0.0)
        .map_err(|e| FittedError::Unphysical(e.to_string()))?;
    Ok((links, moments))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_solved_parameters_reproduce_beta() {
        let y = NumericRegressor::new(&[0.3, 0.2, 0.25]).unwrap();
        let prior: Vec<f64> = (0..y.standard_count())
            .map(|p| 0.5 + 0.01 * p as f64)
            .collect();
        let beta: Vec<f64> = (0..y.base_count()).map(|b| 2.0 + b as f64).collect();
        let pi = standard_parameters(&y, &beta, &prior);
        let back = y.base_values(&pi);
        for b in 0..beta.len() {
            assert!((back[b] - beta[b]).abs() < 1e-12, "{b}");
        }
        // The prior's centroidal inertia is kept where the Ma2 split allows it.
        for k in 0..3 {
            let ic = |v: &[f64]| v[3 * k + 2] - v[3 * k + 1] * v[3 * k + 1] / v[3 * k];
            let ma2 = pi[9 + 5 * k + 2];
            if ma2 != prior[9 + 5 * k + 2] {
                assert!((ic(&pi) - ic(&prior)).abs() < 1e-12, "link {k}");
            }
        }
    }

    #[test]
    fn an_impossible_inertia_is_named_and_an_outboard_centroid_is_not() {
        // mLc / m = 2 m on a 0.3 m link with J = 3 kg·m² about the joint: the inertia about
        // the centroid would be 3 − 1·2² = −1 kg·m².
        let mut pi = vec![0.0; 8];
        pi[..3].copy_from_slice(&[1.0, 2.0, 3.0]);
        let e = physical(&pi, &[0.3]).unwrap_err();
        assert!(e.to_string().contains("link 1: inertia"), "{e}");
        // The twin: a centroid beyond the link is physical (a link may carry mass outboard),
        // with J = 5 kg·m² its centroidal inertia is 1 kg·m².
        pi[2] = 5.0;
        let (links, _) = physical(&pi, &[0.3]).unwrap();
        assert!((links[0].centroid - 2.0).abs() < 1e-15 && (links[0].inertia - 1.0).abs() < 1e-15);
    }
}
