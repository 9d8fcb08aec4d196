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

/// gcd(|a|, |b|), with gcd(0, 0) = 0. Coefficients fit in 64 bits almost always, and
/// there the binary algorithm on `u64` runs several times faster than Euclid's on `i128`,
/// whose every `%` is a library call; the 128-bit path remains for the rest.
#[track_caller]
fn gcd(a: i128, b: i128) -> i128 {
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    let g = match (u64::try_from(a), u64::try_from(b)) {
        (Ok(a), Ok(b)) => u128::from(binary_gcd(a, b)),
        _ => {
            let (mut a, mut b) = (a, b);
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        }
    };
    checked(i128::try_from(g).ok())
}

/// Stein's binary gcd: strips common factors of two, then subtracts odd from odd.
fn binary_gcd(mut a: u64, mut b: u64) -> u64 {
    if a == 0 || b == 0 {
        return a | b;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

/// `a / g` for a positive divisor `g` of `a`, in 64-bit arithmetic when both fit.
fn div_exact(a: i128, g: i128) -> i128 {
    match (i64::try_from(a), i64::try_from(g)) {
        (Ok(a), Ok(g)) => i128::from(a / g),
        _ => a / g,
    }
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
        let (mut n, mut d) = (div_exact(num, g), div_exact(den, g));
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
        let l = div_exact(self.den, g);
        let r = div_exact(o.den, g);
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
    /// (a/b)(c/d) = (a/g₁)(c/g₂) / ((b/g₂)(d/g₁)) with g₁ = gcd(a, d), g₂ = gcd(c, b): for
    /// reduced operands this is reduced already (and zero comes out as 0/1).
    #[track_caller]
    fn mul(self, o: Rational) -> Rational {
        // All four parts in 64 bits (the usual case): 64-bit gcds, divisions only by a
        // common factor other than one, and a 128-bit product that cannot overflow.
        let narrow = |x: i128| i64::try_from(x).ok();
        if let (Some(a), Some(b), Some(c), Some(d)) = (
            narrow(self.num),
            narrow(self.den),
            narrow(o.num),
            narrow(o.den),
        ) {
            let cancel = |x: i64, y: i64| {
                // y is a positive denominator, so the gcd is in 1..=y.
                let g = binary_gcd(x.unsigned_abs(), y.unsigned_abs()) as i64;
                if g > 1 { (x / g, y / g) } else { (x, y) }
            };
            let ((a, d), (c, b)) = (cancel(a, d), cancel(c, b));
            return Rational {
                num: i128::from(a) * i128::from(c),
                den: i128::from(b) * i128::from(d),
            };
        }
        let g1 = gcd(self.num, o.den).max(1);
        let g2 = gcd(o.num, self.den).max(1);
        Rational {
            num: checked(div_exact(self.num, g1).checked_mul(div_exact(o.num, g2))),
            den: checked(div_exact(self.den, g2).checked_mul(div_exact(o.den, g1))),
        }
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
    /// `num` or `num/den`. Coefficients of mechanics fit in 64 bits, whose formatting
    /// is several times cheaper than 128-bit formatting: printers write millions.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (i64::try_from(self.num), i64::try_from(self.den)) {
            (Ok(n), Ok(1)) => write!(f, "{n}"),
            (Ok(n), Ok(d)) => write!(f, "{n}/{d}"),
            _ if self.den == 1 => write!(f, "{}", self.num),
            _ => write!(f, "{}/{}", self.num, self.den),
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

    /// The arithmetic as first written: Euclid on `i128`, every result through `new`.
    fn reference_new(num: i128, den: i128) -> Option<(i128, i128)> {
        let (mut a, mut b) = (num.checked_abs()?, den.checked_abs()?);
        while b != 0 {
            (a, b) = (b, a % b);
        }
        let g = a.max(1);
        let (n, d) = (num / g, den / g);
        Some(if d < 0 { (-n, -d) } else { (n, d) })
    }

    fn parts(r: Rational) -> (i128, i128) {
        (r.numer(), r.denom())
    }

    /// Integers of every size the fast paths distinguish: small, near 2⁶³, past 2⁶⁴.
    fn integer() -> impl proptest::strategy::Strategy<Value = i128> {
        use proptest::prelude::*;
        prop_oneof![
            -1000i128..=1000,
            -(1i128 << 63)..=(1i128 << 63),
            -(1i128 << 90)..=(1i128 << 90),
        ]
    }

    proptest::proptest! {
        #[test]
        fn fast_paths_agree_with_the_reference(
            a in integer(), b in integer(), c in integer(), d in integer(),
        ) {
            proptest::prop_assume!(b != 0 && d != 0);
            let x = Rational::new(a, b);
            let y = Rational::new(c, d);
            proptest::prop_assert_eq!(Some(parts(x)), reference_new(a, b));
            let product = x.numer().checked_mul(y.numer()).zip(x.denom().checked_mul(y.denom()));
            if let Some((n, m)) = product {
                proptest::prop_assert_eq!(Some(parts(x * y)), reference_new(n, m));
            }
            let sum = x
                .numer()
                .checked_mul(y.denom())
                .zip(y.numer().checked_mul(x.denom()))
                .and_then(|(p, q)| p.checked_add(q))
                .zip(x.denom().checked_mul(y.denom()));
            if let Some((n, m)) = sum {
                proptest::prop_assert_eq!(Some(parts(x + y)), reference_new(n, m));
            }
        }
    }

    #[test]
    fn zero_products_are_canonical() {
        let z = Rational::ZERO * Rational::new(3, 7);
        assert_eq!(z, Rational::ZERO);
        assert_eq!(Rational::new(-5, 9) * Rational::ZERO, Rational::ZERO);
        assert_eq!(Rational::new(2, 3) * Rational::new(3, 2), Rational::ONE);
        assert_eq!(
            Rational::new(-2, 3) * Rational::new(9, -4),
            Rational::new(3, 2)
        );
    }

    /// Display has a 64-bit fast path; past 64 bits it prints the same way.
    #[test]
    fn display_beyond_64_bits() {
        let big = 1i128 << 70; // 2⁷⁰ = 1180591620717411303424
        assert_eq!(
            Rational::integer(-big).to_string(),
            "-1180591620717411303424"
        );
        assert_eq!(
            Rational::new(3, big).to_string(),
            "3/1180591620717411303424"
        );
        assert_eq!(
            Rational::new(big + 1, 2).to_string(),
            "1180591620717411303425/2"
        );
        let edge = i128::from(i64::MIN);
        assert_eq!(Rational::integer(edge).to_string(), "-9223372036854775808");
        assert_eq!(Rational::integer(1).to_string(), "1");
    }

    #[test]
    #[should_panic(expected = "overflow")]
    fn overflow_is_reported_not_wrapped() {
        let big = Rational::integer(i128::MAX / 2 + 1);
        let _ = big + big;
    }
}
