//! Numbers in the sentences of this module's messages: complex eigenvalues and durations.

use nalgebra::Complex;

/// `a ± bj` with adaptive precision, for messages: no decimals from 100 on, two from 1 on,
/// three below (a real number alone, without `+ 0j`).
pub fn complex(c: Complex<f64>) -> String {
    complex_with(c, |v| {
        let a = v.abs();
        if a >= 100.0 {
            format!("{v:.0}")
        } else if a >= 1.0 {
            format!("{v:.2}")
        } else {
            format!("{v:.3}")
        }
    })
}

/// `a ± bj` with each part written by `num` (the real part with its sign, the imaginary part's
/// magnitude after `+` or `−`); a real number alone, without `+ 0j`.
pub fn complex_with(c: Complex<f64>, num: impl Fn(f64) -> String) -> String {
    if c.im == 0.0 {
        num(c.re)
    } else {
        format!(
            "{} {} {}j",
            num(c.re),
            if c.im < 0.0 { "−" } else { "+" },
            num(c.im.abs())
        )
    }
}

/// A duration in s, ms or µs with four significant digits (`421.8 µs`, `0.25 ms` is
/// `250.0 µs`, `1.000 ms`).
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "∞".into();
    }
    let (value, unit) = if seconds >= 1.0 {
        (seconds, "s")
    } else if seconds >= 1e-3 {
        (seconds * 1e3, "ms")
    } else {
        (seconds * 1e6, "µs")
    };
    let decimals = if value >= 100.0 {
        1
    } else if value >= 10.0 {
        2
    } else {
        3
    };
    format!("{value:.decimals$} {unit}")
}

/// `v` with at most two decimals and no trailing zeros.
pub(crate) fn trim(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}
