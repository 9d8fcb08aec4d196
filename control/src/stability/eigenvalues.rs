//! The eigenvalues of the loops a simulation integrates: the continuous loop with clamped
//! joints and every saturation pattern, the Jacobian of a nonlinear loop, the sampled loop of
//! a digital controller and the loop with actuator lags, and the stand-in that bounds them
//! when the QR iteration fails.

use nalgebra::{Complex, DMatrix};

use super::exponential::zero_order_hold;
use crate::spectrum;

/// Eigenvalues (rad/s) of the linear loop `ẋ = (A − B D K) x`, where `D` is diagonal with 1
/// for every joint whose torque follows the control law `u = −Kx` and 0 for one clamped at
/// its limit (a clamped torque does not respond to the state). `a` is 2N×2N, `b` 2N×N, `k`
/// N×2N; `active[i]` says whether joint `i` follows the law. `None` if the QR iteration
/// fails.
#[track_caller]
pub fn clamped_loop_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    active: &[bool],
) -> Option<Vec<Complex<f64>>> {
    spectrum::eigenvalues(&clamped_loop_matrix(a, b, k, active))
}

/// `A − B D K` of [`clamped_loop_eigenvalues`].
#[track_caller]
fn clamped_loop_matrix(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    active: &[bool],
) -> DMatrix<f64> {
    let n = b.ncols();
    assert_eq!(active.len(), n, "one flag per joint");
    let mut bk = b.clone();
    for (j, &on) in active.iter().enumerate() {
        if !on {
            bk.column_mut(j).fill(0.0);
        }
    }
    a - bk * k
}

/// Direction (from the positive real axis) in which RK4's stability region reaches least far
/// into the left half-plane: radius 2.6156 at 122.76°, so the region holds the left half-disc
/// of that radius (by the bisection of [`rk4_stable_step`](super::rk4_stable_step) over directions in steps of 0.05°).
const RK4_SHORTEST_DIRECTION_DEG: f64 = 122.76;

/// Eigenvalues (rad/s) of `m` for choosing a step. When the QR iteration does not converge,
/// the stand-in pair `ρ e^{±i·122.76°}` with `ρ = ‖D⁻¹mD‖_∞` (after balancing), a bound on
/// every eigenvalue's modulus: a step that RK4 integrates stably for it lies within the left
/// half-disc that RK4's region contains, so it is stable for every decaying eigenvalue.
pub fn step_eigenvalues(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    spectrum::eigenvalues(m).unwrap_or_else(|| {
        let mut balanced = m.clone();
        // A matrix too large to balance (its squared norm overflows) gives no bound: the run
        // then takes the grid step, and its divergence is diagnosed as any other.
        if spectrum::balance(&mut balanced).is_none() {
            return Vec::new();
        }
        let rho = balanced
            .row_iter()
            .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let z = Complex::from_polar(rho, RK4_SHORTEST_DIRECTION_DEG.to_radians());
        vec![z, z.conj()]
    })
}

/// Largest joint count for which [`saturation_eigenvalues`] enumerates every pattern.
pub const EXHAUSTIVE_PATTERNS: usize = 10;

/// Eigenvalues (rad/s) of the loop `ẋ = (A − B D K) x` for every pattern `D` of joints
/// following the law or clamped at their limits ([`clamped_loop_eigenvalues`]), the free loop
/// and the fully clamped plant included: up to [`EXHAUSTIVE_PATTERNS`] joints all 2^N
/// patterns, beyond that the free loop, each joint clamped alone, each joint free alone and
/// the fully clamped plant. Clamping can make a loop faster as well as slower (a clamped joint
/// no longer resists its neighbours' motion, so their effective inertia drops); for the VCUUV
/// at depth scales 0.1 to 2 the free loop is the fastest, and the 16 patterns cost 0.2 ms.
pub fn saturation_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Vec<Complex<f64>> {
    let n = b.ncols();
    let patterns: Vec<Vec<bool>> = if n <= EXHAUSTIVE_PATTERNS {
        (0..1usize << n)
            .map(|mask| (0..n).map(|j| mask & (1 << j) == 0).collect())
            .collect()
    } else {
        let mut p = vec![vec![true; n], vec![false; n]];
        for j in 0..n {
            p.push((0..n).map(|i| i != j).collect());
            p.push((0..n).map(|i| i == j).collect());
        }
        p
    };
    let mut all = Vec::new();
    for active in &patterns {
        all.extend(step_eigenvalues(&clamped_loop_matrix(a, b, k, active)));
    }
    all
}

