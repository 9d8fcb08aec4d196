//! # codegen — optimized Rust for planar-chain dynamics
//!
//! An ordinary library (derivation in, `TokenStream` out) behind the `planar_chain!`
//! proc-macro, `fishdyn codegen` and the tests alike. [`emit`] turns a [`Request`]
//! into a module of allocation-free, panic-free, `no_std`-compatible functions on
//! plain arrays:
//!
//! | function | meaning (SI) |
//! |---|---|
//! | `inertia(q) -> H` | inertia tensor, kg·m² |
//! | `coriolis(q, qd) -> c` | Coriolis/centrifugal torques, N·m |
//! | `inertia_and_coriolis(q, qd) -> (H, c)` | both, sharing one set of `sin_cos` calls |
//! | `coriolis_matrix(q, qd) -> C` | C with C q̇ = c and Ḣ − 2C skew, kg·m²/s |
//! | `hydro() -> (Λ, Ω, E)` | discrete EBT matrices |
//! | `mass_linear() -> M` | M = Λ + H(0) of the linear model F |
//! | `state_space() -> (A, B)` | x = [q; q̇], ẋ = A x + B τ |
//! | `inverse_dynamics(q, qd, qdd) -> τ` | τ = H q̈ + c (block A) |
//! | `inverse_dynamics_hydro(q, qd, qdd) -> τ` | + Λ q̈ + Ω q̇ + E q (blocks A + D) |
//! | `forward_dynamics(q, qd, tau) -> qdd` | H⁻¹(τ − c), unrolled LDLᵀ |
//! | `forward_dynamics_hydro(q, qd, tau) -> qdd` | (H + Λ)⁻¹(τ − c − Ω q̇ − E q) |
//! | `forward_dynamics_linear(q, qd, tau) -> qdd` | model F |
//!
//! With [`Base::Floating`] (`planar_chain!{ …, base = floating }`) the module also has the
//! rigid-body model of the chain on a free forebody in Q = (x, y, ψ, q) (docs/model.md
//! §11.6), emitted through the general path:
//!
//! | function | meaning (SI) |
//! |---|---|
//! | `floating_inertia(q) -> H_f` | (N+3)² mass matrix: kg (x, y), kg·m (x, y against ψ, q), kg·m² (ψ, q) |
//! | `floating_coriolis(q, qd) -> c_f` | velocity-product forces: N (x, y), N·m (ψ, q) |
//!
//! `inertia_and_coriolis`, `forward_dynamics` and `forward_dynamics_hydro` also come as
//! eight-state variants (`_x8`, structure of arrays, bit for bit the scalar results per
//! state; docs/generator.md §16).
//!
//! In baked mode they are free functions with the geometry's numbers folded in; in
//! run-time mode they are methods of a generated `Params` built by `Params::new`.

mod batch;
mod emit;
mod fused;
pub mod general;
mod input;
mod module;
mod stats;
mod value;

pub use input::{MacroInput, expand};
pub use models::{Constants, Derivation, Parameters};
pub use stats::{OpCount, expanded_counts};

use proc_macro2::TokenStream;
use thiserror::Error;

/// A function the generated module can provide.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Function {
    /// `inertia(q) -> H`.
    Inertia,
    /// `coriolis(q, qd) -> c`.
    Coriolis,
    /// `inertia_and_coriolis(q, qd) -> (H, c)`, sharing the trigonometry.
    InertiaAndCoriolis,
    /// `coriolis_matrix(q, qd) -> C`.
    CoriolisMatrix,
    /// `hydro() -> (Λ, Ω, E)`.
    Hydro,
    /// `mass_linear() -> M`.
    MassLinear,
    /// `state_space() -> (A, B)`.
    StateSpace,
    /// `inverse_dynamics(q, qd, qdd) -> τ`.
    InverseDynamics,
    /// `inverse_dynamics_hydro(q, qd, qdd) -> τ`.
    InverseDynamicsHydro,
    /// `forward_dynamics(q, qd, tau) -> qdd`.
    ForwardDynamics,
    /// `forward_dynamics_hydro(q, qd, tau) -> qdd`.
    ForwardDynamicsHydro,
    /// `forward_dynamics_linear(q, qd, tau) -> qdd`.
    ForwardDynamicsLinear,
}

impl Function {
    /// Every function, in emission order.
    pub const ALL: [Function; 12] = [
        Function::Inertia,
        Function::Coriolis,
        Function::InertiaAndCoriolis,
        Function::CoriolisMatrix,
        Function::Hydro,
        Function::MassLinear,
        Function::StateSpace,
        Function::InverseDynamics,
        Function::InverseDynamicsHydro,
        Function::ForwardDynamics,
        Function::ForwardDynamicsHydro,
        Function::ForwardDynamicsLinear,
    ];

    /// The emitted function's name.
    pub fn name(self) -> &'static str {
        match self {
            Function::Inertia => "inertia",
            Function::Coriolis => "coriolis",
            Function::InertiaAndCoriolis => "inertia_and_coriolis",
            Function::CoriolisMatrix => "coriolis_matrix",
            Function::Hydro => "hydro",
            Function::MassLinear => "mass_linear",
            Function::StateSpace => "state_space",
            Function::InverseDynamics => "inverse_dynamics",
            Function::InverseDynamicsHydro => "inverse_dynamics_hydro",
            Function::ForwardDynamics => "forward_dynamics",
            Function::ForwardDynamicsHydro => "forward_dynamics_hydro",
            Function::ForwardDynamicsLinear => "forward_dynamics_linear",
        }
    }

    /// The function with this name.
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// A derived matrix the general emission path can emit ([`general`]), as
/// `<name>_general(q, qd, qdd)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum GeneralFunction {
    /// H(q), kg·m².
    Inertia,
    /// c(q, q̇), N·m.
    Coriolis,
    /// C(q, q̇), kg·m²/s.
    CoriolisMatrix,
    /// τ = H q̈ + c, N·m.
    InverseDynamics,
    /// τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, N·m.
    InverseDynamicsHydro,
}

