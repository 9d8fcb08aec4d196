//! The physically consistent standard parameters nearest a prior that reproduce fitted
//! base parameters exactly (docs/model.md §12.9).
//!
//! Every π with K π = β is π = π_p + N z: π_p one solution ([`crate::fitted::standard_parameters`]),
//! N a basis of the null space of K (K is the identity on the leading columns, so one basis
//! vector per other column c: e_c − Σ_b K_bc e_lead(b)). Among them this picks the z that
//! minimizes ½ Σ_p ((π_p − π₀_p)/s_p)², the squared distance to the prior π₀ relative to each
//! parameter's prior size s_p = max(|π₀_p|, 10⁻⁶ max_q |π₀_q|), subject to
//!
//! * per link, the planar pseudo-inertia condition P_k = [[J_k, h_k], [h_k, m_k]] ≻ 0 (m the
//!   mass, h the first moment about the joint along the link, J the inertia about the joint):
//!   m_k > 0 and J_k m_k − h_k² > 0, i.e. a positive centroidal inertia J − h²/m;
//! * every other parameter whose prior is positive (the added-mass moments) stays > 0.
//!
//! **The planar pseudo-inertia condition.** A body with a density ρ ≥ 0 over the plane
//! (the projection along the joint axis) has the pseudo-inertia (Wensing, Kim and Slotine
//! 2017) Π = ∫ [x, y, 1]ᵀ[x, y, 1] ρ dA = [[Σ, h], [hᵀ, m]] ⪰ 0, with Σ the 2 × 2 second
//! moments and h = (h_x, h_y) the first moments. Planar dynamics see only m, h and
//! J = tr Σ. A Π ⪰ 0 with these exists if and only if m > 0 and J m − |h|² ≥ 0: necessity by
//! the Schur complement Σ − h hᵀ/m ⪰ 0 and its trace; sufficiency by Σ = h hᵀ/m +
//! ½(J − |h|²/m) I. Strictly (a body that is not a point or a line): m > 0 and
//! J m − |h|² > 0, which is the 2 × 2 matrix [[J, |h|], [|h|, m]] ≻ 0.
//!
//! The problem is convex (a quadratic objective over linear matrix inequalities in z) and
//! small (z has one entry per undetermined parameter), so it is solved by hand with a
//! log-barrier and Newton's method: phase 1 finds a strictly consistent z by minimizing a
//! slack s with P_k + s I ≻ 0 and π̃_p + s > 0 until s < 0; phase 2 minimizes t·f(z) + barrier
//! for t = 1, 10, 100, … until the duality gap (barrier order)/t is below 10⁻¹⁰. The
//! matrices are scaled per link, [[J/(m₀L²), h/(m₀L)], [h/(m₀L), m/m₀]] with the prior's
//! mass m₀ and the link's length L, so that their entries are dimensionless and of order 1.
//!
//! **When no consistent π reproduces β.** With noise, the fitted β̂ can lie outside the set
//! of base parameters that consistent standard parameters produce (more likely the more
//! links, since each adds conditions). [`nearest_consistent_fit`] then gives up exactness:
//! over all π it minimizes ½ Σ_b ((K π − β̂)_b / σ_b)² + ½ μ Σ_p ((π_p − π₀_p)/s_p)², the
//! fit's misfit in its own standard errors plus a weak pull to the prior (μ = 10⁻⁴, which
//! only decides the directions the data do not), subject to the same conditions. The prior
//! is strictly consistent, so it is the barrier method's start and phase 1 is not needed:
//! the result is consistent whatever the data.

use nalgebra::{DMatrix, DVector};

use crate::regressor::NumericRegressor;

/// The outcome of [`nearest_consistent`].
#[derive(Clone, Debug, PartialEq)]
pub struct Nearest {
    /// Standard parameters (π order, SI) with K π = β: the consistent ones nearest the
    /// prior, or, when none exists, the nearest to the prior without the conditions.
    pub pi: Vec<f64>,
    /// Whether `pi` meets every condition (positive mass and centroidal inertia per link,
    /// positive moments where the prior's are).
    pub consistent: bool,
}

/// The outcome of [`nearest_consistent_fit`].
#[derive(Clone, Debug, PartialEq)]
pub struct ConsistentFit {
    /// Standard parameters (π order, SI): consistent, with K π as near the fitted β as
    /// the conditions allow.
    pub pi: Vec<f64>,
    /// The largest |(K π − β)_b| / σ_b over the base parameters: how many of its own
    /// standard errors the worst base parameter moved to become consistent.
    pub largest_deviation: f64,
}

