//! [`Series`]: the canonical form of every expression in planar-chain mechanics, a
//! finite sum of `coefficient × monomial × trig` terms (a Poisson series).
//!
//! Terms are kept sorted by (trig, monomial) handle with no zero coefficients and no
//! repeated keys, so two series are equal exactly when they are equal as functions
//! (for the class of expressions they represent): there is no `simplify`.

use crate::atom::{Harmonic, Monomial, Symbol, Trig};
use crate::coeff::Coeff;
use crate::rational::Rational;
use crate::store::{Store, store};
use std::collections::HashMap;
use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A (state monomial, trig) group key with its terms, while grouping.
type GroupEntry<C> = ((Monomial, Trig), Vec<Term<C>>);

/// One term of a series: `coeff × mono × trig`.
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct Term<C = Rational> {
    /// Trigonometric factor.
    pub trig: Trig,
    /// Product of symbols.
    pub mono: Monomial,
    /// Coefficient (never zero inside a series).
    pub coeff: C,
}

/// A canonical Poisson series with coefficients in `C` (exact rationals by default).
#[derive(Clone, PartialEq, Debug, Default)]
pub struct Series<C = Rational> {
    terms: Vec<Term<C>>,
}

impl<C: Coeff> Series<C> {
    /// The zero series.
    pub fn zero() -> Self {
        Series { terms: Vec::new() }
    }

    /// The constant `c`.
    pub fn constant(c: C) -> Self {
        Self::term(c, Monomial::ONE, Trig::One)
    }

    /// The constant 1.
    pub fn one() -> Self {
        Self::constant(C::one())
    }

    /// The symbol `s`.
    pub fn symbol(s: Symbol) -> Self {
        Self::term(C::one(), Monomial::power(s, 1), Trig::One)
    }

    /// cos(k·q) for any integer vector `k` (canonicalized).
    pub fn cos(k: &[i32]) -> Self {
        let (h, _) = Harmonic::canonical(k);
        if h.is_zero() {
            Self::one()
        } else {
            Self::term(C::one(), Monomial::ONE, Trig::Cos(h))
        }
    }

    /// sin(k·q) for any integer vector `k` (canonicalized; sin 0 = 0).
    pub fn sin(k: &[i32]) -> Self {
        let (h, s) = Harmonic::canonical(k);
        if h.is_zero() {
            Self::zero()
        } else {
            let c = if s < 0 { C::one().neg() } else { C::one() };
            Self::term(c, Monomial::ONE, Trig::Sin(h))
        }
    }

    /// A single term (zero coefficient gives the zero series).
    pub fn term(coeff: C, mono: Monomial, trig: Trig) -> Self {
        if coeff.is_zero() {
            Self::zero()
        } else {
            Series {
                terms: vec![Term { trig, mono, coeff }],
            }
        }
    }

    /// Builds a series from arbitrary terms, merging equal keys and dropping zeros.
    pub fn from_terms(mut terms: Vec<Term<C>>) -> Self {
        terms.sort_unstable_by_key(|t| (t.trig, t.mono));
        let mut out: Vec<Term<C>> = Vec::with_capacity(terms.len());
        for t in terms {
            match out.last_mut() {
                Some(last) if last.trig == t.trig && last.mono == t.mono => {
                    last.coeff = last.coeff.add(t.coeff);
                }
                _ => out.push(t),
            }
        }
        out.retain(|t| !t.coeff.is_zero());
        Series { terms: out }
    }

    /// The terms, in canonical (handle) order.
    pub fn terms(&self) -> &[Term<C>] {
        &self.terms
    }

    /// The terms in content order (stable across processes; used for printing).
    pub fn sorted_terms(&self) -> Vec<Term<C>> {
        let mut t = self.terms.clone();
        t.sort_by(|a, b| a.trig.cmp_content(b.trig).then(a.mono.cmp_content(b.mono)));
        t
    }

    /// Exactly zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether there are no terms (the zero series).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Multiplies every coefficient by `c`.
    pub fn scale(&self, c: C) -> Self {
        if c.is_zero() {
            return Self::zero();
        }
        Series {
            terms: self
                .terms
                .iter()
                .map(|t| Term {
                    coeff: t.coeff.mul(c),
                    ..*t
                })
                .collect(),
        }
    }

