//! The forward-dynamics derivatives (docs/model.md §15) as module items: the template
//! bodies of [`Emitter::forward_dynamics_derivatives`] (one straight-line body each, so
//! they are translated to C like every other function) under their names and docs.

use crate::templates::Emitter;
use crate::tokens::doc;
use crate::value::lit;
use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

/// `forward_dynamics_derivatives` and `forward_dynamics_hydro_derivatives` (docs/model.md
/// §15), each as (name, body, item): the body for the operation counts.
pub(crate) fn forward_derivative_items(
    em: &Emitter,
    receiver: &TokenStream,
) -> Vec<(String, TokenStream, TokenStream)> {
    let mut items = Vec::new();
    for hydro in [false, true] {
        let suffix = if hydro { "_hydro" } else { "" };
        let body = em.forward_dynamics_derivatives(hydro);
        let name = format!("forward_dynamics{suffix}_derivatives");
        let ident = Ident::new(&name, Span::call_site());
        let text = if hydro {
            "Model D's forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
             (q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), ∂q̈/∂q = −(H + Λ)⁻¹ ∂τ_D/∂q, \
             ∂q̈/∂q̇ = −(H + Λ)⁻¹ ∂τ_D/∂q̇, ∂q̈/∂τ = (H + Λ)⁻¹), SI as \
             `forward_dynamics_derivatives`. q̈ is bit for bit `forward_dynamics_hydro`; the \
             derivatives come from its factorization and its sines and cosines in absolute \
             angles (docs/generator.md §8)."
        } else {
            "The rigid forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
             (q̈ = H⁻¹(τ − c) in rad/s², ∂q̈/∂q = −H⁻¹ ∂τ/∂q in 1/s², ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ \
             in 1/s, ∂q̈/∂τ = H⁻¹ in 1/(kg·m²)), each matrix N × N with `m[i][j]` = \
             ∂q̈_i/∂x_j. q̈ is bit for bit `forward_dynamics`; the derivatives come from its \
             factorization and its sines and cosines in absolute angles \
             (docs/generator.md §8)."
        };
        let d = doc(text);
        let nl = lit(em.n);
        let item = quote! {
            #d
            #[inline]
            #[must_use]
            #[allow(clippy::possible_missing_comma)] // call-site spans (emit.rs's note)
            pub fn #ident(#receiver q: &[f64; #nl], qd: &[f64; #nl], tau: &[f64; #nl]) -> ([f64; #nl], Matrix, Matrix, Matrix) {
                #body
            }
        };
        items.push((name, body, item));
    }
    items
}
