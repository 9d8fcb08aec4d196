//! Lagrangian free-flood dynamics of the chain (docs/model.md §4, eqs 2.14–2.16):
//! inertia tensor H(q), Coriolis/centrifugal coefficients h_ijk, the vector
//! c(q, q̇) = Σ h_ijk q̇_j q̇_k, a Coriolis matrix C with Ḣ − 2C skew-symmetric, and
//! inverse dynamics τ = H q̈ + c. Gravity is absent (the chain swims in a horizontal plane).

use super::chain::Chain;
use crate::atom::{Monomial, Symbol};
use crate::matrix::Matrix;
use crate::rational::Rational;
use crate::series::Series;

/// The complete symbolic rigid-body dynamics of a chain.
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// The chain the dynamics belong to.
    pub chain: Chain,
    /// Inertia tensor H(q), N × N, symmetric positive definite (kg·m²).
    pub inertia: Matrix<Series>,
    /// h_ijk = ∂H_ij/∂q_k − ½ ∂H_jk/∂q_i, stored at `(i·N + j)·N + k` (kg·m²).
    pub coriolis_coefficients: Vec<Series>,
    /// c(q, q̇) = Σ_jk h_ijk q̇_j q̇_k, N·m.
    pub coriolis: Vec<Series>,
    /// C(q, q̇) with C q̇ = c and Ḣ − 2C skew-symmetric (Christoffel symbols of the
    /// first kind contracted with q̇), kg·m²/s.
    pub coriolis_matrix: Matrix<Series>,
    /// Inverse dynamics τ = H q̈ + c, N·m (block A of the thesis).
    pub torque: Vec<Series>,
}

/// Inertia tensor (2.14): H = Σ_i m_i J_L(i)ᵀ J_L(i) + Ic_i J_A(i)ᵀ J_A(i).
pub fn inertia_tensor(chain: &Chain) -> Matrix<Series> {
    let bodies = (0..chain.links()).map(|i| Body {
        mass: Series::symbol(chain.mass[i]),
        inertia: Series::symbol(chain.inertia[i]),
        linear: chain.linear_jacobian(i),
        angular: chain.angular_jacobian(i),
        // Link i moves with the joints up to its own only.
        reach: i,
    });
    inertia_of_bodies(chain.links(), bodies)
}

/// One rigid body's part of a mass matrix: its mass (kg) and centroidal inertia (kg·m²)
/// as series, the Jacobians of its centroid (2 × n) and of its angle (n), and `reach`,
/// the last coordinate either Jacobian depends on (the columns after it are zero).
pub(crate) struct Body {
    pub mass: Series,
    pub inertia: Series,
    pub linear: Matrix<Series>,
    pub angular: Vec<Rational>,
    pub reach: usize,
}

/// The n × n mass matrix Σ_k m_k J_kᵀ J_k + I_k a_k a_kᵀ of `bodies` (upper triangle
/// summed term by term, then mirrored): the fixed-base chain's and the floating base's.
pub(crate) fn inertia_of_bodies(
    n: usize,
    bodies: impl IntoIterator<Item = Body>,
) -> Matrix<Series> {
    let mut parts: Matrix<Vec<Series>> = Matrix::from_fn(n, n, |_, _| Vec::new());
    for body in bodies {
        let (jl, ja) = (&body.linear, &body.angular);
        for a in 0..=body.reach {
            for b in a..=body.reach {
                let mut e = &jl[(0, a)] * &jl[(0, b)];
                e += &(&jl[(1, a)] * &jl[(1, b)]);
                let mut entry = &body.mass * &e;
                let rot = ja[a] * ja[b];
                if !rot.is_zero() {
                    entry += &body.inertia.scale(rot);
                }
                parts[(a, b)].push(entry);
            }
        }
    }
    let mut h = parts.map(|p| Series::sum(p));
    for a in 0..n {
        for b in 0..a {
            h[(a, b)] = h[(b, a)].clone();
        }
    }
    h
}

/// Kinetic energy from the centroid velocities: T = Σ_i ½ m_i |J_L(i) q̇|² + ½ Ic_i (J_A(i) q̇)².
pub fn kinetic_energy(chain: &Chain) -> Series {
    let n = chain.links();
    let half = Rational::new(1, 2);
    let mut t = Series::zero();
    for i in 0..n {
        let jl = chain.linear_jacobian(i);
        let mut v = [Series::zero(), Series::zero()];
        let mut w = Series::zero();
        for j in 0..n {
            let qd = Monomial::power(chain.rate[j], 1);
            for (r, vr) in v.iter_mut().enumerate() {
                *vr += &jl[(r, j)].mul_monomial(qd);
            }
            if j <= i {
                w += &Series::symbol(chain.rate[j]);
            }
        }
        let speed2 = &(&v[0] * &v[0]) + &(&v[1] * &v[1]);
        t += &(&Series::symbol(chain.mass[i]) * &speed2).scale(half);
        t += &(&Series::symbol(chain.inertia[i]) * &(&w * &w)).scale(half);
    }
    t
}

