/// Sines and cosines of the joint angles `x`, all at once: `[sin x_j, cos x_j]` for each
/// angle (fdlibm kernels after a Cody–Waite reduction; see the header).
#[inline(always)]
fn sin_cos<const M: usize>(x: [f64; M]) -> [[f64; 2]; M] {
    // Joint angles mostly lie within ±π/4, where the reduction would give k = 0 and
    // r = x exactly: one predictable branch for all of them skips it, bit for bit the
    // same result.
    let mut small = true;
    for v in x {
        small &= v.abs() <= core::f64::consts::FRAC_PI_4;
    }
    if small {
        sin_cos_kernels(x)
    } else {
        sin_cos_reduced(x)
    }
}

/// sin and cos of any |x| < 2⁵¹: r = x − k·π/2 with |r| ≤ π/4 (k = nearest integer
/// to 2x/π, π/2 in two Cody–Waite parts), the kernels on r, then the quadrant k mod 4.
#[inline(always)]
// `PIO2_HI` is deliberately π/2 truncated to 33 bits (Cody–Waite), not an approximation
// of the constant.
#[allow(clippy::approx_constant, clippy::excessive_precision)]
fn sin_cos_reduced<const M: usize>(x: [f64; M]) -> [[f64; 2]; M] {
    const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_HI: f64 = 1.57079632673412561417e+00;
    const PIO2_LO: f64 = 6.07710050650619224932e-11;
    const ROUND: f64 = 6755399441055744.0;
    let mut r = [0.0; M];
    let mut quadrant = [0; M];
    for j in 0..M {
        let k = (x[j] * FRAC_2_PI + ROUND) - ROUND;
        r[j] = (x[j] - k * PIO2_HI) - k * PIO2_LO;
        quadrant[j] = (k as i64) & 3;
    }
    let mut out = sin_cos_kernels(r);
    for j in 0..M {
        let [s, c] = out[j];
        out[j] = match quadrant[j] {
            0 => [s, c],
            1 => [c, -s],
            2 => [-s, -c],
            _ => [-c, s],
        };
    }
    out
}

