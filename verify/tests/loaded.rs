//! Gravity, buoyancy, off-line centroids, joint damping, Coulomb friction and armature in
//! every evaluator (`models::Loaded` over the loop model for 1–16 links, the precompiled
//! run-time modules for 1–8, the symbolic reference for 1–4) against the independent
//! Newton–Euler reference `verify::reference::loaded`, at random chains in a plane with
//! gravity in a random direction (a pitched base). Each term has a twin: the same model
//! with that term dropped fails the same check by far more than its tolerance.
//!
//! Tolerances: both sides are O(N) (reference) or O(N²) (models) sums of products of
//! magnitude at most the torque scale S = Σ_k (m_k + ρ V_k)(|g| + ω²+ |α|) L_tot² +
//! Σ (Ic + I_a)|α| + d|q̇| + f; rounding in double precision is a few ε per operation, so
//! 1e-11 · S · N² bounds the difference with a margin of ~100 at 16 links, while every twin
//! differs by more than a thousand times that tolerance.

use dynamics::{Dynamics, Link, LinkTerms, Moments};
use generated::{Precompiled, PrecompiledError};
use models::{AnyChain, Loaded, Loads, Parameters, SymbolicChain};
use nalgebra::DVector;
use verify::reference::loaded::{LoadedLink, inverse_dynamics};

/// A small deterministic generator (64-bit LCG, top 53 bits), so that failures replay.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A random chain: the reference's links and the models' links and terms, gravity and ρ.
#[derive(Clone)]
struct Case {
    reference: Vec<LoadedLink>,
    gravity: [f64; 2],
    rho: f64,
}

const RHO: f64 = 1000.0;

fn case(rng: &mut Lcg, n: usize, off_line: bool) -> Case {
    let pitch = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
    let g0 = 9.80665;
    let reference = (0..n)
        .map(|_| {
            let length = rng.range(0.1, 1.5);
            let mass = rng.range(0.1, 5.0);
            let volume = rng.range(0.0, 1.5 * mass / RHO);
            LoadedLink {
                mass,
                inertia: rng.range(0.001, 0.5),
                length,
                centroid: [
                    rng.range(-0.5 * length, 1.5 * length),
                    if off_line {
                        rng.range(-0.3 * length, 0.3 * length)
                    } else {
                        0.0
                    },
                ],
                damping: rng.range(0.0, 0.5),
                friction: rng.range(0.0, 1.0),
                armature: rng.range(0.0, 0.2),
                volume,
                buoyancy: [rng.range(0.0, length), rng.range(-0.1, 0.1) * length],
            }
        })
        .collect();
    Case {
        reference,
        gravity: [g0 * pitch.sin(), -g0 * pitch.cos()],
        rho: RHO,
    }
}

impl Case {
    fn links(&self) -> Vec<Link> {
        self.reference
            .iter()
            .map(|l| {
                Link::new(l.mass, l.inertia, l.length, l.centroid[0])
                    .with_lateral_centroid(l.centroid[1])
            })
            .collect()
    }
    fn loads(&self) -> Loads {
        Loads {
            gravity: self.gravity,
            rho: self.rho,
            links: self.links(),
            terms: self
                .reference
                .iter()
                .map(|l| LinkTerms {
                    damping: l.damping,
                    friction: l.friction,
                    armature: l.armature,
                    displaced_volume: l.volume,
                    buoyancy_centroid: l.buoyancy,
                })
                .collect(),
        }
    }
    fn params(&self) -> Parameters {
        let n = self.reference.len();
        Parameters::try_new(self.links(), vec![Moments::default(); n], 0.0).unwrap()
    }
    fn tau(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let v = |x: &[f64]| DVector::from_column_slice(x);
        inverse_dynamics(
            &self.reference,
            self.gravity,
            self.rho,
            &v(q),
            &v(qd),
            &v(qdd),
        )
        .iter()
        .copied()
        .collect()
    }
    /// The torque scale S of the module docs at rates `qd` and accelerations `qdd`.
    fn scale(&self, qd: &[f64], qdd: &[f64]) -> f64 {
        let total: f64 = self.reference.iter().map(|l| l.length * 2.0).sum();
        let w: f64 = qd.iter().map(|x| x.abs()).sum();
        let a: f64 = qdd.iter().map(|x| x.abs()).sum();
        self.reference
            .iter()
            .zip(qd)
            .map(|(l, &r)| {
                (l.mass + self.rho * l.volume) * (9.81 + w * w + a) * total * total
                    + (l.inertia + l.armature) * a
                    + l.damping * r.abs()
                    + l.friction
            })
            .sum()
    }
}

