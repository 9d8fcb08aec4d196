//! Operation counts of the generated dynamics set against the unoptimized term-by-term
//! expansion of the same canonical series (what the thesis's Maple output of Appendices A and
//! B amounts to when evaluated as printed). `fishdyn codegen --stats` prints them; section 7 of
//! the report shows them.

use crate::error::CliError;
use codegen::{OpCount, Parameters, expanded_counts};
use symbolic::Series;
use symbolic::mechanics::base_parameters::BaseParameters;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::lagrange::Dynamics;
use symbolic::mechanics::regressor::Regressor;

/// Unoptimized counts of the functions that are plain series: every term evaluated on
/// its own, every trig factor a fresh call (with the baked `values`, zero terms drop out).
pub fn expanded(
    n: usize,
    values: Option<&Parameters>,
) -> Result<Vec<(&'static str, OpCount)>, CliError> {
    let chain = Chain::new(n)?;
    let d = Dynamics::derive(&chain);
    let bind = |s: &Series| match values {
        Some(v) => {
            let b = chain.bindings(v.links());
            s.bind(&|x| b.get(&x).copied())
        }
        None => s.bind(&|_| None),
    };
    let upper: Vec<Series<f64>> = (0..n)
        .flat_map(|i| (i..n).map(move |j| (i, j)))
        .map(|(i, j)| bind(&d.inertia[(i, j)]))
        .collect();
    let all = |v: &[Series]| v.iter().map(bind).collect::<Vec<_>>();
    let cm: Vec<Series> = d.coriolis_matrix.iter().cloned().collect();
    Ok(vec![
        ("inertia", expanded_counts(&upper)),
        ("coriolis", expanded_counts(&all(&d.coriolis))),
        ("coriolis_matrix", expanded_counts(&all(&cm))),
        ("inverse_dynamics", expanded_counts(&all(&d.torque))),
    ])
}

/// Unoptimized counts of the identification regressors Y and Y_B (docs/model.md §12): every
/// term of every entry evaluated on its own, with the baked lengths of `values` bound (the
/// state and the speed U stay variables).
pub fn expanded_regressors(
    n: usize,
    values: Option<&Parameters>,
) -> Result<Vec<(&'static str, OpCount)>, CliError> {
    let chain = Chain::new(n)?;
    let y = Regressor::derive(&chain).map_err(|source| CliError::Regressor { links: n, source })?;
    let base =
        BaseParameters::of(&y).map_err(|source| CliError::BaseParameters { links: n, source })?;
    let lengths: Vec<(symbolic::Symbol, f64)> = match values {
        Some(v) => chain
            .length
            .iter()
            .zip(v.links())
            .map(|(&s, l)| (s, l.length))
            .collect(),
        None => Vec::new(),
    };
    let bind = |s: &Series| {
        s.bind(&|x| {
            lengths
                .iter()
                .find(|(l, _)| *l == x)
                .map(|&(_, value)| value)
        })
    };
    let all = |m: &symbolic::Matrix<Series>| m.iter().map(bind).collect::<Vec<_>>();
    Ok(vec![
        ("regressor", expanded_counts(&all(&y.matrix))),
        (
            "base_regressor",
            expanded_counts(&all(&base.base_regressor(&y))),
        ),
    ])
}
