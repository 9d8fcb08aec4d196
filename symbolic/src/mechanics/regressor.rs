//! The joint-torque regressor of the chain in water (docs/model.md §12.1):
//! τ = Y(q, q̇, q̈; U) π, with τ the torque of the rigid chain plus the discrete
//! elongated-body load (blocks A + D, [`super::lagrange`] + [`super::ebt`]) and π the
//! *standard parameters*, in which τ is linear once the link lengths L are known.
//!
//! Per link k the standard parameters are
//!
//! | symbol | meaning | unit |
//! |---|---|---|
//! | `m{k}` | mass m_k | kg |
//! | `mLc{k}` | first moment about joint k, m_k Lc_k | kg·m |
//! | `J{k}` | inertia about joint k, Ic_k + m_k Lc_k² | kg·m² |
//! | `Ma0_{k}` | added mass ∫ m_a dξ | kg |
//! | `Ma1_{k}` | its first moment about joint k, ∫ ξ m_a dξ | kg·m |
//! | `Ma2_{k}` | its second moment about joint k, ∫ ξ² m_a dξ | kg·m² |
//! | `mas_{k}` | added mass per unit length at joint k, m_a(0) | kg/m |
//! | `mae_{k}` | added mass per unit length at the link's distal end, m_a(l_k) | kg/m |
//!
//! ordered rigid first (link by link: m, mLc, J), then hydrodynamic (link by link: Ma0,
//! Ma1, Ma2, mas, mae), P = 8N in all. The column of π_p is ∂τ/∂π_p of τ written in
//! these parameters: Ic_k is replaced by J_k − m_k Lc_k² and every m_k Lc_k by the
//! symbol `mLc{k}` (the m_k Lc_k² terms cancel exactly, which [`Regressor::derive`]
//! checks). The entries are Poisson series in the joint angles (trigonometric), rates
//! `qd{j}`, accelerations `qdd{j}`, the hydrodynamic angle variables `q{j}` (E q is
//! linear in the angles), the speed `U` and the lengths `L{k}`.
//!
//! ```
//! use symbolic::mechanics::{chain::Chain, regressor::Regressor};
//! let y = Regressor::derive(&Chain::new(1).unwrap()).unwrap();
//! // One link: τ = (J1 + Ma2_1) q̈1 + U L1² mae_1 q̇1 + U² (L1 mae_1 − Ma0_1) q1.
//! assert_eq!(y.column("J1").unwrap()[0].to_string(), "qdd1");
//! assert_eq!(y.column("Ma0_1").unwrap()[0].to_string(), "-U^2*q1");
//! ```

use super::chain::{Chain, Coordinates};
use super::ebt::{HydroSymbols, Hydrodynamics};
use super::lagrange::Dynamics as Lagrange;
use crate::atom::{Monomial, Symbol};
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::{Series, Term};
use dynamics::{Link, Moments};
use thiserror::Error;

/// Why a regressor could not be derived.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum RegressorError {
    /// The regressor is written in relative joint angles (the coordinates of the torques).
    #[error("the regressor needs a chain in relative joint angles")]
    Coordinates,
    /// A term of the torque is not linear in the standard parameters (an internal
    /// invariant of the mechanics: it would mean the parametrization is wrong).
    #[error("row {row}: the term {term} is not linear in the standard parameters")]
    NotLinear {
        /// 0-based joint.
        row: usize,
        /// The offending term.
        term: String,
    },
}

/// The kind of a standard parameter (see the module documentation for the table).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// m_k, kg.
    Mass,
    /// m_k Lc_k, kg·m.
    FirstMoment,
    /// J_k = Ic_k + m_k Lc_k², kg·m².
    Inertia,
    /// ∫ m_a dξ over the link, kg.
    AddedMass,
    /// ∫ ξ m_a dξ, kg·m.
    AddedFirstMoment,
    /// ∫ ξ² m_a dξ, kg·m².
    AddedSecondMoment,
    /// m_a(0), kg/m.
    AddedMassStart,
    /// m_a(l), kg/m.
    AddedMassEnd,
}

