//! Lighthill's elongated-body theory, discretized on the links (block D, docs/model.md §5,
//! eqs 2.17–2.29; replaces the thesis's Appendix B).
//!
//! On link k with local coordinate x ∈ [0, l_k], the linearized lateral displacement
//! is y_k = Y_(k−1) + θ_k x with Y_(k−1) = Σ_(j<k) l_j θ_j, and the force per unit
//! length the body exerts on the water is
//!
//! f_k = m_a(x) (Ÿ_(k−1) + θ̈_k x + 2U θ̇_k) + U m_a'(x) (Ẏ_(k−1) + θ̇_k x + U θ_k).
//!
//! The torque the actuator at joint i supplies against the water is
//! τ_i = Σ_(k≥i) ∫_0^(l_k) (x + d_ik) f_k dx with d_ik = l_i + … + l_(k−1).
//! Integrating the m_a' term by parts,
//!
//! ∫_0^l (x + d)(α + βx) m_a' dx = (l + d)(α + βl) m_a(l) − d α m_a(0) − (α + βd) M0 − 2β M1,
//!
//! so everything is a polynomial in the per-link moments M_n = ∫_0^l x^n m_a dx
//! (n = 0, 1, 2), the end values m_a(0), m_a(l), the lengths and U.
//!
//! **The joint terms.** The slope of the linkage jumps by q_j at joint j, so the lateral
//! velocity w = ẏ + U y' jumps by U q_j there, and Lighthill's convective derivative
//! U ∂(m_a w)/∂x carries a concentrated force U² m_a(x_j) q_j at the joint, which the
//! link-by-link integral above does not see. fishdyn keeps it (docs/model.md §5.4, §14.7):
//! τ_i gains Σ_(j>i) U² m_a(x_j) d_ij q_j, the K of the free model's towed limit (§11.3),
//! with m_a(x_j) the start value of link j (the profile is continuous at the joints).
//! Writing θ and Y in relative joint angles gives τ_hd = Λ q̈ + Ω q̇ + E q (3.10).
//!
//! Symbols (1-based link index k, SI when bound): `Ma0_k`, `Ma1_k`, `Ma2_k` the
//! moments (kg, kg·m, kg·m²), `mas_k`, `mae_k` the added mass per unit length at the
//! link's start and end (kg/m), `U` the swimming speed (m/s), and `q{j}`, `qd{j}`,
//! `qdd{j}` the joint angle, rate and acceleration (here as polynomial variables: the
//! model is linear in them).

use super::chain::Chain;
use crate::atom::Symbol;
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::Series;

/// The symbols of the hydrodynamic model of an N-link chain.
#[derive(Clone, Debug, PartialEq)]
pub struct HydroSymbols {
    /// ∫_0^l m_a dx per link, kg.
    pub moment0: Vec<Symbol>,
    /// ∫_0^l x m_a dx per link, kg·m.
    pub moment1: Vec<Symbol>,
    /// ∫_0^l x² m_a dx per link, kg·m².
    pub moment2: Vec<Symbol>,
    /// m_a at the link's proximal end, kg/m.
    pub start: Vec<Symbol>,
    /// m_a at the link's distal end, kg/m.
    pub end: Vec<Symbol>,
    /// Forward swimming speed U, m/s.
    pub speed: Symbol,
    /// Joint angles q_j as polynomial variables of the linear model, rad.
    pub angle: Vec<Symbol>,
}

impl HydroSymbols {
    /// The symbols for `n` links.
    pub fn new(n: usize) -> HydroSymbols {
        let syms = |p: &str| {
            (1..=n)
                .map(|i| Symbol::new(&format!("{p}{i}")))
                .collect::<Vec<_>>()
        };
        HydroSymbols {
            moment0: syms("Ma0_"),
            moment1: syms("Ma1_"),
            moment2: syms("Ma2_"),
            start: syms("mas_"),
            end: syms("mae_"),
            speed: Symbol::new("U"),
            angle: syms("q"),
        }
    }

