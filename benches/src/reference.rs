//! The field's reference for H + c: SymPy-generated C, measured in the same run.
//!
//! The performance bar of the generated code is stated against "SymPy-generated C with
//! common subexpressions, -O3 -march=native". `reference/sympy_vcuuv.py` writes that C for
//! the VCUUV from docs/model.md §4 with SymPy alone (trigsimp per entry, one `cse` over all
//! twenty outputs, `ccode`), `build.rs` compiles it with those flags, and this module calls
//! it, so the ratio in the performance table is between two numbers from one run on one
//! machine rather than against a figure quoted from elsewhere.

unsafe extern "C" {
    /// `h` receives H(q) row-major (16 values, kg·m²), `c` receives c(q, q̇) (4 values, N·m).
    fn sympy_vcuuv_inertia_and_coriolis(q: *const f64, qd: *const f64, h: *mut f64, c: *mut f64);
}

/// H(q) (kg·m², `m[i][j]` row i, column j) and c(q, q̇) (N·m) of the VCUUV from the
/// SymPy-generated C; `q` are the relative joint angles (rad), `qd` their rates (rad/s).
#[must_use]
pub fn sympy_inertia_and_coriolis(q: &[f64; 4], qd: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
    let mut h = [[0.0; 4]; 4];
    let mut c = [0.0; 4];
    // SAFETY: the C function reads four doubles from each of `q` and `qd` and writes
    // sixteen to `h` (a contiguous [[f64; 4]; 4]) and four to `c`; it keeps no pointer.
    unsafe {
        sympy_vcuuv_inertia_and_coriolis(
            q.as_ptr(),
            qd.as_ptr(),
            h.as_mut_ptr().cast::<f64>(),
            c.as_mut_ptr(),
        );
    }
    (h, c)
}