impl Kind {
    /// The rigid-body kinds, in π order within a link.
    pub const RIGID: [Kind; 3] = [Kind::Mass, Kind::FirstMoment, Kind::Inertia];
    /// The hydrodynamic kinds, in π order within a link (the order of
    /// [`dynamics::Moments::to_array`]).
    pub const HYDRO: [Kind; 5] = [
        Kind::AddedMass,
        Kind::AddedFirstMoment,
        Kind::AddedSecondMoment,
        Kind::AddedMassStart,
        Kind::AddedMassEnd,
    ];

    /// Whether this is a rigid-body parameter.
    pub fn is_rigid(self) -> bool {
        Kind::RIGID.contains(&self)
    }

    /// The symbol name of this kind for 1-based link `k`.
    pub fn symbol_name(self, k: usize) -> String {
        match self {
            Kind::Mass => format!("m{k}"),
            Kind::FirstMoment => format!("mLc{k}"),
            Kind::Inertia => format!("J{k}"),
            Kind::AddedMass => format!("Ma0_{k}"),
            Kind::AddedFirstMoment => format!("Ma1_{k}"),
            Kind::AddedSecondMoment => format!("Ma2_{k}"),
            Kind::AddedMassStart => format!("mas_{k}"),
            Kind::AddedMassEnd => format!("mae_{k}"),
        }
    }

    /// SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Kind::Mass | Kind::AddedMass => "kg",
            Kind::FirstMoment | Kind::AddedFirstMoment => "kg·m",
            Kind::Inertia | Kind::AddedSecondMoment => "kg·m²",
            Kind::AddedMassStart | Kind::AddedMassEnd => "kg/m",
        }
    }

    /// What the parameter is, physically.
    pub fn meaning(self) -> &'static str {
        match self {
            Kind::Mass => "mass of the link (with its free-flood water)",
            Kind::FirstMoment => "first moment of the link's mass about its proximal joint, m·Lc",
            Kind::Inertia => "moment of inertia about the proximal joint, Ic + m·Lc²",
            Kind::AddedMass => "added mass of the link, ∫ m_a dξ",
            Kind::AddedFirstMoment => {
                "first moment of the added mass about the proximal joint, ∫ ξ m_a dξ"
            }
            Kind::AddedSecondMoment => {
                "second moment of the added mass about the proximal joint, ∫ ξ² m_a dξ"
            }
            Kind::AddedMassStart => "added mass per unit length at the proximal joint, m_a(0)",
            Kind::AddedMassEnd => "added mass per unit length at the distal end, m_a(l)",
        }
    }
}

/// One standard parameter: its kind, its link (0-based) and its symbol.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Parameter {
    /// What it is.
    pub kind: Kind,
    /// 0-based link.
    pub link: usize,
    /// Its symbol in the regressor's series.
    pub symbol: Symbol,
}

impl Parameter {
    /// The symbol's name, e.g. `mLc2` or `Ma0_3`.
    pub fn name(&self) -> String {
        self.kind.symbol_name(self.link + 1)
    }
}

/// The standard parameters of an N-link chain in π order (see the module documentation).
pub fn standard_parameters(n: usize) -> Vec<Parameter> {
    let mut out = Vec::with_capacity(8 * n);
    for kinds in [&Kind::RIGID[..], &Kind::HYDRO[..]] {
        for link in 0..n {
            for &kind in kinds {
                out.push(Parameter {
                    kind,
                    link,
                    symbol: Symbol::new(&kind.symbol_name(link + 1)),
                });
            }
        }
    }
    out
}