/// A link's rigid block in π: the indices of m, h (first moment) and J, and the scales.
#[derive(Clone, Copy, Debug)]
struct Block {
    m: usize,
    h: usize,
    j: usize,
    /// Scale of m, kg (the prior's mass).
    mass: f64,
    /// Scale of h / m, m (the link's length).
    length: f64,
}

/// The barrier problem in the free coordinates z (and, in phase 1, the slack s).
struct Problem {
    /// A particular solution π_p.
    particular: DVector<f64>,
    /// Null-space basis N (P × F).
    null: DMatrix<f64>,
    /// S⁻¹ N and S⁻¹ (π₀ − π_p): the objective is ½ |A z − r|².
    a: DMatrix<f64>,
    r: DVector<f64>,
    blocks: Vec<Block>,
    /// Parameters kept positive, with their scale.
    positive: Vec<(usize, f64)>,
}

/// Value, gradient and Hessian of a function of (z, s) or of z.
struct Local {
    value: f64,
    gradient: DVector<f64>,
    hessian: DMatrix<f64>,
}

impl Problem {
    fn pi(&self, z: &DVector<f64>) -> DVector<f64> {
        &self.particular + &self.null * z
    }

    /// The barrier −Σ ln det(P̃_k + s I) − Σ ln(π̃_p + s) at (z, s), with derivatives in
    /// (z, s) when `slack`, in z alone otherwise (s = 0); `None` outside its domain.
    fn barrier(&self, z: &DVector<f64>, s: f64, slack: bool) -> Option<Local> {
        let f = self.null.ncols();
        let dim = if slack { f + 1 } else { f };
        let pi = self.pi(z);
        let mut value = 0.0;
        let mut gradient = DVector::zeros(dim);
        let mut hessian = DMatrix::zeros(dim, dim);
        // d(π_p / scale)/d(z, s) as a row of length dim (the s entry `ds`).
        let row = |p: usize, scale: f64, ds: f64| {
            let mut w = DVector::zeros(dim);
            for c in 0..f {
                w[c] = self.null[(p, c)] / scale;
            }
            if slack {
                w[f] = ds;
            }
            w
        };
        for b in &self.blocks {
            let a = pi[b.j] / (b.mass * b.length * b.length) + s;
            let h = pi[b.h] / (b.mass * b.length);
            let c = pi[b.m] / b.mass + s;
            let det = a * c - h * h;
            if !(a > 0.0 && det > 0.0) {
                return None;
            }
            value -= det.ln();
            let wa = row(b.j, b.mass * b.length * b.length, 1.0);
            let wh = row(b.h, b.mass * b.length, 0.0);
            let wc = row(b.m, b.mass, 1.0);
            // ∇det = c ∇a + a ∇c − 2h ∇h; ∇²det = ∇a∇cᵀ + ∇c∇aᵀ − 2 ∇h∇hᵀ.
            let gdet = &wa * c + &wc * a - &wh * (2.0 * h);
            gradient -= &gdet / det;
            let hdet = &wa * wc.transpose() + &wc * wa.transpose() - &wh * wh.transpose() * 2.0;
            hessian += &gdet * gdet.transpose() / (det * det) - hdet / det;
        }
        for &(p, scale) in &self.positive {
            let u = pi[p] / scale + s;
            if u.is_nan() || u <= 0.0 {
                return None;
            }
            value -= u.ln();
            let w = row(p, scale, 1.0);
            gradient -= &w / u;
            hessian += &w * w.transpose() / (u * u);
        }
        Some(Local {
            value,
            gradient,
            hessian,
        })
    }

    /// The objective ½ |A z − r|² weighted by `t`, with a zero slack row and column when
    /// `slack`.
    fn distance(&self, z: &DVector<f64>, t: f64, slack: bool) -> Local {
        let f = self.null.ncols();
        let dim = if slack { f + 1 } else { f };
        let e = &self.a * z - &self.r;
        let g = self.a.transpose() * &e * t;
        let h = self.a.transpose() * &self.a * t;
        let mut gradient = DVector::zeros(dim);
        let mut hessian = DMatrix::zeros(dim, dim);
        gradient.rows_mut(0, f).copy_from(&g);
        hessian.view_mut((0, 0), (f, f)).copy_from(&h);
        Local {
            value: 0.5 * t * e.norm_squared(),
            gradient,
            hessian,
        }
    }

