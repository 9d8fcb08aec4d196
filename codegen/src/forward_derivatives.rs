//! The forward-dynamics derivatives (docs/model.md §15), composed in the emitted module
//! as one straight-line body each: the template `forward_dynamics` solve extended to the
//! inverse mass matrix, then the general path's inverse-dynamics derivatives at its q̈
//! (their joint sines and cosines taken from the solve, not computed twice), then the
//! module-private product that turns ∂τ into ∂q̈.

use crate::EmitError;
use crate::batch::Extra;
use crate::templates::Emitter;
use crate::tokens::{collect_idents, doc};
use proc_macro2::TokenStream;
use quote::{ToTokens, format_ident, quote};
use std::collections::HashSet;

/// A straight-line body split into its statements and its result expression.
struct Straight {
    stmts: Vec<syn::Stmt>,
    result: TokenStream,
}

impl Straight {
    fn parse(body: &TokenStream, what: &str) -> Result<Straight, EmitError> {
        let block: syn::Block = syn::parse2(quote!({ #body }))
            .map_err(|e| EmitError::Derivation(format!("{what} does not parse: {e}")))?;
        let mut stmts = block.stmts;
        match stmts.pop() {
            Some(syn::Stmt::Expr(e, None)) => Ok(Straight {
                stmts,
                result: e.into_token_stream(),
            }),
            _ => Err(EmitError::Derivation(format!("{what} has no result expression"))),
        }
    }
}

/// The names a `let` statement binds.
fn bound(stmt: &syn::Stmt) -> HashSet<String> {
    let mut out = HashSet::new();
    if let syn::Stmt::Local(l) = stmt {
        collect_idents(&l.pat.to_token_stream(), &mut out);
    }
    out.remove("_");
    out
}

/// Whether `stmt` is the joint sines and cosines, `let [[s2, c2], …] = sin_cos([…]);`.
fn is_trig(stmt: &syn::Stmt) -> bool {
    matches!(stmt, syn::Stmt::Local(syn::Local { init: Some(init), .. })
        if matches!(&*init.expr, syn::Expr::Call(c)
            if c.func.to_token_stream().to_string() == "sin_cos"))
}

/// The statements of `inverse` (the inverse-dynamics derivatives) to run after `solve`
/// (the forward solve, whose statements stay in scope): the sines and cosines statement
/// dropped when the solve has the same one and binds none of its names again.
fn after_solve(solve: &Straight, inverse: Vec<syn::Stmt>) -> Result<Vec<syn::Stmt>, EmitError> {
    let text = |s: &syn::Stmt| s.to_token_stream().to_string();
    let mut out = Vec::with_capacity(inverse.len());
    for stmt in inverse {
        if is_trig(&stmt)
            && let Some(at) = solve.stmts.iter().position(|s| text(s) == text(&stmt))
        {
            let names = bound(&stmt);
            if solve.stmts[at + 1..].iter().all(|s| bound(s).is_disjoint(&names)) {
                continue;
            }
        }
        let names = bound(&stmt);
        if names.contains("qdd") || names.contains("inverse_mass") {
            return Err(EmitError::Derivation(
                "the inverse-dynamics derivatives bind `qdd` or `inverse_mass`".into(),
            ));
        }
        out.push(stmt);
    }
    Ok(out)
}

/// `forward_dynamics_derivatives` and `forward_dynamics_hydro_derivatives` (docs/model.md
/// §15): q̈ bit for bit the template `forward_dynamics` (`_hydro`) and M⁻¹ from its
/// factorization ([`Emitter::forward_dynamics_with_inverse`]), then the statements of the
/// general path's `inverse_dynamics{_hydro}_derivatives` (in `lifted`) at that q̈, then
/// −M⁻¹ ∂τ by [`forward_derivative_support`].
pub(crate) fn forward_derivative_items(
    em: &Emitter,
    lifted: &[Extra],
    receiver: &TokenStream,
) -> Result<Vec<TokenStream>, EmitError> {
    let mut items = Vec::new();
    for hydro in [false, true] {
        let suffix = if hydro { "_hydro" } else { "" };
        let inverse_name = format!("inverse_dynamics{suffix}_derivatives");
        let inverse = lifted
            .iter()
            .find(|x| x.name == inverse_name)
            .ok_or_else(|| EmitError::Derivation(format!("`{inverse_name}` is not emitted")))?;
        let solve = Straight::parse(&em.forward_dynamics_with_inverse(hydro), "the forward solve")?;
        let Straight {
            stmts: inverse_stmts,
            result: jacobians,
        } = Straight::parse(&inverse.body, &inverse_name)?;
        let derivatives = after_solve(&solve, inverse_stmts)?;
        let (solve_stmts, solved) = (&solve.stmts, &solve.result);
        let name = format_ident!("forward_dynamics{suffix}_derivatives");
        let text = if hydro {
            "Model D's forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
             (q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), ∂q̈/∂q = −(H + Λ)⁻¹ ∂τ_D/∂q, \
             ∂q̈/∂q̇ = −(H + Λ)⁻¹ ∂τ_D/∂q̇, ∂q̈/∂τ = (H + Λ)⁻¹), SI as \
             `forward_dynamics_derivatives`. q̈ is bit for bit `forward_dynamics_hydro`, \
             (H + Λ)⁻¹ comes from its factorization, ∂τ_D is \
             `inverse_dynamics_hydro_derivatives` at this q̈."
        } else {
            "The rigid forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
             (q̈ = H⁻¹(τ − c) in rad/s², ∂q̈/∂q = −H⁻¹ ∂τ/∂q in 1/s², ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ \
             in 1/s, ∂q̈/∂τ = H⁻¹ in 1/(kg·m²)), each matrix N × N with `m[i][j]` = \
             ∂q̈_i/∂x_j. q̈ is bit for bit `forward_dynamics`, H⁻¹ comes from its \
             factorization, ∂τ is `inverse_dynamics_derivatives` at this q̈."
        };
        let d = doc(text);
        items.push(quote! {
            #d
            #[inline]
            #[must_use]
            pub fn #name(#receiver q: &[f64; LINKS], qd: &[f64; LINKS], tau: &[f64; LINKS]) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
                #(#solve_stmts)*
                let (qdd, inverse_mass): ([f64; LINKS], Matrix) = #solved;
                #(#derivatives)*
                let (dq, dqd): (Matrix, Matrix) = #jacobians;
                (
                    qdd,
                    negated_product(&inverse_mass, &dq),
                    negated_product(&inverse_mass, &dqd),
                    inverse_mass,
                )
            }
        });
    }
    Ok(items)
}

/// The module-private product of the forward-dynamics derivatives, −M⁻¹ A, as loops over
/// whole rows (the compiler keeps them in vector registers).
pub(crate) fn forward_derivative_support() -> TokenStream {
    quote! {
        /// −`inverse` · `a` (rows of `a` scaled and accumulated: row i of the result is
        /// −Σ_k inverse[i][k] · a[k]).
        #[inline]
        #[allow(clippy::needless_range_loop)]
        fn negated_product(inverse: &Matrix, a: &Matrix) -> Matrix {
            let mut p = [[0.0; LINKS]; LINKS];
            for i in 0..LINKS {
                for k in 0..LINKS {
                    let w = inverse[i][k];
                    for j in 0..LINKS {
                        p[i][j] -= w * a[k][j];
                    }
                }
            }
            p
        }
    }
}
