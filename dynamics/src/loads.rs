//! Gravity, buoyancy, joint friction and armature of a planar chain, numerically, for any
//! link count (docs/model.md §13).
//!
//! Conventions: the base frame has x along the straight chain at q = 0 (from joint 1 toward
//! the tip) and y 90° counter-clockwise from x; the absolute angle of link k is
//! θ_k = q_1 + … + q_k; link k's frame has x along the link and y 90° counter-clockwise from
//! it, origin at its proximal joint. With e(θ) = (cos θ, sin θ) and e⊥(θ) = (−sin θ, cos θ),
//! a point (α, β) of link k is at
//!
//! p = Σ_(j<k) l_j e(θ_j) + α e(θ_k) + β e⊥(θ_k).
//!
//! The potential of gravity g (m/s², base frame) and buoyancy is
//! V(q) = −Σ_k (m_k gᵀ p_ck − ρ V_k gᵀ p_bk), p_ck the centroid and p_bk the centre of
//! buoyancy of link k, and the generalized gravity torque is g(q) = ∂V/∂q: the torque the
//! joints must supply to hold the chain still, τ = H q̈ + c + g(q) + τ_f(q̇).
//!
//! Per link k let W_k = m_k − ρ V_k (its net weight per unit g), S_k = m_k a_k − ρ V_k a_bk
//! and B_k = m_k b_k − ρ V_k b_bk (its first moments along and across the link). Then in
//! absolute angles
//!
//! ∂V/∂θ_j = −gᵀ [ (l_j Σ_(k>j) W_k + S_j) e⊥(θ_j) − B_j e(θ_j) ],
//!
//! and g(q) = Tᵀ ∂V/∂θ (suffix sums, T the lower-triangular matrix of ones). Its Jacobian
//! ∂g/∂q = Tᵀ K^θ T with K^θ diagonal,
//! K^θ_jj = gᵀ [ (l_j Σ_(k>j) W_k + S_j) e(θ_j) + B_j e⊥(θ_j) ].
//!
//! Joint friction is τ_f,i = d_i q̇_i + f_i σ(q̇_i): in inverse dynamics (what a torque
//! measurement sees) σ = sign with sign(0) = 0 ([`friction`]); in simulation σ(v) =
//! tanh(v / ω_s) with ω_s = [`FRICTION_SMOOTHING_RATE`] ([`friction_smooth`]), a continuous
//! law that an explicit integrator can step through q̇ = 0.

use crate::{Link, LinkTerms};

include!("friction_sign_impl.rs");

/// The source of `friction_sign_impl.rs` (the exact sign [`coulomb_sign`], the smooth law
/// [`smooth_sign`] with its `tanh`, and [`FRICTION_SMOOTHING_RATE`]), which the code
/// generator copies into a module whose joints have Coulomb friction, so that generated
/// code and this crate share one implementation.
pub const FRICTION_SIGN_SOURCE: &str = include_str!("friction_sign_impl.rs");

/// Net weight per unit g, first moment along and first moment across the link, of link k
/// (W_k, S_k, B_k; kg, kg·m, kg·m) with water density `rho` (kg/m³).
fn moments(link: &Link, terms: &LinkTerms, rho: f64) -> (f64, f64, f64) {
    let buoy = rho * terms.displaced_volume;
    (
        link.mass - buoy,
        link.mass * link.centroid - buoy * terms.buoyancy_centroid[0],
        link.mass * link.lateral_centroid - buoy * terms.buoyancy_centroid[1],
    )
}

/// (α_j, β_j) of ∂V/∂θ_j = α_j sin θ_j + β_j cos θ_j for link j with first moments
/// `along` = l_j Σ_(k>j) W_k + S_j and `across` = B_j (kg·m) under `gravity` (m/s²):
/// −gᵀ(along e⊥ − across e) expanded, α = along g_x + across g_y, β = across g_x − along g_y.
fn coefficient(along: f64, across: f64, gravity: [f64; 2]) -> [f64; 2] {
    [
        along * gravity[0] + across * gravity[1],
        across * gravity[0] - along * gravity[1],
    ]
}

