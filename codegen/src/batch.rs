//! Batched variants over eight states (docs/generator.md §16): `inertia_and_coriolis_x8`,
//! `forward_dynamics_x8` and `forward_dynamics_hydro_x8` take structure-of-arrays inputs,
//! `q: &[[f64; 8]; N]` with `q[i][k]` joint i of state k, and return the same layout.
//!
//! Each is the scalar function's statement list, lifted onto the eight-lane type `F64x8`
//! (`models::sin_cos::F64X8_SOURCE`): a variable becomes eight lanes, a constant
//! `F64x8::splat(…)`, an input `F64x8::load(&q[i])`, a fused call `a.mul_add(b, c)` (and
//! kin), `sin_cos` its batched form `sin_cos_x8`, and each output lane array
//! `….to_array()`. Nothing is re-associated or re-fused, so every lane performs exactly the
//! scalar operations in the scalar order: lane k of a result is bit for bit the scalar
//! function's result on state k, on every target (tested in `generated/tests/batched.rs`).
//!
//! An expression the lifting does not know (a new form in the scalar emitter) is an
//! [`EmitError`], never silently different code.

use crate::templates::Emitter;
use crate::tokens::idents;
use crate::value::lit;
use crate::{EmitError, Function};
use proc_macro2::TokenStream;
use quote::{ToTokens, format_ident, quote};
use std::collections::HashSet;
use syn::{BinOp, Expr, Stmt, UnOp};

/// States per batch: the lane count of `F64x8`.
pub const LANES: usize = 8;

/// The scalar functions that have a batched variant, and the variant's name suffix.
pub const BATCHED: [Function; 3] = [
    Function::InertiaAndCoriolis,
    Function::ForwardDynamics,
    Function::ForwardDynamicsHydro,
];

/// Name of the batched variant of `f`.
pub fn name(f: Function) -> String {
    format!("{}_x8", f.name())
}

/// The batched functions of a module and the lane support they need.
pub(crate) struct Batched {
    /// The functions (methods of `Params` in run-time mode), in [`BATCHED`] order.
    pub items: Vec<TokenStream>,
    /// `F64x8` with the operations the functions use, and `sin_cos_x8` if they call it
    /// (which needs the scalar `sin_cos` helper beside it).
    pub support: TokenStream,
    /// Whether the functions call `sin_cos_x8`.
    pub uses_trig: bool,
}

