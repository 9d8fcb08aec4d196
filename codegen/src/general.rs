//! The general emission path: any matrix of Poisson series in the joint angles, rates,
//! accelerations and parameters becomes one straight-line, allocation-free, panic-free
//! function (docs/generator.md §14).
//!
//! 1. Each entry is split by its state part ([`Series::group_by`] on the rate and
//!    acceleration symbols): Σ (parameter series) × (monomial in q̇, q̈) × cos/sin(k·q).
//! 2. Each parameter series becomes one constant: a literal in baked mode, an entry of the
//!    run-time `Params`' `general` table (computed once by `Params::new`) otherwise.
//!    Constants equal up to sign are stored once.
//! 3. The entry is written as Σ over its harmonics of trig × (Σ constant × monomial), so
//!    each harmonic multiplies once, into a hash-consed DAG shared by all entries: equal
//!    subexpressions (a repeated monomial, a symmetric entry) exist once.
//! 4. The sines and cosines come from one batched `sin_cos` call over the joint angles
//!    that occur; every harmonic is built from shorter ones by angle addition (removing
//!    one unit of its last angle each time), so contiguous sums reuse their prefixes.
//! 5. The DAG is emitted with the templates' value machinery ([`crate::value`]): common
//!    subexpressions bound once, sums associated by estimated latency, products meeting
//!    sums fused into multiply-adds.
//!
//! The identification regressors (docs/model.md §12) come from here: their entries are
//! polynomials in the link lengths times the state, and the swimming speed U is a state
//! input too (the argument `u`), since identification data are taken at several speeds.

use crate::body::Body;
use crate::templates::SIN_COS;
use crate::value::{Val, lit, product, sum};
use crate::{EmitError, GeneralFunction};
use models::Bindings;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use symbolic::expr::{ExprId, Node, Pool, Program};
use symbolic::mechanics::base_parameters::BaseParameters;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::derivatives::{Derivatives, TorqueJacobians};
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::floating::FloatingDynamics;
use symbolic::mechanics::lagrange::Dynamics as Lagrange;
use symbolic::mechanics::regressor::Regressor;
use symbolic::{Harmonic, Matrix, Monomial, Rational, Series, Symbol, Term, Trig};

/// A matrix to emit: its entries, which symbols are joint rates and accelerations, and
/// its documentation.
pub struct Derived {
    /// The function's name.
    pub name: String,
    /// Its doc comment (what it means physically, and its unit).
    pub doc: String,
    /// The entries (rows × columns; a single column is emitted as a vector).
    pub matrix: Matrix<Series>,
    /// Symbols standing for q̇_j (index j).
    pub rates: Vec<Symbol>,
    /// Symbols standing for q̈_j (index j).
    pub accels: Vec<Symbol>,
    /// Symbols standing for q_j itself where an entry is linear in the angle rather than
    /// a function of its sine and cosine (index j; the EBT stiffness term E q).
    pub angles: Vec<Symbol>,
    /// The symbol of the swimming speed U where the function takes it as its argument
    /// `u: f64` (m/s) instead of a parameter (the regressors); `None` binds U with the
    /// other parameters.
    pub speed: Option<Symbol>,
    /// Into how many equal column blocks the matrix is split on return: 1 returns the
    /// matrix, 2 (the derivatives' [∂τ/∂q | ∂τ/∂q̇]) a pair of N × N matrices.
    pub blocks: usize,
}

/// The derivations the general path's matrices come from, each derived once on first use
/// (the Lagrangian tables; the regressor and its exact base parameters).
pub struct Sources<'a> {
    chain: &'a Chain,
    hydro: &'a Hydrodynamics,
    lagrange: Option<Lagrange>,
    identification: Option<(Regressor, BaseParameters)>,
}