/// The largest difference between the model and the reference over inverse dynamics,
/// gravity, friction, H and forward dynamics (as the torque residual) at one random state,
/// relative to the torque scale.
fn worst(model: &dyn Dynamics, c: &Case, rng: &mut Lcg) -> f64 {
    let n = c.reference.len();
    let q: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
    // |q̇| ≥ 0.5 rad/s, where tanh(q̇ / ω_s) = sign(q̇) in double precision, so the forward
    // dynamics' smooth friction and the reference's exact one agree.
    let qd: Vec<f64> = (0..n)
        .map(|_| {
            let v = rng.range(0.5, 2.0);
            if rng.next() < 0.5 { -v } else { v }
        })
        .collect();
    let qdd: Vec<f64> = (0..n).map(|_| rng.range(-3.0, 3.0)).collect();
    let s = c.scale(&qd, &qdd);
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let mut out = vec![0.0; n];
    let mut worst: f64 = 0.0;
    // τ = (H + I_a) q̈ + c + g + τ_f.
    model.inverse_dynamics(&q, &qd, &qdd, &mut out);
    worst = worst.max(diff(&out, &c.tau(&q, &qd, &qdd)));
    // g(q): the reference at rest.
    let zero = vec![0.0; n];
    model.gravity(&q, &mut out);
    let g = c.tau(&q, &zero, &zero);
    worst = worst.max(diff(&out, &g));
    // Friction: the reference's torque at q̇ less its torque at rest with the same q̈ = 0,
    // minus c (which the model gives separately).
    model.joint_friction(&qd, &mut out);
    let mut cc = vec![0.0; n];
    model.coriolis(&q, &qd, &mut cc);
    let moving = c.tau(&q, &qd, &zero);
    let f_ref: Vec<f64> = (0..n).map(|i| moving[i] - g[i] - cc[i]).collect();
    worst = worst.max(diff(&out, &f_ref));
    // H + diag(I_a), column by column.
    let mut h = vec![0.0; n * n];
    model.inertia(&q, &mut h);
    for j in 0..n {
        let mut e = vec![0.0; n];
        e[j] = 1.0;
        let col = c.tau(&q, &zero, &e);
        let col: Vec<f64> = (0..n).map(|i| col[i] - g[i]).collect();
        let hj: Vec<f64> = (0..n).map(|i| h[i * n + j]).collect();
        worst = worst.max(diff(&hj, &col));
    }
    // Forward dynamics: the reference's torque at the model's q̈ reproduces τ.
    let tau = c.tau(&q, &qd, &qdd);
    let mut acc = vec![0.0; n];
    model.forward_dynamics(&q, &qd, &tau, &mut acc);
    worst = worst.max(diff(&c.tau(&q, &qd, &acc), &tau));
    // The plant with EBT is the same chain when the water adds nothing (the random chains'
    // added-mass moments are zero); a geometry's own water is checked against the loaded
    // loop model instead.
    let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    model.hydro(&mut l, &mut o, &mut e);
    if l.iter().chain(&o).chain(&e).all(|x| *x == 0.0) {
        model.forward_dynamics_hydro(&q, &qd, &tau, &mut acc);
        worst = worst.max(diff(&c.tau(&q, &qd, &acc), &tau));
    }
    worst / s
}

fn tolerance(n: usize) -> f64 {
    1e-11 * (n * n) as f64
}

#[test]
fn the_loop_model_with_loads_matches_newton_euler_at_1_to_16_links() {
    let mut rng = Lcg(26);
    for n in 1..=16 {
        for _ in 0..6 {
            let c = case(&mut rng, n, true);
            let model = Loaded::new(AnyChain::new(&c.params()).unwrap(), c.loads()).unwrap();
            let w = worst(&model, &c, &mut rng);
            assert!(w < tolerance(n), "{n} links: relative difference {w:e}");
        }
    }
}

