//! Real discrete Fourier transform of one period of samples.

use std::f64::consts::TAU;

/// Cosine and sine of `2π r / m` for `r = 0..m`, computed directly (not by recurrence) so every
/// entry is correctly rounded to within an ulp or two.
pub(crate) struct Twiddles {
    cos: Vec<f64>,
    sin: Vec<f64>,
}

impl Twiddles {
    pub(crate) fn new(m: usize) -> Self {
        let (sin, cos) = (0..m)
            .map(|r| (TAU * r as f64 / m as f64).sin_cos())
            .unzip();
        Self { cos, sin }
    }
}

/// Real Fourier coefficients of `m` equally spaced samples `v_j = v(jT/m)`, `m` even:
/// `v(t) ≈ A_0 + Σ_(n=1)^(m/2) [A_n cos(nωt) + B_n sin(nωt)]`. Returns `(A, B)` with
/// `m/2 + 1` entries each (`B_0 = B_(m/2) = 0`; the Nyquist term carries half weight so that
/// the trigonometric interpolant reproduces the samples).
///
/// The coefficients are those of the true series up to aliasing:
/// `A_n(DFT) = A_n + Σ_(l≥1) (A_(lm+n) + A_(lm−n))`, and similarly for `B_n` with signs.
pub(crate) fn real_dft(samples: &[f64], twiddles: &Twiddles) -> (Vec<f64>, Vec<f64>) {
    let m = samples.len();
    let half = m / 2;
    let mut a = vec![0.0; half + 1];
    let mut b = vec![0.0; half + 1];
    for n in 0..=half {
        let (mut sa, mut sb) = (0.0, 0.0);
        for (j, &v) in samples.iter().enumerate() {
            let r = (n * j) % m;
            sa += v * twiddles.cos[r];
            sb += v * twiddles.sin[r];
        }
        let scale = if n == 0 || n == half { 1.0 } else { 2.0 } / m as f64;
        a[n] = sa * scale;
        b[n] = if n == 0 || n == half { 0.0 } else { sb * scale };
    }
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn recovers_a_trigonometric_polynomial() {
        // v(φ) = 0.3 + 0.5 cos φ − 0.2 sin 3φ + 0.01 cos 7φ, sampled at m = 16 points, is
        // band-limited below m/2 and must be recovered to rounding (1e-16 per term, m terms).
        let m = 16;
        let tw = Twiddles::new(m);
        let v: Vec<f64> = (0..m)
            .map(|j| {
                let p = TAU * j as f64 / m as f64;
                0.3 + 0.5 * p.cos() - 0.2 * (3.0 * p).sin() + 0.01 * (7.0 * p).cos()
            })
            .collect();
        let (a, b) = real_dft(&v, &tw);
        let mut expect_a = [0.0; 9];
        let mut expect_b = [0.0; 9];
        expect_a[0] = 0.3;
        expect_a[1] = 0.5;
        expect_b[3] = -0.2;
        expect_a[7] = 0.01;
        for n in 0..=8 {
            assert!((a[n] - expect_a[n]).abs() < 1e-15, "A{n} = {}", a[n]);
            assert!((b[n] - expect_b[n]).abs() < 1e-15, "B{n} = {}", b[n]);
        }
    }
}
