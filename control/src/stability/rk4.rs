//! The RK4 step a nonlinear or saturated loop can bear: RK4's stability region and the
//! step chosen from the loop's eigenvalues ([`StepChoice`]).
//!
//! [`crate::simulation`] integrates with classical RK4, whose one-step amplification of a
//! linear mode `ẋ = λx` is `R(hλ)`, `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`. The mode is
//! integrated stably when `|R(hλ)| ≤ 1`: on the negative real axis up to
//! `h|λ| = 2.7853` ([`RK4_REAL_BOUNDARY`], the real root of `z³ + 4z² + 12z + 24 = 0`), on the
//! imaginary axis up to `2√2`, and in between along the boundary of RK4's stability region,
//! found per eigenvalue by bisection on `h` ([`rk4_stable_step`]).
//!
//! The computed-torque loops of Bryson's cheap-control weights are stiff: their slowest
//! poles sit at −1 rad/s and their fastest at 10³ to 10⁵ rad/s (the VCUUV: −6604 rad/s; with
//! its depth profile scaled by 0.385: −18191 rad/s, where a fixed 0.25 ms step gives
//! `h|λ| = 4.5` and a numerical blow-up). [`StepChoice::choose`] therefore takes the grid step
//! `h₀` (the simulation's switching instants are multiples of it) and divides it into the
//! fewest equal parts `h = h₀/k` that put every eigenvalue `λ` of the loop being integrated
//! within [`STEP_MARGIN`] of its RK4 boundary: `h ≤ h_max(λ)/2`. Dividing the grid keeps
//! every record instant, noise sample, digital-controller sample and disturbance onset on a
//! step boundary; and the loop's eigenvalues are known before the run, so the choice costs a
//! few small eigenvalue problems, not a trial run.
//!
//! **Why one half.** On the real axis it puts the fastest pole at `h|λ| ≤ 1.39`, where one RK4
//! step multiplies the mode by `R(−1.39) = 0.284` against the exact `e^{−1.39} = 0.249`: the
//! fastest mode is damped nearly as hard as in the exact solution, and the factor 2 in `|λ|`
//! covers what the linearization at rest does not see (the nonlinear plant's `H(q)` along the
//! motion, switches between saturated and free joints within a step). A larger fraction fails
//! the accuracy test below: the sensor noise is piecewise constant, every jump excites the
//! fast modes, and at 0.6 (`h|λ| = 1.65`, a fixed 0.25 ms step on the VCUUV) the
//! mean velocity error of the nonlinear plant under the thesis's increased noise changes by
//! 2.5 % when the step is halved, against 0.09 % at one half. The VCUUV's nonlinear and
//! saturated runs now take 0.125 ms steps.
//!
//! **Accuracy.** RK4 is fourth order for the slow, physical modes, which carry the tracking
//! errors (`h|λ| ≤ 10⁻³` for the −1 rad/s poles). The fast modes are not resolved in time
//! but they are damped and reproduce their quasi-static response to the slowly varying
//! feedforward exactly (RK4 preserves the equilibrium of a linear mode under constant
//! forcing). The consequence is tested: halving the chosen step changes every tracking metric
//! by less than 1 %, also for the stiff 0.385 case (`control::simulation` tests; over every
//! scenario on both plants the largest change measured is 0.16 %, the peak velocity error of
//! the 0.385 case's nonlinear plant under increased noise).
//!
//! **Cost.** The number of RK4 steps grows with the fastest pole: 40 000 per 5 s for the
//! VCUUV (−6604 rad/s), 80 000 at depth × 0.385 (−18191 rad/s), 120 000 at depth × 0.1
//! (−29532 rad/s). The saturation clamp and the nonlinear plant change the loop's Jacobian
//! within every gait cycle, which one exact exponential cannot follow; an implicit
//! (L-stable) method would need a Jacobian and a solve per step. Explicit RK4 at a step chosen
//! from the eigenvalues keeps these runs simple to check; the linear loops, which are most of
//! the scenarios and what a Monte-Carlo sweep of model error and noise runs, cost 20 000 exact
//! steps per 5 s whatever the stiffness.

use nalgebra::Complex;

use super::format::{complex, duration};

/// `h|λ|` at which RK4's stability region meets the negative real axis: the real root of
/// `z³ + 4z² + 12z + 24 = 0` (where `R(z) = 1` again), −2.785293563405282.
pub const RK4_REAL_BOUNDARY: f64 = 2.785_293_563_405_282;

