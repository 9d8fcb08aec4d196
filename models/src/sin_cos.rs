//! The joint-angle sine/cosine the generated code uses: one shared range reduction and
//! two minimax polynomials, no libm call, usable in `no_std`.
//!
//! Reduction: k = nearest integer to x·2/π (by the 1.5·2⁵² rounding trick, valid for
//! |x| < 2⁵¹), r = x − k·π/2 in two Cody–Waite parts (the first, 33 bits, makes
//! k·PIO2_HI exact for |k| < 2²⁰), so r ∈ [−π/4, π/4]. Kernels: fdlibm's
//! `__kernel_sin`/`__kernel_cos` coefficients (degree 13 / 14 minimax on [−π/4, π/4]).
//! One call evaluates every joint angle of a function, each polynomial by Estrin's scheme,
//! with the widest lanes the compile target has: four angles per AVX register where AVX is
//! enabled (a last group of two or three padded with zeros), else two per SSE2 register
//! (x86-64 baseline; a plain pair elsewhere), and a single last angle with its sine and
//! cosine polynomials as the two lanes of one register. Where the target has FMA each
//! multiply-add of the polynomials is fused (one rounding). Lane-wise IEEE arithmetic makes
//! every angle's result independent of how it was packed (tested bit for bit). When all the angles of a call lie within
//! ±π/4 (the usual case for a swimming tail) one branch skips the reduction, which
//! would give k = 0 and r = x exactly there: the fast path returns bit for bit what the
//! reduction path returns.
//! Accuracy (tested against the standard library): within 4·10⁻¹⁶ absolute for
//! |x| ≤ 10⁵ rad; joint angles of a physical chain are far inside that range.

/// Rust source of the `sin_cos` helper every generated module carries: the file
/// `sin_cos_impl.rs`, which this module also compiles (for [`sin_cos_into`] and the tests
/// below), so the emitted text is exactly the tested code.
pub const SOURCE: &str = include_str!("sin_cos_impl.rs");

include!("sin_cos_impl.rs");

/// Rust source of the eight-lane value type `F64x8` of the batched (`_x8`) generated
/// functions: one AVX-512 register, two AVX registers or a plain array, per target
/// (`cfg(target_feature)`), every operation lane-wise IEEE arithmetic. The file
/// `f64x8_impl.rs`, compiled by the tests below.
pub const F64X8_SOURCE: &str = include_str!("f64x8_impl.rs");

/// Rust source of `sin_cos_x8`, the batched form of the helper above (the same kernels on
/// [`F64X8_SOURCE`]'s lanes; emitted after both): the file `sin_cos_x8_impl.rs`, compiled
/// by the tests below.
pub const SIN_COS_X8_SOURCE: &str = include_str!("sin_cos_x8_impl.rs");

/// `sin[j] = sin x_j`, `cos[j] = cos x_j` for every angle of `x` (rad), four at a time
/// through the same kernels as the generated code (the same bits for every angle, however
/// many there are), for models whose joint count is known only at run time.
///
/// # Panics
///
/// If `sin` or `cos` is shorter than `x`.
#[track_caller]
#[inline]
pub fn sin_cos_into(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    assert!(
        sin.len() >= x.len() && cos.len() >= x.len(),
        "sin_cos_into: {} sines and {} cosines for {} angles",
        sin.len(),
        cos.len(),
        x.len()
    );
    let mut chunks = x.chunks_exact(4);
    let mut j = 0;
    for chunk in chunks.by_ref() {
        for [s, c] in sin_cos([chunk[0], chunk[1], chunk[2], chunk[3]]) {
            (sin[j], cos[j]) = (s, c);
            j += 1;
        }
    }
    // One batch for the one to three angles left, padded with zeros (cheaper than a
    // scalar call per angle).
    let rest = chunks.remainder();
    if !rest.is_empty() {
        let mut padded = [0.0; 4];
        padded[..rest.len()].copy_from_slice(rest);
        for [s, c] in sin_cos(padded).into_iter().take(rest.len()) {
            (sin[j], cos[j]) = (s, c);
            j += 1;
        }
    }
}

/// The batched helper, compiled beside the scalar one only for its tests (the generated
/// code is its only user).
#[cfg(test)]
mod x8 {
    use super::*;

    include!("f64x8_impl.rs");
    include!("sin_cos_x8_impl.rs");

    fn lanes(v: [f64; 8]) -> F64x8 {
        F64x8::load(&v)
    }

