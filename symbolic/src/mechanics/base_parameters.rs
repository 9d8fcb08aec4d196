//! Exact base parameters of the regressor (docs/model.md §12.2): the combinations
//! β = K π of the standard parameters that the torques determine, found by exact linear
//! dependence among the columns of Y in the canonical form, not by numeric rank.
//!
//! Each column of Y is a vector over the basis of (joint row, monomial in the state
//! q̇, q̈, q, U, trigonometric factor) with coefficients that are polynomials in the known
//! lengths L. Columns are taken in a fixed priority order (inertias J, first moments mLc,
//! then the added-mass parameters Ma0, Ma1, mas, mae, then Ma2 and the masses m last) and
//! reduced against the columns kept so far by exact polynomial arithmetic (column
//! echelon form over ℚ[L]). A column that reduces to zero is an exact combination
//! Y_d = Σ_b K_bd Y_kept(b) of kept ones; its parameter is *regrouped* into theirs:
//! β_b = π_kept(b) + Σ_d K_bd π_d. Every relation is then proven exactly as series
//! identities ([`BaseParameters::of`] fails otherwise), and the kept columns are
//! independent over ℚ(L) because each has a non-zero pivot coefficient where the kept
//! columns after it are zero. The count B is therefore the exact generic rank.
//!
//! For a horizontal planar chain with a fixed base the counts are ([`expected_count`]):
//! 2N − 1 for the rigid body, 4N − 1 for the added mass alone, 5N − 2 together.
//!
//! ```
//! use symbolic::mechanics::{base_parameters::BaseParameters, chain::Chain, regressor::Regressor};
//! let y = Regressor::derive(&Chain::new(2).unwrap()).unwrap();
//! let base = BaseParameters::of(&y).unwrap();
//! assert_eq!(base.count(), 8);
//! assert_eq!(base.name(0), "J1R");
//! assert_eq!(base.formula(0).to_string(), "J1 + Ma2_1 + L1^2*m2");
//! ```

use super::regressor::{Kind, Parameter, Regressor};
use crate::atom::{Monomial, Symbol, Trig};
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::{Series, Term};
use std::cmp::Ordering;
use std::collections::{BTreeMap, HashMap};
use thiserror::Error;

/// Why the base parameters could not be found.
#[derive(Debug, Error, PartialEq, Eq)]
pub enum BaseError {
    /// A dependent column is a combination of the kept ones whose coefficients are not
    /// polynomials in the lengths for this pivot order (never the case for the planar
    /// chain; the message names the column).
    #[error("the column of {parameter} is not a polynomial combination of the kept columns")]
    NotPolynomial {
        /// The column being reduced.
        parameter: String,
    },
    /// A relation found by elimination does not hold as a series identity (an internal
    /// invariant; names the column).
    #[error("the relation found for {parameter} does not hold exactly")]
    Unproven {
        /// The dependent column.
        parameter: String,
    },
}

/// Which columns of Y an analysis considers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Part {
    /// The rigid body alone (m, mLc, J).
    Rigid,
    /// The added mass alone (Ma0, Ma1, Ma2, mas, mae).
    Hydrodynamic,
    /// Everything: the model fishdyn identifies.
    Combined,
}

impl Part {
    fn includes(self, kind: Kind) -> bool {
        match self {
            Part::Rigid => kind.is_rigid(),
            Part::Hydrodynamic => !kind.is_rigid(),
            Part::Combined => true,
        }
    }
}