/// The numeric standard parameters π (SI, π order) of links and their added-mass moments.
///
/// # Panics
///
/// If `moments` has fewer rows than `links` (a programming error).
#[track_caller]
pub fn standard_values(links: &[Link], moments: &[Moments]) -> Vec<f64> {
    assert!(
        moments.len() >= links.len(),
        "{} links but {} rows of moments",
        links.len(),
        moments.len()
    );
    let mut out = Vec::with_capacity(8 * links.len());
    for l in links {
        out.extend([
            l.mass,
            l.mass * l.centroid,
            l.inertia + l.mass * l.centroid * l.centroid,
        ]);
    }
    for m in &moments[..links.len()] {
        out.extend(m.to_array());
    }
    out
}

/// The regressor of an N-link chain: Y (N × P) and the standard parameters.
#[derive(Clone, Debug)]
pub struct Regressor {
    /// The chain (relative angles); its `L{k}` symbols are the known lengths.
    pub chain: Chain,
    /// The hydrodynamic symbols (speed `U`, angle variables `q{j}`).
    pub hydro: HydroSymbols,
    /// The standard parameters, in column order.
    pub parameters: Vec<Parameter>,
    /// Y, N × P: row i is joint i's torque, column p the coefficient of π_p (N·m per unit
    /// of the parameter).
    pub matrix: Matrix<Series>,
}

impl Regressor {
    /// Derives Y from the Lagrangian and elongated-body torques of `chain`, and proves
    /// Y π = τ exactly (the torques rewritten in the standard parameters).
    ///
    /// # Errors
    ///
    /// [`RegressorError::Coordinates`] for a chain in absolute angles,
    /// [`RegressorError::NotLinear`] if a torque term is not linear in π (an invariant).
    pub fn derive(chain: &Chain) -> Result<Regressor, RegressorError> {
        if chain.coordinates != Coordinates::Relative {
            return Err(RegressorError::Coordinates);
        }
        let n = chain.links();
        let lagrange = Lagrange::derive(chain);
        let hydro = Hydrodynamics::derive(chain);
        let parameters = standard_parameters(n);
        let symbols = StandardSymbols::new(chain, &parameters);
        let torque: Vec<Series> = (0..n)
            .map(|i| symbols.rewrite(i, &(&lagrange.torque[i] + &hydro.torque[i])))
            .collect::<Result<_, _>>()?;
        let matrix = Matrix::from_fn(n, parameters.len(), |i, p| {
            torque[i].diff_symbol(parameters[p].symbol)
        });
        let regressor = Regressor {
            chain: chain.clone(),
            hydro: hydro.symbols,
            parameters,
            matrix,
        };
        // Y π = τ: every term carries exactly one standard parameter to the first power,
        // so the columns rebuild the torque without remainder.
        for (i, t) in torque.iter().enumerate() {
            if &regressor.torque(i) != t {
                return Err(RegressorError::NotLinear {
                    row: i,
                    term: (t - &regressor.torque(i)).to_string(),
                });
            }
        }
        Ok(regressor)
    }

    /// Link count N.
    pub fn links(&self) -> usize {
        self.chain.links()
    }

    /// The column of the standard parameter named `name` (N entries), if there is one.
    pub fn column(&self, name: &str) -> Option<Vec<Series>> {
        let p = self.parameters.iter().position(|x| x.name() == name)?;
        Some(self.column_at(p))
    }

    /// Column `p` (N entries).
    pub fn column_at(&self, p: usize) -> Vec<Series> {
        (0..self.links())
            .map(|i| self.matrix[(i, p)].clone())
            .collect()
    }

    /// Row `i` of Y π: Σ_p Y_ip π_p, the torque at joint i in the standard parameters.
    pub fn torque(&self, i: usize) -> Series {
        let parts: Vec<Series> = self
            .parameters
            .iter()
            .enumerate()
            .map(|(p, x)| self.matrix[(i, p)].mul_monomial(Monomial::power(x.symbol, 1)))
            .collect();
        Series::sum(&parts)
    }