    /// Every lane of `sin_cos_x8` against the scalar `sin_cos` of that lane's angles.
    fn check<const M: usize>(states: [[f64; M]; 8]) {
        let x: [F64x8; M] = core::array::from_fn(|j| lanes(states.map(|s| s[j])));
        let got = sin_cos_x8(x);
        for (k, state) in states.iter().enumerate() {
            let want = sin_cos(*state);
            for j in 0..M {
                let [s, c] = got[j].map(|v| v.to_array()[k]);
                assert_eq!(
                    [s.to_bits(), c.to_bits()],
                    want[j].map(f64::to_bits),
                    "state {k}, angle {j}: {}",
                    state[j]
                );
            }
        }
    }

    #[test]
    fn every_lane_is_the_scalar_result_bit_for_bit() {
        // Small angles only (the batch's fast path), one lane beyond π/4 (the reduction for
        // the whole batch while most states would take the scalar fast path), and angles of
        // every quadrant with signed zeros and the π/4 edge.
        let q = core::f64::consts::FRAC_PI_4;
        let mut seed = 0x2545_F491_4F6C_DD1D_u64;
        let mut draw = |scale: f64| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            scale * ((seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0)
        };
        for _ in 0..200 {
            let small: [[f64; 3]; 8] = core::array::from_fn(|_| [0; 3].map(|_| draw(q)));
            check(small);
            let mut one_large = small;
            one_large[5][1] = draw(40.0);
            check(one_large);
            check::<7>(core::array::from_fn(|_| [0; 7].map(|_| draw(1e3))));
            check::<1>(core::array::from_fn(|_| [draw(7.0)]));
        }
        check([[0.0, -0.0, q, -q]; 8]);
        check([[q, 1.5 * q, -3.0 * q, 2.0 * q]; 8]);
    }

    #[test]
    fn the_lane_operations_are_the_scalar_ones() {
        let a = [1.5, -2.25, 0.1, 3.0, -0.0, 1e-300, 7.0, -1e300];
        let b = [0.75, 4.0, 0.3, -3.0, 2.0, 1e-10, 0.1, 1e-300];
        let c = [-1.0, 0.5, 1e-17, 9.0, 0.0, -1.0, 0.7, 2.0];
        let (x, y, z) = (lanes(a), lanes(b), lanes(c));
        let each = |v: F64x8, f: &dyn Fn(usize) -> f64| {
            let v = v.to_array();
            (0..8).for_each(|k| assert_eq!(v[k].to_bits(), f(k).to_bits(), "lane {k}"));
        };
        each(x + y, &|k| a[k] + b[k]);
        each(x - y, &|k| a[k] - b[k]);
        each(x * y, &|k| a[k] * b[k]);
        each(x / y, &|k| a[k] / b[k]);
        each(-x, &|k| -a[k]);
        each(F64x8::splat(0.3), &|_| 0.3);
        // The fused forms round as the scalar helpers do: once with FMA, twice without.
        let fused = cfg!(all(target_arch = "x86_64", target_feature = "fma"));
        let fma = |a: f64, b: f64, c: f64| {
            if fused {
                // Exact product and sum, one rounding: the standard library's fused form.
                a.mul_add(b, c)
            } else {
                a * b + c
            }
        };
        each(x.mul_add(y, z), &|k| fma(a[k], b[k], c[k]));
        each(x.mul_sub(y, z), &|k| fma(a[k], b[k], -c[k]));
        each(x.neg_mul_add(y, z), &|k| fma(-a[k], b[k], c[k]));
        assert!(lanes([0.5; 8]).all_within(0.5));
        let mut one_out = [0.1; 8];
        one_out[7] = -0.6;
        assert!(!lanes(one_out).all_within(0.5));
        one_out[7] = f64::NAN;
        assert!(!lanes(one_out).all_within(0.5));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn deviation(x: f64, s: f64, c: f64) -> f64 {
        (s - x.sin()).abs().max((c - x.cos()).abs())
    }

    #[test]
    fn matches_std_within_stated_bound() {
        let mut worst: f64 = 0.0;
        // Reduction path (|x| up to 1e5).
        let mut x = -1.0e5;
        while x <= 1.0e5 {
            let [[s, c]] = sin_cos_reduced([x]);
            worst = worst.max(deviation(x, s, c));
            x += 0.37;
        }
        // Both paths of the array helper and both kernels (a pair of angles in two
        // lanes, an odd one with its sine and cosine as the lanes), dense near the
        // origin and the quadrant boundaries (|x| ≤ π/4 for all three: fast path).
        let mut x = -7.0;
        while x <= 7.0 {
            let angles = [x, -x, 0.5 * x];
            for (&a, [s, c]) in angles.iter().zip(sin_cos(angles)) {
                worst = worst.max(deviation(a, s, c));
            }
            x += 1.0e-4;
        }
        // PIO2_LO carries the next 53 bits of π/2, so the reduction residual is
        // |k|·|π/2 − HI − LO| ≲ 6.4e4 · 2e-21 ≈ 1e-16 at |x| = 1e5, plus about 2 ulp
        // (≤ 2.2e-16 for |sin|, |cos| ≤ 1) of kernel rounding: hence 4e-16.
        assert!(worst <= 4.0e-16, "worst deviation {worst:e}");
    }

    #[test]
    fn fast_path_is_the_reduction_with_k_zero() {
        // Up to π/4 the reduction gives k = 0 and r = x exactly, so skipping it must not
        // change a bit; sampled densely, including both ends and signed zeros.
        let q = core::f64::consts::FRAC_PI_4;
        let mut xs = vec![0.0, -0.0, q, -q, f64::MIN_POSITIVE, 1e-300];
        let mut x = -q;
        while x <= q {
            xs.push(x);
            x += 1.0e-5;
        }
        for x in xs {
            let [[s, c]] = sin_cos([x]);
            let [[rs, rc]] = sin_cos_reduced([x]);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (rs.to_bits(), rc.to_bits()),
                "x = {x:e}"
            );
        }
    }