impl<'a> Sources<'a> {
    /// The sources of `chain` (relative angles) with its discrete EBT `hydro`.
    pub fn new(chain: &'a Chain, hydro: &'a Hydrodynamics) -> Sources<'a> {
        Sources {
            chain,
            hydro,
            lagrange: None,
            identification: None,
        }
    }

    fn lagrange(&mut self) -> &Lagrange {
        let chain = self.chain;
        self.lagrange.get_or_insert_with(|| Lagrange::derive(chain))
    }

    /// The regressor Y and its exact base parameters (docs/model.md §12.1–§12.2).
    ///
    /// # Errors
    ///
    /// [`EmitError::Derivation`] if the derivation fails (an internal invariant).
    pub fn identification(&mut self) -> Result<&(Regressor, BaseParameters), EmitError> {
        if self.identification.is_none() {
            let y = Regressor::derive(self.chain)
                .map_err(|e| EmitError::Derivation(format!("regressor: {e}")))?;
            let base = BaseParameters::of(&y)
                .map_err(|e| EmitError::Derivation(format!("base parameters: {e}")))?;
            self.identification = Some((y, base));
        }
        Ok(self.identification.as_ref().expect("just derived"))
    }

    /// The derived matrix that `f` names.
    ///
    /// # Errors
    ///
    /// As [`Sources::identification`] for the regressors.
    pub fn derived(&mut self, f: GeneralFunction) -> Result<Derived, EmitError> {
        let n = self.chain.links();
        let column = |v: Vec<Series>| Matrix::from_fn(v.len(), 1, |i, _| v[i].clone());
        let mut speed = None;
        let (doc, matrix) = match f {
            GeneralFunction::Inertia => (
                "Inertia tensor H(q), kg·m² (general emission path).".to_string(),
                self.lagrange().inertia.clone(),
            ),
            GeneralFunction::Coriolis => (
                "Coriolis and centrifugal torques c(q, q̇), N·m (general emission path).".into(),
                column(self.lagrange().coriolis.clone()),
            ),
            GeneralFunction::CoriolisMatrix => (
                "Coriolis matrix C(q, q̇), kg·m²/s (general emission path).".into(),
                self.lagrange().coriolis_matrix.clone(),
            ),
            GeneralFunction::InverseDynamics => (
                "Inverse dynamics τ = H q̈ + c, N·m (general emission path).".into(),
                column(self.lagrange().torque.clone()),
            ),
            GeneralFunction::InverseDynamicsHydro => {
                // The EBT torque reads the joint angles linearly (E q) through the
                // hydrodynamics' angle symbols, bound to `q[j]` by the emitter.
                let hydro = self.hydro;
                let torque = &self.lagrange().torque;
                let hydro_torque: Vec<Series> =
                    (0..n).map(|i| &torque[i] + &hydro.torque[i]).collect();
                (
                    "Inverse dynamics with the discrete EBT, τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m (general emission path).".into(),
                    column(hydro_torque),
                )
            }
            GeneralFunction::Regressor => {
                let (y, _) = self.identification()?;
                speed = Some(y.hydro.speed);
                (
                    format!(
                        "Joint-torque regressor Y(q, q̇, q̈; U) of the chain in water (docs/model.md §12.1): \
                         τ = Y π = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m, an N × {p} matrix whose column p is \
                         N·m per unit of the standard parameter π_p, in the order of \
                         `REGRESSOR_PARAMETERS` (per link m kg, mLc kg·m, J kg·m²; then Ma0 kg, Ma1 kg·m, \
                         Ma2 kg·m², mas and mae kg/m). It depends on the link lengths only; `q` rad, \
                         `qd` rad/s, `qdd` rad/s², `u` the swimming speed U, m/s (at the module's own \
                         speed, Y π is `inverse_dynamics_hydro`).",
                        p = y.parameters.len()
                    ),
                    y.matrix.clone(),
                )
            }
            GeneralFunction::Derivatives => {
                return Err(EmitError::Derivation(
                    "the derivatives are two matrices: see `Sources::derived_all`".into(),
                ));
            }
            GeneralFunction::BaseRegressor => {
                let (y, base) = self.identification()?;
                speed = Some(y.hydro.speed);
                (
                    format!(
                        "Base regressor Y_B(q, q̇, q̈; U) (docs/model.md §12.2): the N × {b} columns of \
                         `regressor` that lead the base parameters β = K π (`BASE_PARAMETERS`, \
                         `BASE_FORMULAS`), so τ = Y_B β = Y π, N·m. Arguments as for `regressor`.",
                        b = base.count()
                    ),
                    base.base_regressor(y),
                )
            }
        };
        Ok(Derived {
            name: f.emitted_name(),
            doc,
            matrix,
            rates: self.chain.rate.clone(),
            accels: self.chain.accel.clone(),
            angles: self.hydro.symbols.angle.clone(),
            speed,
            blocks: 1,
        })
    }

    /// The derived matrices that `f` names: one, or for [`GeneralFunction::Derivatives`]
    /// the two Jacobian pairs [∂τ/∂q | ∂τ/∂q̇] of the rigid and of model D's inverse
    /// dynamics, differentiated from the same torque series the inverse dynamics are
    /// emitted from (`symbolic::mechanics::derivatives`).
    ///
    /// # Errors
    ///
    /// As [`Sources::derived`].
    pub fn derived_all(&mut self, f: GeneralFunction) -> Result<Vec<Derived>, EmitError> {
        if f != GeneralFunction::Derivatives {
            return Ok(vec![self.derived(f)?]);
        }
        let chain = self.chain;
        let hydro = self.hydro;
        let d = Derivatives::of(chain, self.lagrange(), hydro);
        let n = chain.links();
        let pair = |j: &TorqueJacobians| {
            Matrix::from_fn(n, 2 * n, |i, k| {
                if k < n {
                    j.angle[(i, k)].clone()
                } else {
                    j.rate[(i, k - n)].clone()
                }
            })
        };
        let derived = |name: &str, doc: &str, matrix: Matrix<Series>| Derived {
            name: name.to_string(),
            doc: doc.to_string(),
            matrix,
            rates: chain.rate.clone(),
            accels: chain.accel.clone(),
            angles: hydro.symbols.angle.clone(),
            speed: None,
            blocks: 2,
        };
        Ok(vec![
            derived(
                "inverse_dynamics_derivatives",
                "Derivatives of the rigid inverse dynamics τ = H q̈ + c at (q, q̇, q̈) \
                 (docs/model.md §15): (∂τ/∂q in N·m/rad, ∂τ/∂q̇ in N·m·s/rad), each N × N with \
                 `m[i][j]` = ∂τ_i/∂q_j (∂τ_i/∂q̇_j); the exact symbolic derivative of the \
                 torque series (general emission path).",
                pair(&d.rigid),
            ),
            derived(
                "inverse_dynamics_hydro_derivatives",
                "Derivatives of model D's inverse dynamics τ_D = (H + Λ) q̈ + c + Ω q̇ + E q \
                 at (q, q̇, q̈) and the module's speed (docs/model.md §15): (∂τ_D/∂q = ∂τ/∂q + E \
                 in N·m/rad, ∂τ_D/∂q̇ = ∂τ/∂q̇ + Ω in N·m·s/rad), each N × N, row i the torque \
                 (general emission path).",
                pair(&d.hydro),
            ),
        ])
    }
}

