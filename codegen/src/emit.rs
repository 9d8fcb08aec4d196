//! Assembles the generated module (docs/generator.md §1): the request checked, the
//! template functions, the general path's functions, the forward-dynamics derivatives, the
//! floating-base functions and the eight-state variants, then the module around them with
//! its helpers (`sin_cos`, the fused multiply-adds, `F64x8`), in run-time mode the `Params`
//! type, and the `Dynamics` implementation.

use crate::forward_derivatives::forward_derivative_items;
use crate::general::{self, Derived, Sources};
use crate::identification::identification_constants;
use crate::inline_support::inline_support;
use crate::interface::interface_impl;
use crate::runtime_params::{floating_params, runtime_params};
use crate::source::{RuntimeZeros, Source, Table};
use crate::stats::count_function;
use crate::templates::Emitter;
use crate::tokens::{arg, doc, idents, matrix_ty};
use crate::value::lit;
use crate::{
    Base, EmitError, Emitted, Function, GeneralFunction, MAX_LINKS, OpCount, ParamMode, Request,
    Support,
};
use models::{Bindings, Constants, Derivation};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use std::collections::{HashMap, HashSet};
use symbolic::Series;
use symbolic::mechanics::floating::{self, FloatingDynamics};

/// Generates the module for `req`.
pub fn emit(req: &Request) -> Result<Emitted, EmitError> {
    let (module, derivation) = check(req)?;
    let n = req.links;
    let functions = req.functions_to_emit();
    let tables = Tables::of(req, &derivation)?;
    let em = Emitter {
        n,
        src: tables.source(),
    };
    let runtime = matches!(req.params, ParamMode::Runtime);
    let receiver = if runtime { quote!(&self,) } else { quote!() };
    let mut uses = Uses::default();
    let mut items = template_items(&em, &functions, &receiver, &mut uses)?;
    let loads = em.src.has_loads();
    if loads {
        for (name, body, item) in crate::loads::load_items(&em) {
            uses.record(&name, &body)?;
            items.push(item);
        }
    }
    let bindings = match &req.params {
        ParamMode::Baked(v) => Some(
            derivation
                .bindings(v)
                .map_err(|e| EmitError::Parameters(e.to_string()))?,
        ),
        ParamMode::Runtime => None,
    };
    let general_functions = req.general_to_emit();
    let mut sources = Sources::new(&derivation.chain, &derivation.hydro);
    let general = general_items(
        n,
        &general_functions,
        &mut sources,
        bindings.as_ref(),
        &receiver,
        &mut uses,
        loads.then_some(&em),
    )?;
    items.extend(general.items);
    let mut lifted = general.lifted;
    // The forward-dynamics derivatives from the inverse ones, in a module that has the
    // template functions they call.
    let complete = Function::ALL.iter().all(|f| functions.contains(f));
    let derivatives = complete && general_functions.contains(&GeneralFunction::Derivatives);
    if derivatives {
        for (name, body, item) in forward_derivative_items(&em, &receiver) {
            uses.record(&name, &body)?;
            items.push(item);
            lifted.push(crate::batch::Extra {
                name,
                body,
                inputs: ["q", "qd", "tau"],
                vector: true,
                matrices: 3,
            });
        }
    }
    let identification = if general_functions.iter().any(|g| g.takes_speed()) {
        identification_constants(&mut sources, &req.params)?
    } else {
        TokenStream::new()
    };
    let floating = floating_items(req, bindings.as_ref(), &receiver, &mut uses)?;
    // The eight-state variants of H + c and forward dynamics, after the scalar functions.
    let batched = crate::batch::emit(&em, &functions, &receiver, &lifted)?;
    items.extend(batched.items);
    uses.trig |= batched.uses_trig;
    let support = req.support.path();
    let parts = Parts {
        body: if runtime {
            let params = runtime_params(&derivation, n, &support, &general.constants)?;
            quote! {
                #params
                impl Params {
                    #(#items)*
                }
            }
        } else {
            quote!(#(#items)*)
        },
        identification,
        floating: floating_module(n, runtime, &support, floating)?,
        interface: if complete {
            interface_impl(&support, runtime, &req.module, derivatives, loads)
        } else {
            TokenStream::new()
        },
        helpers: helpers(&uses, batched.support)?,
    };
    let tokens = assemble(req, &module, parts);
    let tokens = match req.support {
        Support::Crate => tokens,
        Support::Inline => {
            let inline = inline_support()?;
            quote!(#inline #tokens)
        }
    };
    Ok(Emitted {
        tokens,
        stats: uses.stats,
    })
}

/// The request's module name as an identifier and its chain's derivation, or why the
/// request cannot be emitted.
fn check(req: &Request) -> Result<(syn::Ident, Derivation), EmitError> {
    let n = req.links;
    if n == 0 || n > MAX_LINKS {
        return Err(EmitError::Links(n));
    }
    let module: syn::Ident =
        syn::parse_str(&req.module).map_err(|_| EmitError::ModuleName(req.module.clone()))?;
    if req.support == Support::Inline && req.module == crate::INLINE_SUPPORT_MODULE {
        return Err(EmitError::ModuleName(req.module.clone()));
    }
    if let ParamMode::Baked(v) = &req.params
        && v.len() != n
    {
        return Err(EmitError::ValueCount {
            expected: n,
            got: v.len(),
        });
    }
    if let Some(loads) = req.loads.as_ref().filter(|l| !l.is_none()) {
        check_loads(req, loads)?;
    }
    let derivation = Derivation::new(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
    Ok((module, derivation))
}

/// Why `loads` cannot be folded into `req`'s module, if they cannot: run-time parameters
/// carry none, the regressors and the floating base have no load terms, and the general
/// path's twins of the templates are the rigid chain's.
fn check_loads(req: &Request, loads: &models::Loads) -> Result<(), EmitError> {
    if matches!(req.params, ParamMode::Runtime) {
        return Err(EmitError::Loads(
            "run-time parameters carry no gravity, buoyancy, joint friction or armature; bake \
             the geometry instead (docs/generator.md §18)"
                .to_string(),
        ));
    }
    if let Some(g) = req.general.iter().find(|g| g.takes_speed()) {
        return Err(EmitError::Loads(format!(
            "the identification regressor `{}` has no gravity, buoyancy or friction columns \
             (docs/model.md §12); emit it for the chain without loads",
            g.name()
        )));
    }
    if matches!(req.base, Base::Floating(_)) {
        return Err(EmitError::Loads(
            "the floating-base model has no gravity, buoyancy or joint friction (docs/model.md \
             §11.6); emit it for the chain without loads"
                .to_string(),
        ));
    }
    // The general path's twins of the templates are the rigid chain's: with loads they would
    // differ from the module's own functions of the same meaning.
    let armature = loads.terms.iter().any(|t| t.armature != 0.0);
    let rigid = |g: &&GeneralFunction| match g {
        GeneralFunction::InverseDynamics | GeneralFunction::InverseDynamicsHydro => true,
        GeneralFunction::Inertia => armature,
        _ => false,
    };
    if let Some(g) = req.general.iter().find(rigid) {
        return Err(EmitError::Loads(format!(
            "the general path's `{}` is the rigid chain's, without this chain's loads; \
             the module's own `{}` carries them",
            g.emitted_name(),
            g.name()
        )));
    }
    if loads.links.len() != req.links {
        return Err(EmitError::ValueCount {
            expected: req.links,
            got: loads.links.len(),
        });
    }
    Ok(())
}

/// The parameter-only tables the template bodies read: evaluated (baked), or the
/// structural zeros of the run-time ones.
enum Tables {
    Baked(Box<Constants>),
    Runtime(RuntimeZeros),
}

impl Tables {
    fn of(req: &Request, derivation: &Derivation) -> Result<Tables, EmitError> {
        let n = req.links;
        Ok(match &req.params {
            ParamMode::Baked(v) => {
                let parameters = |e: models::ModelError| EmitError::Parameters(e.to_string());
                let mut c = Constants::evaluate(derivation, v).map_err(parameters)?;
                if let Some(loads) = req.loads.as_ref().filter(|l| !l.is_none()) {
                    c = c.with_loads(loads).map_err(parameters)?;
                }
                Tables::Baked(Box::new(c))
            }
            ParamMode::Runtime => {
                let z = |m: &symbolic::Matrix<Series>| {
                    (0..n)
                        .map(|i| (0..n).map(|j| m[(i, j)].is_zero()).collect())
                        .collect()
                };
                Tables::Runtime(RuntimeZeros {
                    lambda: z(&derivation.hydro.lambda),
                    omega: z(&derivation.hydro.omega),
                    stiffness: z(&derivation.hydro.stiffness),
                    lambda_theta: z(&derivation.hydro_theta.lambda),
                    omega_theta: z(&derivation.hydro_theta.omega),
                    stiffness_theta: z(&derivation.hydro_theta.stiffness),
                })
            }
        })
    }

    fn source(&self) -> Source<'_> {
        match self {
            Tables::Baked(c) => Source::Baked(c.as_ref()),
            Tables::Runtime(z) => Source::Runtime(z),
        }
    }
}

/// What the module's emitted functions use, gathered as each is emitted: whether any
/// calls `sin_cos`, which fused helpers, and the operation counts in emission order.
#[derive(Default)]
struct Uses {
    trig: bool,
    /// Which of `coulomb_sign` and `smooth_sign` (the joint friction's) are called.
    signs: HashSet<&'static str>,
    fused: HashSet<String>,
    stats: Vec<(String, OpCount)>,
}

impl Uses {
    /// Records what the function `name` with `body` uses.
    fn record(&mut self, name: &str, body: &TokenStream) -> Result<(), EmitError> {
        let idents = idents(body);
        self.trig |= idents.contains("sin_cos");
        for sign in ["coulomb_sign", "smooth_sign"] {
            if idents.contains(sign) {
                self.signs.insert(sign);
            }
        }
        self.fused.extend(
            crate::fused::NAMES
                .iter()
                .filter(|n| idents.contains(**n))
                .map(|n| n.to_string()),
        );
        self.stats.push((name.to_string(), count_function(body)?));
        Ok(())
    }
}

/// A template function's doc, body, argument names and return type.
struct Template {
    doc: String,
    body: TokenStream,
    args: Vec<&'static str>,
    ret: TokenStream,
}

/// The template function `f` of `em`'s chain.
fn template(em: &Emitter, f: Function) -> Template {
    let n = em.n;
    let n2 = 2 * n;
    let nl = lit(n);
    let (doc, body, args, ret): (&str, TokenStream, Vec<&str>, TokenStream) = match f {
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
    // With loads the dynamics carry them too (docs/generator.md §18).
    let loads = match f {
        _ if !em.src.has_loads() => "",
        Function::InverseDynamics | Function::InverseDynamicsHydro => {
            " With this chain's loads: + g(q) + τ_f(q̇), gravity and buoyancy (`gravity`) and the joint friction with the exact Coulomb law (`joint_friction`)."
        }
        Function::ForwardDynamics | Function::ForwardDynamicsHydro => {
            " With this chain's loads, τ less g(q) and the joint friction with the smooth Coulomb law f tanh(q̇/ω_s) (docs/model.md §13)."
        }
        Function::ForwardDynamicsLinear | Function::StateSpace => {
            " With this chain's loads, about q = 0: E + ∂g/∂q(0) for E, Ω + diag(d) for Ω, and τ − g(0) for τ."
        }
        _ => "",
    };
    Template {
        doc: format!("{doc}{loads}"),
        body,
        args,
        ret,
    }
}

/// The template functions of `functions` as module items, their uses recorded.
fn template_items(
    em: &Emitter,
    functions: &[Function],
    receiver: &TokenStream,
    uses: &mut Uses,
) -> Result<Vec<TokenStream>, EmitError> {
    let mut items = Vec::new();
    for &f in functions {
        let Template {
            doc: text,
            body,
            args,
            ret,
        } = template(em, f);
        let name = format_ident!("{}", f.name());
        let args: Vec<TokenStream> = args.iter().map(|a| arg(a, &body, em.n)).collect();
        let d = doc(&text);
        uses.record(f.name(), &body)?;
        // Call-site spans: see the general functions' `possible_missing_comma` note (the
        // loads' terms can start a matrix entry's line with a binary minus too).
        items.push(quote! {
            #d
            #[inline]
            #[must_use]
            #[allow(clippy::possible_missing_comma)]
            pub fn #name(#receiver #(#args),*) -> #ret {
                #body
            }
        });
    }
    Ok(items)
}

/// The general path's functions of a module: the items, the run-time constants they read
/// from `Params` (empty when baked) and those to lift onto eight lanes (the derivatives).
struct GeneralItems {
    items: Vec<TokenStream>,
    constants: Vec<general::Constant>,
    lifted: Vec<crate::batch::Extra>,
}

/// The general path's functions `requested`: baked constants folded with `bindings`,
/// run-time ones collected into the `general` table.
fn general_items(
    n: usize,
    requested: &[GeneralFunction],
    sources: &mut Sources<'_>,
    bindings: Option<&Bindings>,
    receiver: &TokenStream,
    uses: &mut Uses,
    loads: Option<&Emitter>,
) -> Result<GeneralItems, EmitError> {
    let mut out = GeneralItems {
        items: Vec::new(),
        constants: Vec::new(),
        lifted: Vec::new(),
    };
    let mut index = HashMap::new();
    let derived_all = requested
        .iter()
        .map(|g| sources.derived_all(*g))
        .collect::<Result<Vec<_>, _>>()?;
    for mut derived in derived_all.into_iter().flatten() {
        let mut constants = match bindings {
            Some(b) => general::Constants::Baked(b),
            None => general::Constants::Runtime(&mut out.constants),
        };
        let mut body = general::emit_body(&derived, &mut constants, &mut index)?;
        // The derivatives of a module with loads carry the loads' part too.
        if let Some(em) = loads.filter(|_| derived.blocks > 1) {
            body = crate::loads::with_load_derivatives(em, &body)?;
            derived.doc.push_str(
                " With this chain's loads: + ∂g/∂q on ∂τ/∂q and + diag(d) on ∂τ/∂q̇ (the exact \
                 Coulomb law has no slope away from q̇_i = 0, and is taken as having none there).",
            );
        }
        let mut args: Vec<TokenStream> = ["q", "qd", "qdd"]
            .iter()
            .map(|a| arg(a, &body, n))
            .collect();
        if derived.speed.is_some() {
            args.push(if idents(&body).contains("u") {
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
        out.items
            .push(general_item(&derived, &body, &args, &ret, receiver, uses)?);
        if derived.blocks > 1 {
            out.lifted.push(crate::batch::Extra {
                name: derived.name.clone(),
                body,
                inputs: ["q", "qd", "qdd"],
                vector: false,
                matrices: derived.blocks,
            });
        }
    }
    Ok(out)
}

/// One function of the general path (`derived`, its emitted `body`, arguments and return
/// type) as a module item, its uses recorded.
fn general_item(
    derived: &Derived,
    body: &TokenStream,
    args: &[TokenStream],
    ret: &TokenStream,
    receiver: &TokenStream,
    uses: &mut Uses,
) -> Result<TokenStream, EmitError> {
    let name = format_ident!("{}", derived.name);
    let d = doc(&derived.doc);
    uses.record(&derived.name, body)?;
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

/// The floating-base model of a module (docs/model.md §11.6): its derivation, its two
/// functions and the run-time constants they read (empty when baked).
struct Floating {
    dynamics: FloatingDynamics,
    items: Vec<TokenStream>,
    constants: Vec<general::Constant>,
}

/// The floating-base functions through the general path, if the request has a floating
/// base: folded with `bindings` and the forebody when baked.
fn floating_items(
    req: &Request,
    bindings: Option<&Bindings>,
    receiver: &TokenStream,
    uses: &mut Uses,
) -> Result<Option<Floating>, EmitError> {
    let Base::Floating(forebody) = req.base else {
        return Ok(None);
    };
    let n = req.links;
    let dof = n + floating::BASE;
    let fd = FloatingDynamics::derive(n).map_err(|e| EmitError::Derivation(e.to_string()))?;
    let bindings = match (bindings, forebody) {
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
    let mut out = Floating {
        items: Vec::new(),
        constants: Vec::new(),
        dynamics: fd,
    };
    let mut index = HashMap::new();
    let signatures: [&[&str]; 2] = [&["q"], &["q", "qd"]];
    for (derived, sig) in general::floating(&out.dynamics).iter().zip(signatures) {
        let mut constants = match &bindings {
            Some(b) => general::Constants::Baked(b),
            None => general::Constants::Runtime(&mut out.constants),
        };
        let body = general::emit_body(derived, &mut constants, &mut index)?;
        let args: Vec<TokenStream> = sig.iter().map(|a| arg(a, &body, dof)).collect();
        let ret = if derived.matrix.cols() == 1 {
            let r = lit(dof);
            quote!([f64; #r])
        } else {
            quote!(FloatingMatrix)
        };
        out.items
            .push(general_item(derived, &body, &args, &ret, receiver, uses)?);
    }
    Ok(Some(out))
}

/// The floating-base part of the module: its size and matrix type, and its functions as
/// free functions (baked) or methods of `FloatingParams` (run time).
fn floating_module(
    n: usize,
    runtime: bool,
    support: &TokenStream,
    floating: Option<Floating>,
) -> Result<TokenStream, EmitError> {
    let Some(f) = floating else {
        return Ok(TokenStream::new());
    };
    let dof = lit(n + floating::BASE);
    let items = &f.items;
    let functions = if runtime {
        floating_params(&f.dynamics, support, &f.constants, items)?
    } else {
        quote!(#(#items)*)
    };
    Ok(quote! {
        /// Degrees of freedom of the floating-base model, N + 3: Q = (x, y, ψ, q_1 … q_N).
        pub const FLOATING_DOF: usize = #dof;
        /// An (N + 3) × (N + 3) matrix of the floating-base model, row-major.
        pub type FloatingMatrix = [[f64; #dof]; #dof];
        #functions
    })
}

/// The module's private helpers the functions call: the fused multiply-adds, `sin_cos`,
/// and the eight-lane support `batch_support` of the `_x8` variants.
fn helpers(uses: &Uses, batch_support: TokenStream) -> Result<TokenStream, EmitError> {
    let fused = crate::fused::helpers(&uses.fused)?;
    let signs = crate::loads::sign_helpers(&uses.signs)?;
    let sin_cos: TokenStream = if uses.trig {
        models::sin_cos::SOURCE
            .parse()
            .map_err(|e| EmitError::Derivation(format!("sin_cos source: {e}")))?
    } else {
        TokenStream::new()
    };
    Ok(quote!(#fused #sin_cos #batch_support #signs))
}

/// The parts of the module, in the order they are written after its types.
struct Parts {
    body: TokenStream,
    identification: TokenStream,
    floating: TokenStream,
    interface: TokenStream,
    helpers: TokenStream,
}

/// The module `module` with its header, its types and `parts`.
fn assemble(req: &Request, module: &syn::Ident, parts: Parts) -> TokenStream {
    let n = req.links;
    let (nl, n2l) = (lit(n), lit(2 * n));
    let header = format!(
        " Dynamics of a {n}-link planar chain ({}), generated by fishdyn-codegen {} from {}. \
         Do not edit: regenerate instead. All quantities SI; joint angles are relative \
         (θ_i = q_1 + … + q_i). Allocation-free, panic-free and `no_std`-compatible.",
        match req.params {
            ParamMode::Runtime => "run-time parameters",
            ParamMode::Baked(_) => "baked parameters",
        },
        env!("CARGO_PKG_VERSION"),
        req.origin
    );
    let links_doc = doc("Number of links N.");
    let Parts {
        body,
        identification,
        floating,
        interface,
        helpers,
    } = parts;
    quote! {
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
            #floating
            #interface
            #helpers
        }
    }
}
