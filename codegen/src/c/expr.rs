//! C expressions: the straight-line subset of Rust the emitter writes (literals, variables,
//! indexing, fields, `+ - * /`, negation, the fused helpers), read from the parsed Rust
//! and printed as C with the parentheses the tree needs and no others.
//!
//! The tree is the Rust expression's own: every operation, its operands and their order
//! are kept, so the C performs exactly the Rust's floating-point operations (C99 and Rust
//! group `+ - * /` alike, left to right, and neither reassociates; C99 in ISO mode does not
//! contract `a * b + c` either).

use crate::EmitError;
use crate::OpCount;
use std::collections::HashMap;
use syn::{BinOp, Expr, Lit, UnOp};

/// A binary floating-point operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// `a + b`.
    Add,
    /// `a - b`.
    Sub,
    /// `a * b`.
    Mul,
    /// `a / b`.
    Div,
}

impl Op {
    fn symbol(self) -> &'static str {
        match self {
            Op::Add => "+",
            Op::Sub => "-",
            Op::Mul => "*",
            Op::Div => "/",
        }
    }

    fn precedence(self) -> u8 {
        match self {
            Op::Add | Op::Sub => ADDITIVE,
            Op::Mul | Op::Div => MULTIPLICATIVE,
        }
    }
}

const ADDITIVE: u8 = 1;
const MULTIPLICATIVE: u8 = 2;
const UNARY: u8 = 3;
const POSTFIX: u8 = 4;

/// An expression of the emitted C.
#[derive(Clone, Debug, PartialEq)]
pub enum CExpr {
    /// A number, as its decimal text (Rust's shortest round-trip digits, which a C
    /// compiler rounds to the same double) or an integer index.
    Number(String),
    /// A variable or argument, by its C name.
    Var(String),
    /// `base[index]`.
    Index(Box<CExpr>, Box<CExpr>),
    /// `base.field`, or `base->field` where `base` is a pointer.
    Field {
        /// The struct (or the pointer to it).
        base: Box<CExpr>,
        /// The member.
        field: String,
        /// Whether `base` is a pointer (`->`).
        pointer: bool,
    },
    /// `-x`.
    Neg(Box<CExpr>),
    /// `a op b`.
    Binary(Op, Box<CExpr>, Box<CExpr>),
    /// `f(args…)`: a helper of the emitted file or a libm function.
    Call(String, Vec<CExpr>),
}

/// The fused helpers of the emitted Rust (`a·b + c`, `a·b − c`, `c − a·b`), each one
/// multiplication and one addition with a single rounding; the C file defines them by
/// C99's `fma`.
pub const FUSED: [&str; 3] = ["mul_add", "mul_sub", "neg_mul_add"];

/// The joint friction's sign helpers of the emitted Rust (docs/generator.md §18): the
/// exact Coulomb law's sign and the smooth law's tanh(v/ω_s); the C file defines them
/// operation for operation as the Rust does.
pub const SIGNS: [&str; 2] = ["coulomb_sign", "smooth_sign"];

/// How the translation reads names: Rust variables to C names, and what `self` is.
pub struct Scope<'a> {
    /// Rust name → C name of the locals and arguments in scope.
    pub names: &'a HashMap<String, String>,
    /// The C expression `self` stands for (`params`, a pointer), if the function is a
    /// method.
    pub receiver: Option<&'a str>,
    /// Arguments that are pointers to a struct (`forebody`): their fields read with `->`.
    pub pointers: &'a [String],
}

fn unsupported(what: &str, e: &Expr) -> EmitError {
    let text = quote::ToTokens::to_token_stream(e).to_string();
    let short: String = text.chars().take(120).collect();
    EmitError::Derivation(format!(
        "the C emitter does not translate {what} `{short}` (the emitted Rust left its straight-line subset)"
    ))
}