/// The number of base parameters theory predicts for an N-link horizontal planar chain
/// with a fixed base and its centroids on the link lines (docs/model.md §12.2):
///
/// - rigid body, 2N − 1: a link's mass acts on the links before it only as a point mass
///   at its proximal joint, so every m_k regroups into the inertias J_l and first moments
///   mLc_l of the links l < k (J_l + L_l² Σ_(k>l) m_k, mLc_l + L_l Σ_(k>l) m_k) and no mass
///   is identifiable alone; link 1 turns about a fixed axis without gravity, so its first
///   moment mLc_1 has no effect. That leaves J_1 … J_N and mLc_2 … mLc_N.
/// - added mass alone, 4N − 1: on link 1 the first moment Ma1_1 enters the inertial
///   force (2U θ̇ M1) and the integrated-by-parts m_a' force (−2U θ̇ M1) with opposite
///   signs and cancels, and m_a(0) at joint 1 has a zero lever (d = 0). With the joint
///   terms (docs/model.md §5.4) the end values enter only as the jump of m_a across each
///   joint, mas_(k+1) − mae_k for k < N, and as the tip's mae_N: N combinations of the
///   2N − 1 end values. Everything else is identifiable: Ma2_k from Λ's diagonal, Ma1_k
///   (k ≥ 2) from Λ's off-diagonal, Ma0_k from E's diagonal.
/// - together, 5N − 2: Ma2_k and J_k both enter only as the constant coefficient of θ̈_k
///   (the added moment of inertia about joint k is indistinguishable from the body's own),
///   so the N pairs merge: (2N − 1) + (4N − 1) − N.
pub fn expected_count(n: usize, part: Part) -> usize {
    match part {
        Part::Rigid => 2 * n - 1,
        Part::Hydrodynamic => 4 * n - 1,
        Part::Combined => 5 * n - 2,
    }
}

/// The priority in which columns are kept: earlier kinds lead base parameters, later
/// ones are regrouped into them.
const PRIORITY: [Kind; 8] = [
    Kind::Inertia,
    Kind::FirstMoment,
    Kind::AddedMass,
    Kind::AddedFirstMoment,
    Kind::AddedMassStart,
    Kind::AddedMassEnd,
    Kind::AddedSecondMoment,
    Kind::Mass,
];

/// The base parameters of a regressor.
#[derive(Clone, Debug)]
pub struct BaseParameters {
    /// The standard parameters (the regressor's columns).
    pub parameters: Vec<Parameter>,
    /// Which columns were analysed (all for [`Part::Combined`]).
    pub part: Part,
    /// For base parameter b, the index of the standard parameter that leads it (whose
    /// column is kept in the base regressor), in priority order.
    pub kept: Vec<usize>,
    /// K, B × P: β = K π, and Y = Y_B K with Y_B the kept columns. Entries are polynomials
    /// in the lengths L (rational coefficients); kept columns are unit columns; columns of
    /// parameters outside [`BaseParameters::part`] are zero.
    pub k: Matrix<Series>,
    /// The lengths' symbols, L1 … LN.
    pub lengths: Vec<Symbol>,
}

/// An entry's place in the basis: joint row, state monomial, trigonometric factor.
type Key = (usize, Monomial, Trig);
/// A column as a sparse vector over the basis, coefficients polynomials in L.
type Vector = HashMap<Key, Series>;

impl BaseParameters {
    /// The base parameters of the whole model ([`Part::Combined`]).
    ///
    /// # Errors
    ///
    /// [`BaseError`] if a relation is not polynomial or not proven (invariants).
    pub fn of(y: &Regressor) -> Result<BaseParameters, BaseError> {
        Self::of_part(y, Part::Combined)
    }

