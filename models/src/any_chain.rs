//! The loop model: the dynamics of a chain of any length from its μ tables, with no
//! compile-time module (docs/generator.md §2).
//!
//! With φ_l = θ_l − q_1 = q_2 + … + q_l (H never depends on q_1, so the loops use angles
//! that do not contain it) and ω_l = q̇_1 + … + q̇_l:
//!
//! - M^θ_ll' = μ_ll' cos(φ_l − φ_l') for l ≠ l' and M^θ_ll = μ_ll + Ic_l, from one sine and
//!   cosine per link by angle subtraction;
//! - c^θ_l = Σ_l' μ_ll' sin(φ_l − φ_l') ω_l'², C^θ_ll' = μ_ll' sin(φ_l − φ_l') ω_l';
//! - H = Tᵀ M^θ T, C = Tᵀ C^θ T and c = Tᵀ c^θ by suffix sums (T lower triangular of ones);
//! - inverse dynamics τ = Tᵀ (M^θ θ̈ + c^θ) with θ̈ = T q̈ (prefix sums), plus Λ q̈ + Ω q̇ + E q;
//! - forward dynamics solves (M^θ [+ Λ^θ]) θ̈ = T⁻ᵀ τ − c^θ [− Ω^θ q̇ − E^θ q] by LDLᵀ and
//!   returns q̈ = T⁻¹ θ̈ (differences), as the generated code does.
//!
//! Scratch space lives on the stack up to [`STACK_SCRATCH`] values (forward dynamics needs
//! N² + 4N: about 21 links), on the heap beyond.

use crate::sin_cos::sin_cos_into;
use crate::{Constants, Derivation, ModelError, Parameters};
use dynamics::Dynamics;
use nalgebra::DMatrix;

/// Values of scratch space a call keeps on the stack before it allocates.
pub const STACK_SCRATCH: usize = 544;

/// Runs `$body` with `$n` bound to the link count: for 1 to 16 links as a constant, so
/// that the one body of each hot routine (inlined into every arm) is compiled with its
/// loops unrolled and vectorized for that size; beyond 16 links with the run-time value.
/// One algorithm, compiled seventeen times.
macro_rules! specialize {
    ($links:expr, |$n:ident| $body:expr) => {
        match $links {
            1 => {
                let $n = 1;
                $body
            }
            2 => {
                let $n = 2;
                $body
            }
            3 => {
                let $n = 3;
                $body
            }
            4 => {
                let $n = 4;
                $body
            }
            5 => {
                let $n = 5;
                $body
            }
            6 => {
                let $n = 6;
                $body
            }
            7 => {
                let $n = 7;
                $body
            }
            8 => {
                let $n = 8;
                $body
            }
            9 => {
                let $n = 9;
                $body
            }
            10 => {
                let $n = 10;
                $body
            }
            11 => {
                let $n = 11;
                $body
            }
            12 => {
                let $n = 12;
                $body
            }
            13 => {
                let $n = 13;
                $body
            }
            14 => {
                let $n = 14;
                $body
            }
            15 => {
                let $n = 15;
                $body
            }
            16 => {
                let $n = 16;
                $body
            }
            $n => $body,
        }
    };
}

/// Runs `$body` with `$s` a zeroed scratch slice of `$len` values: on the stack when it
/// fits, in the smallest of three buffers that holds it (so a short chain does not pay for
/// zeroing [`STACK_SCRATCH`] values on every call), on the heap beyond. A macro, not a
/// function taking a closure, so that the body is compiled in place: with the link count
/// a constant (the [`specialize!`] arms) two of the three branches fold away and the
/// body's loops are unrolled for that size.
macro_rules! with_scratch {
    ($len:expr, |$s:ident| $body:expr) => {{
        let len = $len;
        if len <= 64 {
            let $s = &mut [0.0; 64][..len];
            $body
        } else if len <= 192 {
            let $s = &mut [0.0; 192][..len];
            $body
        } else if len <= STACK_SCRATCH {
            let $s = &mut [0.0; STACK_SCRATCH][..len];
            $body
        } else {
            let $s = &mut vec![0.0; len][..];
            $body
        }
    }};
}