/// The gravity and buoyancy coefficients of every link into `out` (N), N·m: (α_j, β_j) with
/// ∂V/∂θ_j = α_j sin θ_j + β_j cos θ_j in the absolute angles, so that
/// g(q) = Tᵀ (α_j sin θ_j + β_j cos θ_j)_j and K^θ_jj = α_j cos θ_j − β_j sin θ_j. They depend
/// on the parameters only: the constants a generated module folds (docs/model.md §13).
///
/// # Panics
///
/// If `terms` is neither empty nor one per link, or `out` is not one pair per link.
#[track_caller]
pub fn gravity_coefficients(
    links: &[Link],
    terms: &[LinkTerms],
    gravity: [f64; 2],
    rho: f64,
    out: &mut [[f64; 2]],
) {
    check(links, terms, out.len(), out.len());
    let mut distal_weight = 0.0;
    for j in (0..links.len()).rev() {
        let (w, s, b) = moments(&links[j], &terms_of(terms, j), rho);
        out[j] = coefficient(links[j].length * distal_weight + s, b, gravity);
        distal_weight += w;
    }
}

/// The terms of link `k`, zero when `terms` is empty.
fn terms_of(terms: &[LinkTerms], k: usize) -> LinkTerms {
    terms.get(k).copied().unwrap_or_default()
}

#[track_caller]
fn check(links: &[Link], terms: &[LinkTerms], q: usize, out: usize) {
    let n = links.len();
    assert!(
        terms.is_empty() || terms.len() == n,
        "expected no link terms or one per link ({n}), got {}",
        terms.len()
    );
    assert!(
        q == n && out == n,
        "expected slices of {n} values, got {q} and {out}"
    );
}

/// The generalized gravity and buoyancy torque g(q) = ∂V/∂q into `g` (N), N·m, for
/// gravity `gravity` (m/s², base frame), water density `rho` (kg/m³) and per-link terms
/// `terms` (empty: no buoyancy).
///
/// # Panics
///
/// If `terms` is neither empty nor one per link, or `q` or `g` is not one value per link.
#[track_caller]
pub fn gravity(
    links: &[Link],
    terms: &[LinkTerms],
    gravity: [f64; 2],
    rho: f64,
    q: &[f64],
    g: &mut [f64],
) {
    check(links, terms, q.len(), g.len());
    let n = links.len();
    let mut theta = 0.0;
    // Absolute angles first (forward), then ∂V/∂θ_j from the tip (backward) with the
    // suffix sums of the weights and of ∂V/∂θ.
    for j in 0..n {
        theta += q[j];
        g[j] = theta;
    }
    let mut distal_weight = 0.0;
    let mut suffix = 0.0;
    for j in (0..n).rev() {
        let (w, s, b) = moments(&links[j], &terms_of(terms, j), rho);
        let (sin, cos) = sin_cos(g[j]);
        let [alpha, beta] = coefficient(links[j].length * distal_weight + s, b, gravity);
        suffix += alpha * sin + beta * cos;
        g[j] = suffix;
        distal_weight += w;
    }
}

/// The gravity stiffness ∂g/∂q at q into `k` (N·N row-major), N·m/rad, with the arguments
/// of [`gravity`]; symmetric.
///
/// # Panics
///
/// As [`gravity`], or if `k` is not N·N values.
#[track_caller]
pub fn gravity_stiffness(
    links: &[Link],
    terms: &[LinkTerms],
    gravity: [f64; 2],
    rho: f64,
    q: &[f64],
    k: &mut [f64],
) {
    let n = links.len();
    check(links, terms, q.len(), n);
    assert!(
        k.len() == n * n,
        "expected an output slice of {} values, got {}",
        n * n,
        k.len()
    );
    // K^θ_jj into the diagonal, then (Tᵀ K^θ T)_ik = Σ_(j ≥ max(i,k)) K^θ_jj.
    let mut distal_weight = 0.0;
    let mut kd = 0.0;
    let mut theta_end: f64 = q.iter().sum();
    for j in (0..n).rev() {
        let (w, s, b) = moments(&links[j], &terms_of(terms, j), rho);
        let (sin, cos) = sin_cos(theta_end);
        theta_end -= q[j];
        let [alpha, beta] = coefficient(links[j].length * distal_weight + s, b, gravity);
        kd += alpha * cos - beta * sin;
        for i in 0..=j {
            k[i * n + j] = kd;
            k[j * n + i] = kd;
        }
        distal_weight += w;
    }
}

