//! Assembles the generated module: header docs, the chosen functions, the `sin_cos`
//! helper and, in run-time mode, the `Params` type and its constructor.

use crate::emit::{Emitter, RuntimeZeros, Source, Table};
use crate::stats::count_function;
use crate::value::lit;
use crate::{EmitError, Emitted, Function, MAX_LINKS, ParamMode, Request, Support};
use models::{Constants, Derivation};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use symbolic::expr::{ExprId, Node, Pool, Program};
use symbolic::mechanics::floating::FloatingDynamics;
use symbolic::{Series, Symbol};

fn idents_of(ts: &TokenStream) -> std::collections::HashSet<String> {
    let mut out = std::collections::HashSet::new();
    fn walk(ts: &TokenStream, out: &mut std::collections::HashSet<String>) {
        for t in ts.clone() {
            match t {
                proc_macro2::TokenTree::Ident(i) => {
                    out.insert(i.to_string());
                }
                proc_macro2::TokenTree::Group(g) => walk(&g.stream(), out),
                _ => {}
            }
        }
    }
    walk(ts, &mut out);
    out
}

/// `name: &[f64; N]`, underscored when the body does not read it.
fn arg(name: &str, body: &TokenStream, n: usize) -> TokenStream {
    let used = idents_of(body).contains(name);
    let id = if used {
        format_ident!("{name}")
    } else {
        format_ident!("_{name}")
    };
    let nl = lit(n);
    quote!(#id: &[f64; #nl])
}

fn doc(text: &str) -> TokenStream {
    let text = format!(" {text}");
    quote!(#[doc = #text])
}

/// The parameter-only expressions of `Params::new`, built in one pool so that the
/// sub-sums they share (suffix masses, moment sums) are bound once: without this the
/// constructor of a 16-link chain is hundreds of thousands of lines and exhausts the
/// compiler's memory.
struct ParamExprs<'a> {
    pool: Pool,
    names: &'a HashMap<Symbol, TokenStream>,
    roots: Vec<ExprId>,
}

impl<'a> ParamExprs<'a> {
    fn new(names: &'a HashMap<Symbol, TokenStream>) -> Self {
        ParamExprs {
            pool: Pool::new(),
            names,
            roots: Vec::new(),
        }
    }

    /// Adds `s` and returns its output index.
    fn push(&mut self, s: &Series) -> usize {
        let id = self.pool.from_series(s);
        self.roots.push(id);
        self.roots.len() - 1
    }

    /// `let` bindings of the shared subexpressions (`pk0`, `pk1`, …, in dependency order)
    /// and the tokens of every output, in push order.
    fn finish(self) -> Result<(TokenStream, Vec<TokenStream>), EmitError> {
        let program = Program::new(&self.pool, &self.roots);
        let mut bound: HashMap<ExprId, TokenStream> = HashMap::new();
        let mut lets = Vec::new();
        for (k, &id) in program.temporaries.iter().enumerate() {
            let body = without_outer_parens(node_tokens(&self.pool, id, self.names, &bound)?);
            let name = format_ident!("pk{}", k);
            lets.push(quote!(let #name = #body;));
            bound.insert(id, quote!(#name));
        }
        let outputs = self
            .roots
            .iter()
            .map(|&id| match bound.get(&id) {
                Some(name) => Ok(name.clone()),
                None => node_tokens(&self.pool, id, self.names, &bound),
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok((quote!(#(#lets)*), outputs))
    }
}

/// `tokens` without one enclosing pair of parentheses, if that is all it is: a `let`
/// initializer needs none (`let pk0 = (a + b);` draws `unused_parens`).
fn without_outer_parens(tokens: TokenStream) -> TokenStream {
    let mut trees = tokens.clone().into_iter();
    match (trees.next(), trees.next()) {
        (Some(proc_macro2::TokenTree::Group(g)), None)
            if g.delimiter() == proc_macro2::Delimiter::Parenthesis =>
        {
            g.stream()
        }
        _ => tokens,
    }
}

fn node_tokens(
    pool: &Pool,
    id: ExprId,
    names: &HashMap<Symbol, TokenStream>,
    bound: &HashMap<ExprId, TokenStream>,
) -> Result<TokenStream, EmitError> {
    let rec = |c: ExprId| match bound.get(&c) {
        Some(name) => Ok(name.clone()),
        None => node_tokens(pool, c, names, bound),
    };
    Ok(match pool.node(id) {
        Node::Const(b) => {
            let v = f64::from_bits(*b);
            let lit = Literal::f64_unsuffixed(v.abs());
            if v < 0.0 {
                quote!((-#lit))
            } else {
                quote!(#lit)
            }
        }
        Node::Symbol(s) => names.get(s).cloned().ok_or_else(|| {
            EmitError::Derivation(format!("unexpected symbol {s} in a parameter expression"))
        })?,
        Node::Add(v) => {
            let parts = v.iter().map(|&c| rec(c)).collect::<Result<Vec<_>, _>>()?;
            quote!((#(#parts)+*))
        }
        Node::Mul(v) => {
            let parts = v.iter().map(|&c| rec(c)).collect::<Result<Vec<_>, _>>()?;
            let mut it = parts.into_iter();
            let first = it.next().expect("a product has operands");
            it.fold(first, |acc, t| quote!(#acc * #t))
        }
        Node::Neg(a) => {
            let a = rec(*a)?;
            quote!((-#a))
        }
        Node::Div(a, b) => {
            let (a, b) = (rec(*a)?, rec(*b)?);
            quote!((#a / #b))
        }
        Node::Sqrt(_) | Node::Trig(_) => {
            return Err(EmitError::Derivation(
                "a parameter expression depends on the joint state".into(),
            ));
        }
    })
}

fn matrix_ty(rows: usize, cols: usize) -> TokenStream {
    if rows == cols {
        return quote!(Matrix);
    }
    let (rows, cols) = (lit(rows), lit(cols));
    quote!([[f64; #cols]; #rows])
}

/// Generates the module for `req`.
pub fn emit(req: &Request) -> Result<Emitted, EmitError> {
    let n = req.links;
    if n == 0 || n > MAX_LINKS {
        return Err(EmitError::Links(n));
    }
    let module: syn::Ident =
        syn::parse_str(&req.module).map_err(|_| EmitError::ModuleName(req.module.clone()))?;
    if req.support == Support::Inline && req.module == crate::INLINE_SUPPORT_MODULE {
        return Err(EmitError::ModuleName(req.module.clone()));
    }
    let derivation = Derivation::new(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
    let functions: Vec<Function> = if req.functions.is_empty() {
        Function::ALL.to_vec()
    } else {
        let mut f = req.functions.clone();
        f.sort();
        f.dedup();
        f
    };
    let runtime = matches!(req.params, ParamMode::Runtime);
    let constants;
    let zeros;
    let src = match &req.params {
        ParamMode::Baked(v) => {
            if v.len() != n {
                return Err(EmitError::ValueCount {
                    expected: n,
                    got: v.len(),
                });
            }
            constants = Constants::evaluate(&derivation, v)
                .map_err(|e| EmitError::Parameters(e.to_string()))?;
            Source::Baked(&constants)
        }
        ParamMode::Runtime => {
            let z = |m: &symbolic::Matrix<Series>| {
                (0..n)
                    .map(|i| (0..n).map(|j| m[(i, j)].is_zero()).collect())
                    .collect()
            };
            zeros = RuntimeZeros {
                lambda: z(&derivation.hydro.lambda),
                omega: z(&derivation.hydro.omega),
                stiffness: z(&derivation.hydro.stiffness),
                lambda_theta: z(&derivation.hydro_theta.lambda),
                omega_theta: z(&derivation.hydro_theta.omega),
                stiffness_theta: z(&derivation.hydro_theta.stiffness),
            };
            Source::Runtime(&zeros)
        }
    };
    let em = Emitter { n, src };
    let receiver = if runtime { quote!(&self,) } else { quote!() };
    let n2 = 2 * n;
    let (nl, n2l) = (lit(n), lit(n2));
    let mut items = Vec::new();
    let mut stats = Vec::new();
    let mut uses_trig = false;
    let mut fused_used: std::collections::HashSet<String> = std::collections::HashSet::new();
    for f in &functions {
        let name = format_ident!("{}", f.name());
        let (docs, body, sig_args, ret): (&str, TokenStream, Vec<&str>, TokenStream) = match f {
            Function::Inertia => (
                "Inertia tensor H(q) (eq. 2.14), kg·m²; `q` are the relative joint angles, rad.",
                em.inertia(),
                vec!["q"],
                matrix_ty(n, n),
            ),
            Function::Coriolis => (
                "Coriolis and centrifugal torques c(q, q̇) = Σ h_ijk q̇_j q̇_k (eqs 2.15–2.16), N·m; `qd` in rad/s.",
                em.coriolis(),
                vec!["q", "qd"],
                quote!([f64; #nl]),
            ),
            Function::InertiaAndCoriolis => (
                "H(q) and c(q, q̇) together, sharing one set of sin/cos evaluations (kg·m², N·m): the per-step need of a controller or simulator.",
                em.inertia_and_coriolis(),
                vec!["q", "qd"],
                {
                    let h = matrix_ty(n, n);
                    quote!((#h, [f64; #nl]))
                },
            ),
            Function::CoriolisMatrix => (
                "Coriolis matrix C(q, q̇) with C q̇ = c and Ḣ − 2C skew-symmetric (Christoffel symbols), kg·m²/s.",
                em.coriolis_matrix(),
                vec!["q", "qd"],
                matrix_ty(n, n),
            ),
            Function::Hydro => {
                let (l, o, e) = (
                    em.constant_matrix(Table::Lambda, n, n),
                    em.constant_matrix(Table::Omega, n, n),
                    em.constant_matrix(Table::Stiffness, n, n),
                );
                (
                    "Discrete Lighthill EBT matrices (Λ, Ω, E) of τ_hd = Λ q̈ + Ω q̇ + E q (eq. 3.10): kg·m², kg·m²/s, N·m/rad.",
                    quote!((#l, #o, #e)),
                    vec![],
                    quote!((Matrix, Matrix, Matrix)),
                )
            }
            Function::MassLinear => (
                "Mass matrix of the linear model F, M = Λ + H(0), kg·m².",
                em.constant_matrix(Table::MassLinear, n, n),
                vec![],
                matrix_ty(n, n),
            ),
            Function::StateSpace => {
                let (a, b) = (
                    em.constant_matrix(Table::A, n2, n2),
                    em.constant_matrix(Table::B, n2, n),
                );
                (
                    "State space of model F (eqs 3.13–3.14): x = [q; q̇], ẋ = A x + B τ, with A = [[0, I], [−M⁻¹E, −M⁻¹Ω]], B = [0; M⁻¹] (SI).",
                    quote!((#a, #b)),
                    vec![],
                    quote!((StateMatrix, InputMatrix)),
                )
            }
            Function::InverseDynamics => (
                "Inverse dynamics of the free-flood chain (block A): τ = H q̈ + c, N·m; `qdd` in rad/s².",
                em.inverse_dynamics(false),
                vec!["q", "qd", "qdd"],
                quote!([f64; #nl]),
            ),
            Function::InverseDynamicsHydro => (
                "Inverse dynamics with discrete EBT (blocks A + D): τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m.",
                em.inverse_dynamics(true),
                vec!["q", "qd", "qdd"],
                quote!([f64; #nl]),
            ),
            Function::ForwardDynamics => (
                "Forward dynamics of the free-flood chain: q̈ = H⁻¹ (τ − c), rad/s², solved in absolute angles (M^θ θ̈ = T⁻ᵀ τ − c^θ, q̈ = T⁻¹ θ̈) by an unrolled LDLᵀ factorization (M^θ is positive definite for positive masses and inertias).",
                em.forward_dynamics(false),
                vec!["q", "qd", "tau"],
                quote!([f64; #nl]),
            ),
            Function::ForwardDynamicsHydro => (
                "Forward dynamics of the nonlinear plant (full Lagrange dynamics plus discrete EBT): q̈ = (H + Λ)⁻¹ (τ − c − Ω q̇ − E q), rad/s², solved in absolute angles by unrolled LDLᵀ.",
                em.forward_dynamics(true),
                vec!["q", "qd", "tau"],
                quote!([f64; #nl]),
            ),
            Function::ForwardDynamicsLinear => (
                "Forward dynamics of the linear model F: q̈ = −M⁻¹(E q + Ω q̇) + M⁻¹ τ, rad/s² (the lower rows of A and B).",
                em.forward_dynamics_linear(),
                vec!["q", "qd", "tau"],
                quote!([f64; #nl]),
            ),
        };
        let args: Vec<TokenStream> = sig_args.iter().map(|a| arg(a, &body, n)).collect();
        let d = doc(docs);
        let vis_fn = quote! {
            #d
            #[inline]
            #[must_use]
            pub fn #name(#receiver #(#args),*) -> #ret {
                #body
            }
        };
        let idents = idents_of(&body);
        uses_trig |= idents.contains("sin_cos");
        fused_used.extend(
            crate::fused::NAMES
                .iter()
                .filter(|n| idents.contains(**n))
                .map(|n| n.to_string()),
        );
        stats.push((f.name().to_string(), count_function(&body)?));
        items.push(vis_fn);
    }
    // The general path's functions: baked constants folded, run-time ones into `general`.
    let mut general_constants: Vec<crate::general::Constant> = Vec::new();
    let mut general_index = HashMap::new();
    let baked_bindings = match &req.params {
        ParamMode::Baked(v) => Some(
            derivation
                .bindings(v)
                .map_err(|e| EmitError::Parameters(e.to_string()))?,
        ),
        ParamMode::Runtime => None,
    };
    let mut general_functions = req.general.clone();
    general_functions.sort();
    general_functions.dedup();
    let mut sources = crate::general::Sources::new(&derivation.chain, &derivation.hydro);
    // The general functions that get an eight-state variant (the derivatives).
    let mut lifted = Vec::new();
    for derived in general_functions
        .iter()
        .map(|g| sources.derived_all(*g))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .flatten()
    {
        let mut constants = match &baked_bindings {
            Some(b) => crate::general::Constants::Baked(b),
            None => crate::general::Constants::Runtime(&mut general_constants),
        };
        let body = crate::general::emit_body(&derived, &mut constants, &mut general_index)?;
        let mut args: Vec<TokenStream> = ["q", "qd", "qdd"]
            .iter()
            .map(|a| arg(a, &body, n))
            .collect();
        if derived.speed.is_some() {
            args.push(if idents_of(&body).contains("u") {
                quote!(u: f64)
            } else {
                quote!(_u: f64)
            });
        }
        let (rows, cols) = (derived.matrix.rows(), derived.matrix.cols());
        let ret = if cols == 1 {
            let r = lit(rows);
            quote!([f64; #r])
        } else if derived.blocks > 1 {
            let block = matrix_ty(rows, cols / derived.blocks);
            let blocks = (0..derived.blocks).map(|_| block.clone());
            quote!((#(#blocks),*))
        } else {
            matrix_ty(rows, cols)
        };
        let mut used = Used {
            trig: &mut uses_trig,
            fused: &mut fused_used,
            stats: &mut stats,
        };
        items.push(general_item(
            &derived, &body, &args, &ret, &receiver, &mut used,
        )?);
        if derived.blocks > 1 {
            lifted.push(crate::batch::Extra {
                name: derived.name.clone(),
                body: body.clone(),
                matrices: derived.blocks,
            });
        }
    }
    // The forward-dynamics derivatives from the inverse ones, in a module that has the
    // template functions they call.
    let complete = Function::ALL.iter().all(|f| functions.contains(f));
    let derivatives = complete && general_functions.contains(&crate::GeneralFunction::Derivatives);
    let derivative_support = if derivatives {
        items.extend(forward_derivative_items(runtime, &receiver));
        forward_derivative_support()
    } else {
        TokenStream::new()
    };
    let identification = if general_functions.iter().any(|g| g.takes_speed()) {
        identification_constants(&mut sources, &req.params)?
    } else {
        TokenStream::new()
    };
    // The floating-base functions (docs/model.md §11.6), through the general path as well:
    // free functions when baked, methods of `FloatingParams` at run time.
    let floating_dof = n + symbolic::mechanics::floating::BASE;
    let mut floating_items = Vec::new();
    let mut floating_constants: Vec<crate::general::Constant> = Vec::new();
    let floating_model = match req.base {
        crate::Base::Fixed => None,
        crate::Base::Floating(forebody) => {
            let fd =
                FloatingDynamics::derive(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
            let bindings = match (&baked_bindings, forebody) {
                (Some(b), Some(f)) => Some(
                    b.clone()
                        .with(fd.chain.mass, f.mass)
                        .with(fd.chain.inertia, f.inertia)
                        .with(fd.chain.centroid, f.centroid),
                ),
                (Some(_), None) => {
                    return Err(EmitError::Parameters(
                        "a floating base with baked parameters needs the forebody's mass, inertia and centroid".into(),
                    ));
                }
                (None, _) => None,
            };
            let mut index = HashMap::new();
            let signatures: [&[&str]; 2] = [&["q"], &["q", "qd"]];
            for (derived, sig) in crate::general::floating(&fd).iter().zip(signatures) {
                let mut constants = match &bindings {
                    Some(b) => crate::general::Constants::Baked(b),
                    None => crate::general::Constants::Runtime(&mut floating_constants),
                };
                let body = crate::general::emit_body(derived, &mut constants, &mut index)?;
                let args: Vec<TokenStream> =
                    sig.iter().map(|a| arg(a, &body, floating_dof)).collect();
                let ret = if derived.matrix.cols() == 1 {
                    let r = lit(floating_dof);
                    quote!([f64; #r])
                } else {
                    quote!(FloatingMatrix)
                };
                let mut used = Used {
                    trig: &mut uses_trig,
                    fused: &mut fused_used,
                    stats: &mut stats,
                };
                floating_items.push(general_item(
                    derived, &body, &args, &ret, &receiver, &mut used,
                )?);
            }
            Some(fd)
        }
    };
    // The eight-state variants of H + c and forward dynamics, after the scalar functions.
    let batched = crate::batch::emit(&em, &functions, &receiver, &lifted)?;
    items.extend(batched.items);
    uses_trig |= batched.uses_trig;
    let batch_support = batched.support;
    let fused = crate::fused::helpers(&fused_used)?;
    let sin_cos: TokenStream = if uses_trig {
        models::sin_cos::SOURCE
            .parse()
            .map_err(|e| EmitError::Derivation(format!("sin_cos source: {e}")))?
    } else {
        TokenStream::new()
    };
    let support = req.support.path();
    let interface = if complete {
        interface_impl(&support, runtime, &req.module, derivatives)
    } else {
        TokenStream::new()
    };
    let header = format!(
        " Dynamics of a {n}-link planar chain ({}), generated by fishdyn-codegen {} from {}. \
         Do not edit: regenerate instead. All quantities SI; joint angles are relative \
         (θ_i = q_1 + … + q_i). Allocation-free, panic-free and `no_std`-compatible.",
        if runtime {
            "run-time parameters"
        } else {
            "baked parameters"
        },
        env!("CARGO_PKG_VERSION"),
        req.origin
    );
    let links_doc = doc("Number of links N.");
    let body = if runtime {
        let params = runtime_params(&derivation, n, &support, &general_constants)?;
        quote! {
            #params
            impl Params {
                #(#items)*
            }
        }
    } else {
        quote!(#(#items)*)
    };
    let floating = match &floating_model {
        None => TokenStream::new(),
        Some(fd) => {
            let dof = lit(floating_dof);
            let functions = if runtime {
                floating_params(fd, &support, &floating_constants, &floating_items)?
            } else {
                quote!(#(#floating_items)*)
            };
            quote! {
                /// Degrees of freedom of the floating-base model, N + 3: Q = (x, y, ψ, q_1 … q_N).
                pub const FLOATING_DOF: usize = #dof;
                /// An (N + 3) × (N + 3) matrix of the floating-base model, row-major.
                pub type FloatingMatrix = [[f64; #dof]; #dof];
                #functions
            }
        }
    };
    let tokens = quote! {
        #[doc = #header]
        pub mod #module {
            #links_doc
            pub const LINKS: usize = #nl;
            /// An N × N matrix, row-major (`m[i][j]` is row i, column j).
            pub type Matrix = [[f64; #nl]; #nl];
            /// The 2N × 2N state matrix A of x = [q; q̇].
            pub type StateMatrix = [[f64; #n2l]; #n2l];
            /// The 2N × N input matrix B.
            pub type InputMatrix = [[f64; #nl]; #n2l];
            #body
            #identification
            #derivative_support
            #floating
            #interface
            #fused
            #sin_cos
            #batch_support
        }
    };
    let tokens = match req.support {
        Support::Crate => tokens,
        Support::Inline => {
            let inline = inline_support()?;
            quote!(#inline #tokens)
        }
    };
    Ok(Emitted { tokens, stats })
}

/// The names (and, baked, the values) of the regressors' parameters: `REGRESSOR_PARAMETERS`
/// (π, the columns of `regressor`), `BASE_PARAMETERS` and `BASE_FORMULAS` (β = K π, the
/// columns of `base_regressor`), and in baked mode `SPEED`, `STANDARD_VALUES` and
/// `BASE_VALUES`, the geometry's U, π and β.
fn identification_constants(
    sources: &mut crate::general::Sources<'_>,
    params: &ParamMode,
) -> Result<TokenStream, EmitError> {
    use symbolic::print::{Syntax, render};
    let (y, base) = sources.identification()?;
    let names: Vec<String> = y.parameters.iter().map(|p| p.name()).collect();
    let base_names: Vec<String> = (0..base.count()).map(|b| base.name(b)).collect();
    let formulas: Vec<String> = (0..base.count())
        .map(|b| render(&base.formula(b), Syntax::Text))
        .collect();
    let (p, b) = (lit(names.len()), lit(base_names.len()));
    let values = match params {
        ParamMode::Baked(v) => {
            let pi = symbolic::mechanics::regressor::standard_values(v.links(), v.moments());
            let lengths: Vec<f64> = v.links().iter().map(|l| l.length).collect();
            let beta = base.values(&lengths, &pi);
            if let Some(x) = pi.iter().chain(&beta).find(|x| !x.is_finite()) {
                return Err(EmitError::Parameters(format!(
                    "a standard or base parameter is not finite ({x})"
                )));
            }
            let pi = pi.iter().map(|&x| value_literal(x));
            let beta = beta.iter().map(|&x| value_literal(x));
            let speed = value_literal(v.speed());
            quote! {
                /// The geometry's swimming speed U, m/s: the speed of
                /// `inverse_dynamics_hydro`, at which `regressor(q, qd, qdd, SPEED)` times
                /// `STANDARD_VALUES` reproduces it.
                pub const SPEED: f64 = #speed;
                /// The standard parameters π of this geometry (SI, the order of
                /// `REGRESSOR_PARAMETERS`): `regressor(q, qd, qdd, u)` times these is
                /// `inverse_dynamics_hydro(q, qd, qdd)` at the geometry's speed.
                pub const STANDARD_VALUES: [f64; #p] = [#(#pi),*];
                /// The base parameters β = K π of this geometry (SI, the order of
                /// `BASE_PARAMETERS`): `base_regressor(q, qd, qdd, u)` times these is the
                /// same torque.
                pub const BASE_VALUES: [f64; #b] = [#(#beta),*];
            }
        }
        ParamMode::Runtime => TokenStream::new(),
    };
    Ok(quote! {
        /// The standard parameters π, the columns of `regressor` in order (docs/model.md
        /// §12.1): per link `m` (kg), `mLc` = m·Lc (kg·m), `J` = Ic + m·Lc² (kg·m²), then
        /// per link the added-mass moments `Ma0` (kg), `Ma1` (kg·m), `Ma2` (kg·m²) and the
        /// added mass per unit length at the link's ends, `mas` and `mae` (kg/m).
        pub const REGRESSOR_PARAMETERS: [&str; #p] = [#(#names),*];
        /// The base parameters β, the columns of `base_regressor` in order (docs/model.md
        /// §12.2): each named after the standard parameter that leads it, with `R` when
        /// others are regrouped into it.
        pub const BASE_PARAMETERS: [&str; #b] = [#(#base_names),*];
        /// β = K π: each base parameter as a formula in the standard parameters and the
        /// link lengths `L1` … (m), in the order of `BASE_PARAMETERS`.
        pub const BASE_FORMULAS: [&str; #b] = [#(#formulas),*];
        #values
    })
}

/// A finite `f64` as a literal token, negative values as `-x` (shortest round-trip digits).
fn value_literal(x: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(x.abs());
    if x < 0.0 { quote!(-#l) } else { quote!(#l) }
}

/// The run-time `Params` type with its constructor (the link and moment types and the
/// validation are the `dynamics` crate's, at `support`).
fn runtime_params(
    d: &Derivation,
    n: usize,
    support: &TokenStream,
    general: &[crate::general::Constant],
) -> Result<TokenStream, EmitError> {
    let mut names: HashMap<Symbol, TokenStream> = HashMap::new();
    for chain in [&d.chain, &d.absolute.chain] {
        for i in 0..n {
            let il = lit(i);
            names.insert(chain.mass[i], quote!(links[#il].mass));
            names.insert(chain.inertia[i], quote!(links[#il].inertia));
            names.insert(chain.length[i], quote!(links[#il].length));
            names.insert(chain.centroid[i], quote!(links[#il].centroid));
        }
    }
    let h = &d.hydro.symbols;
    for k in 0..n {
        let kl = lit(k);
        names.insert(h.moment0[k], quote!(moments[#kl].m0));
        names.insert(h.moment1[k], quote!(moments[#kl].m1));
        names.insert(h.moment2[k], quote!(moments[#kl].m2));
        names.insert(h.start[k], quote!(moments[#kl].start));
        names.insert(h.end[k], quote!(moments[#kl].end));
    }
    names.insert(h.speed, quote!(speed));
    // Every table entry goes into one pool; the outputs come back in push order.
    let mut exprs = ParamExprs::new(&names);
    let mut mu_index = Vec::new();
    for l in 0..n {
        for k in 0..n {
            mu_index.push((l != k).then(|| exprs.push(&d.absolute.mu[(l, k)])));
        }
    }
    let diag_index: Vec<usize> = d.absolute.diagonal.iter().map(|s| exprs.push(s)).collect();
    // Only the absolute-angle EBT tables are expressions: their relative-angle forms,
    // Λ = Tᵀ Λ^θ T, Ω = Tᵀ Ω^θ, E = Tᵀ E^θ, are suffix sums of them (computed below),
    // where as expressions they would grow as N⁴.
    let table_index = [
        &d.hydro_theta.lambda,
        &d.hydro_theta.omega,
        &d.hydro_theta.stiffness,
    ]
    .map(|m| {
        (0..n * n)
            .map(|ij| exprs.push(&m[(ij / n, ij % n)]))
            .collect::<Vec<_>>()
    });
    let general_index: Vec<usize> = general.iter().map(|c| exprs.push(&c.series)).collect();
    let (param_lets, out) = exprs.finish()?;
    let general_values: Vec<TokenStream> = general_index.iter().map(|&i| out[i].clone()).collect();
    let k = lit(general.len());
    let (general_field, general_let, general_init, general_allow) = if general.is_empty() {
        (quote!(), quote!(), quote!(), quote!())
    } else {
        (
            quote! {
                /// The constants of the general-path functions (parameter-only series).
                general: [f64; #k],
            },
            quote! {
                let general: [f64; #k] = [#(#general_values),*];
            },
            quote!(general,),
            // Call-site spans: see the general functions' `possible_missing_comma` note.
            // The products of the `general` array's entries draw it too, and clippy's
            // early lint pass honours the allowance on the function, not on the `let`.
            quote!(#[allow(clippy::possible_missing_comma)]),
        )
    };
    let rows = |entries: Vec<TokenStream>| -> TokenStream {
        let rows = entries.chunks(n).map(|r| quote!([#(#r),*]));
        quote!([#(#rows),*])
    };
    let mu = rows(
        mu_index
            .iter()
            .map(|i| i.map_or_else(|| quote!(0.0), |i| out[i].clone()))
            .collect(),
    );
    let diag: Vec<TokenStream> = diag_index.iter().map(|&i| out[i].clone()).collect();
    let [lambda_theta, omega_theta, stiffness_theta] =
        table_index.map(|t| rows(t.into_iter().map(|i| out[i].clone()).collect()));
    let (nl, n2l) = (lit(n), lit(2 * n));
    Ok(quote! {
        /// A validated parameter set with every parameter-only constant precomputed,
        /// so each dynamics call costs what a baked call costs plus loads.
        #[derive(Debug, Clone, PartialEq)]
        pub struct Params {
            mu: [[f64; #nl]; #nl],
            diagonal: [f64; #nl],
            lambda: [[f64; #nl]; #nl],
            omega: [[f64; #nl]; #nl],
            stiffness: [[f64; #nl]; #nl],
            lambda_theta: [[f64; #nl]; #nl],
            omega_theta: [[f64; #nl]; #nl],
            stiffness_theta: [[f64; #nl]; #nl],
            mass_linear: [[f64; #nl]; #nl],
            a: [[f64; #n2l]; #n2l],
            b: [[f64; #nl]; #n2l],
            #general_field
        }

        impl Params {
            /// Validates the links, their added-mass moments and the swimming speed U (m/s)
            /// and precomputes μ, Λ, Ω, E (also in the absolute-angle form of forward
            /// dynamics), M and (A, B).
            ///
            /// # Errors
            ///
            /// The first invalid value (the `validate` of the `dynamics` interface, naming
            /// the link, field and value), or `MassNotPositiveDefinite` when M = Λ + H(0) is not positive
            /// definite.
            #general_allow
            pub fn new(links: &[#support::Link; #nl], moments: &[#support::Moments; #nl], speed: f64) -> Result<Params, #support::ParamsError> {
                #support::validate(links, moments, speed)?;
                #param_lets
                #general_let
                let mu: [[f64; #nl]; #nl] = #mu;
                let diagonal: [f64; #nl] = [#(#diag),*];
                let lambda_theta: [[f64; #nl]; #nl] = #lambda_theta;
                let omega_theta: [[f64; #nl]; #nl] = #omega_theta;
                let stiffness_theta: [[f64; #nl]; #nl] = #stiffness_theta;
                // Back to relative angles (θ = T q, T lower triangular of ones):
                // (Tᵀ X)_ij = Σ_(l≥i) X_lj and (X T)_ij = Σ_(k≥j) X_ik, as suffix sums.
                let rows_summed = |x: [[f64; #nl]; #nl]| {
                    let mut y = x;
                    for i in (0..#nl - 1).rev() {
                        for j in 0..#nl {
                            y[i][j] += y[i + 1][j];
                        }
                    }
                    y
                };
                let columns_summed = |x: [[f64; #nl]; #nl]| {
                    let mut y = x;
                    for row in &mut y {
                        for j in (0..#nl - 1).rev() {
                            row[j] += row[j + 1];
                        }
                    }
                    y
                };
                let lambda = columns_summed(rows_summed(lambda_theta));
                let omega = rows_summed(omega_theta);
                let stiffness = rows_summed(stiffness_theta);
                // M = Λ + H(0) = Tᵀ (Λ^θ + M^θ(0)) T, with M^θ(0) the diagonal and μ.
                let mut mass_theta = lambda_theta;
                for (l, row) in mass_theta.iter_mut().enumerate() {
                    for (k, m) in row.iter_mut().enumerate() {
                        *m += if l == k { diagonal[l] } else { mu[l][k] };
                    }
                }
                let mass_linear = columns_summed(rows_summed(mass_theta));
                // Cholesky factor of M, then A = [[0, I], [−M⁻¹E, −M⁻¹Ω]], B = [0; M⁻¹].
                let mut chol = [[0.0; #nl]; #nl];
                for j in 0..#nl {
                    let mut d = mass_linear[j][j];
                    for k in 0..j {
                        d -= chol[j][k] * chol[j][k];
                    }
                    if !(d > 0.0) || !d.is_finite() {
                        return Err(#support::ParamsError::MassNotPositiveDefinite);
                    }
                    let d = sqrt(d);
                    chol[j][j] = d;
                    for i in j + 1..#nl {
                        let mut s = mass_linear[i][j];
                        for k in 0..j {
                            s -= chol[i][k] * chol[j][k];
                        }
                        chol[i][j] = s / d;
                    }
                }
                let solve = |rhs: [f64; #nl]| -> [f64; #nl] {
                    let mut y = rhs;
                    for i in 0..#nl {
                        for k in 0..i {
                            y[i] -= chol[i][k] * y[k];
                        }
                        y[i] /= chol[i][i];
                    }
                    for i in (0..#nl).rev() {
                        for k in i + 1..#nl {
                            y[i] -= chol[k][i] * y[k];
                        }
                        y[i] /= chol[i][i];
                    }
                    y
                };
                let mut a = [[0.0; #n2l]; #n2l];
                let mut b = [[0.0; #nl]; #n2l];
                for j in 0..#nl {
                    a[j][#nl + j] = 1.0;
                    let mut unit = [0.0; #nl];
                    unit[j] = 1.0;
                    let col_b = solve(unit);
                    let col_e = solve(core::array::from_fn(|i| stiffness[i][j]));
                    let col_o = solve(core::array::from_fn(|i| omega[i][j]));
                    for i in 0..#nl {
                        b[#nl + i][j] = col_b[i];
                        a[#nl + i][j] = -col_e[i];
                        a[#nl + i][#nl + j] = -col_o[i];
                    }
                }
                Ok(Params { mu, diagonal, lambda, omega, stiffness, lambda_theta, omega_theta, stiffness_theta, mass_linear, a, b, #general_init })
            }
        }

        /// Square root by Newton's iteration from a bit-level initial guess, so the
        /// constructor needs no `std` (accurate to the last bit after the final steps).
        fn sqrt(x: f64) -> f64 {
            let mut r = f64::from_bits((x.to_bits() >> 1) + (1023_u64 << 51));
            for _ in 0..8 {
                r = 0.5 * (r + x / r);
            }
            r
        }
    })
}

/// What the module's emitted functions use, gathered as each is emitted: whether any
/// calls `sin_cos`, which fused helpers, and the operation counts.
struct Used<'a> {
    trig: &'a mut bool,
    fused: &'a mut std::collections::HashSet<String>,
    stats: &'a mut Vec<(String, crate::OpCount)>,
}

/// One function of the general path (`derived`, its emitted `body`, arguments and return
/// type) as a module item, its uses recorded in `used`.
fn general_item(
    derived: &crate::general::Derived,
    body: &TokenStream,
    args: &[TokenStream],
    ret: &TokenStream,
    receiver: &TokenStream,
    used: &mut Used<'_>,
) -> Result<TokenStream, EmitError> {
    let name = format_ident!("{}", derived.name);
    let d = doc(&derived.doc);
    let idents = idents_of(body);
    *used.trig |= idents.contains("sin_cos");
    used.fused.extend(
        crate::fused::NAMES
            .iter()
            .filter(|n| idents.contains(**n))
            .map(|n| n.to_string()),
    );
    used.stats
        .push((derived.name.clone(), count_function(body)?));
    // Every token of the expansion carries the macro's call-site span, so clippy's
    // `possible_missing_comma` (a binary minus at the start of a line inside an array
    // literal, judged by spans) cannot tell the matrix rows' `a - b` from `a, -b`.
    Ok(quote! {
        #d
        #[inline]
        #[must_use]
        #[allow(clippy::possible_missing_comma)]
        pub fn #name(#receiver #(#args),*) -> #ret {
            #body
        }
    })
}

/// The run-time `FloatingParams` type: the floating-base functions' constants, computed by
/// its constructor from a forebody and the links, and the functions as its methods.
fn floating_params(
    fd: &FloatingDynamics,
    support: &TokenStream,
    general: &[crate::general::Constant],
    items: &[TokenStream],
) -> Result<TokenStream, EmitError> {
    let chain = &fd.chain;
    let n = chain.links();
    let mut names: HashMap<Symbol, TokenStream> = HashMap::new();
    for i in 0..n {
        let il = lit(i);
        names.insert(chain.tail.mass[i], quote!(links[#il].mass));
        names.insert(chain.tail.inertia[i], quote!(links[#il].inertia));
        names.insert(chain.tail.length[i], quote!(links[#il].length));
        names.insert(chain.tail.centroid[i], quote!(links[#il].centroid));
    }
    names.insert(chain.mass, quote!(forebody.mass));
    names.insert(chain.inertia, quote!(forebody.inertia));
    names.insert(chain.centroid, quote!(forebody.centroid));
    let mut exprs = ParamExprs::new(&names);
    let index: Vec<usize> = general.iter().map(|c| exprs.push(&c.series)).collect();
    let (lets, out) = exprs.finish()?;
    let values = index.iter().map(|&i| out[i].clone());
    let (k, nl) = (lit(general.len()), lit(n));
    Ok(quote! {
        /// The floating-base model's parameters (docs/model.md §11.6): every parameter-only
        /// constant of H_f and c_f, computed once from the forebody and the links.
        #[derive(Debug, Clone, PartialEq)]
        pub struct FloatingParams {
            general: [f64; #k],
        }

        impl FloatingParams {
            /// Validates the forebody and the links (SI) and precomputes the constants.
            ///
            /// # Errors
            ///
            /// The first invalid value, naming its field: the forebody's
            /// (`validate_forebody` of the `dynamics` interface), then the links'.
            pub fn new(forebody: &#support::Forebody, links: &[#support::Link; #nl]) -> Result<FloatingParams, #support::ParamsError> {
                #support::validate_forebody(forebody)?;
                // The links' ranges; the rigid floating base has no water, so no added-mass
                // moments or speed to check.
                #support::validate(links, &[#support::Moments::default(); #nl], 0.0)?;
                #lets
                // Call-site spans: see the general functions' `possible_missing_comma` note.
                #[allow(clippy::possible_missing_comma)]
                let general: [f64; #k] = [#(#values),*];
                Ok(FloatingParams { general })
            }

            #(#items)*
        }
    })
}

/// `impl Dynamics` for the module: on the unit struct `Model` (baked) or on `Params` (run
/// time), each method a shape check of the slices and a call of the array function.
fn interface_impl(
    support: &TokenStream,
    runtime: bool,
    module: &str,
    derivatives: bool,
) -> TokenStream {
    let ty = if runtime {
        quote!(Params)
    } else {
        quote!(Model)
    };
    let call = |f: &str, args: &[&str]| -> TokenStream {
        let f = format_ident!("{f}");
        let args = args.iter().map(|a| {
            let a = format_ident!("{a}");
            quote!(#support::shape::array(#a))
        });
        if runtime {
            quote!(Params::#f(self, #(#args),*))
        } else {
            quote!(#f(#(#args),*))
        }
    };
    let method = |f: &str, args: &[&str], out: &str, put: &str| -> TokenStream {
        let (name, c) = (format_ident!("{f}"), call(f, args));
        let (o, put) = (format_ident!("{out}"), format_ident!("{put}"));
        let params = args.iter().map(|a| {
            let a = format_ident!("{a}");
            quote!(#a: &[f64])
        });
        quote! {
            #[inline]
            #[track_caller]
            fn #name(&self, #(#params,)* #o: &mut [f64]) {
                #support::shape::#put(&#c, #o)
            }
        }
    };
    let methods = [
        method("inertia", &["q"], "h", "put_matrix"),
        method("coriolis", &["q", "qd"], "c", "put_vector"),
        method("coriolis_matrix", &["q", "qd"], "cm", "put_matrix"),
        method("inverse_dynamics", &["q", "qd", "qdd"], "tau", "put_vector"),
        method(
            "inverse_dynamics_hydro",
            &["q", "qd", "qdd"],
            "tau",
            "put_vector",
        ),
        method("forward_dynamics", &["q", "qd", "tau"], "qdd", "put_vector"),
        method(
            "forward_dynamics_hydro",
            &["q", "qd", "tau"],
            "qdd",
            "put_vector",
        ),
        method(
            "forward_dynamics_linear",
            &["q", "qd", "tau"],
            "qdd",
            "put_vector",
        ),
        method("mass_linear", &[], "m", "put_matrix"),
    ];
    let (both, hydro, state_space) = (
        call("inertia_and_coriolis", &["q", "qd"]),
        call("hydro", &[]),
        call("state_space", &[]),
    );
    let derivative_methods = if derivatives {
        let inverse = |f: &str| {
            let (name, c) = (format_ident!("{f}"), call(f, &["q", "qd", "qdd"]));
            quote! {
                #[inline]
                #[track_caller]
                fn #name(&self, q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]) {
                    let (a, b) = #c;
                    #support::shape::put_matrix(&a, dtau_dq);
                    #support::shape::put_matrix(&b, dtau_dqd);
                }
            }
        };
        let forward = |f: &str| {
            let (name, c) = (format_ident!("{f}"), call(f, &["q", "qd", "tau"]));
            quote! {
                #[inline]
                #[track_caller]
                #[allow(clippy::too_many_arguments)]
                fn #name(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]) {
                    let (x, a, b, m) = #c;
                    #support::shape::put_vector(&x, qdd);
                    #support::shape::put_matrix(&a, dqdd_dq);
                    #support::shape::put_matrix(&b, dqdd_dqd);
                    #support::shape::put_matrix(&m, dqdd_dtau);
                }
            }
        };
        [
            inverse("inverse_dynamics_derivatives"),
            inverse("inverse_dynamics_hydro_derivatives"),
            forward("forward_dynamics_derivatives"),
            forward("forward_dynamics_hydro_derivatives"),
        ]
        .into_iter()
        .collect()
    } else {
        TokenStream::new()
    };
    let evaluator = format!(
        "generated module `{module}` ({})",
        if runtime {
            "run-time parameters"
        } else {
            "baked parameters"
        }
    );
    let unit = (!runtime).then(|| {
        quote! {
            /// The module's dynamics as a value of the `Dynamics` interface (the functions
            /// above behind slices).
            #[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
            pub struct Model;
        }
    });
    quote! {
        #unit
        impl #support::Dynamics for #ty {
            #[inline]
            fn links(&self) -> usize {
                LINKS
            }
            fn evaluator(&self) -> &str {
                #evaluator
            }
            #(#methods)*
            #[inline]
            #[track_caller]
            fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
                let (hm, cv) = #both;
                #support::shape::put_matrix(&hm, h);
                #support::shape::put_vector(&cv, c);
            }
            #[inline]
            #[track_caller]
            fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
                let (l, o, e) = #hydro;
                #support::shape::put_matrix(&l, lambda);
                #support::shape::put_matrix(&o, omega);
                #support::shape::put_matrix(&e, stiffness);
            }
            #[inline]
            #[track_caller]
            fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
                let (am, bm) = #state_space;
                #support::shape::put_matrix(&am, a);
                #support::shape::put_matrix(&bm, b);
            }
            #derivative_methods
        }
    }
}

/// `forward_dynamics_derivatives` and `forward_dynamics_hydro_derivatives` (docs/model.md
/// §13): H and c from the template `inertia_and_coriolis` (plus Λ, Ω, E from `hydro`), the
/// solve and the products in [`forward_derivative_support`], ∂τ/∂q and ∂τ/∂q̇ from the
/// general path's `inverse_dynamics_derivatives` at the solved q̈.
fn forward_derivative_items(runtime: bool, receiver: &TokenStream) -> Vec<TokenStream> {
    let call = |f: &str, args: TokenStream| {
        let f = format_ident!("{f}");
        if runtime {
            quote!(self.#f(#args))
        } else {
            quote!(#f(#args))
        }
    };
    let both = call("inertia_and_coriolis", quote!(q, qd));
    let hydro = call("hydro", quote!());
    let rigid = call("inverse_dynamics_derivatives", quote!(q, qd, qdd));
    let with_water = call("inverse_dynamics_hydro_derivatives", quote!(q, qd, qdd));
    let rigid_doc = doc(
        "The rigid forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §13): \
         (q̈ = H⁻¹(τ − c) in rad/s², ∂q̈/∂q = −H⁻¹ ∂τ/∂q in 1/s², ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ in 1/s, \
         ∂q̈/∂τ = H⁻¹ in 1/(kg·m²)), each matrix N × N with `m[i][j]` = ∂q̈_i/∂x_j; ∂τ from \
         `inverse_dynamics_derivatives` at this q̈, H by LDLᵀ.",
    );
    let hydro_doc = doc(
        "Model D's forward dynamics and its derivatives at (q, q̇, τ) (docs/model.md §13): \
         (q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), ∂q̈/∂q = −(H + Λ)⁻¹ ∂τ_D/∂q, \
         ∂q̈/∂q̇ = −(H + Λ)⁻¹ ∂τ_D/∂q̇, ∂q̈/∂τ = (H + Λ)⁻¹), SI as `forward_dynamics_derivatives`.",
    );
    vec![
        quote! {
            #rigid_doc
            #[inline]
            #[must_use]
            pub fn forward_dynamics_derivatives(#receiver q: &[f64; LINKS], qd: &[f64; LINKS], tau: &[f64; LINKS]) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
                let (h, c) = #both;
                let rhs: [f64; LINKS] = core::array::from_fn(|i| tau[i] - c[i]);
                forward_derivatives(h, rhs, |qdd| #rigid)
            }
        },
        quote! {
            #hydro_doc
            #[inline]
            #[must_use]
            pub fn forward_dynamics_hydro_derivatives(#receiver q: &[f64; LINKS], qd: &[f64; LINKS], tau: &[f64; LINKS]) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
                let (h, c) = #both;
                let (lambda, omega, stiffness) = #hydro;
                let m: Matrix = core::array::from_fn(|i| core::array::from_fn(|j| h[i][j] + lambda[i][j]));
                let rhs: [f64; LINKS] = core::array::from_fn(|i| {
                    let load: f64 = omega[i]
                        .iter()
                        .zip(qd)
                        .chain(stiffness[i].iter().zip(q))
                        .map(|(a, x)| a * x)
                        .sum();
                    tau[i] - c[i] - load
                });
                forward_derivatives(m, rhs, |qdd| #with_water)
            }
        },
    ]
}

/// The module-private solve of the forward-dynamics derivatives: M = LDLᵀ (M symmetric
/// positive definite; a non-positive pivot gives NaN, no panic), then
/// (M⁻¹ rhs, −M⁻¹ A, −M⁻¹ B, M⁻¹) with (A, B) the inverse-dynamics derivatives at M⁻¹ rhs.
fn forward_derivative_support() -> TokenStream {
    quote! {
        /// (q̈, −M⁻¹ ∂τ/∂q, −M⁻¹ ∂τ/∂q̇, M⁻¹) with q̈ = M⁻¹ `rhs` for the mass matrix `m`
        /// (symmetric positive definite, factored as LDLᵀ) and the inverse-dynamics
        /// derivatives `derivatives(q̈)`.
        #[inline]
        #[allow(clippy::needless_range_loop)]
        fn forward_derivatives(
            m: Matrix,
            rhs: [f64; LINKS],
            derivatives: impl FnOnce(&[f64; LINKS]) -> (Matrix, Matrix),
        ) -> ([f64; LINKS], Matrix, Matrix, Matrix) {
            let mut f = m;
            for j in 0..LINKS {
                let mut d = f[j][j];
                for k in 0..j {
                    d -= f[j][k] * f[j][k] * f[k][k];
                }
                f[j][j] = d;
                for i in j + 1..LINKS {
                    let mut s = f[i][j];
                    for k in 0..j {
                        s -= f[i][k] * f[j][k] * f[k][k];
                    }
                    f[i][j] = s / d;
                }
            }
            let solve = |b: &mut [f64; LINKS]| {
                for i in 0..LINKS {
                    for k in 0..i {
                        b[i] -= f[i][k] * b[k];
                    }
                }
                for i in 0..LINKS {
                    b[i] /= f[i][i];
                }
                for i in (0..LINKS).rev() {
                    for k in i + 1..LINKS {
                        b[i] -= f[k][i] * b[k];
                    }
                }
            };
            let mut inverse = [[0.0; LINKS]; LINKS];
            for j in 0..LINKS {
                let mut e = [0.0; LINKS];
                e[j] = 1.0;
                solve(&mut e);
                for i in 0..LINKS {
                    inverse[i][j] = e[i];
                }
            }
            let mut qdd = rhs;
            solve(&mut qdd);
            let (dq, dqd) = derivatives(&qdd);
            let times = |x: &Matrix| -> Matrix {
                core::array::from_fn(|i| {
                    core::array::from_fn(|j| -(0..LINKS).map(|k| inverse[i][k] * x[k][j]).sum::<f64>())
                })
            };
            (qdd, times(&dq), times(&dqd), inverse)
        }
    }
}

/// The `dynamics` crate's source as a sibling module `fishdyn_dynamics`, for a standalone file
/// that depends on nothing: its items without the crate attributes and tests.
fn inline_support() -> Result<TokenStream, EmitError> {
    let file = syn::parse_file(dynamics::SOURCE)
        .map_err(|e| EmitError::Derivation(format!("dynamics source: {e}")))?;
    // Not the items behind a `cfg` (the tests, the `alloc` feature's), nor the modules kept
    // in files of their own (`integrate`: a simulator's, not the interface's), nor the
    // crate's own copy of its source.
    let has_cfg = |attrs: &[syn::Attribute]| attrs.iter().any(|a| a.path().is_ident("cfg"));
    let items = file.items.into_iter().filter(|item| match item {
        syn::Item::Mod(m) => !has_cfg(&m.attrs) && m.content.is_some(),
        syn::Item::Impl(i) => !has_cfg(&i.attrs),
        syn::Item::ExternCrate(e) => !has_cfg(&e.attrs),
        syn::Item::Const(c) => c.ident != "SOURCE",
        _ => true,
    });
    Ok(quote! {
        /// The dynamics interface (the `dynamics` crate's source, inlined so this file
        /// depends on nothing): the `Dynamics` trait, `Link`, `Moments`, `validate`.
        pub mod fishdyn_dynamics {
            #(#items)*
        }
    })
}
