//! The one path from symbolic expressions to numbers.

use crate::ModelError;
use dynamics::{Link, Moments};
use std::collections::HashMap;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::{Series, Symbol, Trig};

/// Numeric values of parameter symbols (SI), and the evaluation of series with them.
///
/// Every symbol of an evaluated series must have a value, or be one of the state symbols
/// the caller names (joint rates and accelerations, bound per call): an unbound symbol is
/// [`ModelError::Unbound`], never a silent 0 or NaN.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bindings {
    values: HashMap<Symbol, f64>,
}

impl Bindings {
    /// No values yet.
    #[must_use]
    pub fn new() -> Bindings {
        Bindings::default()
    }

    /// Adds the link parameters of `chain` (mass, inertia, length, centroid per link).
    #[must_use]
    pub fn with_chain(mut self, chain: &Chain, links: &[Link]) -> Bindings {
        self.values.extend(chain.bindings(links));
        self
    }

    /// Adds the hydrodynamic symbols of `hydro`: the per-link moments and the speed U (m/s).
    #[must_use]
    pub fn with_hydro(
        mut self,
        hydro: &Hydrodynamics,
        moments: &[Moments],
        speed: f64,
    ) -> Bindings {
        self.values.extend(hydro.bindings(moments, speed));
        self
    }

    /// Adds one value.
    #[must_use]
    pub fn with(mut self, symbol: Symbol, value: f64) -> Bindings {
        self.values.insert(symbol, value);
        self
    }

    /// The value of `symbol`, if bound.
    #[must_use]
    pub fn get(&self, symbol: Symbol) -> Option<f64> {
        self.values.get(&symbol).copied()
    }

    fn check(&self, s: &Series, state: &[Symbol]) -> Result<(), ModelError> {
        match s
            .symbols()
            .into_iter()
            .find(|x| !state.contains(x) && !self.values.contains_key(x))
        {
            Some(x) => Err(ModelError::Unbound(x.name())),
            None => Ok(()),
        }
    }

    /// The number a parameter-only series stands for (no joint angles, rates or
    /// accelerations).
    ///
    /// # Errors
    ///
    /// [`ModelError::Unbound`] for a symbol without a value (a state symbol included).
    pub fn value(&self, s: &Series) -> Result<f64, ModelError> {
        self.check(s, &[])?;
        if let Some(t) = s.terms().iter().find(|t| t.trig != Trig::One) {
            return Err(ModelError::Unbound(format!(
                "joint angle of {} in a parameter-only expression",
                Series::term(t.coeff, t.mono, t.trig)
            )));
        }
        Ok(s.eval(&[], &|x| self.values[&x]))
    }

    /// `s` with every bound symbol folded into its coefficients, leaving only the `state`
    /// symbols (and the joint angles) to be supplied at evaluation.
    ///
    /// # Errors
    ///
    /// [`ModelError::Unbound`] for a symbol that is neither bound nor in `state`.
    pub fn bind(&self, s: &Series, state: &[Symbol]) -> Result<Series<f64>, ModelError> {
        self.check(s, state)?;
        Ok(s.bind(&|x| self.get(x)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unbound_symbol_is_an_error_not_a_number() {
        let (a, b) = (Symbol::new("alpha_b"), Symbol::new("beta_b"));
        let s = &Series::symbol(a) * &Series::symbol(b);
        let bound = Bindings::new().with(a, 2.0);
        assert_eq!(bound.value(&s), Err(ModelError::Unbound("beta_b".into())));
        assert_eq!(bound.clone().with(b, 3.0).value(&s), Ok(6.0));
        // b as a state symbol: bound later, per call.
        let partial = bound.bind(&s, &[b]).unwrap();
        assert_eq!(partial.eval(&[], &|_| 5.0), 10.0);
        assert!(bound.bind(&s, &[]).is_err());
    }

    #[test]
    fn a_joint_angle_is_not_a_parameter() {
        let s = Series::<symbolic::Rational>::cos(&[1]);
        assert!(matches!(
            Bindings::new().value(&s),
            Err(ModelError::Unbound(_))
        ));
    }
}
