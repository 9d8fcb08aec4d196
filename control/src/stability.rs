//! Stability of the simulated closed loop and of its numerical integration: the exact step of
//! a linear loop, the RK4 step a nonlinear or saturated loop can bear, the eigenvalues that
//! decide it, and why a run diverged.
//!
//! # Linear loops: exact steps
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
//!
//! # Other loops: the RK4 step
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
//! its depth profile scaled by 0.385: −18191 rad/s, where the former fixed 0.25 ms step gave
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
//! fast modes, and at 0.6 (`h|λ| = 1.65`, the former fixed 0.25 ms step on the VCUUV) the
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
//!
//! # Why a run diverged
//!
//! [`Divergence`] tells a physical divergence (the closed loop is unstable, the sampled loop
//! is unstable, saturation lost control of an unstable plant, the nonlinear loop left its
//! region of attraction) from a numerical one (the step lies beyond RK4's stability region),
//! each with what to do about it. A numerical failure is never reported as the closed loop
//! diverging.
//!
//! # Realism
//!
//! [`sampled_loop_eigenvalues`] gives the eigenvalues of the digital controller's loop (zero-
//! order hold, velocity by backward difference) and [`lagged_loop_eigenvalues`] those of the
//! continuous loop with a first-order lag of each actuator's bandwidth in front of every
//! joint: the two ways in which poles far beyond the hardware's speed show up.

use nalgebra::{Complex, DMatrix};

use crate::spectrum;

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
    /// The exact solution of a linear loop over each step ([`ExponentialStep`]), used when the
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

    /// The same run integrated by [`ExponentialStep`] at the grid step instead (a linear loop:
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

/// `a ± bj` with adaptive precision, for messages.
pub fn complex(c: Complex<f64>) -> String {
    let num = |v: f64| {
        let a = v.abs();
        if a >= 100.0 {
            format!("{v:.0}")
        } else if a >= 1.0 {
            format!("{v:.2}")
        } else {
            format!("{v:.3}")
        }
    };
    if c.im == 0.0 {
        num(c.re)
    } else {
        format!(
            "{} {} {}j",
            num(c.re),
            if c.im < 0.0 { "−" } else { "+" },
            num(c.im.abs())
        )
    }
}

/// A duration in s, ms or µs with four significant digits (`421.8 µs`, `0.25 ms` is
/// `250.0 µs`, `1.000 ms`).
pub fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "∞".into();
    }
    let (value, unit) = if seconds >= 1.0 {
        (seconds, "s")
    } else if seconds >= 1e-3 {
        (seconds * 1e3, "ms")
    } else {
        (seconds * 1e6, "µs")
    };
    let decimals = if value >= 100.0 {
        1
    } else if value >= 10.0 {
        2
    } else {
        3
    };
    format!("{value:.decimals$} {unit}")
}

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
/// of that radius (by the bisection of [`rk4_stable_step`] over directions in steps of 0.05°).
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

/// A sampled loop's stability at one rate ([`sampled_loop_eigenvalues`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledLoop {
    /// Sample rate, Hz.
    pub rate: f64,
    /// Its eigenvalue of largest modulus (dimensionless).
    pub eigenvalue: Complex<f64>,
    /// `|eigenvalue|`: the loop is stable when it is below 1.
    pub radius: f64,
    /// The continuous closed-loop poles (rad/s, upper half-plane) beyond `π·rate`.
    pub beyond_nyquist: Vec<Complex<f64>>,
    /// Lowest rate (Hz) at which the sampled loop is stable ([`lowest_stable_rate`]).
    pub stable_from: Option<f64>,
}

impl SampledLoop {
    /// The loop `u = −Kx` of `ẋ = Ax + Bu` sampled at `rate` Hz, with the continuous
    /// closed-loop poles `poles` (rad/s) for the Nyquist comparison. `None` if an eigenvalue
    /// iteration fails.
    pub fn assess(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        poles: &[Complex<f64>],
        rate: f64,
    ) -> Option<Self> {
        let z = sampled_loop_eigenvalues(a, b, k, rate)?;
        let (eigenvalue, radius) = spectral_radius(&z)?;
        let nyquist = std::f64::consts::PI * rate;
        let mut beyond_nyquist: Vec<Complex<f64>> = poles
            .iter()
            .filter(|l| l.norm() > nyquist && l.im >= 0.0)
            .copied()
            .collect();
        beyond_nyquist.sort_by(|x, y| y.re.total_cmp(&x.re));
        Some(Self {
            rate,
            eigenvalue,
            radius,
            beyond_nyquist,
            stable_from: lowest_stable_rate(a, b, k, rate),
        })
    }

