//! The floating-base planar chain (docs/model.md §11.6): the rigid forebody translates and
//! yaws freely in the plane and the N-link tail hangs from it at joint 1.
//!
//! # Coordinates
//!
//! `Q = (x, y, ψ, q_1, …, q_N)`: `(x, y)` is joint 1's position in the world (m), `ψ` the
//! heading (the angle of the nose direction from the world's `+X` axis, rad) and `q` the
//! relative joint angles of the fixed-base chain ([`super::chain`]). Body k (0 the forebody,
//! 1..N the links) points at the world angle `φ_k = ψ + q_1 + … + q_k`, and its points lie
//! along `u(φ) = −(cos φ, sin φ)`, aft of its proximal point (joint 1 for the forebody and
//! link 1). The forebody's centroid is `Lc0` forward of joint 1, so at
//! `(x, y) + Lc0 (cos ψ, sin ψ)`; link i's is at
//! `(x, y) − Σ_(l<i) L_l (cos φ_l, sin φ_l) − Lc_i (cos φ_i, sin φ_i)`.
//!
//! ψ is an angle like the joint angles: harmonic index j of every series here is the
//! coordinate `Q_j`, so the heading is harmonic 2 and joint i is harmonic `2 + i` (1-based
//! i), and the emitted code reads `q[j]` for harmonic j. `x` and `y` never occur: the kinetic
//! energy does not depend on where the vehicle is, only on how fast it moves, so the
//! translation enters only through its rates `xd`, `yd` (constant Jacobian columns).
//!
//! # Dynamics
//!
//! `T = Σ_k ½ m_k |ṙ_k|² + ½ Ic_k φ̇_k²` with `ṙ_k = J_k Q̇` gives the mass matrix
//! `H_f = Σ_k m_k J_kᵀ J_k + Ic_k a_k a_kᵀ`, `a_k = ∂φ_k/∂Q` (constant), and the
//! velocity-product forces `c_f,i = Σ_jk h_ijk Q̇_j Q̇_k` with the same Christoffel
//! coefficients as the fixed base ([`super::lagrange::coriolis_coefficients`]) over all N + 3
//! coordinates. Rotating the whole vehicle does not change T, so ψ does not occur in the
//! joint block of H_f; clamping the base (`ẋ = ẏ = ψ̇ = 0`) leaves exactly the fixed-base H and
//! c in the joint rows, which the tests check as series identities. The water (added mass,
//! Lighthill's reactive forces, drag) is not part of this model: it stays in the numeric
//! free-swimming model (`freeswim`).
//!
//! ```
//! use symbolic::mechanics::floating::FloatingDynamics;
//! let f = FloatingDynamics::derive(1).unwrap();
//! // The surge–surge entry is the total mass; the yaw–yaw entry the inertia about joint 1.
//! assert_eq!(f.inertia[(0, 0)].to_string(), "m0 + m1");
//! assert_eq!(f.inertia[(2, 2)].to_string(), "Ic0 + Ic1 + Lc0^2*m0 + Lc1^2*m1");
//! ```

use super::chain::{Chain, ChainError};
use super::lagrange::{
    Body, contract_coriolis, coriolis_coefficients, inertia_gradient, inertia_of_bodies,
};
use crate::atom::{Monomial, Symbol};
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::Series;

/// Index of the surge coordinate x (joint 1's world X position, m) in `Q`.
pub const X: usize = 0;
/// Index of the sway coordinate y (joint 1's world Y position, m) in `Q`.
pub const Y: usize = 1;
/// Index of the heading ψ (rad) in `Q`, and its harmonic index.
pub const HEADING: usize = 2;
/// Index of joint 1 in `Q` (joint j, 0-based, is `Q[BASE + j]`).
pub const BASE: usize = 3;