#[test]
fn the_precompiled_modules_with_loads_match_newton_euler_at_1_to_8_links() {
    let mut rng = Lcg(27);
    for n in 1..=8 {
        for _ in 0..6 {
            let c = case(&mut rng, n, false);
            let p = c.params();
            let rigid = Precompiled::runtime(p.links(), p.moments(), p.speed()).unwrap();
            let model = Loaded::new(rigid, c.loads()).unwrap();
            let w = worst(&model, &c, &mut rng);
            assert!(w < tolerance(n), "{n} links: relative difference {w:e}");
        }
        // Off the line they refuse rather than drop the lateral offset.
        let c = case(&mut rng, n, true);
        let p = c.params();
        assert!(matches!(
            Precompiled::runtime(p.links(), p.moments(), p.speed()),
            Err(PrecompiledError::OffLine(_))
        ));
    }
}

#[test]
fn the_symbolic_reference_with_loads_matches_newton_euler_at_1_to_4_links() {
    let mut rng = Lcg(28);
    for n in 1..=4 {
        let c = case(&mut rng, n, false);
        let model = Loaded::new(SymbolicChain::new(&c.params()).unwrap(), c.loads()).unwrap();
        let w = worst(&model, &c, &mut rng);
        assert!(w < tolerance(n), "{n} links: relative difference {w:e}");
    }
}

/// The twins: each term dropped from the model (kept in the reference) is detected.
#[test]
fn each_dropped_term_is_detected() {
    let mut rng = Lcg(29);
    let n = 5;
    let c = case(&mut rng, n, true);
    type Drop = fn(&mut Loads, &mut Vec<Link>);
    let drops: [(&str, Drop); 6] = [
        ("lateral centroid", |_, links| {
            for l in links.iter_mut() {
                l.lateral_centroid = 0.0;
            }
        }),
        ("gravity", |loads, _| loads.gravity = [0.0; 2]),
        ("buoyancy", |loads, _| {
            for t in &mut loads.terms {
                t.displaced_volume = 0.0;
            }
        }),
        ("damping", |loads, _| {
            for t in &mut loads.terms {
                t.damping = 0.0;
            }
        }),
        ("Coulomb friction", |loads, _| {
            for t in &mut loads.terms {
                t.friction = 0.0;
            }
        }),
        ("armature", |loads, _| {
            for t in &mut loads.terms {
                t.armature = 0.0;
            }
        }),
    ];
    for (name, drop) in drops {
        let mut loads = c.loads();
        let mut links = c.links();
        drop(&mut loads, &mut links);
        loads.links = links.clone();
        let p = Parameters::try_new(links, vec![Moments::default(); n], 0.0).unwrap();
        let model = Loaded::new(AnyChain::new(&p).unwrap(), loads).unwrap();
        let w = worst(&model, &c, &mut Lcg(30));
        assert!(
            w > 1e3 * tolerance(n),
            "{name} dropped: relative difference only {w:e}"
        );
    }
    // And the full model passes the same state.
    let model = Loaded::new(AnyChain::new(&c.params()).unwrap(), c.loads()).unwrap();
    assert!(worst(&model, &c, &mut Lcg(30)) < tolerance(n));
}

// The emitted modules with their loads folded in (docs/generator.md §18), from geometry
// files: gravity along the hanging chain with damping (the double pendulum), gravity
// across it with buoyancy, damping and Coulomb friction (the underwater arm), and a
// pitched base with buoyancy off the links' lines and armature (the pitched arm).
planar_chain::planar_chain! {
    name = double_pendulum, geometry = "../examples/double_pendulum/double_pendulum.toml",
    params = baked, general = [derivatives]
}
planar_chain::planar_chain! {
    name = underwater_arm, geometry = "../examples/underwater_arm/underwater_arm.toml",
    params = baked, general = [derivatives]
}
planar_chain::planar_chain! {
    name = pitched_arm, geometry = "tests/geometry/pitched_arm.toml",
    params = baked, general = [derivatives]
}

/// The emitted modules beside the geometry each was baked from.
fn emitted() -> [(&'static str, &'static dyn Dynamics, geometry::Vehicle); 3] {
    let load = |path: &str| geometry::Vehicle::from_path(std::path::Path::new(path)).unwrap();
    [
        (
            "double pendulum",
            &double_pendulum::Model,
            load("../examples/double_pendulum/double_pendulum.toml"),
        ),
        (
            "underwater arm",
            &underwater_arm::Model,
            load("../examples/underwater_arm/underwater_arm.toml"),
        ),
        (
            "pitched arm",
            &pitched_arm::Model,
            load("tests/geometry/pitched_arm.toml"),
        ),
    ]
}