/// Fraction of each eigenvalue's RK4 stability boundary that an automatically chosen step may
/// reach (see the module docs for why one half).
pub const STEP_MARGIN: f64 = 0.5;

/// Largest `h|λ|` searched for a stability boundary: RK4's region lies inside `|z| < 3`.
const SEARCH_EXTENT: f64 = 3.2;

/// Scan resolution in `h|λ|` before bisection.
const SEARCH_STRIDE: f64 = 5e-3;

/// `|R(z)|` above 1 by more than this counts as growth (round-off in `R` near `|z| → 0`).
const GROWTH_TOLERANCE: f64 = 1e-12;

/// How the simulation's integration step is set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepRule {
    /// Exactly the configured step (a `--step` on the command line).
    Fixed,
    /// The configured step divided into the fewest equal parts that put every eigenvalue of
    /// the integrated loop within [`STEP_MARGIN`] of RK4's stability boundary
    /// ([`StepChoice::choose`]).
    Stable,
}

/// How a run's steps are integrated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Classical RK4 ([`StepChoice::choose`] sets its step).
    Rk4,
    /// The exact solution of a linear loop over each step ([`ExponentialStep`](super::ExponentialStep)), used when the
    /// loop is linear (linear plant, continuous controller, no saturation): stable at any step.
    Exponential,
}

/// RK4's stability function `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24` (dimensionless `z = hλ`).
pub fn rk4_stability_function(z: Complex<f64>) -> Complex<f64> {
    let one = Complex::new(1.0, 0.0);
    one + z * (one + z * (one / 2.0 + z * (one / 6.0 + z / 24.0)))
}

/// `|R(z)|`: the factor by which one RK4 step multiplies a linear mode with `hλ = z`.
pub fn rk4_amplification(z: Complex<f64>) -> f64 {
    rk4_stability_function(z).norm()
}

/// The largest step `h` (s) for which RK4 integrates the mode `λ` (rad/s) stably, i.e.
/// `|R(sλ)| ≤ 1` for every `s ∈ (0, h]`: `RK4_REAL_BOUNDARY/|λ|` on the negative real axis,
/// `2√2/|λ|` on the imaginary axis, the boundary of the region found by bisection in between.
/// `Some(∞)` for `λ = 0`; `None` for `Re λ > 0`, a growing mode that no step should damp.
pub fn rk4_stable_step(lambda: Complex<f64>) -> Option<f64> {
    let size = lambda.norm();
    if lambda.re > 0.0 {
        return None;
    }
    if size == 0.0 {
        return Some(f64::INFINITY);
    }
    let direction = lambda / size;
    let grows = |t: f64| rk4_amplification(direction * t) > 1.0 + GROWTH_TOLERANCE;
    let mut stable = 0.0;
    let mut t = SEARCH_STRIDE;
    while t <= SEARCH_EXTENT {
        if grows(t) {
            let mut unstable = t;
            for _ in 0..60 {
                let mid = 0.5 * (stable + unstable);
                if grows(mid) {
                    unstable = mid;
                } else {
                    stable = mid;
                }
            }
            return Some(stable / size);
        }
        stable = t;
        t += SEARCH_STRIDE;
    }
    // RK4's region is bounded by |z| < 3; reaching here means round-off kept |R| at 1.
    Some(SEARCH_EXTENT / size)
}

/// The integration step of one run and why it was chosen.
#[derive(Debug, Clone, PartialEq)]
pub struct StepChoice {
    /// The step used, s.
    pub step: f64,
    /// The grid step `h₀` it divides, s (the configured step).
    pub grid: f64,
    /// `grid / step` (1 for a fixed step).
    pub divisions: usize,
    /// How it was set.
    pub rule: StepRule,
    /// The decaying eigenvalue with the smallest RK4 stability boundary, rad/s (`None` when
    /// the loop has no decaying eigenvalue).
    pub limiting: Option<Complex<f64>>,
    /// RK4's stability boundary for `limiting`, s ([`rk4_stable_step`]; ∞ without one).
    pub stable_step: f64,
    /// The integrator.
    pub method: Integrator,
}

