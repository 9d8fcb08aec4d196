//! Printing series as plain text and as LaTeX.
//!
//! Symbol names follow a convention that LaTeX rendering understands: a name is a
//! letter prefix followed by a 1-based index (`m2`, `Lc3`, `Ic1`), with `qd`/`qdd`
//! prefixes for joint rates and accelerations. Joint angles print as `q1, q2, …`.
//!
//! Terms print in *content order*, which depends only on what the terms are (not on the
//! order in which the process happened to intern them), so output is stable across runs:
//! first by trigonometric factor (the harmonic's number of joints involved, its length,
//! then its coefficient vector; for one harmonic 1, then cos, then sin), then by monomial
//! (total degree, then the factors sorted by symbol name, compared as (name, exponent)
//! lists).
//!
//! [`render`] turns one series into a `String`. [`Printer`] writes any number of series
//! into a [`fmt::Write`] without allocating per term: it keeps, for every symbol,
//! monomial and harmonic it has met, the printed forms and the content-order sort key,
//! so a series costs one sort of small integer keys and a run of `write_str` calls.
//! Printing a large derivation (tens of megabytes) is then bounded by the writes.

use crate::atom::{Harmonic, Monomial, Trig};
use crate::coeff::Coeff;
use crate::series::{Series, Term};
use crate::store::store;
use std::cmp::Ordering;
use std::fmt::{self, Write};

/// Output syntax.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Syntax {
    /// Plain text: `2*m2*L1*Lc2*cos(q2) + qd1^2`.
    Text,
    /// LaTeX math: `2 m_{2} L_{1} L_{c2} \cos(q_{2}) + \dot{q}_{1}^{2}`.
    Latex,
}

impl Syntax {
    /// The multiplication sign between the factors of a term.
    fn times(self) -> &'static str {
        match self {
            Syntax::Text => "*",
            Syntax::Latex => " ",
        }
    }
}

fn split_index(name: &str) -> (&str, &str) {
    let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    name.split_at(cut)
}

/// LaTeX for a symbol name under the naming convention of this module. A name whose
/// index follows an underscore (`Ma0_2`, `mae_3`: a stem that ends in a digit, or several
/// letters) prints its stem upright with the index as the one subscript:
/// `\mathrm{Ma0}_{2}`, `\mathrm{mae}_{3}` (`x_2` gives `x_{2}`).
///
/// ```
/// use symbolic::print::latex_symbol;
/// assert_eq!(latex_symbol("Lc3"), "L_{c3}");
/// assert_eq!(latex_symbol("qd2"), r"\dot{q}_{2}");
/// assert_eq!(latex_symbol("Ma0_2"), r"\mathrm{Ma0}_{2}");
/// ```
pub fn latex_symbol(name: &str) -> String {
    let (base, idx) = split_index(name);
    if let Some(stem) = base.strip_suffix('_')
        && !stem.is_empty()
        && !idx.is_empty()
    {
        return if stem.chars().count() == 1 {
            format!("{stem}_{{{idx}}}")
        } else {
            format!(r"\mathrm{{{stem}}}_{{{idx}}}")
        };
    }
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

/// A symbol's printed names and the rank of its name among all symbols.
struct SymbolForm {
    text: Box<str>,
    latex: Box<str>,
    rank: u32,
}

/// A monomial or harmonic's printed forms, its content-order key (compared
/// lexicographically) and its position in that order among the atoms of the last
/// [`Printer::rank`] ([`UNRANKED`] if it came later).
struct Form<K> {
    key: Box<[K]>,
    text: Box<str>,
    latex: Box<str>,
    rank: u32,
}

/// The rank of an atom cached after the last [`Printer::rank`].
const UNRANKED: u32 = u32::MAX;

/// Ranks of harmonics must leave two bits for the kind of trigonometric factor in a
/// 32-bit half of a term's sort key.
const MAX_HARMONIC_RANKS: usize = 1 << 30;

impl<K> Form<K> {
    fn get(&self, syntax: Syntax) -> &str {
        match syntax {
            Syntax::Text => &self.text,
            Syntax::Latex => &self.latex,
        }
    }
}

/// Writes series as text or LaTeX into any [`fmt::Write`], caching the printed form and
/// sort key of every symbol, monomial and harmonic it meets (see the module
/// documentation). One printer serves any number of series in either syntax; its output
/// is exactly [`render`]'s.
///
/// ```
/// use symbolic::print::{Printer, Syntax};
/// use symbolic::{Rational, Series, Symbol};
/// let m2 = Series::<Rational>::symbol(Symbol::new("m2"));
/// let h = &m2 * &Series::cos(&[0, 1]).scale(Rational::new(1, 2));
/// let mut printer = Printer::new();
/// let mut out = String::new();
/// printer.write(&mut out, &h, Syntax::Text).unwrap();
/// out.push_str("; ");
/// printer.write(&mut out, &h, Syntax::Latex).unwrap();
/// assert_eq!(out, r"1/2*m2*cos(q2); \frac{1}{2} m_{2} \cos(q_{2})");
/// ```
#[derive(Default)]
pub struct Printer {
    /// By symbol handle; rebuilt from the store when a monomial names a newer symbol.
    symbols: Vec<SymbolForm>,
    /// By monomial handle; keys hold symbol ranks, so they are cleared with `symbols`.
    monomials: Vec<Option<Form<u32>>>,
    /// By harmonic handle.
    harmonics: Vec<Option<Form<i32>>>,
    /// Scratch: the term indices of the series being printed, in content order.
    order: Vec<usize>,
    /// Scratch: (rank key, term index) of a series whose atoms are all ranked.
    ranked: Vec<(u64, u32)>,
}

impl fmt::Debug for Printer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Printer")
            .field("symbols", &self.symbols.len())
            .field("monomials", &self.monomials.iter().flatten().count())
            .field("harmonics", &self.harmonics.iter().flatten().count())
            .finish()
    }
}