#[track_caller]
fn check(what: &str, got: usize, want: usize) {
    assert!(
        got == want,
        "{what}: expected a slice of {want} values, got {got}"
    );
}

/// An N-link chain evaluated by loops over its parameter-only tables (any N ≥ 1).
#[derive(Debug, Clone, PartialEq)]
pub struct AnyChain {
    n: usize,
    /// μ_ll' row-major (N·N; the diagonal is not used).
    mu: Vec<f64>,
    /// M^θ_ll = μ_ll + Ic_l (+ m_l b_l²).
    diagonal: Vec<f64>,
    /// ν_ll' row-major (N·N, antisymmetric) of the off-line centroids; empty when every
    /// centroid is on the line, so that the on-line chain runs the loops it always ran.
    nu: Vec<f64>,
    lambda: Vec<f64>,
    omega: Vec<f64>,
    stiffness: Vec<f64>,
    lambda_theta: Vec<f64>,
    omega_theta: Vec<f64>,
    stiffness_theta: Vec<f64>,
    mass_linear: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

impl AnyChain {
    /// Derives the chain's tables symbolically and evaluates them at `params`.
    ///
    /// # Errors
    ///
    /// [`ModelError::Params`] (M = Λ + H(0) not positive definite) or
    /// [`ModelError::Derivation`] for a link count the symbolic chain does not support.
    pub fn new(params: &Parameters) -> Result<AnyChain, ModelError> {
        let derivation = Derivation::new(params.len())?;
        Ok(AnyChain::from_constants(&Constants::evaluate(
            &derivation,
            params,
        )?))
    }

    /// The model on tables already evaluated.
    #[must_use]
    pub fn from_constants(c: &Constants) -> AnyChain {
        AnyChain {
            n: c.diagonal.len(),
            mu: row_major(&c.mu),
            diagonal: c.diagonal.clone(),
            nu: if c.nu.iter().all(|v| *v == 0.0) {
                Vec::new()
            } else {
                row_major(&c.nu)
            },
            lambda: row_major(&c.lambda),
            omega: row_major(&c.omega),
            stiffness: row_major(&c.stiffness),
            lambda_theta: row_major(&c.lambda_theta),
            omega_theta: row_major(&c.omega_theta),
            stiffness_theta: row_major(&c.stiffness_theta),
            mass_linear: row_major(&c.mass_linear),
            a: row_major(&c.a),
            b: row_major(&c.b),
        }
    }

    /// `sc.sin[l] = sin φ_l`, `sc.cos[l] = cos φ_l`, φ_l = q_2 + … + q_l (φ_1 = 0); `phi`
    /// is scratch.
    #[inline(always)]
    fn angles(&self, n: usize, q: &[f64], phi: &mut [f64], sc: &mut SinCos<'_>) {
        let mut acc = 0.0;
        phi[0] = 0.0;
        for l in 1..n {
            acc += q[l];
            phi[l] = acc;
        }
        sin_cos_into(&phi[1..n], &mut sc.sin[1..n], &mut sc.cos[1..n]);
        sc.sin[0] = 0.0;
        sc.cos[0] = 1.0;
    }

    /// M^θ into `m` (N·N).
    #[inline(always)]
    fn inertia_theta(&self, n: usize, sc: &SinCos<'_>, m: &mut [f64]) {
        for l in 0..n {
            m[l * n + l] = self.diagonal[l];
            let (sl, cl) = (sc.sin[l], sc.cos[l]);
            for k in l + 1..n {
                let (sk, ck) = (sc.sin[k], sc.cos[k]);
                let v = self.mu[l * n + k] * (cl * ck + sl * sk);
                m[l * n + k] = v;
                m[k * n + l] = v;
            }
        }
        self.add_off_line(n, sc, m, None, &[]);
    }

