//! Exact derivatives of the inverse dynamics (docs/model.md §15): ∂τ/∂q and ∂τ/∂q̇ of the
//! rigid τ = H q̈ + c, and of model D's τ_D = (H + Λ) q̈ + c + Ω q̇ + E q, as Poisson series.
//!
//! The derivation differentiates the torque series it is given, term by term
//! ([`Series::diff_angle`] for the harmonics in q, [`Series::diff_symbol`] for the rate
//! symbols and for the angle symbols an entry reads linearly, such as E q), so whatever the
//! inverse dynamics contains comes along: there is one source of truth, the torque
//! ([`crate::mechanics::lagrange::Dynamics::torque`] and
//! [`crate::mechanics::ebt::Hydrodynamics::torque`]). The forward-dynamics derivatives follow
//! numerically from these (∂q̈/∂q = −H⁻¹ ∂τ/∂q at q̈ = H⁻¹(τ − c), ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇,
//! ∂q̈/∂τ = H⁻¹), since they involve H⁻¹, which is no Poisson series.

use crate::mechanics::chain::Chain;
use crate::mechanics::ebt::Hydrodynamics;
use crate::mechanics::lagrange::Dynamics as Lagrange;
use crate::{Matrix, Series, Symbol};

/// The Jacobians of one inverse-dynamics torque vector τ(q, q̇, q̈), each N × N with row i
/// the torque τ_i and column j the input.
#[derive(Debug, Clone)]
pub struct TorqueJacobians {
    /// ∂τ_i/∂q_j, N·m/rad.
    pub angle: Matrix<Series>,
    /// ∂τ_i/∂q̇_j, N·m·s/rad.
    pub rate: Matrix<Series>,
}

impl TorqueJacobians {
    /// Differentiates `torque` (N series): in q_j through its harmonics and through
    /// `angle_symbols[j]` where the series reads q_j linearly (pass `&[]` when none does),
    /// in q̇_j through `rates[j]`.
    ///
    /// # Panics
    ///
    /// If `rates` is shorter than `torque`, or `angle_symbols` is neither empty nor as long.
    #[must_use]
    pub fn of(torque: &[Series], rates: &[Symbol], angle_symbols: &[Symbol]) -> TorqueJacobians {
        let n = torque.len();
        assert!(rates.len() >= n, "one rate symbol per joint");
        assert!(
            angle_symbols.is_empty() || angle_symbols.len() >= n,
            "one angle symbol per joint, or none"
        );
        let angle = Matrix::from_fn(n, n, |i, j| {
            let mut d = torque[i].diff_angle(j);
            if let Some(&s) = angle_symbols.get(j) {
                d += &torque[i].diff_symbol(s);
            }
            d
        });
        let rate = Matrix::from_fn(n, n, |i, j| torque[i].diff_symbol(rates[j]));
        TorqueJacobians { angle, rate }
    }
}

/// The derivatives of the rigid and of model D's inverse dynamics of a chain.
#[derive(Debug, Clone)]
pub struct Derivatives {
    /// Of the rigid τ = H q̈ + c.
    pub rigid: TorqueJacobians,
    /// Of τ_D = τ + Λ q̈ + Ω q̇ + E q (the discrete EBT at the speed symbol U).
    pub hydro: TorqueJacobians,
}

impl Derivatives {
    /// The derivatives of `lagrange`'s torque and of it plus `hydro`'s.
    #[must_use]
    pub fn of(chain: &Chain, lagrange: &Lagrange, hydro: &Hydrodynamics) -> Derivatives {
        let rigid = TorqueJacobians::of(&lagrange.torque, &chain.rate, &[]);
        let total: Vec<Series> = lagrange
            .torque
            .iter()
            .zip(&hydro.torque)
            .map(|(a, b)| a + b)
            .collect();
        let hydro = TorqueJacobians::of(&total, &chain.rate, &hydro.symbols.angle);
        Derivatives { rigid, hydro }
    }