/// Rank of the trigonometric kind within one harmonic: 1, then cos, then sin.
fn trig_rank(t: Trig) -> u8 {
    match t {
        Trig::One => 0,
        Trig::Cos(_) => 1,
        Trig::Sin(_) => 2,
    }
}

impl Printer {
    /// A printer with empty caches.
    pub fn new() -> Printer {
        Printer::default()
    }

    /// Writes `series` in `syntax` to `out` (`0` for the zero series). Fails only when
    /// `out` does.
    pub fn write<C: Coeff, W: fmt::Write + ?Sized>(
        &mut self,
        out: &mut W,
        series: &Series<C>,
        syntax: Syntax,
    ) -> fmt::Result {
        if series.is_zero() {
            return out.write_str("0");
        }
        let mut order = std::mem::take(&mut self.order);
        self.content_order(series, &mut order);
        let terms = series.terms();
        let result = order
            .iter()
            .enumerate()
            .try_for_each(|(n, &i)| self.write_term(out, &terms[i], n == 0, syntax));
        self.order = order;
        result
    }

    /// Sets `order` to the indices of `series`' terms (as [`Series::terms`] holds them)
    /// in content order, the order in which [`Printer::write`] prints them.
    pub fn content_order<C: Coeff>(&mut self, series: &Series<C>, order: &mut Vec<usize>) {
        order.clear();
        let terms = series.terms();
        let ranked = loop {
            if let Some(ranked) = self.prepare(terms) {
                break ranked;
            }
        };
        // Keys are distinct within a series (no repeated (trig, monomial)), so an
        // unstable sort gives the one content order.
        if ranked {
            let mut keys = std::mem::take(&mut self.ranked);
            keys.clear();
            keys.extend(terms.iter().zip(0u32..).map(|(t, i)| (self.rank_key(t), i)));
            keys.sort_unstable();
            order.extend(keys.iter().map(|&(_, i)| i as usize));
            self.ranked = keys;
        } else {
            order.extend(0..terms.len());
            order.sort_unstable_by(|&a, &b| self.cmp_content(&terms[a], &terms[b]));
        }
    }

