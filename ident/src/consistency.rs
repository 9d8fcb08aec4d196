//! The physical-consistency check of fitted base parameters (docs/model.md §12.7).
//!
//! Every standard parameter of a real chain in water but the first moments is
//! non-negative: masses, inertias about the joint, and the added-mass moments and end
//! values (m_a ≥ 0). A first moment m·Lc has the sign of the centroid's distance along the
//! link, which may be negative (a counterweight behind the joint). For the planar chain
//! every entry of K is a non-negative polynomial in the lengths, so every base parameter
//! that holds no first moment is non-negative too. Where a link's Ma0 and Ma1 are both identified alone,
//! 0 ≤ ξ ≤ l gives Ma1 ≤ l·Ma0. A value that breaks a rule by more than three standard
//! deviations is one no real vehicle could have; within three it may be noise.

use crate::regressor::NumericRegressor;

/// One broken rule.
#[derive(Clone, Debug, PartialEq)]
pub struct Violation {
    /// The base parameter(s) concerned.
    pub name: String,
    /// The rule, in words.
    pub rule: String,
    /// How far the rule is broken, SI (positive).
    pub excess: f64,
    /// Whether it is broken by more than 3 standard deviations.
    pub significant: bool,
}

/// Checks `beta` (with standard deviations `std`) against the rules above.
pub fn check(model: &NumericRegressor, beta: &[f64], std: &[f64]) -> Vec<Violation> {
    let p = model.standard_count();
    let names = model.base_parameters();
    let standard = model.standard_names();
    let mut out = Vec::new();
    for (b, x) in names.iter().enumerate() {
        let row = &model.k()[b * p..(b + 1) * p];
        let first_moment = row
            .iter()
            .zip(standard)
            .any(|(&k, name)| k != 0.0 && name.starts_with("mLc"));
        let nonnegative = !first_moment && row.iter().all(|&k| k >= 0.0);
        if nonnegative && beta[b] < 0.0 {
            out.push(Violation {
                name: x.name.clone(),
                rule: format!(
                    "{} = {} ≥ 0 (a sum of non-negative parameters)",
                    x.name, x.formula
                ),
                excess: -beta[b],
                significant: -beta[b] > 3.0 * std[b],
            });
        }
    }
    let position = |n: &str| names.iter().position(|x| x.name == n);
    for k in 1..=model.links() {
        if let (Some(a), Some(c)) = (position(&format!("Ma0_{k}")), position(&format!("Ma1_{k}"))) {
            let l = model.lengths()[k - 1];
            let excess = beta[c] - l * beta[a];
            if excess > 0.0 {
                let s = std[c].hypot(l * std[a]);
                out.push(Violation {
                    name: format!("Ma1_{k}, Ma0_{k}"),
                    rule: format!("Ma1_{k} ≤ L{k}·Ma0_{k} (the added mass lies on the link)"),
                    excess,
                    significant: excess > 3.0 * s,
                });
            }
        }
    }
    out
}