    /// Whether the sampled loop is stable.
    pub fn is_stable(&self) -> bool {
        self.radius < 1.0
    }
}

/// How a design compares with the hardware that must run it: the closed loop's bandwidth
/// against the actuators' (when the vehicle states them) and against a digital controller's
/// sample rate. Bryson's cheap-control weights put poles at 10³–10⁴ rad/s, far beyond any
/// servovalve or servo motor; the same poles lie beyond a 100 Hz controller's Nyquist
/// frequency, which is why its sampled loop is unstable.
#[derive(Debug, Clone, PartialEq)]
pub struct Realism {
    /// The fastest closed-loop pole, rad/s.
    pub fastest: Complex<f64>,
    /// `|fastest|`: the design's closed-loop bandwidth, rad/s.
    pub closed_loop_bandwidth: f64,
    /// Each actuator's bandwidth `2π f`, rad/s, if stated.
    pub actuator_bandwidth: Option<Vec<f64>>,
    /// Eigenvalues of the loop with a first-order lag of each actuator's bandwidth
    /// ([`lagged_loop_eigenvalues`]), rad/s, if bandwidths are stated.
    pub lagged: Option<Vec<Complex<f64>>>,
    /// The loop sampled by a digital controller.
    pub digital: SampledLoop,
}

impl Realism {
    /// Assesses the design `u = −Kx` of `ẋ = Ax + Bu` with closed-loop poles `poles`
    /// (rad/s), actuator bandwidths `bandwidth_hz` (Hz, one per joint) if stated, and a
    /// digital controller at `rate` Hz. `None` if an eigenvalue iteration fails or there are
    /// no poles.
    pub fn assess(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        k: &DMatrix<f64>,
        poles: &[Complex<f64>],
        bandwidth_hz: Option<&[f64]>,
        rate: f64,
    ) -> Option<Self> {
        let fastest = poles
            .iter()
            .copied()
            .max_by(|x, y| x.norm().total_cmp(&y.norm()).then(x.im.total_cmp(&y.im)))?;
        let actuator_bandwidth: Option<Vec<f64>> =
            bandwidth_hz.map(|hz| hz.iter().map(|f| 2.0 * std::f64::consts::PI * f).collect());
        let lagged = match &actuator_bandwidth {
            Some(w) => Some(lagged_loop_eigenvalues(a, b, k, w)?),
            None => None,
        };
        Some(Self {
            fastest,
            closed_loop_bandwidth: fastest.norm(),
            actuator_bandwidth,
            lagged,
            digital: SampledLoop::assess(a, b, k, poles, rate)?,
        })
    }