    /// Adds the off-line centroids' terms (nothing when every centroid is on the line): to
    /// M^θ (both triangles) ν_lk sin(φ_l − φ_k), and, with `c` and `w_sq`, to c^θ
    /// −ν_ll' cos(φ_l − φ_l') ω_l'².
    #[inline(always)]
    fn add_off_line(
        &self,
        n: usize,
        sc: &SinCos<'_>,
        m: &mut [f64],
        mut c: Option<&mut [f64]>,
        w_sq: &[f64],
    ) {
        if self.nu.is_empty() {
            return;
        }
        for l in 0..n {
            let (sl, cl) = (sc.sin[l], sc.cos[l]);
            for k in l + 1..n {
                let (sk, ck) = (sc.sin[k], sc.cos[k]);
                let nu = self.nu[l * n + k];
                let v = nu * (sl * ck - cl * sk);
                m[l * n + k] += v;
                m[k * n + l] += v;
                if let Some(c) = c.as_deref_mut() {
                    // r = ν_lk cos(φ_k − φ_l): c^θ_l gains −r ω_k², c^θ_k gains +r ω_l².
                    let r = nu * (cl * ck + sl * sk);
                    c[l] -= r * w_sq[k];
                    c[k] += r * w_sq[l];
                }
            }
        }
    }

    /// Adds the off-line centroids' −ν_ll' cos(φ_l − φ_l') ω_l'² to c^θ in `c`.
    #[inline(always)]
    fn add_off_line_coriolis(&self, n: usize, sc: &SinCos<'_>, w_sq: &[f64], c: &mut [f64]) {
        if self.nu.is_empty() {
            return;
        }
        for l in 0..n {
            let (sl, cl) = (sc.sin[l], sc.cos[l]);
            for k in l + 1..n {
                let (sk, ck) = (sc.sin[k], sc.cos[k]);
                let r = self.nu[l * n + k] * (cl * ck + sl * sk);
                c[l] -= r * w_sq[k];
                c[k] += r * w_sq[l];
            }
        }
    }

    /// M^θ into the upper triangle of `m` (N·N) and c^θ into `c` (N) in one pass over the
    /// pairs l < k, each pair's cos(φ_k − φ_l) and sin(φ_k − φ_l) formed once.
    #[inline(always)]
    fn inertia_and_coriolis_theta(
        &self,
        n: usize,
        sc: &SinCos<'_>,
        w_sq: &[f64],
        m: &mut [f64],
        c: &mut [f64],
    ) {
        let (sin, cos) = (&sc.sin[..n], &sc.cos[..n]);
        let w_sq = &w_sq[..n];
        let c = &mut c[..n];
        c.fill(0.0);
        for l in 0..n {
            let (sl, cl) = (sin[l], cos[l]);
            let mu = &self.mu[l * n..(l + 1) * n];
            let row = &mut m[l * n..(l + 1) * n];
            row[l] = self.diagonal[l];
            let mut c_l = 0.0;
            let w_l = w_sq[l];
            for k in l + 1..n {
                let (sk, ck) = (sin[k], cos[k]);
                row[k] = mu[k] * (cl * ck + sl * sk);
                // p = μ_lk sin(φ_k − φ_l): c^θ_l gains −p ω_k², c^θ_k gains +p ω_l².
                let p = mu[k] * (sk * cl - ck * sl);
                c_l -= p * w_sq[k];
                c[k] += p * w_l;
            }
            c[l] += c_l;
        }
        if !self.nu.is_empty() {
            // The upper triangle is what the caller reads; the lower one is scratch here.
            self.add_off_line(n, sc, m, Some(c), w_sq);
        }
    }

    /// X ← Tᵀ X T for a symmetric N·N row-major matrix given by its upper triangle, by
    /// two passes of column suffix sums (row i += row i+1, contiguous and vectorized)
    /// around one transpose: with C the column suffix sums of X, Cᵀ is the row suffix sums
    /// of X (X symmetric), and the column suffix sums of Cᵀ are Tᵀ X T. The upper
    /// triangle of the result is then mirrored onto the lower, so it is exactly symmetric.
    #[inline(always)]
    fn congruence_symmetric(&self, n: usize, x: &mut [f64]) {
        let x = &mut x[..n * n];
        symmetrize(n, x);
        Self::column_suffix(n, x);
        for i in 0..n {
            for j in i + 1..n {
                x.swap(i * n + j, j * n + i);
            }
        }
        Self::column_suffix(n, x);
        symmetrize(n, x);
    }

