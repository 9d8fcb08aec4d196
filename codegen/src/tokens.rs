//! Token-level helpers of the emitter: the identifier walker (which names an emitted body
//! reads), doc attributes, array arguments, matrix types and signed literals.

use crate::value::lit;
use proc_macro2::{Literal, TokenStream, TokenTree};
use quote::{format_ident, quote};
use std::collections::HashSet;

/// Adds every identifier of `ts`, inside groups too, to `out`.
pub(crate) fn collect_idents(ts: &TokenStream, out: &mut HashSet<String>) {
    for t in ts.clone() {
        match t {
            TokenTree::Ident(i) => {
                out.insert(i.to_string());
            }
            TokenTree::Group(g) => collect_idents(&g.stream(), out),
            _ => {}
        }
    }
}

/// Every identifier of `ts`.
pub(crate) fn idents(ts: &TokenStream) -> HashSet<String> {
    let mut out = HashSet::new();
    collect_idents(ts, &mut out);
    out
}

/// `name: &[f64; N]`, underscored when the body does not read it.
pub(crate) fn arg(name: &str, body: &TokenStream, n: usize) -> TokenStream {
    let id = if idents(body).contains(name) {
        format_ident!("{name}")
    } else {
        format_ident!("_{name}")
    };
    let nl = lit(n);
    quote!(#id: &[f64; #nl])
}

/// `#[doc = " text"]`.
pub(crate) fn doc(text: &str) -> TokenStream {
    let text = format!(" {text}");
    quote!(#[doc = #text])
}

/// The type of a `rows` × `cols` matrix: the module's `Matrix` when square.
pub(crate) fn matrix_ty(rows: usize, cols: usize) -> TokenStream {
    if rows == cols {
        return quote!(Matrix);
    }
    let (rows, cols) = (lit(rows), lit(cols));
    quote!([[f64; #cols]; #rows])
}

/// A finite `f64` as a literal token, negative values as `-x` (shortest round-trip digits).
pub(crate) fn value_literal(x: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(x.abs());
    if x < 0.0 { quote!(-#l) } else { quote!(#l) }
}
