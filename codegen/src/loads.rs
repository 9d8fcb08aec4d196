//! Gravity, buoyancy and joint friction in the emitted module (docs/generator.md §18): the
//! load functions, the friction's sign helpers and the loads' part of the inverse
//! dynamics' derivatives. The templates themselves fold g^θ and τ_f into the inverse and
//! forward dynamics ([`Emitter`]); this file adds what stands beside them.

use crate::EmitError;
use crate::body::Body;
use crate::templates::Emitter;
use crate::tokens::{arg, doc, matrix_ty};
use crate::value::{Val, lit, sum};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::collections::HashSet;
use syn::{Expr, Stmt};

/// The module's load functions, each as (name, body, item): `gravity`, `gravity_stiffness`,
/// `joint_friction`, then the constant `JOINT_DAMPING` (with an empty body).
pub(crate) fn load_items(em: &Emitter) -> Vec<(String, TokenStream, TokenStream)> {
    let n = em.n;
    let nl = lit(n);
    let functions = [
        (
            "gravity",
            "Generalized gravity and buoyancy torque g(q) = ∂V/∂q, N·m: the joint torques that \
             hold the chain still at `q` (docs/model.md §13).",
            em.gravity(),
            "q",
            quote!([f64; #nl]),
        ),
        (
            "gravity_stiffness",
            "Gravity stiffness ∂g/∂q at `q`, N·m/rad (symmetric).",
            em.gravity_stiffness(),
            "q",
            matrix_ty(n, n),
        ),
        (
            "joint_friction",
            "Joint friction τ_f,i = d_i q̇_i + f_i sign(q̇_i) (sign(0) = 0), N·m: what the \
             inverse dynamics adds; the forward dynamics use the smooth law \
             f_i tanh(q̇_i/ω_s) (docs/model.md §13).",
            em.joint_friction(),
            "qd",
            quote!([f64; #nl]),
        ),
    ];
    let mut items = Vec::new();
    for (name, text, body, input, ret) in functions {
        let (id, d, a) = (format_ident!("{name}"), doc(text), arg(input, &body, n));
        // Call-site spans: see the general functions' `possible_missing_comma` note.
        let item = quote! {
            #d
            #[inline]
            #[must_use]
            #[allow(clippy::possible_missing_comma)]
            pub fn #id(#a) -> #ret {
                #body
            }
        };
        items.push((name.to_string(), body, item));
    }
    let damping = em.joint_damping();
    let d = doc("The joints' viscous damping coefficients d_i, N·m·s/rad.");
    items.push((
        "JOINT_DAMPING".to_string(),
        TokenStream::new(),
        quote! {
            #d
            pub const JOINT_DAMPING: [f64; #nl] = #damping;
        },
    ));
    items
}

/// The joint friction's sign functions among `called` (`coulomb_sign`, the exact law of
/// inverse dynamics, and `smooth_sign`, simulation's, with what it needs), copied from
/// `dynamics::loads` so that the emitted code and the library share one implementation;
/// private in the module.
pub(crate) fn sign_helpers(called: &HashSet<&'static str>) -> Result<TokenStream, EmitError> {
    if called.is_empty() {
        return Ok(TokenStream::new());
    }
    let file = syn::parse_file(dynamics::loads::FRICTION_SIGN_SOURCE)
        .map_err(|e| EmitError::Derivation(format!("friction sign source: {e}")))?;
    let mut out = TokenStream::new();
    for mut item in file.items {
        // `coulomb_sign` when it is called; everything else is `smooth_sign`'s.
        let wanted = match &item {
            syn::Item::Fn(f) if f.sig.ident == "coulomb_sign" => called.contains("coulomb_sign"),
            _ => called.contains("smooth_sign"),
        };
        if !wanted {
            continue;
        }
        match &mut item {
            syn::Item::Fn(f) => f.vis = syn::Visibility::Inherited,
            syn::Item::Const(c) => c.vis = syn::Visibility::Inherited,
            _ => {}
        }
        out.extend(quote!(#item));
    }
    Ok(out)
}

/// The general path's inverse-dynamics derivatives `body` (statements, then the tuple
/// `(∂τ/∂q, ∂τ/∂q̇)` of N × N arrays) with the loads' part added to each entry
/// ([`Emitter::inverse_load_derivatives`]), still one straight-line body.
pub(crate) fn with_load_derivatives(
    em: &Emitter,
    body: &TokenStream,
) -> Result<TokenStream, EmitError> {
    let shape = || EmitError::Derivation("derivative body: not (N × N, N × N)".to_string());
    let block: syn::Block = syn::parse2(quote!({ #body }))
        .map_err(|e| EmitError::Derivation(format!("derivative body does not parse: {e}")))?;
    let (Some(Stmt::Expr(Expr::Tuple(result), None)), statements) = (
        block.stmts.last(),
        &block.stmts[..block.stmts.len().saturating_sub(1)],
    ) else {
        return Err(shape());
    };
    let matrices: Vec<Vec<Vec<&Expr>>> = result
        .elems
        .iter()
        .map(|m| match m {
            Expr::Array(rows) => rows
                .elems
                .iter()
                .map(|r| match r {
                    Expr::Array(row) => Ok(row.elems.iter().collect()),
                    _ => Err(shape()),
                })
                .collect(),
            _ => Err(shape()),
        })
        .collect::<Result<_, _>>()?;
    let n = em.n;
    if matrices.len() != 2
        || matrices
            .iter()
            .any(|m| m.len() != n || m.iter().any(|r| r.len() != n))
    {
        return Err(shape());
    }
    let mut b = Body::new();
    let (stiffness, damping) = em.inverse_load_derivatives(&mut b);
    let entry = |e: &Expr, add: Val| -> TokenStream {
        match add {
            Val::Zero => quote!(#e),
            add => sum(vec![Val::var(quote!(#e)), add]).expr(),
        }
    };
    let rows = |m: usize| -> Vec<TokenStream> {
        (0..n)
            .map(|i| {
                let row = (0..n).map(|j| {
                    let add = if m == 0 {
                        stiffness[i][j].clone()
                    } else if i == j {
                        damping[i].clone()
                    } else {
                        Val::Zero
                    };
                    entry(matrices[m][i][j], add)
                });
                quote!([#(#row),*])
            })
            .collect()
    };
    let (dq, dqd) = (rows(0), rows(1));
    let tail = b.finish(quote!(([#(#dq),*], [#(#dqd),*])));
    Ok(quote!(#(#statements)* #tail))
}