/// The partial derivatives ∂H/∂q_k for every k (upper triangle computed, mirrored).
pub fn inertia_gradient(h: &Matrix<Series>) -> Vec<Matrix<Series>> {
    let n = h.rows();
    (0..n)
        .map(|k| {
            let mut d = Matrix::from_fn(n, n, |i, j| {
                if i <= j {
                    h[(i, j)].diff_angle(k)
                } else {
                    Series::zero()
                }
            });
            for i in 0..n {
                for j in 0..i {
                    d[(i, j)] = d[(j, i)].clone();
                }
            }
            d
        })
        .collect()
}

/// h_ijk = ∂H_ij/∂q_k − ½ ∂H_jk/∂q_i (2.15), indexed `(i·N + j)·N + k`, from the
/// gradient `dh[k] = ∂H/∂q_k` of [`inertia_gradient`].
pub fn coriolis_coefficients(dh: &[Matrix<Series>]) -> Vec<Series> {
    let n = dh.len();
    let half = Rational::new(1, 2);
    let mut out = Vec::with_capacity(n * n * n);
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                out.push(&dh[k][(i, j)] - &dh[i][(j, k)].scale(half));
            }
        }
    }
    out
}

/// c_i = Σ_jk h_ijk q̇_j q̇_k (the second sum of 2.16).
pub fn coriolis_vector(chain: &Chain, coeffs: &[Series]) -> Vec<Series> {
    contract_coriolis(&chain.rate, coeffs)
}

/// c_i = Σ_jk h_ijk ṡ_j ṡ_k for coordinates of any kind whose rate symbols are `rates`
/// (the joint rates of [`coriolis_vector`], or the base and joint rates of a floating base),
/// from coefficients indexed `(i·n + j)·n + k` with n = `rates.len()`.
pub fn contract_coriolis(rates: &[Symbol], coeffs: &[Series]) -> Vec<Series> {
    let n = rates.len();
    (0..n)
        .map(|i| {
            let mut parts = Vec::with_capacity(n * (n + 1) / 2);
            for j in 0..n {
                for k in j..n {
                    // h_ijk and h_ikj multiply the same ṡ_j ṡ_k.
                    let mut coeff = coeffs[(i * n + j) * n + k].clone();
                    if k != j {
                        coeff += &coeffs[(i * n + k) * n + j];
                    }
                    let m = Monomial::power(rates[j], 1) * Monomial::power(rates[k], 1);
                    parts.push(coeff.mul_monomial(m));
                }
            }
            Series::sum(&parts)
        })
        .collect()
}

/// C_ij = Σ_k Γ_ijk q̇_k with Γ_ijk = ½ (∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i), from
/// the gradient of [`inertia_gradient`].
pub fn coriolis_matrix(chain: &Chain, dh: &[Matrix<Series>]) -> Matrix<Series> {
    let n = chain.links();
    let half = Rational::new(1, 2);
    Matrix::from_fn(n, n, |i, j| {
        let parts: Vec<Series> = (0..n)
            .map(|k| {
                let g = Series::sum([&dh[k][(i, j)], &dh[j][(i, k)], &-&dh[i][(j, k)]]);
                g.scale(half)
                    .mul_monomial(Monomial::power(chain.rate[k], 1))
            })
            .collect();
        Series::sum(&parts)
    })
}

impl Dynamics {
    /// Derives every quantity for `chain` with symbolic parameters.
    pub fn derive(chain: &Chain) -> Dynamics {
        let n = chain.links();
        let inertia = inertia_tensor(chain);
        let gradient = inertia_gradient(&inertia);
        let coriolis_coefficients = coriolis_coefficients(&gradient);
        let coriolis = coriolis_vector(chain, &coriolis_coefficients);
        let coriolis_matrix = coriolis_matrix(chain, &gradient);
        let torque = (0..n)
            .map(|i| {
                let mut parts: Vec<Series> = (0..n)
                    .map(|j| inertia[(i, j)].mul_monomial(Monomial::power(chain.accel[j], 1)))
                    .collect();
                parts.push(coriolis[i].clone());
                Series::sum(&parts)
            })
            .collect();
        Dynamics {
            chain: chain.clone(),
            inertia,
            coriolis_coefficients,
            coriolis,
            coriolis_matrix,
            torque,
        }
    }

    /// Ḣ along the motion (q̇ as the angle rates), N × N.
    pub fn inertia_rate(&self) -> Matrix<Series> {
        self.inertia
            .map(|e| e.time_derivative(&self.chain.rate, &[]))
    }

