//! [`Precompiled`]: the modules of this crate as one value, chosen at run time by link
//! count, for code that learns the vehicle only when it runs (the command line, the
//! simulations of a user's geometry). It implements [`Dynamics`] by dispatching to the
//! module, so it costs one predictable branch per call over the module itself.

use crate::{chain1, chain2, chain3, chain4, chain5, chain6, chain7, chain8, vcuuv};
use dynamics::{Dynamics, Link, Moments, ParamsError};

/// Largest link count with a precompiled run-time module.
pub const MAX_RUNTIME_LINKS: usize = 8;

/// Why no precompiled model could be built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrecompiledError {
    /// No module of this crate has this link count (1 to [`MAX_RUNTIME_LINKS`] do): use
    /// the loop model of the `models` crate, or emit a module with `planar_chain!`.
    Unsupported(usize),
    /// The modules' templates carry centroids on the links' lines only, and this link
    /// (0-based) has one off its line: use the loop model of the `models` crate.
    OffLine(usize),
    /// The module's constructor rejected the parameters.
    Params(ParamsError),
}

impl core::fmt::Display for PrecompiledError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PrecompiledError::Unsupported(n) => write!(
                f,
                "no precompiled module for {n} links (1 to {MAX_RUNTIME_LINKS} are built in)"
            ),
            PrecompiledError::OffLine(k) => write!(
                f,
                "link {}: the precompiled modules carry centroids on the links' lines only",
                k + 1
            ),
            PrecompiledError::Params(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for PrecompiledError {}

impl From<ParamsError> for PrecompiledError {
    fn from(e: ParamsError) -> Self {
        PrecompiledError::Params(e)
    }
}

/// One of this crate's modules.
#[derive(Debug, Clone, PartialEq)]
#[allow(clippy::large_enum_variant)]
pub enum Precompiled {
    /// The embedded VCUUV, parameters baked.
    Vcuuv(vcuuv::Model),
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

macro_rules! build {
    ($module:ident, $variant:ident, $links:expr, $moments:expr, $speed:expr) => {{
        let links = $links.try_into().map_err(|_| ParamsError::Shape {
            links: $links.len(),
            moments: $moments.len(),
        })?;
        let moments = $moments.try_into().map_err(|_| ParamsError::Shape {
            links: $links.len(),
            moments: $moments.len(),
        })?;
        Ok(Precompiled::$variant($module::Params::new(
            links, moments, $speed,
        )?))
    }};
}

impl Precompiled {
    /// The run-time-parameter module for `links.len()` links (1 to [`MAX_RUNTIME_LINKS`]),
    /// with one row of added-mass moments per link and the speed U (m/s).
    ///
    /// # Errors
    ///
    /// [`PrecompiledError::Unsupported`] for another link count,
    /// [`PrecompiledError::Params`] for values the constructor rejects.
    pub fn runtime(
        links: &[Link],
        moments: &[Moments],
        speed: f64,
    ) -> Result<Precompiled, PrecompiledError> {
        if links.len() != moments.len() {
            return Err(ParamsError::Shape {
                links: links.len(),
                moments: moments.len(),
            }
            .into());
        }
        if let Some(k) = links.iter().position(|l| !l.on_line()) {
            return Err(PrecompiledError::OffLine(k));
        }
        match links.len() {
            1 => build!(chain1, Chain1, links, moments, speed),
            2 => build!(chain2, Chain2, links, moments, speed),
            3 => build!(chain3, Chain3, links, moments, speed),
            4 => build!(chain4, Chain4, links, moments, speed),
            5 => build!(chain5, Chain5, links, moments, speed),
            6 => build!(chain6, Chain6, links, moments, speed),
            7 => build!(chain7, Chain7, links, moments, speed),
            8 => build!(chain8, Chain8, links, moments, speed),
            n => Err(PrecompiledError::Unsupported(n)),
        }
    }
}

/// Forwards each listed `Dynamics` method to the module of the variant.
macro_rules! dispatch {
    ($($f:ident($($a:ident: $t:ty),*);)*) => {
        $(
            #[inline]
            #[track_caller]
            #[allow(clippy::too_many_arguments)]
            fn $f(&self, $($a: $t),*) {
                match self {
                    Precompiled::Vcuuv(m) => m.$f($($a),*),
                    Precompiled::Chain1(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain2(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain3(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain4(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain5(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain6(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain7(m) => Dynamics::$f(m, $($a),*),
                    Precompiled::Chain8(m) => Dynamics::$f(m, $($a),*),
                }
            }
        )*
    };
}

impl Precompiled {
    fn module(&self) -> &dyn Dynamics {
        match self {
            Precompiled::Vcuuv(m) => m,
            Precompiled::Chain1(m) => m,
            Precompiled::Chain2(m) => m,
            Precompiled::Chain3(m) => m,
            Precompiled::Chain4(m) => m,
            Precompiled::Chain5(m) => m,
            Precompiled::Chain6(m) => m,
            Precompiled::Chain7(m) => m,
            Precompiled::Chain8(m) => m,
        }
    }
}

impl Dynamics for Precompiled {
    fn links(&self) -> usize {
        self.module().links()
    }

    fn evaluator(&self) -> &str {
        self.module().evaluator()
    }

    dispatch! {
        inertia(q: &[f64], h: &mut [f64]);
        coriolis(q: &[f64], qd: &[f64], c: &mut [f64]);
        inertia_and_coriolis(q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]);
        coriolis_matrix(q: &[f64], qd: &[f64], cm: &mut [f64]);
        inverse_dynamics(q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
        inverse_dynamics_hydro(q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
        forward_dynamics(q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
        forward_dynamics_hydro(q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
        forward_dynamics_linear(q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
        hydro(lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]);
        mass_linear(m: &mut [f64]);
        state_space(a: &mut [f64], b: &mut [f64]);
        inverse_dynamics_derivatives(q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]);
        inverse_dynamics_hydro_derivatives(q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]);
        forward_dynamics_derivatives(q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]);
        forward_dynamics_hydro_derivatives(q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]);
    }
}
