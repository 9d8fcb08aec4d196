//! The atoms of a Poisson series: symbols, monomials over symbols, and harmonics
//! (cos or sin of an integer combination of joint angles).

use crate::store::store;
use std::cmp::Ordering;
use std::fmt;

/// A named scalar symbol: a physical parameter (mass `m1`, length `L1`, speed `U`, …),
/// a joint rate `qd1` or a joint acceleration `qdd1`. Joint *angles* are not symbols:
/// they enter only through [`Harmonic`]s.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct Symbol(pub(crate) u32);

impl Symbol {
    /// The symbol with this name (created on first use; the same name always gives the
    /// same symbol).
    pub fn new(name: &str) -> Symbol {
        Symbol(store().symbols.intern(name.to_string()))
    }

    /// The symbol's name.
    pub fn name(self) -> String {
        store().symbols.get(self.0).as_ref().clone()
    }
}

impl fmt::Display for Symbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// A product of symbols raised to positive integer powers (the unit monomial is `1`).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct Monomial(pub(crate) u32);

impl Monomial {
    /// The empty product, 1.
    pub const ONE: Monomial = Monomial(0);

    /// `s^e` (the unit monomial when `e` is zero).
    pub fn power(s: Symbol, e: u32) -> Monomial {
        if e == 0 {
            return Monomial::ONE;
        }
        Monomial(store().monomials.intern(vec![(s.0, e)]))
    }

    /// The monomial from (symbol, exponent) pairs; zero exponents are dropped and
    /// repeated symbols multiplied.
    pub fn from_factors(factors: &[(Symbol, u32)]) -> Monomial {
        let mut m = Monomial::ONE;
        for &(s, e) in factors {
            m = m * Monomial::power(s, e);
        }
        m
    }

    /// The (symbol, exponent) factors, sorted by symbol handle.
    pub fn factors(self) -> Vec<(Symbol, u32)> {
        store()
            .monomials
            .get(self.0)
            .iter()
            .map(|&(s, e)| (Symbol(s), e))
            .collect()
    }

    /// Exponent of `s` in this monomial.
    pub fn degree_in(self, s: Symbol) -> u32 {
        store()
            .monomials
            .get(self.0)
            .iter()
            .find(|f| f.0 == s.0)
            .map_or(0, |f| f.1)
    }

    /// Total degree.
    pub fn degree(self) -> u32 {
        store().monomials.get(self.0).iter().map(|f| f.1).sum()
    }

    /// This monomial with the exponent of `s` set to `e`.
    pub fn with_degree(self, s: Symbol, e: u32) -> Monomial {
        let rest: Vec<(u32, u32)> = store()
            .monomials
            .get(self.0)
            .iter()
            .copied()
            .filter(|f| f.0 != s.0)
            .collect();
        let base = Monomial(store().monomials.intern(rest));
        base * Monomial::power(s, e)
    }

    /// Whether this is the unit monomial.
    pub fn is_one(self) -> bool {
        self.0 == 0
    }

    /// Content order: total degree, then factors by symbol name (stable across runs).
    pub fn cmp_content(self, other: Monomial) -> Ordering {
        if self == other {
            return Ordering::Equal;
        }
        let key = |m: Monomial| -> (u32, Vec<(String, u32)>) {
            let mut f: Vec<(String, u32)> = m
                .factors()
                .into_iter()
                .map(|(s, e)| (s.name(), e))
                .collect();
            f.sort();
            (m.degree(), f)
        };
        key(self).cmp(&key(other))
    }
}

impl std::ops::Mul for Monomial {
    type Output = Monomial;
    fn mul(self, o: Monomial) -> Monomial {
        Monomial(store().mono_mul(self.0, o.0))
    }
}

/// An integer vector `k` over the joint angles, naming the angle `k·q`. Canonical: the
/// last non-zero entry is positive, trailing zeros are dropped (so the same harmonic
/// has one handle whatever the chain length), and the zero vector is [`Harmonic::ZERO`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub struct Harmonic(pub(crate) u32);

impl Harmonic {
    /// The zero angle.
    pub const ZERO: Harmonic = Harmonic(0);

    /// Canonicalizes `k`; returns the harmonic and the sign (−1 when `k` was negated).
    pub fn canonical(k: &[i32]) -> (Harmonic, i32) {
        let (h, s) = store().canonical_harmonic(k.to_vec());
        (Harmonic(h), s)
    }