    /// Row i ← Σ_{a ≥ i} row a of an N·N row-major matrix.
    #[inline(always)]
    fn column_suffix(n: usize, x: &mut [f64]) {
        for i in (0..n.saturating_sub(1)).rev() {
            let (upper, lower) = x.split_at_mut((i + 1) * n);
            for (v, &below) in upper[i * n..].iter_mut().zip(&lower[..n]) {
                *v += below;
            }
        }
    }

    /// c^θ into `out` (N) from the sines and cosines and ω_l² in `w_sq`.
    #[inline(always)]
    fn coriolis_theta(&self, n: usize, sc: &SinCos<'_>, w_sq: &[f64], out: &mut [f64]) {
        out[..n].fill(0.0);
        for l in 0..n {
            let (sl, cl) = (sc.sin[l], sc.cos[l]);
            for k in l + 1..n {
                let (sk, ck) = (sc.sin[k], sc.cos[k]);
                // p = μ_lk sin(φ_k − φ_l): c^θ_l gains −p ω_k², c^θ_k gains +p ω_l².
                let p = self.mu[l * n + k] * (sk * cl - ck * sl);
                out[l] -= p * w_sq[k];
                out[k] += p * w_sq[l];
            }
        }
        self.add_off_line_coriolis(n, sc, w_sq, out);
    }

    /// X ← Tᵀ X T for an N·N row-major matrix (suffix sums along rows, then columns).
    #[inline]
    fn congruence(&self, n: usize, x: &mut [f64]) {
        for row in x.chunks_exact_mut(n) {
            for j in (0..n - 1).rev() {
                row[j] += row[j + 1];
            }
        }
        for i in (0..n - 1).rev() {
            for j in 0..n {
                x[i * n + j] += x[(i + 1) * n + j];
            }
        }
    }

    /// v ← Tᵀ v (suffix sums).
    #[inline(always)]
    fn suffix(v: &mut [f64]) {
        for i in (0..v.len().saturating_sub(1)).rev() {
            v[i] += v[i + 1];
        }
    }

    /// ω_l² into `w_sq`.
    #[inline(always)]
    fn rates_squared(qd: &[f64], w_sq: &mut [f64]) {
        let mut w = 0.0;
        for (x, &r) in w_sq.iter_mut().zip(qd) {
            w += r;
            *x = w * w;
        }
    }

    fn coriolis_into(&self, n: usize, q: &[f64], qd: &[f64], c: &mut [f64], scratch: &mut [f64]) {
        let (phi, rest) = scratch.split_at_mut(n);
        let (w_sq, rest) = rest.split_at_mut(n);
        let mut sc = SinCos::split(rest, n);
        self.angles(n, q, phi, &mut sc);
        Self::rates_squared(qd, w_sq);
        self.coriolis_theta(n, &sc, w_sq, c);
        Self::suffix(c);
    }

    /// Solves `m x = rhs` in place for symmetric positive definite `m` (N·N, destroyed) by
    /// LDLᵀ; a non-positive pivot gives NaN (no panic).
    #[inline(always)]
    fn solve_ldlt(n: usize, m: &mut [f64], rhs: &mut [f64]) {
        for j in 0..n {
            let mut d = m[j * n + j];
            for k in 0..j {
                d -= m[j * n + k] * m[j * n + k] * m[k * n + k];
            }
            if d.is_nan() || d <= 0.0 {
                rhs[..n].fill(f64::NAN);
                return;
            }
            m[j * n + j] = d;
            for i in j + 1..n {
                let mut s = m[i * n + j];
                for k in 0..j {
                    s -= m[i * n + k] * m[j * n + k] * m[k * n + k];
                }
                m[i * n + j] = s / d;
            }
        }
        for i in 0..n {
            for k in 0..i {
                rhs[i] -= m[i * n + k] * rhs[k];
            }
        }
        for i in 0..n {
            rhs[i] /= m[i * n + i];
        }
        for i in (0..n).rev() {
            for k in i + 1..n {
                rhs[i] -= m[k * n + i] * rhs[k];
            }
        }
    }

