//! Text of the emitted C: comments, and the fixed helpers the function bodies call.

/// Column at which comment text is wrapped.
const WIDTH: usize = 92;

/// `text` (paragraphs separated by blank lines) as a `/* … */` block comment indented by
/// `indent`, wrapped at [`WIDTH`] columns, ending in a newline. A `*/` inside the text is
/// broken up so that it cannot end the comment.
pub fn comment(text: &str, indent: &str) -> String {
    let text = text.replace("*/", "* /");
    let mut out = format!("{indent}/*\n");
    let mut first = true;
    for paragraph in text.split("\n\n") {
        if !first {
            out.push_str(&format!("{indent} *\n"));
        }
        first = false;
        for line in paragraph.lines() {
            let mut current = String::new();
            for word in line.split_whitespace() {
                if !current.is_empty()
                    && indent.len() + 3 + current.chars().count() + 1 + word.chars().count() > WIDTH
                {
                    out.push_str(&format!("{indent} * {current}\n"));
                    current.clear();
                }
                if !current.is_empty() {
                    current.push(' ');
                }
                current.push_str(word);
            }
            if current.is_empty() {
                out.push_str(&format!("{indent} *\n"));
            } else {
                out.push_str(&format!("{indent} * {current}\n"));
            }
        }
    }
    out.push_str(&format!("{indent} */\n"));
    out
}

/// The definition of the helper `name` the bodies call, or `None` for a name that is not a
/// helper of the file.
///
/// The fused helpers are C99's `fma` (one rounding, as the Rust module's on a target with
/// FMA); with `FISHDYN_NO_FMA` defined they are the plain multiplication and addition, as
/// the Rust module's on a target without (bit for bit either way, given the same choice).
/// `sin_cos` is the Rust module's own kernels written out in C (`models::sin_cos`: the
/// Cody–Waite reduction and fdlibm's polynomials, the same operations in the same order, so
/// the same bits), libm's `sin` and `cos` beyond 2⁵¹ where the reduction stops, or
/// `FISHDYN_SIN_COS(x, s, c)` where the including build defines it (a target's own
/// `sincos`, a table).
pub fn helper(name: &str) -> Option<&'static str> {
    Some(match name {
        "mul_add" => {
            "/* a*b + c, one rounding (C99 fma) unless FISHDYN_NO_FMA. */
static inline double mul_add(double a, double b, double c)
{
#ifdef FISHDYN_NO_FMA
    return a * b + c;
#else
    return fma(a, b, c);
#endif
}
"
        }
        "mul_sub" => {
            "/* a*b - c, one rounding (C99 fma) unless FISHDYN_NO_FMA. */
static inline double mul_sub(double a, double b, double c)
{
#ifdef FISHDYN_NO_FMA
    return a * b - c;
#else
    return fma(a, b, -c);
#endif
}
"
        }
        "neg_mul_add" => {
            "/* c - a*b, one rounding (C99 fma) unless FISHDYN_NO_FMA. */
static inline double neg_mul_add(double a, double b, double c)
{
#ifdef FISHDYN_NO_FMA
    return c - a * b;
#else
    return fma(-a, b, c);
#endif
}
"
        }
        "coulomb_sign" => {
            "/* sign(v) with sign(0) = 0: the exact Coulomb law of inverse dynamics. */
static inline double coulomb_sign(double v)
{
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}
"
        }
        "smooth_sign" => {
            "/* tanh(v / 0.01): the smooth Coulomb law of simulation (dynamics::loads::smooth_sign,
   operation for operation: e^(-2|x|) by a split k ln 2 + r, e^(-r) by its Taylor series to
   degree 20 and 2^(-k) by halving; +-1 beyond |x| = 20), so the same bits as the Rust. */
static inline double smooth_sign(double v)
{
    double x = v / 0.01;
    double a = fabs(x);
    double t;
    if (a > 20.0) {
        t = 1.0;
    } else {
        double y = 2.0 * a;
        double q = y / 0.69314718055994530942;
        double k = (double)(long long)(fabs(q) + 0.5);
        double r, e = 1.0, p = 1.0;
        int m;
        long long i;
        if (q < 0.0) {
            k = -k;
        }
        r = y - k * 0.69314718055994530942;
        for (m = 20; m >= 1; m--) {
            e = 1.0 - e * r / (double)m;
        }
        for (i = 0; i < (long long)k; i++) {
            p *= 0.5;
        }
        e *= p;
        t = (1.0 - e) / (1.0 + e);
    }
    return x < 0.0 ? -t : t;
}
"
        }
        "sin_cos" => {
            "/* sin x into *s and cos x into *c: the Rust module's own kernels, operation for
   operation (a Cody-Waite reduction to |r| <= pi/4 beyond pi/4, then fdlibm's minimax
   polynomials by Estrin's scheme), so the same bits given the same FISHDYN_NO_FMA choice;
   libm's sin and cos beyond 2^51, where the reduction stops; FISHDYN_SIN_COS(x, s, c)
   instead, when defined. */
static inline void sin_cos(double x, double *s, double *c)
{
#ifdef FISHDYN_SIN_COS
    FISHDYN_SIN_COS(x, s, c);
#else
    double r = x;
    long long quadrant = 0;
    double z, z2, z4, ps, pc, sin_r, cos_r;
    if (!(fabs(x) <= 0.78539816339744830962)) {
        double k;
        if (!(fabs(x) < 2251799813685248.0)) {
            *s = sin(x);
            *c = cos(x);
            return;
        }
        k = (x * 0.63661977236758134308 + 6755399441055744.0) - 6755399441055744.0;
        r = (x - k * 1.57079632673412561417e+00) - k * 6.07710050650619224932e-11;
        quadrant = (long long)k & 3;
    }
    z = r * r;
    z2 = z * z;
    z4 = z2 * z2;
    ps = mul_add(z4, mul_add(z, 1.58969099521155010221e-10, -2.50507602534068634195e-08),
                 mul_add(z2, mul_add(z, 2.75573137070700676789e-06, -1.98412698298579493134e-04),
                         mul_add(z, 8.33333333332248946124e-03, -1.66666666666666324348e-01)));
    pc = mul_add(z4, mul_add(z, -1.13596475577881948265e-11, 2.08757232129817482790e-09),
                 mul_add(z2, mul_add(z, -2.75573143513906633035e-07, 2.48015872894767294178e-05),
                         mul_add(z, -1.38888888888741095749e-03, 4.16666666666666019037e-02)));
    sin_r = mul_add(r * z, ps, r);
    cos_r = mul_add(z2, pc, mul_add(-0.5, z, 1.0));
    switch (quadrant) {
    case 0: *s = sin_r; *c = cos_r; break;
    case 1: *s = cos_r; *c = -sin_r; break;
    case 2: *s = -sin_r; *c = -cos_r; break;
    default: *s = -cos_r; *c = sin_r; break;
    }
#endif
}
"
        }
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_wrap_and_cannot_be_closed_early() {
        let c = comment(&format!("{} */ end\n\nsecond", "word ".repeat(40)), "    ");
        assert!(c.starts_with("    /*\n") && c.ends_with("     */\n"));
        assert!(c.lines().all(|l| l.chars().count() <= WIDTH));
        assert_eq!(c.matches("*/").count(), 1);
        assert!(c.contains("     *\n     * second"));
    }
}
