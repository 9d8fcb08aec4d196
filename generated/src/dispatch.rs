//! [`Model`]: one value that runs any of the generated modules behind a slice-based
//! interface, for code whose link count is known only at run time (the command line,
//! simulations of a user's geometry). Matrices are row-major slices of N·N (A is
//! 2N·2N, B is 2N·N). Slice lengths are checked with `#[track_caller]` assertions: a
//! wrong length is a programming error, not an input error.

use crate::{chain1, chain2, chain3, chain4, chain5, chain6, chain7, chain8, vcuuv};

/// Physical parameters of one link, SI (mass kg, inertia kg·m² about the centroid,
/// length m, centroid offset from the proximal joint m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkParams {
    /// Mass, kg.
    pub mass: f64,
    /// Centroidal inertia about the vertical axis, kg·m².
    pub inertia: f64,
    /// Joint-to-joint length, m.
    pub length: f64,
    /// Centroid offset from the proximal joint, m.
    pub centroid: f64,
}

/// Why a run-time model could not be built.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelError {
    /// No generated module exists for this link count (1 to 8 are precompiled).
    Unsupported(usize),
    /// The inputs' lengths disagree.
    Shape {
        /// Links given.
        links: usize,
        /// Moment rows given.
        moments: usize,
    },
    /// The parameters were rejected by the generated constructor (message).
    Params(&'static str, usize),
}

impl core::fmt::Display for ModelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ModelError::Unsupported(n) => write!(
                f,
                "no precompiled dynamics for {n} links (1 to 8 are available)"
            ),
            ModelError::Shape { links, moments } => {
                write!(f, "{links} links but {moments} rows of added-mass moments")
            }
            ModelError::Params(what, link) => {
                write!(f, "invalid parameters: {what} (link {})", link + 1)
            }
        }
    }
}

/// Largest link count with a precompiled run-time module.
pub const MAX_RUNTIME_LINKS: usize = 8;

/// Any generated model.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Model {
    /// The embedded VCUUV, parameters baked.
    Vcuuv,
    /// 1 link, run-time parameters.
    Chain1(chain1::Params),
    /// 2 links.
    Chain2(chain2::Params),
    /// 3 links.
    Chain3(chain3::Params),
    /// 4 links.
    Chain4(chain4::Params),
    /// 5 links.
    Chain5(chain5::Params),
    /// 6 links.
    Chain6(chain6::Params),
    /// 7 links.
    Chain7(chain7::Params),
    /// 8 links.
    Chain8(chain8::Params),
}

#[track_caller]
fn arr<const N: usize>(s: &[f64]) -> [f64; N] {
    assert_eq!(s.len(), N, "expected a slice of {N} values");
    let mut a = [0.0; N];
    a.copy_from_slice(s);
    a
}

#[track_caller]
fn put_vec<const N: usize>(v: &[f64; N], out: &mut [f64]) {
    assert_eq!(out.len(), N, "expected an output slice of {N} values");
    out.copy_from_slice(v);
}

#[track_caller]
fn put_mat<const R: usize, const C: usize>(m: &[[f64; C]; R], out: &mut [f64]) {
    assert_eq!(
        out.len(),
        R * C,
        "expected an output slice of {R}×{C} values"
    );
    for (i, row) in m.iter().enumerate() {
        out[i * C..(i + 1) * C].copy_from_slice(row);
    }
}

macro_rules! runtime_new {
    ($module:ident, $n:literal, $variant:ident, $links:expr, $moments:expr, $speed:expr) => {{
        let links: [$module::Link; $n] = core::array::from_fn(|i| $module::Link {
            mass: $links[i].mass,
            inertia: $links[i].inertia,
            length: $links[i].length,
            centroid: $links[i].centroid,
        });
        let hydro = $module::Hydro {
            moments: core::array::from_fn(|i| $moments[i]),
            speed: $speed,
        };
        $module::Params::new(&links, &hydro)
            .map(Model::$variant)
            .map_err(|e| match e {
                $module::ParamsError::Link { link, field, .. } => ModelError::Params(field, link),
                $module::ParamsError::Moment { link, .. } => {
                    ModelError::Params("added-mass moment", link)
                }
                $module::ParamsError::Speed(_) => ModelError::Params("speed", 0),
                $module::ParamsError::MassNotPositiveDefinite => {
                    ModelError::Params("M = Λ + H(0) not positive definite", 0)
                }
            })
    }};
}

