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
/// `sin_cos` is libm's `sin` and `cos`, or `FISHDYN_SIN_COS(x, s, c)` where the including
/// build defines it (a target's own `sincos`, a table, or the Rust kernels for a bit-for-bit
/// comparison).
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
        "sin_cos" => {
            "/* sin x into *s and cos x into *c: libm's, unless FISHDYN_SIN_COS(x, s, c) is defined. */
static inline void sin_cos(double x, double *s, double *c)
{
#ifdef FISHDYN_SIN_COS
    FISHDYN_SIN_COS(x, s, c);
#else
    *s = sin(x);
    *c = cos(x);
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