    /// Multiplies every term by the monomial `m`.
    pub fn mul_monomial(&self, m: Monomial) -> Self {
        let mut st = store();
        let terms = self
            .terms
            .iter()
            .map(|t| Term {
                mono: Monomial(st.mono_mul(t.mono.0, m.0)),
                ..*t
            })
            .collect();
        drop(st);
        Self::from_terms(terms)
    }

    /// The sum of many series at once (one sort instead of repeated merges).
    pub fn sum<'a>(parts: impl IntoIterator<Item = &'a Series<C>>) -> Self {
        Self::from_terms(
            parts
                .into_iter()
                .flat_map(|p| p.terms.iter().copied())
                .collect(),
        )
    }

    /// Integer power.
    pub fn pow(&self, e: u32) -> Self {
        let mut r = Self::one();
        for _ in 0..e {
            r = &r * self;
        }
        r
    }

    /// ∂/∂q_j, the derivative with respect to joint angle `j` (0-based).
    pub fn diff_angle(&self, j: usize) -> Self {
        let mut out = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            let k = t.trig.harmonic().coefficient(j);
            if k == 0 {
                continue;
            }
            let kc = C::from_rational(Rational::integer(k as i128));
            match t.trig {
                Trig::One => {}
                Trig::Cos(h) => out.push(Term {
                    trig: Trig::Sin(h),
                    mono: t.mono,
                    coeff: t.coeff.mul(kc).neg(),
                }),
                Trig::Sin(h) => out.push(Term {
                    trig: Trig::Cos(h),
                    mono: t.mono,
                    coeff: t.coeff.mul(kc),
                }),
            }
        }
        Self::from_terms(out)
    }

    /// ∂/∂s, the derivative with respect to symbol `s`.
    pub fn diff_symbol(&self, s: Symbol) -> Self {
        let mut out = Vec::new();
        let mut st = store();
        for t in &self.terms {
            let factors = st.monomials.get(t.mono.0).clone();
            let Some(&(_, e)) = factors.iter().find(|f| f.0 == s.0) else {
                continue;
            };
            // The monomial over s^e, made as `Monomial::with_degree(s, e − 1)` makes it
            // (the rest, then s^(e−1), then their product), so the store hands out the
            // same handles as ever, under one lock for the whole series.
            let rest = factors.iter().copied().filter(|f| f.0 != s.0).collect();
            let base = st.monomials.intern(rest);
            let mono = if e > 1 {
                let power = st.monomials.intern(vec![(s.0, e - 1)]);
                st.mono_mul(base, power)
            } else {
                base
            };
            out.push(Term {
                trig: t.trig,
                mono: Monomial(mono),
                coeff: t.coeff.mul(C::from_rational(Rational::integer(e as i128))),
            });
        }
        drop(st);
        Self::from_terms(out)
    }

    /// Total time derivative along a trajectory: Σ_j q̇_j ∂/∂q_j + Σ_s ṡ ∂/∂s, where
    /// `angle_rates[j]` is the symbol for q̇_j and `symbol_rates` maps each
    /// time-varying symbol to its rate (e.g. q̇_j ↦ q̈_j). Other symbols are constant.
    pub fn time_derivative(
        &self,
        angle_rates: &[Symbol],
        symbol_rates: &[(Symbol, Symbol)],
    ) -> Self {
        let mut d = Self::zero();
        for (j, &r) in angle_rates.iter().enumerate() {
            d += &self.diff_angle(j).mul_monomial(Monomial::power(r, 1));
        }
        for &(s, r) in symbol_rates {
            d += &self.diff_symbol(s).mul_monomial(Monomial::power(r, 1));
        }
        d
    }

    /// Replaces symbol `s` by the series `value`.
    pub fn substitute(&self, s: Symbol, value: &Series<C>) -> Self {
        let mut powers: HashMap<u32, Series<C>> = HashMap::new();
        let mut acc = Vec::new();
        let mut rest = Self::zero();
        for t in &self.terms {
            let e = t.mono.degree_in(s);
            if e == 0 {
                acc.push(*t);
                continue;
            }
            let p = powers.entry(e).or_insert_with(|| value.pow(e)).clone();
            let base = Self::term(t.coeff, t.mono.with_degree(s, 0), t.trig);
            rest += &(&base * &p);
        }
        &Self::from_terms(acc) + &rest
    }

    /// Applies a linear change of angle variables to every harmonic: `map` takes the
    /// coefficient vector k (over the old angles) to the vector over the new angles
    /// (e.g. absolute θ to relative q: k_q[j] = Σ_(l≥j) k_θ[l]).
    pub fn map_harmonics(&self, map: &dyn Fn(&[i32]) -> Vec<i32>) -> Self {
        let mut out = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            let (trig, sign) = match t.trig {
                Trig::One => (Trig::One, 1),
                Trig::Cos(h) | Trig::Sin(h) => {
                    let (nh, sign) = Harmonic::canonical(&map(&h.coefficients()));
                    match (t.trig, nh.is_zero()) {
                        (Trig::Cos(_), true) => (Trig::One, 1),
                        (Trig::Cos(_), false) => (Trig::Cos(nh), 1),
                        (_, true) => continue,
                        (_, false) => (Trig::Sin(nh), sign),
                    }
                }
            };
            let coeff = if sign < 0 { t.coeff.neg() } else { t.coeff };
            out.push(Term {
                trig,
                mono: t.mono,
                coeff,
            });
        }
        Self::from_terms(out)
    }

    /// Sets every joint angle to zero: cos → 1, sin → 0 (e.g. H(0) of the linearized model).
    pub fn at_zero_angles(&self) -> Self {
        let terms = self
            .terms
            .iter()
            .filter(|t| !matches!(t.trig, Trig::Sin(_)))
            .map(|t| Term {
                trig: Trig::One,
                ..*t
            })
            .collect();
        Self::from_terms(terms)
    }

    /// Numeric value at joint angles `q` (radians) with symbol values from `value_of`.
    pub fn eval(&self, q: &[f64], value_of: &dyn Fn(Symbol) -> f64) -> f64 {
        let mut cache: HashMap<Monomial, f64> = HashMap::new();
        let mut trig_cache: HashMap<Trig, f64> = HashMap::new();
        let mut sum = 0.0;
        for t in &self.terms {
            let m = *cache.entry(t.mono).or_insert_with(|| {
                t.mono
                    .factors()
                    .iter()
                    .map(|&(s, e)| value_of(s).powi(e as i32))
                    .product()
            });
            let tr = *trig_cache.entry(t.trig).or_insert_with(|| t.trig.eval(q));
            sum += t.coeff.to_f64() * m * tr;
        }
        sum
    }

    /// Binds the symbols for which `value_of` returns `Some` to numbers, folding them
    /// into `f64` coefficients; the other symbols stay symbolic.
    pub fn bind(&self, value_of: &dyn Fn(Symbol) -> Option<f64>) -> Series<f64> {
        let mut out = Vec::with_capacity(self.terms.len());
        for t in &self.terms {
            let mut c = t.coeff.to_f64();
            let mut kept = Vec::new();
            for (s, e) in t.mono.factors() {
                match value_of(s) {
                    Some(v) => c *= v.powi(e as i32),
                    None => kept.push((s, e)),
                }
            }
            out.push(Term {
                trig: t.trig,
                mono: Monomial::from_factors(&kept),
                coeff: c,
            });
        }
        Series::from_terms(out)
    }

    /// The symbols that occur in this series.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut v: Vec<Symbol> = self
            .terms
            .iter()
            .flat_map(|t| t.mono.factors().into_iter().map(|f| f.0))
            .collect();
        v.sort();
        v.dedup();
        v
    }

    /// Splits the series by the part of each monomial made of the symbols in `state`
    /// (e.g. joint rates): returns (state monomial, trig) groups with the remaining
    /// coefficient series in the other symbols.
    pub fn group_by(&self, state: &[Symbol]) -> Vec<((Monomial, Trig), Series<C>)> {
        let mut groups: Vec<GroupEntry<C>> = Vec::new();
        let mut index: HashMap<(Monomial, Trig), usize> = HashMap::new();
        for t in &self.terms {
            let (mut sm, mut pm) = (Vec::new(), Vec::new());
            for (s, e) in t.mono.factors() {
                if state.contains(&s) {
                    sm.push((s, e))
                } else {
                    pm.push((s, e))
                }
            }
            let key = (Monomial::from_factors(&sm), t.trig);
            let i = *index.entry(key).or_insert_with(|| {
                groups.push((key, Vec::new()));
                groups.len() - 1
            });
            groups[i].1.push(Term {
                trig: Trig::One,
                mono: Monomial::from_factors(&pm),
                coeff: t.coeff,
            });
        }
        groups
            .into_iter()
            .map(|(k, v)| (k, Series::from_terms(v)))
            .collect()
    }
}