impl GeneralFunction {
    /// Every general-path function.
    pub const ALL: [GeneralFunction; 5] = [
        GeneralFunction::Inertia,
        GeneralFunction::Coriolis,
        GeneralFunction::CoriolisMatrix,
        GeneralFunction::InverseDynamics,
        GeneralFunction::InverseDynamicsHydro,
    ];

    /// The name of the template function it matches (the emitted one has `_general`
    /// appended).
    pub fn name(self) -> &'static str {
        match self {
            GeneralFunction::Inertia => "inertia",
            GeneralFunction::Coriolis => "coriolis",
            GeneralFunction::CoriolisMatrix => "coriolis_matrix",
            GeneralFunction::InverseDynamics => "inverse_dynamics",
            GeneralFunction::InverseDynamicsHydro => "inverse_dynamics_hydro",
        }
    }

    /// The function with this name.
    pub fn from_name(name: &str) -> Option<GeneralFunction> {
        GeneralFunction::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// How parameters reach the generated code.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamMode {
    /// Numbers folded into constants.
    Baked(Parameters),
    /// A generated `Params` struct filled at run time.
    Runtime,
}

/// What the chain hangs from.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Base {
    /// Joint 1 fixed in the world (the thesis's clamped forebody): the fixed-base functions
    /// only.
    #[default]
    Fixed,
    /// Also the rigid-body model of the chain on a free forebody, in the coordinates
    /// Q = (x, y, ψ, q_1 … q_N) (docs/model.md §11.6), through the general emission path:
    /// `floating_inertia(q) -> H_f` and `floating_coriolis(q, qd) -> c_f`. Baked mode folds
    /// in this forebody (it must be given there); run-time mode ignores it and emits
    /// `FloatingParams::new(forebody, links)` instead.
    Floating(Option<geometry::Forebody>),
}

/// What to generate.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// Name of the emitted module.
    pub module: String,
    /// Link count N (1 ≤ N ≤ 16).
    pub links: usize,
    /// Parameter mode.
    pub params: ParamMode,
    /// Functions to emit (empty = all).
    pub functions: Vec<Function>,
    /// Where the model came from, for the header (e.g. a geometry path and name).
    pub origin: String,
    /// Where the emitted code finds the `dynamics` interface.
    pub support: Support,
    /// Derived matrices to emit through the general path as well, each as
    /// `<name>_general` (for matrices the templates do not know, and to compare the two
    /// paths on the ones they do).
    pub general: Vec<GeneralFunction>,
    /// Fixed base only, or the floating-base functions as well.
    pub base: Base,
}

/// Where the emitted module finds the `dynamics` crate's interface (the `Dynamics` trait
/// it implements, `Link`, `Moments`, `validate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Support {
    /// The `dynamics` crate, a dependency of the invoking crate (`::dynamics`): what
    /// `planar_chain!` emits.
    #[default]
    Crate,
    /// A copy of the crate's source as a sibling module [`INLINE_SUPPORT_MODULE`], so that
    /// a standalone file depends on nothing (`fishdyn codegen`).
    Inline,
}

/// The name of the inlined interface module of a standalone file.
pub const INLINE_SUPPORT_MODULE: &str = "fishdyn_dynamics";

impl Support {
    /// The path the emitted code names the interface by.
    pub fn path(self) -> TokenStream {
        match self {
            Support::Crate => quote::quote!(::dynamics),
            Support::Inline => quote::quote!(super::fishdyn_dynamics),
        }
    }
}

/// Why generation failed.
#[derive(Debug, Error, PartialEq)]
pub enum EmitError {
    /// The link count is outside what the generator supports.
    #[error("link count {0} is outside the supported range 1..={max}", max = MAX_LINKS)]
    Links(usize),
    /// The symbolic derivation failed (an internal invariant).
    #[error("derivation failed: {0}")]
    Derivation(String),
    /// The baked parameters give an unusable model.
    #[error("unusable parameters: {0}")]
    Parameters(String),
    /// The module name is not a Rust identifier (a keyword, or not an identifier at all).
    #[error("module name `{0}` is not a Rust identifier (keywords are reserved)")]
    ModuleName(String),
    /// Baked values do not match the link count.
    #[error("expected {expected} links of baked values, got {got}")]
    ValueCount {
        /// The request's link count.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}

/// Largest link count the generator accepts.
pub const MAX_LINKS: usize = 16;

/// Generated code plus its per-function operation counts.
pub struct Emitted {
    /// The module.
    pub tokens: TokenStream,
    /// Operation counts per emitted function, in emission order (the `_x8` variants are
    /// not listed: each performs its scalar twin's operations on eight lanes).
    pub stats: Vec<(String, OpCount)>,
}

/// Generates the module for `request`.
pub fn emit(request: &Request) -> Result<Emitted, EmitError> {
    module::emit(request)
}

/// Pretty-prints emitted tokens as a standalone `.rs` file with `header` comment lines.
pub fn render_file(tokens: &TokenStream, header: &[String]) -> Result<String, EmitError> {
    let file: syn::File = syn::parse2(tokens.clone())
        .map_err(|e| EmitError::Derivation(format!("emitted code does not parse: {e}")))?;
    let mut out = String::new();
    for line in header {
        out.push_str("// ");
        out.push_str(line);
        out.push('\n');
    }
    out.push('\n');
    out.push_str(&prettyplease::unparse(&file));
    Ok(out)
}