/// Calls `$body` with `$m` bound to the module's functions: `$call!(f, args)` becomes
/// `vcuuv::f(args)` or `params.f(args)`.
macro_rules! dispatch {
    ($self:ident, $n:ident, $f:ident ( $($arg:expr),* ) => $out:expr, $put:ident) => {
        match $self {
            Model::Vcuuv => { const $n: usize = 4; $put(&vcuuv::$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain1(p) => { const $n: usize = 1; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain2(p) => { const $n: usize = 2; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain3(p) => { const $n: usize = 3; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain4(p) => { const $n: usize = 4; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain5(p) => { const $n: usize = 5; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain6(p) => { const $n: usize = 6; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain7(p) => { const $n: usize = 7; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
            Model::Chain8(p) => { const $n: usize = 8; $put(&p.$f($(&arr::<$n>($arg)),*), $out) }
        }
    };
}

macro_rules! dispatch_tuple {
    ($self:ident, $f:ident => |$v:ident| $body:expr) => {
        match $self {
            Model::Vcuuv => {
                let $v = vcuuv::$f();
                $body
            }
            Model::Chain1(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain2(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain3(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain4(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain5(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain6(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain7(p) => {
                let $v = p.$f();
                $body
            }
            Model::Chain8(p) => {
                let $v = p.$f();
                $body
            }
        }
    };
}

impl Model {
    /// A run-time-parameter model for `links` (1 to 8) with per-link added-mass moments
    /// `[∫m_a, ∫x m_a, ∫x² m_a, m_a(0), m_a(l)]` (SI, x local) and speed U (m/s).
    pub fn runtime(
        links: &[LinkParams],
        moments: &[[f64; 5]],
        speed: f64,
    ) -> Result<Model, ModelError> {
        if links.len() != moments.len() {
            return Err(ModelError::Shape {
                links: links.len(),
                moments: moments.len(),
            });
        }
        match links.len() {
            1 => runtime_new!(chain1, 1, Chain1, links, moments, speed),
            2 => runtime_new!(chain2, 2, Chain2, links, moments, speed),
            3 => runtime_new!(chain3, 3, Chain3, links, moments, speed),
            4 => runtime_new!(chain4, 4, Chain4, links, moments, speed),
            5 => runtime_new!(chain5, 5, Chain5, links, moments, speed),
            6 => runtime_new!(chain6, 6, Chain6, links, moments, speed),
            7 => runtime_new!(chain7, 7, Chain7, links, moments, speed),
            8 => runtime_new!(chain8, 8, Chain8, links, moments, speed),
            n => Err(ModelError::Unsupported(n)),
        }
    }

    /// Link count N.
    pub fn links(&self) -> usize {
        match self {
            Model::Vcuuv => vcuuv::LINKS,
            Model::Chain1(_) => 1,
            Model::Chain2(_) => 2,
            Model::Chain3(_) => 3,
            Model::Chain4(_) => 4,
            Model::Chain5(_) => 5,
            Model::Chain6(_) => 6,
            Model::Chain7(_) => 7,
            Model::Chain8(_) => 8,
        }
    }

    /// H(q) into `h` (N·N, row-major), kg·m².
    #[track_caller]
    pub fn inertia(&self, q: &[f64], h: &mut [f64]) {
        dispatch!(self, N, inertia(q) => h, put_mat)
    }

    /// c(q, q̇) into `c` (N), N·m.
    #[track_caller]
    pub fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        dispatch!(self, N, coriolis(q, qd) => c, put_vec)
    }

    /// H(q) into `h` (N·N) and c(q, q̇) into `c` (N), sharing the trigonometry.
    #[track_caller]
    pub fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
        macro_rules! both {
            ($n:literal, $call:expr) => {{
                let (hm, cv) = $call(&arr::<$n>(q), &arr::<$n>(qd));
                put_mat(&hm, h);
                put_vec(&cv, c);
            }};
        }
        match self {
            Model::Vcuuv => both!(4, vcuuv::inertia_and_coriolis),
            Model::Chain1(p) => both!(1, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain2(p) => both!(2, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain3(p) => both!(3, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain4(p) => both!(4, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain5(p) => both!(5, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain6(p) => both!(6, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain7(p) => both!(7, |a, b| p.inertia_and_coriolis(a, b)),
            Model::Chain8(p) => both!(8, |a, b| p.inertia_and_coriolis(a, b)),
        }
    }

    /// C(q, q̇) into `c` (N·N), kg·m²/s.
    #[track_caller]
    pub fn coriolis_matrix(&self, q: &[f64], qd: &[f64], c: &mut [f64]) {
        dispatch!(self, N, coriolis_matrix(q, qd) => c, put_mat)
    }

    /// τ = H q̈ + c into `tau` (N), N·m.
    #[track_caller]
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        dispatch!(self, N, inverse_dynamics(q, qd, qdd) => tau, put_vec)
    }

    /// τ = H q̈ + c + Λ q̈ + Ω q̇ + E q into `tau` (N), N·m.
    #[track_caller]
    pub fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        dispatch!(self, N, inverse_dynamics_hydro(q, qd, qdd) => tau, put_vec)
    }

    /// q̈ = H⁻¹(τ − c) into `qdd` (N), rad/s².
    #[track_caller]
    pub fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        dispatch!(self, N, forward_dynamics(q, qd, tau) => qdd, put_vec)
    }

    /// q̈ of the nonlinear plant (rigid chain + discrete EBT) into `qdd` (N), rad/s².
    #[track_caller]
    pub fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        dispatch!(self, N, forward_dynamics_hydro(q, qd, tau) => qdd, put_vec)
    }

    /// q̈ of the linear model F into `qdd` (N), rad/s².
    #[track_caller]
    pub fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) {
        dispatch!(self, N, forward_dynamics_linear(q, qd, tau) => qdd, put_vec)
    }

    /// Λ, Ω, E into three N·N slices.
    #[track_caller]
    pub fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]) {
        dispatch_tuple!(self, hydro => |v| { put_mat(&v.0, lambda); put_mat(&v.1, omega); put_mat(&v.2, stiffness) })
    }

    /// M = Λ + H(0) into an N·N slice.
    #[track_caller]
    pub fn mass_linear(&self, m: &mut [f64]) {
        dispatch_tuple!(self, mass_linear => |v| put_mat(&v, m))
    }

    /// A (2N·2N) and B (2N·N) of model F.
    #[track_caller]
    pub fn state_space(&self, a: &mut [f64], b: &mut [f64]) {
        dispatch_tuple!(self, state_space => |v| { put_mat(&v.0, a); put_mat(&v.1, b) })
    }
}