    /// The base parameters of the columns of `part` alone.
    ///
    /// # Errors
    ///
    /// As [`BaseParameters::of`].
    pub fn of_part(y: &Regressor, part: Part) -> Result<BaseParameters, BaseError> {
        let p_count = y.parameters.len();
        let state = y.state();
        let mut order: Vec<usize> = Vec::with_capacity(p_count);
        for kind in PRIORITY.iter().filter(|&&k| part.includes(k)) {
            order.extend(
                y.parameters
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.kind == *kind)
                    .map(|(i, _)| i),
            );
        }
        struct Kept {
            parameter: usize,
            pivot: Key,
            value: Series,
            vector: Vector,
            combination: HashMap<usize, Series>,
        }
        let mut kept: Vec<Kept> = Vec::new();
        // (dependent parameter, combination of it and the kept columns that is zero)
        let mut relations: Vec<(usize, HashMap<usize, Series>)> = Vec::new();
        for &p in &order {
            let mut v = vectorize(y, p, &state);
            let mut combination = HashMap::from([(p, Series::one())]);
            for k in &kept {
                let Some(x) = v.get(&k.pivot).cloned() else {
                    continue;
                };
                match quotient(&x, &k.value) {
                    Some(f) => {
                        subtract(&mut v, &f, &k.vector);
                        subtract(&mut combination, &f, &k.combination);
                    }
                    None => {
                        // Fraction-free step: v ← p_k v − x w_k keeps every entry a
                        // polynomial; the scale is divided out of the relation at the end.
                        scale(&mut v, &k.value);
                        scale(&mut combination, &k.value);
                        subtract(&mut v, &x, &k.vector);
                        subtract(&mut combination, &x, &k.combination);
                    }
                }
            }
            if v.is_empty() {
                // c_p Y_p + Σ c_q Y_q = 0: divide by c_p (exact when K is polynomial).
                let lead = combination[&p].clone();
                let mut relation = HashMap::new();
                for (q, c) in combination {
                    let r = quotient(&c, &lead).ok_or_else(|| BaseError::NotPolynomial {
                        parameter: y.parameters[p].name(),
                    })?;
                    relation.insert(q, r);
                }
                relations.push((p, relation));
            } else {
                let pivot = choose_pivot(&v);
                kept.push(Kept {
                    parameter: p,
                    value: v[&pivot].clone(),
                    pivot,
                    vector: v,
                    combination,
                });
            }
        }
        let b_count = kept.len();
        let mut k = Matrix::from_fn(b_count, p_count, |_, _| Series::zero());
        for (b, kp) in kept.iter().enumerate() {
            k[(b, kp.parameter)] = Series::one();
        }
        for (d, combination) in &relations {
            for (b, kp) in kept.iter().enumerate() {
                if let Some(c) = combination.get(&kp.parameter) {
                    k[(b, *d)] = -c;
                }
            }
        }
        let base = BaseParameters {
            parameters: y.parameters.clone(),
            part,
            kept: kept.iter().map(|k| k.parameter).collect(),
            k,
            lengths: y.chain.length.clone(),
        };
        base.prove(y)?;
        Ok(base)
    }

    /// Checks Y_d = Σ_b K_bd Y_kept(b) for every analysed column d as exact series
    /// identities, row by row.
    fn prove(&self, y: &Regressor) -> Result<(), BaseError> {
        for d in 0..self.parameters.len() {
            if !self.part.includes(self.parameters[d].kind) {
                continue;
            }
            for i in 0..y.links() {
                let parts: Vec<Series> = self
                    .kept
                    .iter()
                    .enumerate()
                    .map(|(b, &kp)| &self.k[(b, d)] * &y.matrix[(i, kp)])
                    .collect();
                if Series::sum(&parts) != y.matrix[(i, d)] {
                    return Err(BaseError::Unproven {
                        parameter: self.parameters[d].name(),
                    });
                }
            }
        }
        Ok(())
    }

    /// The number of base parameters B.
    pub fn count(&self) -> usize {
        self.kept.len()
    }

    /// Whether standard parameter `p` is regrouped into base parameter `b` (its K entry
    /// is non-zero and it is not the leading parameter).
    fn regroups(&self, b: usize, p: usize) -> bool {
        p != self.kept[b] && !self.k[(b, p)].is_zero()
    }

    /// The name of base parameter `b`: its leading standard parameter's, with `R`
    /// appended when others are regrouped into it (e.g. `J1R`, `mae_2`).
    pub fn name(&self, b: usize) -> String {
        let lead = self.parameters[self.kept[b]].name();
        if (0..self.parameters.len()).any(|p| self.regroups(b, p)) {
            format!("{lead}R")
        } else {
            lead
        }
    }

    /// β_b = Σ_p K_bp π_p as a series in the standard parameters and the lengths.
    pub fn formula(&self, b: usize) -> Series {
        let parts: Vec<Series> = self
            .parameters
            .iter()
            .enumerate()
            .map(|(p, x)| self.k[(b, p)].mul_monomial(Monomial::power(x.symbol, 1)))
            .collect();
        Series::sum(&parts)
    }

    /// The analysed standard parameters that lead no base parameter (each regrouped,
    /// or without any effect on the torques).
    pub fn dependent(&self) -> Vec<usize> {
        (0..self.parameters.len())
            .filter(|&p| self.part.includes(self.parameters[p].kind) && !self.kept.contains(&p))
            .collect()
    }

    /// The unidentifiable direction of dependent parameter `d`: changing π by
    /// δ·(e_d − Σ_b K_bd e_kept(b)) leaves every torque unchanged. Returned as the
    /// non-zero (parameter index, component) pairs, d first.
    pub fn null_direction(&self, d: usize) -> Vec<(usize, Series)> {
        let mut out = vec![(d, Series::one())];
        for (b, &kp) in self.kept.iter().enumerate() {
            if !self.k[(b, d)].is_zero() {
                out.push((kp, -&self.k[(b, d)]));
            }
        }
        out
    }

    /// The base regressor Y_B (N × B): the kept columns of `y`, so Y_B β = Y π.
    pub fn base_regressor(&self, y: &Regressor) -> Matrix<Series> {
        Matrix::from_fn(y.links(), self.count(), |i, b| {
            y.matrix[(i, self.kept[b])].clone()
        })
    }

    /// K with the lengths bound to numbers (m), B × P row-major.
    ///
    /// # Panics
    ///
    /// If fewer lengths than links are given (a programming error).
    #[track_caller]
    pub fn numeric(&self, lengths: &[f64]) -> Vec<f64> {
        assert!(
            lengths.len() >= self.lengths.len(),
            "{} lengths for {} links",
            lengths.len(),
            self.lengths.len()
        );
        let value = |s: Symbol| {
            self.lengths
                .iter()
                .position(|&l| l == s)
                .map_or(f64::NAN, |k| lengths[k])
        };
        self.k.iter().map(|e| e.eval(&[], &value)).collect()
    }

    /// β = K π for standard parameters `pi` (π order) and lengths (m).
    ///
    /// # Panics
    ///
    /// If `pi` has the wrong length (a programming error).
    #[track_caller]
    pub fn values(&self, lengths: &[f64], pi: &[f64]) -> Vec<f64> {
        let p = self.parameters.len();
        assert!(
            pi.len() == p,
            "{} standard parameters, expected {p}",
            pi.len()
        );
        let k = self.numeric(lengths);
        (0..self.count())
            .map(|b| (0..p).map(|j| k[b * p + j] * pi[j]).sum())
            .collect()
    }
}