/// The floating-base model's two functions (docs/model.md §11.6) from its derivation:
/// `floating_inertia`, H_f(Q), and `floating_coriolis`, c_f(Q, Q̇), over the N + 3
/// coordinates Q = (x, y, ψ, q): harmonic j and rate j are `q[j]` and `qd[j]`.
pub fn floating(d: &FloatingDynamics) -> [Derived; 2] {
    let column = Matrix::from_fn(d.coriolis.len(), 1, |i, _| d.coriolis[i].clone());
    let derived = |name: &str, doc: &str, matrix: Matrix<Series>| Derived {
        name: name.to_string(),
        doc: doc.to_string(),
        matrix,
        rates: d.chain.rate.clone(),
        accels: Vec::new(),
        angles: Vec::new(),
        speed: None,
        blocks: 1,
    };
    [
        derived(
            "floating_inertia",
            "Mass matrix H_f(Q) of the chain on a free forebody (docs/model.md §11.6), in \
             Q = (x, y, ψ, q_1 … q_N): `q[0]`, `q[1]` joint 1's world position (m, not read: \
             H_f does not depend on it), `q[2]` the heading ψ (rad), `q[3..]` the relative \
             joint angles (rad). Units kg in the (x, y) block, kg·m between (x, y) and the \
             angles, kg·m² among the angles. Rigid bodies only (no added mass).",
            d.inertia.clone(),
        ),
        derived(
            "floating_coriolis",
            "Velocity-product forces c_f(Q, Q̇) of the chain on a free forebody \
             (docs/model.md §11.6), with H_f Q̈ + c_f = (F_x, F_y, M_ψ, τ): N in the x and y \
             rows, N·m in the heading and joint rows; `qd` = (ẋ, ẏ, ψ̇, q̇) in m/s and rad/s. \
             Rigid bodies only (no water).",
            column,
        ),
    ]
}

/// The state symbols of an entry and how the emitted code reads them.
struct Inputs<'a> {
    rates: &'a [Symbol],
    accels: &'a [Symbol],
    angles: &'a [Symbol],
    speed: Option<Symbol>,
}