/// Product of two trig factors by product-to-sum: up to two (trig, ±½ or 1) pairs
/// (a zero rational marks an absent pair).
fn trig_product(st: &mut Store, a: Trig, b: Trig) -> [(Trig, Rational); 2] {
    let half = Rational::new(1, 2);
    let none = (Trig::One, Rational::ZERO);
    let mut comb = |x: Harmonic, y: Harmonic, s: i32| {
        let (h, sign) = st.harmonic_combine(x.0, y.0, s);
        (Harmonic(h), sign)
    };
    let cos_of = |h: Harmonic| if h.is_zero() { Trig::One } else { Trig::Cos(h) };
    let sin_of = |(h, s): (Harmonic, i32), c: Rational| {
        if h.is_zero() {
            none
        } else {
            (Trig::Sin(h), if s < 0 { -c } else { c })
        }
    };
    match (a, b) {
        (Trig::One, t) | (t, Trig::One) => [(t, Rational::ONE), none],
        (Trig::Cos(x), Trig::Cos(y)) => [
            (cos_of(comb(x, y, -1).0), half),
            (cos_of(comb(x, y, 1).0), half),
        ],
        (Trig::Sin(x), Trig::Sin(y)) => [
            (cos_of(comb(x, y, -1).0), half),
            (cos_of(comb(x, y, 1).0), -half),
        ],
        // sin x cos y = ½ sin(x+y) + ½ sin(x−y)
        (Trig::Sin(x), Trig::Cos(y)) => [sin_of(comb(x, y, 1), half), sin_of(comb(x, y, -1), half)],
        // cos x sin y = ½ sin(y+x) + ½ sin(y−x)
        (Trig::Cos(x), Trig::Sin(y)) => [sin_of(comb(y, x, 1), half), sin_of(comb(y, x, -1), half)],
    }
}