/// The symbols of a floating-base chain: the tail's ([`Chain`], relative angles) plus the
/// forebody's `m0` (mass, kg), `Ic0` (yaw inertia about its centroid, kg·m²) and `Lc0`
/// (distance of its centroid forward of joint 1, m), and the rates of all N + 3
/// coordinates `xd`, `yd` (m/s), `psid` (rad/s), `qd1` … `qdN` (rad/s).
#[derive(Clone, Debug, PartialEq)]
pub struct FloatingChain {
    /// The tail: its parameters and joint-rate symbols are the fixed-base chain's.
    pub tail: Chain,
    /// Forebody mass m0, kg.
    pub mass: Symbol,
    /// Forebody yaw inertia about its centroid Ic0, kg·m².
    pub inertia: Symbol,
    /// Distance Lc0 from joint 1 forward to the forebody's centroid, m.
    pub centroid: Symbol,
    /// Rates Q̇ of the N + 3 coordinates, in `Q` order.
    pub rate: Vec<Symbol>,
}

impl FloatingChain {
    /// The floating-base chain with an `n`-link tail.
    ///
    /// # Errors
    ///
    /// [`ChainError`] for a tail of no links or of more than [`Chain::MAX_LINKS`].
    pub fn new(n: usize) -> Result<FloatingChain, ChainError> {
        let tail = Chain::new(n)?;
        let mut rate = vec![Symbol::new("xd"), Symbol::new("yd"), Symbol::new("psid")];
        rate.extend_from_slice(&tail.rate);
        Ok(FloatingChain {
            tail,
            mass: Symbol::new("m0"),
            inertia: Symbol::new("Ic0"),
            centroid: Symbol::new("Lc0"),
            rate,
        })
    }

    /// Tail link count N.
    pub fn links(&self) -> usize {
        self.tail.links()
    }

    /// Degrees of freedom, N + 3.
    pub fn dof(&self) -> usize {
        self.links() + BASE
    }

    /// The parameter symbols: the forebody's (m0, Ic0, Lc0), then the tail's.
    pub fn parameters(&self) -> Vec<Symbol> {
        let mut p = vec![self.mass, self.inertia, self.centroid];
        p.extend(self.tail.parameters());
        p
    }

    /// The harmonic of body k's world angle φ_k (0 the forebody): ψ + q_1 + … + q_k.
    fn angle(&self, body: usize) -> Vec<i32> {
        let mut k = vec![0; BASE + body];
        k[HEADING..].fill(1);
        k
    }

    /// The angle-dependent part of the centroid of body k (0 the forebody) relative to
    /// joint 1, m: `Lc0 (cos ψ, sin ψ)` for the forebody, `−Σ r (cos φ, sin φ)` for a link.
    pub fn centroid_offset(&self, body: usize) -> [Series; 2] {
        if body == 0 {
            let lc = Series::symbol(self.centroid);
            let k = self.angle(0);
            return [&lc * &Series::cos(&k), &lc * &Series::sin(&k)];
        }
        let i = body - 1;
        let t = &self.tail;
        let mut out = [Series::zero(), Series::zero()];
        for l in 0..=i {
            let r = Series::symbol(if l < i { t.length[l] } else { t.centroid[i] });
            let k = self.angle(l + 1);
            out[0] -= &(&r * &Series::cos(&k));
            out[1] -= &(&r * &Series::sin(&k));
        }
        out
    }

    /// Position Jacobian ∂r_k/∂Q of body k's centroid, 2 × (N + 3), m/m and m/rad.
    pub fn linear_jacobian(&self, body: usize) -> Matrix<Series> {
        let offset = self.centroid_offset(body);
        Matrix::from_fn(2, self.dof(), |r, j| match j {
            X | Y => {
                if r == j {
                    Series::one()
                } else {
                    Series::zero()
                }
            }
            _ => offset[r].diff_angle(j),
        })
    }

    /// Angle Jacobian a_k = ∂φ_k/∂Q of body k: 1 at ψ and at joints 1..k, else 0.
    pub fn angular_jacobian(&self, body: usize) -> Vec<Rational> {
        (0..self.dof())
            .map(|j| {
                if (HEADING..BASE + body).contains(&j) {
                    Rational::ONE
                } else {
                    Rational::ZERO
                }
            })
            .collect()
    }

    /// Mass and centroidal inertia of body k.
    fn body(&self, body: usize) -> (Series, Series) {
        if body == 0 {
            (Series::symbol(self.mass), Series::symbol(self.inertia))
        } else {
            (
                Series::symbol(self.tail.mass[body - 1]),
                Series::symbol(self.tail.inertia[body - 1]),
            )
        }
    }