    /// Caches the atoms of every series in `all` and ranks every cached atom in content
    /// order, so that each of these series then sorts by integer keys. Printing is the
    /// same without it, only slower: call it once before printing many series.
    pub fn rank<'s, C: Coeff>(&mut self, all: impl IntoIterator<Item = &'s Series<C>>) {
        // Every symbol these series name exists now: no rebuild below forgets a monomial.
        self.rebuild_symbols();
        for s in all {
            while self.prepare(s.terms()).is_none() {}
        }
        rank_forms(&mut self.harmonics, MAX_HARMONIC_RANKS);
        rank_forms(&mut self.monomials, UNRANKED as usize);
    }

    /// Fills the caches for every atom of `terms`; returns whether all of them are
    /// ranked, or `None` when the symbol table had to be rebuilt (which clears the
    /// monomial cache), so the caller runs it again. The second run always succeeds,
    /// since a rebuild takes every symbol the store has.
    fn prepare<C>(&mut self, terms: &[Term<C>]) -> Option<bool> {
        let mut ranked = true;
        for t in terms {
            let h = t.trig.harmonic();
            let hr = match self.harmonic(h) {
                Some(f) => f.rank,
                None => self.cache_harmonic(h),
            };
            let mr = match self.monomial(t.mono) {
                Some(f) => f.rank,
                None => match self.cache_monomial(t.mono) {
                    Some(r) => r,
                    None => {
                        self.rebuild_symbols();
                        return None;
                    }
                },
            };
            ranked &= hr != UNRANKED && mr != UNRANKED;
        }
        Some(ranked)
    }

    /// A ranked term's place in content order as one integer.
    fn rank_key<C>(&self, t: &Term<C>) -> u64 {
        let h = self
            .harmonic(t.trig.harmonic())
            .map_or(UNRANKED, |f| f.rank);
        let m = self.monomial(t.mono).map_or(UNRANKED, |f| f.rank);
        (u64::from(h) << 34) | (u64::from(trig_rank(t.trig)) << 32) | u64::from(m)
    }

    fn harmonic(&self, h: Harmonic) -> Option<&Form<i32>> {
        self.harmonics.get(h.0 as usize).and_then(Option::as_ref)
    }

    fn monomial(&self, m: Monomial) -> Option<&Form<u32>> {
        self.monomials.get(m.0 as usize).and_then(Option::as_ref)
    }

    /// Takes every symbol from the store, ranks the names, forgets the monomials.
    fn rebuild_symbols(&mut self) {
        let names: Vec<String> = {
            let st = store();
            (0..st.symbols.len())
                .map(|i| st.symbols.get(i as u32).as_ref().clone())
                .collect()
        };
        let mut by_name: Vec<usize> = (0..names.len()).collect();
        by_name.sort_unstable_by(|&a, &b| names[a].cmp(&names[b]));
        let mut rank = vec![0; names.len()];
        for (r, &i) in by_name.iter().enumerate() {
            rank[i] = u32::try_from(r).expect("fewer than 2³² symbols");
        }
        self.symbols = names
            .into_iter()
            .zip(rank)
            .map(|(name, rank)| SymbolForm {
                latex: latex_symbol(&name).into(),
                text: name.into(),
                rank,
            })
            .collect();
        self.monomials.clear();
    }

    /// Caches monomial `m` (unranked); `None` if it names a symbol the table does not
    /// know yet.
    fn cache_monomial(&mut self, m: Monomial) -> Option<u32> {
        let factors = store().monomials.get(m.0).clone();
        if factors
            .iter()
            .any(|&(s, _)| s as usize >= self.symbols.len())
        {
            return None;
        }
        let mut sorted: Vec<(&SymbolForm, u32)> = factors
            .iter()
            .map(|&(s, e)| (&self.symbols[s as usize], e))
            .collect();
        sorted.sort_unstable_by_key(|(s, _)| s.rank);
        let degree: u32 = sorted.iter().map(|f| f.1).sum();
        let mut key = Vec::with_capacity(1 + 2 * sorted.len());
        key.push(degree);
        let (mut text, mut latex) = (String::new(), String::new());
        for (i, &(s, e)) in sorted.iter().enumerate() {
            key.extend([s.rank, e]);
            if i > 0 {
                text.push_str(Syntax::Text.times());
                latex.push_str(Syntax::Latex.times());
            }
            text.push_str(&s.text);
            latex.push_str(&s.latex);
            if e > 1 {
                let _ = write!(text, "^{e}");
                let _ = write!(latex, "^{{{e}}}");
            }
        }
        let i = m.0 as usize;
        if self.monomials.len() <= i {
            self.monomials.resize_with(i + 1, || None);
        }
        self.monomials[i] = Some(Form {
            key: key.into(),
            text: text.into(),
            latex: latex.into(),
            rank: UNRANKED,
        });
        Some(UNRANKED)
    }

    /// Caches harmonic `h` (unranked): key (joints involved, length, coefficients), and
    /// the angle `k·q` written out (`-q2+2*q3`, `-q_{2}+2 q_{3}`).
    fn cache_harmonic(&mut self, h: Harmonic) -> u32 {
        let k = store().harmonics.get(h.0).clone();
        let involved = k.iter().filter(|&&x| x != 0).count();
        let mut key = Vec::with_capacity(2 + k.len());
        key.push(i32::try_from(involved).expect("fewer than 2³¹ joints"));
        key.push(i32::try_from(k.len()).expect("fewer than 2³¹ joints"));
        key.extend_from_slice(&k);
        let (mut text, mut latex) = (String::new(), String::new());
        let mut first = true;
        for (j, &c) in k.iter().enumerate() {
            if c == 0 {
                continue;
            }
            let sign = if c < 0 {
                "-"
            } else if first {
                ""
            } else {
                "+"
            };
            let mag = c.unsigned_abs();
            let q = j + 1;
            if mag == 1 {
                let _ = write!(text, "{sign}q{q}");
                let _ = write!(latex, "{sign}q_{{{q}}}");
            } else {
                let _ = write!(text, "{sign}{mag}*q{q}");
                let _ = write!(latex, "{sign}{mag} q_{{{q}}}");
            }
            first = false;
        }
        let i = h.0 as usize;
        if self.harmonics.len() <= i {
            self.harmonics.resize_with(i + 1, || None);
        }
        self.harmonics[i] = Some(Form {
            key: key.into(),
            text: text.into(),
            latex: latex.into(),
            rank: UNRANKED,
        });
        UNRANKED
    }

    /// Content order of two cached terms (see the module documentation).
    fn cmp_content<C>(&self, a: &Term<C>, b: &Term<C>) -> Ordering {
        self.harmonic_key(a.trig.harmonic())
            .cmp(self.harmonic_key(b.trig.harmonic()))
            .then(trig_rank(a.trig).cmp(&trig_rank(b.trig)))
            .then_with(|| self.monomial_key(a.mono).cmp(self.monomial_key(b.mono)))
    }

    /// The cached key of `h` (empty when not cached; [`Printer::prepare`] caches first).
    fn harmonic_key(&self, h: Harmonic) -> &[i32] {
        self.harmonic(h).map_or(&[], |f| &f.key)
    }

    /// The cached key of `m` (empty when not cached; [`Printer::prepare`] caches first).
    fn monomial_key(&self, m: Monomial) -> &[u32] {
        self.monomial(m).map_or(&[], |f| &f.key)
    }

    /// One term with its leading sign (`-` first, ` + ` / ` - ` after): the magnitude of
    /// the coefficient unless it is 1 (or the term is a bare constant), the monomial, the
    /// trigonometric factor, joined by the syntax's multiplication sign.
    fn write_term<C: Coeff, W: fmt::Write + ?Sized>(
        &self,
        out: &mut W,
        t: &Term<C>,
        first: bool,
        syntax: Syntax,
    ) -> fmt::Result {
        let negative = t.coeff.is_negative();
        let mag = if negative { t.coeff.neg() } else { t.coeff };
        match (first, negative) {
            (true, true) => out.write_char('-')?,
            (true, false) => {}
            (false, true) => out.write_str(" - ")?,
            (false, false) => out.write_str(" + ")?,
        }
        let mono = self.monomial(t.mono).map_or("", |f| f.get(syntax));
        let trig = match (t.trig, syntax) {
            (Trig::One, _) => None,
            (Trig::Cos(h), Syntax::Text) => Some(("cos(", h)),
            (Trig::Sin(h), Syntax::Text) => Some(("sin(", h)),
            (Trig::Cos(h), Syntax::Latex) => Some((r"\cos(", h)),
            (Trig::Sin(h), Syntax::Latex) => Some((r"\sin(", h)),
        };
        let mut separate = false;
        if mag != C::one() || (mono.is_empty() && trig.is_none()) {
            write_coeff(out, mag, syntax)?;
            separate = true;
        }
        if !mono.is_empty() {
            if separate {
                out.write_str(syntax.times())?;
            }
            out.write_str(mono)?;
            separate = true;
        }
        if let Some((name, h)) = trig {
            if separate {
                out.write_str(syntax.times())?;
            }
            out.write_str(name)?;
            out.write_str(self.harmonic(h).map_or("", |f| f.get(syntax)))?;
            out.write_char(')')?;
        }
        Ok(())
    }
}