/// `[sin r_j, cos r_j]` for |r_j| ≤ π/4, with the widest lanes the target has: four
/// angles per AVX register where AVX is enabled, else two per [`F2`].
#[inline(always)]
fn sin_cos_kernels<const M: usize>(r: [f64; M]) -> [[f64; 2]; M] {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
    {
        sin_cos_by_four(r)
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx")))]
    {
        sin_cos_by_two(r)
    }
}

/// The kernels two angles at a time in the lanes of [`F2`], an odd last one with its sine
/// and cosine polynomials as the two lanes.
#[inline(always)]
#[allow(dead_code)] // Unused where AVX is enabled (its tests still call it).
fn sin_cos_by_two<const M: usize>(r: [f64; M]) -> [[f64; 2]; M] {
    let mut out = [[0.0; 2]; M];
    let mut j = 0;
    while j + 1 < M {
        let (s, c) = kernel(F2::new(r[j], r[j + 1]));
        out[j] = [s.lo(), c.lo()];
        out[j + 1] = [s.hi(), c.hi()];
        j += 2;
    }
    if j < M {
        out[j] = kernel_one(r[j]);
    }
    out
}

/// The kernels four angles at a time in the lanes of [`F4`]: a last group of three or
/// fewer is padded with zeros (one register still beats two), except that a single
/// angle takes [`kernel_one`].
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[inline(always)]
fn sin_cos_by_four<const M: usize>(r: [f64; M]) -> [[f64; 2]; M] {
    let mut out = [[0.0; 2]; M];
    let mut j = 0;
    while j + 1 < M {
        let lane = |l: usize| if j + l < M { r[j + l] } else { 0.0 };
        let (s, c) = kernel(F4::new([lane(0), lane(1), lane(2), lane(3)]));
        let (s, c) = (s.lanes(), c.lanes());
        for l in 0..4 {
            if j + l < M {
                out[j + l] = [s[l], c[l]];
            }
        }
        j += 4;
    }
    if j < M {
        out[j] = kernel_one(r[j]);
    }
    out
}

/// fdlibm's `__kernel_sin` and `__kernel_cos` minimax coefficients on [−π/4, π/4]:
/// sin r = r + r z (S1 + S2 z + … + S6 z⁵), cos r = 1 − z/2 + z² (C1 + C2 z + … + C6 z⁵)
/// with z = r², each pair `[S_i, C_i]`.
// The fdlibm coefficients are quoted to their published digits.
#[allow(clippy::excessive_precision, clippy::unreadable_literal)]
const SIN_COS_COEFFICIENTS: [[f64; 2]; 6] = [
    [-1.66666666666666324348e-01, 4.16666666666666019037e-02],
    [8.33333333332248946124e-03, -1.38888888888741095749e-03],
    [-1.98412698298579493134e-04, 2.48015872894767294178e-05],
    [2.75573137070700676789e-06, -2.75573143513906633035e-07],
    [-2.50507602534068634195e-08, 2.08757232129817482790e-09],
    [1.58969099521155010221e-10, -1.13596475577881948265e-11],
];

/// Lanes of `f64` operated on together, each lane an independent IEEE computation: what
/// the kernels need of [`F2`] and [`F4`].
trait Lanes:
    Copy + core::ops::Add<Output = Self> + core::ops::Mul<Output = Self>
{
    /// Every lane `v`.
    fn splat(v: f64) -> Self;
    /// `self · b + c` lane by lane: a multiplication then an addition, unless the type
    /// fuses them into one multiply-add (a single rounding) where the target has FMA.
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
}

/// A degree-5 polynomial in z by Estrin's scheme: three independent pairs, then z² and
/// z⁴ — half the dependency chain of Horner's rule.
#[inline(always)]
fn estrin<V: Lanes>(k: [V; 6], z: V, z2: V, z4: V) -> V {
    let low = z.mul_add(k[1], k[0]);
    let middle = z.mul_add(k[3], k[2]);
    let high = z.mul_add(k[5], k[4]);
    z4.mul_add(high, z2.mul_add(middle, low))
}

/// sin and cos of one angle per lane.
#[inline(always)]
fn kernel<V: Lanes>(r: V) -> (V, V) {
    let k = |i: usize| V::splat(SIN_COS_COEFFICIENTS[i / 2][i % 2]);
    let z = r * r;
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = estrin([k(0), k(2), k(4), k(6), k(8), k(10)], z, z2, z4);
    let pc = estrin([k(1), k(3), k(5), k(7), k(9), k(11)], z, z2, z4);
    let s = (r * z).mul_add(ps, r);
    let c = z2.mul_add(pc, V::splat(-0.5).mul_add(z, V::splat(1.0)));
    (s, c)
}

/// `[sin r, cos r]` of one angle, the two polynomials side by side: lane by lane the
/// same operations as [`kernel`], so the same bits.
#[inline(always)]
fn kernel_one(r: f64) -> [f64; 2] {
    let k = |i: usize| F2::new(SIN_COS_COEFFICIENTS[i][0], SIN_COS_COEFFICIENTS[i][1]);
    let z = F2::splat(r * r);
    let z2 = z * z;
    let z4 = z2 * z2;
    let p = estrin([k(0), k(1), k(2), k(3), k(4), k(5)], z, z2, z4);
    let one_minus_half_z = F2::splat(-0.5).mul_add(z, F2::splat(1.0)).lo();
    let v = F2::new(r * z.lo(), z2.lo()).mul_add(p, F2::new(r, one_minus_half_z));
    [v.lo(), v.hi()]
}

/// Two `f64` lanes operated on together: an SSE2 register on x86-64 (where SSE2 is part
/// of the baseline), a plain pair elsewhere. Both give the same IEEE results lane by
/// lane; only the instruction count differs.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
#[derive(Clone, Copy)]
struct F2(core::arch::x86_64::__m128d);

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl F2 {
    #[inline(always)]
    fn new(lo: f64, hi: f64) -> F2 {
        // SAFETY: SSE2 is enabled (the `cfg` above), so the intrinsic is available.
        F2(unsafe { core::arch::x86_64::_mm_set_pd(hi, lo) })
    }
    #[inline(always)]
    fn lo(self) -> f64 {
        // SAFETY: as in `new`.
        unsafe { core::arch::x86_64::_mm_cvtsd_f64(self.0) }
    }
    #[inline(always)]
    fn hi(self) -> f64 {
        // SAFETY: as in `new`.
        unsafe { core::arch::x86_64::_mm_cvtsd_f64(core::arch::x86_64::_mm_unpackhi_pd(self.0, self.0)) }
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl Lanes for F2 {
    #[inline(always)]
    fn splat(v: f64) -> F2 {
        // SAFETY: as in `F2::new`.
        F2(unsafe { core::arch::x86_64::_mm_set1_pd(v) })
    }
    #[cfg(target_feature = "fma")]
    #[inline(always)]
    fn mul_add(self, b: F2, c: F2) -> F2 {
        // SAFETY: FMA is enabled (the `cfg` above).
        F2(unsafe { core::arch::x86_64::_mm_fmadd_pd(self.0, b.0, c.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl core::ops::Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        // SAFETY: as in `F2::new`.
        F2(unsafe { core::arch::x86_64::_mm_add_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
impl core::ops::Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        // SAFETY: as in `F2::new`.
        F2(unsafe { core::arch::x86_64::_mm_mul_pd(self.0, o.0) })
    }
}

/// Two `f64` lanes operated on together (portable form; see the x86-64 one).
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
#[derive(Clone, Copy)]
struct F2([f64; 2]);

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl F2 {
    #[inline(always)]
    fn new(lo: f64, hi: f64) -> F2 {
        F2([lo, hi])
    }
    #[inline(always)]
    fn lo(self) -> f64 {
        self.0[0]
    }
    #[inline(always)]
    fn hi(self) -> f64 {
        self.0[1]
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl Lanes for F2 {
    #[inline(always)]
    fn splat(v: f64) -> F2 {
        F2([v, v])
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl core::ops::Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
impl core::ops::Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
}

/// Four `f64` lanes in one AVX register (x86-64 with AVX enabled at compile time, e.g. by
/// `-C target-cpu=native`): the same IEEE results lane by lane as [`F2`].
#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
#[derive(Clone, Copy)]
struct F4(core::arch::x86_64::__m256d);

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
impl F4 {
    #[inline(always)]
    fn new(v: [f64; 4]) -> F4 {
        // SAFETY: AVX is enabled (the `cfg` above), so the intrinsic is available.
        F4(unsafe { core::arch::x86_64::_mm256_set_pd(v[3], v[2], v[1], v[0]) })
    }
    #[inline(always)]
    fn lanes(self) -> [f64; 4] {
        let mut out = [0.0; 4];
        // SAFETY: as in `new`; `out` has room for the four unaligned doubles stored.
        unsafe { core::arch::x86_64::_mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        out
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
impl Lanes for F4 {
    #[inline(always)]
    fn splat(v: f64) -> F4 {
        // SAFETY: as in `F4::new`.
        F4(unsafe { core::arch::x86_64::_mm256_set1_pd(v) })
    }
    #[cfg(target_feature = "fma")]
    #[inline(always)]
    fn mul_add(self, b: F4, c: F4) -> F4 {
        // SAFETY: FMA is enabled (the `cfg` above).
        F4(unsafe { core::arch::x86_64::_mm256_fmadd_pd(self.0, b.0, c.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
impl core::ops::Add for F4 {
    type Output = F4;
    #[inline(always)]
    fn add(self, o: F4) -> F4 {
        // SAFETY: as in `F4::new`.
        F4(unsafe { core::arch::x86_64::_mm256_add_pd(self.0, o.0) })
    }
}

#[cfg(all(target_arch = "x86_64", target_feature = "avx"))]
impl core::ops::Mul for F4 {
    type Output = F4;
    #[inline(always)]
    fn mul(self, o: F4) -> F4 {
        // SAFETY: as in `F4::new`.
        F4(unsafe { core::arch::x86_64::_mm256_mul_pd(self.0, o.0) })
    }
}
