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
//! ([`crate::vehicle::model`]). `fishdyn compare` prints them; section 3 of the report shows them.

use crate::error::CliError;
use crate::output::{joint_columns, output_dir, write_csv};
use figures::{Figure, Panel, Series};
use std::path::{Path, PathBuf};
use swim::gait::JointTrajectory;
use swim::lighthill::ContinuousEbt;

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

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

    fn panel(&self, model: usize) -> Panel {
        let (key, _, formula) = MODELS[model];
        let title = if key == "Coriolis" {
            format!("Coriolis/centrifugal part {formula} of model A")
        } else {
            format!("model {key}: {formula}")
        };
        let mut panel = Panel::new("joint torque, τ (N·m)").titled(title);
        for (j, ys) in self.torque[model].iter().enumerate() {
            panel.push(Series::new(format!("τ{}", j + 1), self.t.clone(), ys.clone()).joint(j + 1));
        }
        panel
    }
}

/// Evaluates every model of [`MODELS`] along the desired trajectory at `times` (s).
pub fn evaluate(
    model: &dyn dynamics::Dynamics,
    trajectory: &JointTrajectory,
    ebt: &ContinuousEbt<swim::lighthill::PrescribedBody>,
    times: &[f64],
) -> Result<Histories, CliError> {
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
        return Err(CliError::Numeric(format!(
            "model {} gave a non-finite torque at joint {}",
            MODELS[m].0,
            j + 1
        )));
    }
    Ok(Histories {
        t: times.to_vec(),
        torque,
    })
}

/// Writes `compare.csv` (`t_s`, then `{key}_tau{j}_N_m` for every model and joint) and the
/// figures `fig2-15_A_vs_B.png`, `fig2-16_coriolis.png`, `fig2-17_C_vs_D.png` and
/// `fig2-18_E_vs_F.png` into `dir` (created if missing); `name` is the vehicle's and `span`
/// describes the run ("2 cycles at 1 Hz") for the titles. Returns the paths written.
pub fn write_outputs(
    dir: &Path,
    histories: &Histories,
    name: &str,
    span: &str,
) -> Result<Vec<PathBuf>, CliError> {
    output_dir(dir)?;
    let n = histories.torque[A].len();
    let mut header = vec!["t_s".to_owned()];
    for (key, _, _) in MODELS {
        header.extend(joint_columns(&format!("{key}_tau"), "_N_m", n));
    }
    let rows: Vec<Vec<f64>> = (0..histories.t.len())
        .map(|k| {
            std::iter::once(histories.t[k])
                .chain(histories.torque.iter().flatten().map(|s| s[k]))
                .collect()
        })
        .collect();
    let csv_path = dir.join("compare.csv");
    write_csv(&csv_path, &header, &rows)?;

    let figures = [
        (
            "fig2-15_A_vs_B.png",
            format!(
                "Fig. 2-15: {} rigid-body torques, nonlinear A vs linearized B, {span}",
                name
            ),
            vec![A, B],
        ),
        (
            "fig2-16_coriolis.png",
            format!(
                "Fig. 2-16: {} Coriolis/centrifugal torques alone, {span}",
                name
            ),
            vec![CORIOLIS],
        ),
        (
            "fig2-17_C_vs_D.png",
            format!(
                "Fig. 2-17: {} hydrodynamic torques, continuous C vs discrete D, {span}",
                name
            ),
            vec![C, D],
        ),
        (
            "fig2-18_E_vs_F.png",
            format!(
                "Fig. 2-18: {} total torques, nonlinear E vs linear F, {span}",
                name
            ),
            vec![E, F],
        ),
    ];
    let mut files = vec![csv_path];
    for (file, title, models) in figures {
        let mut figure = Figure::new(title, "time, t (s)");
        for m in models {
            figure.push(histories.panel(m));
        }
        let path = dir.join(file);
        figure.save_png(
            &path,
            FIGURE_SIZE.0,
            crate::output::figure_height(&figure, FIGURE_SIZE.1),
        )?;
        files.push(path);
    }

    Ok(files)
}
