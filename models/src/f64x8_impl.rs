/// Eight `f64` lanes, one per state of a batch: the value type of the `_x8` functions. One
/// AVX-512 register where the target has AVX-512F, two AVX registers where it has AVX, a
/// plain array elsewhere; every operation is lane-wise IEEE arithmetic, the same on all three,
/// so lane k of a result is bit for bit what the scalar code computes for state k.
#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
#[derive(Clone, Copy)]
#[repr(align(64))]
struct F64x8(core::arch::x86_64::__m512d);

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl F64x8 {
    /// The eight lanes of `a`.
    #[inline(always)]
    fn load(a: &[f64; 8]) -> F64x8 {
        // SAFETY: AVX-512F is enabled (the `cfg` above), so the intrinsic is available; `a`
        // holds the eight doubles read (no alignment is required).
        F64x8(unsafe { core::arch::x86_64::_mm512_loadu_pd(a.as_ptr()) })
    }
    /// The lanes as an array.
    #[inline(always)]
    fn to_array(self) -> [f64; 8] {
        let mut out = [0.0; 8];
        // SAFETY: as in `load`; `out` has room for the eight doubles stored.
        unsafe { core::arch::x86_64::_mm512_storeu_pd(out.as_mut_ptr(), self.0) };
        out
    }
    /// Every lane `v`.
    #[inline(always)]
    fn splat(v: f64) -> F64x8 {
        // SAFETY: as in `load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_set1_pd(v) })
    }
    /// `self · b + c`, one rounding (AVX-512F implies FMA, as the scalar `mul_add` uses).
    #[inline(always)]
    fn mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: as in `load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_fmadd_pd(self.0, b.0, c.0) })
    }
    /// `self · b − c`, one rounding.
    #[inline(always)]
    fn mul_sub(self, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: as in `load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_fmsub_pd(self.0, b.0, c.0) })
    }
    /// `c − self · b`, one rounding.
    #[inline(always)]
    fn neg_mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        // SAFETY: as in `load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_fnmadd_pd(self.0, b.0, c.0) })
    }
    /// Whether |x| ≤ `bound` in every lane (false where a lane is NaN).
    #[inline(always)]
    fn all_within(self, bound: f64) -> bool {
        use core::arch::x86_64::{_CMP_LE_OQ, _mm512_abs_pd, _mm512_cmp_pd_mask, _mm512_set1_pd};
        // SAFETY: as in `load`.
        let mask = unsafe {
            _mm512_cmp_pd_mask::<_CMP_LE_OQ>(_mm512_abs_pd(self.0), _mm512_set1_pd(bound))
        };
        mask == 0xFF
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl core::ops::Add for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn add(self, o: F64x8) -> F64x8 {
        // SAFETY: as in `F64x8::load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_add_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl core::ops::Sub for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn sub(self, o: F64x8) -> F64x8 {
        // SAFETY: as in `F64x8::load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_sub_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl core::ops::Mul for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn mul(self, o: F64x8) -> F64x8 {
        // SAFETY: as in `F64x8::load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_mul_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl core::ops::Div for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn div(self, o: F64x8) -> F64x8 {
        // SAFETY: as in `F64x8::load`.
        F64x8(unsafe { core::arch::x86_64::_mm512_div_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
impl core::ops::Neg for F64x8 {
    type Output = F64x8;
    /// The sign bit flipped in every lane, as scalar negation does.
    #[inline(always)]
    fn neg(self) -> F64x8 {
        use core::arch::x86_64::{
            _mm512_castpd_si512, _mm512_castsi512_pd, _mm512_set1_pd, _mm512_xor_si512,
        };
        // SAFETY: as in `F64x8::load` (the floating-point XOR is AVX-512DQ, the integer one
        // AVX-512F).
        F64x8(unsafe {
            _mm512_castsi512_pd(_mm512_xor_si512(
                _mm512_castpd_si512(self.0),
                _mm512_castpd_si512(_mm512_set1_pd(-0.0)),
            ))
        })
    }
}

/// Eight `f64` lanes in two AVX registers (low four, high four): see the AVX-512 form.
#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
#[derive(Clone, Copy)]
#[repr(align(64))]
struct F64x8([core::arch::x86_64::__m256d; 2]);

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl F64x8 {
    /// The eight lanes of `a`.
    #[inline(always)]
    fn load(a: &[f64; 8]) -> F64x8 {
        use core::arch::x86_64::_mm256_loadu_pd;
        // SAFETY: AVX is enabled (the `cfg` above), so the intrinsic is available; `a` holds
        // the eight doubles read, four from its start and four from its middle (no alignment
        // is required).
        unsafe { F64x8([_mm256_loadu_pd(a.as_ptr()), _mm256_loadu_pd(a.as_ptr().add(4))]) }
    }
    /// The lanes as an array.
    #[inline(always)]
    fn to_array(self) -> [f64; 8] {
        use core::arch::x86_64::_mm256_storeu_pd;
        let mut out = [0.0; 8];
        // SAFETY: as in `load`; `out` has room for the eight doubles stored.
        unsafe {
            _mm256_storeu_pd(out.as_mut_ptr(), self.0[0]);
            _mm256_storeu_pd(out.as_mut_ptr().add(4), self.0[1]);
        }
        out
    }
    /// Every lane `v`.
    #[inline(always)]
    fn splat(v: f64) -> F64x8 {
        // SAFETY: as in `load`.
        let half = unsafe { core::arch::x86_64::_mm256_set1_pd(v) };
        F64x8([half, half])
    }
    /// `self · b + c`: one rounding where the target has FMA (as the scalar `mul_add`), a
    /// multiplication then an addition elsewhere.
    #[inline(always)]
    fn mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        #[cfg(target_feature = "fma")]
        {
            use core::arch::x86_64::_mm256_fmadd_pd;
            // SAFETY: FMA is enabled (the `cfg` above).
            unsafe {
                F64x8([
                    _mm256_fmadd_pd(self.0[0], b.0[0], c.0[0]),
                    _mm256_fmadd_pd(self.0[1], b.0[1], c.0[1]),
                ])
            }
        }
        #[cfg(not(target_feature = "fma"))]
        {
            self * b + c
        }
    }
    /// `self · b − c`, fused where the target has FMA (see `mul_add`).
    #[inline(always)]
    fn mul_sub(self, b: F64x8, c: F64x8) -> F64x8 {
        #[cfg(target_feature = "fma")]
        {
            use core::arch::x86_64::_mm256_fmsub_pd;
            // SAFETY: as in `mul_add`.
            unsafe {
                F64x8([
                    _mm256_fmsub_pd(self.0[0], b.0[0], c.0[0]),
                    _mm256_fmsub_pd(self.0[1], b.0[1], c.0[1]),
                ])
            }
        }
        #[cfg(not(target_feature = "fma"))]
        {
            self * b - c
        }
    }
    /// `c − self · b`, fused where the target has FMA (see `mul_add`).
    #[inline(always)]
    fn neg_mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        #[cfg(target_feature = "fma")]
        {
            use core::arch::x86_64::_mm256_fnmadd_pd;
            // SAFETY: as in `mul_add`.
            unsafe {
                F64x8([
                    _mm256_fnmadd_pd(self.0[0], b.0[0], c.0[0]),
                    _mm256_fnmadd_pd(self.0[1], b.0[1], c.0[1]),
                ])
            }
        }
        #[cfg(not(target_feature = "fma"))]
        {
            c - self * b
        }
    }
    /// Whether |x| ≤ `bound` in every lane (false where a lane is NaN).
    #[inline(always)]
    fn all_within(self, bound: f64) -> bool {
        use core::arch::x86_64::{
            _CMP_LE_OQ, _mm256_and_pd, _mm256_andnot_pd, _mm256_cmp_pd, _mm256_movemask_pd,
            _mm256_set1_pd,
        };
        // SAFETY: as in `load`.
        unsafe {
            let (sign, bound) = (_mm256_set1_pd(-0.0), _mm256_set1_pd(bound));
            let within = |x| _mm256_cmp_pd::<_CMP_LE_OQ>(_mm256_andnot_pd(sign, x), bound);
            _mm256_movemask_pd(_mm256_and_pd(within(self.0[0]), within(self.0[1]))) == 0xF
        }
    }
}

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl core::ops::Add for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn add(self, o: F64x8) -> F64x8 {
        use core::arch::x86_64::_mm256_add_pd;
        // SAFETY: as in `F64x8::load`.
        unsafe { F64x8([_mm256_add_pd(self.0[0], o.0[0]), _mm256_add_pd(self.0[1], o.0[1])]) }
    }
}

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl core::ops::Sub for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn sub(self, o: F64x8) -> F64x8 {
        use core::arch::x86_64::_mm256_sub_pd;
        // SAFETY: as in `F64x8::load`.
        unsafe { F64x8([_mm256_sub_pd(self.0[0], o.0[0]), _mm256_sub_pd(self.0[1], o.0[1])]) }
    }
}

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl core::ops::Mul for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn mul(self, o: F64x8) -> F64x8 {
        use core::arch::x86_64::_mm256_mul_pd;
        // SAFETY: as in `F64x8::load`.
        unsafe { F64x8([_mm256_mul_pd(self.0[0], o.0[0]), _mm256_mul_pd(self.0[1], o.0[1])]) }
    }
}

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl core::ops::Div for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn div(self, o: F64x8) -> F64x8 {
        use core::arch::x86_64::_mm256_div_pd;
        // SAFETY: as in `F64x8::load`.
        unsafe { F64x8([_mm256_div_pd(self.0[0], o.0[0]), _mm256_div_pd(self.0[1], o.0[1])]) }
    }
}