impl<C: Coeff> Mul for &Series<C> {
    type Output = Series<C>;
    fn mul(self, o: &Series<C>) -> Series<C> {
        let mut out = Vec::with_capacity(self.terms.len() * o.terms.len() * 2);
        let mut st = store();
        for a in &self.terms {
            for b in &o.terms {
                let mono = Monomial(st.mono_mul(a.mono.0, b.mono.0));
                let c = a.coeff.mul(b.coeff);
                for (trig, r) in trig_product(&mut st, a.trig, b.trig) {
                    if !r.is_zero() {
                        out.push(Term {
                            trig,
                            mono,
                            coeff: c.mul(C::from_rational(r)),
                        });
                    }
                }
            }
        }
        drop(st);
        Series::from_terms(out)
    }
}

impl<C: Coeff> Mul for Series<C> {
    type Output = Series<C>;
    fn mul(self, o: Series<C>) -> Series<C> {
        &self * &o
    }
}

fn merge<C: Coeff>(a: &[Term<C>], b: &[Term<C>], sign: C) -> Vec<Term<C>> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let take_a =
            j == b.len() || (i < a.len() && (a[i].trig, a[i].mono) < (b[j].trig, b[j].mono));
        let take_b =
            i == a.len() || (j < b.len() && (b[j].trig, b[j].mono) < (a[i].trig, a[i].mono));
        if take_a {
            out.push(a[i]);
            i += 1;
        } else if take_b {
            out.push(Term {
                coeff: b[j].coeff.mul(sign),
                ..b[j]
            });
            j += 1;
        } else {
            let c = a[i].coeff.add(b[j].coeff.mul(sign));
            if !c.is_zero() {
                out.push(Term { coeff: c, ..a[i] });
            }
            i += 1;
            j += 1;
        }
    }
    out
}

impl<C: Coeff> Add for &Series<C> {
    type Output = Series<C>;
    fn add(self, o: &Series<C>) -> Series<C> {
        Series {
            terms: merge(&self.terms, &o.terms, C::one()),
        }
    }
}