    /// Bindings of these symbols: per-link added-mass moments (SI, ξ local to the link) and
    /// speed U (m/s).
    pub fn bindings(
        &self,
        moments: &[dynamics::Moments],
        speed: f64,
    ) -> std::collections::HashMap<Symbol, f64> {
        let mut b = std::collections::HashMap::new();
        for (k, m) in moments.iter().enumerate().take(self.moment0.len()) {
            b.insert(self.moment0[k], m.m0);
            b.insert(self.moment1[k], m.m1);
            b.insert(self.moment2[k], m.m2);
            b.insert(self.start[k], m.start);
            b.insert(self.end[k], m.end);
        }
        b.insert(self.speed, speed);
        b
    }
}

/// The discrete EBT model: τ_hd = Λ q̈ + Ω q̇ + E q.
#[derive(Clone, Debug)]
pub struct Hydrodynamics {
    /// The symbols the matrices are written in.
    pub symbols: HydroSymbols,
    /// Added-mass matrix Λ (the thesis's 𝒜), symmetric positive definite, kg·m².
    pub lambda: Matrix<Series>,
    /// Damping-like matrix Ω (terms in U), not symmetric, kg·m²/s.
    pub omega: Matrix<Series>,
    /// Stiffness-like matrix E (terms in U²), not symmetric, kg·m²/s² = N·m/rad.
    pub stiffness: Matrix<Series>,
    /// The torques τ_hd themselves, linear in q̈, q̇, q, N·m.
    pub torque: Vec<Series>,
}

impl Hydrodynamics {
    /// Derives Λ, Ω, E for `chain` (its link lengths are the `L{k}` symbols).
    pub fn derive(chain: &Chain) -> Hydrodynamics {
        let n = chain.links();
        let s = HydroSymbols::new(n);
        let sym = Series::symbol;
        let u = sym(s.speed);
        // θ_k, θ̇_k, θ̈_k as linear forms in q, q̇, q̈.
        let absolute = |vars: &[Symbol], k: usize| {
            Series::sum(&vars[..=k].iter().map(|&v| sym(v)).collect::<Vec<_>>())
        };
        let theta: Vec<Series> = (0..n).map(|k| absolute(&s.angle, k)).collect();
        let theta_d: Vec<Series> = (0..n).map(|k| absolute(&chain.rate, k)).collect();
        let theta_dd: Vec<Series> = (0..n).map(|k| absolute(&chain.accel, k)).collect();
        // Y_(k−1) = Σ_(j<k) l_j θ_j and its derivatives.
        let lateral = |th: &[Series], k: usize| {
            Series::sum(
                &(0..k)
                    .map(|j| &sym(chain.length[j]) * &th[j])
                    .collect::<Vec<_>>(),
            )
        };
        // Y_(k−1) and Ẏ_(k−1) are computed once each, when first needed: in the order the
        // derivation has always met them, so the monomials it creates get the same handles,
        // and the generated code (which folds numbers in handle order) keeps its digits.
        let mut lateral_dd: Vec<Option<Series>> = vec![None; n];
        let mut lateral_d: Vec<Option<Series>> = vec![None; n];
        let two = Rational::integer(2);
        let mut torque: Vec<Series> = Vec::with_capacity(n);
        for i in 0..n {
            let mut parts = Vec::new();
            for k in i..n {
                let d = Series::sum(&(i..k).map(|j| sym(chain.length[j])).collect::<Vec<_>>());
                let l = sym(chain.length[k]);
                let (m0, m1, m2) = (sym(s.moment0[k]), sym(s.moment1[k]), sym(s.moment2[k]));
                let (ma0, mal) = (sym(s.start[k]), sym(s.end[k]));
                // m_a part: α1 = Ÿ + 2U θ̇_k, β1 = θ̈_k.
                let ydd = lateral_dd[k].get_or_insert_with(|| lateral(&theta_dd, k));
                let a1 = &*ydd + &(&u * &theta_d[k]).scale(two);
                let b1 = theta_dd[k].clone();
                parts.push(&a1 * &(&m1 + &(&d * &m0)));
                parts.push(&b1 * &(&m2 + &(&d * &m1)));
                // U m_a' part, by parts: α2 = U (Ẏ + U θ_k), β2 = U θ̇_k.
                let yd = lateral_d[k].get_or_insert_with(|| lateral(&theta_d, k));
                let a2 = &u * &(&*yd + &(&u * &theta[k]));
                let b2 = &u * &theta_d[k];
                let ld = &l + &d;
                parts.push(&(&ld * &(&a2 + &(&b2 * &l))) * &mal);
                parts.push(-&(&(&d * &a2) * &ma0));
                parts.push(-&(&(&a2 + &(&b2 * &d)) * &m0));
                parts.push(-&(&b2 * &m1).scale(two));
            }
            // The joint terms (docs/model.md §5.4): at joint j > i the slope of the body
            // jumps by q_j, so w = ẏ + U y' jumps by U q_j and the convective derivative
            // U ∂(m_a w)/∂x carries the concentrated force U² m_a(x_j) q_j, with the lever
            // d_ij = l_i + … + l_(j−1) about joint i. m_a(x_j) is link j's start value.
            for j in i + 1..n {
                let d = Series::sum(&(i..j).map(|m| sym(chain.length[m])).collect::<Vec<_>>());
                let kink = &(&(&u * &u) * &sym(s.start[j])) * &d;
                parts.push(&kink * &sym(s.angle[j]));
            }
            torque.push(Series::sum(&parts));
        }
        let jac = |vars: &[Symbol]| Matrix::from_fn(n, n, |i, j| torque[i].diff_symbol(vars[j]));
        Hydrodynamics {
            lambda: jac(&chain.accel),
            omega: jac(&chain.rate),
            stiffness: jac(&s.angle),
            torque,
            symbols: s,
        }
    }