    /// Phase 1 at weight t: t·s + barrier + ρ·½|A z − r|² (the small ρ keeps z near the
    /// prior along directions no condition involves).
    fn phase1(&self, x: &DVector<f64>, t: f64) -> Option<Local> {
        let f = self.null.ncols();
        let z = x.rows(0, f).into_owned();
        let s = x[f];
        let mut l = self.barrier(&z, s, true)?;
        let d = self.distance(&z, 1e-3, true);
        l.value += t * s + d.value;
        l.gradient += d.gradient;
        l.gradient[f] += t;
        l.hessian += d.hessian;
        Some(l)
    }

    /// Phase 2 at weight t: t·½|A z − r|² + barrier.
    fn phase2(&self, z: &DVector<f64>, t: f64) -> Option<Local> {
        let mut l = self.barrier(z, 0.0, false)?;
        let d = self.distance(z, t, false);
        l.value += d.value;
        l.gradient += d.gradient;
        l.hessian += d.hessian;
        Some(l)
    }

    /// The number of barrier terms weighted by their order (2 per link block).
    fn order(&self) -> f64 {
        (2 * self.blocks.len() + self.positive.len()) as f64
    }
}

/// Damped Newton from `x` on `objective` (defined on an open domain: `None` outside),
/// stopping when the Newton decrement λ²/2 falls below 1e-12 or `stop` holds.
fn newton(
    mut x: DVector<f64>,
    objective: impl Fn(&DVector<f64>) -> Option<Local>,
    stop: impl Fn(&DVector<f64>) -> bool,
) -> DVector<f64> {
    for _ in 0..100 {
        if stop(&x) {
            return x;
        }
        let Some(l) = objective(&x) else { return x };
        // A tiny ridge keeps the solve defined where the Hessian is only semi-definite.
        let ridge = 1e-14 * l.hessian.diagonal().amax().max(1.0);
        let h = &l.hessian + DMatrix::identity(x.len(), x.len()) * ridge;
        let Some(step) = h.cholesky().map(|c| c.solve(&(-&l.gradient))) else {
            return x;
        };
        let decrement = -l.gradient.dot(&step);
        if !decrement.is_finite() || decrement / 2.0 < 1e-12 {
            return x;
        }
        let mut alpha = 1.0;
        let mut moved = false;
        for _ in 0..60 {
            let candidate = &x + &step * alpha;
            if let Some(c) = objective(&candidate)
                && c.value <= l.value - 0.25 * alpha * decrement
            {
                x = candidate;
                moved = true;
                break;
            }
            alpha /= 2.0;
        }
        if !moved {
            return x;
        }
    }
    x
}