/// Column `p` of `y` over the (row, state monomial, trig) basis.
fn vectorize(y: &Regressor, p: usize, state: &[Symbol]) -> Vector {
    let mut v = Vector::new();
    for i in 0..y.links() {
        for ((mono, trig), coeff) in y.matrix[(i, p)].group_by(state) {
            v.insert((i, mono, trig), coeff);
        }
    }
    v
}

/// v ← v − f·w (entries that cancel are removed).
fn subtract<K: Copy + Eq + std::hash::Hash>(
    v: &mut HashMap<K, Series>,
    f: &Series,
    w: &HashMap<K, Series>,
) {
    for (key, c) in w {
        let d = f * c;
        let e = v.entry(*key).or_insert_with(Series::zero);
        *e -= &d;
        if e.is_zero() {
            v.remove(key);
        }
    }
}

/// v ← c·v.
fn scale<K>(v: &mut HashMap<K, Series>, c: &Series) {
    for e in v.values_mut() {
        *e = c * &*e;
    }
}

/// The pivot of a new kept column: the entry with the simplest coefficient (fewest
/// terms, then lowest degree), ties broken by the basis element's content order so the
/// choice does not depend on hash order or on the process's interning order.
fn choose_pivot(v: &Vector) -> Key {
    let rank = |s: &Series| {
        let degree = s.terms().iter().map(|t| t.mono.degree()).max().unwrap_or(0);
        (s.len(), degree)
    };
    let content = |a: &Key, b: &Key| {
        a.0.cmp(&b.0)
            .then_with(|| a.2.cmp_content(b.2))
            .then_with(|| a.1.cmp_content(b.1))
    };
    *v.iter()
        .min_by(|(ka, a), (kb, b)| rank(a).cmp(&rank(b)).then_with(|| content(ka, kb)))
        .map(|(k, _)| k)
        .expect("a non-zero column has an entry")
}

