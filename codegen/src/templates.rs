//! The template bodies: the hand-shaped functions of the generated module, H, c, C, the
//! inverse and forward dynamics and the linear model (docs/generator.md §2–§3).
//!
//! Every body is straight-line code built from the absolute-angle form of the chain:
//! M^θ_ll' = μ_ll' cos(θ_l − θ_l') + δ_ll' Ic_l, C^θ_ll' = μ_ll' sin(θ_l − θ_l') ω_l',
//! then H = Tᵀ M^θ T and C = Tᵀ C^θ T by suffix sums, c = Tᵀ c^θ. Each joint's sine and
//! cosine is computed once (joint 1 never: nothing depends on q1) and every relative
//! angle θ_l' − θ_l = q_(l+1) + … + q_l' comes from the shorter one by angle addition.
//!
//! Names in emitted code (1-based): `s{a}`/`c{a}` = sin/cos q_a, `s{a}_{b}`/`c{a}_{b}` =
//! sin/cos(q_a + … + q_b), `w{l}` = ω_l = θ̇_l, `mt{l}_{k}` = μ_lk cos(θ_k − θ_l),
//! `p{l}_{k}` = μ_lk sin(θ_k − θ_l) (l < k), `h{i}_{j}` = H_ij.

use crate::body::Body;
use crate::source::{Source, Table};
use crate::value::{DIV, Val, lit, product, sum};
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

/// Estimated cycles from the call until the joint sines and cosines are ready (the
/// latency of the emitted `sin_cos` kernel on the joint angles).
pub(crate) const SIN_COS: u32 = 26;

