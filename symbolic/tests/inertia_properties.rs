//! H(q) is symmetric positive definite at random states for random geometries: the
//! symbolic derivation evaluated numerically, factored by Cholesky. A chain with
//! positive masses and inertias has T = ½ q̇ᵀHq̇ ≥ ½ Σ Ic_i ω_i² > 0 for q̇ ≠ 0, so the
//! factorization must succeed with every pivot positive.

use dynamics::Link;
use proptest::prelude::*;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::lagrange::inertia_tensor;

fn link() -> impl Strategy<Value = Link> {
    (0.01..50.0f64, 1e-4..1.0f64, 0.01..1.0f64, 0.0..=1.0f64).prop_map(
        |(mass, inertia, length, f)| Link {
            mass,
            inertia,
            length,
            centroid: f * length,
            lateral_centroid: 0.0,
        },
    )
}

/// Cholesky pivots of a symmetric matrix (row-major), or the index of the first
/// non-positive pivot.
fn cholesky_pivots(a: &[f64], n: usize) -> Result<Vec<f64>, usize> {
    let mut l = vec![0.0; n * n];
    let mut pivots = Vec::with_capacity(n);
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if d <= 0.0 {
            return Err(j);
        }
        let d = d.sqrt();
        pivots.push(d);
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    Ok(pivots)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: std::env::var("PROPTEST_CASES").map_or(64, |v| v.parse().expect("PROPTEST_CASES is a number of cases")), ..ProptestConfig::default() })]

    #[test]
    fn inertia_is_symmetric_positive_definite(
        links in prop::collection::vec(link(), 1..=6),
        q in prop::collection::vec(-3.2..3.2f64, 6),
    ) {
        let n = links.len();
        let chain = Chain::new(n).unwrap();
        let h = inertia_tensor(&chain);
        let b = chain.bindings(&links);
        let value = |s| b[&s];
        let num: Vec<f64> = h.iter().map(|e| e.eval(&q[..n], &value)).collect();
        for i in 0..n {
            for j in 0..n {
                // Symmetric exactly: the series of H_ij and H_ji are the same object.
                prop_assert_eq!(h[(i, j)].clone(), h[(j, i)].clone());
            }
        }
        prop_assert!(cholesky_pivots(&num, n).is_ok(), "H not positive definite: {:?}", num);
    }
}
