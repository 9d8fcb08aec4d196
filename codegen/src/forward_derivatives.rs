//! The forward-dynamics derivatives (docs/model.md §15), composed in the emitted module
//! from the template functions and the general path's inverse-dynamics derivatives, with
//! the module-private LDLᵀ solve they share.

use crate::tokens::doc;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// `forward_dynamics_derivatives` and `forward_dynamics_hydro_derivatives` (docs/model.md
/// §15): H and c from the template `inertia_and_coriolis` (plus Λ, Ω, E from `hydro`), the
/// solve and the products in [`forward_derivative_support`], ∂τ/∂q and ∂τ/∂q̇ from the
/// general path's `inverse_dynamics_derivatives` at the solved q̈.
pub(crate) fn forward_derivative_items(runtime: bool, receiver: &TokenStream) -> Vec<TokenStream> {
    let call = |f: &str, args: TokenStream| {
        let f = format_ident!("{f}");
        if runtime {
            quote!(self.#f(#args))
        } else {
            quote!(#f(#args))
        }
    };
    let both = call("inertia_and_coriolis", quote!(q, qd));
    let hydro = call("hydro", quote!());
    let rigid = call("inverse_dynamics_derivatives", quote!(q, qd, qdd));
    let with_water = call("inverse_dynamics_hydro_derivatives", quote!(q, qd, qdd));
    let rigid_doc = doc(
        "The rigid forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
         (q̈ = H⁻¹(τ − c) in rad/s², ∂q̈/∂q = −H⁻¹ ∂τ/∂q in 1/s², ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ in 1/s, \
         ∂q̈/∂τ = H⁻¹ in 1/(kg·m²)), each matrix N × N with `m[i][j]` = ∂q̈_i/∂x_j; ∂τ from \
         `inverse_dynamics_derivatives` at this q̈, H by LDLᵀ.",
    );
    let hydro_doc = doc(
        "Model D's forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §15): \
         (q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), ∂q̈/∂q = −(H + Λ)⁻¹ ∂τ_D/∂q, \
         ∂q̈/∂q̇ = −(H + Λ)⁻¹ ∂τ_D/∂q̇, ∂q̈/∂τ = (H + Λ)⁻¹), SI as `forward_dynamics_derivatives`.",
    );
    vec![
        quote! {
            #rigid_doc
            #[inline]
            #[must_use]
            pub fn forward_dynamics_derivatives(#receiver q: &[f64; LINKS], qd: &[f64; LINKS], tau: &[f64; LINKS]) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
                let (h, c) = #both;
                let rhs: [f64; LINKS] = core::array::from_fn(|i| tau[i] - c[i]);
                forward_derivatives(h, rhs, |qdd| #rigid)
            }
        },
        quote! {
            #hydro_doc
            #[inline]
            #[must_use]
            pub fn forward_dynamics_hydro_derivatives(#receiver q: &[f64; LINKS], qd: &[f64; LINKS], tau: &[f64; LINKS]) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
                let (h, c) = #both;
                let (lambda, omega, stiffness) = #hydro;
                let m: Matrix = core::array::from_fn(|i| core::array::from_fn(|j| h[i][j] + lambda[i][j]));
                let rhs: [f64; LINKS] = core::array::from_fn(|i| {
                    let load: f64 = omega[i]
                        .iter()
                        .zip(qd)
                        .chain(stiffness[i].iter().zip(q))
                        .map(|(a, x)| a * x)
                        .sum();
                    tau[i] - c[i] - load
                });
                forward_derivatives(m, rhs, |qdd| #with_water)
            }
        },
    ]
}

/// The module-private solve of the forward-dynamics derivatives: M = LDLᵀ (M symmetric
/// positive definite; a non-positive pivot gives NaN, no panic), then
/// (M⁻¹ rhs, −M⁻¹ A, −M⁻¹ B, M⁻¹) with (A, B) the inverse-dynamics derivatives at M⁻¹ rhs.
pub(crate) fn forward_derivative_support() -> TokenStream {
    quote! {
        /// (q̈, −M⁻¹ ∂τ/∂q, −M⁻¹ ∂τ/∂q̇, M⁻¹) with q̈ = M⁻¹ `rhs` for the mass matrix `m`
        /// (symmetric positive definite, factored as LDLᵀ) and the inverse-dynamics
        /// derivatives `derivatives(q̈)`.
        #[inline]
        #[allow(clippy::needless_range_loop)]
        fn forward_derivatives(
            m: Matrix,
            rhs: [f64; LINKS],
            derivatives: impl FnOnce(&[f64; LINKS]) -> (Matrix, Matrix),
        ) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
            let mut f = m;
            for j in 0..LINKS {
                let mut d = f[j][j];
                for k in 0..j {
                    d -= f[j][k] * f[j][k] * f[k][k];
                }
                f[j][j] = d;
                for i in j + 1..LINKS {
                    let mut s = f[i][j];
                    for k in 0..j {
                        s -= f[i][k] * f[j][k] * f[k][k];
                    }
                    f[i][j] = s / d;
                }
            }
            let solve = |b: &mut [f64; LINKS]| {
                for i in 0..LINKS {
                    for k in 0..i {
                        b[i] -= f[i][k] * b[k];
                    }
                }
                for i in 0..LINKS {
                    b[i] /= f[i][i];
                }
                for i in (0..LINKS).rev() {
                    for k in i + 1..LINKS {
                        b[i] -= f[k][i] * b[k];
                    }
                }
            };
            let mut inverse = [[0.0; LINKS]; LINKS];
            for j in 0..LINKS {
                let mut e = [0.0; LINKS];
                e[j] = 1.0;
                solve(&mut e);
                for i in 0..LINKS {
                    inverse[i][j] = e[i];
                }
            }
            let mut qdd = rhs;
            solve(&mut qdd);
            let (dq, dqd) = derivatives(&qdd);
            let times = |x: &Matrix| -> Matrix {
                core::array::from_fn(|i| {
                    core::array::from_fn(|j| -(0..LINKS).map(|k| inverse[i][k] * x[k][j]).sum::<f64>())
                })
            };
            (qdd, times(&dq), times(&dqd), inverse)
        }
    }
}
