//! # dynamics — one interface for the dynamics of a planar fish-like chain
//!
//! Every model fishdyn can evaluate implements [`Dynamics`]: each module that
//! `planar_chain!` emits (baked or with run-time parameters), the loop-based model for any
//! link count, and the symbolic reference evaluator. A controller or simulator written
//! against the trait runs on any of them, whatever the vehicle and its link count.
//!
//! The crate is `no_std` and has no dependencies, so a `#![no_std]` controller can depend
//! on it. Its other job is to be the one home of the physical inputs every model is built
//! from: [`Link`] (a link's mass, centroidal inertia, length and centroid offset),
//! [`Moments`] (a link's added-mass moments of the discrete elongated-body theory) and, for
//! a chain on a floating base, [`Forebody`], with one [`validate`] (and
//! [`validate_forebody`]) and one [`ParamsError`] for them.
//!
//! # Conventions
//!
//! SI throughout. For N links, joint angles `q` are the relative angles (rad; the absolute
//! angle of link i is θ_i = q_1 + … + q_i), rates `qd` in rad/s, accelerations `qdd` in
//! rad/s², torques `tau` in N·m. Vectors are slices of N values; an N × N matrix is a
//! row-major slice of N·N values (`m[i * N + j]` is row i, column j); the state matrix A
//! of x = [q; q̇] is 2N × 2N and the input matrix B is 2N × N, both row-major.
//!
//! A slice of the wrong length is a programming error, not an input error: the
//! implementations check lengths with `#[track_caller]` assertions (the [`shape`] helpers),
//! so the panic names the caller's line.
//!
//! # Example
//!
//! Code generic over the interface, here the kinetic energy T = ½ q̇ᵀ H(q) q̇ (J):
//!
//! ```
//! use dynamics::Dynamics;
//!
//! fn kinetic_energy<D: Dynamics + ?Sized>(model: &D, q: &[f64], qd: &[f64], h: &mut [f64]) -> f64 {
//!     let n = model.links();
//!     model.inertia(q, h);
//!     let mut t = 0.0;
//!     for i in 0..n {
//!         for j in 0..n {
//!             t += 0.5 * qd[i] * h[i * n + j] * qd[j];
//!         }
//!     }
//!     t
//! }
//! # let _ = kinetic_energy::<dyn Dynamics>;
//! ```
//!
//! (`generated`'s crate documentation runs a simulation step of the VCUUV through it.)

#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

/// This crate's source, which a standalone generated file embeds as a module so that it
/// depends on nothing (`fishdyn codegen`).
pub const SOURCE: &str = include_str!("lib.rs");

/// Physical parameters of one rigid link of the chain, SI.
///
/// The link's frame has its origin at the proximal joint, x along the link toward the distal
/// joint and y 90° counter-clockwise from x. The centroid is at (`centroid`,
/// `lateral_centroid`) in that frame; the thesis's chain (§2.2, Table 2.2) has it on the
/// line (`lateral_centroid` = 0, [`Link::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Mass including the free-flood water the link carries, kg (> 0).
    pub mass: f64,
    /// Moment of inertia about the vertical axis through the centroid, kg·m² (> 0).
    pub inertia: f64,
    /// Joint-to-joint length (for the last link, joint to tip), m (> 0).
    pub length: f64,
    /// Distance from the proximal joint to the centroid along the link, m (any finite
    /// value: a centroid behind the joint or beyond the distal joint is allowed).
    pub centroid: f64,
    /// Offset of the centroid across the link, m, positive toward the link frame's +y (90°
    /// counter-clockwise from the link axis); 0 for a centroid on the line (finite).
    pub lateral_centroid: f64,
}

impl Link {
    /// A link with its centroid on the line from its proximal to its distal joint: mass
    /// (kg), inertia about the centroid (kg·m²), length (m) and the centroid's distance from
    /// the proximal joint (m).
    #[must_use]
    pub const fn new(mass: f64, inertia: f64, length: f64, centroid: f64) -> Link {
        Link {
            mass,
            inertia,
            length,
            centroid,
            lateral_centroid: 0.0,
        }
    }

    /// The same link with its centroid moved `lateral_centroid` (m) across the link, toward
    /// the link frame's +y.
    #[must_use]
    pub const fn with_lateral_centroid(self, lateral_centroid: f64) -> Link {
        Link {
            lateral_centroid,
            ..self
        }
    }

    /// Whether the centroid lies on the link's line (`lateral_centroid` = 0).
    #[must_use]
    pub fn on_line(&self) -> bool {
        self.lateral_centroid == 0.0
    }
}

/// The joint and environment terms of one link besides its rigid-body parameters, SI
/// (docs/model.md §13): the proximal joint's viscous damping, Coulomb friction and
/// armature, and the water the link displaces. [`LinkTerms::default`] is all zero: no
/// friction, no armature, no buoyancy.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkTerms {
    /// Viscous damping d of the proximal joint, N·m·s/rad (≥ 0): torque d q̇.
    pub damping: f64,
    /// Coulomb friction torque f of the proximal joint, N·m (≥ 0): torque f sign(q̇).
    pub friction: f64,
    /// Reflected rotor inertia at the proximal joint (rotor inertia × gear ratio²), kg·m²
    /// (≥ 0): added to the joint's diagonal entry of H.
    pub armature: f64,
    /// Volume of water the link displaces, m³ (≥ 0): buoyancy ρ V opposite to gravity.
    pub displaced_volume: f64,
    /// Centre of buoyancy in the link frame, [along, across] the link, m.
    pub buoyancy_centroid: [f64; 2],
}

impl LinkTerms {
    /// Whether every term is zero (the buoyancy centre does not matter without volume).
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.damping == 0.0
            && self.friction == 0.0
            && self.armature == 0.0
            && self.displaced_volume == 0.0
    }
}

