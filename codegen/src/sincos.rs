//! The joint-angle sine/cosine the generated code uses: one shared range reduction and
//! two minimax polynomials, no libm call, usable in `no_std`.
//!
//! Reduction: k = nearest integer to x·2/π (by the 1.5·2⁵² rounding trick, valid for
//! |x| < 2⁵¹), r = x − k·π/2 in two Cody–Waite parts (the first, 33 bits, makes
//! k·PIO2_HI exact for |k| < 2²⁰), so r ∈ [−π/4, π/4]. Kernels: fdlibm's
//! `__kernel_sin`/`__kernel_cos` coefficients (degree 13 / 14 minimax on [−π/4, π/4]).
//! Accuracy (tested against the standard library): within 4·10⁻¹⁶ absolute for
//! |x| ≤ 10⁵ rad; joint angles of a physical chain are far inside that range.

/// Rust source of the emitted `sin_cos` helper.
pub const SOURCE: &str = r#"
/// sin(x) and cos(x) with one shared range reduction (fdlibm kernels; see the header).
#[inline(always)]
// `PIO2_HI` is deliberately π/2 truncated to 33 bits (Cody–Waite), not an approximation
// of the constant, and the fdlibm coefficients are quoted to their published digits.
#[allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]
fn sin_cos(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_HI: f64 = 1.57079632673412561417e+00;
    const PIO2_LO: f64 = 6.07710050650619224932e-11;
    const ROUND: f64 = 6755399441055744.0;
    const S1: f64 = -1.66666666666666324348e-01;
    const S2: f64 = 8.33333333332248946124e-03;
    const S3: f64 = -1.98412698298579493134e-04;
    const S4: f64 = 2.75573137070700676789e-06;
    const S5: f64 = -2.50507602534068634195e-08;
    const S6: f64 = 1.58969099521155010221e-10;
    const C1: f64 = 4.16666666666666019037e-02;
    const C2: f64 = -1.38888888888741095749e-03;
    const C3: f64 = 2.48015872894767294178e-05;
    const C4: f64 = -2.75573143513906633035e-07;
    const C5: f64 = 2.08757232129817482790e-09;
    const C6: f64 = -1.13596475577881948265e-11;
    let k = (x * FRAC_2_PI + ROUND) - ROUND;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}
"#;

#[cfg(test)]
mod tests {
    // The same source, compiled here so it can be tested against the standard library.
    include!(concat!(env!("CARGO_MANIFEST_DIR"), "/src/sincos_impl.rs"));

    #[test]
    fn matches_std_within_stated_bound() {
        let mut worst: f64 = 0.0;
        let mut x = -1.0e5;
        while x <= 1.0e5 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 0.37;
        }
        let mut x = -7.0;
        while x <= 7.0 {
            let (s, c) = sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 1.0e-4;
        }
        // PIO2_LO carries the next 53 bits of π/2, so the reduction residual is
        // |k|·|π/2 − HI − LO| ≲ 6.4e4 · 2e-21 ≈ 1e-16 at |x| = 1e5, plus about 2 ulp
        // (≤ 2.2e-16 for |sin|, |cos| ≤ 1) of kernel rounding: hence 4e-16.
        assert!(worst <= 4.0e-16, "worst deviation {worst:e}");
    }

    #[test]
    fn source_constant_is_the_tested_code() {
        let tested = include_str!("sincos_impl.rs");
        assert_eq!(tested.trim(), super::SOURCE.trim());
    }
}
