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
    model.forward_dynamics_hydro(&q, &qd, &tau, &mut acc);
    worst = worst.max(diff(&c.tau(&q, &qd, &acc), &tau));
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