/// The rigid forebody a floating-base (free-swimming) chain hangs from at joint 1, SI
/// (docs/model.md §11.2). Its axis points forward from joint 1 to the nose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forebody {
    /// Mass of the hull with everything rigidly attached to it (batteries, electronics,
    /// ballast, the hydraulic power unit), kg (> 0).
    pub mass: f64,
    /// Moment of inertia about the vertical axis through the forebody's centroid, kg·m² (> 0).
    pub inertia: f64,
    /// Distance from joint 1 forward to the forebody's centroid along its axis, m (≥ 0; a
    /// geometry file also bounds it by the nose's distance from joint 1).
    pub centroid: f64,
}

/// Added-mass moments of one link for the discrete elongated-body theory, in the link's own
/// coordinate ξ measured from its proximal joint (0 ≤ ξ ≤ l), SI. With m_a(ξ) = (π/4) ρ s(ξ)²
/// the added mass per unit length (s the body's depth), these are the only numbers of the
/// water that the discrete model needs (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Moments {
    /// Total added mass of the link, ∫ m_a dξ, kg (≥ 0).
    pub m0: f64,
    /// First moment about the proximal joint, ∫ ξ m_a dξ, kg·m (≥ 0).
    pub m1: f64,
    /// Second moment about the proximal joint, ∫ ξ² m_a dξ, kg·m² (≥ 0).
    pub m2: f64,
    /// Added mass per unit length at the proximal joint, m_a(0), kg/m (≥ 0).
    pub start: f64,
    /// Added mass per unit length at the distal end, m_a(l), kg/m (≥ 0).
    pub end: f64,
}

impl Moments {
    /// The moments as `[m0, m1, m2, start, end]`.
    #[must_use]
    pub fn to_array(self) -> [f64; 5] {
        [self.m0, self.m1, self.m2, self.start, self.end]
    }

    /// The moments from `[m0, m1, m2, start, end]`.
    #[must_use]
    pub fn from_array([m0, m1, m2, start, end]: [f64; 5]) -> Moments {
        Moments {
            m0,
            m1,
            m2,
            start,
            end,
        }
    }
}

/// Why a set of model parameters was rejected. Link indices are 0-based; the messages
/// print them 1-based, as the thesis numbers its links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamsError {
    /// The link and moment lists have different lengths, or a model of a fixed link count
    /// was given another number of links.
    Shape {
        /// Links given (or expected, for a fixed-size model).
        links: usize,
        /// Rows of added-mass moments given.
        moments: usize,
    },
    /// A link parameter is not finite or out of its range.
    Link {
        /// 0-based link index.
        link: usize,
        /// The offending [`Link`] field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// An added-mass moment is not finite or negative.
    Moment {
        /// 0-based link index.
        link: usize,
        /// The offending [`Moments`] field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The swimming speed U (m/s) is not finite or negative.
    Speed(f64),
    /// A forebody parameter is not finite or out of its range.
    Forebody {
        /// The offending [`Forebody`] field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The mass matrix M = Λ + H(0) of the linear model is not positive definite, so the
    /// linear model has no state space (a property of all the parameters together, not of
    /// one link).
    MassNotPositiveDefinite,
    /// A link's centroid lies off its line (`lateral_centroid` ≠ 0, m), which a generated
    /// module does not carry: its derivation puts every centroid on its link's line. The
    /// loop model (`models::AnyChain`) carries it.
    OffLineCentroid {
        /// 0-based link index.
        link: usize,
        /// The stated lateral centroid, m.
        value: f64,
    },
}

impl core::fmt::Display for ParamsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ParamsError::Shape { links, moments } => {
                write!(f, "{links} links but {moments} rows of added-mass moments")
            }
            ParamsError::Link { link, field, value } => {
                let rule = match *field {
                    "centroid" | "lateral_centroid" => "must be finite",
                    _ => "must be finite and > 0",
                };
                write!(f, "link {}: {field} = {value} {rule}", link + 1)
            }
            ParamsError::Moment { link, field, value } => write!(
                f,
                "link {}: added-mass moment {field} = {value} must be finite and ≥ 0",
                link + 1
            ),
            ParamsError::Speed(u) => {
                write!(f, "swimming speed U = {u} m/s must be finite and ≥ 0")
            }
            ParamsError::Forebody { field, value } => {
                let rule = match *field {
                    "centroid" => "must be finite and ≥ 0",
                    _ => "must be finite and > 0",
                };
                write!(f, "forebody: {field} = {value} {rule}")
            }
            ParamsError::MassNotPositiveDefinite => {
                write!(f, "the mass matrix M = Λ + H(0) is not positive definite")
            }
            ParamsError::OffLineCentroid { link, value } => write!(
                f,
                "link {}: lateral_centroid = {value} m is not zero, and a generated module \
                 carries centroids on the links' lines only (the loop model \
                 `models::AnyChain` carries it)",
                link + 1
            ),
        }
    }
}

impl core::error::Error for ParamsError {}

/// Checks the inputs every model is built from: as many moment rows as links, every link
/// parameter finite with mass, inertia and length > 0, every
/// moment finite and ≥ 0, and the speed U (m/s) finite and ≥ 0. The first violation is
/// returned, links in order.
///
/// # Errors
///
/// [`ParamsError::Shape`], [`ParamsError::Link`], [`ParamsError::Moment`],
/// [`ParamsError::Speed`].
pub fn validate(links: &[Link], moments: &[Moments], speed: f64) -> Result<(), ParamsError> {
    if links.len() != moments.len() {
        return Err(ParamsError::Shape {
            links: links.len(),
            moments: moments.len(),
        });
    }
    for (link, (l, m)) in links.iter().zip(moments).enumerate() {
        let checks = [
            ("mass", l.mass, l.mass > 0.0),
            ("inertia", l.inertia, l.inertia > 0.0),
            ("length", l.length, l.length > 0.0),
            ("centroid", l.centroid, true),
            ("lateral_centroid", l.lateral_centroid, true),
        ];
        for (field, value, ok) in checks {
            if !value.is_finite() || !ok {
                return Err(ParamsError::Link { link, field, value });
            }
        }
        let moments = [
            ("m0", m.m0),
            ("m1", m.m1),
            ("m2", m.m2),
            ("start", m.start),
            ("end", m.end),
        ];
        for (field, value) in moments {
            if !value.is_finite() || value < 0.0 {
                return Err(ParamsError::Moment { link, field, value });
            }
        }
    }
    if !speed.is_finite() || speed < 0.0 {
        return Err(ParamsError::Speed(speed));
    }
    Ok(())
}

