//! Gauss–Legendre quadrature nodes and weights.

/// Nodes and weights of the `n`-point Gauss–Legendre rule on `[−1, 1]`, exact for polynomials
/// of degree `2n − 1`. Nodes are the roots of the Legendre polynomial `P_n`, found by Newton's
/// method from Tricomi's approximation `cos(π(i − ¼)/(n + ½))`; weights are
/// `2 / ((1 − x²) P_n'(x)²)`. Accurate to a few ulps for `n ≤ 64`.
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut rule = Vec::with_capacity(n);
    for i in 1..=n {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (n as f64 + 0.5)).cos();
        let mut derivative = 0.0;
        for _ in 0..100 {
            let (p, dp) = legendre(n, x);
            derivative = dp;
            let step = p / dp;
            x -= step;
            if step.abs() <= 4.0 * f64::EPSILON {
                derivative = legendre(n, x).1;
                break;
            }
        }
        rule.push((x, 2.0 / ((1.0 - x * x) * derivative * derivative)));
    }
    rule.reverse();
    rule
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let n = n as f64;
    (p1, n * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_integrate_polynomials_of_degree_2n_minus_1_exactly() {
        // ∫_{-1}^{1} x^d dx = 2/(d+1) for even d, 0 for odd d. The sum of n terms of size ≤ 2
        // carries a rounding error of a few n·ε.
        for n in [1, 2, 3, 5, 8, 16, 33] {
            let rule = gauss_legendre(n);
            assert_eq!(rule.len(), n);
            assert!(rule.windows(2).all(|w| w[0].0 < w[1].0));
            for d in 0..2 * n {
                let exact = if d % 2 == 0 {
                    2.0 / (d as f64 + 1.0)
                } else {
                    0.0
                };
                let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(d as i32)).sum();
                assert!((sum - exact).abs() < 1e-14 * n as f64, "n={n} d={d}: {sum}");
            }
            // Degree 2n is not integrated exactly (the rule has exactly that order); the error
            // 2^(2n+1)(n!)⁴/((2n+1)((2n)!)²) is 4.5e-5 at n = 8 and below rounding beyond ~20.
            if n <= 8 {
                let d = 2 * n;
                let sum: f64 = rule.iter().map(|&(x, w)| w * x.powi(d as i32)).sum();
                assert!((sum - 2.0 / (d as f64 + 1.0)).abs() > 1e-10);
            }
        }
    }
}