impl CExpr {
    /// The C form of the Rust expression `e`.
    ///
    /// # Errors
    ///
    /// [`EmitError::Derivation`] for any construct outside the straight-line subset (a
    /// method call, a loop, an unknown function, a variable not in `scope`).
    pub fn from_rust(e: &Expr, scope: &Scope<'_>) -> Result<CExpr, EmitError> {
        Ok(match e {
            Expr::Lit(l) => match &l.lit {
                Lit::Float(f) => CExpr::Number(f.base10_digits().to_string()),
                Lit::Int(i) => CExpr::Number(i.base10_digits().to_string()),
                _ => return Err(unsupported("the literal", e)),
            },
            Expr::Path(p) => {
                let ident = p
                    .path
                    .get_ident()
                    .ok_or_else(|| unsupported("the path", e))?
                    .to_string();
                if ident == "self" {
                    let r = scope.receiver.ok_or_else(|| unsupported("`self` in", e))?;
                    CExpr::Var(r.to_string())
                } else {
                    CExpr::Var(
                        scope
                            .names
                            .get(&ident)
                            .ok_or_else(|| unsupported("the unbound name", e))?
                            .clone(),
                    )
                }
            }
            Expr::Paren(p) => CExpr::from_rust(&p.expr, scope)?,
            Expr::Group(g) => CExpr::from_rust(&g.expr, scope)?,
            Expr::Unary(u) => match u.op {
                UnOp::Neg(_) => CExpr::Neg(Box::new(CExpr::from_rust(&u.expr, scope)?)),
                _ => return Err(unsupported("the unary operator", e)),
            },
            Expr::Binary(b) => {
                let op = match b.op {
                    BinOp::Add(_) => Op::Add,
                    BinOp::Sub(_) => Op::Sub,
                    BinOp::Mul(_) => Op::Mul,
                    BinOp::Div(_) => Op::Div,
                    _ => return Err(unsupported("the operator", e)),
                };
                CExpr::Binary(
                    op,
                    Box::new(CExpr::from_rust(&b.left, scope)?),
                    Box::new(CExpr::from_rust(&b.right, scope)?),
                )
            }
            Expr::Index(i) => CExpr::Index(
                Box::new(CExpr::from_rust(&i.expr, scope)?),
                Box::new(CExpr::from_rust(&i.index, scope)?),
            ),
            Expr::Field(f) => {
                let field = match &f.member {
                    syn::Member::Named(n) => n.to_string(),
                    syn::Member::Unnamed(_) => return Err(unsupported("the tuple field", e)),
                };
                let is_self = matches!(&*f.base, Expr::Path(p) if p.path.is_ident("self"));
                let is_pointer = matches!(&*f.base, Expr::Path(p)
                    if p.path.get_ident().is_some_and(|i| scope.pointers.iter().any(|n| i == n)));
                CExpr::Field {
                    base: Box::new(CExpr::from_rust(&f.base, scope)?),
                    field,
                    pointer: is_self || is_pointer,
                }
            }
            Expr::Call(c) => {
                let name = match &*c.func {
                    Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                    _ => None,
                };
                match name {
                    Some(n) if FUSED.contains(&n.as_str()) && c.args.len() == 3 => {
                        let args = c
                            .args
                            .iter()
                            .map(|a| CExpr::from_rust(a, scope))
                            .collect::<Result<Vec<_>, _>>()?;
                        CExpr::Call(n, args)
                    }
                    Some(n) if SIGNS.contains(&n.as_str()) && c.args.len() == 1 => {
                        CExpr::Call(n, vec![CExpr::from_rust(&c.args[0], scope)?])
                    }
                    _ => return Err(unsupported("the call", e)),
                }
            }
            _ => return Err(unsupported("the expression", e)),
        })
    }

    fn precedence(&self) -> u8 {
        match self {
            CExpr::Binary(op, ..) => op.precedence(),
            CExpr::Neg(_) => UNARY,
            CExpr::Number(t) if t.starts_with('-') => UNARY,
            _ => POSTFIX,
        }
    }

    /// The C text, parenthesized only where the tree requires it.
    pub fn render(&self) -> String {
        let mut out = String::new();
        self.write(&mut out);
        out
    }

    fn write_operand(&self, out: &mut String, parens: bool) {
        if parens {
            out.push('(');
            self.write(out);
            out.push(')');
        } else {
            self.write(out);
        }
    }

    fn write(&self, out: &mut String) {
        match self {
            CExpr::Number(t) | CExpr::Var(t) => out.push_str(t),
            CExpr::Index(base, index) => {
                base.write_operand(out, base.precedence() < POSTFIX);
                out.push('[');
                index.write(out);
                out.push(']');
            }
            CExpr::Field {
                base,
                field,
                pointer,
            } => {
                base.write_operand(out, base.precedence() < POSTFIX);
                out.push_str(if *pointer { "->" } else { "." });
                out.push_str(field);
            }
            CExpr::Neg(x) => {
                out.push('-');
                // `-(-x)`, never the decrement `--x`.
                let parens = x.precedence() < POSTFIX;
                x.write_operand(out, parens);
            }
            CExpr::Binary(op, l, r) => {
                let p = op.precedence();
                l.write_operand(out, l.precedence() < p);
                out.push(' ');
                out.push_str(op.symbol());
                out.push(' ');
                // Left-associative: an equal-precedence right operand keeps its grouping.
                r.write_operand(out, r.precedence() <= p);
            }
            CExpr::Call(f, args) => {
                out.push_str(f);
                out.push('(');
                for (k, a) in args.iter().enumerate() {
                    if k > 0 {
                        out.push_str(", ");
                    }
                    a.write(out);
                }
                out.push(')');
            }
        }
    }

