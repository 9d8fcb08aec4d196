//! Joint torques of the thesis's model blocks along the desired trajectory (docs/model.md
//! §4–§6, thesis Figs. 2-15 to 2-18), N·m:
//!
//! | key | model |
//! |---|---|
//! | `A` | full rigid-body model `H(q) q̈ + c(q, q̇)` (generated inverse dynamics) |
//! | `B` | linearized rigid-body model `H(0) q̈` |
//! | `Coriolis` | the Coriolis/centrifugal part `c(q, q̇)` of `A` alone |
//! | `C` | continuous Lighthill EBT along the prescribed spine ([`swim::lighthill`]) |
//! | `D` | discrete EBT, linear in the state: `Λ q̈ + Ω q̇ + E q` |
//! | `E` | full nonlinear model `A + C` |
//! | `F` | linear model `M q̈ + Ω q̇ + E q`, `M = Λ + H(0)` |
//!
//! Rigid-body and discrete-EBT terms come from the vehicle's generated dynamics
//! ([`crate::vehicle::model`]).

use crate::StudyError;
use swim::gait::JointTrajectory;
use swim::lighthill::ContinuousEbt;

/// The models compared: key, formula for the terminal, formula for the figures (the bundled
/// font draws combining dots badly, so figures write time derivatives with primes).
pub const MODELS: [(&str, &str, &str); 7] = [
    ("A", "H(q)q̈ + c(q,q̇)", "H(q)q″ + c(q,q′)"),
    ("B", "H(0)q̈", "H(0)q″"),
    ("Coriolis", "c(q,q̇)", "c(q,q′)"),
    ("C", "continuous EBT", "continuous EBT along the spine"),
    ("D", "Λq̈ + Ωq̇ + Eq", "Λq″ + Ωq′ + Eq"),
    ("E", "A + C", "A + C"),
    ("F", "Mq̈ + Ωq̇ + Eq", "Mq″ + Ωq′ + Eq,  M = Λ + H(0)"),
];
/// Index of model A in [`MODELS`].
pub const A: usize = 0;
/// Index of model B.
pub const B: usize = 1;
/// Index of the Coriolis part of A.
pub const CORIOLIS: usize = 2;
/// Index of model C.
pub const C: usize = 3;
/// Index of model D.
pub const D: usize = 4;
/// Index of model E.
pub const E: usize = 5;
/// Index of model F.
pub const F: usize = 6;

/// The pairs whose RMS difference is reported, as indices into [`MODELS`].
pub const PAIRS: [(usize, usize); 3] = [(A, B), (C, D), (E, F)];

/// Row-major `m` (n×n) times `x`, added into `out`.
fn add_product(m: &[f64], x: &[f64], out: &mut [f64]) {
    let n = x.len();
    for (i, o) in out.iter_mut().enumerate() {
        *o += m[i * n..(i + 1) * n]
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum::<f64>();
    }
}

/// Torque histories of every model of [`MODELS`] along the desired trajectory.
pub struct Histories {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// `torque[model][joint][sample]`, N·m.
    pub torque: Vec<Vec<Vec<f64>>>,
}

impl Histories {
    /// Per joint, the peak `|τ_j|` of `model` over the samples, N·m.
    pub fn peak(&self, model: usize) -> Vec<f64> {
        self.torque[model]
            .iter()
            .map(|s| s.iter().fold(0.0, |m: f64, v| m.max(v.abs())))
            .collect()
    }

    /// Per joint, the RMS over the samples of model `a`'s torque minus model `b`'s, N·m.
    pub fn rms_difference(&self, a: usize, b: usize) -> Vec<f64> {
        self.torque[a]
            .iter()
            .zip(&self.torque[b])
            .map(|(x, y)| {
                let sum: f64 = x.iter().zip(y).map(|(x, y)| (x - y) * (x - y)).sum();
                (sum / x.len() as f64).sqrt()
            })
            .collect()
    }
}

/// Evaluates every model of [`MODELS`] along the desired trajectory at `times` (s).
pub fn evaluate(
    model: &dyn dynamics::Dynamics,
    trajectory: &JointTrajectory,
    ebt: &ContinuousEbt<swim::lighthill::PrescribedBody>,
    times: &[f64],
) -> Result<Histories, StudyError> {
    let n = trajectory.joints();
    let mut h0 = vec![0.0; n * n];
    model.inertia(&vec![0.0; n], &mut h0);
    let (mut lambda, mut omega, mut stiffness) =
        (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    model.hydro(&mut lambda, &mut omega, &mut stiffness);
    let mut mass = vec![0.0; n * n];
    model.mass_linear(&mut mass);

    let mut torque = vec![vec![Vec::with_capacity(times.len()); n]; MODELS.len()];
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut tau = vec![vec![0.0; n]; MODELS.len()];
    for &t in times {
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd)?;
        for row in &mut tau {
            row.fill(0.0);
        }
        model.inverse_dynamics(&q, &qd, &qdd, &mut tau[A]);
        add_product(&h0, &qdd, &mut tau[B]);
        model.coriolis(&q, &qd, &mut tau[CORIOLIS]);
        ebt.torques_into(t, &mut tau[C])?;
        for (m, x) in [(&lambda, &qdd), (&omega, &qd), (&stiffness, &q)] {
            add_product(m, x, &mut tau[D]);
        }
        let (blocks, combined) = tau.split_at_mut(E);
        for ((e, a), c) in combined[0].iter_mut().zip(&blocks[A]).zip(&blocks[C]) {
            *e = a + c;
        }
        for (m, x) in [(&mass, &qdd), (&omega, &qd), (&stiffness, &q)] {
            add_product(m, x, &mut tau[F]);
        }
        for (histories, values) in torque.iter_mut().zip(&tau) {
            for (series, v) in histories.iter_mut().zip(values) {
                series.push(*v);
            }
        }
    }
    if let Some((m, j)) = torque.iter().enumerate().find_map(|(m, h)| {
        h.iter()
            .position(|s| s.iter().any(|v| !v.is_finite()))
            .map(|j| (m, j))
    }) {
        return Err(StudyError::NonFiniteTorque {
            model: MODELS[m].0,
            joint: j + 1,
        });
    }
    Ok(Histories {
        t: times.to_vec(),
        torque,
    })
}
