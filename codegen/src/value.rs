//! Signed straight-line values for emission: a value is either a known zero (skipped
//! wherever it would appear) or a token expression with a sign that is pushed into the
//! enclosing sum, so negative constants never cost a negation.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// A value in emitted code.
#[derive(Clone, Debug)]
pub enum Val {
    /// Exactly zero: the term is dropped.
    Zero,
    /// `±tok`.
    Term {
        /// Whether the value is the negation of `tok`.
        neg: bool,
        /// The expression (a variable, a literal, a field load, a product).
        tok: TokenStream,
        /// Whether `tok` is exactly the literal 1 (dropped from products).
        one: bool,
        /// Whether `tok` is a sum (needs parentheses as an operand of `*` or `-`).
        compound: bool,
    },
}

impl Val {
    /// A variable or other non-constant expression.
    pub fn var(tok: TokenStream) -> Val {
        Val::Term {
            neg: false,
            tok,
            one: false,
            compound: false,
        }
    }

    /// A numeric constant folded into a literal (sign kept apart).
    pub fn constant(v: f64) -> Val {
        if v == 0.0 {
            return Val::Zero;
        }
        let mag = v.abs();
        let lit = Literal::f64_unsuffixed(mag);
        Val::Term {
            neg: v < 0.0,
            tok: quote!(#lit),
            one: mag == 1.0,
            compound: false,
        }
    }

    /// The negation.
    pub fn negate(self) -> Val {
        match self {
            Val::Zero => Val::Zero,
            Val::Term {
                neg,
                tok,
                one,
                compound,
            } => Val::Term {
                neg: !neg,
                tok,
                one,
                compound,
            },
        }
    }

    /// The value as a complete expression (`0.0` for zero).
    pub fn expr(&self) -> TokenStream {
        match self {
            Val::Zero => quote!(0.0),
            Val::Term {
                neg: false, tok, ..
            } => tok.clone(),
            Val::Term {
                neg: true,
                tok,
                compound: true,
                ..
            } => quote!(-(#tok)),
            Val::Term { neg: true, tok, .. } => quote!(-#tok),
        }
    }
}

/// An unsuffixed integer literal (`3`, not `3usize`) for indices and lengths.
pub fn lit(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// The product of `factors` (zero if any factor is zero; literal ones dropped).
pub fn product(factors: Vec<Val>) -> Val {
    let mut neg = false;
    let mut toks: Vec<TokenStream> = Vec::new();
    let mut any_one = false;
    for f in factors {
        match f {
            Val::Zero => return Val::Zero,
            Val::Term {
                neg: n,
                tok,
                one,
                compound,
            } => {
                neg ^= n;
                if one {
                    any_one = true;
                } else if compound {
                    toks.push(quote!((#tok)));
                } else {
                    toks.push(tok);
                }
            }
        }
    }
    if toks.is_empty() {
        return if any_one {
            Val::Term {
                neg,
                tok: quote!(1.0),
                one: true,
                compound: false,
            }
        } else {
            Val::Zero
        };
    }
    let mut it = toks.into_iter();
    let first = it.next().expect("non-empty");
    let tok = it.fold(first, |acc, t| quote!(#acc * #t));
    Val::Term {
        neg,
        tok,
        one: false,
        compound: false,
    }
}

/// The sum of `terms`, zeros dropped, signs as `+`/`-`.
pub fn sum(terms: Vec<Val>) -> Val {
    let terms: Vec<Val> = terms
        .into_iter()
        .filter(|t| !matches!(t, Val::Zero))
        .collect();
    if terms.len() == 1 {
        return terms.into_iter().next().expect("one term");
    }
    let live: Vec<(bool, TokenStream)> = terms
        .into_iter()
        .filter_map(|t| match t {
            Val::Zero => None,
            Val::Term {
                neg,
                tok,
                compound: true,
                ..
            } => Some((neg, quote!((#tok)))),
            Val::Term { neg, tok, .. } => Some((neg, tok)),
        })
        .collect();
    let Some(((first_neg, first), rest)) = live.split_first() else {
        return Val::Zero;
    };
    if rest.is_empty() {
        return Val::Term {
            neg: *first_neg,
            tok: first.clone(),
            one: false,
            compound: false,
        };
    }
    // If the first term is negative and a later one is positive, lead with that one.
    let mut order: Vec<&(bool, TokenStream)> = live.iter().collect();
    if *first_neg && let Some(pos) = order.iter().position(|t| !t.0) {
        let p = order.remove(pos);
        order.insert(0, p);
    }
    let lead_neg = order[0].0;
    let mut out = order[0].1.clone();
    for (n, t) in &order[1..] {
        // When every term is negative, emit −(a + b + …) as a negated sum.
        let op = if *n == lead_neg { quote!(+) } else { quote!(-) };
        out = quote!(#out #op #t);
    }
    Val::Term {
        neg: lead_neg,
        tok: out,
        one: false,
        compound: true,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(v: &Val) -> String {
        v.expr().to_string()
    }

    #[test]
    fn zeros_vanish_and_signs_move_into_sums() {
        let a = Val::var(quote!(a));
        let b = Val::var(quote!(b));
        assert!(matches!(product(vec![a.clone(), Val::Zero]), Val::Zero));
        assert_eq!(
            show(&product(vec![Val::constant(-2.0), a.clone()])),
            "- 2.0 * a"
        );
        assert_eq!(
            show(&sum(vec![
                a.clone(),
                product(vec![Val::constant(-2.0), b.clone()])
            ])),
            "a - 2.0 * b"
        );
        assert_eq!(show(&sum(vec![a.clone().negate(), b.clone()])), "b - a");
        let ab = sum(vec![a.clone(), b.clone()]);
        assert_eq!(show(&product(vec![ab, a.clone()])), "(a + b) * a");
        assert_eq!(
            show(&sum(vec![a.clone().negate(), b.clone().negate()])),
            "- (a + b)"
        );
        assert_eq!(show(&product(vec![Val::constant(1.0), a])), "a");
    }
}