/// The standard parameters nearest `prior` (π order, SI) among those with K π = `beta`
/// that are physically consistent (module documentation).
///
/// # Panics
///
/// If `beta` or `prior` have the wrong length, or the prior's link masses or the lengths
/// are not positive (a programming error: the prior is a validated geometry).
#[track_caller]
pub fn nearest_consistent(model: &NumericRegressor, beta: &[f64], prior: &[f64]) -> Nearest {
    let (b, p) = (model.base_count(), model.standard_count());
    assert!(
        beta.len() == b && prior.len() == p,
        "β has B entries and π₀ P"
    );
    let particular = crate::fitted::standard_parameters(model, beta, prior);
    let kept = model.kept();
    let k = model.k();
    let free: Vec<usize> = (0..p).filter(|c| !kept.contains(c)).collect();
    let mut null = DMatrix::zeros(p, free.len());
    for (col, &c) in free.iter().enumerate() {
        null[(c, col)] = 1.0;
        for (row, &lead) in kept.iter().enumerate() {
            null[(lead, col)] = -k[row * p + c];
        }
    }
    let scale = prior_scale(prior);
    let (blocks, positive) = conditions(model, prior, &scale);
    let s_inv = DMatrix::from_diagonal(&DVector::from_iterator(p, scale.iter().map(|s| 1.0 / s)));
    let pi0 = DVector::from_column_slice(prior);
    let pp = DVector::from_column_slice(&particular);
    let problem = Problem {
        a: &s_inv * &null,
        r: &s_inv * (&pi0 - &pp),
        particular: pp,
        null,
        blocks,
        positive,
    };
    let f = free.len();

    // The nearest solution without the conditions: the least-squares z.
    let normal = problem.a.transpose() * &problem.a;
    let z_ls = normal
        .clone()
        .cholesky()
        .map(|c| c.solve(&(problem.a.transpose() * &problem.r)))
        .unwrap_or_else(|| DVector::zeros(f));
    let unconstrained = Nearest {
        pi: problem.pi(&z_ls).iter().copied().collect(),
        consistent: false,
    };
    if problem.barrier(&z_ls, 0.0, false).is_some() {
        // Interior: the constrained optimum is the unconstrained one.
        return Nearest {
            consistent: true,
            ..unconstrained
        };
    }

    // Phase 1: a strictly consistent start, from z_ls with a slack making it feasible.
    let margin = |z: &DVector<f64>| -> f64 {
        let pi = problem.pi(z);
        let mut worst = f64::INFINITY;
        for b in &problem.blocks {
            let a = pi[b.j] / (b.mass * b.length * b.length);
            let h = pi[b.h] / (b.mass * b.length);
            let c = pi[b.m] / b.mass;
            // The smaller eigenvalue of [[a, h], [h, c]].
            let lambda = 0.5 * (a + c) - (0.25 * (a - c) * (a - c) + h * h).sqrt();
            worst = worst.min(lambda);
        }
        for &(q, s) in &problem.positive {
            worst = worst.min(pi[q] / s);
        }
        worst
    };
    let mut x = DVector::zeros(f + 1);
    x.rows_mut(0, f).copy_from(&z_ls);
    x[f] = 1.0 - margin(&z_ls).min(0.0);
    let mut t = 1.0;
    for _ in 0..40 {
        x = newton(x, |x| problem.phase1(x, t), |x| x[f] < 0.0);
        if x[f] < 0.0 {
            break;
        }
        t *= 10.0;
    }
    if x[f] >= 0.0 {
        return unconstrained;
    }
    let mut z = x.rows(0, f).into_owned();

    // Phase 2: the barrier path to the nearest consistent point.
    let mut t = 1.0;
    while problem.order() / t > 1e-10 {
        z = newton(z, |z| problem.phase2(z, t), |_| false);
        t *= 10.0;
    }
    let consistent = problem.barrier(&z, 0.0, false).is_some();
    Nearest {
        pi: problem.pi(&z).iter().copied().collect(),
        consistent,
    }
}

/// Each parameter's prior size s_p = max(|π₀_p|, 10⁻⁶ max_q |π₀_q|).
fn prior_scale(prior: &[f64]) -> Vec<f64> {
    let largest = prior.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    prior
        .iter()
        .map(|x| x.abs().max(1e-6 * largest).max(f64::MIN_POSITIVE))
        .collect()
}

/// The conditions of consistency: each link's rigid block, and the other parameters kept
/// positive (those whose prior is positive) with their scale.
#[track_caller]
fn conditions(
    model: &NumericRegressor,
    prior: &[f64],
    scale: &[f64],
) -> (Vec<Block>, Vec<(usize, f64)>) {
    let names = model.standard_names();
    let index = |name: String| names.iter().position(|n| *n == name);
    let mut blocks = Vec::new();
    let mut rigid = Vec::new();
    for (link, &length) in model.lengths().iter().enumerate() {
        let k = link + 1;
        let (Some(m), Some(h), Some(j)) = (
            index(format!("m{k}")),
            index(format!("mLc{k}")),
            index(format!("J{k}")),
        ) else {
            continue;
        };
        assert!(prior[m] > 0.0 && length > 0.0, "a validated prior");
        blocks.push(Block {
            m,
            h,
            j,
            mass: prior[m],
            length,
        });
        rigid.extend([m, h, j]);
    }
    let positive = (0..prior.len())
        .filter(|q| !rigid.contains(q) && prior[*q] > 0.0)
        .map(|q| (q, scale[q]))
        .collect();
    (blocks, positive)
}