    /// The single joint angle q_j (0-based `j`).
    pub fn joint(j: usize) -> Harmonic {
        let mut k = vec![0; j + 1];
        k[j] = 1;
        Harmonic::canonical(&k).0
    }

    /// The contiguous sum q_a + … + q_b (0-based, inclusive), e.g. an absolute angle
    /// θ_b = q_0 + … + q_b or a relative angle θ_b − θ_(a−1).
    pub fn span(a: usize, b: usize) -> Harmonic {
        assert!(a <= b, "empty span of joint angles");
        let mut k = vec![0; b + 1];
        for v in &mut k[a..=b] {
            *v = 1;
        }
        Harmonic::canonical(&k).0
    }

    /// The coefficient vector (trailing zeros dropped).
    pub fn coefficients(self) -> Vec<i32> {
        store().harmonics.get(self.0).as_ref().clone()
    }

    /// Coefficient of joint angle `j`.
    pub fn coefficient(self, j: usize) -> i32 {
        store().harmonics.get(self.0).get(j).copied().unwrap_or(0)
    }

    /// Whether this is the zero angle.
    pub fn is_zero(self) -> bool {
        self.0 == 0
    }

    /// The angle's value at joint angles `q` (radians).
    pub fn angle(self, q: &[f64]) -> f64 {
        store()
            .harmonics
            .get(self.0)
            .iter()
            .zip(q)
            .map(|(&k, &x)| k as f64 * x)
            .sum()
    }

    /// Content order: number of joints involved, then lexicographic on the reversed vector.
    pub fn cmp_content(self, other: Harmonic) -> Ordering {
        let (a, b) = (self.coefficients(), other.coefficients());
        let nz = |v: &[i32]| v.iter().filter(|&&x| x != 0).count();
        (nz(&a), a.len(), a).cmp(&(nz(&b), b.len(), b))
    }
}

/// The trigonometric factor of a series term: 1, cos(k·q) or sin(k·q).
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, PartialOrd, Ord)]
pub enum Trig {
    /// The constant 1 (= cos 0).
    One,
    /// cos(k·q), k non-zero and canonical.
    Cos(Harmonic),
    /// sin(k·q), k non-zero and canonical.
    Sin(Harmonic),
}

impl Trig {
    /// The harmonic of this factor (zero for [`Trig::One`]).
    pub fn harmonic(self) -> Harmonic {
        match self {
            Trig::One => Harmonic::ZERO,
            Trig::Cos(h) | Trig::Sin(h) => h,
        }
    }

    /// Numeric value at joint angles `q`.
    pub fn eval(self, q: &[f64]) -> f64 {
        match self {
            Trig::One => 1.0,
            Trig::Cos(h) => h.angle(q).cos(),
            Trig::Sin(h) => h.angle(q).sin(),
        }
    }

    /// Content order for printing: 1, then cos before sin per harmonic.
    pub fn cmp_content(self, other: Trig) -> Ordering {
        let rank = |t: Trig| match t {
            Trig::One => 0,
            Trig::Cos(_) => 1,
            Trig::Sin(_) => 2,
        };
        self.harmonic()
            .cmp_content(other.harmonic())
            .then(rank(self).cmp(&rank(other)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbols_are_interned_by_name() {
        assert_eq!(Symbol::new("m1"), Symbol::new("m1"));
        assert_ne!(Symbol::new("m1"), Symbol::new("m2"));
        assert_eq!(Symbol::new("Lc3").name(), "Lc3");
    }

    #[test]
    fn monomials_multiply_by_adding_exponents() {
        let (a, b) = (Symbol::new("a_atom"), Symbol::new("b_atom"));
        let m = Monomial::power(a, 2) * Monomial::power(b, 1) * Monomial::power(a, 1);
        assert_eq!(m.degree_in(a), 3);
        assert_eq!(m.degree_in(b), 1);
        assert_eq!(m, Monomial::from_factors(&[(b, 1), (a, 3)]));
        assert_eq!(m.with_degree(a, 0), Monomial::power(b, 1));
    }

    #[test]
    fn harmonics_are_canonical() {
        let (h, s) = Harmonic::canonical(&[1, -1, 0, 0]);
        assert_eq!(s, -1);
        assert_eq!(h.coefficients(), vec![-1, 1]);
        assert_eq!(Harmonic::canonical(&[0, 0]).0, Harmonic::ZERO);
        assert_eq!(Harmonic::span(1, 2).coefficients(), vec![0, 1, 1]);
    }
}
