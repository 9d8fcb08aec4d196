//! Exact rational numbers, the coefficients of every symbolic expression.
//!
//! Mechanics of planar chains only ever produces small coefficients (products of
//! halves and small integers), so a reduced `i128` fraction is exact and fast. An
//! arithmetic overflow would mean an expression far outside that regime; it is an
//! invariant violation and panics with a message rather than silently wrapping.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// An exact, always-reduced fraction `num / den` with `den > 0`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub struct Rational {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

#[track_caller]
fn checked(v: Option<i128>) -> i128 {
    v.expect(
        "rational coefficient overflow: expression is outside the range the exact engine supports",
    )
}

impl Rational {
    /// Zero.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// One.
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// The fraction `num / den`, reduced.
    ///
    /// # Panics
    /// If `den` is zero (a programming error: no input-driven path divides by zero).
    #[track_caller]
    pub fn new(num: i128, den: i128) -> Rational {
        assert!(den != 0, "rational with zero denominator");
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        Rational { num: n, den: d }
    }

    /// The integer `n` as a rational.
    pub const fn integer(n: i128) -> Rational {
        Rational { num: n, den: 1 }
    }

    /// Numerator of the reduced fraction.
    pub fn numer(self) -> i128 {
        self.num
    }

    /// Denominator of the reduced fraction (always positive).
    pub fn denom(self) -> i128 {
        self.den
    }

    /// Whether this is exactly zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// Whether this is exactly one.
    pub fn is_one(self) -> bool {
        self.num == 1 && self.den == 1
    }

    /// Whether the denominator is one.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// Absolute value.
    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    /// Nearest double-precision value.
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// `self` raised to a non-negative integer power.
    pub fn pow(self, e: u32) -> Rational {
        let mut r = Rational::ONE;
        for _ in 0..e {
            r = r * self;
        }
        r
    }
}

impl Add for Rational {
    type Output = Rational;
    #[track_caller]
    fn add(self, o: Rational) -> Rational {
        if self.den == o.den {
            return Rational::new(checked(self.num.checked_add(o.num)), self.den);
        }
        let g = gcd(self.den, o.den);
        let l = self.den / g;
        let r = o.den / g;
        let n =
            checked(checked(self.num.checked_mul(r)).checked_add(checked(o.num.checked_mul(l))));
        Rational::new(n, checked(self.den.checked_mul(r)))
    }
}

impl Sub for Rational {
    type Output = Rational;
    #[track_caller]
    fn sub(self, o: Rational) -> Rational {
        self + (-o)
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }
}

impl Mul for Rational {
    type Output = Rational;
    #[track_caller]
    fn mul(self, o: Rational) -> Rational {
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        Rational::new(
            checked((self.num / g1).checked_mul(o.num / g2)),
            checked((self.den / g2).checked_mul(o.den / g1)),
        )
    }
}

impl Div for Rational {
    type Output = Rational;
    #[track_caller]
    fn div(self, o: Rational) -> Rational {
        assert!(!o.is_zero(), "rational division by zero");
        self * Rational::new(o.den, o.num)
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Rational {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.num * other.den).cmp(&(other.num * self.den))
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::integer(n as i128)
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduces_and_normalizes_sign() {
        assert_eq!(Rational::new(6, -4), Rational::new(-3, 2));
        assert_eq!(Rational::new(0, -7), Rational::ZERO);
        assert_eq!(Rational::new(-3, 2).denom(), 2);
    }

    #[test]
    fn field_operations_are_exact() {
        let a = Rational::new(1, 3);
        let b = Rational::new(1, 6);
        assert_eq!(a + b, Rational::new(1, 2));
        assert_eq!(a - b, Rational::new(1, 6));
        assert_eq!(a * b, Rational::new(1, 18));
        assert_eq!(a / b, Rational::integer(2));
        assert_eq!(Rational::new(-2, 3).pow(3), Rational::new(-8, 27));
        assert!(Rational::new(1, 3) < Rational::new(1, 2));
        assert_eq!(format!("{}", Rational::new(-3, 4)), "-3/4");
    }

    #[test]
    #[should_panic(expected = "overflow")]
    fn overflow_is_reported_not_wrapped() {
        let big = Rational::integer(i128::MAX / 2 + 1);
        let _ = big + big;
    }
}
