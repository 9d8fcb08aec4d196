//! The fused multiply-add helpers of the emitted code: `mul_add(a, b, c)` = a·b + c,
//! `mul_sub(a, b, c)` = a·b − c and `neg_mul_add(a, b, c)` = c − a·b, written by the
//! emitter wherever a product meets a sum (see `value`).
//!
//! Where the target has FMA (x86-64 compiled with it, e.g. `-C target-cpu=native` on any
//! recent CPU) each is one instruction with a single rounding; elsewhere each is the plain
//! multiplication and addition, so the emitted code computes exactly what `a * b + c`
//! would. Rust never contracts `a * b + c` into an FMA by itself, hence the explicit calls.

use crate::EmitError;
use proc_macro2::TokenStream;
use quote::ToTokens;
use std::collections::HashSet;

/// Rust source of the helpers: the file `fused_impl.rs`, also compiled by the tests below.
pub const SOURCE: &str = include_str!("fused_impl.rs");

/// Names of the helpers.
pub const NAMES: [&str; 3] = ["mul_add", "mul_sub", "neg_mul_add"];

/// The definitions of the helpers named in `used` (those a module's bodies call).
pub fn helpers(used: &HashSet<String>) -> Result<TokenStream, EmitError> {
    let file: syn::File = syn::parse_str(SOURCE)
        .map_err(|e| EmitError::Derivation(format!("fused multiply-add source: {e}")))?;
    let mut out = TokenStream::new();
    for item in file.items {
        if let syn::Item::Fn(f) = &item
            && used.contains(&f.sig.ident.to_string())
        {
            item.to_tokens(&mut out);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    include!(concat!(env!("CARGO_MANIFEST_DIR"), "/src/fused_impl.rs"));

    #[test]
    fn helpers_compute_what_they_name() {
        // Exactly representable operands: fused or not, the results are exact.
        for (a, b, c) in [(1.5, -2.25, 0.75), (3.0, 4.0, -12.0), (-0.5, 0.5, 8.0)] {
            assert_eq!(mul_add(a, b, c), a * b + c);
            assert_eq!(mul_sub(a, b, c), a * b - c);
            assert_eq!(neg_mul_add(a, b, c), c - a * b);
        }
    }

    #[test]
    fn helpers_round_once_where_the_target_has_fma() {
        // a·b = 1 − 2⁻¹⁰⁴ is not a double: unfused it rounds to 1 and the sum is 0.
        let a = 1.0 + f64::EPSILON;
        let b = 1.0 - f64::EPSILON;
        let got = mul_add(a, b, -1.0);
        if cfg!(all(target_arch = "x86_64", target_feature = "fma")) {
            // (1 + 2⁻⁵²)(1 − 2⁻⁵²) − 1 = −2⁻¹⁰⁴ exactly.
            assert_eq!(got, -(2f64.powi(-104)));
        } else {
            assert_eq!(got, 0.0);
        }
    }

    #[test]
    fn only_the_used_helpers_are_emitted() {
        let used: std::collections::HashSet<String> = ["mul_sub".to_string()].into();
        let text = super::helpers(&used).unwrap().to_string();
        assert!(text.contains("fn mul_sub"));
        assert!(!text.contains("fn mul_add") && !text.contains("fn neg_mul_add"));
    }
}