/// The batched variants of those of `functions` that have one, with `em`'s constants and
/// `receiver` (`&self,` in run-time mode).
/// A derivative function to lift onto eight lanes beside the template ones: its name, its
/// scalar body, its inputs and its result (an N-vector first if `vector`, then N × N
/// matrices).
pub(crate) struct Extra {
    /// The scalar function's name (the batched one appends `_x8`).
    pub name: String,
    /// Its emitted body.
    pub body: TokenStream,
    /// Its array arguments, in order (`q`, `qd`, then `qdd` or `tau`).
    pub inputs: [&'static str; 3],
    /// Whether the result starts with an N-vector (q̈ of the forward derivatives).
    pub vector: bool,
    /// How many N × N matrices it returns (a tuple when more than one).
    pub matrices: usize,
}

pub(crate) fn emit(
    em: &Emitter,
    functions: &[Function],
    receiver: &TokenStream,
    extra: &[Extra],
) -> Result<Batched, EmitError> {
    let n = em.n;
    let nl = lit(n);
    let lanes = lit(LANES);
    let vector = quote!([[f64; #lanes]; #nl]);
    let mut items = Vec::new();
    let mut used = HashSet::new();
    for f in BATCHED.into_iter().filter(|f| functions.contains(f)) {
        let (doc, scalar, inputs, ret) = match f {
            Function::InertiaAndCoriolis => (
                "H(q) and c(q, q̇) of eight states at once",
                em.inertia_and_coriolis(),
                ["q", "qd"].as_slice(),
                quote!(([#vector; #nl], #vector)),
            ),
            Function::ForwardDynamics => (
                "Forward dynamics q̈ = H⁻¹ (τ − c) of eight states at once",
                em.forward_dynamics(false),
                ["q", "qd", "tau"].as_slice(),
                vector.clone(),
            ),
            Function::ForwardDynamicsHydro => (
                "Forward dynamics with discrete EBT, q̈ = (H + Λ)⁻¹ (τ − c − Ω q̇ − E q), of eight states at once",
                em.forward_dynamics(true),
                ["q", "qd", "tau"].as_slice(),
                vector.clone(),
            ),
            _ => continue,
        };
        let body = lift_body(&scalar, inputs)?;
        used.extend(idents(&body));
        let args = inputs.iter().map(|a| {
            let id = if idents(&body).contains(*a) {
                format_ident!("{a}")
            } else {
                format_ident!("_{a}")
            };
            quote!(#id: &#vector)
        });
        let name = format_ident!("{}", name(f));
        let scalar_name = f.name();
        let doc = format!(
            " {doc}, in structure-of-arrays layout: `{}[i][k]` is joint i of state k, and \
             so is every output (`h[i][j][k]` = H_ij of state k). Lane k is bit for bit \
             what `{scalar_name}` gives for state k (the same operations in the same order, \
             eight lanes wide: AVX-512, AVX or plain arrays per target).",
            inputs[0]
        );
        items.push(quote! {
            #[doc = #doc]
            #[inline]
            #[must_use]
            #[allow(clippy::possible_missing_comma)] // call-site spans (emit.rs's note)
            pub fn #name(#receiver #(#args),*) -> #ret {
                #body
            }
        });
    }
    for x in extra {
        let inputs = x.inputs;
        let body = lift_body(&x.body, &inputs)?;
        used.extend(idents(&body));
        let args = inputs.iter().map(|a| {
            let id = if idents(&body).contains(*a) {
                format_ident!("{a}")
            } else {
                format_ident!("_{a}")
            };
            quote!(#id: &#vector)
        });
        let matrix = quote!([#vector; #nl]);
        let mut parts: Vec<TokenStream> = Vec::new();
        if x.vector {
            parts.push(vector.clone());
        }
        parts.extend((0..x.matrices).map(|_| matrix.clone()));
        let ret = if parts.len() == 1 {
            parts.remove(0)
        } else {
            quote!((#(#parts),*))
        };
        let name = format_ident!("{}_x8", x.name);
        let doc = format!(
            " `{}` of eight states at once, in structure-of-arrays layout: `q[i][k]` is \
             joint i of state k, `v[i][k]` entry i and `m[i][j][k]` entry (i, j) of state k. \
             Lane k is bit for bit what `{}` gives for state k (the same operations in the \
             same order).",
            x.name, x.name
        );
        items.push(quote! {
            #[doc = #doc]
            #[inline]
            #[must_use]
            #[allow(clippy::possible_missing_comma)] // call-site spans (emit.rs's note)
            pub fn #name(#receiver #(#args),*) -> #ret {
                #body
            }
        });
    }
    if items.is_empty() {
        return Ok(Batched {
            items,
            support: TokenStream::new(),
            uses_trig: false,
        });
    }
    let uses_trig = used.contains("sin_cos_x8");
    let mut source: syn::File = parse_source(models::sin_cos::F64X8_SOURCE, "F64x8")?;
    if uses_trig {
        source
            .items
            .extend(parse_source(models::sin_cos::SIN_COS_X8_SOURCE, "sin_cos_x8")?.items);
    }
    Ok(Batched {
        items,
        support: used_items(source, used),
        uses_trig,
    })
}

fn parse_source(source: &str, what: &str) -> Result<syn::File, EmitError> {
    syn::parse_str(source).map_err(|e| EmitError::Derivation(format!("{what} source: {e}")))
}

/// The items of `file` that the code naming `used` needs: free functions and inherent
/// methods only if named (by the functions or by another kept item), everything else (the
/// type, trait impls) always. Unused helpers would be dead code in the module.
fn used_items(file: syn::File, mut used: HashSet<String>) -> TokenStream {
    loop {
        let kept = file.items.iter().map(|item| match item {
            syn::Item::Fn(f) if !used.contains(&f.sig.ident.to_string()) => TokenStream::new(),
            syn::Item::Impl(i) if i.trait_.is_none() => {
                let methods: Vec<&syn::ImplItem> = i
                    .items
                    .iter()
                    .filter(|m| match m {
                        syn::ImplItem::Fn(f) => used.contains(&f.sig.ident.to_string()),
                        _ => true,
                    })
                    .collect();
                if methods.is_empty() {
                    return TokenStream::new();
                }
                let (attrs, ty) = (&i.attrs, &i.self_ty);
                let (generics, _, bounds) = i.generics.split_for_impl();
                quote!(#(#attrs)* impl #generics #ty #bounds { #(#methods)* })
            }
            _ => item.to_token_stream(),
        });
        let tokens = quote!(#(#kept)*);
        let before = used.len();
        used.extend(idents(&tokens));
        if used.len() == before {
            return tokens;
        }
    }
}

/// The scalar body `scalar` (straight-line `let`s and a result of arrays and tuples)
/// over eight lanes; `inputs` are the argument names (`q`, `qd`, `tau`).
fn lift_body(scalar: &TokenStream, inputs: &[&str]) -> Result<TokenStream, EmitError> {
    let block: syn::Block = syn::parse2(quote!({ #scalar }))
        .map_err(|e| EmitError::Derivation(format!("emitted body does not parse: {e}")))?;
    let mut out = TokenStream::new();
    for stmt in &block.stmts {
        match stmt {
            Stmt::Local(local) => {
                let init = local.init.as_ref().ok_or_else(|| unexpected(stmt))?;
                if init.diverge.is_some() {
                    return Err(unexpected(stmt));
                }
                let pat = &local.pat;
                let value = lift(&init.expr, inputs)?.tokens;
                out.extend(quote!(let #pat = #value;));
            }
            Stmt::Expr(e, None) => out.extend(lift_result(e, inputs)?),
            _ => return Err(unexpected(stmt)),
        }
    }
    Ok(out)
}

fn unexpected(t: &dyn ToTokens) -> EmitError {
    EmitError::Derivation(format!(
        "batched emission: no eight-lane form of `{}`",
        t.to_token_stream()
    ))
}

/// A lifted expression and whether it binds as tightly as a method call's receiver needs
/// (a name, a call, a parenthesized expression) without parentheses.
struct Lifted {
    tokens: TokenStream,
    atomic: bool,
}

impl Lifted {
    fn atomic(tokens: TokenStream) -> Lifted {
        Lifted {
            tokens,
            atomic: true,
        }
    }

    /// The tokens as the receiver of a method call.
    fn receiver(self) -> TokenStream {
        let t = self.tokens;
        if self.atomic { t } else { quote!((#t)) }
    }
}

/// The root of an indexing or field chain (`q` of `q[1]`, `self` of `self.mu[0][1]`).
fn root(e: &Expr) -> Option<&syn::Ident> {
    match e {
        Expr::Index(i) => root(&i.expr),
        Expr::Field(f) => root(&f.base),
        Expr::Path(p) => p.path.get_ident(),
        _ => None,
    }
}

/// One scalar expression over eight lanes. Every lifted form binds at least as tightly as
/// the scalar form it replaces, so the scalar expression's structure (and its parentheses)
/// carries over unchanged.
fn lift(e: &Expr, inputs: &[&str]) -> Result<Lifted, EmitError> {
    Ok(match e {
        Expr::Lit(l) => Lifted::atomic(quote!(F64x8::splat(#l))),
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => match &*u.expr {
            Expr::Lit(l) => Lifted::atomic(quote!(F64x8::splat(-#l))),
            inner => {
                let inner = lift(inner, inputs)?.tokens;
                Lifted {
                    tokens: quote!(-#inner),
                    atomic: false,
                }
            }
        },
        Expr::Binary(b)
            if matches!(
                b.op,
                BinOp::Add(_) | BinOp::Sub(_) | BinOp::Mul(_) | BinOp::Div(_)
            ) =>
        {
            let (l, r) = (
                lift(&b.left, inputs)?.tokens,
                lift(&b.right, inputs)?.tokens,
            );
            let op = &b.op;
            Lifted {
                tokens: quote!(#l #op #r),
                atomic: false,
            }
        }
        Expr::Paren(p) => {
            let inner = lift(&p.expr, inputs)?.tokens;
            Lifted::atomic(quote!((#inner)))
        }
        Expr::Path(p) if p.path.get_ident().is_some() => Lifted::atomic(quote!(#p)),
        Expr::Index(_) | Expr::Field(_) => match root(e) {
            Some(r) if inputs.iter().any(|i| r == i) => Lifted::atomic(quote!(F64x8::load(&#e))),
            // A run-time parameter (`self.mu[0][1]`): the same number in every lane.
            Some(r) if r == "self" => Lifted::atomic(quote!(F64x8::splat(#e))),
            _ => return Err(unexpected(e)),
        },
        Expr::Call(call) => {
            let Expr::Path(func) = &*call.func else {
                return Err(unexpected(e));
            };
            let Some(func) = func.path.get_ident() else {
                return Err(unexpected(e));
            };
            let args: Vec<&Expr> = call.args.iter().collect();
            match (func.to_string().as_str(), args.as_slice()) {
                ("mul_add" | "mul_sub" | "neg_mul_add", [a, b, c]) => {
                    let a = lift(a, inputs)?.receiver();
                    let (b, c) = (lift(b, inputs)?.tokens, lift(c, inputs)?.tokens);
                    Lifted::atomic(quote!(#a.#func(#b, #c)))
                }
                // The joint friction's signs: lane by lane, with the scalar helper.
                ("coulomb_sign" | "smooth_sign", [x]) => {
                    let x = lift(x, inputs)?.receiver();
                    Lifted::atomic(quote!(F64x8::load(&#x.to_array().map(#func))))
                }
                ("sin_cos", [Expr::Array(angles)]) => {
                    let angles = angles
                        .elems
                        .iter()
                        .map(|a| lift(a, inputs).map(|l| l.tokens))
                        .collect::<Result<Vec<_>, _>>()?;
                    Lifted::atomic(quote!(sin_cos_x8([#(#angles),*])))
                }
                _ => return Err(unexpected(e)),
            }
        }
        _ => return Err(unexpected(e)),
    })
}

/// The result expression: its arrays and tuples kept, each entry's lanes as `[f64; 8]`.
fn lift_result(e: &Expr, inputs: &[&str]) -> Result<TokenStream, EmitError> {
    let lanes = lit(LANES);
    Ok(match e {
        Expr::Tuple(t) => {
            let parts = t
                .elems
                .iter()
                .map(|x| lift_result(x, inputs))
                .collect::<Result<Vec<_>, _>>()?;
            quote!((#(#parts),*))
        }
        Expr::Array(a) => {
            let parts = a
                .elems
                .iter()
                .map(|x| lift_result(x, inputs))
                .collect::<Result<Vec<_>, _>>()?;
            quote!([#(#parts),*])
        }
        // A constant entry (a structural zero, a baked H_NN): the same in every lane.
        Expr::Lit(_) => quote!([#e; #lanes]),
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) && matches!(&*u.expr, Expr::Lit(_)) => {
            quote!([#e; #lanes])
        }
        _ => {
            let v = lift(e, inputs)?.receiver();
            quote!(#v.to_array())
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn show(scalar: TokenStream) -> String {
        lift_body(&scalar, &["q", "qd"]).unwrap().to_string()
    }

    #[test]
    fn lifting_keeps_the_scalar_structure() {
        assert_eq!(
            show(quote! { let a = -2.0 * q[1] + (qd[0] - self.mu[0][1]); [a, 0.0] }),
            quote! {
                let a = F64x8::splat(-2.0) * F64x8::load(&q[1])
                    + (F64x8::load(&qd[0]) - F64x8::splat(self.mu[0][1]));
                [a.to_array(), [0.0; 8]]
            }
            .to_string()
        );
        // A compound first operand of a fused call is parenthesized as the receiver.
        assert_eq!(
            show(quote! { let b = -mul_add(x * y, z, w); let c = 1.0 / b; (c, [-b]) }),
            quote! {
                let b = -(x * y).mul_add(z, w);
                let c = F64x8::splat(1.0) / b;
                (c.to_array(), [(-b).to_array()])
            }
            .to_string()
        );
        assert_eq!(
            show(quote! { let [[s2, c2], [_, c3]] = sin_cos([q[1], q[2]]); [s2 * c2 + c3] }),
            quote! {
                let [[s2, c2], [_, c3]] = sin_cos_x8([F64x8::load(&q[1]), F64x8::load(&q[2])]);
                [(s2 * c2 + c3).to_array()]
            }
            .to_string()
        );
    }

    #[test]
    fn an_unknown_form_is_an_error() {
        for scalar in [
            quote! { let a = q[0].sqrt(); [a] },
            quote! { let a = other[0]; [a] },
            quote! { let a = f(q[0]); [a] },
            quote! { let a = q[0] % 2.0; [a] },
        ] {
            let e = lift_body(&scalar, &["q"]).unwrap_err();
            assert!(e.to_string().contains("no eight-lane form"), "{e}");
        }
    }

    #[test]
    fn only_the_named_helpers_are_kept() {
        let file: syn::File = syn::parse_str(
            "struct T; impl T { fn a() {} fn b() { T::c() } fn c() {} } \
             impl core::ops::Neg for T { type Output = T; fn neg(self) -> T { self } } \
             fn free() {}",
        )
        .unwrap();
        let kept = used_items(file, ["b".to_string()].into()).to_string();
        assert!(kept.contains("fn b") && kept.contains("fn c") && kept.contains("fn neg"));
        assert!(
            !kept.contains("fn a") && !kept.contains("fn free"),
            "{kept}"
        );
    }
}