    #[test]
    fn array_lanes_are_independent_of_their_neighbours() {
        // A call with one angle beyond π/4 takes the reduction path for all of them:
        // every lane must still equal the single-angle result.
        let angles = [0.3, -0.7, 2.5, 0.05, -4.0, 0.78, 1e3];
        let all = sin_cos(angles);
        for (j, &x) in angles.iter().enumerate() {
            let [[s, c]] = sin_cos([x]);
            assert_eq!(all[j].map(f64::to_bits), [s.to_bits(), c.to_bits()]);
        }
        let small = [0.3, -0.7, 0.05, 0.78];
        let all = sin_cos(small);
        for (j, &x) in small.iter().enumerate() {
            assert_eq!(
                all[j].map(f64::to_bits),
                sin_cos_reduced([x])[0].map(f64::to_bits)
            );
        }
        assert!(sin_cos::<0>([]).is_empty());
    }

    #[test]
    fn the_slice_form_matches_the_array_form_bit_for_bit() {
        let angles: Vec<f64> = (0..11).map(|j| 1.7 * ((j as f64) * 0.9).sin()).collect();
        let (mut sin, mut cos) = (vec![0.0; angles.len()], vec![0.0; angles.len()]);
        sin_cos_into(&angles, &mut sin, &mut cos);
        for (j, &x) in angles.iter().enumerate() {
            let [[s, c]] = sin_cos([x]);
            assert_eq!(
                [sin[j].to_bits(), cos[j].to_bits()],
                [s.to_bits(), c.to_bits()]
            );
        }
    }

    #[test]
    fn every_packing_gives_the_same_bits() {
        // Two per F2 with an odd one in `kernel_one`, and (where AVX is enabled) four per
        // F4 with zero padding: lane-wise the same operations, so the same bits, for
        // every count of angles a chain of up to 17 links asks for.
        let angles: Vec<f64> = (0..16).map(|j| 0.77 * ((j as f64) * 1.3).sin()).collect();
        fn check<const M: usize>(angles: &[f64]) {
            let r: [f64; M] = core::array::from_fn(|j| angles[j]);
            let two = sin_cos_by_two(r);
            for j in 0..M {
                let [single] = sin_cos_by_two([r[j]]);
                assert_eq!(
                    two[j].map(f64::to_bits),
                    single.map(f64::to_bits),
                    "M = {M}, j = {j}"
                );
            }
            #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
            {
                let four = sin_cos_by_four(r);
                for j in 0..M {
                    assert_eq!(
                        four[j].map(f64::to_bits),
                        two[j].map(f64::to_bits),
                        "M = {M}, j = {j}"
                    );
                }
            }
            assert_eq!(
                sin_cos_kernels(r).map(|v| v.map(f64::to_bits)),
                two.map(|v| v.map(f64::to_bits))
            );
        }
        check::<1>(&angles);
        check::<2>(&angles);
        check::<3>(&angles);
        check::<4>(&angles);
        check::<5>(&angles);
        check::<7>(&angles);
        check::<8>(&angles);
        check::<15>(&angles);
        check::<16>(&angles);
    }
}
