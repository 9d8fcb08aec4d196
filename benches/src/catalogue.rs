//! The names of every benchmark, shared by the criterion benches (which write
//! `target/criterion/<group>/<function>[/<parameter>]/new/estimates.json`) and the
//! `perf-table` binary (which reads them back).

/// One quantity of the VCUUV comparison: a criterion group with one function per
/// implementation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Quantity {
    /// Criterion group name.
    pub group: &'static str,
    /// What is computed, for the table.
    pub label: &'static str,
    /// Whether the numeric baseline computes it.
    pub baseline: bool,
    /// Whether the symbolic evaluator computes it.
    pub symbolic: bool,
}

/// Function name of the generated code in every group.
pub const GENERATED: &str = "generated";
/// Function name, in the H + c group only, of the generated `inertia` and `coriolis`
/// called separately (two sets of `sin_cos`; [`GENERATED`] there is the fused
/// `inertia_and_coriolis`).
pub const GENERATED_SEPARATE: &str = "generated-separate";
/// Function name, in the H + c group only, of the SymPy-generated C reference in the
/// trigsimp form (`-O3 -march=native`; see [`crate::reference::SympyForm::Trigsimp`]).
pub const SYMPY_C_TRIGSIMP: &str = "sympy-c-trigsimp";
/// Function name, in the H + c group only, of the SymPy-generated C reference in the
/// LagrangesMethod form (see [`crate::reference::SympyForm::Lagranges`]).
pub const SYMPY_C_LAGRANGES: &str = "sympy-c-lagranges";
/// Function name, in the batched groups, of one eight-state (`_x8`) call of the generated
/// code ([`GENERATED`] there is the scalar function called on the same eight states).
pub const GENERATED_X8: &str = "generated-x8";
/// Function name of the CRBA/RNEA baseline.
pub const BASELINE: &str = "baseline";
/// Function name of the symbolic evaluator.
pub const SYMBOLIC: &str = "symbolic";
/// Function name, in the growth groups, of the loop model `models::AnyChain` (any link
/// count, no compile-time module).
pub const LOOP_MODEL: &str = "loop-model";

/// The VCUUV quantities, in table order.
pub const VCUUV: [Quantity; 10] = [
    Quantity {
        group: "vcuuv-h",
        label: "H(q)",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-c",
        label: "c(q, q̇)",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-hc",
        label: "H + c (one state)",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-cmat",
        label: "C(q, q̇)",
        baseline: false,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-id",
        label: "inverse dynamics H q̈ + c",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-id-hydro",
        label: "inverse dynamics + EBT",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-fd",
        label: "forward dynamics H⁻¹(τ − c)",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-fd-hydro",
        label: "forward dynamics + EBT",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-rk4",
        label: "closed-loop RK4 step (4 × FD + EBT + controller)",
        baseline: true,
        symbolic: true,
    },
    Quantity {
        group: "vcuuv-controller",
        label: "controller step (feedforward look-up + 4×4 PD)",
        baseline: false,
        symbolic: false,
    },
];

/// States per batched call (the lanes of the `_x8` functions).
pub const BATCH: usize = 8;
/// Group: H + c of one batch of [`BATCH`] VCUUV states, scalar and batched.
pub const VCUUV_HC_X8: &str = "vcuuv-hc-x8";
/// Group: forward dynamics of one batch, scalar and batched.
pub const VCUUV_FD_X8: &str = "vcuuv-fd-x8";
/// Group: forward dynamics + EBT of one batch, scalar and batched.
pub const VCUUV_FD_HYDRO_X8: &str = "vcuuv-fd-hydro-x8";
/// The batched groups and their table labels, in table order.
pub const VCUUV_BATCHED: [(&str, &str); 3] = [
    (VCUUV_HC_X8, "H + c"),
    (VCUUV_FD_X8, "forward dynamics H⁻¹(τ − c)"),
    (VCUUV_FD_HYDRO_X8, "forward dynamics + EBT"),
];

/// Link counts of the growth study.
pub const GROWTH_LINKS: [usize; 5] = [2, 4, 8, 12, 16];
/// Group of the growth study's H + c evaluation (functions generated, baseline).
pub const GROWTH_HC: &str = "growth-hc";
/// Group of the growth study's forward dynamics (functions generated, baseline).
pub const GROWTH_FD: &str = "growth-fd";
/// Group of the growth study's derivation times.
pub const GROWTH_DERIVE: &str = "growth-derive";
/// Function: `symbolic::mechanics::lagrange::Dynamics::derive` (H, h_ijk, c, C, τ in
/// relative coordinates).
pub const DERIVE_LAGRANGE: &str = "lagrange";
/// Function: `codegen::emit` of inertia, coriolis and forward_dynamics with run-time
/// parameters (absolute-angle derivation plus emission: what `planar_chain!` does at
/// compile time).
pub const DERIVE_EMIT: &str = "emit";