    #[inline(always)]
    fn forward(&self, n: usize, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], hydro: bool) {
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("tau", tau.len(), n);
        check("qdd", qdd.len(), n);
        with_scratch!(n * n + 4 * n, |s| {
            let (m, rest) = s.split_at_mut(n * n);
            let (phi, rest) = rest.split_at_mut(n);
            let (w_sq, rest) = rest.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            Self::rates_squared(qd, w_sq);
            self.inertia_theta(n, &sc, m);
            // rhs = T⁻ᵀ τ − c^θ (into qdd), reusing φ for c^θ.
            let c_theta = phi;
            self.coriolis_theta(n, &sc, w_sq, c_theta);
            for l in 0..n {
                let next = if l + 1 < n { tau[l + 1] } else { 0.0 };
                qdd[l] = tau[l] - next - c_theta[l];
            }
            if hydro {
                for l in 0..n {
                    let mut load = 0.0;
                    for k in 0..n {
                        m[l * n + k] += self.lambda_theta[l * n + k];
                        load += self.omega_theta[l * n + k] * qd[k]
                            + self.stiffness_theta[l * n + k] * q[k];
                    }
                    qdd[l] -= load;
                }
            }
            Self::solve_ldlt(n, m, qdd);
            // q̈ = T⁻¹ θ̈.
            for l in (1..n).rev() {
                qdd[l] -= qdd[l - 1];
            }
        });
    }

    /// H and c for `n` links (the shapes checked by the caller).
    #[inline(always)]
    fn inertia_and_coriolis_n(
        &self,
        n: usize,
        q: &[f64],
        qd: &[f64],
        h: &mut [f64],
        c: &mut [f64],
    ) {
        with_scratch!(4 * n, |s| {
            let (phi, rest) = s.split_at_mut(n);
            let (w_sq, rest) = rest.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            Self::rates_squared(&qd[..n], w_sq);
            self.inertia_and_coriolis_theta(n, &sc, w_sq, h, c);
        });
        self.congruence_symmetric(n, h);
        Self::suffix(&mut c[..n]);
    }

    fn copy(src: &[f64], out: &mut [f64], what: &str) {
        check(what, out.len(), src.len());
        out.copy_from_slice(src);
    }
}

/// Sines and cosines of the link angles, in scratch space.
struct SinCos<'a> {
    sin: &'a mut [f64],
    cos: &'a mut [f64],
}

impl<'a> SinCos<'a> {
    /// The first 2N values of `s` as N sines and N cosines.
    fn split(s: &'a mut [f64], n: usize) -> SinCos<'a> {
        let (sin, rest) = s.split_at_mut(n);
        SinCos {
            sin,
            cos: &mut rest[..n],
        }
    }
}

impl Dynamics for AnyChain {
    fn links(&self) -> usize {
        self.n
    }

    fn evaluator(&self) -> &str {
        "loop model (any link count, run-time parameters)"
    }

    #[track_caller]
    fn inertia(&self, q: &[f64], h: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("H", h.len(), n * n);
        with_scratch!(3 * n, |s| {
            let (phi, rest) = s.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            self.inertia_theta(n, &sc, h);
        });
        self.congruence_symmetric(n, h);
    }

    #[track_caller]
    fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("c", c.len(), n);
        with_scratch!(4 * n, |s| self.coriolis_into(n, q, qd, c, s));
    }

