//! Operation counts: of the emitted code (by walking its syntax tree, so the count is
//! of what is really emitted) and of the unoptimized expansion (every series term
//! evaluated on its own), for comparison.

use crate::EmitError;
use proc_macro2::TokenStream;
use symbolic::{Series, Trig};
use syn::visit::Visit;

/// Floating-point operations of one function: subtractions count as additions,
/// negations are free, a fused multiply-add (`mul_add` and kin) counts one of each, `trig` counts sin and cos evaluations (two per angle of a `sin_cos`
/// call).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// sin and cos evaluations.
    pub trig: usize,
}

struct Counter(OpCount);

impl<'ast> Visit<'ast> for Counter {
    fn visit_bin_op(&mut self, op: &'ast syn::BinOp) {
        match op {
            syn::BinOp::Add(_)
            | syn::BinOp::Sub(_)
            | syn::BinOp::AddAssign(_)
            | syn::BinOp::SubAssign(_) => self.0.add += 1,
            syn::BinOp::Mul(_) | syn::BinOp::MulAssign(_) => self.0.mul += 1,
            syn::BinOp::Div(_) | syn::BinOp::DivAssign(_) => self.0.div += 1,
            _ => {}
        }
    }

    fn visit_expr_call(&mut self, call: &'ast syn::ExprCall) {
        if let syn::Expr::Path(p) = &*call.func
            && crate::fused::NAMES.iter().any(|n| p.path.is_ident(n))
        {
            // A fused multiply-add: one multiplication and one addition.
            self.0.mul += 1;
            self.0.add += 1;
        }
        if let syn::Expr::Path(p) = &*call.func
            && p.path.is_ident("sin_cos")
        {
            // `sin_cos([x…])`: a sine and a cosine per array element.
            let angles = match call.args.first() {
                Some(syn::Expr::Array(a)) => a.elems.len(),
                _ => 1,
            };
            self.0.trig += 2 * angles;
        }
        syn::visit::visit_expr_call(self, call);
    }
}

/// Counts the operations of an emitted function body.
pub fn count_function(body: &TokenStream) -> Result<OpCount, EmitError> {
    let block: syn::Block = syn::parse2(quote::quote!({ #body }))
        .map_err(|e| EmitError::Derivation(format!("emitted body does not parse: {e}")))?;
    let mut c = Counter(OpCount::default());
    c.visit_block(&block);
    Ok(c.0)
}

/// Counts of the unoptimized expansion of `entries` (with numeric coefficients): each
/// term is coefficient × monomial × trig, every trig factor a fresh sin or cos call of
/// its argument k·q (whose integer combination costs |k|₁ − 1 additions and a
/// multiplication per coefficient other than ±1), terms summed per entry.
pub fn expanded_counts(entries: &[Series<f64>]) -> OpCount {
    let mut c = OpCount::default();
    for e in entries {
        let terms = e.terms();
        if terms.is_empty() {
            continue;
        }
        c.add += terms.len() - 1;
        for t in terms {
            let mut factors = t.mono.degree() as usize;
            if t.coeff.abs() != 1.0 {
                factors += 1;
            }
            if t.trig != Trig::One {
                factors += 1;
                c.trig += 1;
                let k = t.trig.harmonic().coefficients();
                let nz = k.iter().filter(|&&x| x != 0).count();
                c.add += nz.saturating_sub(1);
                c.mul += k.iter().filter(|&&x| x.abs() > 1).count();
            }
            c.mul += factors.saturating_sub(1);
        }
    }
    c
}