/// Checks that every link's centroid lies on its line (`lateral_centroid` = 0), as a
/// generated module requires: its derivation puts each centroid on its link's line, so a
/// lateral offset would be dropped without a word.
///
/// # Errors
///
/// [`ParamsError::OffLineCentroid`] naming the first link that states one.
pub fn validate_on_line(links: &[Link]) -> Result<(), ParamsError> {
    match links.iter().position(|l| l.lateral_centroid != 0.0) {
        Some(link) => Err(ParamsError::OffLineCentroid {
            link,
            value: links[link].lateral_centroid,
        }),
        None => Ok(()),
    }
}

/// Checks a forebody: mass and inertia finite and > 0, the centroid finite and ≥ 0.
///
/// # Errors
///
/// [`ParamsError::Forebody`] naming the first offending field.
pub fn validate_forebody(forebody: &Forebody) -> Result<(), ParamsError> {
    let checks = [
        ("mass", forebody.mass, forebody.mass > 0.0),
        ("inertia", forebody.inertia, forebody.inertia > 0.0),
        ("centroid", forebody.centroid, forebody.centroid >= 0.0),
    ];
    for (field, value, ok) in checks {
        if !value.is_finite() || !ok {
            return Err(ParamsError::Forebody { field, value });
        }
    }
    Ok(())
}

/// The dynamics of an N-link planar chain swimming at a fixed speed U: the rigid chain
/// (the thesis's blocks A and B), its discrete elongated-body hydrodynamics (block D) and
/// the linear model F (docs/model.md §4–§6), behind slices (see the crate docs for the
/// conventions and units).
///
/// - H(q) q̈ + c(q, q̇) = τ is the free-flood rigid chain (eqs 2.14–2.16);
/// - Λ q̈ + Ω q̇ + E q is the discrete EBT load (eq. 3.10), with constant Λ, Ω, E;
/// - M q̈ + Ω q̇ + E q = τ with M = Λ + H(0) is the linear model F, ẋ = A x + B τ.
pub trait Dynamics {
    /// Link count N.
    fn links(&self) -> usize;

    /// Which evaluator this is, for messages ("generated module `vcuuv` (baked)", "loop
    /// model", "symbolic reference", …).
    fn evaluator(&self) -> &str;

    /// Inertia tensor H(q) into `h` (N·N), kg·m².
    fn inertia(&self, q: &[f64], h: &mut [f64]);