    /// The symbols of the state the entries are functions of (besides the joint angles'
    /// sines and cosines): the rates q̇, accelerations q̈, the angle variables q of the
    /// linear hydrodynamics, and U.
    pub fn state(&self) -> Vec<Symbol> {
        let mut s: Vec<Symbol> = self
            .chain
            .rate
            .iter()
            .chain(&self.chain.accel)
            .chain(&self.hydro.angle)
            .copied()
            .collect();
        s.push(self.hydro.speed);
        s
    }

    /// `s` (a series in the standard parameters) written in the physical parameters:
    /// `mLc{k}` → m_k Lc_k and `J{k}` → Ic_k + m_k Lc_k².
    pub fn to_physical(&self, s: &Series) -> Series {
        let mut out = s.clone();
        for p in &self.parameters {
            let (m, lc, ic) = (
                Series::symbol(self.chain.mass[p.link]),
                Series::symbol(self.chain.centroid[p.link]),
                Series::symbol(self.chain.inertia[p.link]),
            );
            let value = match p.kind {
                Kind::FirstMoment => &m * &lc,
                Kind::Inertia => &ic + &(&m * &lc.pow(2)),
                _ => continue,
            };
            out = out.substitute(p.symbol, &value);
        }
        out
    }
}

/// The symbols of the rewrite from physical to standard parameters.
struct StandardSymbols {
    mass: Vec<Symbol>,
    centroid: Vec<Symbol>,
    inertia: Vec<Symbol>,
    first_moment: Vec<Symbol>,
    inertia_joint: Vec<Symbol>,
    /// Every standard-parameter symbol.
    all: Vec<Symbol>,
}

impl StandardSymbols {
    fn new(chain: &Chain, parameters: &[Parameter]) -> StandardSymbols {
        let of = |kind: Kind| -> Vec<Symbol> {
            parameters
                .iter()
                .filter(|p| p.kind == kind)
                .map(|p| p.symbol)
                .collect()
        };
        StandardSymbols {
            mass: chain.mass.clone(),
            centroid: chain.centroid.clone(),
            inertia: chain.inertia.clone(),
            first_moment: of(Kind::FirstMoment),
            inertia_joint: of(Kind::Inertia),
            all: parameters.iter().map(|p| p.symbol).collect(),
        }
    }

