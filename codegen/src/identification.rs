//! The identification regressors' parameter tables emitted beside `regressor` and
//! `base_regressor` (docs/model.md §12): the names of π and β, the formulas β = K π and, in
//! baked mode, the geometry's values.

use crate::tokens::value_literal;
use crate::value::lit;
use crate::{EmitError, ParamMode};
use proc_macro2::TokenStream;
use quote::quote;

/// The names (and, baked, the values) of the regressors' parameters: `REGRESSOR_PARAMETERS`
/// (π, the columns of `regressor`), `BASE_PARAMETERS` and `BASE_FORMULAS` (β = K π, the
/// columns of `base_regressor`), and in baked mode `SPEED`, `STANDARD_VALUES` and
/// `BASE_VALUES`, the geometry's U, π and β.
pub(crate) fn identification_constants(
    sources: &mut crate::general::Sources<'_>,
    params: &ParamMode,
) -> Result<TokenStream, EmitError> {
    use symbolic::print::{Syntax, render};
    let (y, base) = sources.identification()?;
    let names: Vec<String> = y.parameters.iter().map(|p| p.name()).collect();
    let base_names: Vec<String> = (0..base.count()).map(|b| base.name(b)).collect();
    let formulas: Vec<String> = (0..base.count())
        .map(|b| render(&base.formula(b), Syntax::Text))
        .collect();
    let (p, b) = (lit(names.len()), lit(base_names.len()));
    let values = match params {
        ParamMode::Baked(v) => {
            let pi = symbolic::mechanics::regressor::standard_values(v.links(), v.moments());
            let lengths: Vec<f64> = v.links().iter().map(|l| l.length).collect();
            let beta = base.values(&lengths, &pi);
            if let Some(x) = pi.iter().chain(&beta).find(|x| !x.is_finite()) {
                return Err(EmitError::Parameters(format!(
                    "a standard or base parameter is not finite ({x})"
                )));
            }
            let pi = pi.iter().map(|&x| value_literal(x));
            let beta = beta.iter().map(|&x| value_literal(x));
            let speed = value_literal(v.speed());
            quote! {
                /// The geometry's swimming speed U, m/s: the speed of
                /// `inverse_dynamics_hydro`, at which `regressor(q, qd, qdd, SPEED)` times
                /// `STANDARD_VALUES` reproduces it.
                pub const SPEED: f64 = #speed;
                /// The standard parameters π of this geometry (SI, the order of
                /// `REGRESSOR_PARAMETERS`): `regressor(q, qd, qdd, u)` times these is
                /// `inverse_dynamics_hydro(q, qd, qdd)` at the geometry's speed.
                pub const STANDARD_VALUES: [f64; #p] = [#(#pi),*];
                /// The base parameters β = K π of this geometry (SI, the order of
                /// `BASE_PARAMETERS`): `base_regressor(q, qd, qdd, u)` times these is the
                /// same torque.
                pub const BASE_VALUES: [f64; #b] = [#(#beta),*];
            }
        }
        ParamMode::Runtime => TokenStream::new(),
    };
    Ok(quote! {
        /// The standard parameters π, the columns of `regressor` in order (docs/model.md
        /// §12.1): per link `m` (kg), `mLc` = m·Lc (kg·m), `J` = Ic + m·Lc² (kg·m²), then
        /// per link the added-mass moments `Ma0` (kg), `Ma1` (kg·m), `Ma2` (kg·m²) and the
        /// added mass per unit length at the link's ends, `mas` and `mae` (kg/m).
        pub const REGRESSOR_PARAMETERS: [&str; #p] = [#(#names),*];
        /// The base parameters β, the columns of `base_regressor` in order (docs/model.md
        /// §12.2): each named after the standard parameter that leads it, with `R` when
        /// others are regrouped into it.
        pub const BASE_PARAMETERS: [&str; #b] = [#(#base_names),*];
        /// β = K π: each base parameter as a formula in the standard parameters and the
        /// link lengths `L1` … (m), in the order of `BASE_PARAMETERS`.
        pub const BASE_FORMULAS: [&str; #b] = [#(#formulas),*];
        #values
    })
}