/// The reference's chain for `v`: its links, terms, gravity and water.
fn case_of(v: &geometry::Vehicle) -> Case {
    let reference = v
        .links
        .iter()
        .zip(&v.environment.links)
        .map(|(l, t)| LoadedLink {
            mass: l.mass,
            inertia: l.inertia,
            length: l.length,
            centroid: [l.centroid, l.lateral_centroid],
            damping: t.damping,
            friction: t.friction,
            armature: t.armature,
            volume: t.displaced_volume,
            buoyancy: t.buoyancy_centroid,
        })
        .collect();
    Case {
        reference,
        gravity: v.environment.gravity,
        rho: v.rho,
    }
}

#[test]
fn the_emitted_modules_with_loads_match_newton_euler() {
    let mut rng = Lcg(31);
    for (name, model, v) in emitted() {
        let c = case_of(&v);
        assert_eq!(c.reference.len(), v.links.len());
        let n = v.links.len();
        for _ in 0..50 {
            let w = worst(model, &c, &mut rng);
            assert!(w < tolerance(n), "{name}: relative difference {w:e}");
        }
    }
}

/// The twins: the reference with one of the geometry's loads dropped tells the emitted
/// module apart, so each load is in the emitted code (and the check above would see it
/// missing).
#[test]
fn each_emitted_load_is_detected() {
    type Drop = fn(&mut Case);
    let drops: [(&str, Drop); 5] = [
        ("gravity", |c| c.gravity = [0.0; 2]),
        ("armature", |c| {
            for l in &mut c.reference {
                l.armature = 0.0;
            }
        }),
        ("buoyancy", |c| {
            for l in &mut c.reference {
                l.volume = 0.0;
            }
        }),
        ("damping", |c| {
            for l in &mut c.reference {
                l.damping = 0.0;
            }
        }),
        ("Coulomb friction", |c| {
            for l in &mut c.reference {
                l.friction = 0.0;
            }
        }),
    ];
    let (mut seen, mut rng) = (0, Lcg(32));
    for (name, model, v) in emitted() {
        let full = case_of(&v);
        for (term, drop) in drops {
            let mut c = full.clone();
            drop(&mut c);
            if c.reference == full.reference && c.gravity == full.gravity {
                continue; // this geometry has no such load
            }
            let w = worst(model, &c, &mut rng);
            assert!(
                w > 1e3 * tolerance(v.links.len()),
                "{name} against the reference without {term}: only {w:e}"
            );
            seen += 1;
        }
    }
    // Gravity in all three, armature in one, buoyancy in two, damping in three, friction in
    // two.
    assert_eq!(seen, 11);
}

/// The largest difference between two slices relative to `scale`.
fn relative(a: &[f64], b: &[f64], scale: f64) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs() / scale)
        .fold(0.0, f64::max)
}