impl Inputs<'_> {
    fn all(&self) -> Vec<Symbol> {
        self.rates
            .iter()
            .chain(self.accels)
            .chain(self.angles)
            .chain(&self.speed)
            .copied()
            .collect()
    }

    /// `qd[j]`, `qdd[j]`, `q[j]` or `u` for a state symbol.
    fn tokens(&self, s: Symbol) -> Option<TokenStream> {
        let find = |v: &[Symbol]| v.iter().position(|&x| x == s).map(lit);
        if let Some(j) = find(self.rates) {
            Some(quote!(qd[#j]))
        } else if let Some(j) = find(self.accels) {
            Some(quote!(qdd[#j]))
        } else if self.speed == Some(s) {
            Some(quote!(u))
        } else {
            find(self.angles).map(|j| quote!(q[#j]))
        }
    }
}

/// One constant of the general path: a parameter-only series, stored once up to sign.
pub struct Constant {
    /// The series (its sign normalized: the first term's coefficient positive).
    pub series: Series,
}

/// Where the general path's constants come from.
pub enum Constants<'a> {
    /// Folded to literals with these parameter values.
    Baked(&'a Bindings),
    /// Read from `self.general[k]`; new constants are appended to the table.
    Runtime(&'a mut Vec<Constant>),
}

/// The constant table's key: the canonical series' text (equal series print equally).
fn key(s: &Series) -> String {
    s.to_string()
}

/// `s` with its sign normalized (the first term's coefficient positive), and the sign.
fn normalized(s: &Series) -> (Series, bool) {
    match s.terms().first() {
        Some(t) if t.coeff < Rational::new(0, 1) => (-s, true),
        _ => (s.clone(), false),
    }
}

/// Emits one derived matrix as a function body: its statements and the returned array
/// (`[f64; R]` for one column, else `[[f64; C]; R]`). `index` maps run-time constants
/// already in the table to their place, so functions of one module share them.
///
/// # Errors
///
/// [`EmitError::Parameters`] for a constant that does not evaluate (an unbound symbol),
/// [`EmitError::Derivation`] for an entry that is not a function of the state and the
/// parameters.
pub fn emit_body(
    derived: &Derived,
    constants: &mut Constants<'_>,
    index: &mut HashMap<String, usize>,
) -> Result<TokenStream, EmitError> {
    let inputs = Inputs {
        rates: &derived.rates,
        accels: &derived.accels,
        angles: &derived.angles,
        speed: derived.speed,
    };
    let state = inputs.all();
    let mut pool = Pool::new();
    let mut roots = Vec::new();
    for entry in derived.matrix.iter() {
        let bound: Series<f64> = match constants {
            Constants::Baked(b) => b
                .bind(entry, &state)
                .map_err(|e| EmitError::Parameters(format!("{}: {e}", derived.name)))?,
            Constants::Runtime(table) => {
                // Each parameter series becomes a placeholder symbol for `self.general[k]`.
                let terms = entry
                    .group_by(&state)
                    .into_iter()
                    .map(|((mono, trig), coeff)| {
                        // A pure number (the regressors' 1, 2, ½) stays a literal.
                        if let [t] = coeff.terms()
                            && t.mono.degree() == 0
                        {
                            return Term {
                                trig,
                                mono,
                                coeff: t.coeff.to_f64(),
                            };
                        }
                        let (norm, negative) = normalized(&coeff);
                        let k = *index.entry(key(&norm)).or_insert_with(|| {
                            table.push(Constant { series: norm });
                            table.len() - 1
                        });
                        let mut factors = mono.factors();
                        factors.push((general_symbol(k), 1));
                        Term {
                            trig,
                            mono: Monomial::from_factors(&factors),
                            coeff: if negative { -1.0 } else { 1.0 },
                        }
                    })
                    .collect();
                Series::from_terms(terms)
            }
        };
        if let Some(t) = bound.terms().iter().find(|t| !t.coeff.is_finite()) {
            return Err(EmitError::Parameters(format!(
                "`{}` has a non-finite constant {}",
                derived.name, t.coeff
            )));
        }
        roots.push(pool.from_series(&bound));
    }
    let program = Program::new(&pool, &roots);
    let mut body = Body::new();
    let mut trig = TrigBuilder::new(&pool, &roots);
    trig.emit_joints(&mut body);
    let mut bound: HashMap<ExprId, Val> = HashMap::new();
    let mut emitter = NodeEmitter {
        pool: &pool,
        inputs: &inputs,
        trig: &mut trig,
        bound: &mut bound,
        runtime: matches!(constants, Constants::Runtime(_)),
    };
    for (k, &id) in program.temporaries.iter().enumerate() {
        let v = emitter.value(id, &mut body)?;
        let v = body.bind(&format!("t{k}"), v);
        emitter.bound.insert(id, v);
    }
    // An entry that occurs more than once (H_ij = H_ji) is computed once.
    let mut repeated: HashMap<ExprId, usize> = HashMap::new();
    for &id in &roots {
        *repeated.entry(id).or_default() += 1;
    }
    let mut outputs = Vec::with_capacity(roots.len());
    for (k, &id) in roots.iter().enumerate() {
        let v = emitter.value(id, &mut body)?;
        let v = if repeated[&id] > 1 && !emitter.bound.contains_key(&id) {
            let v = body.bind(&format!("e{k}"), v);
            emitter.bound.insert(id, v.clone());
            v
        } else {
            v
        };
        outputs.push(v.expr());
    }
    let cols = derived.matrix.cols();
    let result = if cols == 1 {
        quote!([#(#outputs),*])
    } else if derived.blocks > 1 {
        let width = cols / derived.blocks;
        let blocks = (0..derived.blocks).map(|b| {
            let rows = outputs
                .chunks(cols)
                .map(|r| &r[b * width..(b + 1) * width])
                .map(|r| quote!([#(#r),*]));
            quote!([#(#rows),*])
        });
        quote!((#(#blocks),*))
    } else {
        let rows = outputs.chunks(cols).map(|r| quote!([#(#r),*]));
        quote!([#(#rows),*])
    };
    Ok(body.finish(result))
}

/// The placeholder symbol of run-time constant `k` (read as `self.general[k]`).
fn general_symbol(k: usize) -> Symbol {
    Symbol::new(&format!("__general_constant_{k}"))
}

/// The index of a run-time constant's placeholder symbol.
fn general_index(s: Symbol) -> Option<usize> {
    s.name()
        .strip_prefix("__general_constant_")
        .and_then(|k| k.parse().ok())
}

struct NodeEmitter<'a> {
    pool: &'a Pool,
    inputs: &'a Inputs<'a>,
    trig: &'a mut TrigBuilder,
    bound: &'a mut HashMap<ExprId, Val>,
    runtime: bool,
}

impl NodeEmitter<'_> {
    fn value(&mut self, id: ExprId, body: &mut Body) -> Result<Val, EmitError> {
        if let Some(v) = self.bound.get(&id) {
            return Ok(v.clone());
        }
        let v = match self.pool.node(id) {
            Node::Const(b) => Val::constant(f64::from_bits(*b)),
            Node::Symbol(s) => {
                if let Some(t) = self.inputs.tokens(*s) {
                    Val::var(t)
                } else if let (true, Some(k)) = (self.runtime, general_index(*s)) {
                    let k = lit(k);
                    Val::var(quote!(self.general[#k]))
                } else {
                    return Err(EmitError::Derivation(format!(
                        "symbol {s} is neither state nor a constant of the general path"
                    )));
                }
            }
            Node::Trig(t) => self.trig.value(*t, body),
            Node::Add(v) => {
                let parts = v
                    .clone()
                    .into_iter()
                    .map(|c| self.value(c, body))
                    .collect::<Result<Vec<_>, _>>()?;
                sum(parts)
            }
            Node::Mul(v) => {
                let parts = v
                    .clone()
                    .into_iter()
                    .map(|c| self.value(c, body))
                    .collect::<Result<Vec<_>, _>>()?;
                product(parts)
            }
            Node::Neg(a) => self.value(*a, body)?.negate(),
            Node::Div(..) | Node::Sqrt(_) => {
                return Err(EmitError::Derivation(
                    "the general path emits sums of products of series terms only".into(),
                ));
            }
        };
        Ok(v)
    }
}

/// Sines and cosines of every harmonic the DAG uses, from one `sin_cos` call over the
/// joint angles and angle addition.
struct TrigBuilder {
    /// The joint angles that occur (0-based), in order.
    joints: Vec<usize>,
    /// (sin, cos) of each harmonic built so far.
    built: HashMap<Harmonic, (Val, Val)>,
    /// Angle count of the harmonics.
    width: usize,
}

impl TrigBuilder {
    fn new(pool: &Pool, roots: &[ExprId]) -> TrigBuilder {
        let mut joints = std::collections::BTreeSet::new();
        let mut width = 0;
        let mut seen = std::collections::HashSet::new();
        let mut stack: Vec<ExprId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            let node = pool.node(id);
            if let Node::Trig(t) = node {
                let k = t.harmonic().coefficients();
                width = width.max(k.len());
                joints.extend(
                    k.iter()
                        .enumerate()
                        .filter(|(_, c)| **c != 0)
                        .map(|(j, _)| j),
                );
            }
            stack.extend(node.operands());
        }
        TrigBuilder {
            joints: joints.into_iter().collect(),
            built: HashMap::new(),
            width,
        }
    }

    /// `let [[s2, c2], …] = sin_cos([q[1], …]);`
    fn emit_joints(&mut self, body: &mut Body) {
        if self.joints.is_empty() {
            return;
        }
        let pairs: Vec<(Ident, Ident)> = self
            .joints
            .iter()
            .map(|a| (format_ident!("s{}", a + 1), format_ident!("c{}", a + 1)))
            .collect();
        let args = self.joints.iter().map(|&a| {
            let a = lit(a);
            quote!(q[#a])
        });
        body.bind_pairs(&pairs, quote!(sin_cos([#(#args),*])));
        for (&a, (s, c)) in self.joints.iter().zip(&pairs) {
            self.built.insert(
                Harmonic::joint(a),
                (
                    Val::var_at(quote!(#s), SIN_COS),
                    Val::var_at(quote!(#c), SIN_COS),
                ),
            );
        }
    }

    fn value(&mut self, t: Trig, body: &mut Body) -> Val {
        match t {
            Trig::One => Val::constant(1.0),
            Trig::Cos(h) => self.pair(h, body).1,
            Trig::Sin(h) => self.pair(h, body).0,
        }
    }

    /// (sin, cos) of the canonical harmonic `h`: one unit of its last angle added to the
    /// shorter harmonic before it.
    fn pair(&mut self, h: Harmonic, body: &mut Body) -> (Val, Val) {
        if let Some(p) = self.built.get(&h) {
            return p.clone();
        }
        let mut k = h.coefficients();
        k.resize(self.width.max(k.len()), 0);
        let last = k
            .iter()
            .rposition(|&c| c != 0)
            .expect("a non-constant harmonic");
        k[last] -= 1;
        let (rest, sign) = Harmonic::canonical(&k);
        let (sr, cr) = self.pair(rest, body);
        let sr = if sign < 0 { sr.negate() } else { sr };
        let (sj, cj) = self.built[&Harmonic::joint(last)].clone();
        let c = sum(vec![
            product(vec![cr.clone(), cj.clone()]),
            product(vec![sr.clone(), sj.clone()]).negate(),
        ]);
        let s = sum(vec![product(vec![sr, cj]), product(vec![cr, sj])]);
        let name = harmonic_name(&h.coefficients());
        let c = body.bind(&format!("c{name}"), c);
        let s = body.bind(&format!("s{name}"), s);
        self.built.insert(h, (s.clone(), c.clone()));
        (s, c)
    }
}

/// A readable name for the harmonic k·q: `2_4` for q2 + q3 + q4, else its terms joined,
/// e.g. `2_m3` for q2 − q3 and `2x2` for 2 q2 (1-based joints).
fn harmonic_name(k: &[i32]) -> String {
    let nonzero: Vec<(usize, i32)> = k
        .iter()
        .enumerate()
        .filter(|(_, c)| **c != 0)
        .map(|(j, &c)| (j, c))
        .collect();
    let contiguous = nonzero.windows(2).all(|w| w[1].0 == w[0].0 + 1);
    if contiguous && nonzero.iter().all(|&(_, c)| c == 1) {
        let (a, b) = (nonzero[0].0, nonzero[nonzero.len() - 1].0);
        return format!("{}_{}", a + 1, b + 1);
    }
    nonzero
        .iter()
        .map(|&(j, c)| match c {
            1 => format!("{}", j + 1),
            -1 => format!("m{}", j + 1),
            c if c < 0 => format!("m{}x{}", -c, j + 1),
            c => format!("{c}x{}", j + 1),
        })
        .collect::<Vec<_>>()
        .join("_")
}
