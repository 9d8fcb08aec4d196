//! Exact steps of a linear system: [`ExponentialStep`] for an input quadratic within the
//! step, [`zero_order_hold`] for one held constant.
//!
//! A loop that is linear (linear plant, continuous controller, no saturation) is
//! `ẋ = A_cl x + B g(t)` with a smooth input `g` (feedforward and desired state) plus inputs
//! that are constant within each step (noise samples, the disturbance). [`ExponentialStep`]
//! integrates it exactly over a step for `g` quadratic within the step: the fast modes are
//! damped by their exact `e^{hλ}`, so the step is set by the smoothness of the 1 Hz gait,
//! not by the fastest pole, and the simulation runs at the 0.25 ms grid step whatever the
//! vehicle. Its error is that of interpolating `g` quadratically, `O(h³)` per unit time in the
//! input and filtered by the loop: halving the step changes the metrics by about 1e-10
//! relative (VCUUV and depth × 0.385), the runs' own round-off.

use nalgebra::DMatrix;

/// The exact solution over one step `h` of the linear loop `ẋ = A x + B g(t)` whose input `g`
/// (N entries) is interpolated by the quadratic through its values at the step's start,
/// middle and end: `x(t + h) = e^{hA} x + h B-weighted φ-functions of the interpolant`,
///
/// ```text
/// x₊ = φ₀ x + hφ₁B a₀ + hφ₂B a₁ + 2hφ₃B a₂,   φ_k = φ_k(hA) = Σ_j (hA)^j/(j+k)!,
/// a₀ = g₀,   a₁ = −3g₀ + 4g_½ − g₁,   a₂ = 2g₀ − 4g_½ + 2g₁,
/// ```
///
/// from `∫₀¹ e^{(1−θ)Z} θ^k/k! dθ = φ_{k+1}(Z)`. The four matrices come from one exponential of
/// the block matrix `[[hA, hB, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]`, whose first
/// block row is `[φ₀, hφ₁B, hφ₂B, hφ₃B]` (Sidje, *Expokit*, 1998, Theorem 1). Exact for
/// inputs quadratic within the step, stable for any `h` when `A` is Hurwitz: the fast modes
/// of a stiff loop are damped by `e^{hλ}` exactly, so the step is set by the forcing's
/// smoothness, not by the fastest pole.
#[derive(Debug, Clone, PartialEq)]
pub struct ExponentialStep {
    phi0: DMatrix<f64>,
    p1: DMatrix<f64>,
    p2: DMatrix<f64>,
    p3: DMatrix<f64>,
}

impl ExponentialStep {
    /// The step of length `h` (s) for `a` (S×S, 1/s) and `b` (S×N).
    #[track_caller]
    pub fn new(a: &DMatrix<f64>, b: &DMatrix<f64>, h: f64) -> Self {
        let (s, n) = (a.nrows(), b.ncols());
        assert_eq!(b.nrows(), s, "B must have a row per state");
        let dim = s + 3 * n;
        let mut m = DMatrix::zeros(dim, dim);
        m.view_mut((0, 0), (s, s)).copy_from(&(a * h));
        m.view_mut((0, s), (s, n)).copy_from(&(b * h));
        for i in 0..n {
            m[(s + i, s + n + i)] = 1.0;
            m[(s + n + i, s + 2 * n + i)] = 1.0;
        }
        let e = m.exp();
        Self {
            phi0: e.view((0, 0), (s, s)).into_owned(),
            p1: e.view((0, s), (s, n)).into_owned(),
            p2: e.view((0, s + n), (s, n)).into_owned(),
            p3: e.view((0, s + 2 * n), (s, n)).into_owned() * 2.0,
        }
    }

    /// Advances `x` by one step, given the input at the step's start `g0`, middle `g_mid`
    /// and end `g1`; writes into `out` (all slices sized as the matrices).
    #[track_caller]
    pub fn advance(&self, x: &[f64], g0: &[f64], g_mid: &[f64], g1: &[f64], out: &mut [f64]) {
        let (s, n) = (self.p1.nrows(), self.p1.ncols());
        assert!(
            x.len() == s && out.len() == s && g0.len() == n,
            "state or input size"
        );
        for (i, o) in out.iter_mut().enumerate() {
            let mut v = 0.0;
            for (j, xj) in x.iter().enumerate() {
                v += self.phi0[(i, j)] * xj;
            }
            for j in 0..n {
                let a0 = g0[j];
                let a1 = -3.0 * g0[j] + 4.0 * g_mid[j] - g1[j];
                let a2 = 2.0 * g0[j] - 4.0 * g_mid[j] + 2.0 * g1[j];
                v += self.p1[(i, j)] * a0 + self.p2[(i, j)] * a1 + self.p3[(i, j)] * a2;
            }
            *o = v;
        }
    }
}

/// Zero-order-hold discretization of `ẋ = A x + B u` over `period` s: `(Φ, Γ)` with
/// `Φ = e^{AT}` and `Γ = ∫₀ᵀ e^{As} ds B`, from one matrix exponential of
/// `[[A, B], [0, 0]]·T` (Van Loan, 1978).
pub fn zero_order_hold(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    period: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let (s, m) = (a.nrows(), b.ncols());
    let mut block = DMatrix::zeros(s + m, s + m);
    block.view_mut((0, 0), (s, s)).copy_from(&(a * period));
    block.view_mut((0, s), (s, m)).copy_from(&(b * period));
    let e = block.exp();
    (
        e.view((0, 0), (s, s)).into_owned(),
        e.view((0, s), (s, m)).into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exponential_step_is_exact_for_quadratic_inputs_and_stable_when_stiff() {
        // ẋ = λx + g(t), g = 1 + 2t + 3t²: x(t) = e^{λt}x₀ + ∫₀ᵗ e^{λ(t−s)} g(s) ds, in closed
        // form with ∫ e^{−λs} s^k ds by parts (computed here for λ = −5 and λ = −1e6).
        for lambda in [-5.0f64, -1e6] {
            let a = DMatrix::from_element(1, 1, lambda);
            let b = DMatrix::from_element(1, 1, 1.0);
            let h = 1e-3;
            let step = ExponentialStep::new(&a, &b, h);
            let g = |t: f64| 1.0 + 2.0 * t + 3.0 * t * t;
            // x(t) for x₀ = 0.7 by the antiderivative of e^{λ(t−s)} (c₀ + c₁s + c₂s²):
            // particular solution x_p = α + βt + γt² with λx_p + g = ẋ_p.
            let gamma = -3.0 / lambda;
            let beta = (2.0 * gamma - 2.0) / lambda;
            let alpha = (beta - 1.0) / lambda;
            let exact = |t: f64| {
                let xp = alpha + beta * t + gamma * t * t;
                (0.7 - alpha) * (lambda * t).exp() + xp
            };
            let mut x = [0.7];
            let mut t = 0.0;
            for _ in 0..20 {
                let mut out = [0.0];
                step.advance(&x, &[g(t)], &[g(t + 0.5 * h)], &[g(t + h)], &mut out);
                x = out;
                t += h;
            }
            // Padé exponential and 20 steps of round-off: 1e-12 relative.
            assert!(
                (x[0] - exact(t)).abs() <= 1e-12 * exact(t).abs(),
                "λ = {lambda}: {} vs {}",
                x[0],
                exact(t)
            );
        }
    }
}