    #[track_caller]
    fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("H", h.len(), n * n);
        check("c", c.len(), n);
        specialize!(n, |n| self.inertia_and_coriolis_n(n, q, qd, h, c));
    }

    #[track_caller]
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], cm: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("C", cm.len(), n * n);
        with_scratch!(4 * n, |s| {
            let (phi, rest) = s.split_at_mut(n);
            let (w, rest) = rest.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            let mut acc = 0.0;
            for (x, &r) in w.iter_mut().zip(qd) {
                acc += r;
                *x = acc;
            }
            for l in 0..n {
                cm[l * n + l] = 0.0;
                let (sl, cl) = (sc.sin[l], sc.cos[l]);
                for k in l + 1..n {
                    let (sk, ck) = (sc.sin[k], sc.cos[k]);
                    // C^θ_lk = μ_lk sin(φ_l − φ_k) ω_k = −p ω_k, C^θ_kl = +p ω_l.
                    let p = self.mu[l * n + k] * (sk * cl - ck * sl);
                    cm[l * n + k] = -p * w[k];
                    cm[k * n + l] = p * w[l];
                    if !self.nu.is_empty() {
                        // C^θ_lk gains −ν_lk cos(φ_l − φ_k) ω_k, C^θ_kl −ν_kl cos ω_l.
                        let r = self.nu[l * n + k] * (cl * ck + sl * sk);
                        cm[l * n + k] -= r * w[k];
                        cm[k * n + l] += r * w[l];
                    }
                }
            }
        });
        self.congruence(n, cm);
    }

    #[track_caller]
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("qdd", qdd.len(), n);
        check("tau", tau.len(), n);
        with_scratch!(5 * n, |s| {
            let (phi, rest) = s.split_at_mut(n);
            let (w_sq, rest) = rest.split_at_mut(n);
            let (accel, rest) = rest.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            Self::rates_squared(qd, w_sq);
            self.coriolis_theta(n, &sc, w_sq, tau);
            let mut acc = 0.0;
            for (x, &r) in accel.iter_mut().zip(qdd) {
                acc += r;
                *x = acc;
            }
            for l in 0..n {
                tau[l] += self.diagonal[l] * accel[l];
                let (sl, cl) = (sc.sin[l], sc.cos[l]);
                for k in l + 1..n {
                    let (sk, ck) = (sc.sin[k], sc.cos[k]);
                    let mut m = self.mu[l * n + k] * (cl * ck + sl * sk);
                    if !self.nu.is_empty() {
                        // M^θ_lk = M^θ_kl = μ_lk cos + ν_lk sin(φ_l − φ_k).
                        m += self.nu[l * n + k] * (sl * ck - cl * sk);
                    }
                    tau[l] += m * accel[k];
                    tau[k] += m * accel[l];
                }
            }
        });
        Self::suffix(tau);
    }

    #[track_caller]
    fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inverse_dynamics(q, qd, qdd, tau);
        let n = self.n;
        for (i, t) in tau.iter_mut().enumerate() {
            for j in 0..n {
                *t += self.lambda[i * n + j] * qdd[j]
                    + self.omega[i * n + j] * qd[j]
                    + self.stiffness[i * n + j] * q[j];
            }
        }
    }

    #[track_caller]
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        specialize!(self.n, |n| self.forward(n, q, qd, tau, qdd, false));
    }

    #[track_caller]
    fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        specialize!(self.n, |n| self.forward(n, q, qd, tau, qdd, true));
    }

    #[track_caller]
    fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("tau", tau.len(), n);
        check("qdd", qdd.len(), n);
        for (i, out) in qdd.iter_mut().enumerate() {
            let (a, b) = (&self.a[(n + i) * 2 * n..], &self.b[(n + i) * n..]);
            let mut v = 0.0;
            for j in 0..n {
                v += a[j] * q[j] + a[n + j] * qd[j] + b[j] * tau[j];
            }
            *out = v;
        }
    }

    #[track_caller]
    fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
        Self::copy(&self.lambda, lambda, "Λ");
        Self::copy(&self.omega, omega, "Ω");
        Self::copy(&self.stiffness, stiffness, "E");
    }

    #[track_caller]
    fn mass_linear(&self, m: &mut [f64]) {
        Self::copy(&self.mass_linear, m, "M");
    }

    #[track_caller]
    fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
        Self::copy(&self.a, a, "A");
        Self::copy(&self.b, b, "B");
    }

    /// Analytic, in absolute angles: with τ^θ_l = Σ_k M^θ_lk a_k + Σ_k μ_lk sin(φ_l − φ_k) ω_k²
    /// (a = T q̈, ω = T q̇) and τ = Tᵀ τ^θ, ∂τ/∂q = Tᵀ G T and ∂τ/∂q̇ = Tᵀ R T, where for
    /// l ≠ m G_lm = μ_lm [sin(φ_l − φ_m) a_m − cos(φ_l − φ_m) ω_m²], G_ll = −Σ_{m≠l} G_lm,
    /// R_lm = 2 μ_lm sin(φ_l − φ_m) ω_m and R_ll = 0.
    #[track_caller]
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        let n = self.n;
        check("q", q.len(), n);
        check("qd", qd.len(), n);
        check("qdd", qdd.len(), n);
        check("dtau_dq", dtau_dq.len(), n * n);
        check("dtau_dqd", dtau_dqd.len(), n * n);
        with_scratch!(5 * n, |s| {
            let (phi, rest) = s.split_at_mut(n);
            let (w, rest) = rest.split_at_mut(n);
            let (accel, rest) = rest.split_at_mut(n);
            let mut sc = SinCos::split(rest, n);
            self.angles(n, q, phi, &mut sc);
            let (mut wa, mut aa) = (0.0, 0.0);
            for l in 0..n {
                wa += qd[l];
                aa += qdd[l];
                w[l] = wa;
                accel[l] = aa;
            }
            for l in 0..n {
                dtau_dq[l * n + l] = 0.0;
                dtau_dqd[l * n + l] = 0.0;
            }
            for l in 0..n {
                let (sl, cl) = (sc.sin[l], sc.cos[l]);
                for k in l + 1..n {
                    let (sk, ck) = (sc.sin[k], sc.cos[k]);
                    let mu = self.mu[l * n + k];
                    // sin(φ_l − φ_k) and cos(φ_l − φ_k).
                    let (s_lk, c_lk) = (sl * ck - cl * sk, cl * ck + sl * sk);
                    let g_lk = mu * (s_lk * accel[k] - c_lk * w[k] * w[k]);
                    let g_kl = mu * (-s_lk * accel[l] - c_lk * w[l] * w[l]);
                    dtau_dq[l * n + k] = g_lk;
                    dtau_dq[k * n + l] = g_kl;
                    dtau_dq[l * n + l] -= g_lk;
                    dtau_dq[k * n + k] -= g_kl;
                    dtau_dqd[l * n + k] = 2.0 * mu * s_lk * w[k];
                    dtau_dqd[k * n + l] = -2.0 * mu * s_lk * w[l];
                }
            }
        });
        self.congruence(n, dtau_dq);
        self.congruence(n, dtau_dqd);
    }

    /// The rigid derivatives plus E and Ω.
    #[track_caller]
    fn inverse_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        self.inverse_dynamics_derivatives(q, qd, qdd, dtau_dq, dtau_dqd);
        for (d, e) in dtau_dq.iter_mut().zip(&self.stiffness) {
            *d += e;
        }
        for (d, o) in dtau_dqd.iter_mut().zip(&self.omega) {
            *d += o;
        }
    }

    #[track_caller]
    fn forward_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) {
        with_scratch!(dynamics::derivatives::scratch_len(self.n), |s| {
            dynamics::derivatives::forward_dynamics_derivatives(
                self, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, s,
            );
        });
    }

    #[track_caller]
    fn forward_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
    ) {
        with_scratch!(dynamics::derivatives::scratch_len(self.n), |s| {
            dynamics::derivatives::forward_dynamics_hydro_derivatives(
                self, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, s,
            );
        });
    }
}

/// Copies the upper triangle onto the lower, so H is exactly symmetric.
fn symmetrize(n: usize, h: &mut [f64]) {
    for i in 0..n {
        for j in i + 1..n {
            h[j * n + i] = h[i * n + j];
        }
    }
}
