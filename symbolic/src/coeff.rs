//! The coefficient field of a series: exact [`Rational`] for derivations, `f64` once
//! numeric parameter values have been bound.

use crate::Rational;
use std::fmt::{Debug, Display};

/// A field of series coefficients. `is_zero` must be exact: a term whose coefficient
/// is zero is dropped, which is what makes zero structural.
pub trait Coeff: Copy + PartialEq + Debug + Display + Send + Sync + 'static {
    /// Additive identity.
    fn zero() -> Self;
    /// Multiplicative identity.
    fn one() -> Self;
    /// Exactly zero.
    fn is_zero(&self) -> bool;
    /// Sum.
    fn add(self, o: Self) -> Self;
    /// Product.
    fn mul(self, o: Self) -> Self;
    /// Negation.
    fn neg(self) -> Self;
    /// Embedding of an exact rational.
    fn from_rational(r: Rational) -> Self;
    /// Nearest `f64`.
    fn to_f64(self) -> f64;
    /// Whether the coefficient is below zero (its nearest `f64` is, by default).
    fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }
    /// The reduced fraction (numerator, positive denominator) of an exact coefficient,
    /// for printers that typeset fractions; `None` (the default) for a floating-point one.
    fn fraction(self) -> Option<(i128, i128)> {
        None
    }
}

impl Coeff for Rational {
    fn zero() -> Self {
        Rational::ZERO
    }
    fn one() -> Self {
        Rational::ONE
    }
    fn is_zero(&self) -> bool {
        Rational::is_zero(*self)
    }
    fn add(self, o: Self) -> Self {
        self + o
    }
    fn mul(self, o: Self) -> Self {
        self * o
    }
    fn neg(self) -> Self {
        -self
    }
    fn from_rational(r: Rational) -> Self {
        r
    }
    fn to_f64(self) -> f64 {
        Rational::to_f64(self)
    }
    fn is_negative(self) -> bool {
        self.numer() < 0
    }
    fn fraction(self) -> Option<(i128, i128)> {
        Some((self.numer(), self.denom()))
    }
}

impl Coeff for f64 {
    fn zero() -> Self {
        0.0
    }
    fn one() -> Self {
        1.0
    }
    fn is_zero(&self) -> bool {
        *self == 0.0
    }
    fn add(self, o: Self) -> Self {
        self + o
    }
    fn mul(self, o: Self) -> Self {
        self * o
    }
    fn neg(self) -> Self {
        -self
    }
    fn from_rational(r: Rational) -> Self {
        r.to_f64()
    }
    fn to_f64(self) -> f64 {
        self
    }
}