#[cfg(all(
    target_arch = "x86_64",
    target_feature = "avx",
    not(target_feature = "avx512f")
))]
impl core::ops::Neg for F64x8 {
    type Output = F64x8;
    /// The sign bit flipped in every lane, as scalar negation does.
    #[inline(always)]
    fn neg(self) -> F64x8 {
        use core::arch::x86_64::{_mm256_set1_pd, _mm256_xor_pd};
        // SAFETY: as in `F64x8::load`.
        unsafe {
            let sign = _mm256_set1_pd(-0.0);
            F64x8([_mm256_xor_pd(self.0[0], sign), _mm256_xor_pd(self.0[1], sign)])
        }
    }
}

/// Eight `f64` lanes as a plain array (targets without AVX; the compiler vectorizes the
/// lane loops with what the target has): see the AVX-512 form.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
#[derive(Clone, Copy)]
#[repr(align(64))]
struct F64x8([f64; 8]);

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl F64x8 {
    /// The eight lanes of `a`.
    #[inline(always)]
    fn load(a: &[f64; 8]) -> F64x8 {
        F64x8(*a)
    }
    /// The lanes as an array.
    #[inline(always)]
    fn to_array(self) -> [f64; 8] {
        self.0
    }
    /// Every lane `v`.
    #[inline(always)]
    fn splat(v: f64) -> F64x8 {
        F64x8([v; 8])
    }
    /// `f` lane by lane.
    #[inline(always)]
    fn lanewise(self, o: F64x8, f: impl Fn(f64, f64) -> f64) -> F64x8 {
        F64x8(core::array::from_fn(|k| f(self.0[k], o.0[k])))
    }
    /// `self · b + c`: a multiplication then an addition, as the scalar `mul_add` without
    /// FMA (x86-64 has FMA only with AVX, and the scalar helper fuses only on x86-64).
    #[inline(always)]
    fn mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        self * b + c
    }
    /// `self · b − c` (see `mul_add`).
    #[inline(always)]
    fn mul_sub(self, b: F64x8, c: F64x8) -> F64x8 {
        self * b - c
    }
    /// `c − self · b` (see `mul_add`).
    #[inline(always)]
    fn neg_mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        c - self * b
    }
    /// Whether |x| ≤ `bound` in every lane (false where a lane is NaN).
    #[inline(always)]
    fn all_within(self, bound: f64) -> bool {
        self.0.iter().all(|x| x.abs() <= bound)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl core::ops::Add for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn add(self, o: F64x8) -> F64x8 {
        self.lanewise(o, |a, b| a + b)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl core::ops::Sub for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn sub(self, o: F64x8) -> F64x8 {
        self.lanewise(o, |a, b| a - b)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl core::ops::Mul for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn mul(self, o: F64x8) -> F64x8 {
        self.lanewise(o, |a, b| a * b)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl core::ops::Div for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn div(self, o: F64x8) -> F64x8 {
        self.lanewise(o, |a, b| a / b)
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
impl core::ops::Neg for F64x8 {
    type Output = F64x8;
    #[inline(always)]
    fn neg(self) -> F64x8 {
        F64x8(self.0.map(|a| -a))
    }
}