    /// τ_row in the standard parameters: Ic_k → J_k − m_k Lc_k², then m_k Lc_k → mLc_k.
    /// Every resulting term must carry exactly one standard parameter, to the first power.
    fn rewrite(&self, row: usize, tau: &Series) -> Result<Series, RegressorError> {
        let mut s = tau.clone();
        for k in 0..self.mass.len() {
            let j_minus = &Series::symbol(self.inertia_joint[k])
                - &(&Series::symbol(self.mass[k]) * &Series::symbol(self.centroid[k]).pow(2));
            s = s.substitute(self.inertia[k], &j_minus);
        }
        let mut terms = Vec::with_capacity(s.len());
        for t in s.terms() {
            let mut factors = t.mono.factors();
            for k in 0..self.mass.len() {
                let lc = self.centroid[k];
                let e = t.mono.degree_in(lc);
                if e == 0 {
                    continue;
                }
                let has_mass = t.mono.degree_in(self.mass[k]) == 1;
                if e != 1 || !has_mass {
                    return Err(RegressorError::NotLinear {
                        row,
                        term: Series::term(t.coeff, t.mono, t.trig).to_string(),
                    });
                }
                factors.retain(|&(x, _)| x != lc && x != self.mass[k]);
                factors.push((self.first_moment[k], 1));
            }
            let mono = Monomial::from_factors(&factors);
            let degree: u32 = self.all.iter().map(|&x| mono.degree_in(x)).sum();
            if degree != 1 {
                return Err(RegressorError::NotLinear {
                    row,
                    term: Series::term(t.coeff, t.mono, t.trig).to_string(),
                });
            }
            terms.push(Term {
                trig: t.trig,
                mono,
                coeff: t.coeff,
            });
        }
        let out = Series::from_terms(terms);
        // The m_k Lc_k² terms of the substitution cancel against the kinetic energy's
        // own; a surviving one was caught above. Keep the exact coefficients.
        debug_assert!(out.terms().iter().all(|t| t.coeff != Rational::ZERO));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atom::Symbol;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    /// Y π equals blocks A + D in the physical parameters, exactly, for 1 to 4 links.
    #[test]
    fn y_pi_is_the_torque_of_the_chain_in_water() {
        for n in 1..=4 {
            let chain = Chain::new(n).unwrap();
            let y = Regressor::derive(&chain).unwrap();
            let lagrange = Lagrange::derive(&chain);
            let hydro = Hydrodynamics::derive(&chain);
            assert_eq!(y.parameters.len(), 8 * n);
            for i in 0..n {
                let want = &lagrange.torque[i] + &hydro.torque[i];
                assert_eq!(y.to_physical(&y.torque(i)), want, "n = {n}, row {i}");
            }
            // No column mentions a standard or physical parameter: Y depends on the
            // state, the lengths and U only.
            let lengths = &chain.length;
            let state = y.state();
            for e in y.matrix.iter() {
                for x in e.symbols() {
                    assert!(lengths.contains(&x) || state.contains(&x), "{x} in {e}");
                }
            }
        }
    }

    /// Two links by hand (Spong §7.4 in the standard parameters): with
    /// H11 = J1 + J2 + m2 L1² + 2 L1 mLc2 cos q2, H12 = J2 + L1 mLc2 cos q2, H22 = J2,
    /// c1 = −L1 mLc2 sin q2 (2 q̇1 q̇2 + q̇2²), c2 = L1 mLc2 sin q2 q̇1².
    #[test]
    fn two_link_rigid_columns_by_hand() {
        let y = Regressor::derive(&Chain::new(2).unwrap()).unwrap();
        let (qdd1, qdd2, qd1, qd2, l1) = (s("qdd1"), s("qdd2"), s("qd1"), s("qd2"), s("L1"));
        let (cos2, sin2) = (Series::cos(&[0, 1]), Series::sin(&[0, 1]));
        let two = Rational::integer(2);
        let col = |name: &str| y.column(name).unwrap();
        assert_eq!(col("J1"), vec![qdd1.clone(), Series::zero()]);
        assert_eq!(col("J2"), vec![&qdd1 + &qdd2, &qdd1 + &qdd2]);
        assert_eq!(col("m1"), vec![Series::zero(), Series::zero()]);
        assert_eq!(col("mLc1"), vec![Series::zero(), Series::zero()]);
        assert_eq!(col("m2"), vec![&l1.pow(2) * &qdd1, Series::zero()]);
        let row1 = &(&(&l1 * &cos2) * &(&qdd1.scale(two) + &qdd2))
            - &(&(&l1 * &sin2) * &(&(&qd1 * &qd2).scale(two) + &qd2.pow(2)));
        let row2 = &(&(&l1 * &cos2) * &qdd1) + &(&(&l1 * &sin2) * &qd1.pow(2));
        assert_eq!(col("mLc2"), vec![row1, row2]);
    }

    #[test]
    fn standard_values_follow_the_column_order() {
        let link = Link {
            mass: 2.0,
            inertia: 0.1,
            length: 0.5,
            centroid: 0.2,
            lateral_centroid: 0.0,
        };
        let m = Moments::from_array([1.0, 2.0, 3.0, 4.0, 5.0]);
        let v = standard_values(&[link, link], &[m, m]);
        assert_eq!(v.len(), 16);
        assert_eq!(&v[..3], &[2.0, 2.0 * 0.2, 0.1 + 2.0 * 0.2 * 0.2]);
        assert_eq!(&v[6..11], &[1.0, 2.0, 3.0, 4.0, 5.0]);
        let names: Vec<String> = standard_parameters(2).iter().map(Parameter::name).collect();
        assert_eq!(&names[..4], &["m1", "mLc1", "J1", "m2"]);
        assert_eq!(&names[6..9], &["Ma0_1", "Ma1_1", "Ma2_1"]);
    }
}