    /// Bindings of the hydrodynamic symbols: per-link added-mass moments (SI, ξ local to
    /// the link) and speed U (m/s).
    pub fn bindings(
        &self,
        moments: &[dynamics::Moments],
        speed: f64,
    ) -> std::collections::HashMap<Symbol, f64> {
        self.symbols.bindings(moments, speed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    /// One rigid link of length l pivoting at its leading end in a stream U, derived by
    /// hand from f = m_a (θ̈ x + 2Uθ̇) + U m_a' (θ̇ x + Uθ) with d = 0, Y = 0:
    ///   m_a part:  2U M1 θ̇ + M2 θ̈;
    ///   m_a' part (by parts): U² l m_a(l) θ + U l² m_a(l) θ̇ − U² M0 θ − 2U M1 θ̇;
    /// so Λ = M2, Ω = U l² m_a(l), E = U² (l m_a(l) − M0). For a uniform section these
    /// are the slender-body coefficients (Newman, Marine Hydrodynamics §7.11; thesis
    /// Fig. 2-8): Λ = m66 about the pivot = m l³/3, Ω = U l² m22 (trailing-edge
    /// damping), and E = 0 (no Munk moment without taper).
    #[test]
    fn single_uniform_link_matches_slender_body_coefficients() {
        let c = Chain::new(1).unwrap();
        let h = Hydrodynamics::derive(&c);
        let (m0, m2, mal, l, u) = (s("Ma0_1"), s("Ma2_1"), s("mae_1"), s("L1"), s("U"));
        assert_eq!(h.lambda[(0, 0)], m2);
        let omega = &(&u * &l.pow(2)) * &mal;
        assert!(
            (&h.omega[(0, 0)] - &omega).is_zero(),
            "Ω = {}",
            h.omega[(0, 0)]
        );
        let e = &(&u.pow(2) * &l) * &mal - &u.pow(2) * &m0;
        assert!(
            (&h.stiffness[(0, 0)] - &e).is_zero(),
            "E = {}",
            h.stiffness[(0, 0)]
        );
        // Uniform section: M0 = m l, M1 = m l²/2, M2 = m l³/3, ends = m.
        let (m, len, speed): (f64, f64, f64) = (3.0, 0.4, 1.5);
        let moments = [dynamics::Moments::from_array([
            m * len,
            m * len * len / 2.0,
            m * len.powi(3) / 3.0,
            m,
            m,
        ])];
        let b = h.bindings(&moments, speed);
        let mut vals = c.bindings(&[dynamics::Link {
            mass: 1.0,
            inertia: 1.0,
            length: len,
            centroid: 0.2,
            lateral_centroid: 0.0,
        }]);
        vals.extend(b);
        let v = |x: Symbol| vals[&x];
        // Newman: m66 about the pivot = m l³/3; trailing-edge damping U m l²; E = 0.
        assert!((h.lambda[(0, 0)].eval(&[], &v) - m * len.powi(3) / 3.0).abs() < 1e-15);
        assert!((h.omega[(0, 0)].eval(&[], &v) - speed * m * len * len).abs() < 1e-15);
        assert!(h.stiffness[(0, 0)].eval(&[], &v).abs() < 1e-15);
    }

    /// Two links of uniform section m (kg/m): block D's link-by-link integral has no stiffness
    /// at all (m_a' = 0), and all of E is the joint term. A static q_2 tilts link 2, so
    /// w = U q_2 aft of joint 2 and the convective derivative U ∂(m_a w)/∂x is the point
    /// force U² m q_2 at joint 2, whose moment about joint 1 is U² m l_1 q_2 (worked by hand
    /// from Lighthill's f = (∂/∂t + U ∂/∂x)(m_a w), docs/model.md §5.4). A derivation without
    /// the joint terms gives E = 0 and fails.
    #[test]
    fn uniform_links_have_only_the_joint_term_as_stiffness() {
        let c = Chain::new(2).unwrap();
        let h = Hydrodynamics::derive(&c);
        let (m, lengths, speed) = (2.5_f64, [0.3_f64, 0.2], 1.2_f64);
        let moments: Vec<dynamics::Moments> = lengths
            .iter()
            .map(|&l| {
                dynamics::Moments::from_array([m * l, m * l * l / 2.0, m * l.powi(3) / 3.0, m, m])
            })
            .collect();
        let links: Vec<dynamics::Link> = lengths
            .iter()
            .map(|&length| dynamics::Link {
                mass: 1.0,
                inertia: 1.0,
                length,
                centroid: length / 2.0,
                lateral_centroid: 0.0,
            })
            .collect();
        let mut vals = c.bindings(&links);
        vals.extend(h.bindings(&moments, speed));
        let v = |x: Symbol| vals[&x];
        let e = |i: usize, j: usize| h.stiffness[(i, j)].eval(&[], &v);
        let expected = speed * speed * m * lengths[0];
        assert!(
            (e(0, 1) - expected).abs() < 1e-14 * expected,
            "E_12 {}",
            e(0, 1)
        );
        for (i, j) in [(0, 0), (1, 0), (1, 1)] {
            assert!(e(i, j).abs() < 1e-14, "E[{i},{j}] = {}", e(i, j));
        }
    }

    #[test]
    fn lambda_is_symmetric_and_omega_e_are_not() {
        let c = Chain::new(3).unwrap();
        let h = Hydrodynamics::derive(&c);
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(h.lambda[(i, j)], h.lambda[(j, i)], "Λ[{i},{j}]");
            }
        }
        assert_ne!(h.omega[(0, 1)], h.omega[(1, 0)]);
        assert_ne!(h.stiffness[(0, 1)], h.stiffness[(1, 0)]);
    }

    #[test]
    fn torque_is_exactly_linear_in_the_state() {
        let c = Chain::new(3).unwrap();
        let h = Hydrodynamics::derive(&c);
        for i in 0..3 {
            let mut rebuilt = Vec::new();
            for j in 0..3 {
                rebuilt.push(&h.lambda[(i, j)] * &Series::symbol(c.accel[j]));
                rebuilt.push(&h.omega[(i, j)] * &Series::symbol(c.rate[j]));
                rebuilt.push(&h.stiffness[(i, j)] * &Series::symbol(h.symbols.angle[j]));
            }
            assert_eq!(Series::sum(&rebuilt), h.torque[i]);
        }
    }
}