/// The joint friction with the exact Coulomb law, τ_f,i = d_i q̇_i + f_i sign(q̇_i)
/// (sign(0) = 0), into `f` (N), N·m. Empty `terms`: zero.
///
/// # Panics
///
/// If `terms` is neither empty nor one per joint of `qd`, or `f` has another length.
#[track_caller]
pub fn friction(terms: &[LinkTerms], qd: &[f64], f: &mut [f64]) {
    friction_with(terms, qd, f, coulomb_sign);
}

/// The joint friction with the smooth Coulomb law of simulation,
/// τ_f,i = d_i q̇_i + f_i tanh(q̇_i / ω_s), ω_s = [`FRICTION_SMOOTHING_RATE`], into `f`, N·m.
///
/// # Panics
///
/// As [`friction`].
#[track_caller]
pub fn friction_smooth(terms: &[LinkTerms], qd: &[f64], f: &mut [f64]) {
    friction_with(terms, qd, f, smooth_sign);
}

#[track_caller]
fn friction_with(terms: &[LinkTerms], qd: &[f64], f: &mut [f64], sigma: impl Fn(f64) -> f64) {
    let n = qd.len();
    assert!(
        (terms.is_empty() || terms.len() == n) && f.len() == n,
        "expected {n} link terms (or none) and an output of {n} values, got {} and {}",
        terms.len(),
        f.len()
    );
    for i in 0..n {
        let t = terms_of(terms, i);
        f[i] = t.damping * qd[i]
            + if t.friction == 0.0 {
                0.0
            } else {
                t.friction * sigma(qd[i])
            };
    }
}

