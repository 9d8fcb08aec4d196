//! The field's reference for H + c: SymPy-generated C, measured in the same run.
//!
//! The performance bar of the generated code is stated against "SymPy-generated C with
//! common subexpressions, -O3 -march=native". `reference/sympy_vcuuv.py` writes that C for
//! the VCUUV with SymPy alone, in two forms, `build.rs` compiles both with those flags, and
//! this module calls them, so the ratios in the performance table are between numbers from
//! one run on one machine rather than against a figure quoted from elsewhere:
//!
//! - [`SympyForm::Trigsimp`] (`reference/sympy_vcuuv.c`): the Jacobian form with `trigsimp`
//!   per entry, compact but in composite angles (six `sincos` calls);
//! - [`SympyForm::Lagranges`] (`reference/sympy_vcuuv_lagranges.c`): `sympy.physics.mechanics`'
//!   `LagrangesMethod` without `trigsimp`, products of sin and cos of the single joint angles
//!   (three `sincos` calls): the faster, and so the one the bar is set against.
//!
//! Both use one `cse` over the twenty outputs and baked parameters; the script's docstring
//! lists the other forms tried and what they measured.

/// The C signature of both references: `h` receives H(q) row-major (16 values, kg·m²), `c`
/// receives c(q, q̇) (4 values, N·m).
type InertiaAndCoriolis = unsafe extern "C" fn(*const f64, *const f64, *mut f64, *mut f64);

unsafe extern "C" {
    fn sympy_vcuuv_inertia_and_coriolis(q: *const f64, qd: *const f64, h: *mut f64, c: *mut f64);
    fn sympy_vcuuv_lagranges_inertia_and_coriolis(
        q: *const f64,
        qd: *const f64,
        h: *mut f64,
        c: *mut f64,
    );
}

/// Which SymPy derivation produced the C.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SympyForm {
    /// World-frame Jacobians, `expand` + `trigsimp` per entry: sin and cos of composite
    /// angles such as q₁ + q₂ + q₃.
    Trigsimp,
    /// `LagrangesMethod` on frames chained by joint angle, no `trigsimp`: products of sin and
    /// cos of q₁, q₂, q₃ alone.
    Lagranges,
}

impl SympyForm {
    /// Both forms, trigsimp first.
    pub const ALL: [SympyForm; 2] = [SympyForm::Trigsimp, SympyForm::Lagranges];

    /// The committed C source, relative to the `benches` crate.
    #[must_use]
    pub fn source(self) -> &'static str {
        match self {
            SympyForm::Trigsimp => "reference/sympy_vcuuv.c",
            SympyForm::Lagranges => "reference/sympy_vcuuv_lagranges.c",
        }
    }

    /// The committed C text.
    #[must_use]
    pub fn c_text(self) -> &'static str {
        match self {
            SympyForm::Trigsimp => include_str!("../reference/sympy_vcuuv.c"),
            SympyForm::Lagranges => include_str!("../reference/sympy_vcuuv_lagranges.c"),
        }
    }

    fn function(self) -> InertiaAndCoriolis {
        match self {
            SympyForm::Trigsimp => sympy_vcuuv_inertia_and_coriolis,
            SympyForm::Lagranges => sympy_vcuuv_lagranges_inertia_and_coriolis,
        }
    }

    /// H(q) (kg·m², `m[i][j]` row i, column j) and c(q, q̇) (N·m) of the VCUUV from this
    /// form's C; `q` are the relative joint angles (rad), `qd` their rates (rad/s).
    #[must_use]
    #[inline]
    pub fn inertia_and_coriolis(self, q: &[f64; 4], qd: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
        call(self.function(), q, qd)
    }
}

#[inline(always)]
fn call(f: InertiaAndCoriolis, q: &[f64; 4], qd: &[f64; 4]) -> ([[f64; 4]; 4], [f64; 4]) {
    let mut h = [[0.0; 4]; 4];
    let mut c = [0.0; 4];
    // SAFETY: both C functions read four doubles from each of `q` and `qd` and write
    // sixteen to `h` (a contiguous [[f64; 4]; 4]) and four to `c`; they keep no pointer.
    unsafe {
        f(
            q.as_ptr(),
            qd.as_ptr(),
            h.as_mut_ptr().cast::<f64>(),
            c.as_mut_ptr(),
        );
    }
    (h, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arguments of every `sin(` and `cos(` call in a C text.
    fn trig_arguments(c: &str) -> Vec<&str> {
        let mut out = Vec::new();
        for name in ["sin(", "cos("] {
            for (at, _) in c.match_indices(name) {
                let rest = &c[at + name.len()..];
                out.push(&rest[..rest.find(')').unwrap_or(rest.len())]);
            }
        }
        out
    }

    #[test]
    fn the_lagranges_form_takes_sin_and_cos_of_single_joint_angles_once() {
        let mut args = trig_arguments(SympyForm::Lagranges.c_text());
        args.sort_unstable();
        // One sine and one cosine of each of q1, q2, q3: three sincos pairs for gcc.
        assert_eq!(
            args,
            ["q[1]", "q[1]", "q[2]", "q[2]", "q[3]", "q[3]"],
            "{}",
            SympyForm::Lagranges.source()
        );
    }

    #[test]
    fn the_trigsimp_form_takes_composite_angles() {
        // Twelve calls, six of them on cse temporaries (sums such as q[1] + q[2]).
        let args = trig_arguments(SympyForm::Trigsimp.c_text());
        assert_eq!(args.len(), 12);
        assert_eq!(args.iter().filter(|a| !a.starts_with("q[")).count(), 6);
    }

    #[test]
    fn both_headers_say_what_produced_them() {
        for form in SympyForm::ALL {
            let header = form.c_text().lines().next().unwrap_or_default();
            assert!(
                header.contains("benches/reference/sympy_vcuuv.py --form")
                    && header.contains("SymPy 1."),
                "{}: {header}",
                form.source()
            );
        }
    }
}