    /// Coriolis and centrifugal torques c(q, q̇) into `c` (N), N·m.
    fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]);

    /// H(q) into `h` (N·N) and c(q, q̇) into `c` (N) at once: the per-step need of a
    /// controller or simulator (implementations share the trigonometry).
    fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]) {
        self.inertia(q, h);
        self.coriolis(q, qd, c);
    }

    /// Coriolis matrix C(q, q̇) into `cm` (N·N), kg·m²/s, with C q̇ = c and Ḣ − 2C skew.
    fn coriolis_matrix(&self, q: &[f64], qd: &[f64], cm: &mut [f64]);

    /// Inverse dynamics of the rigid chain, τ = H q̈ + c, into `tau` (N), N·m.
    fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);

    /// Inverse dynamics with the EBT load, τ = H q̈ + c + Λ q̈ + Ω q̇ + E q, into `tau`, N·m.
    fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);

    /// Forward dynamics of the rigid chain, q̈ = H⁻¹(τ − c), into `qdd` (N), rad/s².
    fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);

    /// Forward dynamics of the nonlinear plant (rigid chain plus EBT),
    /// q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), into `qdd`, rad/s².
    fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);

    /// Forward dynamics of the linear model F, q̈ = M⁻¹(τ − Ω q̇ − E q), into `qdd`, rad/s².
    fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);

    /// The EBT matrices Λ (kg·m²), Ω (kg·m²/s) and E (N·m/rad), each N·N.
    fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]);

    /// The mass matrix of the linear model, M = Λ + H(0), into `m` (N·N), kg·m².
    fn mass_linear(&self, m: &mut [f64]);

    /// The state space of model F, A (2N·2N) and B (2N·N), with
    /// A = [[0, I], [−M⁻¹E, −M⁻¹Ω]] and B = [0; M⁻¹] (SI).
    fn state_space(&self, a: &mut [f64], b: &mut [f64]);

    /// The generalized gravity and buoyancy torque g(q) = ∂V/∂q into `g` (N), N·m: the
    /// torque that holds the chain still at q ([`loads`]). It enters every inverse and
    /// forward dynamics of a model that carries it, τ = H q̈ + c + g + τ_f.
    ///
    /// The default writes zero: a model built from links and added-mass moments alone (the
    /// generated modules, the loop model, the symbolic reference) has no gravity. A model
    /// built from a geometry with gravity, buoyancy or joint friction carries them by
    /// overriding this and [`Dynamics::joint_friction`] (`models::Loaded`, which
    /// `control::plant::dynamics_for` returns for such a geometry).
    #[track_caller]
    fn gravity(&self, q: &[f64], g: &mut [f64]) {
        assert!(
            q.len() == self.links() && g.len() == self.links(),
            "expected slices of {} values, got {} and {}",
            self.links(),
            q.len(),
            g.len()
        );
        g.fill(0.0);
    }

    /// The gravity stiffness ∂g/∂q at q into `k` (N·N), N·m/rad (the default, as
    /// [`Dynamics::gravity`], writes zero).
    #[track_caller]
    fn gravity_stiffness(&self, q: &[f64], k: &mut [f64]) {
        let n = self.links();
        assert!(
            q.len() == n && k.len() == n * n,
            "expected {n} angles and an output of {} values, got {} and {}",
            n * n,
            q.len(),
            k.len()
        );
        k.fill(0.0);
    }

    /// The joints' viscous damping coefficients d_i into `d` (N), N·m·s/rad (the default,
    /// as [`Dynamics::gravity`], writes zero).
    #[track_caller]
    fn joint_damping(&self, d: &mut [f64]) {
        assert!(
            d.len() == self.links(),
            "expected an output of {} values, got {}",
            self.links(),
            d.len()
        );
        d.fill(0.0);
    }

    /// The joint friction τ_f(q̇) into `f` (N), N·m, with the exact Coulomb law,
    /// τ_f,i = d_i q̇_i + f_i sign(q̇_i), sign(0) = 0 (what inverse dynamics adds; forward
    /// dynamics of a model carrying friction uses the smooth law of
    /// [`loads::friction_smooth`]). The default writes zero, as [`Dynamics::gravity`].
    #[track_caller]
    fn joint_friction(&self, qd: &[f64], f: &mut [f64]) {
        assert!(
            qd.len() == self.links() && f.len() == self.links(),
            "expected slices of {} values, got {} and {}",
            self.links(),
            qd.len(),
            f.len()
        );
        f.fill(0.0);
    }

    /// Derivatives of the rigid inverse dynamics τ = H(q) q̈ + c(q, q̇) at (q, q̇, q̈):
    /// ∂τ/∂q (N·m/rad) into `dtau_dq` and ∂τ/∂q̇ (N·m·s/rad) into `dtau_dqd`, each N·N
    /// row-major, row i the torque τ_i, column j the input q_j (q̇_j).
    ///
    /// The default is exact (rounding only) from [`Dynamics::inverse_dynamics`] by the
    /// identities of [`derivatives`]; it holds its scratch on the stack and serves up to
    /// [`DEFAULT_DERIVATIVE_LINKS`] links. Generated modules override it with the emitted
    /// symbolic derivatives.
    ///
    /// # Panics
    ///
    /// If a slice has the wrong length, or (the default) beyond
    /// [`DEFAULT_DERIVATIVE_LINKS`] links.
    #[track_caller]
    fn inverse_dynamics_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        let mut scratch = [0.0; derivatives::scratch_len(DEFAULT_DERIVATIVE_LINKS)];
        derivatives::inverse_dynamics_derivatives(
            self,
            q,
            qd,
            qdd,
            dtau_dq,
            dtau_dqd,
            default_scratch(&mut scratch, self.links()),
        );
    }

    /// Derivatives of the inverse dynamics with the EBT load,
    /// τ_D = H q̈ + c + Λ q̈ + Ω q̇ + E q: ∂τ_D/∂q (N·m/rad) into `dtau_dq` and ∂τ_D/∂q̇
    /// (N·m·s/rad) into `dtau_dqd`, each N·N row-major (so ∂τ_D/∂q = ∂τ/∂q + E and
    /// ∂τ_D/∂q̇ = ∂τ/∂q̇ + Ω). Default and panics as
    /// [`Dynamics::inverse_dynamics_derivatives`], from [`Dynamics::inverse_dynamics_hydro`].
    #[track_caller]
    fn inverse_dynamics_hydro_derivatives(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
    ) {
        let mut scratch = [0.0; derivatives::scratch_len(DEFAULT_DERIVATIVE_LINKS)];
        derivatives::inverse_dynamics_hydro_derivatives(
            self,
            q,
            qd,
            qdd,
            dtau_dq,
            dtau_dqd,
            default_scratch(&mut scratch, self.links()),
        );
    }

    /// The rigid forward dynamics q̈ = H⁻¹(τ − c) (rad/s²) into `qdd` (N) with its
    /// derivatives at (q, q̇, τ), each N·N row-major, row i the acceleration q̈_i:
    /// ∂q̈/∂q = −H⁻¹ ∂τ/∂q (1/s²) into `dqdd_dq`, ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ (1/s) into
    /// `dqdd_dqd` (both at this q̈) and ∂q̈/∂τ = H⁻¹ (1/(kg·m²)) into `dqdd_dtau`.
    ///
    /// The default solves with [`Dynamics::inertia`] and [`Dynamics::inverse_dynamics`] and
    /// differentiates through [`Dynamics::inverse_dynamics_derivatives`]; panics as that.
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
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
        let n = self.links();
        forward_from_inverse(
            self,
            false,
            [q, qd, tau],
            qdd,
            [dqdd_dq, dqdd_dqd, dqdd_dtau],
            n,
        );
    }

    /// The forward dynamics of model D, q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), into `qdd` with
    /// its derivatives ∂q̈/∂q = −(H + Λ)⁻¹ ∂τ_D/∂q, ∂q̈/∂q̇ = −(H + Λ)⁻¹ ∂τ_D/∂q̇ and
    /// ∂q̈/∂τ = (H + Λ)⁻¹, as [`Dynamics::forward_dynamics_derivatives`].
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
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
        let n = self.links();
        forward_from_inverse(
            self,
            true,
            [q, qd, tau],
            qdd,
            [dqdd_dq, dqdd_dqd, dqdd_dtau],
            n,
        );
    }
}

/// The largest link count the default derivative methods of [`Dynamics`] serve (their
/// scratch lives on the stack); a model with more links overrides them, or calls the
/// functions of [`derivatives`] with its own scratch.
pub const DEFAULT_DERIVATIVE_LINKS: usize = 64;