    /// Total number of series terms in H and h_ijk (a measure of expression size).
    pub fn size(&self) -> usize {
        self.inertia.iter().map(Series::len).sum::<usize>()
            + self
                .coriolis_coefficients
                .iter()
                .map(Series::len)
                .sum::<usize>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(name: &str) -> Series {
        Series::symbol(Symbol::new(name))
    }

    /// Single pendulum about joint 1: H = Ic1 + m1 Lc1², no Coriolis terms.
    #[test]
    fn one_link_closed_form() {
        let c = Chain::new(1).unwrap();
        let d = Dynamics::derive(&c);
        let expected = &s("Ic1") + &(&s("m1") * &s("Lc1").pow(2));
        assert!((&d.inertia[(0, 0)] - &expected).is_zero());
        assert!(d.coriolis[0].is_zero());
        assert!((&d.torque[0] - &(&expected * &s("qdd1"))).is_zero());
    }

    /// Two-link planar arm, derived by hand (e.g. Spong, Robot Modeling and Control §7.4,
    /// or Asada & Slotine, thesis ref. [1]):
    ///   H11 = Ic1 + Ic2 + m1 Lc1² + m2 (L1² + Lc2² + 2 L1 Lc2 cos q2)
    ///   H12 = Ic2 + m2 (Lc2² + L1 Lc2 cos q2),  H22 = Ic2 + m2 Lc2²
    ///   c1 = −m2 L1 Lc2 sin q2 (2 q̇1 q̇2 + q̇2²),  c2 = m2 L1 Lc2 sin q2 q̇1².
    #[test]
    fn two_link_closed_form() {
        let c = Chain::new(2).unwrap();
        let d = Dynamics::derive(&c);
        let (m1, m2, ic1, ic2, l1, lc1, lc2) = (
            s("m1"),
            s("m2"),
            s("Ic1"),
            s("Ic2"),
            s("L1"),
            s("Lc1"),
            s("Lc2"),
        );
        let cos2 = Series::cos(&[0, 1]);
        let sin2 = Series::sin(&[0, 1]);
        let two = Rational::integer(2);
        let l1lc2 = &l1 * &lc2;
        let h11 = &(&(&ic1 + &ic2) + &(&m1 * &lc1.pow(2)))
            + &(&m2 * &(&(&l1.pow(2) + &lc2.pow(2)) + &(&l1lc2 * &cos2).scale(two)));
        let h12 = &ic2 + &(&m2 * &(&lc2.pow(2) + &(&l1lc2 * &cos2)));
        let h22 = &ic2 + &(&m2 * &lc2.pow(2));
        assert!(
            (&d.inertia[(0, 0)] - &h11).is_zero(),
            "H11 = {}",
            d.inertia[(0, 0)]
        );
        assert!((&d.inertia[(0, 1)] - &h12).is_zero());
        assert!((&d.inertia[(1, 0)] - &h12).is_zero());
        assert!((&d.inertia[(1, 1)] - &h22).is_zero());
        let (qd1, qd2) = (s("qd1"), s("qd2"));
        let k = &(&m2 * &l1lc2) * &sin2;
        let c1 = -&(&k * &(&(&qd1 * &qd2).scale(two) + &qd2.pow(2)));
        let c2 = &k * &qd1.pow(2);
        assert!((&d.coriolis[0] - &c1).is_zero(), "c1 = {}", d.coriolis[0]);
        assert!((&d.coriolis[1] - &c2).is_zero(), "c2 = {}", d.coriolis[1]);
    }

    #[test]
    fn kinetic_energy_is_half_qd_h_qd() {
        for n in 1..=4 {
            let c = Chain::new(n).unwrap();
            let d = Dynamics::derive(&c);
            let mut quad = Series::zero();
            for i in 0..n {
                for j in 0..n {
                    let m = Monomial::power(c.rate[i], 1) * Monomial::power(c.rate[j], 1);
                    quad += &d.inertia[(i, j)].mul_monomial(m);
                }
            }
            assert!(
                (&kinetic_energy(&c) - &quad.scale(Rational::new(1, 2))).is_zero(),
                "n = {n}"
            );
        }
    }

    #[test]
    fn coriolis_matrix_contracts_to_c_and_hdot_minus_2c_is_skew() {
        for n in 1..=4 {
            let c = Chain::new(n).unwrap();
            let d = Dynamics::derive(&c);
            for i in 0..n {
                let mut cq = Series::zero();
                for j in 0..n {
                    cq += &d.coriolis_matrix[(i, j)].mul_monomial(Monomial::power(c.rate[j], 1));
                }
                assert!((&cq - &d.coriolis[i]).is_zero());
            }
            let hdot = d.inertia_rate();
            for i in 0..n {
                for j in 0..n {
                    let sij =
                        &hdot[(i, j)] - &d.coriolis_matrix[(i, j)].scale(Rational::integer(2));
                    let sji =
                        &hdot[(j, i)] - &d.coriolis_matrix[(j, i)].scale(Rational::integer(2));
                    assert!((&sij + &sji).is_zero(), "n={n} ({i},{j})");
                }
            }
        }
    }

    #[test]
    fn inertia_is_simplified_to_relative_angle_harmonics() {
        // Every harmonic in H is a contiguous sum q_(a+1) + … + q_b (a relative angle
        // θ_b − θ_a), never one involving q1: the inertia does not depend on q1.
        let c = Chain::new(4).unwrap();
        let d = Dynamics::derive(&c);
        for e in d.inertia.iter() {
            for t in e.terms() {
                assert_eq!(t.trig.harmonic().coefficient(0), 0);
                assert!(!matches!(t.trig, crate::atom::Trig::Sin(_)));
            }
        }
    }
}