/// Numbers the cached forms in key order (all left unranked if there are `limit` or more).
fn rank_forms<K: Ord>(forms: &mut [Option<Form<K>>], limit: usize) {
    let mut cached: Vec<usize> = (0..forms.len()).filter(|&i| forms[i].is_some()).collect();
    let key = |i: usize| forms[i].as_ref().map(|f| &f.key);
    cached.sort_unstable_by(|&a, &b| key(a).cmp(&key(b)));
    let fits = cached.len() < limit;
    for (r, i) in cached.into_iter().enumerate() {
        if let Some(f) = forms[i].as_mut() {
            f.rank = if fits {
                u32::try_from(r).unwrap_or(UNRANKED)
            } else {
                UNRANKED
            };
        }
    }
}

/// A coefficient: its `Display` form, except that LaTeX typesets a non-integer exact
/// fraction as `\frac{n}{d}`. Exact numbers are formatted by `itoa` (the same digits as
/// `Display`, without the formatting machinery, which would dominate a term's cost).
fn write_coeff<C: Coeff, W: fmt::Write + ?Sized>(out: &mut W, c: C, syntax: Syntax) -> fmt::Result {
    let Some((n, d)) = c.fraction() else {
        return write!(out, "{c}");
    };
    let (mut num, mut den) = (itoa::Buffer::new(), itoa::Buffer::new());
    match (syntax, d) {
        (_, 1) => out.write_str(num.format(n)),
        (Syntax::Text, _) => {
            out.write_str(num.format(n))?;
            out.write_char('/')?;
            out.write_str(den.format(d))
        }
        (Syntax::Latex, _) => {
            out.write_str("\\frac{")?;
            out.write_str(num.format(n))?;
            out.write_str("}{")?;
            out.write_str(den.format(d))?;
            out.write_char('}')
        }
    }
}