/// sin x and cos x without `std`: the argument reduced to [−π/4, π/4] by quadrants and
/// Taylor polynomials to degree 17 and 16 there (truncation below 3e-19 at |x| ≤ π/4; the
/// reduction by the two-part π/2 adds a few ulps for |x| below 1e5).
fn sin_cos(x: f64) -> (f64, f64) {
    const PI_2_HI: f64 = core::f64::consts::FRAC_PI_2;
    const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
    let k = round(x / PI_2_HI);
    let r = (x - k * PI_2_HI) - k * PI_2_LO;
    let r2 = r * r;
    // Horner forms of the Taylor series.
    let mut s = 0.0;
    let mut c = 0.0;
    for m in (0..9).rev() {
        let m = m as f64;
        s = 1.0 - s * r2 / ((2.0 * m + 2.0) * (2.0 * m + 3.0));
        c = 1.0 - c * r2 / ((2.0 * m + 1.0) * (2.0 * m + 2.0));
    }
    let s = s * r;
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_and_tanh_match_closed_forms() {
        // Values from the closed forms at exact angles.
        let (s, c) = sin_cos(core::f64::consts::FRAC_PI_6);
        assert!((s - 0.5).abs() < 1e-15 && (c - 0.866_025_403_784_438_6).abs() < 1e-15);
        let (s, c) = sin_cos(-3.0 * core::f64::consts::FRAC_PI_4);
        let h = core::f64::consts::FRAC_1_SQRT_2;
        assert!((s + h).abs() < 1e-15 && (c + h).abs() < 1e-15);
        let (s, c) = sin_cos(10.0 * core::f64::consts::PI + 1.0);
        // sin 1, cos 1 to 17 digits.
        assert!((s - 0.841_470_984_807_896_5).abs() < 1e-14);
        assert!((c - 0.540_302_305_868_139_8).abs() < 1e-14);
        // tanh(ln 3) = (9 − 1)/(9 + 1) = 0.8 exactly on paper.
        assert!((tanh(3.0_f64.ln()) - 0.8).abs() < 1e-15);
        assert!((tanh(-3.0_f64.ln()) + 0.8).abs() < 1e-15);
        assert_eq!(tanh(30.0), 1.0);
    }

    #[test]
    fn one_hanging_link_has_the_pendulum_torque() {
        // One link, centroid (a, b), gravity (0, −g0): V = m g0 (a sin q + b cos q), so
        // g(q) = m g0 (a cos q − b sin q) and ∂g/∂q = −m g0 (a sin q + b cos q).
        let link = Link::new(2.0, 0.1, 1.0, 0.3).with_lateral_centroid(0.05);
        let g0 = 9.81;
        let q = 0.7_f64;
        let mut g = [0.0];
        gravity(&[link], &[], [0.0, -g0], 1000.0, &[q], &mut g);
        let expect = 2.0 * g0 * (0.3 * q.cos() - 0.05 * q.sin());
        assert!((g[0] - expect).abs() < 1e-13, "{} vs {expect}", g[0]);
        let mut k = [0.0];
        gravity_stiffness(&[link], &[], [0.0, -g0], 1000.0, &[q], &mut k);
        let expect = -2.0 * g0 * (0.3 * q.sin() + 0.05 * q.cos());
        assert!((k[0] - expect).abs() < 1e-13);
        // Neutral buoyancy at the centroid cancels gravity exactly.
        let terms = LinkTerms {
            displaced_volume: 2.0 / 1000.0,
            buoyancy_centroid: [0.3, 0.05],
            ..LinkTerms::default()
        };
        gravity(&[link], &[terms], [0.0, -g0], 1000.0, &[q], &mut g);
        assert!(g[0].abs() < 1e-13);
    }

    #[test]
    fn two_links_have_the_hand_derived_coefficients() {
        // Two links under gravity (0, −g0), no water: V = g0 [m1 a1 sin θ1 +
        // m2 (l1 sin θ1 + a2 sin θ2)], so ∂V/∂θ1 = g0 (m1 a1 + m2 l1) cos θ1 and
        // ∂V/∂θ2 = g0 m2 a2 cos θ2: α = 0 and β_1 = g0 (m1 a1 + m2 l1), β_2 = g0 m2 a2.
        let links = [Link::new(2.0, 0.1, 1.5, 0.4), Link::new(3.0, 0.2, 1.0, 0.7)];
        let g0 = 9.81;
        let mut c = [[0.0; 2]; 2];
        gravity_coefficients(&links, &[], [0.0, -g0], 0.0, &mut c);
        assert_eq!(c[0][0], 0.0);
        assert_eq!(c[1][0], 0.0);
        assert!((c[0][1] - g0 * (2.0 * 0.4 + 3.0 * 1.5)).abs() < 1e-12);
        assert!((c[1][1] - g0 * 3.0 * 0.7).abs() < 1e-12);
        // And g(q) is their suffix sum at the absolute angles.
        let q = [0.3, -1.1];
        let mut g = [0.0; 2];
        gravity(&links, &[], [0.0, -g0], 0.0, &q, &mut g);
        let (t1, t2) = (q[0], q[0] + q[1]);
        let g2 = c[1][1] * t2.cos();
        assert!((g[1] - g2).abs() < 1e-12 && (g[0] - g2 - c[0][1] * t1.cos()).abs() < 1e-12);
    }

    #[test]
    fn friction_laws() {
        let t = LinkTerms {
            damping: 0.5,
            friction: 2.0,
            ..LinkTerms::default()
        };
        let mut f = [0.0; 3];
        friction(&[t; 3], &[1.0, 0.0, -0.2], &mut f);
        assert_eq!(f, [2.5, 0.0, -2.1]);
        friction_smooth(&[t; 3], &[1.0, 0.0, -0.2], &mut f);
        assert_eq!(f[1], 0.0);
        assert!((f[0] - 2.5).abs() < 1e-15 && (f[2] + 2.1).abs() < 1e-15);
    }
}