    /// Derives the chain's Lagrangian dynamics and EBT and differentiates them.
    #[must_use]
    pub fn derive(chain: &Chain) -> Derivatives {
        Derivatives::of(
            chain,
            &Lagrange::derive(chain),
            &Hydrodynamics::derive(chain),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    /// The two-link arm in closed form (Spong, Robot Modeling and Control §7.4): with
    /// a = m2 L1 Lc2, τ1 = H11 q̈1 + H12 q̈2 − a sin q2 (2 q̇1 q̇2 + q̇2²) and
    /// τ2 = H12 q̈1 + H22 q̈2 + a sin q2 q̇1², where H11 ∋ 2a cos q2 and H12 ∋ a cos q2, so
    /// ∂τ1/∂q2 = −a sin q2 (2 q̈1 + q̈2) − a cos q2 (2 q̇1 q̇2 + q̇2²),
    /// ∂τ2/∂q2 = −a sin q2 q̈1 + a cos q2 q̇1², ∂τ/∂q1 = 0,
    /// ∂τ1/∂q̇1 = −2a sin q2 q̇2, ∂τ1/∂q̇2 = −2a sin q2 (q̇1 + q̇2), ∂τ2/∂q̇1 = 2a sin q2 q̇1.
    #[test]
    fn two_link_closed_form() {
        let chain = Chain::new(2).unwrap();
        let lagrange = Lagrange::derive(&chain);
        let d = TorqueJacobians::of(&lagrange.torque, &chain.rate, &[]);
        let a = &(&s("m2") * &s("L1")) * &s("Lc2");
        let (sin2, cos2) = (Series::sin(&[0, 1]), Series::cos(&[0, 1]));
        let (qd1, qd2) = (Series::symbol(chain.rate[0]), Series::symbol(chain.rate[1]));
        let (qdd1, qdd2) = (
            Series::symbol(chain.accel[0]),
            Series::symbol(chain.accel[1]),
        );
        let two = crate::Rational::integer(2);
        let vel1 = &(&qd1 * &qd2).scale(two) + &(&qd2 * &qd2);
        let dt1_dq2 = -&(&(&(&a * &sin2) * &(&qdd1.scale(two) + &qdd2)) + &(&(&a * &cos2) * &vel1));
        let dt2_dq2 = &(-&(&(&a * &sin2) * &qdd1)) + &(&(&a * &cos2) * &(&qd1 * &qd1));
        let zero = |x: Series| x.is_zero();
        assert!(d.angle[(0, 0)].is_zero() && d.angle[(1, 0)].is_zero());
        assert!(zero(&d.angle[(0, 1)] - &dt1_dq2), "{}", d.angle[(0, 1)]);
        assert!(zero(&d.angle[(1, 1)] - &dt2_dq2), "{}", d.angle[(1, 1)]);
        let k = (&a * &sin2).scale(two);
        assert!(zero(&d.rate[(0, 0)] + &(&k * &qd2)));
        assert!(zero(&d.rate[(0, 1)] + &(&k * &(&qd1 + &qd2))));
        assert!(zero(&d.rate[(1, 0)] - &(&k * &qd1)));
        assert!(d.rate[(1, 1)].is_zero());
    }

    /// Model D adds exactly E to ∂τ/∂q and Ω to ∂τ/∂q̇.
    #[test]
    fn hydro_adds_stiffness_and_damping() {
        let chain = Chain::new(3).unwrap();
        let hydro = Hydrodynamics::derive(&chain);
        let d = Derivatives::derive(&chain);
        for i in 0..3 {
            for j in 0..3 {
                let de =
                    &(&d.hydro.angle[(i, j)] - &d.rigid.angle[(i, j)]) - &hydro.stiffness[(i, j)];
                assert!(de.is_zero(), "E[{i}][{j}]: {de}");
                let dw = &(&d.hydro.rate[(i, j)] - &d.rigid.rate[(i, j)]) - &hydro.omega[(i, j)];
                assert!(dw.is_zero(), "Ω[{i}][{j}]: {dw}");
            }
        }
    }
}