/// Renders `series` in the given syntax. Terms appear in content order, so output
/// is stable across runs.
pub fn render<C: Coeff>(series: &Series<C>, syntax: Syntax) -> String {
    let mut out = String::new();
    Printer::new()
        .write(&mut out, series, syntax)
        .expect("writing to a String cannot fail");
    out
}

impl<C: Coeff> fmt::Display for Series<C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Printer::new().write(f, self, Syntax::Text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atom::Symbol;
    use crate::mechanics::chain::Chain;
    use crate::mechanics::ebt::Hydrodynamics;
    use crate::mechanics::lagrange::Dynamics;
    use crate::{Matrix, Rational};
    use proptest::prelude::*;

    /// The printer as it was first written, one `String` per piece and a sort whose
    /// comparisons rebuild the content keys from the store: the independent reference
    /// that [`Printer`] must reproduce byte for byte.
    fn reference<C: Coeff>(series: &Series<C>, syntax: Syntax) -> String {
        fn harmonic(out: &mut String, h: Harmonic, syntax: Syntax) {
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
                let mul = if syntax == Syntax::Text { "*" } else { " " };
                if mag == 1 {
                    out.push_str(&format!("{sign}{q}"));
                } else {
                    out.push_str(&format!("{sign}{mag}{mul}{q}"));
                }
                first = false;
            }
        }
        if series.is_zero() {
            return "0".into();
        }
        let mut terms = series.terms().to_vec();
        terms.sort_by(|a, b| a.trig.cmp_content(b.trig).then(a.mono.cmp_content(b.mono)));
        let sep = if syntax == Syntax::Text { "*" } else { " " };
        let mut out = String::new();
        for (i, t) in terms.iter().enumerate() {
            let negative = t.coeff.to_f64() < 0.0;
            let mag = if negative { t.coeff.neg() } else { t.coeff };
            if i == 0 {
                if negative {
                    out.push('-');
                }
            } else {
                out.push_str(if negative { " - " } else { " + " });
            }
            let mut f = t.mono.factors();
            f.sort_by_key(|(s, _)| s.name());
            let body: Vec<String> = f
                .iter()
                .map(|&(s, e)| {
                    let name = match syntax {
                        Syntax::Text => s.name(),
                        Syntax::Latex => latex_symbol(&s.name()),
                    };
                    match (e, syntax) {
                        (1, _) => name,
                        (_, Syntax::Text) => format!("{name}^{e}"),
                        (_, Syntax::Latex) => format!("{name}^{{{e}}}"),
                    }
                })
                .collect();
            let mut trig = String::new();
            if let Trig::Cos(h) | Trig::Sin(h) = t.trig {
                trig.push_str(match (t.trig, syntax) {
                    (Trig::Cos(_), Syntax::Text) => "cos(",
                    (Trig::Sin(_), Syntax::Text) => "sin(",
                    (Trig::Cos(_), Syntax::Latex) => r"\cos(",
                    _ => r"\sin(",
                });
                harmonic(&mut trig, h, syntax);
                trig.push(')');
            }
            let mut parts = Vec::new();
            if mag != C::one() || (body.is_empty() && trig.is_empty()) {
                let s = format!("{mag}");
                parts.push(match (syntax, s.split_once('/')) {
                    (Syntax::Latex, Some((n, d))) => format!(r"\frac{{{n}}}{{{d}}}"),
                    _ => s,
                });
            }
            if !body.is_empty() {
                parts.push(body.join(sep));
            }
            if !trig.is_empty() {
                parts.push(trig);
            }
            out.push_str(&parts.join(sep));
        }
        out
    }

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

    /// Names with an underscore before the index: one subscript, never the double
    /// subscript `Ma0__{1}` (a TeX error) of the first implementation.
    #[test]
    fn underscored_names_have_one_subscript() {
        for (name, latex) in [
            ("Ma0_1", r"\mathrm{Ma0}_{1}"),
            ("Ma2_16", r"\mathrm{Ma2}_{16}"),
            ("mas_3", r"\mathrm{mas}_{3}"),
            ("mae_12", r"\mathrm{mae}_{12}"),
            ("x_2", "x_{2}"),
            ("m2", "m_{2}"),
            ("U", "U"),
            ("rho", r"\rho"),
            ("grad_a", r"grad_a"),
        ] {
            assert_eq!(latex_symbol(name), latex, "{name}");
            assert!(!latex_symbol(name).contains("__"), "{name}");
        }
    }

    #[test]
    fn constants_units_and_floats() {
        assert_eq!(render(&Series::<Rational>::zero(), Syntax::Text), "0");
        assert_eq!(render(&Series::<Rational>::one(), Syntax::Latex), "1");
        let c = Series::<Rational>::constant(Rational::new(-3, 4));
        assert_eq!(render(&c, Syntax::Text), "-3/4");
        assert_eq!(render(&c, Syntax::Latex), r"-\frac{3}{4}");
        let x = Series::<f64>::term(-0.25, Monomial::ONE, Trig::One)
            + Series::term(1.0, Monomial::power(Symbol::new("qd2"), 3), Trig::One);
        assert_eq!(render(&x, Syntax::Text), "-0.25 + qd2^3");
        assert_eq!(render(&x, Syntax::Latex), r"-0.25 + \dot{q}_{2}^{3}");
    }

    /// A symbol created after the printer has built its table is picked up, and
    /// monomials ranked before keep their order relative to the new name.
    #[test]
    fn symbols_created_after_the_first_print_are_ranked() {
        let mut p = Printer::new();
        let a = Series::<Rational>::symbol(Symbol::new("print_late_b"));
        let mut out = String::new();
        p.write(&mut out, &a, Syntax::Text).unwrap();
        let s = &a + &Series::symbol(Symbol::new("print_late_a"));
        out.clear();
        p.write(&mut out, &s, Syntax::Text).unwrap();
        assert_eq!(out, "print_late_a + print_late_b");
    }

    fn check_against_reference<C: Coeff>(p: &mut Printer, s: &Series<C>) {
        for syntax in [Syntax::Text, Syntax::Latex] {
            let mut out = String::new();
            p.write(&mut out, s, syntax).unwrap();
            assert_eq!(out, reference(s, syntax));
        }
    }

    /// Every quantity `fishdyn derive` prints for a 4-link chain, exact and with
    /// numbers bound, through one printer.
    #[test]
    fn one_printer_reproduces_the_reference_on_a_whole_derivation() {
        let chain = Chain::new(4).unwrap();
        let dynamics = Dynamics::derive(&chain);
        let hydro = Hydrodynamics::derive(&chain);
        let mut all: Vec<&Series> = Vec::new();
        let jl: Vec<Matrix<Series>> = (0..4).map(|i| chain.linear_jacobian(i)).collect();
        for m in jl.iter().chain([
            &dynamics.inertia,
            &hydro.lambda,
            &hydro.omega,
            &hydro.stiffness,
        ]) {
            all.extend(m.iter());
        }
        all.extend(&dynamics.coriolis_coefficients);
        all.extend(&dynamics.coriolis);
        // Unranked (every sort compares keys), then ranked (every sort compares integers).
        let mut p = Printer::new();
        for s in &all {
            check_against_reference(&mut p, *s);
        }
        let mut ranked = Printer::new();
        ranked.rank(all.iter().copied());
        for s in &all {
            check_against_reference(&mut ranked, *s);
        }
        // Bind every parameter but the rates to a number with a sign and a fraction: new
        // monomials, unranked, in a printer whose other atoms are ranked.
        let bound = |s: Symbol| {
            let n = s.name();
            (!n.starts_with("qd")).then(|| -0.3 - n.len() as f64 / 7.0)
        };
        for s in &all {
            check_against_reference(&mut ranked, &s.bind(&bound));
            check_against_reference(&mut p, &s.bind(&bound));
        }
    }

    fn arbitrary_series() -> impl Strategy<Value = Series<Rational>> {
        let names = ["m1", "L2", "Lc3", "qd1", "qdd2", "Ma0_1", "U", "x"];
        let term = (
            -6i128..=6,
            1i128..=4,
            proptest::collection::vec((0..names.len(), 1u32..=3), 0..3),
            0u8..3,
            proptest::collection::vec(-2i32..=2, 0..4),
        );
        proptest::collection::vec(term, 0..8).prop_map(move |terms| {
            let mut s = Series::zero();
            for (n, d, factors, kind, k) in terms {
                let mono = Monomial::from_factors(
                    &factors
                        .iter()
                        .map(|&(i, e)| (Symbol::new(names[i]), e))
                        .collect::<Vec<_>>(),
                );
                let trig = match kind {
                    0 => Series::one(),
                    1 => Series::cos(&k),
                    _ => Series::sin(&k),
                };
                s += &trig.mul_monomial(mono).scale(Rational::new(n, d));
            }
            s
        })
    }

    proptest! {
        #[test]
        fn printer_matches_the_reference(s in arbitrary_series(), t in arbitrary_series()) {
            let mut p = Printer::new();
            check_against_reference(&mut p, &s);
            check_against_reference(&mut p, &(&s * &t));
            check_against_reference(&mut p, &s.bind(&|x| (x.name() == "m1").then_some(-1.5)));
            let mut ranked = Printer::new();
            ranked.rank([&s, &t]);
            check_against_reference(&mut ranked, &t);
            check_against_reference(&mut ranked, &s);
            check_against_reference(&mut ranked, &(&s * &t));
            ranked.rank([&(&s * &t)]);
            check_against_reference(&mut ranked, &(&s * &t));
            check_against_reference(&mut ranked, &s);
        }
    }
}