    /// The kinetic energy from the bodies' velocities, `Σ ½ m |ṙ|² + ½ Ic φ̇²` (J), with
    /// ṙ_k the time derivative of the centroid along the rates (independent of
    /// [`Self::linear_jacobian`]).
    pub fn kinetic_energy(&self) -> Series {
        let half = Rational::new(1, 2);
        let mut t = Series::zero();
        for body in 0..=self.links() {
            let (m, ic) = self.body(body);
            let offset = self.centroid_offset(body);
            let v: Vec<Series> = (0..2)
                .map(|r| {
                    &Series::symbol(self.rate[r]) + &offset[r].time_derivative(&self.rate, &[])
                })
                .collect();
            let w = Series::sum(
                &self.rate[HEADING..BASE + body]
                    .iter()
                    .map(|&s| Series::symbol(s))
                    .collect::<Vec<_>>(),
            );
            t += &(&m * &(&(&v[0] * &v[0]) + &(&v[1] * &v[1]))).scale(half);
            t += &(&ic * &(&w * &w)).scale(half);
        }
        t
    }
}

/// The rigid-body dynamics of the floating-base chain, `H_f(Q) Q̈ + c_f(Q, Q̇) = (F_x, F_y,
/// M_ψ, τ_1, …, τ_N)` (N, N, N·m, N·m…), as exact Poisson series.
#[derive(Clone, Debug)]
pub struct FloatingDynamics {
    /// The symbols.
    pub chain: FloatingChain,
    /// Mass matrix H_f(Q), (N + 3)²: kg in the translation block, kg·m between translation
    /// and angles, kg·m² in the angle block.
    pub inertia: Matrix<Series>,
    /// Velocity-product forces c_f(Q, Q̇) = Σ_jk h_ijk Q̇_j Q̇_k, N + 3: N in the translation
    /// rows, N·m in the heading and joint rows.
    pub coriolis: Vec<Series>,
}

impl FloatingDynamics {
    /// Derives H_f and c_f for an `n`-link tail with symbolic parameters.
    ///
    /// # Errors
    ///
    /// [`ChainError`] for an unsupported link count.
    pub fn derive(n: usize) -> Result<FloatingDynamics, ChainError> {
        let chain = FloatingChain::new(n)?;
        let inertia = floating_inertia(&chain);
        let gradient = inertia_gradient(&inertia);
        let coriolis = contract_coriolis(&chain.rate, &coriolis_coefficients(&gradient));
        Ok(FloatingDynamics {
            chain,
            inertia,
            coriolis,
        })
    }

    /// The momentum conjugate to Q, `H_f Q̇`: linear momentum (kg·m/s) in the first two rows,
    /// the angular momentum about joint 1 (kg·m²/s) in the heading row.
    pub fn momentum(&self) -> Vec<Series> {
        let n = self.chain.dof();
        (0..n)
            .map(|i| {
                let parts: Vec<Series> = (0..n)
                    .map(|j| {
                        self.inertia[(i, j)].mul_monomial(Monomial::power(self.chain.rate[j], 1))
                    })
                    .collect();
                Series::sum(&parts)
            })
            .collect()
    }
}