#[track_caller]
fn default_scratch(scratch: &mut [f64], n: usize) -> &mut [f64] {
    assert!(
        n <= DEFAULT_DERIVATIVE_LINKS,
        "the default derivatives serve up to {DEFAULT_DERIVATIVE_LINKS} links, got {n}: \
         call dynamics::derivatives with a scratch of dynamics::derivatives::scratch_len(N)"
    );
    &mut scratch[..derivatives::scratch_len(n)]
}

/// The defaults of the two forward-dynamics derivative methods.
#[track_caller]
fn forward_from_inverse<D: Dynamics + ?Sized>(
    model: &D,
    hydro: bool,
    [q, qd, tau]: [&[f64]; 3],
    qdd: &mut [f64],
    [dqdd_dq, dqdd_dqd, dqdd_dtau]: [&mut [f64]; 3],
    n: usize,
) {
    let mut scratch = [0.0; derivatives::scratch_len(DEFAULT_DERIVATIVE_LINKS)];
    let scratch = default_scratch(&mut scratch, n);
    if hydro {
        derivatives::forward_dynamics_hydro_derivatives(
            model, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, scratch,
        );
    } else {
        derivatives::forward_dynamics_derivatives(
            model, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, scratch,
        );
    }
}

/// The methods of [`Dynamics`], each forwarded to `**self`.
macro_rules! forward_all {
    () => {
        forward! {
            fn links(&self) -> usize;
            fn evaluator(&self) -> &str;
            #[track_caller] fn inertia(&self, q: &[f64], h: &mut [f64]);
            #[track_caller] fn coriolis(&self, q: &[f64], qd: &[f64], c: &mut [f64]);
            #[track_caller] fn inertia_and_coriolis(&self, q: &[f64], qd: &[f64], h: &mut [f64], c: &mut [f64]);
            #[track_caller] fn coriolis_matrix(&self, q: &[f64], qd: &[f64], cm: &mut [f64]);
            #[track_caller] fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
            #[track_caller] fn inverse_dynamics_hydro(&self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
            #[track_caller] fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
            #[track_caller] fn forward_dynamics_hydro(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
            #[track_caller] fn forward_dynamics_linear(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]);
            #[track_caller] fn hydro(&self, lambda: &mut [f64], omega: &mut [f64], stiffness: &mut [f64]);
            #[track_caller] fn mass_linear(&self, m: &mut [f64]);
            #[track_caller] fn state_space(&self, a: &mut [f64], b: &mut [f64]);
            #[track_caller] fn gravity(&self, q: &[f64], g: &mut [f64]);
            #[track_caller] fn joint_friction(&self, qd: &[f64], f: &mut [f64]);
            #[track_caller] fn gravity_stiffness(&self, q: &[f64], k: &mut [f64]);
            #[track_caller] fn joint_damping(&self, d: &mut [f64]);
            #[track_caller] fn inverse_dynamics_derivatives(&self, q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]);
            #[track_caller] fn inverse_dynamics_hydro_derivatives(&self, q: &[f64], qd: &[f64], qdd: &[f64], dtau_dq: &mut [f64], dtau_dqd: &mut [f64]);
            #[track_caller] #[allow(clippy::too_many_arguments)] fn forward_dynamics_derivatives(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]);
            #[track_caller] #[allow(clippy::too_many_arguments)] fn forward_dynamics_hydro_derivatives(&self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64], dqdd_dq: &mut [f64], dqdd_dqd: &mut [f64], dqdd_dtau: &mut [f64]);
        }
    };
}

