//! The one integrator of the workspace: the classical fourth-order Runge–Kutta step
//! (docs/model.md §8.5) for `ẏ = f(t, y)` on slices, with caller-owned stage storage so it
//! allocates nothing and runs in `no_std`.
//!
//! Every simulation that steps a nonlinear model calls [`rk4_step`]: the closed loop of
//! `control::simulation` and the free swimmer of `freeswim`. Linear loops are not
//! integrated but stepped exactly by their matrix exponential (`control::stability`).
//! (`verify` keeps its own integrator on purpose: it is the independent reference the
//! others are checked against.)
//!
//! ```
//! use dynamics::integrate::{rk4_step, RK4_WORK};
//!
//! // ẏ = −y from y(0) = 1 over one step of 0.1 s: e^(−0.1) to the method's order (h⁵/120).
//! let mut y = [1.0];
//! let mut work = [0.0; RK4_WORK];
//! rk4_step(&mut |_t, y: &[f64], dy: &mut [f64]| -> Result<(), ()> {
//!     dy[0] = -y[0];
//!     Ok(())
//! }, 0.0, 0.1, &mut y, &mut work).unwrap();
//! assert!((y[0] - (-0.1f64).exp()).abs() < 1e-7);
//! ```

/// Values of stage storage [`rk4_step`] needs per state value (k₁…k₄ and the stage state).
pub const RK4_WORK: usize = 5;

/// Advances `y` (the state at time `t`, in whatever units `f` uses) by one classical RK4
/// step of `h` seconds:
/// y ← y + h/6 (k₁ + 2k₂ + 2k₃ + k₄), with k₁ = f(t, y), k₂ = f(t + h/2, y + h/2 k₁),
/// k₃ = f(t + h/2, y + h/2 k₂), k₄ = f(t + h, y + h k₃).
///
/// `f(t, y, dy)` writes ẏ into `dy` (every value; `dy` holds stale data on entry). `work`
/// is scratch of at least [`RK4_WORK`] · `y.len()` values. The first error of `f` stops
/// the step and is returned; `y` is then unchanged.
///
/// # Errors
///
/// Whatever `f` returns.
///
/// # Panics
///
/// If `work` is shorter than [`RK4_WORK`] · `y.len()` (a programming error; the panic
/// names the caller's line).
#[track_caller]
pub fn rk4_step<E>(
    f: &mut impl FnMut(f64, &[f64], &mut [f64]) -> Result<(), E>,
    t: f64,
    h: f64,
    y: &mut [f64],
    work: &mut [f64],
) -> Result<(), E> {
    let n = y.len();
    assert!(
        work.len() >= RK4_WORK * n,
        "rk4_step: {} values of work for a state of {n} (needs {})",
        work.len(),
        RK4_WORK * n
    );
    let (k1, rest) = work.split_at_mut(n);
    let (k2, rest) = rest.split_at_mut(n);
    let (k3, rest) = rest.split_at_mut(n);
    let (k4, rest) = rest.split_at_mut(n);
    let stage = &mut rest[..n];
    let half = 0.5 * h;
    f(t, y, k1)?;
    for ((s, &y), &k) in stage.iter_mut().zip(y.iter()).zip(k1.iter()) {
        *s = y + half * k;
    }
    f(t + half, stage, k2)?;
    for ((s, &y), &k) in stage.iter_mut().zip(y.iter()).zip(k2.iter()) {
        *s = y + half * k;
    }
    f(t + half, stage, k3)?;
    for ((s, &y), &k) in stage.iter_mut().zip(y.iter()).zip(k3.iter()) {
        *s = y + h * k;
    }
    f(t + h, stage, k4)?;
    let sixth = h / 6.0;
    for (i, v) in y.iter_mut().enumerate() {
        *v += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates ẏ = −y (and, as the second component, ẏ = cos t) from 0 to 1 s in
    /// `steps` steps of `step`, returning the largest error against e^(−t) and sin t.
    fn error(steps: usize, step: impl Fn(f64, &mut [f64; 2], &mut [f64])) -> f64 {
        let h = 1.0 / steps as f64;
        let mut y = [1.0, 0.0];
        let mut work = [0.0; 2 * RK4_WORK];
        for s in 0..steps {
            step(s as f64 * h, &mut y, &mut work);
        }
        (y[0] - (-1.0f64).exp())
            .abs()
            .max((y[1] - 1.0f64.sin()).abs())
    }

    fn field(t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), ()> {
        dy[0] = -y[0];
        dy[1] = t.cos();
        Ok(())
    }

    fn rk4(steps: usize) -> f64 {
        let h = 1.0 / steps as f64;
        error(steps, |t, y, work| {
            rk4_step(&mut field, t, h, y, work).unwrap();
        })
    }

    /// Global error ∝ h⁴: halving the step divides it by 2⁴ = 16 (within 5 %).
    #[test]
    fn converges_at_fourth_order() {
        let ratio = rk4(20) / rk4(40);
        assert!((ratio / 16.0 - 1.0).abs() < 0.05, "ratio {ratio}");
    }

    /// The twin: a step with a wrong weight (k₂ and k₃ counted once, not twice, and the
    /// sum divided by 4) is only first-order, and the order check rejects it.
    #[test]
    fn the_order_check_rejects_a_wrong_method() {
        let wrong = |steps: usize| {
            let h = 1.0 / steps as f64;
            error(steps, |t, y, _| {
                let mut k = [[0.0; 2]; 4];
                let mut stage = *y;
                for (i, (dt, w)) in [(0.0, 0.0), (0.5, 0.5), (0.5, 0.5), (1.0, 1.0)]
                    .into_iter()
                    .enumerate()
                {
                    if i > 0 {
                        for j in 0..2 {
                            stage[j] = y[j] + w * h * k[i - 1][j];
                        }
                    }
                    field(t + dt * h, &stage, &mut k[i]).unwrap();
                }
                for j in 0..2 {
                    y[j] += h / 4.0 * (k[0][j] + k[1][j] + k[2][j] + k[3][j]);
                }
            })
        };
        let ratio = wrong(20) / wrong(40);
        assert!((ratio / 16.0 - 1.0).abs() > 0.05, "ratio {ratio}");
    }

    /// When ẏ depends on t alone an RK4 step is Simpson's rule, exact for a cubic:
    /// ∫₀^1.5 4t³ dt = 1.5⁴ in three steps.
    #[test]
    fn simpson_exact_for_a_cubic() {
        let mut y = [0.0];
        let mut work = [0.0; RK4_WORK];
        let mut f = |t: f64, _: &[f64], dy: &mut [f64]| -> Result<(), ()> {
            dy[0] = 4.0 * t * t * t;
            Ok(())
        };
        for s in 0..3 {
            rk4_step(&mut f, s as f64 * 0.5, 0.5, &mut y, &mut work).unwrap();
        }
        assert!((y[0] - 1.5f64.powi(4)).abs() < 1e-13, "{}", y[0]);
    }

    #[test]
    fn an_error_of_the_field_stops_the_step_and_leaves_the_state() {
        let mut y = [1.0, 2.0];
        let mut work = [0.0; 2 * RK4_WORK];
        let mut calls = 0;
        let r = rk4_step(
            &mut |_t, _y: &[f64], dy: &mut [f64]| {
                calls += 1;
                dy.fill(1.0);
                if calls == 3 { Err("stage 3") } else { Ok(()) }
            },
            0.0,
            0.1,
            &mut y,
            &mut work,
        );
        assert_eq!(r, Err("stage 3"));
        assert_eq!(y, [1.0, 2.0]);
    }
}