    /// The slowest actuator: `(0-based joint, bandwidth in rad/s)`, if stated.
    pub fn slowest_actuator(&self) -> Option<(usize, f64)> {
        self.actuator_bandwidth.as_ref().and_then(|w| {
            w.iter()
                .copied()
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(&y.1))
        })
    }

    /// Whether the loop with the actuators' lags is stable (`None` without bandwidths).
    pub fn lagged_stable(&self) -> Option<bool> {
        self.lagged
            .as_ref()
            .map(|l| rightmost(l).is_none_or(|r| r.re < 0.0))
    }

    /// Whether the actuators can follow the design: its fastest pole within the slowest
    /// actuator's bandwidth and the lagged loop stable (`None` without bandwidths).
    pub fn followable(&self) -> Option<bool> {
        let (_, slowest) = self.slowest_actuator()?;
        Some(self.closed_loop_bandwidth <= slowest && self.lagged_stable() == Some(true))
    }

    /// The assessment in sentences (rad/s and Hz), for `fishdyn lqr` and the report.
    pub fn findings(&self) -> Vec<String> {
        let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
        let mut out = vec![format!(
            "Closed-loop bandwidth: the fastest pole is {} rad/s, |λ| = {:.0} rad/s ({:.0} Hz).",
            complex(self.fastest),
            self.closed_loop_bandwidth,
            hz(self.closed_loop_bandwidth)
        )];
        match (self.slowest_actuator(), &self.lagged) {
            (Some((joint, slowest)), Some(lagged)) => {
                let lag = match rightmost(lagged) {
                    Some(r) if r.re >= 0.0 => format!(
                        "with a first-order lag of each actuator's bandwidth in the loop it is \
                         UNSTABLE (eigenvalue {} rad/s)",
                        complex(r)
                    ),
                    Some(r) => format!(
                        "with a first-order lag of each actuator's bandwidth in the loop it \
                         stays stable (rightmost eigenvalue {} rad/s)",
                        complex(r)
                    ),
                    None => String::new(),
                };
                if self.closed_loop_bandwidth > slowest {
                    out.push(format!(
                        "The actuators CANNOT follow this design: it is {:.0}× faster than the \
                         slowest actuator (joint {}, {:.1} rad/s = {} Hz), and {lag}. Slower \
                         poles (larger Bryson error bounds, or a bandwidth-limited design) are \
                         needed.",
                        self.closed_loop_bandwidth / slowest,
                        joint + 1,
                        slowest,
                        trim(hz(slowest))
                    ));
                } else {
                    out.push(format!(
                        "The actuators can follow it: the slowest (joint {}, {:.1} rad/s = {} \
                         Hz) is faster than the fastest pole, and {lag}.",
                        joint + 1,
                        slowest,
                        trim(hz(slowest))
                    ));
                }
            }
            _ => out.push(
                "No actuator bandwidth is stated ([actuators] bandwidth_hz), so whether the \
                 hardware can follow the design is not judged."
                    .into(),
            ),
        }
        let d = &self.digital;
        let nyquist = std::f64::consts::PI * d.rate;
        let poles = d
            .beyond_nyquist
            .iter()
            .map(|p| complex(*p))
            .collect::<Vec<_>>()
            .join(", ");
        out.push(if d.is_stable() {
            format!(
                "A {} Hz digital controller (zero-order hold, differenced velocity) keeps the \
                 loop stable: its sampled loop has |z| = {:.3} < 1{}.",
                trim(d.rate),
                d.radius,
                if poles.is_empty() {
                    String::new()
                } else {
                    format!(
                        ", although the poles {poles} rad/s lie beyond its Nyquist frequency \
                         {nyquist:.0} rad/s"
                    )
                }
            )
        } else {
            format!(
                "The same fast poles are why a {} Hz digital controller fails: {} lie beyond \
                 its Nyquist frequency π·{} = {nyquist:.0} rad/s, and its sampled loop \
                 (zero-order hold, differenced velocity) has the eigenvalue z = {} with \
                 |z| = {:.3} > 1: unstable{}.",
                trim(d.rate),
                if poles.is_empty() {
                    "none of them".to_owned()
                } else {
                    format!("the poles {poles} rad/s")
                },
                trim(d.rate),
                complex(d.eigenvalue),
                d.radius,
                match d.stable_from {
                    Some(r) => format!("; it becomes stable from about {r:.0} Hz"),
                    None => String::new(),
                }
            )
        });
        out
    }
}