/// Eigenvalues of the Jacobian of `ẋ = f(x)` at `x` (2N states, rad and rad/s) by central
/// differences, `rhs(x, ẋ)` evaluating `f`; steps of 10⁻⁶ relative (at least 10⁻⁶ absolute)
/// give the Jacobian to about 10⁻⁶ relative, ample for choosing a step ([`step_eigenvalues`]
/// when the QR iteration fails). `None` if `f` is not finite there.
pub fn jacobian_eigenvalues(
    x: &[f64],
    mut rhs: impl FnMut(&[f64], &mut [f64]),
) -> Option<Vec<Complex<f64>>> {
    let m = x.len();
    let mut jac = DMatrix::zeros(m, m);
    let (mut plus, mut minus) = (vec![0.0; m], vec![0.0; m]);
    let mut xp = x.to_vec();
    for j in 0..m {
        let delta = 1e-6 * x[j].abs().max(1.0);
        xp[j] = x[j] + delta;
        rhs(&xp, &mut plus);
        xp[j] = x[j] - delta;
        rhs(&xp, &mut minus);
        xp[j] = x[j];
        for i in 0..m {
            jac[(i, j)] = (plus[i] - minus[i]) / (2.0 * delta);
        }
    }
    if jac.iter().any(|v| !v.is_finite()) {
        return None;
    }
    Some(step_eigenvalues(&jac))
}

/// Eigenvalues `z` (dimensionless) of the digital computed-torque loop sampled at `rate` Hz:
/// zero-order hold of `u_k = −K_p q_k − K_d (q_k − q_{k−1})/T`, `T = 1/rate`, on
/// `ẋ = A x + B u` (the controller of [`crate::simulation`] without quantization, noise or
/// saturation, whose error obeys this loop). The state `[x_k; q_{k−1}]` has 3N entries.
/// The loop is stable when every `|z| < 1`; `ln(z)/T` is the equivalent continuous pole.
/// `None` if the QR iteration fails.
pub fn sampled_loop_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    rate: f64,
) -> Option<Vec<Complex<f64>>> {
    let n = b.ncols();
    let t = 1.0 / rate;
    let (phi, gamma) = zero_order_hold(a, b, t);
    let kp = k.columns(0, n);
    let kd = k.columns(n, n);
    let mut m = DMatrix::zeros(3 * n, 3 * n);
    // x_{k+1} = (Φ − Γ (K_p + K_d/T) C) x_k + Γ K_d/T q_{k−1};  q_k = C x_k.
    let gain = kp + kd / t;
    let gk = &gamma * gain;
    let mut top = phi;
    for j in 0..n {
        for i in 0..2 * n {
            top[(i, j)] -= gk[(i, j)];
        }
    }
    m.view_mut((0, 0), (2 * n, 2 * n)).copy_from(&top);
    m.view_mut((0, 2 * n), (2 * n, n))
        .copy_from(&(&gamma * kd / t));
    for i in 0..n {
        m[(2 * n + i, i)] = 1.0;
    }
    // The slow poles cluster at z ≈ 1, where the QR iteration can cycle; (M − I)/T maps them
    // to their continuous-time values (≈ −1 rad/s, well separated relative to T), so its
    // eigenvalues μ are computed there and mapped back, z = 1 + Tμ.
    for i in 0..3 * n {
        m[(i, i)] -= 1.0;
    }
    let mu = spectrum::eigenvalues(&(m / t))?;
    Some(mu.iter().map(|u| Complex::new(1.0, 0.0) + u * t).collect())
}

