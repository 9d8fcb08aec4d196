//! Where the template bodies read the parameter-only constants: folded numbers (baked) or
//! fields of the run-time `Params`, with the structural zeros the derivation proves.

use crate::value::{Val, lit};
use models::Constants;
use proc_macro2::Ident;
use quote::{format_ident, quote};

/// Where the parameter-only constants come from.
pub enum Source<'a> {
    /// Folded numbers.
    Baked(&'a Constants),
    /// Fields of `self` (run-time parameters); `zero` marks structurally zero entries
    /// of (Λ, Ω, E, A, B).
    Runtime(&'a RuntimeZeros),
}

/// Structural zeros known from the symbolic derivation, for run-time mode.
pub struct RuntimeZeros {
    /// Λ entries that are identically zero.
    pub lambda: Vec<Vec<bool>>,
    /// Ω entries that are identically zero.
    pub omega: Vec<Vec<bool>>,
    /// E entries that are identically zero.
    pub stiffness: Vec<Vec<bool>>,
    /// Λ^θ entries that are identically zero.
    pub lambda_theta: Vec<Vec<bool>>,
    /// Ω^θ entries that are identically zero.
    pub omega_theta: Vec<Vec<bool>>,
    /// E^θ entries that are identically zero.
    pub stiffness_theta: Vec<Vec<bool>>,
}

/// A named parameter-only matrix.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Table {
    /// Λ.
    Lambda,
    /// Ω.
    Omega,
    /// E.
    Stiffness,
    /// Λ^θ = T⁻ᵀ Λ T⁻¹ (forward dynamics in absolute angles).
    LambdaTheta,
    /// Ω^θ = T⁻ᵀ Ω.
    OmegaTheta,
    /// E^θ = T⁻ᵀ E.
    StiffnessTheta,
    /// M = Λ + H(0).
    MassLinear,
    /// A.
    A,
    /// B.
    B,
}

impl Table {
    fn field(self) -> Ident {
        format_ident!(
            "{}",
            match self {
                Table::Lambda => "lambda",
                Table::Omega => "omega",
                Table::Stiffness => "stiffness",
                Table::LambdaTheta => "lambda_theta",
                Table::OmegaTheta => "omega_theta",
                Table::StiffnessTheta => "stiffness_theta",
                Table::MassLinear => "mass_linear",
                Table::A => "a",
                Table::B => "b",
            }
        )
    }
}

impl Source<'_> {
    /// The baked load constants, when they are not all zero (run-time parameters carry no
    /// loads: docs/generator.md §18).
    fn loads(&self) -> Option<&models::LoadConstants> {
        match self {
            Source::Baked(c) if !c.loads.gravity.is_empty() => Some(&c.loads),
            _ => None,
        }
    }

    /// Whether the chain has gravity or buoyancy.
    pub fn has_gravity(&self) -> bool {
        self.loads().is_some_and(models::LoadConstants::has_gravity)
    }

    /// Whether the chain has any load: gravity, buoyancy, damping, friction or armature.
    pub fn has_loads(&self) -> bool {
        self.loads().is_some_and(|l| {
            l.has_gravity() || l.has_damping() || l.has_friction() || l.has_armature()
        })
    }

    /// Joint l's armature I_a,l, kg·m² (0 without).
    pub fn armature(&self, l: usize) -> f64 {
        self.loads().map_or(0.0, |c| c.armature[l])
    }

    /// (α_l, β_l) of the gravity torque ∂V/∂θ_l = α_l sin θ_l + β_l cos θ_l, N·m (zero
    /// without gravity).
    pub fn gravity(&self, l: usize) -> [Val; 2] {
        match self.loads() {
            Some(c) => c.gravity[l].map(Val::constant),
            None => [Val::Zero, Val::Zero],
        }
    }

    /// g(0)_l, N·m: the constant of the first-order model.
    pub fn gravity_at_zero(&self, l: usize) -> Val {
        self.loads()
            .map_or(Val::Zero, |c| Val::constant(c.gravity_at_zero[l]))
    }

    /// Joint l's viscous damping d_l, N·m·s/rad (zero without).
    pub fn damping(&self, l: usize) -> Val {
        self.loads()
            .map_or(Val::Zero, |c| Val::constant(c.damping[l]))
    }

    /// Joint l's Coulomb friction f_l, N·m (zero without).
    pub fn friction(&self, l: usize) -> Val {
        Val::constant(self.friction_value(l))
    }

    /// Joint l's Coulomb friction f_l as a number, N·m (0 without).
    pub fn friction_value(&self, l: usize) -> f64 {
        self.loads().map_or(0.0, |c| c.friction[l])
    }

    /// μ_lk (0-based, l ≠ k).
    pub fn mu(&self, l: usize, k: usize) -> Val {
        match self {
            Source::Baked(c) => Val::constant(c.mu[(l, k)]),
            Source::Runtime(_) => {
                let (a, b) = (lit(l.min(k)), lit(l.max(k)));
                Val::var(quote!(self.mu[#a][#b]))
            }
        }
    }

    /// M^θ_ll = μ_ll + Ic_l.
    pub fn diagonal(&self, l: usize) -> Val {
        match self {
            Source::Baked(c) => Val::constant(c.diagonal[l]),
            Source::Runtime(_) => {
                let l = lit(l);
                Val::var(quote!(self.diagonal[#l]))
            }
        }
    }

    /// An entry of a parameter-only matrix.
    pub fn table(&self, t: Table, i: usize, j: usize) -> Val {
        match self {
            Source::Baked(c) => Val::constant(match t {
                Table::Lambda => c.lambda[(i, j)],
                Table::Omega => c.omega[(i, j)],
                Table::Stiffness => c.stiffness[(i, j)],
                Table::LambdaTheta => c.lambda_theta[(i, j)],
                Table::OmegaTheta => c.omega_theta[(i, j)],
                Table::StiffnessTheta => c.stiffness_theta[(i, j)],
                Table::MassLinear => c.mass_linear[(i, j)],
                Table::A => c.a[(i, j)],
                Table::B => c.b[(i, j)],
            }),
            Source::Runtime(z) => {
                let structurally_zero = match t {
                    Table::Lambda => z.lambda[i][j],
                    Table::Omega => z.omega[i][j],
                    Table::Stiffness => z.stiffness[i][j],
                    Table::LambdaTheta => z.lambda_theta[i][j],
                    Table::OmegaTheta => z.omega_theta[i][j],
                    Table::StiffnessTheta => z.stiffness_theta[i][j],
                    _ => false,
                };
                if structurally_zero {
                    Val::Zero
                } else {
                    let (f, i, j) = (t.field(), lit(i), lit(j));
                    Val::var(quote!(self.#f[#i][#j]))
                }
            }
        }
    }
}