/// The emitted load functions, model F and the hydrodynamic plant equal the loop model
/// wrapped in the same loads (`models::Loaded`, which shares the derivation but none of the
/// emitted code), to rounding.
#[test]
fn the_emitted_loads_agree_with_the_loaded_loop_model() {
    let mut rng = Lcg(33);
    for (name, model, v) in emitted() {
        let n = v.links.len();
        let reference = Loaded::new(
            AnyChain::new(&Parameters::from_vehicle(&v)).unwrap(),
            Loads::from_vehicle(&v),
        )
        .unwrap();
        let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * n]);
        let two = |m: &dyn Dynamics, a: &mut Vec<f64>, b: &mut Vec<f64>| {
            a.resize(4 * n * n, 0.0);
            b.resize(2 * n * n, 0.0);
            m.state_space(a, b);
        };
        let (mut ra, mut rb) = (Vec::new(), Vec::new());
        two(model, &mut a, &mut b);
        two(&reference, &mut ra, &mut rb);
        let scale = ra.iter().chain(&rb).fold(1.0_f64, |m, x| m.max(x.abs()));
        assert!(relative(&a, &ra, scale) < 1e-12, "{name}: A");
        assert!(relative(&b, &rb, scale) < 1e-12, "{name}: B");
        let mut d = vec![0.0; n];
        let mut rd = vec![0.0; n];
        model.joint_damping(&mut d);
        reference.joint_damping(&mut rd);
        assert_eq!(d, rd, "{name}: damping");
        for _ in 0..30 {
            let q: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
            let x: Vec<f64> = (0..n).map(|_| rng.range(-3.0, 3.0)).collect();
            let s = case_of(&v).scale(&qd, &x);
            let mut out = vec![0.0; n];
            let mut expected = vec![0.0; n];
            type Evaluate = fn(&dyn Dynamics, &[f64], &[f64], &[f64], &mut [f64]);
            let pairs: [(&str, Evaluate); 5] = [
                ("gravity", |m, q, _, _, o| m.gravity(q, o)),
                ("friction", |m, _, qd, _, o| m.joint_friction(qd, o)),
                ("model D", |m, q, qd, x, o| {
                    m.inverse_dynamics_hydro(q, qd, x, o)
                }),
                ("model D forward", |m, q, qd, x, o| {
                    m.forward_dynamics_hydro(q, qd, x, o)
                }),
                ("model F", |m, q, qd, x, o| {
                    m.forward_dynamics_linear(q, qd, x, o)
                }),
            ];
            for (what, f) in pairs {
                f(model, &q, &qd, &x, &mut out);
                f(&reference, &q, &qd, &x, &mut expected);
                let scale = if what.ends_with("forward") || what == "model F" {
                    expected.iter().fold(1.0_f64, |m, v| m.max(v.abs()))
                } else {
                    s
                };
                assert!(
                    relative(&out, &expected, scale) < 1e-11,
                    "{name}: {what} {out:?} vs {expected:?}"
                );
            }
            let (mut k, mut rk) = (vec![0.0; n * n], vec![0.0; n * n]);
            model.gravity_stiffness(&q, &mut k);
            reference.gravity_stiffness(&q, &mut rk);
            assert!(relative(&k, &rk, s) < 1e-12, "{name}: ∂g/∂q");
        }
    }
}