impl<C: Coeff> Sub for &Series<C> {
    type Output = Series<C>;
    fn sub(self, o: &Series<C>) -> Series<C> {
        Series {
            terms: merge(&self.terms, &o.terms, C::one().neg()),
        }
    }
}

impl<C: Coeff> Add for Series<C> {
    type Output = Series<C>;
    fn add(self, o: Series<C>) -> Series<C> {
        &self + &o
    }
}

impl<C: Coeff> Sub for Series<C> {
    type Output = Series<C>;
    fn sub(self, o: Series<C>) -> Series<C> {
        &self - &o
    }
}

impl<C: Coeff> AddAssign<&Series<C>> for Series<C> {
    fn add_assign(&mut self, o: &Series<C>) {
        self.terms = merge(&self.terms, &o.terms, C::one());
    }
}

impl<C: Coeff> SubAssign<&Series<C>> for Series<C> {
    fn sub_assign(&mut self, o: &Series<C>) {
        self.terms = merge(&self.terms, &o.terms, C::one().neg());
    }
}

impl<C: Coeff> Neg for &Series<C> {
    type Output = Series<C>;
    fn neg(self) -> Series<C> {
        self.scale(C::one().neg())
    }
}

impl<C: Coeff> Neg for Series<C> {
    type Output = Series<C>;
    fn neg(self) -> Series<C> {
        -&self
    }
}

impl From<Rational> for Series<Rational> {
    fn from(r: Rational) -> Self {
        Series::constant(r)
    }
}

impl From<Symbol> for Series<Rational> {
    fn from(s: Symbol) -> Self {
        Series::symbol(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const NAMES: [&str; 4] = ["diff_a", "diff_b", "diff_c", "diff_d"];

    fn arbitrary_series() -> impl Strategy<Value = Series> {
        let term = (
            -5i128..=5,
            proptest::collection::vec((0..NAMES.len(), 1u32..=3), 0..4),
            proptest::collection::vec(-2i32..=2, 0..3),
        );
        proptest::collection::vec(term, 0..10).prop_map(|terms| {
            let mut s = Series::zero();
            for (c, factors, k) in terms {
                let f: Vec<(Symbol, u32)> = factors
                    .iter()
                    .map(|&(i, e)| (Symbol::new(NAMES[i]), e))
                    .collect();
                s += &Series::cos(&k)
                    .mul_monomial(Monomial::from_factors(&f))
                    .scale(Rational::integer(c));
            }
            s
        })
    }

    /// ∂/∂s term by term through the public monomial operations (the first
    /// implementation).
    fn reference_diff(s: &Series, x: Symbol) -> Series {
        Series::from_terms(
            s.terms()
                .iter()
                .filter(|t| t.mono.degree_in(x) > 0)
                .map(|t| {
                    let e = t.mono.degree_in(x);
                    Term {
                        trig: t.trig,
                        mono: t.mono.with_degree(x, e - 1),
                        coeff: t.coeff * Rational::integer(i128::from(e)),
                    }
                })
                .collect(),
        )
    }

    proptest! {
        #[test]
        fn diff_symbol_is_the_term_by_term_derivative(s in arbitrary_series()) {
            for name in ["diff_a", "diff_c", "diff_x"] {
                let x = Symbol::new(name);
                prop_assert_eq!(s.diff_symbol(x), reference_diff(&s, x));
            }
        }
    }

    #[test]
    fn diff_symbol_of_a_product() {
        let (a, b) = (Symbol::new("diff_a"), Symbol::new("diff_b"));
        // ∂/∂a of a³b cos q1 = 3a²b cos q1; ∂/∂b = a³ cos q1.
        let cos = Series::<Rational>::cos(&[1]);
        let s = cos.mul_monomial(Monomial::from_factors(&[(a, 3), (b, 1)]));
        let da = cos
            .mul_monomial(Monomial::from_factors(&[(a, 2), (b, 1)]))
            .scale(Rational::integer(3));
        assert_eq!(s.diff_symbol(a), da);
        assert_eq!(s.diff_symbol(b), cos.mul_monomial(Monomial::power(a, 3)));
        assert!(s.diff_symbol(Symbol::new("diff_x")).is_zero());
    }
}
