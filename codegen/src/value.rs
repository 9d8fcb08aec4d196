//! Signed straight-line values for emission: a value is either a known zero (skipped
//! wherever it would appear) or a token expression with a sign that is pushed into the
//! enclosing sum, so negative constants never cost a negation.
//!
//! Every value also carries an estimate of when it is ready (in cycles from the call:
//! a multiplication adds [`MUL`], an addition [`ADD`], a division [`DIV`]), and a sum
//! combines its terms earliest-ready first (Huffman's rule on ready times): the terms
//! that wait on long chains, such as products of the longest angle sums, enter last,
//! and equally ready terms pair up in a balanced tree instead of one long chain. The
//! operation count is unchanged; only the association of the additions is chosen.
//!
//! A product meeting a sum is written as one fused call, `mul_add(a, b, c)` = a·b + c,
//! `mul_sub(a, b, c)` = a·b − c or `neg_mul_add(a, b, c)` = c − a·b: helpers the module
//! defines as one FMA instruction where the target has FMA and as the plain operations
//! elsewhere (so the bits there are those of `a * b + c`).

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
        /// The number, when `±tok` is a folded constant.
        value: Option<f64>,
        /// Estimated cycles from the call until the value is ready.
        ready: u32,
        /// For a product `l * r` (before its sign): the two operands and when both are
        /// ready, so that a sum can fuse it into a multiply-add.
        factors: Option<Box<Factors>>,
    },
}

/// The last multiplication of a product: `left * right`, each side as a complete
/// expression (a sum not parenthesized: the side is an argument of the fused call).
#[derive(Clone, Debug)]
pub struct Factors {
    left: TokenStream,
    right: TokenStream,
    ready: u32,
}

/// Estimated latency of a floating-point multiplication, cycles.
pub const MUL: u32 = 4;
/// Estimated latency of a floating-point addition, cycles.
pub const ADD: u32 = 2;
/// Estimated latency of a floating-point division, cycles.
pub const DIV: u32 = 14;

impl Val {
    /// A variable or other non-constant expression.
    pub fn var(tok: TokenStream) -> Val {
        Val::var_at(tok, 0)
    }

    /// A variable or other non-constant expression that is ready after `ready` cycles.
    pub fn var_at(tok: TokenStream, ready: u32) -> Val {
        Val::Term {
            neg: false,
            tok,
            one: false,
            compound: false,
            value: None,
            ready,
            factors: None,
        }
    }

    /// Estimated cycles until the value is ready (0 for zero and constants).
    pub fn ready(&self) -> u32 {
        match self {
            Val::Zero => 0,
            Val::Term { ready, .. } => *ready,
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
            value: Some(v),
            ready: 0,
            factors: None,
        }
    }

    /// Whether the value is one identifier, unnegated (a variable already bound).
    pub fn is_plain_variable(&self) -> bool {
        match self {
            Val::Term {
                neg: false, tok, ..
            } => {
                let mut it = tok.clone().into_iter();
                matches!(
                    (it.next(), it.next()),
                    (Some(proc_macro2::TokenTree::Ident(_)), None)
                )
            }
            _ => false,
        }
    }