/// The emitted derivatives with loads against central differences of the emitted
/// functions themselves (held to Newton–Euler above): ∂τ/∂q, ∂τ/∂q̇ of the inverse
/// dynamics away from q̇_i = 0 (where the exact Coulomb law has no slope), and ∂q̈/∂q,
/// ∂q̈/∂q̇, ∂q̈/∂τ of the forward dynamics with the smooth law, both plain and with EBT.
/// Central differences with step h err by O(h²) (truncation) plus O(ε/h) (rounding); at
/// h = 1e-6 both are below 1e-7 of the entries' scale here.
#[test]
fn the_emitted_derivatives_with_loads_are_the_slopes_of_the_functions() {
    let mut rng = Lcg(34);
    let h = 1e-6;
    for (name, model, v) in emitted() {
        let n = v.links.len();
        for _ in 0..10 {
            let q: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
            // |q̇| ≥ 0.5 rad/s: the smooth sign is flat there to double precision, and the
            // exact one has a slope.
            let qd: Vec<f64> = (0..n)
                .map(|_| {
                    let x = rng.range(0.5, 2.0);
                    if rng.next() < 0.5 { -x } else { x }
                })
                .collect();
            let x: Vec<f64> = (0..n).map(|_| rng.range(-3.0, 3.0)).collect();
            for hydro in [false, true] {
                let inverse = |q: &[f64], qd: &[f64], out: &mut [f64]| {
                    if hydro {
                        model.inverse_dynamics_hydro(q, qd, &x, out);
                    } else {
                        model.inverse_dynamics(q, qd, &x, out);
                    }
                };
                let forward = |q: &[f64], qd: &[f64], tau: &[f64], out: &mut [f64]| {
                    if hydro {
                        model.forward_dynamics_hydro(q, qd, tau, out);
                    } else {
                        model.forward_dynamics(q, qd, tau, out);
                    }
                };
                let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
                if hydro {
                    model.inverse_dynamics_hydro_derivatives(&q, &qd, &x, &mut dq, &mut dqd);
                } else {
                    model.inverse_dynamics_derivatives(&q, &qd, &x, &mut dq, &mut dqd);
                }
                let mut acc = vec![0.0; n];
                let (mut fq, mut fqd, mut ft) =
                    (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
                let args = [q.as_slice(), qd.as_slice(), x.as_slice()];
                if hydro {
                    model.forward_dynamics_hydro_derivatives(
                        args[0], args[1], args[2], &mut acc, &mut fq, &mut fqd, &mut ft,
                    );
                } else {
                    model.forward_dynamics_derivatives(
                        args[0], args[1], args[2], &mut acc, &mut fq, &mut fqd, &mut ft,
                    );
                }
                // Column j of each by central differences in argument `which`.
                let check = |which: usize, analytic: &[f64], forward_fn: bool, what: &str| {
                    let mut column = vec![0.0; n * n];
                    for j in 0..n {
                        let (mut plus, mut minus) =
                            (args.map(<[f64]>::to_vec), args.map(<[f64]>::to_vec));
                        plus[which][j] += h;
                        minus[which][j] -= h;
                        let (mut p, mut m) = (vec![0.0; n], vec![0.0; n]);
                        if forward_fn {
                            forward(&plus[0], &plus[1], &plus[2], &mut p);
                            forward(&minus[0], &minus[1], &minus[2], &mut m);
                        } else {
                            inverse(&plus[0], &plus[1], &mut p);
                            inverse(&minus[0], &minus[1], &mut m);
                        }
                        for i in 0..n {
                            column[i * n + j] = (p[i] - m[i]) / (2.0 * h);
                        }
                    }
                    let scale = column.iter().fold(1.0_f64, |m, v| m.max(v.abs()));
                    let r = relative(analytic, &column, scale);
                    assert!(r < 1e-6, "{name} (EBT {hydro}): {what} off by {r:e}");
                };
                check(0, &dq, false, "∂τ/∂q");
                check(1, &dqd, false, "∂τ/∂q̇");
                check(0, &fq, true, "∂q̈/∂q");
                check(1, &fqd, true, "∂q̈/∂q̇");
                check(2, &ft, true, "∂q̈/∂τ");
            }
        }
    }
}

/// The eight-state variants of a module with loads are lane for lane its scalar results,
/// bit for bit: the forward dynamics (smooth friction lane by lane), with EBT, and both
/// derivatives (the underwater arm: gravity, buoyancy, damping and Coulomb friction).
#[test]
fn the_emitted_x8_lanes_with_loads_are_the_scalar_results() {
    use underwater_arm as arm;
    const N: usize = arm::LINKS;
    let mut rng = Lcg(35);
    let mut lanes = || {
        let mut x = [[0.0; 8]; N];
        for row in &mut x {
            for v in row.iter_mut() {
                *v = rng.range(-2.0, 2.0);
            }
        }
        x
    };
    let (q, qd, x) = (lanes(), lanes(), lanes());
    let lane = |a: &[[f64; 8]; N], k: usize| -> [f64; N] { std::array::from_fn(|i| a[i][k]) };
    let bits = |v: f64| v.to_bits();
    let fd = arm::forward_dynamics_x8(&q, &qd, &x);
    let fdh = arm::forward_dynamics_hydro_x8(&q, &qd, &x);
    let (fq, fqd, fqdd, ft) = arm::forward_dynamics_derivatives_x8(&q, &qd, &x);
    let (iq, iqd) = arm::inverse_dynamics_derivatives_x8(&q, &qd, &x);
    for k in 0..8 {
        let (qk, qdk, xk) = (lane(&q, k), lane(&qd, k), lane(&x, k));
        assert_eq!(
            lane(&fd, k).map(bits),
            arm::forward_dynamics(&qk, &qdk, &xk).map(bits)
        );
        assert_eq!(
            lane(&fdh, k).map(bits),
            arm::forward_dynamics_hydro(&qk, &qdk, &xk).map(bits)
        );
        let (sq, sdq, sdqd, sdt) = arm::forward_dynamics_derivatives(&qk, &qdk, &xk);
        let (siq, siqd) = arm::inverse_dynamics_derivatives(&qk, &qdk, &xk);
        assert_eq!(lane(&fq, k).map(bits), sq.map(bits));
        for i in 0..N {
            for j in 0..N {
                let pairs = [
                    (fqd[i][j][k], sdq[i][j]),
                    (fqdd[i][j][k], sdqd[i][j]),
                    (ft[i][j][k], sdt[i][j]),
                    (iq[i][j][k], siq[i][j]),
                    (iqd[i][j][k], siqd[i][j]),
                ];
                for (a, b) in pairs {
                    assert_eq!(a.to_bits(), b.to_bits(), "lane {k}, ({i}, {j})");
                }
            }
        }
    }
}
