//! Printing series as plain text and as LaTeX.
//!
//! Symbol names follow a convention that LaTeX rendering understands: a name is a
//! letter prefix followed by a 1-based index (`m2`, `Lc3`, `Ic1`), with `qd`/`qdd`
//! prefixes for joint rates and accelerations. Joint angles print as `q1, q2, …`.

use crate::atom::{Harmonic, Monomial, Symbol, Trig};
use crate::coeff::Coeff;
use crate::series::Series;
use std::fmt::{self, Write};

/// Output syntax.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Syntax {
    /// Plain text: `2*m2*L1*Lc2*cos(q2) + qd1^2`.
    Text,
    /// LaTeX math: `2 m_{2} L_{1} L_{c2} \cos(q_{2}) + \dot{q}_{1}^{2}`.
    Latex,
}

fn split_index(name: &str) -> (&str, &str) {
    let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    name.split_at(cut)
}

/// LaTeX for a symbol name under the naming convention of this module.
pub fn latex_symbol(name: &str) -> String {
    let (base, idx) = split_index(name);
    let sub = |b: &str, extra: &str| {
        if idx.is_empty() && extra.is_empty() {
            b.to_string()
        } else {
            format!("{b}_{{{extra}{idx}}}")
        }
    };
    match base {
        "qdd" => sub(r"\ddot{q}", ""),
        "qd" => sub(r"\dot{q}", ""),
        "Lc" => sub("L", "c"),
        "Ic" => sub("I", "c"),
        "rho" => sub(r"\rho", ""),
        _ if base.len() > 1 && base.chars().all(|c| c.is_ascii_alphabetic()) && !idx.is_empty() => {
            format!(r"\mathrm{{{base}}}_{{{idx}}}")
        }
        _ => sub(base, ""),
    }
}

fn write_harmonic(out: &mut String, h: Harmonic, syntax: Syntax) {
    let mut first = true;
    for (j, &k) in h.coefficients().iter().enumerate() {
        if k == 0 {
            continue;
        }
        let q = match syntax {
            Syntax::Text => format!("q{}", j + 1),
            Syntax::Latex => format!("q_{{{}}}", j + 1),
        };
        let mag = k.unsigned_abs();
        let sign = if k < 0 {
            "-"
        } else if first {
            ""
        } else {
            "+"
        };
        let mul = match syntax {
            Syntax::Text => "*",
            Syntax::Latex => " ",
        };
        if mag == 1 {
            let _ = write!(out, "{sign}{q}");
        } else {
            let _ = write!(out, "{sign}{mag}{mul}{q}");
        }
        first = false;
    }
}

fn write_monomial(out: &mut String, m: Monomial, syntax: Syntax) -> bool {
    let mut f: Vec<(Symbol, u32)> = m.factors();
    f.sort_by_key(|(s, _)| s.name());
    let mut wrote = false;
    for (s, e) in f {
        if wrote {
            out.push_str(if syntax == Syntax::Text { "*" } else { " " });
        }
        match syntax {
            Syntax::Text => out.push_str(&s.name()),
            Syntax::Latex => out.push_str(&latex_symbol(&s.name())),
        }
        if e > 1 {
            match syntax {
                Syntax::Text => {
                    let _ = write!(out, "^{e}");
                }
                Syntax::Latex => {
                    let _ = write!(out, "^{{{e}}}");
                }
            }
        }
        wrote = true;
    }
    wrote
}

fn write_coeff<C: Coeff>(out: &mut String, c: C, syntax: Syntax) {
    let s = format!("{c}");
    match (syntax, s.split_once('/')) {
        (Syntax::Latex, Some((n, d))) => {
            let _ = write!(out, r"\frac{{{n}}}{{{d}}}");
        }
        _ => out.push_str(&s),
    }
}

/// Renders `series` in the given syntax. Terms appear in content order, so output
/// is stable across runs.
pub fn render<C: Coeff>(series: &Series<C>, syntax: Syntax) -> String {
    if series.is_zero() {
        return "0".into();
    }
    let mut out = String::new();
    for (i, t) in series.sorted_terms().iter().enumerate() {
        let negative = t.coeff.to_f64() < 0.0;
        let mag = if negative { t.coeff.neg() } else { t.coeff };
        if i == 0 {
            if negative {
                out.push('-');
            }
        } else {
            out.push_str(if negative { " - " } else { " + " });
        }
        let unit = mag == C::one();
        let mut body = String::new();
        let has_mono = write_monomial(&mut body, t.mono, syntax);
        let mut trig = String::new();
        match t.trig {
            Trig::One => {}
            Trig::Cos(h) | Trig::Sin(h) => {
                let name = match (t.trig, syntax) {
                    (Trig::Cos(_), Syntax::Text) => "cos(",
                    (Trig::Sin(_), Syntax::Text) => "sin(",
                    (Trig::Cos(_), Syntax::Latex) => r"\cos(",
                    _ => r"\sin(",
                };
                trig.push_str(name);
                write_harmonic(&mut trig, h, syntax);
                trig.push(')');
            }
        }
        let sep = if syntax == Syntax::Text { "*" } else { " " };
        let mut parts: Vec<String> = Vec::new();
        if !unit || (!has_mono && trig.is_empty()) {
            let mut c = String::new();
            write_coeff(&mut c, mag, syntax);
            parts.push(c);
        }
        if has_mono {
            parts.push(body);
        }
        if !trig.is_empty() {
            parts.push(trig);
        }
        out.push_str(&parts.join(sep));
    }
    out
}

impl<C: Coeff> fmt::Display for Series<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&render(self, Syntax::Text))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Rational;

    #[test]
    fn text_and_latex() {
        let m2 = Series::<Rational>::symbol(Symbol::new("m2"));
        let l1 = Series::symbol(Symbol::new("L1"));
        let e = &(&m2 * &l1) * &Series::cos(&[0, 1]).scale(Rational::integer(2))
            - Series::symbol(Symbol::new("qd1")).pow(2);
        assert_eq!(render(&e, Syntax::Text), "-qd1^2 + 2*L1*m2*cos(q2)");
        assert_eq!(
            render(&e, Syntax::Latex),
            r"-\dot{q}_{1}^{2} + 2 L_{1} m_{2} \cos(q_{2})"
        );
        let h = Series::<Rational>::sin(&[0, 1, -2]).scale(Rational::new(1, 2));
        assert_eq!(render(&h, Syntax::Text), "-1/2*sin(-q2+2*q3)");
        assert_eq!(
            render(&h, Syntax::Latex),
            r"-\frac{1}{2} \sin(-q_{2}+2 q_{3})"
        );
        assert_eq!(latex_symbol("Lc3"), "L_{c3}");
        assert_eq!(latex_symbol("qdd2"), r"\ddot{q}_{2}");
    }
}