/// `v` with at most two decimals and no trailing zeros.
fn trim(v: f64) -> String {
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Why a simulation's state ran away: physical (a property of the closed loop) or numerical
/// (a property of the integration), with what to do about it. Displayed as one sentence that
/// starts with which kind it is.
#[derive(Debug, Clone, PartialEq)]
pub enum Divergence {
    /// Physical: the loop being integrated, linearized at rest, has a growing eigenvalue.
    Unstable {
        /// The eigenvalue with the largest real part, rad/s.
        eigenvalue: Complex<f64>,
        /// Whether the controller's model differs from the plant (a model-error study).
        model_error: bool,
    },
    /// Physical: the sampled loop of the digital controller has `|z| > 1`.
    SampledUnstable {
        /// Its eigenvalue of largest modulus (dimensionless).
        eigenvalue: Complex<f64>,
        /// Sample rate, Hz.
        rate: f64,
        /// The continuous-time poles (rad/s) beyond the Nyquist frequency `π·rate`.
        beyond_nyquist: Vec<Complex<f64>>,
        /// Lowest rate (Hz) at which the sampled loop is stable, if any up to 10⁷ Hz.
        stable_from: Option<f64>,
    },
    /// Physical: the actuators were clamped at their limits and the uncontrolled plant is
    /// unstable, so saturation lost control.
    SaturationLostControl {
        /// Per joint, the fraction of the steps before the divergence at which it was clamped.
        clamped: Vec<f64>,
        /// The open-loop plant's growing eigenvalue, rad/s.
        open_loop: Complex<f64>,
    },
    /// Physical: the nonlinear closed loop ran away at this step and at a quarter of it
    /// alike, although its linearization at rest is stable.
    Nonlinear {
        /// The finer step that confirmed it, s.
        confirmed_at: f64,
    },
    /// Numerical: the step puts a decaying closed-loop pole outside RK4's stability region.
    StepBeyondRegion {
        /// The step, s.
        step: f64,
        /// The pole, rad/s.
        eigenvalue: Complex<f64>,
        /// `|R(hλ)|` of that pole at this step (> 1).
        amplification: f64,
        /// RK4's stability boundary for that pole, s.
        stable_step: f64,
    },
    /// Numerical, found by experiment: the same run at a quarter of the step completed.
    StepTooCoarse {
        /// The step that diverged, s.
        step: f64,
        /// The finer step that completed, s.
        finer: f64,
    },
}

impl Divergence {
    /// Whether the closed loop itself diverged (not its numerical integration).
    pub fn is_physical(&self) -> bool {
        !matches!(
            self,
            Divergence::StepBeyondRegion { .. } | Divergence::StepTooCoarse { .. }
        )
    }
}

impl std::fmt::Display for Divergence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = |values: &[Complex<f64>]| {
            values
                .iter()
                .map(|v| complex(*v))
                .collect::<Vec<_>>()
                .join(", ")
        };
        match self {
            Divergence::Unstable {
                eigenvalue,
                model_error,
            } => write!(
                f,
                "physical: the closed loop is unstable, its linearization has the eigenvalue \
                 {} rad/s{}; redesign the gains (slower poles, a better controller model)",
                complex(*eigenvalue),
                if *model_error {
                    " (the gains were designed on a model that differs from the plant)"
                } else {
                    ""
                }
            ),
            Divergence::SampledUnstable {
                eigenvalue,
                rate,
                beyond_nyquist,
                stable_from,
            } => {
                let s = eigenvalue.ln() * *rate;
                write!(
                    f,
                    "physical: the {rate} Hz sampled loop is unstable, its eigenvalue z = {} \
                     has |z| = {:.3} > 1 (equivalent continuous pole {} rad/s)",
                    complex(*eigenvalue),
                    eigenvalue.norm(),
                    complex(s)
                )?;
                if !beyond_nyquist.is_empty() {
                    write!(
                        f,
                        ", because the closed-loop poles {} rad/s lie beyond its Nyquist \
                         frequency π·{rate} = {:.0} rad/s",
                        list(beyond_nyquist),
                        std::f64::consts::PI * rate
                    )?;
                }
                match stable_from {
                    Some(r) => write!(
                        f,
                        "; sample at {r:.0} Hz or faster, or design gains whose poles are \
                         well inside the Nyquist frequency"
                    ),
                    None => write!(
                        f,
                        "; design gains whose poles are well inside the Nyquist frequency"
                    ),
                }
            }
            Divergence::SaturationLostControl { clamped, open_loop } => {
                let joints: Vec<String> = clamped
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| **c > 0.0)
                    .map(|(i, c)| format!("{} ({:.0} %)", i + 1, 100.0 * c))
                    .collect();
                write!(
                    f,
                    "physical: saturation lost control, the torques of joints {} were clamped \
                     at ±u_max (share of the steps before the divergence) and the \
                     uncontrolled plant is unstable (eigenvalue {} rad/s), so the clamped \
                     actuators could not hold it; raise the torque limits, or ask for less \
                     (a slower or smaller gait)",
                    joints.join(", "),
                    complex(*open_loop)
                )
            }
            Divergence::Nonlinear { confirmed_at } => write!(
                f,
                "physical: the nonlinear closed loop runs away at this step and at a quarter \
                 of it ({}) alike, although its linearization at rest is stable, so the motion \
                 takes it out of its region of attraction; ask for a smaller or slower gait, \
                 or redesign the gains",
                duration(*confirmed_at)
            ),
            Divergence::StepBeyondRegion {
                step,
                eigenvalue,
                amplification,
                stable_step,
            } => write!(
                f,
                "numerical, not the closed loop: the step {} puts h·λ = {} outside RK4's \
                 stability region (|R(hλ)| = {:.3} > 1) for the stable closed-loop pole \
                 λ = {} rad/s; use a step of at most {} (RK4's boundary for that pole), or \
                 let the simulator choose it",
                duration(*step),
                complex(*eigenvalue * *step),
                amplification,
                complex(*eigenvalue),
                duration(*stable_step)
            ),
            Divergence::StepTooCoarse { step, finer } => write!(
                f,
                "numerical, not the closed loop: at the step {} the run runs away, at {} the \
                 same run completes; use a step of at most {}, or let the simulator choose it",
                duration(*step),
                duration(*finer),
                duration(*finer)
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

    #[test]
    fn realism_flags_a_design_faster_than_its_actuators() {
        // q̈ = u, K = [1e4, 200]: s² + 200 s + 1e4 = (s + 100)², a double pole at −100 rad/s.
        // An actuator of 5 Hz (31.4 rad/s) cannot follow it, and by Routh (stable iff
        // ω k_d > k_p; 31.4 · 200 = 6283 < 1e4) the lagged loop is unstable; at 1 kHz
        // (6283 rad/s) it can, and the lagged loop is stable.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let k = DMatrix::from_row_slice(1, 2, &[1e4, 200.0]);
        let poles = crate::spectrum::eigenvalues(&(&a - &b * &k)).unwrap();
        let slow = Realism::assess(&a, &b, &k, &poles, Some(&[5.0]), 100.0).unwrap();
        assert!((slow.closed_loop_bandwidth - 100.0).abs() < 1e-3);
        assert_eq!(slow.followable(), Some(false));
        assert_eq!(slow.lagged_stable(), Some(false));
        assert!(
            slow.findings()[1].contains("CANNOT follow"),
            "{:?}",
            slow.findings()
        );
        let fast = Realism::assess(&a, &b, &k, &poles, Some(&[1000.0]), 100.0).unwrap();
        assert_eq!(fast.followable(), Some(true));
        let none = Realism::assess(&a, &b, &k, &poles, None, 100.0).unwrap();
        assert_eq!(none.followable(), None);
        assert!(none.findings()[1].contains("No actuator bandwidth"));
        // 100 rad/s inside the 314 rad/s Nyquist of 100 Hz: nothing beyond it.
        assert!(none.digital.beyond_nyquist.is_empty());
    }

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

    #[test]
    fn messages_say_which_kind() {
        let numerical = Divergence::StepBeyondRegion {
            step: 1e-3,
            eigenvalue: Complex::new(-6604.0, 0.0),
            amplification: rk4_amplification(Complex::new(-6.604, 0.0)),
            stable_step: RK4_REAL_BOUNDARY / 6604.0,
        };
        assert!(!numerical.is_physical());
        let text = numerical.to_string();
        assert!(text.starts_with("numerical, not the closed loop"), "{text}");
        assert!(text.contains("421.8 µs"), "{text}");
        assert_eq!(duration(2.5e-4), "250.0 µs");
        assert_eq!(duration(1e-3), "1.000 ms");
        let physical = Divergence::SaturationLostControl {
            clamped: vec![0.5, 0.0, 0.93],
            open_loop: Complex::new(3.21, 0.0),
        };
        assert!(physical.is_physical());
        let text = physical.to_string();
        assert!(
            text.starts_with("physical: saturation lost control"),
            "{text}"
        );
        assert!(text.contains("joints 1 (50 %), 3 (93 %)"), "{text}");
    }
}
