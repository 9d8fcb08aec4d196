//! The straight-line function body shared by the templates and the general path: `let`
//! statements bound as values are built, dead ones dropped when the body is finished.

use crate::tokens::collect_idents;
use crate::value::Val;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// How a statement's names are bound.
enum Pattern {
    /// `let a = …;`
    Single,
    /// `let [[s, c], …] = …;`: the names in pairs.
    Pairs,
}

/// Straight-line `let` statements: the names each binds and its right-hand side.
pub(crate) struct Body {
    stmts: Vec<(Vec<Ident>, Pattern, TokenStream)>,
}

impl Body {
    pub(crate) fn new() -> Body {
        Body { stmts: Vec::new() }
    }

    /// Binds `value` to `name` and returns the binding; nothing is emitted for a zero
    /// or for a value that already is a plain variable (no `let a = b;` aliases).
    pub(crate) fn bind(&mut self, name: &str, value: Val) -> Val {
        match value {
            Val::Zero => Val::Zero,
            v if v.is_plain_variable() => v,
            v => {
                let id = Ident::new(name, Span::call_site());
                let ready = v.ready();
                self.stmts
                    .push((vec![id.clone()], Pattern::Single, v.expr()));
                Val::var_at(quote!(#id), ready)
            }
        }
    }

    /// Binds the pairs `(a_j, b_j)` to a right-hand side of type `[[f64; 2]; M]`.
    pub(crate) fn bind_pairs(&mut self, pairs: &[(Ident, Ident)], rhs: TokenStream) {
        let names = pairs
            .iter()
            .flat_map(|(a, b)| [a.clone(), b.clone()])
            .collect();
        self.stmts.push((names, Pattern::Pairs, rhs));
    }

    /// The function body: live statements (dead ones dropped, unused tuple members
    /// bound to `_`) followed by `result`.
    pub(crate) fn finish(self, result: TokenStream) -> TokenStream {
        let mut used = std::collections::HashSet::new();
        collect_idents(&result, &mut used);
        let mut live: Vec<TokenStream> = Vec::new();
        for (names, pattern, rhs) in self.stmts.into_iter().rev() {
            if !names.iter().any(|n| used.contains(&n.to_string())) {
                continue;
            }
            collect_idents(&rhs, &mut used);
            let pat: Vec<TokenStream> = names
                .iter()
                .map(|n| {
                    if used.contains(&n.to_string()) {
                        quote!(#n)
                    } else {
                        quote!(_)
                    }
                })
                .collect();
            live.push(match pattern {
                Pattern::Single => {
                    let p = &pat[0];
                    quote!(let #p = #rhs;)
                }
                Pattern::Pairs => {
                    let pairs = pat.chunks(2).map(|p| {
                        let (a, b) = (&p[0], &p[1]);
                        quote!([#a, #b])
                    });
                    quote!(let [#(#pairs),*] = #rhs;)
                }
            });
        }
        live.reverse();
        quote!(#(#live)* #result)
    }
}
