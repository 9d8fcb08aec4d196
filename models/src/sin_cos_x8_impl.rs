/// The sine/cosine kernels of [`sin_cos`] on eight lanes at once.
impl Lanes for F64x8 {
    #[inline(always)]
    fn splat(v: f64) -> F64x8 {
        // The inherent `F64x8::splat` (inherent functions take precedence).
        F64x8::splat(v)
    }
    #[inline(always)]
    fn mul_add(self, b: F64x8, c: F64x8) -> F64x8 {
        // The inherent one: fused exactly where the scalar kernels fuse.
        F64x8::mul_add(self, b, c)
    }
}

/// Sines and cosines of eight states' joint angles at once, `[sin x_j, cos x_j]` lane by
/// lane: lane k is bit for bit what [`sin_cos`] gives for state k's angles.
///
/// The scalar fast path is kept, decided for the whole batch: when every lane of every angle
/// lies within ±π/4 the kernels run on the lanes directly (there the reduction gives k = 0
/// and r = x exactly, so the bits are those of either scalar path). Otherwise each angle's
/// eight lanes go through the scalar reduction path itself, four at a time, so the result is
/// again the scalar one; that path is not vectorized across the batch (a swimming tail's
/// joint angles rarely leave ±π/4).
#[inline(always)]
fn sin_cos_x8<const M: usize>(x: [F64x8; M]) -> [[F64x8; 2]; M] {
    let mut small = true;
    for v in x {
        small &= v.all_within(core::f64::consts::FRAC_PI_4);
    }
    if small {
        x.map(|v| {
            let (s, c) = kernel(v);
            [s, c]
        })
    } else {
        x.map(|v| {
            let pairs = sin_cos_reduced(v.to_array());
            [
                F64x8::load(&pairs.map(|[s, _]| s)),
                F64x8::load(&pairs.map(|[_, c]| c)),
            ]
        })
    }
}
