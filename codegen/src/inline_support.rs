//! The `dynamics` interface inlined as a sibling module of a standalone file
//! ([`crate::Support::Inline`]), so that the file depends on nothing.

use crate::EmitError;
use proc_macro2::TokenStream;
use quote::quote;

/// The `dynamics` crate's source as a sibling module `fishdyn_dynamics`, for a standalone file
/// that depends on nothing: its items without the crate attributes and tests.
pub(crate) fn inline_support() -> Result<TokenStream, EmitError> {
    let file = syn::parse_file(dynamics::SOURCE)
        .map_err(|e| EmitError::Derivation(format!("dynamics source: {e}")))?;
    // Not the items behind a `cfg` (the tests, the `alloc` feature's), nor the modules kept
    // in files of their own (`integrate`: a simulator's, not the interface's), nor the
    // crate's own copy of its source.
    let has_cfg = |attrs: &[syn::Attribute]| attrs.iter().any(|a| a.path().is_ident("cfg"));
    let items = file.items.into_iter().filter(|item| match item {
        syn::Item::Mod(m) => !has_cfg(&m.attrs) && m.content.is_some(),
        syn::Item::Impl(i) => !has_cfg(&i.attrs),
        syn::Item::ExternCrate(e) => !has_cfg(&e.attrs),
        syn::Item::Const(c) => c.ident != "SOURCE",
        _ => true,
    });
    Ok(quote! {
        /// The dynamics interface (the `dynamics` crate's source, inlined so this file
        /// depends on nothing): the `Dynamics` trait, `Link`, `Moments`, `validate`.
        pub mod fishdyn_dynamics {
            #(#items)*
        }
    })
}