/// The consistent standard parameters whose base parameters are nearest the fitted `beta`
/// in its standard errors `std`, with a weak pull to `prior` (module documentation): what
/// `identify --out` writes when [`nearest_consistent`] finds no consistent π that
/// reproduces `beta` exactly. `None` only when the prior itself is not strictly consistent.
///
/// # Panics
///
/// If `beta`, `std` or `prior` have the wrong length, or the prior's link masses or the
/// lengths are not positive (a programming error: the prior is a validated geometry).
#[track_caller]
pub fn nearest_consistent_fit(
    model: &NumericRegressor,
    beta: &[f64],
    std: &[f64],
    prior: &[f64],
) -> Option<ConsistentFit> {
    /// Weight of the pull to the prior against the misfit in standard errors.
    const PRIOR_WEIGHT: f64 = 1e-4;
    let (b, p) = (model.base_count(), model.standard_count());
    assert!(
        beta.len() == b && std.len() == b && prior.len() == p,
        "β and σ have B entries and π₀ P"
    );
    let scale = prior_scale(prior);
    let (blocks, positive) = conditions(model, prior, &scale);
    let k = DMatrix::from_row_slice(b, p, model.k());
    let pi0 = DVector::from_column_slice(prior);
    // σ_b, kept away from zero (an exactly determined base parameter is held to its
    // value's rounding).
    let sigma: Vec<f64> = std
        .iter()
        .zip(beta)
        .map(|(s, x)| s.abs().max(1e-12 * x.abs()).max(f64::MIN_POSITIVE))
        .collect();
    let w = DMatrix::from_diagonal(&DVector::from_iterator(b, sigma.iter().map(|s| 1.0 / s)));
    let misfit = &w * (DVector::from_column_slice(beta) - &k * &pi0);
    // ½ |A z − r|² with π = π₀ + z: the misfit rows above the prior's.
    let mut a = DMatrix::zeros(b + p, p);
    a.view_mut((0, 0), (b, p)).copy_from(&(&w * &k));
    let mut r = DVector::zeros(b + p);
    r.rows_mut(0, b).copy_from(&misfit);
    for (q, s) in scale.iter().enumerate() {
        a[(b + q, q)] = PRIOR_WEIGHT.sqrt() / s;
    }
    let problem = Problem {
        particular: pi0,
        null: DMatrix::identity(p, p),
        a,
        r,
        blocks,
        positive,
    };
    let mut z = DVector::zeros(p);
    problem.barrier(&z, 0.0, false)?;
    let mut t = 1.0;
    while problem.order() / t > 1e-10 {
        z = newton(z, |z| problem.phase2(z, t), |_| false);
        t *= 10.0;
    }
    problem.barrier(&z, 0.0, false)?;
    let pi = problem.pi(&z);
    let back = &k * &pi;
    let largest_deviation = back
        .iter()
        .zip(beta)
        .zip(&sigma)
        .map(|((x, y), s)| (x - y).abs() / s)
        .fold(0.0, f64::max);
    Some(ConsistentFit {
        pi: pi.iter().copied().collect(),
        largest_deviation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Centroidal inertia J − h²/m of link k of `pi`.
    fn centroidal(pi: &[f64], k: usize) -> f64 {
        pi[3 * k + 2] - pi[3 * k + 1] * pi[3 * k + 1] / pi[3 * k]
    }

    fn prior(y: &NumericRegressor) -> Vec<f64> {
        let n = y.links();
        let mut pi = Vec::new();
        for (k, &l) in y.lengths().iter().enumerate() {
            let m = 2.0 + k as f64;
            let c = 0.4 * l;
            pi.extend([m, m * c, m * l * l / 12.0 + m * c * c]);
        }
        pi.extend((0..5 * n).map(|q| 0.1 + 0.01 * q as f64));
        pi
    }

    #[test]
    fn a_consistent_prior_that_fits_is_returned_unchanged() {
        let y = NumericRegressor::new(&[0.3, 0.2, 0.25]).unwrap();
        let pi0 = prior(&y);
        let beta = y.base_values(&pi0);
        let got = nearest_consistent(&y, &beta, &pi0);
        assert!(got.consistent);
        for (a, b) in got.pi.iter().zip(&pi0) {
            assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{a} vs {b}");
        }
    }

    /// β of a true chain and a prior whose masses are 40 % too large: the particular
    /// solution that keeps the prior's masses has a link with negative centroidal inertia
    /// (the twin: the check below fails on it);
    /// the nearest consistent one reproduces β and has every centroidal inertia positive.
    #[test]
    fn an_inconsistent_particular_solution_is_moved_into_the_consistent_set() {
        let y = NumericRegressor::new(&[0.3, 0.2, 0.25]).unwrap();
        let truth = prior(&y);
        let beta = y.base_values(&truth);
        // Every link 40 % heavier, centroids where they are: the prior's masses, carried
        // into J_k = β − Ma2_k − L_k² Σ_(j>k) m_j, leave too little inertia upstream.
        let mut pi0 = truth.clone();
        for x in &mut pi0[..9] {
            *x *= 1.4;
        }
        let particular = crate::fitted::standard_parameters(&y, &beta, &pi0);
        let worst = (0..3)
            .map(|k| centroidal(&particular, k))
            .fold(f64::INFINITY, f64::min);
        assert!(
            worst < 0.0,
            "the test needs an inconsistent particular solution: {worst}"
        );
        let got = nearest_consistent(&y, &beta, &pi0);
        assert!(got.consistent);
        for k in 0..3 {
            assert!(
                got.pi[3 * k] > 0.0 && centroidal(&got.pi, k) > 0.0,
                "link {k}"
            );
        }
        let back = y.base_values(&got.pi);
        for (a, b) in back.iter().zip(&beta) {
            assert!((a - b).abs() < 1e-10 * b.abs().max(1.0), "{a} vs {b}");
        }
        // Nearer the prior than any other consistent solution tried: a consistent
        // solution is the truth itself, farther (in the scaled distance) than the optimum.
        let distance = |pi: &[f64]| -> f64 {
            pi.iter()
                .zip(&pi0)
                .map(|(a, b)| ((a - b) / b.abs().max(1e-12)).powi(2))
                .sum()
        };
        assert!(distance(&got.pi) <= distance(&truth) + 1e-9);
    }
    /// A β no consistent π reproduces: the last link's inertia base parameter (J_N with
    /// Ma2_N merged, both positive in any consistent chain) made negative. The exact search
    /// says so (the twin); the fit is consistent (every link's mass and centroidal inertia
    /// positive), and its objective, misfit in standard errors plus the prior's pull, is no
    /// larger than that of the truth, a consistent chain that the optimum must beat.
    #[test]
    fn a_fit_no_consistent_chain_reproduces_is_moved_to_the_nearest_consistent_one() {
        let y = NumericRegressor::new(&[0.3, 0.2, 0.25]).unwrap();
        let truth = prior(&y);
        let mut beta = y.base_values(&truth);
        let kept = y.kept();
        let last_j = kept
            .iter()
            .position(|&c| y.standard_names()[c] == "J3")
            .expect("J3 leads a base parameter");
        beta[last_j] = -0.05;
        let std: Vec<f64> = beta.iter().map(|b| 1e-2 * b.abs().max(1e-3)).collect();
        let mut pi0 = truth.clone();
        for x in &mut pi0[..9] {
            *x *= 1.4;
        }
        assert!(
            !nearest_consistent(&y, &beta, &pi0).consistent,
            "the exact search must fail on this β"
        );
        let got = nearest_consistent_fit(&y, &beta, &std, &pi0).expect("a consistent prior");
        for k in 0..3 {
            assert!(
                got.pi[3 * k] > 0.0 && centroidal(&got.pi, k) > 0.0,
                "link {k}: {:?}",
                got.pi
            );
        }
        let scale = prior_scale(&pi0);
        let objective = |pi: &[f64]| -> f64 {
            let back = y.base_values(pi);
            let misfit: f64 = back
                .iter()
                .zip(&beta)
                .zip(&std)
                .map(|((x, b), s)| ((x - b) / s).powi(2))
                .sum();
            let pull: f64 = pi
                .iter()
                .zip(&pi0)
                .zip(&scale)
                .map(|((x, p), s)| ((x - p) / s).powi(2))
                .sum();
            0.5 * misfit + 0.5e-4 * pull
        };
        assert!(
            objective(&got.pi) <= objective(&truth),
            "{} > {}",
            objective(&got.pi),
            objective(&truth)
        );
        let back = y.base_values(&got.pi);
        let worst = back
            .iter()
            .zip(&beta)
            .zip(&std)
            .map(|((x, b), s)| (x - b).abs() / s)
            .fold(0.0, f64::max);
        assert!(
            (got.largest_deviation - worst).abs() < 1e-9 * worst,
            "{worst}"
        );
        assert!(
            worst > 1.0,
            "an inconsistent β cannot be met within σ: {worst}"
        );
    }

    /// On a β that consistent parameters reproduce, the fit reproduces it to a small
    /// fraction of its standard errors.
    #[test]
    fn a_consistent_fit_is_kept() {
        let y = NumericRegressor::new(&[0.3, 0.2, 0.25, 0.4]).unwrap();
        let truth = prior(&y);
        let beta = y.base_values(&truth);
        let std: Vec<f64> = beta.iter().map(|b| 1e-3 * b.abs().max(1e-3)).collect();
        let pi0: Vec<f64> = truth.iter().map(|x| 1.4 * x).collect();
        let got = nearest_consistent_fit(&y, &beta, &std, &pi0).expect("a consistent prior");
        assert!(got.largest_deviation < 0.01, "{}", got.largest_deviation);
    }
}