/// A monomial's exponents by symbol name, for the lexicographic order of division.
fn exponents(m: Monomial) -> BTreeMap<String, u32> {
    m.factors()
        .into_iter()
        .map(|(s, e)| (s.name(), e))
        .collect()
}

/// Lexicographic order on monomials (symbols by name): the larger exponent of the first
/// symbol where they differ is the larger monomial.
fn lex(a: &BTreeMap<String, u32>, b: &BTreeMap<String, u32>) -> Ordering {
    let names: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
    for n in names {
        let (x, y) = (
            a.get(n).copied().unwrap_or(0),
            b.get(n).copied().unwrap_or(0),
        );
        if x != y {
            return x.cmp(&y);
        }
    }
    Ordering::Equal
}

/// t_a / t_b for monomials, if t_b divides t_a.
fn divide_monomial(a: Monomial, b: Monomial) -> Option<Monomial> {
    let mut factors = a.factors();
    for (s, e) in b.factors() {
        let f = factors.iter_mut().find(|f| f.0 == s)?;
        if f.1 < e {
            return None;
        }
        f.1 -= e;
    }
    Some(Monomial::from_factors(&factors))
}

/// a / b for polynomials in the lengths (series without trigonometric factors), if b
/// divides a exactly: multivariate division by leading terms in the lexicographic order,
/// which leaves no remainder exactly when the division is exact.
fn quotient(a: &Series, b: &Series) -> Option<Series> {
    let leading = |s: &Series| -> Option<Term> {
        s.terms()
            .iter()
            .copied()
            .max_by(|x, y| lex(&exponents(x.mono), &exponents(y.mono)))
    };
    let lb = leading(b)?;
    if b.terms().iter().any(|t| t.trig != Trig::One)
        || a.terms().iter().any(|t| t.trig != Trig::One)
    {
        return None;
    }
    let mut q = Series::zero();
    let mut r = a.clone();
    while let Some(lr) = leading(&r) {
        let mono = divide_monomial(lr.mono, lb.mono)?;
        let t = Series::term(lr.coeff / lb.coeff, mono, Trig::One);
        r -= &(&t * b);
        q += &t;
    }
    debug_assert!(!q.terms().iter().any(|t| t.coeff == Rational::ZERO));
    Some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::chain::Chain;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    fn base(n: usize, part: Part) -> BaseParameters {
        let y = Regressor::derive(&Chain::new(n).unwrap()).unwrap();
        BaseParameters::of_part(&y, part).unwrap()
    }

    #[test]
    fn counts_agree_with_theory() {
        for n in 1..=5 {
            for part in [Part::Rigid, Part::Hydrodynamic, Part::Combined] {
                assert_eq!(
                    base(n, part).count(),
                    expected_count(n, part),
                    "n = {n}, {part:?}"
                );
            }
        }
    }

    /// Three links, rigid body, by hand (docs/model.md §12.2): the μ of
    /// docs/model.md §4.4 written in J, mLc and m give
    /// J1 + L1²(m2 + m3), J2 + L2² m3, J3, mLc2 + L2 m3, mLc3.
    #[test]
    fn three_link_rigid_formulas_by_hand() {
        let b = base(3, Part::Rigid);
        let got: Vec<(String, Series)> =
            (0..b.count()).map(|i| (b.name(i), b.formula(i))).collect();
        let (l1, l2) = (s("L1"), s("L2"));
        let want = vec![
            ("J1R", &s("J1") + &(&l1.pow(2) * &(&s("m2") + &s("m3")))),
            ("J2R", &s("J2") + &(&l2.pow(2) * &s("m3"))),
            ("J3", s("J3")),
            ("mLc2R", &s("mLc2") + &(&l2 * &s("m3"))),
            ("mLc3", s("mLc3")),
        ];
        assert_eq!(got.len(), want.len());
        for ((gn, gf), (wn, wf)) in got.iter().zip(&want) {
            assert_eq!(gn, wn);
            assert_eq!(gf, wf, "{gn}");
        }
    }

    /// Two links, combined, by hand: the rigid groups of the rigid test, J_k absorbing
    /// Ma2_k, the jump of m_a across joint 2, mas_2 − mae_1 (the end values meet only there,
    /// through the joint term), and every other added-mass parameter alone except Ma1_1 and
    /// mas_1.
    #[test]
    fn two_link_combined_formulas_by_hand() {
        let b = base(2, Part::Combined);
        let names: Vec<String> = (0..b.count()).map(|i| b.name(i)).collect();
        assert_eq!(
            names,
            [
                "J1R", "J2R", "mLc2", "Ma0_1", "Ma0_2", "Ma1_2", "mas_2R", "mae_2"
            ]
        );
        assert_eq!(b.formula(6), &s("mas_2") - &s("mae_1"));
        let l1 = s("L1");
        assert_eq!(
            b.formula(0),
            Series::sum(&[s("J1"), s("Ma2_1"), &l1.pow(2) * &s("m2")])
        );
        assert_eq!(b.formula(1), &s("J2") + &s("Ma2_2"));
        assert_eq!(b.formula(2), s("mLc2"));
        let dependent: Vec<String> = b
            .dependent()
            .iter()
            .map(|&p| b.parameters[p].name())
            .collect();
        assert_eq!(
            dependent,
            [
                "m1", "mLc1", "m2", "Ma1_1", "Ma2_1", "mas_1", "mae_1", "Ma2_2"
            ]
        );
    }

    /// Every dependent column is the stated combination (the proof of `of`), and moving
    /// π along a null direction leaves Y π unchanged, for 3 links.
    #[test]
    fn null_directions_do_not_change_the_torque() {
        let y = Regressor::derive(&Chain::new(3).unwrap()).unwrap();
        let b = BaseParameters::of(&y).unwrap();
        for d in b.dependent() {
            for i in 0..3 {
                let parts: Vec<Series> = b
                    .null_direction(d)
                    .iter()
                    .map(|(p, c)| c * &y.matrix[(i, *p)])
                    .collect();
                assert!(Series::sum(&parts).is_zero(), "{}", b.parameters[d].name());
            }
        }
    }

    #[test]
    fn exact_division_of_polynomials() {
        let (a, b) = (s("L1"), s("L2"));
        let p = &(&a + &b) * &(&a - &b.scale(Rational::integer(3)));
        assert_eq!(
            quotient(&p, &(&a + &b)),
            Some(&a - &b.scale(Rational::integer(3)))
        );
        assert_eq!(quotient(&a, &b), None);
        assert_eq!(quotient(&(&a + &b), &a), None);
        assert_eq!(
            quotient(
                &(&a * &b).scale(Rational::integer(4)),
                &b.scale(Rational::integer(2))
            ),
            Some(a.scale(Rational::integer(2)))
        );
    }
}