macro_rules! forward {
    ($($(#[$m:meta])* fn $f:ident(&self $(, $a:ident: $t:ty)*) $(-> $r:ty)?;)*) => {
        $( $(#[$m])* #[inline] fn $f(&self $(, $a: $t)*) $(-> $r)? { (**self).$f($($a),*) } )*
    };
}

/// A reference to a model is a model.
impl<D: Dynamics + ?Sized> Dynamics for &D {
    forward_all!();
}

/// A boxed model (one chosen at run time) is a model (feature `alloc`).
#[cfg(feature = "alloc")]
impl<D: Dynamics + ?Sized> Dynamics for alloc::boxed::Box<D> {
    forward_all!();
}

pub mod golden_section;

pub mod derivatives {
    //! Exact derivatives of the inverse and forward dynamics of any [`Dynamics`] model, from its
    //! own inverse dynamics, with no model-specific code: the defaults of
    //! [`Dynamics::inverse_dynamics_derivatives`] and its three siblings.
    //!
    //! # Why these are exact
    //!
    //! In relative angles every entry of H(q) and c(q, q̇) of a planar chain is a sum of terms
    //! a·cos(Σ_{k∈S} q_k) and b·sin(Σ_{k∈S} q_k) over runs S of consecutive joints (the absolute
    //! angles differ by such sums, docs/model.md §2), so as a function of one angle q_j, the
    //! others held, the rigid inverse dynamics is f(q_j) = A + B cos q_j + C sin q_j. For such a
    //! first-harmonic function the two-point identity
    //!
    //! ```text
    //!     f'(q_j) = [f(q_j + π/2) − f(q_j − π/2)] / 2
    //! ```
    //!
    //! holds exactly (the parameter-shift rule: the difference is B(−2 sin q_j) + C(2 cos q_j)),
    //! so ∂τ/∂q_j costs two inverse-dynamics calls and has only rounding error, about ε·max|τ|,
    //! with no step to choose. In q̇ the rigid τ is a polynomial of degree two (c = Σ h_ijk q̇_j
    //! q̇_k), for which the central difference with unit step,
    //! f'(q̇_j) = [f(q̇_j + 1) − f(q̇_j − 1)] / 2, is exact for the same reason. Gravity and
    //! buoyancy terms (first harmonic in each angle) and viscous damping (linear in q̇) keep both
    //! identities exact; a model whose τ has other dependences (a smoothed Coulomb friction, say)
    //! must override the trait methods.
    //!
    //! The model-D terms are added analytically: τ_D = τ + Λ q̈ + Ω q̇ + E q with constant Λ,
    //! Ω, E, so ∂τ_D/∂q = ∂τ/∂q + E and ∂τ_D/∂q̇ = ∂τ/∂q̇ + Ω (the shift rule would be wrong on
    //! the linear E q).
    //!
    //! The forward dynamics follow from the inverse ones: with q̈ = H⁻¹(τ − τ(q, q̇, 0)),
    //! differentiating τ(q, q̇, q̈(q, q̇, τ)) = τ gives ∂q̈/∂q = −H⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇
    //! (both evaluated at that q̈) and ∂q̈/∂τ = H⁻¹; for model D the same with H + Λ and τ_D.
    //!
    //! Every function here works on caller-owned slices (row-major N·N matrices, row i the
    //! output i, column j the input j) and a `scratch` slice of at least [`scratch_len`]`(N)`
    //! values; nothing allocates.

    use super::Dynamics;

    /// The scratch length the functions of this module need for N links: 4N values.
    #[must_use]
    pub const fn scratch_len(n: usize) -> usize {
        4 * n
    }

    #[track_caller]
    fn check(n: usize, what: &str, len: usize, want: usize) {
        assert!(
            len == want,
            "{what}: expected {want} values for {n} links, got {len}"
        );
    }

    /// ∂τ/∂q (N·m/rad) into `dtau_dq` and ∂τ/∂q̇ (N·m·s/rad) into `dtau_dqd`, both N·N, of the
    /// rigid inverse dynamics τ = H(q) q̈ + c(q, q̇) of `model` at (q, q̇, q̈), by the exact
    /// identities of the module documentation.
    ///
    /// # Panics
    ///
    /// If a slice has the wrong length or `scratch` is shorter than [`scratch_len`]`(N)`.
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics_derivatives<D: Dynamics + ?Sized>(
        model: &D,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
        scratch: &mut [f64],
    ) {
        let n = model.links();
        check(n, "q", q.len(), n);
        check(n, "qd", qd.len(), n);
        check(n, "qdd", qdd.len(), n);
        check(n, "dtau_dq", dtau_dq.len(), n * n);
        check(n, "dtau_dqd", dtau_dqd.len(), n * n);
        assert!(
            scratch.len() >= scratch_len(n),
            "scratch: expected at least {} values for {n} links, got {}",
            scratch_len(n),
            scratch.len()
        );
        let (x, rest) = scratch.split_at_mut(n);
        let (plus, rest) = rest.split_at_mut(n);
        let minus = &mut rest[..n];
        let half_pi = core::f64::consts::FRAC_PI_2;
        x.copy_from_slice(q);
        for j in 0..n {
            x[j] = q[j] + half_pi;
            model.inverse_dynamics(x, qd, qdd, plus);
            x[j] = q[j] - half_pi;
            model.inverse_dynamics(x, qd, qdd, minus);
            x[j] = q[j];
            for i in 0..n {
                dtau_dq[i * n + j] = 0.5 * (plus[i] - minus[i]);
            }
        }
        x.copy_from_slice(qd);
        for j in 0..n {
            x[j] = qd[j] + 1.0;
            model.inverse_dynamics(q, x, qdd, plus);
            x[j] = qd[j] - 1.0;
            model.inverse_dynamics(q, x, qdd, minus);
            x[j] = qd[j];
            for i in 0..n {
                dtau_dqd[i * n + j] = 0.5 * (plus[i] - minus[i]);
            }
        }
    }

    /// ∂τ_D/∂q into `dtau_dq` and ∂τ_D/∂q̇ into `dtau_dqd` (N·N each) of the inverse dynamics with
    /// the EBT load, τ_D = H q̈ + c + Λ q̈ + Ω q̇ + E q, from `inverse_dynamics_hydro` alone.
    ///
    /// As a function of one angle q_j, τ_D = A + B cos q_j + C sin q_j + e q_j (e = E e_j), so
    /// with g(s) = τ_D at q_j = s: g(q_j + π) − g(q_j − π) = 2π e and
    /// [g(q_j + π/2) − g(q_j − π/2)]/2 = f'(q_j) + (π/2) e, whence
    /// ∂τ_D/∂q_j = [g(q_j + π/2) − g(q_j − π/2)]/2 + (1 − π/2) e, exactly. In q̇, τ_D is still of
    /// degree two, so the unit-step central difference is exact.
    ///
    /// # Panics
    ///
    /// As [`inverse_dynamics_derivatives`].
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    pub fn inverse_dynamics_hydro_derivatives<D: Dynamics + ?Sized>(
        model: &D,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        dtau_dq: &mut [f64],
        dtau_dqd: &mut [f64],
        scratch: &mut [f64],
    ) {
        let n = model.links();
        check(n, "q", q.len(), n);
        check(n, "qd", qd.len(), n);
        check(n, "qdd", qdd.len(), n);
        check(n, "dtau_dq", dtau_dq.len(), n * n);
        check(n, "dtau_dqd", dtau_dqd.len(), n * n);
        assert!(
            scratch.len() >= scratch_len(n),
            "scratch: expected at least {} values for {n} links, got {}",
            scratch_len(n),
            scratch.len()
        );
        let (x, rest) = scratch.split_at_mut(n);
        let (plus, rest) = rest.split_at_mut(n);
        let minus = &mut rest[..n];
        let (half_pi, pi) = (core::f64::consts::FRAC_PI_2, core::f64::consts::PI);
        x.copy_from_slice(q);
        for j in 0..n {
            x[j] = q[j] + pi;
            model.inverse_dynamics_hydro(x, qd, qdd, plus);
            x[j] = q[j] - pi;
            model.inverse_dynamics_hydro(x, qd, qdd, minus);
            for i in 0..n {
                // (1 − π/2) e with e = [g(q + π) − g(q − π)] / (2π).
                dtau_dq[i * n + j] = (plus[i] - minus[i]) * ((1.0 - half_pi) / (2.0 * pi));
            }
            x[j] = q[j] + half_pi;
            model.inverse_dynamics_hydro(x, qd, qdd, plus);
            x[j] = q[j] - half_pi;
            model.inverse_dynamics_hydro(x, qd, qdd, minus);
            x[j] = q[j];
            for i in 0..n {
                dtau_dq[i * n + j] += 0.5 * (plus[i] - minus[i]);
            }
        }
        x.copy_from_slice(qd);
        for j in 0..n {
            x[j] = qd[j] + 1.0;
            model.inverse_dynamics_hydro(q, x, qdd, plus);
            x[j] = qd[j] - 1.0;
            model.inverse_dynamics_hydro(q, x, qdd, minus);
            x[j] = qd[j];
            for i in 0..n {
                dtau_dqd[i * n + j] = 0.5 * (plus[i] - minus[i]);
            }
        }
    }

    /// Inverts the symmetric positive-definite N·N matrix `a` in place (Gauss–Jordan without
    /// pivoting, stable for a positive-definite matrix).
    fn invert_spd(a: &mut [f64], n: usize) {
        for k in 0..n {
            let pivot = a[k * n + k];
            a[k * n + k] = 1.0;
            for j in 0..n {
                a[k * n + j] /= pivot;
            }
            for i in 0..n {
                if i != k {
                    let f = a[i * n + k];
                    a[i * n + k] = 0.0;
                    for j in 0..n {
                        a[i * n + j] -= f * a[k * n + j];
                    }
                }
            }
        }
    }

    /// `m` ← −a·m for N·N matrices, column by column through `col` (N values).
    fn negate_product(a: &[f64], m: &mut [f64], col: &mut [f64], n: usize) {
        for j in 0..n {
            for i in 0..n {
                col[i] = m[i * n + j];
            }
            for i in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += a[i * n + k] * col[k];
                }
                m[i * n + j] = -s;
            }
        }
    }

    /// Forward dynamics and its derivatives, for the rigid chain (`hydro == false`) or model D.
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    fn forward<D: Dynamics + ?Sized>(
        model: &D,
        hydro: bool,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
        scratch: &mut [f64],
    ) {
        let n = model.links();
        check(n, "q", q.len(), n);
        check(n, "qd", qd.len(), n);
        check(n, "tau", tau.len(), n);
        check(n, "qdd", qdd.len(), n);
        check(n, "dqdd_dq", dqdd_dq.len(), n * n);
        check(n, "dqdd_dqd", dqdd_dqd.len(), n * n);
        check(n, "dqdd_dtau", dqdd_dtau.len(), n * n);
        assert!(
            scratch.len() >= scratch_len(n),
            "scratch: expected at least {} values for {n} links, got {}",
            scratch_len(n),
            scratch.len()
        );
        // The mass matrix: H(q), or H(q) + Λ = H(q) + M − H(0) for model D.
        model.inertia(q, dqdd_dtau);
        {
            let zero = &mut scratch[..n];
            zero.fill(0.0);
            // τ(q, q̇, 0) (or τ_D): every term of the inverse dynamics but the inertial one.
            if hydro {
                model.inverse_dynamics_hydro(q, qd, zero, qdd);
            } else {
                model.inverse_dynamics(q, qd, zero, qdd);
            }
            if hydro {
                model.mass_linear(dqdd_dq);
                model.inertia(zero, dqdd_dqd);
                for k in 0..n * n {
                    dqdd_dtau[k] += dqdd_dq[k] - dqdd_dqd[k];
                }
            }
        }
        invert_spd(dqdd_dtau, n);
        {
            let r = &mut scratch[..n];
            for i in 0..n {
                r[i] = tau[i] - qdd[i];
            }
            for i in 0..n {
                let mut s = 0.0;
                for k in 0..n {
                    s += dqdd_dtau[i * n + k] * r[k];
                }
                qdd[i] = s;
            }
        }
        // Through the model's own inverse-dynamics derivatives (its override, if it has one).
        if hydro {
            model.inverse_dynamics_hydro_derivatives(q, qd, qdd, dqdd_dq, dqdd_dqd);
        } else {
            model.inverse_dynamics_derivatives(q, qd, qdd, dqdd_dq, dqdd_dqd);
        }
        let col = &mut scratch[..n];
        negate_product(dqdd_dtau, dqdd_dq, col, n);
        negate_product(dqdd_dtau, dqdd_dqd, col, n);
    }

    /// The rigid forward dynamics q̈ = H⁻¹(τ − c) into `qdd` (N, rad/s²) and its derivatives
    /// ∂q̈/∂q (1/s²) into `dqdd_dq`, ∂q̈/∂q̇ (1/s) into `dqdd_dqd` and ∂q̈/∂τ = H⁻¹ (1/(kg·m²))
    /// into `dqdd_dtau`, each N·N: ∂q̈/∂q = −H⁻¹ ∂τ/∂q and ∂q̈/∂q̇ = −H⁻¹ ∂τ/∂q̇ at that q̈,
    /// with ∂τ/∂q and ∂τ/∂q̇ from the model's [`Dynamics::inverse_dynamics_derivatives`].
    ///
    /// # Panics
    ///
    /// If a slice has the wrong length or `scratch` is shorter than [`scratch_len`]`(N)`.
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_derivatives<D: Dynamics + ?Sized>(
        model: &D,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
        scratch: &mut [f64],
    ) {
        forward(
            model, false, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, scratch,
        );
    }

    /// The forward dynamics of model D, q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), into `qdd` and its
    /// derivatives into `dqdd_dq`, `dqdd_dqd` and `dqdd_dtau` = (H + Λ)⁻¹, as
    /// [`forward_dynamics_derivatives`] with H + Λ and τ_D.
    ///
    /// # Panics
    ///
    /// As [`forward_dynamics_derivatives`].
    #[track_caller]
    #[allow(clippy::too_many_arguments)]
    pub fn forward_dynamics_hydro_derivatives<D: Dynamics + ?Sized>(
        model: &D,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
        dqdd_dq: &mut [f64],
        dqdd_dqd: &mut [f64],
        dqdd_dtau: &mut [f64],
        scratch: &mut [f64],
    ) {
        forward(
            model, true, q, qd, tau, qdd, dqdd_dq, dqdd_dqd, dqdd_dtau, scratch,
        );
    }
}

pub mod integrate;
pub mod loads;

/// Slice-shape helpers for implementations of [`Dynamics`] over fixed-size arrays (the
/// generated modules use them). Each asserts the length with `#[track_caller]`: a wrong
/// length panics at the caller's line with the expected size.
pub mod shape {
    /// The slice `s` as an array of N values.
    ///
    /// # Panics
    ///
    /// If `s.len() != N`.
    #[track_caller]
    #[inline]
    #[must_use]
    pub fn array<const N: usize>(s: &[f64]) -> &[f64; N] {
        match s.try_into() {
            Ok(a) => a,
            Err(_) => panic!("expected a slice of {} values, got {}", N, s.len()),
        }
    }

    /// Copies the vector `v` into `out`.
    ///
    /// # Panics
    ///
    /// If `out.len() != N`.
    #[track_caller]
    #[inline]
    pub fn put_vector<const N: usize>(v: &[f64; N], out: &mut [f64]) {
        assert!(
            out.len() == N,
            "expected an output slice of {} values, got {}",
            N,
            out.len()
        );
        out.copy_from_slice(v);
    }

    /// Copies the R × C matrix `m` into `out`, row-major.
    ///
    /// # Panics
    ///
    /// If `out.len() != R * C`.
    #[track_caller]
    #[inline]
    pub fn put_matrix<const R: usize, const C: usize>(m: &[[f64; C]; R], out: &mut [f64]) {
        assert!(
            out.len() == R * C,
            "expected an output slice of {}×{} values, got {}",
            R,
            C,
            out.len()
        );
        for (row, chunk) in m.iter().zip(out.chunks_exact_mut(C)) {
            chunk.copy_from_slice(row);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link() -> Link {
        Link::new(2.0, 0.1, 0.3, 0.1)
    }

    #[test]
    fn validate_names_the_first_bad_field_with_its_value() {
        let good = Moments::from_array([1.0, 0.1, 0.01, 2.0, 3.0]);
        assert_eq!(validate(&[link(); 2], &[good; 2], 1.0), Ok(()));
        let mut bad = [link(); 2];
        bad[0].centroid = 0.4;
        bad[0].lateral_centroid = -0.05;
        assert_eq!(validate(&bad, &[good; 2], 1.0), Ok(()));
        bad[1].lateral_centroid = f64::INFINITY;
        assert_eq!(
            validate(&bad, &[good; 2], 1.0),
            Err(ParamsError::Link {
                link: 1,
                field: "lateral_centroid",
                value: f64::INFINITY
            })
        );
        bad[1].mass = f64::NAN;
        assert!(matches!(
            validate(&bad, &[good; 2], 1.0),
            Err(ParamsError::Link { link: 1, field: "mass", value }) if value.is_nan()
        ));
        let mut m = [good; 2];
        m[0].end = -1.0;
        assert_eq!(
            validate(&[link(); 2], &m, 1.0),
            Err(ParamsError::Moment {
                link: 0,
                field: "end",
                value: -1.0
            })
        );
        assert_eq!(
            validate(&[link(); 2], &[good; 2], -0.5),
            Err(ParamsError::Speed(-0.5))
        );
        assert_eq!(
            validate(&[link(); 2], &[good; 1], 1.0),
            Err(ParamsError::Shape {
                links: 2,
                moments: 1
            })
        );
    }

    #[test]
    fn validate_forebody_names_the_bad_field() {
        let good = Forebody {
            mass: 80.0,
            inertia: 4.6,
            centroid: 0.37,
        };
        assert_eq!(validate_forebody(&good), Ok(()));
        let zero_centroid = Forebody {
            centroid: 0.0,
            ..good
        };
        assert_eq!(validate_forebody(&zero_centroid), Ok(()));
        for (bad, field, value) in [
            (Forebody { mass: 0.0, ..good }, "mass", 0.0),
            (
                Forebody {
                    inertia: -1.0,
                    ..good
                },
                "inertia",
                -1.0,
            ),
            (
                Forebody {
                    centroid: -0.1,
                    ..good
                },
                "centroid",
                -0.1,
            ),
        ] {
            assert_eq!(
                validate_forebody(&bad),
                Err(ParamsError::Forebody { field, value })
            );
        }
        let nan = Forebody {
            inertia: f64::NAN,
            ..good
        };
        assert!(matches!(
            validate_forebody(&nan),
            Err(ParamsError::Forebody {
                field: "inertia",
                ..
            })
        ));
    }

    #[test]
    fn shape_helpers_copy_row_major() {
        let mut out = [0.0; 6];
        shape::put_matrix(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], &mut out);
        assert_eq!(out, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        let a: &[f64; 3] = shape::array(&out[..3]);
        assert_eq!(a, &[1.0, 2.0, 3.0]);
    }

    #[test]
    #[should_panic(expected = "expected a slice of 3 values, got 2")]
    fn a_wrong_length_is_reported() {
        let _ = shape::array::<3>(&[1.0, 2.0]);
    }
}