    /// Adds this expression's floating-point operations to `count` with the Rust
    /// emitter's rules (a subtraction is an addition, a negation is free, a fused helper
    /// is one multiplication and one addition). Index arithmetic is not counted: indices
    /// are integer literals.
    pub fn count(&self, count: &mut OpCount) {
        match self {
            CExpr::Number(_) | CExpr::Var(_) => {}
            CExpr::Index(b, _) => b.count(count),
            CExpr::Field { base, .. } => base.count(count),
            CExpr::Neg(x) => x.count(count),
            CExpr::Binary(op, l, r) => {
                match op {
                    Op::Add | Op::Sub => count.add += 1,
                    Op::Mul => count.mul += 1,
                    Op::Div => count.div += 1,
                }
                l.count(count);
                r.count(count);
            }
            CExpr::Call(f, args) => {
                if FUSED.contains(&f.as_str()) {
                    count.add += 1;
                    count.mul += 1;
                }
                for a in args {
                    a.count(count);
                }
            }
        }
    }

    /// Whether the expression reads any of `names` (as a variable).
    pub fn reads_any(&self, names: &[String]) -> bool {
        match self {
            CExpr::Number(_) => false,
            CExpr::Var(v) => names.iter().any(|n| n == v),
            CExpr::Index(b, i) => b.reads_any(names) || i.reads_any(names),
            CExpr::Field { base, .. } => base.reads_any(names),
            CExpr::Neg(x) => x.reads_any(names),
            CExpr::Binary(_, l, r) => l.reads_any(names) || r.reads_any(names),
            CExpr::Call(_, args) => args.iter().any(|a| a.reads_any(names)),
        }
    }

    /// Adds the names of the helpers this expression calls to `used`.
    pub fn calls(&self, used: &mut std::collections::BTreeSet<String>) {
        match self {
            CExpr::Number(_) | CExpr::Var(_) => {}
            CExpr::Index(b, i) => {
                b.calls(used);
                i.calls(used);
            }
            CExpr::Field { base, .. } => base.calls(used),
            CExpr::Neg(x) => x.calls(used),
            CExpr::Binary(_, l, r) => {
                l.calls(used);
                r.calls(used);
            }
            CExpr::Call(f, args) => {
                used.insert(f.clone());
                for a in args {
                    a.calls(used);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(rust: &str) -> String {
        let names: HashMap<String, String> = ["a", "b", "c", "d", "q"]
            .iter()
            .map(|n| (n.to_string(), n.to_string()))
            .collect();
        let scope = Scope {
            names: &names,
            receiver: Some("params"),
            pointers: &[],
        };
        let e: Expr = syn::parse_str(rust).unwrap();
        CExpr::from_rust(&e, &scope).unwrap().render()
    }

    #[test]
    fn the_tree_keeps_its_grouping_with_the_fewest_parentheses() {
        assert_eq!(c("a - b - c"), "a - b - c");
        assert_eq!(c("a - (b - c)"), "a - (b - c)");
        assert_eq!(c("(a + b) * c"), "(a + b) * c");
        assert_eq!(c("a * (b * c)"), "a * (b * c)");
        assert_eq!(c("a / (b * c)"), "a / (b * c)");
        assert_eq!(c("-(a + b)"), "-(a + b)");
        assert_eq!(c("-(-a)"), "-(-a)");
        assert_eq!(c("a - -b"), "a - -b");
        assert_eq!(c("-a * b"), "-a * b");
        assert_eq!(c("-(a * b)"), "-(a * b)");
        assert_eq!(
            c("-mul_add(a, b, neg_mul_add(c, d, 0.5))"),
            "-mul_add(a, b, neg_mul_add(c, d, 0.5))"
        );
        assert_eq!(c("self.mu[0][1] * q[2]"), "params->mu[0][1] * q[2]");
        assert_eq!(c("1.0 / (a + 1e-5)"), "1.0 / (a + 1e-5)");
    }

    #[test]
    fn counts_follow_the_rust_rules() {
        let names: HashMap<String, String> = ["a", "b", "c"]
            .iter()
            .map(|n| (n.to_string(), n.to_string()))
            .collect();
        let scope = Scope {
            names: &names,
            receiver: None,
            pointers: &[],
        };
        let e: Expr = syn::parse_str("-mul_sub(a, b, c) + a * b / c - -a").unwrap();
        let mut n = OpCount::default();
        CExpr::from_rust(&e, &scope).unwrap().count(&mut n);
        assert_eq!((n.add, n.mul, n.div, n.trig), (3, 2, 1, 0));
    }

    #[test]
    fn what_is_outside_the_subset_is_an_error() {
        let names = HashMap::new();
        let scope = Scope {
            names: &names,
            receiver: None,
            pointers: &[],
        };
        for rust in [
            "a.sqrt()",
            "f(a)",
            "unknown",
            "if a { b } else { c }",
            "a % b",
        ] {
            let e: Expr = syn::parse_str(rust).unwrap();
            assert!(CExpr::from_rust(&e, &scope).is_err(), "{rust}");
        }
    }
}