/// The largest `|z|` of a set of discrete eigenvalues and the eigenvalue that has it.
pub fn spectral_radius(values: &[Complex<f64>]) -> Option<(Complex<f64>, f64)> {
    values
        .iter()
        .map(|z| (*z, z.norm()))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The lowest sample rate (Hz) at or above `from` at which the sampled loop
/// ([`sampled_loop_eigenvalues`]) is stable, to 1 %: rates are tried in steps of 25 % up to
/// 10⁷ Hz, then the first stable one is refined by bisection. `None` if none is.
pub fn lowest_stable_rate(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    from: f64,
) -> Option<f64> {
    let stable = |rate: f64| {
        sampled_loop_eigenvalues(a, b, k, rate)
            .and_then(|z| spectral_radius(&z))
            .is_some_and(|(_, r)| r < 1.0)
    };
    let mut below = from;
    if stable(from) {
        return Some(from);
    }
    let mut rate = from * 1.25;
    while rate <= 1e7 {
        if stable(rate) {
            let mut above = rate;
            while above / below > 1.01 {
                let mid = (above * below).sqrt();
                if stable(mid) {
                    above = mid;
                } else {
                    below = mid;
                }
            }
            return Some(above);
        }
        below = rate;
        rate *= 1.25;
    }
    None
}

/// Eigenvalues (rad/s) of the loop `u = −Kx` with a first-order lag of bandwidth `ω_i`
/// (rad/s) between the command and the torque of joint `i`: state `[x; u]` (3N),
/// `ẋ = A x + B u`, `u̇ = W (−K x − u)`, `W = diag(ω)`. A design is followable by its
/// actuators only if this loop is stable. `None` if the QR iteration fails.
#[track_caller]
pub fn lagged_loop_eigenvalues(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    k: &DMatrix<f64>,
    bandwidth: &[f64],
) -> Option<Vec<Complex<f64>>> {
    let n = b.ncols();
    assert_eq!(bandwidth.len(), n, "one bandwidth per joint");
    let mut m = DMatrix::zeros(3 * n, 3 * n);
    m.view_mut((0, 0), (2 * n, 2 * n)).copy_from(a);
    m.view_mut((0, 2 * n), (2 * n, n)).copy_from(b);
    for i in 0..n {
        for j in 0..2 * n {
            m[(2 * n + i, j)] = -bandwidth[i] * k[(i, j)];
        }
        m[(2 * n + i, 2 * n + i)] = -bandwidth[i];
    }
    spectrum::eigenvalues(&m)
}

/// The eigenvalue with the largest real part (the spectral abscissa's); of a conjugate
/// pair, the one with positive imaginary part.
pub fn rightmost(values: &[Complex<f64>]) -> Option<Complex<f64>> {
    values
        .iter()
        .copied()
        .max_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::rk4::rk4_stable_step;

    #[test]
    fn the_stand_in_for_a_failed_eigenvalue_bounds_the_step_safely() {
        // RK4's region holds the left half-disc of radius 2.6156, shortest at 122.76°: the
        // stand-in at that angle has that boundary, and every direction reaches at least as far.
        let z = Complex::from_polar(1.0, RK4_SHORTEST_DIRECTION_DEG.to_radians());
        let shortest = rk4_stable_step(z).unwrap();
        assert!((shortest - 2.6156).abs() < 1e-4, "{shortest}");
        for deg in (90..=180).map(|d| d as f64).filter(|d| *d > 90.0) {
            let h = rk4_stable_step(Complex::from_polar(1.0, deg.to_radians())).unwrap();
            assert!(h >= shortest - 1e-12, "{deg}°: {h}");
        }
        // A converging matrix gives its eigenvalues; ρ bounds them for the stand-in.
        let m = DMatrix::from_row_slice(2, 2, &[-3.0, 1.0, 0.0, -2.0]);
        let mut values = step_eigenvalues(&m);
        values.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert!((values[0].re + 3.0).abs() < 1e-14 && (values[1].re + 2.0).abs() < 1e-14);
    }

    #[test]
    fn clamped_patterns_drop_the_clamped_feedback() {
        // Two joints coupled through M = [[2, 1], [1, 1]] (M⁻¹ = [[1, −1], [−1, 2]]), a
        // derivative gain d on each and no stiffness. Free: the nonzero poles are the
        // eigenvalues of −M⁻¹ d I, −d (3 ± √5)/2. Joint 1 clamped: joint 2's torque alone
        // acts through (M⁻¹)₂₂ = 2, one pole −2d. All clamped: the free double integrator.
        let d = 100.0;
        let minv = DMatrix::from_row_slice(2, 2, &[1.0, -1.0, -1.0, 2.0]);
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        let mut b = DMatrix::zeros(4, 2);
        b.view_mut((2, 0), (2, 2)).copy_from(&minv);
        let mut k = DMatrix::zeros(2, 4);
        k[(0, 2)] = d;
        k[(1, 3)] = d;
        let fastest = |v: &[Complex<f64>]| v.iter().map(|c| c.norm()).fold(0.0, f64::max);
        let free = clamped_loop_eigenvalues(&a, &b, &k, &[true, true]).unwrap();
        let one = clamped_loop_eigenvalues(&a, &b, &k, &[false, true]).unwrap();
        let none = clamped_loop_eigenvalues(&a, &b, &k, &[false, false]).unwrap();
        let golden = d * (3.0 + 5f64.sqrt()) / 2.0;
        assert!((fastest(&free) - golden).abs() < 1e-9 * golden);
        assert!((fastest(&one) - 2.0 * d).abs() < 1e-9 * d);
        assert!(fastest(&none) < 1e-6);
        // The enumeration holds the four patterns' four eigenvalues each.
        let all = saturation_eigenvalues(&a, &b, &k);
        assert_eq!(all.len(), 4 * 4);
        assert!((fastest(&all) - golden).abs() < 1e-9 * golden);
    }

    #[test]
    fn the_sampled_loop_of_a_unit_mass() {
        // q̈ = u under u_k = −k_p q_k − k_d (q_k − q_{k−1})/T held for T: the exact
        // recursion q ← q + vT + uT²/2, v ← v + uT, applied to the three unit states
        // [q, v, q_prev], gives the transition matrix independently of the matrix
        // exponential; its eigenvalues must be the function's.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        for (kp, kd, rate, stable) in [(100.0, 30.0, 1000.0, true), (1e4, 2e3, 100.0, false)] {
            let k = DMatrix::from_row_slice(1, 2, &[kp, kd]);
            let t = 1.0 / rate;
            let step = |s: [f64; 3]| {
                let [q, v, q_prev] = s;
                let u = -kp * q - kd * (q - q_prev) / t;
                [q + v * t + 0.5 * u * t * t, v + u * t, q]
            };
            let mut m = DMatrix::zeros(3, 3);
            for j in 0..3 {
                let mut unit = [0.0; 3];
                unit[j] = 1.0;
                let next = step(unit);
                for i in 0..3 {
                    m[(i, j)] = next[i];
                }
            }
            let mut want = crate::spectrum::eigenvalues(&m).unwrap();
            let mut got = sampled_loop_eigenvalues(&a, &b, &k, rate).unwrap();
            let key = |c: &Complex<f64>| (c.re, c.im);
            want.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            got.sort_by(|x, y| key(x).partial_cmp(&key(y)).unwrap());
            for (g, w) in got.iter().zip(&want) {
                // Padé exponential against the closed form: round-off of entries ≈ k_d.
                assert!((g - w).norm() < 1e-9 * (1.0 + w.norm()), "{g} vs {w}");
            }
            let (_, radius) = spectral_radius(&got).unwrap();
            // 1 kHz against poles at −3.8 and −26 rad/s is stable; 100 Hz against the pole
            // at −1995 rad/s (T|λ| = 20) is not.
            assert_eq!(radius < 1.0, stable, "{radius}");
        }
    }

    #[test]
    fn an_actuator_lag_destabilizes_a_fast_design() {
        // q̈ = u with u = −k_p q − k_d q̇ through a lag ω: characteristic polynomial
        // s³ + ω s² + ω k_d s + ω k_p; Routh: stable iff ω · ω k_d > ω k_p, i.e. ω k_d > k_p.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let k = DMatrix::from_row_slice(1, 2, &[1e4, 100.0]);
        let stable = |w: f64| {
            rightmost(&lagged_loop_eigenvalues(&a, &b, &k, &[w]).unwrap())
                .unwrap()
                .re
                < 0.0
        };
        assert!(stable(150.0)); // 150 · 100 > 1e4
        assert!(!stable(50.0)); // 50 · 100 < 1e4
    }
}