/// The floating-base mass matrix `H_f = Σ_k m_k J_kᵀ J_k + Ic_k a_k a_kᵀ` (upper triangle
/// computed, mirrored).
pub fn floating_inertia(chain: &FloatingChain) -> Matrix<Series> {
    let n = chain.dof();
    let bodies = (0..=chain.links()).map(|body| {
        let (mass, inertia) = chain.body(body);
        Body {
            mass,
            inertia,
            linear: chain.linear_jacobian(body),
            angular: chain.angular_jacobian(body),
            reach: n - 1,
        }
    });
    inertia_of_bodies(n, bodies)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atom::Trig;
    use crate::mechanics::lagrange::Dynamics;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    /// A fixed-base series in the floating model's harmonic indices: joint j moves from
    /// harmonic j to `BASE + j`.
    fn shifted(x: &Series) -> Series {
        x.map_harmonics(&|k: &[i32]| {
            let mut out = vec![0; BASE];
            out.extend_from_slice(k);
            out
        })
    }

    /// The floating joint rows with the base clamped (ẋ = ẏ = ψ̇ = 0).
    fn clamped(x: &Series, chain: &FloatingChain) -> Series {
        chain.rate[..BASE]
            .iter()
            .fold(x.clone(), |acc, &r| acc.substitute(r, &Series::zero()))
    }

    /// The clamping identity: the joint block of H_f is the fixed-base H and the joint rows
    /// of c_f at zero base rates are the fixed-base c, as series. The first mismatch, if any.
    fn clamping_mismatch(fixed: &Dynamics, floating: &FloatingDynamics) -> Option<String> {
        let n = fixed.chain.links();
        for i in 0..n {
            for j in 0..n {
                let (f, h) = (
                    &floating.inertia[(BASE + i, BASE + j)],
                    &fixed.inertia[(i, j)],
                );
                if *f != shifted(h) {
                    return Some(format!("H[{i},{j}]: {f} ≠ {h}"));
                }
            }
            let f = clamped(&floating.coriolis[BASE + i], &floating.chain);
            if f != shifted(&fixed.coriolis[i]) {
                return Some(format!("c[{i}]: {f} ≠ {}", fixed.coriolis[i]));
            }
        }
        None
    }

    #[test]
    fn clamping_the_base_recovers_the_fixed_base_h_and_c_exactly() {
        for n in 1..=4 {
            let fixed = Dynamics::derive(&Chain::new(n).unwrap());
            let floating = FloatingDynamics::derive(n).unwrap();
            assert_eq!(clamping_mismatch(&fixed, &floating), None, "n = {n}");
        }
    }

    /// The twin: the same check finds a perturbed H, a perturbed c, and base-rate terms left
    /// in (c_f's joint rows do depend on the base rates, so the clamping is not vacuous).
    #[test]
    fn clamping_check_detects_a_perturbed_series() {
        let n = 3;
        let fixed = Dynamics::derive(&Chain::new(n).unwrap());
        let floating = FloatingDynamics::derive(n).unwrap();
        let tiny = Rational::new(1, 1_000_000_000);
        let mut h = fixed.clone();
        h.inertia[(1, 2)] += &(&s("m3") * &Series::cos(&[0, 0, 1])).scale(tiny);
        assert!(
            clamping_mismatch(&h, &floating)
                .unwrap()
                .starts_with("H[1,2]")
        );
        let mut c = fixed.clone();
        c.coriolis[2] += &s("qd1").pow(2).scale(tiny);
        assert!(
            clamping_mismatch(&c, &floating)
                .unwrap()
                .starts_with("c[2]")
        );
        for i in 0..n {
            assert_ne!(
                floating.coriolis[BASE + i],
                shifted(&fixed.coriolis[i]),
                "c_f[{i}] has base-rate terms"
            );
        }
    }

    #[test]
    fn position_and_heading_rows_have_the_right_structure() {
        let f = FloatingDynamics::derive(3).unwrap();
        // x and y never occur (no harmonic on indices 0, 1); the joint block does not
        // depend on ψ.
        for (i, e) in f.inertia.iter().enumerate() {
            for t in e.terms() {
                let h = t.trig.harmonic();
                assert_eq!((h.coefficient(X), h.coefficient(Y)), (0, 0));
                if i / f.chain.dof() >= BASE && i % f.chain.dof() >= BASE {
                    assert_eq!(h.coefficient(HEADING), 0);
                }
            }
        }
        for e in &f.coriolis {
            for t in e.terms() {
                let h = t.trig.harmonic();
                assert_eq!((h.coefficient(X), h.coefficient(Y)), (0, 0));
            }
        }
        // The translation block is the total mass times the identity.
        let total = &(&(&s("m0") + &s("m1")) + &s("m2")) + &s("m3");
        assert_eq!(f.inertia[(X, X)], total);
        assert_eq!(f.inertia[(Y, Y)], total);
        assert!(f.inertia[(X, Y)].is_zero());
    }

    /// One link, derived by hand from r_0 = (x, y) + Lc0 (cos ψ, sin ψ) and
    /// r_1 = (x, y) − Lc1 (cos φ, sin φ), φ = ψ + q1.
    #[test]
    fn one_link_closed_form() {
        let f = FloatingDynamics::derive(1).unwrap();
        let (m0, m1, ic0, ic1, lc0, lc1) =
            (s("m0"), s("m1"), s("Ic0"), s("Ic1"), s("Lc0"), s("Lc1"));
        let (cpsi, spsi) = (Series::cos(&[0, 0, 1]), Series::sin(&[0, 0, 1]));
        let (cphi, sphi) = (Series::cos(&[0, 0, 1, 1]), Series::sin(&[0, 0, 1, 1]));
        let (a0, a1) = (&m0 * &lc0, &m1 * &lc1);
        let j1 = &ic1 + &(&m1 * &lc1.pow(2));
        // Surge and sway against yaw and joint.
        assert_eq!(f.inertia[(X, HEADING)], &(&a1 * &sphi) - &(&a0 * &spsi));
        assert_eq!(f.inertia[(Y, HEADING)], &(&a0 * &cpsi) - &(&a1 * &cphi));
        assert_eq!(f.inertia[(X, BASE)], &a1 * &sphi);
        assert_eq!(f.inertia[(Y, BASE)], -&(&a1 * &cphi));
        assert_eq!(
            f.inertia[(HEADING, HEADING)],
            &(&ic0 + &(&m0 * &lc0.pow(2))) + &j1
        );
        assert_eq!(f.inertia[(HEADING, BASE)], j1);
        // The translation rows of c are the centripetal accelerations: m ṙ̇ at Q̈ = 0.
        let (psid, w) = (s("psid"), &s("psid") + &s("qd1"));
        let cx = &(&(&a1 * &cphi) * &w.pow(2)) - &(&(&a0 * &cpsi) * &psid.pow(2));
        let cy = &(&(&a1 * &sphi) * &w.pow(2)) - &(&(&a0 * &spsi) * &psid.pow(2));
        assert_eq!(f.coriolis[X], cx);
        assert_eq!(f.coriolis[Y], cy);
    }

    #[test]
    fn kinetic_energy_is_half_qd_h_qd() {
        for n in 1..=3 {
            let f = FloatingDynamics::derive(n).unwrap();
            let mut quad = Series::zero();
            for (i, p) in f.momentum().iter().enumerate() {
                quad += &p.mul_monomial(Monomial::power(f.chain.rate[i], 1));
            }
            assert_eq!(
                f.chain.kinetic_energy(),
                quad.scale(Rational::new(1, 2)),
                "n = {n}"
            );
        }
    }

    /// The conjugate momenta of x, y and ψ are the linear momentum Σ m ṙ and the angular
    /// momentum about joint 1, Σ m (r − r_J1) × ṙ + Ic φ̇, from the centroid velocities.
    #[test]
    fn base_rows_of_h_qd_are_the_linear_and_angular_momentum() {
        let f = FloatingDynamics::derive(3).unwrap();
        let p = f.momentum();
        let mut linear = [Series::zero(), Series::zero()];
        let mut angular = Series::zero();
        for body in 0..=f.chain.links() {
            let (m, ic) = f.chain.body(body);
            let o = f.chain.centroid_offset(body);
            let v: Vec<Series> = (0..2)
                .map(|r| {
                    &Series::symbol(f.chain.rate[r]) + &o[r].time_derivative(&f.chain.rate, &[])
                })
                .collect();
            for r in [X, Y] {
                linear[r] += &(&m * &v[r]);
            }
            let w = Series::sum(
                &f.chain.rate[HEADING..BASE + body]
                    .iter()
                    .map(|&s| Series::symbol(s))
                    .collect::<Vec<_>>(),
            );
            angular += &(&m * &(&(&o[0] * &v[1]) - &(&o[1] * &v[0])));
            angular += &(&ic * &w);
        }
        assert_eq!(p[X], linear[0]);
        assert_eq!(p[Y], linear[1]);
        assert_eq!(p[HEADING], angular);
        // Not vacuous: the momenta depend on the shape and heading through trig factors.
        assert!(p[X].terms().iter().any(|t| t.trig != Trig::One));
        assert!(p[HEADING].terms().iter().any(|t| t.trig != Trig::One));
    }
}
