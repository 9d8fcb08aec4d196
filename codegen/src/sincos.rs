//! The joint-angle sine/cosine the generated code uses: one shared range reduction and
//! two minimax polynomials, no libm call, usable in `no_std`.
//!
//! Reduction: k = nearest integer to x·2/π (by the 1.5·2⁵² rounding trick, valid for
//! |x| < 2⁵¹), r = x − k·π/2 in two Cody–Waite parts (the first, 33 bits, makes
//! k·PIO2_HI exact for |k| < 2²⁰), so r ∈ [−π/4, π/4]. Kernels: fdlibm's
//! `__kernel_sin`/`__kernel_cos` coefficients (degree 13 / 14 minimax on [−π/4, π/4]).
//! Accuracy (tested against the standard library): within 4·10⁻¹⁶ absolute for
//! |x| ≤ 10⁵ rad; joint angles of a physical chain are far inside that range.

/// Rust source of the emitted `sin_cos` helper: the file `sincos_impl.rs`, which the
/// tests below also compile, so the emitted text is exactly the tested code.
pub const SOURCE: &str = include_str!("sincos_impl.rs");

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
}