/// Link counts of the listing study (`fishdyn derive --links N`).
pub const LISTING_LINKS: [usize; 2] = [8, 16];
/// Group of the listing study: the derivation of everything `fishdyn derive` lists, and
/// that derivation with its text or JSON listing written into a buffered sink.
pub const DERIVE_LISTING: &str = "derive-listing";
/// Function: `symbolic::mechanics::derivation::Derivation::derive` of every quantity.
pub const LISTING_DERIVE: &str = "derive";
/// Function: the derivation plus `Listing::write_text` into a buffered sink.
pub const LISTING_TEXT: &str = "derive+text";
/// Function: the derivation plus `Listing::write_json` into a buffered sink.
pub const LISTING_JSON: &str = "derive+json";
/// Function: `Listing::write_text` alone, of a finished derivation.
pub const PRINT_TEXT: &str = "text";
/// Function: `Listing::write_json` alone, of a finished derivation.
pub const PRINT_JSON: &str = "json";

/// Sizes of the SPD solve comparison (the linear algebra of forward dynamics).
pub const SPD_SIZES: [usize; 5] = [2, 4, 8, 12, 16];
/// Group: Cholesky factorization and solve of an N × N SPD system, one right-hand side.
pub const SPD_SOLVE: &str = "spd-solve";
/// Group: LU solve of a 12 × 12 system with 12 right-hand sides.
pub const LU_SOLVE_12: &str = "lu-solve-12";
/// Group: one Newton step of the matrix sign function of the 24 × 24 Hamiltonian of the
/// 12-state Riccati equation, Z ← (Z + Z⁻¹)/2 (LU inverse plus the combination).
pub const SIGN_STEP_24: &str = "sign-step-24";
/// Group: the complete 12-state CARE of the VCUUV integral LQR by `control::riccati`.
pub const CARE_12: &str = "care-12";
/// Function: nalgebra with fixed-size (stack) matrices.
pub const NALGEBRA_STATIC: &str = "nalgebra-static";
/// Function: nalgebra with dynamically sized (heap) matrices.
pub const NALGEBRA_DYNAMIC: &str = "nalgebra-dynamic";
/// Function: faer (`Mat`, sequential).
pub const FAER: &str = "faer";
/// Function of [`CARE_12`]: `control::riccati::Care::try_new`.
pub const CONTROL_CRATE: &str = "control";

/// Group (`benches/derivatives.rs`): the VCUUV's forward-dynamics derivatives (q̈ with
/// ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ; docs/model.md §15) beside one forward-dynamics call of the same
/// module, measured in the same run.
pub const FD_DERIVATIVES: &str = "forward dynamics derivatives (VCUUV, model D)";
/// Function of [`FD_DERIVATIVES`]: one `generated::vcuuv::forward_dynamics_hydro` call
/// (model D, rigid chain plus EBT), what the derivatives are measured against.
pub const FD_HYDRO_CALL: &str = "one forward_dynamics_hydro call";
/// Function of [`FD_DERIVATIVES`]: `generated::vcuuv::forward_dynamics_hydro_derivatives`
/// (model D), the one with the goal.
pub const FD_HYDRO_DERIVATIVES: &str = "generated forward_dynamics_hydro_derivatives";
/// Function of [`FD_DERIVATIVES`]: `generated::vcuuv::forward_dynamics_derivatives` (the
/// rigid chain, no EBT).
pub const FD_RIGID_DERIVATIVES: &str = "generated forward_dynamics_derivatives (rigid)";
/// Function of [`FD_DERIVATIVES`]: central differences of
/// `generated::vcuuv::forward_dynamics_hydro` in q, q̇ and τ (two calls per column).
pub const FD_HYDRO_CENTRAL: &str = "central differences of forward_dynamics_hydro";
/// Function of [`FD_DERIVATIVES`]: the loop model's
/// `models::AnyChain::forward_dynamics_hydro_derivatives` (analytic, no compiled module).
pub const FD_HYDRO_DERIVATIVES_LOOP: &str = "loop model forward_dynamics_hydro_derivatives";

/// Group (`benches/c_emitted.rs`): the VCUUV's emitted C (`codegen::emit_c`, compiled by
/// `build.rs`) against the emitted Rust and the SymPy C reference, same ring, same run.
pub const EMITTED_C: &str = "emitted C vs Rust (VCUUV)";
/// Function of [`EMITTED_C`]: H + c by the emitted Rust (`generated::vcuuv::inertia_and_coriolis`).
pub const EMITTED_HC_RUST: &str = "H + c, emitted Rust";
/// Function of [`EMITTED_C`]: H + c by the emitted C (`emitted_vcuuv_inertia_and_coriolis`).
pub const EMITTED_HC_C: &str = "H + c, emitted C";
/// Function of [`EMITTED_C`]: H + c by the SymPy C reference in the LagrangesMethod form
/// (see [`crate::reference::SympyForm::Lagranges`]).
pub const EMITTED_HC_SYMPY: &str = "H + c, SymPy C (LagrangesMethod)";
/// Function of [`EMITTED_C`]: forward dynamics by the emitted Rust
/// (`generated::vcuuv::forward_dynamics`).
pub const EMITTED_FD_RUST: &str = "forward dynamics, emitted Rust";
/// Function of [`EMITTED_C`]: forward dynamics by the emitted C
/// (`emitted_vcuuv_forward_dynamics`).
pub const EMITTED_FD_C: &str = "forward dynamics, emitted C";