    /// The number, if the value is a folded constant (zero included).
    pub fn constant_value(&self) -> Option<f64> {
        match self {
            Val::Zero => Some(0.0),
            Val::Term { value, .. } => *value,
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
                value,
                ready,
                factors,
            } => Val::Term {
                neg: !neg,
                tok,
                one,
                compound,
                value: value.map(|v| -v),
                ready,
                factors,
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

/// The product of `factors` (zero if any factor is zero; literal ones dropped),
/// multiplied left to right.
pub fn product(factors: Vec<Val>) -> Val {
    let mut neg = false;
    // Each factor as written and whether it is a sum (parenthesized as an operand of `*`).
    let mut toks: Vec<(TokenStream, bool, u32)> = Vec::new();
    let mut any_one = false;
    for f in factors {
        match f {
            Val::Zero => return Val::Zero,
            Val::Term {
                neg: n,
                tok,
                one,
                compound,
                ready,
                ..
            } => {
                neg ^= n;
                if one {
                    any_one = true;
                } else {
                    toks.push((tok, compound, ready));
                }
            }
        }
    }
    let operand = |(tok, compound): (TokenStream, bool)| {
        if compound { quote!((#tok)) } else { tok }
    };
    if toks.is_empty() {
        return if any_one {
            Val::Term {
                neg,
                tok: quote!(1.0),
                one: true,
                compound: false,
                value: Some(if neg { -1.0 } else { 1.0 }),
                ready: 0,
                factors: None,
            }
        } else {
            Val::Zero
        };
    }
    let (last, last_compound, last_ready) = toks.pop().expect("non-empty");
    if toks.is_empty() {
        // One factor (times literal ones): the factor itself, a sum still a sum.
        return Val::Term {
            neg,
            tok: last,
            one: false,
            compound: last_compound,
            value: None,
            ready: last_ready,
            factors: None,
        };
    }
    // The left side of the last multiplication as an operand of `*` (its sums
    // parenthesized) and as a complete expression (a lone sum bare).
    let left_alone = toks.len() == 1;
    let mut it = toks.into_iter();
    let (first, first_compound, first_ready) = it.next().expect("non-empty");
    let first_bare = first.clone();
    let (left, left_ready) = it.fold(
        (operand((first, first_compound)), first_ready),
        |(acc, ra), (t, c, rt)| {
            let t = operand((t, c));
            (quote!(#acc * #t), ra.max(rt) + MUL)
        },
    );
    let ready = left_ready.max(last_ready);
    let right = operand((last.clone(), last_compound));
    let tok = quote!(#left * #right);
    let factors = Factors {
        left: if left_alone { first_bare } else { left },
        right: last,
        ready,
    };
    Val::Term {
        neg,
        tok,
        one: false,
        compound: false,
        value: None,
        ready: ready + MUL,
        factors: Some(Box::new(factors)),
    }
}

/// One operand of a sum being combined: `±tok`, ready at `ready`, `pos` its place
/// among the terms (ties and the written order follow the caller's order).
struct Operand {
    neg: bool,
    tok: TokenStream,
    compound: bool,
    ready: u32,
    pos: usize,
    factors: Option<Box<Factors>>,
}

/// `x ± y` with the sign pushed outwards: `a + b`, `a − b`, `−(a + b)`, a product among
/// them fused into a multiply-add (the later-ready one if both are products).
fn combine(x: Operand, y: Operand) -> Operand {
    let fuse_x = match (&x.factors, &y.factors) {
        (Some(fx), Some(fy)) => Some(fx.ready >= fy.ready),
        (Some(_), None) => Some(true),
        (None, Some(_)) => Some(false),
        (None, None) => None,
    };
    if let Some(fuse_x) = fuse_x {
        let (p, c) = if fuse_x { (x, y) } else { (y, x) };
        let f = p.factors.expect("a product");
        let (l, r, ct) = (f.left, f.right, c.tok);
        // ±(l·r) ± c with the outer sign that of the product.
        let (neg, tok) = match (p.neg, c.neg) {
            (false, false) => (false, quote!(mul_add(#l, #r, #ct))),
            (false, true) => (false, quote!(mul_sub(#l, #r, #ct))),
            (true, false) => (false, quote!(neg_mul_add(#l, #r, #ct))),
            (true, true) => (true, quote!(mul_add(#l, #r, #ct))),
        };
        return Operand {
            neg,
            tok,
            compound: false,
            ready: f.ready.max(c.ready) + MUL,
            pos: p.pos.min(c.pos),
            factors: None,
        };
    }
    // Written in the caller's order, except that a negative term never leads a
    // positive one (no negation for `−a + b`: `b − a`).
    let (l, r) = if x.pos <= y.pos { (x, y) } else { (y, x) };
    let (l, r) = if l.neg && !r.neg { (r, l) } else { (l, r) };
    let rt = if r.compound {
        let t = &r.tok;
        quote!((#t))
    } else {
        r.tok
    };
    let lt = l.tok;
    let tok = if l.neg == r.neg {
        quote!(#lt + #rt)
    } else {
        quote!(#lt - #rt)
    };
    Operand {
        neg: l.neg,
        tok,
        compound: true,
        ready: l.ready.max(r.ready) + ADD,
        pos: l.pos.min(r.pos),
        factors: None,
    }
}

/// The sum of `terms`, zeros dropped, signs as `+`/`-`, constants folded, combined
/// earliest-ready first (see the module docs).
pub fn sum(terms: Vec<Val>) -> Val {
    let terms: Vec<Val> = terms
        .into_iter()
        .filter(|t| !matches!(t, Val::Zero))
        .collect();
    // Two or more folded constants become one, in front (baked mode: parameter-only
    // sums such as a pivot of M^θ + Λ^θ).
    let terms: Vec<Val> = if terms
        .iter()
        .filter(|t| t.constant_value().is_some())
        .count()
        > 1
    {
        let (constants, others): (Vec<Val>, Vec<Val>) = terms
            .into_iter()
            .partition(|t| t.constant_value().is_some());
        let total = constants
            .iter()
            .filter_map(Val::constant_value)
            .fold(0.0, |a, b| a + b);
        std::iter::once(Val::constant(total))
            .chain(others)
            .filter(|t| !matches!(t, Val::Zero))
            .collect()
    } else {
        terms
    };
    if terms.len() <= 1 {
        return terms.into_iter().next().unwrap_or(Val::Zero);
    }
    let mut pending: Vec<Operand> = terms
        .into_iter()
        .enumerate()
        .filter_map(|(pos, t)| match t {
            Val::Zero => None,
            Val::Term {
                neg,
                tok,
                compound,
                ready,
                factors,
                ..
            } => Some(Operand {
                neg,
                tok,
                compound,
                ready,
                pos,
                factors,
            }),
        })
        .collect();
    while pending.len() > 1 {
        // The two earliest-ready operands (ties: the caller's order).
        pending.sort_by_key(|o| (o.ready, o.pos));
        let x = pending.remove(0);
        let y = pending.remove(0);
        pending.push(combine(x, y));
    }
    let o = pending.pop().expect("two or more terms");
    Val::Term {
        neg: o.neg,
        tok: o.tok,
        one: false,
        compound: o.compound,
        value: None,
        ready: o.ready,
        factors: None,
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
            "neg_mul_add (2.0 , b , a)"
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

    #[test]
    fn products_in_sums_become_fused_calls_with_their_signs() {
        let v = |n: &str| Val::var(n.parse().unwrap());
        let ab = || product(vec![v("a"), v("b")]);
        assert_eq!(show(&sum(vec![ab(), v("c")])), "mul_add (a , b , c)");
        assert_eq!(
            show(&sum(vec![ab(), v("c").negate()])),
            "mul_sub (a , b , c)"
        );
        assert_eq!(
            show(&sum(vec![ab().negate(), v("c")])),
            "neg_mul_add (a , b , c)"
        );
        assert_eq!(
            show(&sum(vec![ab().negate(), v("c").negate()])),
            "- mul_add (a , b , c)"
        );
        // A longer product fuses its last multiplication; of two products, the one
        // ready later is fused and the other computed first.
        let abc = product(vec![v("a"), v("b"), v("c")]);
        assert_eq!(show(&sum(vec![abc, v("d")])), "mul_add (a * b , c , d)");
        let late = product(vec![ab(), v("e")]);
        assert_eq!(
            show(&sum(vec![product(vec![v("x"), v("y")]), late])),
            "mul_add (a * b , e , x * y)"
        );
        // A plain sum stays a sum.
        assert_eq!(show(&sum(vec![v("a"), v("b")])), "a + b");
        // A sum is parenthesized as an operand of `*`, not as an argument of the fused
        // call (where parentheses would be redundant).
        let ab_sum = || sum(vec![v("a"), v("b")]);
        assert_eq!(show(&product(vec![ab_sum(), v("c")])), "(a + b) * c");
        assert_eq!(
            show(&sum(vec![product(vec![v("c"), ab_sum()]), v("d")])),
            "mul_add (c , a + b , d)"
        );
        assert_eq!(
            show(&sum(vec![product(vec![ab_sum(), v("c")]), v("d")])),
            "mul_add (a + b , c , d)"
        );
        // A longer left side keeps its products' parentheses.
        assert_eq!(
            show(&sum(vec![product(vec![ab_sum(), v("e"), v("c")]), v("d")])),
            "mul_add ((a + b) * e , c , d)"
        );
        // A lone sum times literal ones is still a sum: negated, it is parenthesized.
        assert_eq!(
            show(&product(vec![Val::constant(-1.0), ab_sum()])),
            "- (a + b)"
        );
    }
}