impl StepChoice {
    /// The step for a loop with eigenvalues `eigenvalues` (rad/s) on the grid `grid` (s):
    /// `grid` itself for [`StepRule::Fixed`]; for [`StepRule::Stable`] `grid/k` with the
    /// smallest whole `k` such that `grid/k ≤ STEP_MARGIN · rk4_stable_step(λ)` for every
    /// decaying `λ`. Growing eigenvalues (`Re λ > 0`) do not constrain the step: they are
    /// physical and reported as such if the run diverges.
    pub fn choose(grid: f64, rule: StepRule, eigenvalues: &[Complex<f64>]) -> Self {
        let (limiting, stable_step) = eigenvalues
            .iter()
            .filter_map(|&l| rk4_stable_step(l).map(|h| (l, h)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or((None, f64::INFINITY), |(l, h)| (Some(l), h));
        let divisions = match rule {
            StepRule::Fixed => 1,
            StepRule::Stable => {
                let allowed = STEP_MARGIN * stable_step;
                if grid <= allowed {
                    1
                } else {
                    let k = (grid / allowed).ceil();
                    // Guard the ceiling against round-off just above a whole number.
                    let k = if grid / (k - 1.0) <= allowed {
                        k - 1.0
                    } else {
                        k
                    };
                    k.max(1.0) as usize
                }
            }
        };
        Self {
            step: grid / divisions as f64,
            grid,
            divisions,
            rule,
            limiting,
            stable_step,
            method: Integrator::Rk4,
        }
    }

    /// The same run integrated by [`ExponentialStep`](super::ExponentialStep) at the grid step instead (a linear loop:
    /// stable at any step); `limiting` and `stable_step` still say what RK4 would need.
    pub fn exponential(self) -> Self {
        Self {
            step: self.grid,
            divisions: 1,
            method: Integrator::Exponential,
            ..self
        }
    }

    /// Whether every decaying eigenvalue is integrated stably at this step (always, for the
    /// exact exponential step).
    pub fn within_region(&self) -> bool {
        self.method == Integrator::Exponential || self.step <= self.stable_step
    }

    /// `h|λ|` of the limiting eigenvalue (0 without one).
    pub fn h_lambda(&self) -> f64 {
        self.limiting.map_or(0.0, |l| self.step * l.norm())
    }

    /// One sentence saying which step was used and why (SI, with µs/ms for readability).
    pub fn reason(&self) -> String {
        let pole = match self.limiting {
            Some(l) => format!(
                "limiting closed-loop pole {} rad/s: h·|λ| = {:.2}, RK4 stable up to h = {}",
                complex(l),
                self.h_lambda(),
                duration(self.stable_step)
            ),
            None => "no decaying pole limits it".into(),
        };
        if self.method == Integrator::Exponential {
            return format!(
                "{}, {}, integrated exactly: the loop is linear (linear plant, continuous \
                 controller, no saturation), so each step applies its matrix exponential with \
                 the forcing interpolated quadratically, stable at any step (RK4 would need {} \
                 for {})",
                duration(self.step),
                match self.rule {
                    StepRule::Stable => "the grid step",
                    StepRule::Fixed => "as given",
                },
                duration(STEP_MARGIN * self.stable_step),
                match self.limiting {
                    Some(l) => format!("the pole {} rad/s", complex(l)),
                    None => "its poles".into(),
                }
            );
        }
        match (self.rule, self.divisions) {
            (StepRule::Fixed, _) if self.within_region() => {
                format!("{} as given ({pole})", duration(self.step))
            }
            (StepRule::Fixed, _) => format!(
                "{} as given, BEYOND RK4's stability region ({pole}): expect a numerical \
                 divergence",
                duration(self.step)
            ),
            (StepRule::Stable, 1) => format!(
                "{}, the grid step: it keeps every pole's h·|λ| within {STEP_MARGIN} × RK4's \
                 stability boundary ({pole})",
                duration(self.step)
            ),
            (StepRule::Stable, k) => format!(
                "{} = {}/{k}, the fewest equal divisions of the grid step that keep every \
                 pole's h·|λ| within {STEP_MARGIN} × RK4's stability boundary ({pole})",
                duration(self.step),
                duration(self.grid)
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_real_boundary_is_where_r_returns_to_one() {
        // R(z) − 1 = z (1 + z/2 + z²/6 + z³/24): the cubic's real root. Independent value:
        // −2.78529356340528162352975918977 (mpmath findroot, 30 digits).
        let z = Complex::new(-RK4_REAL_BOUNDARY, 0.0);
        assert!((rk4_stability_function(z).re - 1.0).abs() < 1e-14);
        let b = -RK4_REAL_BOUNDARY;
        assert!((b * b * b + 4.0 * b * b + 12.0 * b + 24.0).abs() < 1e-13);
        // The bisection finds it for any negative real λ, to the bisection's resolution.
        for lambda in [-1.0, -6604.4, -18191.4] {
            let h = rk4_stable_step(Complex::new(lambda, 0.0)).unwrap();
            assert!(
                (h * -lambda / RK4_REAL_BOUNDARY - 1.0).abs() < 1e-12,
                "{lambda}: {h}"
            );
        }
    }

    #[test]
    fn the_imaginary_boundary_is_two_root_two() {
        // |R(iy)|² = 1 − y⁶/72 + y⁸/576 (expand R(iy)): equal to 1 at y² = 8.
        let y: f64 = 8f64.sqrt();
        assert!((rk4_amplification(Complex::new(0.0, y)) - 1.0).abs() < 1e-14);
        let h = rk4_stable_step(Complex::new(0.0, 100.0)).unwrap();
        // The boundary touches the axis there: tolerance of the |R| ≤ 1 + 1e-12 test, which
        // near y = 2√2 moves the root by ≈ 1e-12 / |d|R|/dy| ≈ 1e-12 / 0.7.
        assert!((h * 100.0 - y).abs() < 1e-9, "{}", h * 100.0);
    }

    #[test]
    fn complex_boundaries_lie_on_the_unit_level_set() {
        for angle in [100.0f64, 120.0, 135.0, 150.0, 170.0] {
            let lambda = Complex::from_polar(1000.0, angle.to_radians());
            let h = rk4_stable_step(lambda).unwrap();
            // |R| = 1 at the boundary, below just inside, above just outside.
            let at = rk4_amplification(lambda * h);
            assert!((at - 1.0).abs() < 1e-9, "{angle}°: {at}");
            assert!(rk4_amplification(lambda * h * 0.999) < 1.0);
            assert!(rk4_amplification(lambda * h * 1.001) > 1.0);
            // And the region is inside |z| < 3.
            assert!(h * 1000.0 < 3.0);
        }
        assert_eq!(rk4_stable_step(Complex::new(1.0, 5.0)), None);
        assert_eq!(rk4_stable_step(Complex::new(0.0, 0.0)), Some(f64::INFINITY));
    }

    #[test]
    fn the_grid_is_divided_just_enough() {
        // VCUUV: −6604 rad/s needs h ≤ 0.5 · 2.785 / 6604 = 210.9 µs: 0.25 ms / 2.
        let vcuuv = [Complex::new(-1.0, 0.0), Complex::new(-6604.4, 0.0)];
        let c = StepChoice::choose(2.5e-4, StepRule::Stable, &vcuuv);
        assert_eq!((c.divisions, c.step), (2, 1.25e-4));
        assert!(c.within_region());
        // A slow loop keeps the grid step.
        let slow = [Complex::new(-1.0, 0.0), Complex::new(-2075.6, 0.0)];
        assert_eq!(
            StepChoice::choose(2.5e-4, StepRule::Stable, &slow).divisions,
            1
        );
        // Depth × 0.385: −18191 rad/s needs h ≤ 0.5 · 2.785 / 18191 = 76.6 µs: 0.25 ms / 4.
        let stiff = [Complex::new(-18191.4, 0.0), Complex::new(-4960.6, 0.0)];
        let c = StepChoice::choose(2.5e-4, StepRule::Stable, &stiff);
        assert_eq!(c.divisions, 4);
        assert!(c.step * 18191.4 <= STEP_MARGIN * RK4_REAL_BOUNDARY);
        assert!(c.grid / 3.0 * 18191.4 > STEP_MARGIN * RK4_REAL_BOUNDARY);
        assert_eq!(c.limiting, Some(Complex::new(-18191.4, 0.0)));
        // A fixed step is kept and judged.
        let c = StepChoice::choose(1e-3, StepRule::Fixed, &vcuuv);
        assert_eq!((c.divisions, c.step), (1, 1e-3));
        assert!(!c.within_region());
        assert!(c.reason().contains("BEYOND"), "{}", c.reason());
        // Growing modes do not constrain the step.
        let c = StepChoice::choose(2.5e-4, StepRule::Stable, &[Complex::new(5e4, 0.0)]);
        assert_eq!(c.divisions, 1);
        assert_eq!(c.limiting, None);
    }
}