fn input(name: &str, i: usize) -> Val {
    let (id, i) = (Ident::new(name, Span::call_site()), lit(i));
    Val::var(quote!(#id[#i]))
}

/// Sines and cosines of every relative angle, indexed `[a][b]` for joints a ≤ b
/// (0-based, 1 ≤ a), i.e. sin/cos(q_a + … + q_b).
struct TrigTable {
    sin: Vec<Vec<Val>>,
    cos: Vec<Vec<Val>>,
    /// `(mc, ms)` = μ_lk (cos, sin) q_k of the prescaled spans, by (l, k).
    scaled: std::collections::HashMap<(usize, usize), (Val, Val)>,
    /// (sin θ_l, cos θ_l) of the absolute angles (`sth{l}`, `cth{l}`), when emitted with
    /// `absolute` (gravity is the only term that depends on q1); empty otherwise.
    absolute: Vec<(Val, Val)>,
}

impl TrigTable {
    /// The relative angles' table; with `absolute`, q1's sine and cosine too and those of
    /// every absolute angle θ_l = q1 + (q2 + … + q_l) by angle addition.
    fn emit(body: &mut Body, n: usize, absolute: bool) -> TrigTable {
        let mut sin = vec![vec![Val::Zero; n]; n];
        let mut cos = vec![vec![Val::Zero; n]; n];
        // One call for every joint angle q2 … qN (nothing but gravity depends on q1), so
        // the helper can evaluate them side by side.
        let first = usize::from(!absolute);
        let mut q1 = None;
        if n > first {
            let pairs: Vec<(Ident, Ident)> = (first..n)
                .map(|a| (format_ident!("s{}", a + 1), format_ident!("c{}", a + 1)))
                .collect();
            let args: Vec<TokenStream> = (first..n)
                .map(|a| {
                    let al = lit(a);
                    quote!(q[#al])
                })
                .collect();
            body.bind_pairs(&pairs, quote!(sin_cos([#(#args),*])));
            for a in first..n {
                let (si, ci) = &pairs[a - first];
                let (sv, cv) = (
                    Val::var_at(quote!(#si), SIN_COS),
                    Val::var_at(quote!(#ci), SIN_COS),
                );
                if a == 0 {
                    q1 = Some((sv, cv));
                } else {
                    sin[a][a] = sv;
                    cos[a][a] = cv;
                }
            }
        }
        for a in 1..n {
            for b in a + 1..n {
                let (sp, cp) = (sin[a][b - 1].clone(), cos[a][b - 1].clone());
                let (sb, cb) = (sin[b][b].clone(), cos[b][b].clone());
                let cv = sum(vec![
                    product(vec![cp.clone(), cb.clone()]),
                    product(vec![sp.clone(), sb.clone()]).negate(),
                ]);
                let sv = sum(vec![product(vec![sp, cb]), product(vec![cp, sb])]);
                cos[a][b] = body.bind(&format!("c{}_{}", a + 1, b + 1), cv);
                sin[a][b] = body.bind(&format!("s{}_{}", a + 1, b + 1), sv);
            }
        }
        let mut table = TrigTable {
            sin,
            cos,
            scaled: std::collections::HashMap::new(),
            absolute: Vec::new(),
        };
        if let Some((s1, c1)) = q1 {
            table.absolute.push((s1.clone(), c1.clone()));
            for l in 1..n {
                let (sp, cp) = (table.sin[1][l].clone(), table.cos[1][l].clone());
                let sv = sum(vec![
                    product(vec![s1.clone(), cp.clone()]),
                    product(vec![c1.clone(), sp.clone()]),
                ]);
                let cv = sum(vec![
                    product(vec![c1.clone(), cp]),
                    product(vec![s1.clone(), sp]).negate(),
                ]);
                let sv = body.bind(&format!("sth{}", l + 1), sv);
                let cv = body.bind(&format!("cth{}", l + 1), cv);
                table.absolute.push((sv, cv));
            }
        }
        table
    }

    /// μ_lk cos(θ_k − θ_l) (or, with `sine`, μ_lk sin(θ_k − θ_l)) for links l < k
    /// (0-based): the span q_(l+1) … q_k.
    ///
    /// A span of three or more joints that ends at the last joint (so no longer span is
    /// built from it) is not formed at all: with A = q_(l+1) + … + q_(k−1),
    /// μ cos(A + q_k) = cos A · (μ cos q_k) − sin A · (μ sin q_k) and
    /// μ sin(A + q_k) = sin A · (μ cos q_k) + cos A · (μ sin q_k), the prescaled
    /// `mc{l}_{k}` = μ cos q_k and `ms{l}_{k}` = μ sin q_k computed while A is still on
    /// its way. Same operation count when both are needed (H with c), one more when
    /// only one is, and the multiplication by μ leaves the longest dependency chain.
    fn scaled(&mut self, body: &mut Body, src: &Source, l: usize, k: usize, sine: bool) -> Val {
        let (a, n) = (l + 1, self.cos.len());
        if k + 1 == n && k >= a + 2 {
            let (mc, ms) = self
                .scaled
                .entry((l, k))
                .or_insert_with(|| {
                    let mu = src.mu(l, k);
                    (
                        body.bind(
                            &format!("mc{}_{}", l + 1, k + 1),
                            product(vec![mu.clone(), self.cos[k][k].clone()]),
                        ),
                        body.bind(
                            &format!("ms{}_{}", l + 1, k + 1),
                            product(vec![mu, self.sin[k][k].clone()]),
                        ),
                    )
                })
                .clone();
            let (ca, sa) = (self.cos[a][k - 1].clone(), self.sin[a][k - 1].clone());
            if sine {
                sum(vec![product(vec![sa, mc]), product(vec![ca, ms])])
            } else {
                sum(vec![product(vec![ca, mc]), product(vec![sa, ms]).negate()])
            }
        } else {
            let t = if sine { &self.sin } else { &self.cos };
            product(vec![src.mu(l, k), t[a][k].clone()])
        }
    }
}

/// M^θ as values: diagonal constants and `mt{l}_{k}` = μ_lk cos(θ_k − θ_l) for l < k.
#[allow(clippy::needless_range_loop)] // symmetric fills index (l, k) and (k, l) together
fn absolute_inertia(
    body: &mut Body,
    src: &Source,
    trig: &mut TrigTable,
    n: usize,
) -> Vec<Vec<Val>> {
    let mut m = vec![vec![Val::Zero; n]; n];
    for l in 0..n {
        m[l][l] = src.diagonal(l);
        for k in l + 1..n {
            let v = trig.scaled(body, src, l, k, false);
            let v = body.bind(&format!("mt{}_{}", l + 1, k + 1), v);
            m[l][k] = v.clone();
            m[k][l] = v;
        }
    }
    m
}

/// `m` with the armature added: diag(I_a) in joint coordinates is T⁻ᵀ diag(I_a) T⁻¹ in
/// absolute angles, tridiagonal and constant, I_a,l + I_a,(l+1) on the diagonal and
/// −I_a,(l+1) at (l, l + 1) and (l + 1, l) (those bound as `ma{l}_{l+1}`). Unchanged
/// without armature.
fn with_armature(body: &mut Body, src: &Source, mut m: Vec<Vec<Val>>) -> Vec<Vec<Val>> {
    let n = m.len();
    let plus = |v: Val, c: f64| match (c, v.constant_value()) {
        (0.0, _) => v,
        (_, Some(x)) => Val::constant(x + c),
        _ => sum(vec![v, Val::constant(c)]),
    };
    for l in 0..n {
        let next = if l + 1 < n { src.armature(l + 1) } else { 0.0 };
        m[l][l] = plus(m[l][l].clone(), src.armature(l) + next);
        if next != 0.0 {
            let v = plus(m[l][l + 1].clone(), -next);
            let v = body.bind(&format!("ma{}_{}", l + 1, l + 2), v);
            m[l][l + 1] = v.clone();
            m[l + 1][l] = v;
        }
    }
    m
}

/// `p{l}_{k}` = μ_lk sin(θ_k − θ_l) for l < k; sin(θ_l − θ_k) = −p.
#[allow(clippy::needless_range_loop)] // symmetric fills index (l, k) and (k, l) together
fn absolute_sines(body: &mut Body, src: &Source, trig: &mut TrigTable, n: usize) -> Vec<Vec<Val>> {
    let mut p = vec![vec![Val::Zero; n]; n];
    for l in 0..n {
        for k in l + 1..n {
            let v = trig.scaled(body, src, l, k, true);
            let v = body.bind(&format!("p{}_{}", l + 1, k + 1), v);
            p[l][k] = v.clone();
            p[k][l] = v.negate();
        }
    }
    p
}

/// Prefix sums ω_l = Σ_(j≤l) x_j of a relative-rate input, bound as `{prefix}{l}`.
fn prefix_sums(body: &mut Body, input_name: &str, prefix: &str, n: usize) -> Vec<Val> {
    let mut out: Vec<Val> = Vec::with_capacity(n);
    for l in 0..n {
        let v = if l == 0 {
            input(input_name, 0)
        } else {
            sum(vec![out[l - 1].clone(), input(input_name, l)])
        };
        out.push(if l == 0 {
            v
        } else {
            body.bind(&format!("{prefix}{}", l + 1), v)
        });
    }
    out
}

/// Suffix sums y_i = Σ_(l≥i) x_l (Tᵀ x), bound as `{prefix}{i}`.
fn suffix_sums(body: &mut Body, x: &[Val], prefix: &str) -> Vec<Val> {
    let n = x.len();
    let mut out = vec![Val::Zero; n];
    for i in (0..n).rev() {
        let v = if i + 1 == n {
            x[i].clone()
        } else {
            sum(vec![x[i].clone(), out[i + 1].clone()])
        };
        out[i] = body.bind(&format!("{prefix}{}", i + 1), v);
    }
    out
}

/// Row suffix sums r_lj = Σ_(k≥j) X_lk (X T, the X T half of Tᵀ X T), bound as
/// `{prefix}{l}_{j}` except the last column, which is X's own.
#[allow(clippy::needless_range_loop)] // r[l][j] is built from r[l][j + 1]
fn row_suffix_sums(body: &mut Body, x: &[Vec<Val>], prefix: &str) -> Vec<Vec<Val>> {
    let n = x.len();
    let mut r = vec![vec![Val::Zero; n]; n];
    for l in 0..n {
        for j in (0..n).rev() {
            let v = if j + 1 == n {
                x[l][j].clone()
            } else {
                sum(vec![x[l][j].clone(), r[l][j + 1].clone()])
            };
            r[l][j] = if j + 1 == n {
                v
            } else {
                body.bind(&format!("{prefix}{}_{}", l + 1, j + 1), v)
            };
        }
    }
    r
}

/// Tᵀ X T for a symmetric X: (Tᵀ X T)_ij = Σ_(l≥i) Σ_(k≥j) X_lk, upper triangle bound
/// as `{prefix}{i}_{j}`; the returned matrix mirrors it.
#[allow(clippy::needless_range_loop)] // symmetric fills index (l, k) and (k, l) together
fn congruence_symmetric(body: &mut Body, x: &[Vec<Val>], prefix: &str) -> Vec<Vec<Val>> {
    let n = x.len();
    let r = row_suffix_sums(body, x, "r");
    // Column suffix sums of r, upper triangle: H_ij = r_ij + H_(i+1)j.
    let mut h = vec![vec![Val::Zero; n]; n];
    for i in (0..n).rev() {
        for j in (i..n).rev() {
            let below = if i + 1 < n {
                h[(i + 1).min(j)][(i + 1).max(j)].clone()
            } else {
                Val::Zero
            };
            h[i][j] = body.bind(
                &format!("{prefix}{}_{}", i + 1, j + 1),
                sum(vec![r[i][j].clone(), below]),
            );
        }
    }
    for i in 0..n {
        for j in 0..i {
            h[i][j] = h[j][i].clone();
        }
    }
    h
}

/// Tᵀ X T for a general X, every entry bound as `{prefix}{i}_{j}`.
#[allow(clippy::needless_range_loop)] // symmetric fills index (l, k) and (k, l) together
fn congruence_general(body: &mut Body, x: &[Vec<Val>], prefix: &str) -> Vec<Vec<Val>> {
    let n = x.len();
    let r = row_suffix_sums(body, x, "r");
    let mut out = vec![vec![Val::Zero; n]; n];
    for j in 0..n {
        for i in (0..n).rev() {
            let v = if i + 1 == n {
                r[i][j].clone()
            } else {
                sum(vec![r[i][j].clone(), out[i + 1][j].clone()])
            };
            out[i][j] = body.bind(&format!("{prefix}{}_{}", i + 1, j + 1), v);
        }
    }
    out
}

/// ω_k², bound as `w{k}_sq`.
fn squares(body: &mut Body, omega: &[Val]) -> Vec<Val> {
    omega
        .iter()
        .enumerate()
        .map(|(k, w)| {
            body.bind(
                &format!("w{}_sq", k + 1),
                product(vec![w.clone(), w.clone()]),
            )
        })
        .collect()
}

/// c^θ_l = Σ_(k≠l) μ_lk sin(θ_l − θ_k) ω_k², from `p` (sin(θ_l − θ_k) μ = −p_lk for l < k)
/// and the squares `sq` of ω.
fn absolute_coriolis(body: &mut Body, p: &[Vec<Val>], sq: &[Val], n: usize) -> Vec<Val> {
    (0..n)
        .map(|l| {
            // μ_lk sin(θ_l − θ_k) = −p[l][k] (p[l][k] holds μ sin(θ_k − θ_l)).
            let terms = (0..n)
                .filter(|&k| k != l)
                .map(|k| product(vec![p[l][k].clone().negate(), sq[k].clone()]))
                .collect();
            body.bind(&format!("ctheta{}", l + 1), sum(terms))
        })
        .collect()
}

fn array1(v: &[Val]) -> TokenStream {
    let e: Vec<TokenStream> = v.iter().map(Val::expr).collect();
    quote!([#(#e),*])
}

fn array2(m: &[Vec<Val>]) -> TokenStream {
    let rows: Vec<TokenStream> = m.iter().map(|r| array1(r)).collect();
    quote!([#(#rows),*])
}

/// The matrix-vector product `m x` as values.
fn matvec(m: &[Vec<Val>], x: &[Val]) -> Vec<Val> {
    m.iter()
        .map(|row| {
            sum(row
                .iter()
                .zip(x)
                .map(|(a, b)| product(vec![a.clone(), b.clone()]))
                .collect())
        })
        .collect()
}

fn table(src: &Source, t: Table, rows: usize, cols: usize) -> Vec<Vec<Val>> {
    (0..rows)
        .map(|i| (0..cols).map(|j| src.table(t, i, j)).collect())
        .collect()
}

fn inputs(name: &str, n: usize) -> Vec<Val> {
    (0..n).map(|i| input(name, i)).collect()
}

/// The unrolled factorization `a = L D Lᵀ` of a symmetric positive definite matrix:
/// unit lower-triangular L and the reciprocals of the pivots of D.
struct Ldlt {
    /// L below the diagonal (`l[i][j]`, i > j; zero elsewhere).
    l: Vec<Vec<Val>>,
    /// 1 / D_j.
    rd: Vec<Val>,
}

impl Ldlt {
    /// Factors `a` (unrolled; names `{prefix}d{j}`, `{prefix}rd{j}`, `{prefix}ld{i}_{j}`,
    /// `{prefix}l{i}_{j}`, 1-based). Divisions only for the reciprocals of the pivots of
    /// D that are not parameter-only constants.
    ///
    /// Column j first forms `ld{i}_{j}` = L_ij D_j = a_ij − Σ_(k<j) L_ik · ld{j}_{k}, then
    /// L_ij = ld{i}_{j} / D_j: the next pivots need only the `ld`, which do not wait for
    /// the reciprocal, and no multiplication by D_j is spent undoing a division by it.
    fn factor(body: &mut Body, a: &[Vec<Val>], prefix: &str) -> Ldlt {
        let n = a.len();
        let mut l = vec![vec![Val::Zero; n]; n];
        let mut ld = vec![vec![Val::Zero; n]; n]; // L_ik · D_k
        let mut rd: Vec<Val> = Vec::with_capacity(n); // 1 / D_j
        for j in 0..n {
            let mut dterms = vec![a[j][j].clone()];
            for k in 0..j {
                dterms.push(product(vec![l[j][k].clone(), ld[j][k].clone()]).negate());
            }
            let d = sum(dterms);
            // A parameter-only pivot (the first of M^θ in baked mode) folds to a literal.
            let r = if let Some(v) = d.constant_value() {
                Val::constant(1.0 / v)
            } else {
                let d = body.bind(&format!("{prefix}d{}", j + 1), d);
                let de = d.expr();
                body.bind(
                    &format!("{prefix}rd{}", j + 1),
                    Val::var_at(quote!(1.0 / #de), d.ready() + DIV),
                )
            };
            rd.push(r.clone());
            for i in j + 1..n {
                let mut t = vec![a[i][j].clone()];
                for k in 0..j {
                    t.push(product(vec![l[i][k].clone(), ld[j][k].clone()]).negate());
                }
                let ldij = body.bind(&format!("{prefix}ld{}_{}", i + 1, j + 1), sum(t));
                let lij = body.bind(
                    &format!("{prefix}l{}_{}", i + 1, j + 1),
                    product(vec![ldij.clone(), r.clone()]),
                );
                l[i][j] = lij;
                ld[i][j] = ldij;
            }
        }
        Ldlt { l, rd }
    }

    /// x with `a x = rhs`: L y = rhs forward (`y{i}`), then Lᵀ x = D⁻¹ y back (`x{i}`).
    fn solve(&self, body: &mut Body, rhs: &[Val]) -> Vec<Val> {
        let (l, rd, n) = (&self.l, &self.rd, self.rd.len());
        let mut y: Vec<Val> = Vec::with_capacity(n);
        for i in 0..n {
            let mut t = vec![rhs[i].clone()];
            for k in 0..i {
                t.push(product(vec![l[i][k].clone(), y[k].clone()]).negate());
            }
            y.push(body.bind(&format!("y{}", i + 1), sum(t)));
        }
        let mut x = vec![Val::Zero; n];
        for i in (0..n).rev() {
            let mut t = vec![product(vec![y[i].clone(), rd[i].clone()])];
            for k in i + 1..n {
                t.push(product(vec![l[k][i].clone(), x[k].clone()]).negate());
            }
            x[i] = body.bind(&format!("x{}", i + 1), sum(t));
        }
        x
    }

    /// a⁻¹ = L⁻ᵀ D⁻¹ L⁻¹, symmetric (rows and columns 0-based): `li{i}_{j}` = (L⁻¹)_ij
    /// by forward substitution on the unit columns, then `ai{i}_{j}` (i ≥ j) =
    /// Σ_(k ≥ i) (L⁻¹)_ki D_k⁻¹ (L⁻¹)_kj. No division beyond the factorization's.
    #[allow(clippy::needless_range_loop)] // symmetric fill indexes (i, j) and (j, i)
    fn inverse(&self, body: &mut Body) -> Vec<Vec<Val>> {
        let (l, rd, n) = (&self.l, &self.rd, self.rd.len());
        let mut li = vec![vec![Val::Zero; n]; n];
        for j in 0..n {
            li[j][j] = Val::constant(1.0);
            for i in j + 1..n {
                let t = (j..i)
                    .map(|k| product(vec![l[i][k].clone(), li[k][j].clone()]).negate())
                    .collect();
                li[i][j] = body.bind(&format!("li{}_{}", i + 1, j + 1), sum(t));
            }
        }
        let mut inv = vec![vec![Val::Zero; n]; n];
        for i in 0..n {
            for j in 0..=i {
                let t = (i..n)
                    .map(|k| product(vec![li[k][i].clone(), rd[k].clone(), li[k][j].clone()]))
                    .collect();
                let v = body.bind(&format!("ai{}_{}", i + 1, j + 1), sum(t));
                inv[j][i] = v.clone();
                inv[i][j] = v;
            }
        }
        inv
    }
}

/// What the forward solve leaves bound: q̈ and θ̈, the factorization of M^θ (+ Λ^θ), and
/// the pieces of M^θ and c^θ the derivatives read again.
struct ForwardSolve {
    /// q̈ = T⁻¹ θ̈.
    qdd: Vec<Val>,
    /// θ̈, the absolute angular accelerations.
    theta: Vec<Val>,
    /// L D Lᵀ of the solved matrix.
    factors: Ldlt,
    /// M^θ without Λ^θ: μ_lk cos(θ_k − θ_l) off the diagonal.
    cosines: Vec<Vec<Val>>,
    /// μ_lk sin(θ_k − θ_l) (antisymmetric).
    sines: Vec<Vec<Val>>,
    /// ω = T q̇.
    omega: Vec<Val>,
    /// ω_k².
    squares: Vec<Val>,
    /// (sin θ_l, cos θ_l), with gravity.
    absolute: Vec<(Val, Val)>,
    /// The smooth joint friction and its smooth signs.
    friction: Friction,
}

/// The joint friction τ_f,i = d_i q̇_i + f_i σ(q̇_i) as values, with the signs σ(q̇_i)
/// (`sgn{i}`; zero where f_i = 0).
struct Friction {
    torque: Vec<Val>,
    sign: Vec<Val>,
}

/// The generated functions' names and bodies. Each returns (body statements, result).
pub struct Emitter<'a> {
    /// Link count N.
    pub n: usize,
    /// Constants' source.
    pub src: Source<'a>,
}

impl Emitter<'_> {
    fn inertia_values(&self, body: &mut Body) -> Vec<Vec<Val>> {
        let mut trig = TrigTable::emit(body, self.n, false);
        let m = absolute_inertia(body, &self.src, &mut trig, self.n);
        let m = with_armature(body, &self.src, m);
        congruence_symmetric(body, &m, "h")
    }

    fn coriolis_values(&self, body: &mut Body, trig: &mut TrigTable) -> Vec<Val> {
        let omega = prefix_sums(body, "qd", "w", self.n);
        let p = absolute_sines(body, &self.src, trig, self.n);
        let sq = squares(body, &omega);
        let ct = absolute_coriolis(body, &p, &sq, self.n);
        suffix_sums(body, &ct, "cv")
    }

    /// H(q).
    pub fn inertia(&self) -> TokenStream {
        let mut b = Body::new();
        let h = self.inertia_values(&mut b);
        b.finish(array2(&h))
    }

    /// (H(q), c(q, q̇)) sharing one trigonometric table: what a controller or simulator
    /// needs per step, at the cost of one set of `sin_cos` calls.
    pub fn inertia_and_coriolis(&self) -> TokenStream {
        let mut b = Body::new();
        let mut trig = TrigTable::emit(&mut b, self.n, false);
        let m = absolute_inertia(&mut b, &self.src, &mut trig, self.n);
        let m = with_armature(&mut b, &self.src, m);
        let h = congruence_symmetric(&mut b, &m, "h");
        let c = self.coriolis_values(&mut b, &mut trig);
        let (h, c) = (array2(&h), array1(&c));
        b.finish(quote!((#h, #c)))
    }

    /// c(q, q̇).
    pub fn coriolis(&self) -> TokenStream {
        let mut b = Body::new();
        let mut trig = TrigTable::emit(&mut b, self.n, false);
        let c = self.coriolis_values(&mut b, &mut trig);
        b.finish(array1(&c))
    }

    /// C(q, q̇) = Tᵀ C^θ T with C^θ_lk = μ_lk sin(θ_l − θ_k) ω_k.
    pub fn coriolis_matrix(&self) -> TokenStream {
        let mut b = Body::new();
        let n = self.n;
        let mut trig = TrigTable::emit(&mut b, n, false);
        let omega = prefix_sums(&mut b, "qd", "w", n);
        let p = absolute_sines(&mut b, &self.src, &mut trig, n);
        let ct: Vec<Vec<Val>> = (0..n)
            .map(|l| {
                (0..n)
                    .map(|k| {
                        if k == l {
                            Val::Zero
                        } else {
                            product(vec![p[l][k].clone().negate(), omega[k].clone()])
                        }
                    })
                    .collect()
            })
            .collect();
        let ct: Vec<Vec<Val>> = ct
            .into_iter()
            .enumerate()
            .map(|(l, row)| {
                row.into_iter()
                    .enumerate()
                    .map(|(k, v)| b.bind(&format!("ct{}_{}", l + 1, k + 1), v))
                    .collect()
            })
            .collect();
        let c = congruence_general(&mut b, &ct, "cm");
        b.finish(array2(&c))
    }

    /// τ^θ = M^θ θ̈ + c^θ + g^θ, then τ = Tᵀ τ^θ + τ_f(q̇) (the exact Coulomb law); with
    /// `hydro`, + Λ q̈ + Ω q̇ + E q. Without gravity or friction g^θ and τ_f are absent.
    pub fn inverse_dynamics(&self, hydro: bool) -> TokenStream {
        let mut b = Body::new();
        let n = self.n;
        let mut trig = TrigTable::emit(&mut b, n, self.src.has_gravity());
        let m = absolute_inertia(&mut b, &self.src, &mut trig, n);
        let m = with_armature(&mut b, &self.src, m);
        let omega = prefix_sums(&mut b, "qd", "w", n);
        let p = absolute_sines(&mut b, &self.src, &mut trig, n);
        let sq = squares(&mut b, &omega);
        let ct = absolute_coriolis(&mut b, &p, &sq, n);
        let gth = self.gravity_theta(&mut b, &trig);
        let alpha = prefix_sums(&mut b, "qdd", "wd", n);
        let mta = matvec(&m, &alpha);
        let tt: Vec<Val> = (0..n)
            .map(|l| {
                b.bind(
                    &format!("tau_theta{}", l + 1),
                    sum(vec![mta[l].clone(), ct[l].clone(), gth[l].clone()]),
                )
            })
            .collect();
        let mut tau = suffix_sums(&mut b, &tt, "tau_rigid");
        let friction = self.joint_friction_values(&mut b, false);
        for (t, f) in tau.iter_mut().zip(&friction.torque) {
            *t = sum(vec![t.clone(), f.clone()]);
        }
        if hydro {
            let lq = matvec(&table(&self.src, Table::Lambda, n, n), &inputs("qdd", n));
            let oq = matvec(&table(&self.src, Table::Omega, n, n), &inputs("qd", n));
            let eq = matvec(&table(&self.src, Table::Stiffness, n, n), &inputs("q", n));
            tau = (0..n)
                .map(|i| {
                    sum(vec![
                        tau[i].clone(),
                        lq[i].clone(),
                        oq[i].clone(),
                        eq[i].clone(),
                    ])
                })
                .collect();
        }
        b.finish(array1(&tau))
    }

    /// q̈ = H⁻¹ (τ − c) by unrolled LDLᵀ; with `hydro`, (H + Λ)⁻¹ (τ − c − Ω q̇ − E q).
    ///
    /// Solved in absolute angles: with H = Tᵀ M^θ T, c = Tᵀ c^θ and θ̈ = T q̈ the system
    /// is M^θ θ̈ = T⁻ᵀ τ − c^θ (plus Λ^θ = T⁻ᵀ Λ T⁻¹ on the left and −Ω^θ q̇ − E^θ q,
    /// Ω^θ = T⁻ᵀ Ω, E^θ = T⁻ᵀ E, on the right with `hydro`), then q̈ = T⁻¹ θ̈. T⁻¹ and
    /// T⁻ᵀ only difference consecutive entries, so neither H nor c is assembled, and
    /// M^θ has a parameter-only diagonal (its first pivot is a constant).
    pub fn forward_dynamics(&self, hydro: bool) -> TokenStream {
        let mut b = Body::new();
        let solved = self.forward_solve(&mut b, hydro);
        b.finish(array1(&solved.qdd))
    }

    /// The forward dynamics and its derivatives (docs/model.md §15, docs/generator.md §8):
    /// (q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) of [`Emitter::forward_dynamics`]'s system (M = H, or
    /// H + Λ with Ω and E when `hydro`), q̈ as there and everything else from the same
    /// factorization and the same sines and cosines.
    ///
    /// In absolute angles τ^θ_l = Σ_k M^θ_lk θ̈_k + Σ_k μ_lk sin(θ_l − θ_k) ω_k², so
    /// ∂τ^θ/∂θ = G with G_lm = μ_lm [sin(θ_l − θ_m) θ̈_m − cos(θ_l − θ_m) ω_m²] (l ≠ m),
    /// G_ll = −Σ_(m≠l) G_lm, and ∂τ^θ/∂ω = R with R_lm = 2 μ_lm sin(θ_l − θ_m) ω_m,
    /// R_ll = 0; τ = Tᵀ τ^θ gives ∂τ/∂q = Tᵀ G T and ∂τ/∂q̇ = Tᵀ R T. With
    /// M⁻¹ = T⁻¹ W T⁻ᵀ (W = (M^θ)⁻¹ from [`Ldlt::inverse`]) the Tᵀ cancels:
    /// ∂q̈/∂q = −T⁻¹ W (G T + E^θ), ∂q̈/∂q̇ = −T⁻¹ W (R T + Ω^θ), ∂q̈/∂τ = T⁻¹ W T⁻ᵀ
    /// (E^θ = T⁻ᵀ E, Ω^θ = T⁻ᵀ Ω, the forward solve's own tables). Names: `g{l}_{m}`,
    /// `rr{l}_{m}` (G, R), `gt…`, `rt…` (times T, plus the EBT table), `nw{i}_{j}`
    /// (−T⁻¹ W), `dqdd_dq…`, `dqdd_dqd…`, `minv…`.
    #[allow(clippy::needless_range_loop)] // matrices are filled by (row, column)
    pub fn forward_dynamics_derivatives(&self, hydro: bool) -> TokenStream {
        let mut b = Body::new();
        let n = self.n;
        let f = self.forward_solve(&mut b, hydro);
        let w = f.factors.inverse(&mut b);
        // μ_lm sin(θ_l − θ_m) = −p[l][m] and μ_lm cos(θ_l − θ_m) = mt[l][m] (l ≠ m).
        let (mut g, mut r) = (vec![vec![Val::Zero; n]; n], vec![vec![Val::Zero; n]; n]);
        for l in 0..n {
            for m in (0..n).filter(|&m| m != l) {
                let sine = f.sines[l][m].clone().negate();
                g[l][m] = b.bind(
                    &format!("g{}_{}", l + 1, m + 1),
                    sum(vec![
                        product(vec![sine.clone(), f.theta[m].clone()]),
                        product(vec![f.cosines[l][m].clone(), f.squares[m].clone()]).negate(),
                    ]),
                );
                r[l][m] = b.bind(
                    &format!("rr{}_{}", l + 1, m + 1),
                    product(vec![Val::constant(2.0), sine, f.omega[m].clone()]),
                );
            }
            let mut diagonal: Vec<Val> = (0..n)
                .filter(|&m| m != l)
                .map(|m| g[l][m].clone().negate())
                .collect();
            // Gravity's K^θ is diagonal: ∂g^θ_l/∂θ_l.
            diagonal.push(self.gravity_stiffness_theta(&f.absolute, l));
            g[l][l] = b.bind(&format!("g{}_{}", l + 1, l + 1), sum(diagonal));
        }
        // X T plus the EBT table ((X T)_ij = Σ_(k≥j) X_ik, row suffix sums).
        let times_t = |b: &mut Body, x: &[Vec<Val>], extra: Table, name: &str| {
            let mut xt = row_suffix_sums(b, x, &format!("{name}s"));
            if hydro {
                let extra = table(&self.src, extra, n, n);
                for (i, row) in xt.iter_mut().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        let with = sum(vec![v.clone(), extra[i][j].clone()]);
                        *v = b.bind(&format!("{name}{}_{}", i + 1, j + 1), with);
                    }
                }
            }
            xt
        };
        let gt = times_t(&mut b, &g, Table::StiffnessTheta, "gt");
        let mut rt = times_t(&mut b, &r, Table::OmegaTheta, "rt");
        // The friction's slope δ_i = d_i + f_i σ'(q̇_i), σ' = (1 − σ²)/ω_s, enters as
        // T⁻ᵀ diag(δ): δ_l at (l, l) and −δ_(l+1) at (l, l + 1).
        let slope: Vec<Val> = (0..n)
            .map(|i| self.friction_slope(&mut b, &f.friction, i))
            .collect();
        for l in 0..n {
            let mut add = |b: &mut Body, j: usize, v: Val| {
                if !matches!(v, Val::Zero) {
                    let with = sum(vec![rt[l][j].clone(), v]);
                    rt[l][j] = b.bind(&format!("rtf{}_{}", l + 1, j + 1), with);
                }
            };
            add(&mut b, l, slope[l].clone());
            if l + 1 < n {
                add(&mut b, l + 1, slope[l + 1].clone().negate());
            }
        }
        // −T⁻¹ W: row i is W_(i−1) − W_i.
        let nw: Vec<Vec<Val>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let mut t = vec![w[i][j].clone().negate()];
                        if i > 0 {
                            t.push(w[i - 1][j].clone());
                        }
                        b.bind(&format!("nw{}_{}", i + 1, j + 1), sum(t))
                    })
                    .collect()
            })
            .collect();
        let times = |b: &mut Body, x: &[Vec<Val>], name: &str| -> Vec<Vec<Val>> {
            (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| {
                            let t = (0..n)
                                .map(|k| product(vec![nw[i][k].clone(), x[k][j].clone()]))
                                .collect();
                            b.bind(&format!("{name}{}_{}", i + 1, j + 1), sum(t))
                        })
                        .collect()
                })
                .collect()
        };
        let dq = times(&mut b, &gt, "dqdd_dq");
        let dqd = times(&mut b, &rt, "dqdd_dqd");
        // M⁻¹ = −(−T⁻¹ W) T⁻ᵀ: column j is nw_(j−1) − nw_j (symmetric).
        let mut minv = vec![vec![Val::Zero; n]; n];
        for i in 0..n {
            for j in 0..=i {
                let mut t = vec![nw[i][j].clone().negate()];
                if j > 0 {
                    t.push(nw[i][j - 1].clone());
                }
                let v = b.bind(&format!("minv{}_{}", i + 1, j + 1), sum(t));
                minv[j][i] = v.clone();
                minv[i][j] = v;
            }
        }
        let (qdd, dq, dqd, minv) = (array1(&f.qdd), array2(&dq), array2(&dqd), array2(&minv));
        b.finish(quote!((#qdd, #dq, #dqd, #minv)))
    }

    /// The solve of [`Emitter::forward_dynamics`] into `b`: q̈ and the factorization of
    /// M^θ (plus Λ^θ with `hydro`).
    fn forward_solve(&self, b: &mut Body, hydro: bool) -> ForwardSolve {
        let n = self.n;
        let mut trig = TrigTable::emit(b, n, self.src.has_gravity());
        let m = absolute_inertia(b, &self.src, &mut trig, n);
        let cosines = m.clone();
        let mut m = with_armature(b, &self.src, m);
        let omega = prefix_sums(b, "qd", "w", n);
        let p = absolute_sines(b, &self.src, &mut trig, n);
        let squares = squares(b, &omega);
        let ct = absolute_coriolis(b, &p, &squares, n);
        let gth = self.gravity_theta(b, &trig);
        let friction = self.joint_friction_values(b, true);
        // (T⁻ᵀ τ')_l = τ'_l − τ'_(l+1) of the net torque τ' = τ − τ_f.
        let net = |l: usize| vec![input("tau", l), friction.torque[l].clone().negate()];
        let mut rhs: Vec<Val> = (0..n)
            .map(|l| {
                let mut t = net(l);
                if l + 1 < n {
                    t.extend(net(l + 1).into_iter().map(Val::negate));
                }
                t.push(ct[l].clone().negate());
                t.push(gth[l].clone().negate());
                sum(t)
            })
            .collect();
        if hydro {
            let lam = table(&self.src, Table::LambdaTheta, n, n);
            for l in 0..n {
                for k in 0..n {
                    m[l][k] = sum(vec![m[l][k].clone(), lam[l][k].clone()]);
                }
            }
            let oq = matvec(&table(&self.src, Table::OmegaTheta, n, n), &inputs("qd", n));
            let eq = matvec(
                &table(&self.src, Table::StiffnessTheta, n, n),
                &inputs("q", n),
            );
            for l in 0..n {
                rhs[l] = sum(vec![
                    rhs[l].clone(),
                    oq[l].clone().negate(),
                    eq[l].clone().negate(),
                ]);
            }
        }
        let rhs: Vec<Val> = rhs
            .into_iter()
            .enumerate()
            .map(|(l, v)| b.bind(&format!("rhs{}", l + 1), v))
            .collect();
        let factors = Ldlt::factor(b, &m, "");
        let theta = factors.solve(b, &rhs);
        // q̈ = T⁻¹ θ̈: q̈_1 = θ̈_1, q̈_l = θ̈_l − θ̈_(l−1).
        let qdd: Vec<Val> = (0..n)
            .map(|l| {
                if l == 0 {
                    theta[0].clone()
                } else {
                    sum(vec![theta[l].clone(), theta[l - 1].clone().negate()])
                }
            })
            .collect();
        ForwardSolve {
            qdd,
            theta,
            factors,
            cosines,
            sines: p,
            omega,
            squares,
            absolute: trig.absolute,
            friction,
        }
    }

    /// Model F: q̈ = A₂₁ q + A₂₂ q̇ + B₂ (τ − g(0)) (the lower block rows of A and B; g(0) is
    /// zero without gravity).
    pub fn forward_dynamics_linear(&self) -> TokenStream {
        let n = self.n;
        let a = table(&self.src, Table::A, 2 * n, 2 * n);
        let bm = table(&self.src, Table::B, 2 * n, n);
        let q = inputs("q", n);
        let qd = inputs("qd", n);
        let tau = inputs("tau", n);
        let out: Vec<Val> = (0..n)
            .map(|i| {
                let row = &a[n + i];
                let mut t: Vec<Val> = (0..n)
                    .map(|j| product(vec![row[j].clone(), q[j].clone()]))
                    .collect();
                t.extend((0..n).map(|j| product(vec![row[n + j].clone(), qd[j].clone()])));
                // B (τ − g(0)): the constant of the first-order model with gravity.
                t.extend((0..n).map(|j| {
                    let net = sum(vec![tau[j].clone(), self.src.gravity_at_zero(j).negate()]);
                    product(vec![bm[n + i][j].clone(), net])
                }));
                sum(t)
            })
            .collect();
        array1(&out)
    }

    /// g^θ_l = α_l sin θ_l + β_l cos θ_l (`gth{l}`): gravity and buoyancy in absolute
    /// angles (docs/model.md §13), all zero without gravity.
    fn gravity_theta(&self, body: &mut Body, trig: &TrigTable) -> Vec<Val> {
        (0..self.n)
            .map(|l| {
                if !self.src.has_gravity() {
                    return Val::Zero;
                }
                let ([alpha, beta], (sin, cos)) = (self.src.gravity(l), trig.absolute[l].clone());
                let v = sum(vec![product(vec![alpha, sin]), product(vec![beta, cos])]);
                body.bind(&format!("gth{}", l + 1), v)
            })
            .collect()
    }

    /// K^θ_ll = ∂g^θ_l/∂θ_l = α_l cos θ_l − β_l sin θ_l, zero without gravity.
    fn gravity_stiffness_theta(&self, absolute: &[(Val, Val)], l: usize) -> Val {
        if !self.src.has_gravity() {
            return Val::Zero;
        }
        let ([alpha, beta], (sin, cos)) = (self.src.gravity(l), absolute[l].clone());
        sum(vec![
            product(vec![alpha, cos]),
            product(vec![beta, sin]).negate(),
        ])
    }

    /// τ_f,i = d_i q̇_i + f_i σ(q̇_i) (`tf{i}`), σ the exact sign (`coulomb_sign`, what a
    /// torque measurement sees) or, with `smooth`, the smooth law of simulation
    /// (`smooth_sign`, tanh(q̇/ω_s)); zero without friction.
    fn joint_friction_values(&self, body: &mut Body, smooth: bool) -> Friction {
        let function = if smooth {
            quote!(smooth_sign)
        } else {
            quote!(coulomb_sign)
        };
        let mut out = Friction {
            torque: Vec::new(),
            sign: Vec::new(),
        };
        for i in 0..self.n {
            let f = self.src.friction(i);
            let sign = if matches!(f, Val::Zero) {
                Val::Zero
            } else {
                let qd = lit(i);
                body.bind(
                    &format!("sgn{}", i + 1),
                    Val::var(quote!(#function(qd[#qd]))),
                )
            };
            let v = sum(vec![
                product(vec![self.src.damping(i), input("qd", i)]),
                product(vec![f, sign.clone()]),
            ]);
            out.torque.push(if matches!(v, Val::Zero) {
                v
            } else {
                body.bind(&format!("tf{}", i + 1), v)
            });
            out.sign.push(sign);
        }
        out
    }

    /// δ_i = ∂τ_f,i/∂q̇_i of the smooth law, d_i + f_i (1 − σ_i²)/ω_s (`dtf{i}`).
    fn friction_slope(&self, body: &mut Body, friction: &Friction, i: usize) -> Val {
        let f = self.src.friction_value(i);
        let coulomb = if f == 0.0 {
            Val::Zero
        } else {
            let sigma = friction.sign[i].clone();
            let one_minus = sum(vec![
                Val::constant(1.0),
                product(vec![sigma.clone(), sigma]).negate(),
            ]);
            let scale = f / dynamics::loads::FRICTION_SMOOTHING_RATE;
            product(vec![Val::constant(scale), one_minus])
        };
        let v = sum(vec![self.src.damping(i), coulomb]);
        if matches!(v, Val::Zero) || v.constant_value().is_some() {
            v
        } else {
            body.bind(&format!("dtf{}", i + 1), v)
        }
    }

    /// g(q) = Tᵀ g^θ, N·m: the torque that holds the chain still against gravity and
    /// buoyancy.
    pub fn gravity(&self) -> TokenStream {
        let mut b = Body::new();
        let trig = TrigTable::emit(&mut b, self.n, self.src.has_gravity());
        let gth = self.gravity_theta(&mut b, &trig);
        let g = suffix_sums(&mut b, &gth, "grav");
        b.finish(array1(&g))
    }

    /// ∂g/∂q = Tᵀ K^θ T, N·m/rad: entry (i, j) is Σ_(l ≥ max(i, j)) K^θ_ll.
    pub fn gravity_stiffness(&self) -> TokenStream {
        let mut b = Body::new();
        let n = self.n;
        let trig = TrigTable::emit(&mut b, n, self.src.has_gravity());
        let m = self.gravity_stiffness_values(&mut b, &trig.absolute);
        b.finish(array2(&m))
    }

    /// ∂g/∂q = Tᵀ K^θ T from the absolute angles' sines and cosines: `kth{l}` = K^θ_ll,
    /// their suffix sums `kg{i}`, and entry (i, j) the sum from max(i, j).
    fn gravity_stiffness_values(&self, body: &mut Body, absolute: &[(Val, Val)]) -> Vec<Vec<Val>> {
        let n = self.n;
        let k: Vec<Val> = (0..n)
            .map(|l| {
                let v = self.gravity_stiffness_theta(absolute, l);
                body.bind(&format!("kth{}", l + 1), v)
            })
            .collect();
        let s = suffix_sums(body, &k, "kg");
        (0..n)
            .map(|i| (0..n).map(|j| s[i.max(j)].clone()).collect())
            .collect()
    }

    /// τ_f(q̇) with the exact Coulomb law, N·m: what inverse dynamics adds.
    pub fn joint_friction(&self) -> TokenStream {
        let mut b = Body::new();
        let f = self.joint_friction_values(&mut b, false);
        b.finish(array1(&f.torque))
    }

    /// The joints' viscous damping coefficients d_i, N·m·s/rad, as an array expression.
    pub fn joint_damping(&self) -> TokenStream {
        let d: Vec<Val> = (0..self.n).map(|i| self.src.damping(i)).collect();
        array1(&d)
    }

    /// What the loads add to the inverse dynamics' derivatives, into `body`: ∂g/∂q =
    /// Tᵀ K^θ T (entry (i, j) the suffix sum of K^θ from max(i, j)) and diag(d) on
    /// ∂τ/∂q̇ (the exact Coulomb law has no slope away from q̇_i = 0 and is taken as
    /// having none there). The joint angles' sines and cosines come from one `sin_cos`
    /// call of their own (`ls{l}`, `lc{l}`) and the absolute angles' by angle addition
    /// (`sth{l}`, `cth{l}`), so that they can follow any body without a clash of names.
    pub(crate) fn inverse_load_derivatives(&self, body: &mut Body) -> (Vec<Vec<Val>>, Vec<Val>) {
        let n = self.n;
        let stiffness = if self.src.has_gravity() {
            let pairs: Vec<(Ident, Ident)> = (0..n)
                .map(|l| (format_ident!("ls{}", l + 1), format_ident!("lc{}", l + 1)))
                .collect();
            let args: Vec<TokenStream> = (0..n)
                .map(|l| {
                    let l = lit(l);
                    quote!(q[#l])
                })
                .collect();
            body.bind_pairs(&pairs, quote!(sin_cos([#(#args),*])));
            let mut absolute: Vec<(Val, Val)> = Vec::with_capacity(n);
            for (l, (s, c)) in pairs.iter().enumerate() {
                let (s, c) = (
                    Val::var_at(quote!(#s), SIN_COS),
                    Val::var_at(quote!(#c), SIN_COS),
                );
                absolute.push(if l == 0 {
                    (s, c)
                } else {
                    let (sp, cp) = absolute[l - 1].clone();
                    let sv = sum(vec![
                        product(vec![sp.clone(), c.clone()]),
                        product(vec![cp.clone(), s.clone()]),
                    ]);
                    let cv = sum(vec![product(vec![cp, c]), product(vec![sp, s]).negate()]);
                    (
                        body.bind(&format!("sth{}", l + 1), sv),
                        body.bind(&format!("cth{}", l + 1), cv),
                    )
                });
            }
            self.gravity_stiffness_values(body, &absolute)
        } else {
            vec![vec![Val::Zero; n]; n]
        };
        (stiffness, (0..n).map(|i| self.src.damping(i)).collect())
    }

    /// A constant matrix as an array expression.
    pub fn constant_matrix(&self, t: Table, rows: usize, cols: usize) -> TokenStream {
        array2(&table(&self.src, t, rows, cols))
    }
}
