//! `fishdyn eval`: numeric dynamics at one state, as one JSON object in SI units.
//!
//! Keys (a public contract): `H` (N×N, kg·m²), `c` (N, N·m), `C` (N×N, kg·m²/s),
//! `tau` (N, N·m, only with `--qdd`), `Lambda`, `Omega`, `E` (the discrete EBT
//! matrices), `M` = Λ + H(0), `A` (2N×2N) and `B` (2N×N) of the linear model F at the
//! gait speed, `U` (m/s), `rho` (kg/m³), `depth` (`{"x": […], "s": […]}`, m, x aft of
//! joint 1 along the straight tail) and `moments` (per link `[∫m_a dx, ∫x m_a dx,
//! ∫x² m_a dx, m_a(0), m_a(l)]`, x local to the link).

use crate::error::CliError;
use crate::vehicle;
use nalgebra::DMatrix;
use serde_json::json;
use std::path::PathBuf;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::lagrange::Dynamics;
use symbolic::{Matrix, Series};

/// Arguments of `fishdyn eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Geometry file (TOML); default: the embedded VCUUV.
    #[arg(long)]
    pub geometry: Option<PathBuf>,
    /// Joint angles q1,q2,… (rad), relative.
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        required = true,
        num_args = 1
    )]
    pub q: Vec<f64>,
    /// Joint rates (rad/s); default zero.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, num_args = 1)]
    pub qd: Option<Vec<f64>>,
    /// Joint accelerations (rad/s²); when given, `tau` = H q̈ + c is printed.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, num_args = 1)]
    pub qdd: Option<Vec<f64>>,
}

fn check(flag: &'static str, v: &[f64], n: usize) -> Result<(), CliError> {
    if v.len() != n {
        return Err(CliError::Argument {
            flag,
            problem: format!(
                "expected {n} comma-separated values (one per joint), got {}",
                v.len()
            ),
        });
    }
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(CliError::Argument {
            flag,
            problem: format!("values must be finite numbers, got {x}"),
        });
    }
    Ok(())
}

/// The continuous-time linear model F (MODEL.md §6): x = [q; q̇],
/// A = [[0, I], [−M⁻¹E, −M⁻¹Ω]], B = [0; M⁻¹], with M = Λ + H(0) factored by Cholesky.
pub fn state_space(
    m: &DMatrix<f64>,
    omega: &DMatrix<f64>,
    e: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), CliError> {
    let n = m.nrows();
    let chol = m.clone().cholesky().ok_or_else(|| {
        CliError::Numeric("the linear mass matrix M = Λ + H(0) is not positive definite".into())
    })?;
    let minv_e = chol.solve(e);
    let minv_o = chol.solve(omega);
    let minv = chol.inverse();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut b = DMatrix::zeros(2 * n, n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -minv_e[(i, j)];
            a[(n + i, n + j)] = -minv_o[(i, j)];
            b[(n + i, j)] = minv[(i, j)];
        }
    }
    Ok((a, b))
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

/// The numbers `eval` prints, row-major matrices.
struct Numbers {
    h: DMatrix<f64>,
    c: Vec<f64>,
    cmat: DMatrix<f64>,
    tau: Vec<f64>,
    lambda: DMatrix<f64>,
    omega: DMatrix<f64>,
    e: DMatrix<f64>,
    m: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
}

/// Evaluates through the generated code (the fast, verified path).
fn generated_numbers(model: &generated::Model, q: &[f64], qd: &[f64], qdd: &[f64]) -> Numbers {
    let n = q.len();
    let mat = |r: usize, c: usize, f: &dyn Fn(&mut [f64])| {
        let mut buf = vec![0.0; r * c];
        f(&mut buf);
        DMatrix::from_row_slice(r, c, &buf)
    };
    let vec = |f: &dyn Fn(&mut [f64])| {
        let mut buf = vec![0.0; n];
        f(&mut buf);
        buf
    };
    let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    model.hydro(&mut l, &mut o, &mut e);
    let (mut a, mut b) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * n]);
    model.state_space(&mut a, &mut b);
    Numbers {
        h: mat(n, n, &|out| model.inertia(q, out)),
        c: vec(&|out| model.coriolis(q, qd, out)),
        cmat: mat(n, n, &|out| model.coriolis_matrix(q, qd, out)),
        tau: vec(&|out| model.inverse_dynamics(q, qd, qdd, out)),
        lambda: DMatrix::from_row_slice(n, n, &l),
        omega: DMatrix::from_row_slice(n, n, &o),
        e: DMatrix::from_row_slice(n, n, &e),
        m: mat(n, n, &|out| model.mass_linear(out)),
        a: DMatrix::from_row_slice(2 * n, 2 * n, &a),
        b: DMatrix::from_row_slice(2 * n, n, &b),
    }
}

/// Evaluates the symbolic series directly: the fallback for chains longer than the
/// precompiled modules.
fn symbolic_numbers(
    v: &geometry::Vehicle,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Numbers, CliError> {
    let n = q.len();
    let chain = Chain::new(n)?;
    let dynamics = Dynamics::derive(&chain);
    let hydro = Hydrodynamics::derive(&chain);
    let mut values = vehicle::bindings(v, &chain);
    for j in 0..n {
        values.insert(chain.rate[j], qd[j]);
        values.insert(chain.accel[j], qdd[j]);
    }
    let value = |s| values.get(&s).copied().unwrap_or(0.0);
    let num =
        |m: &Matrix<Series>| DMatrix::from_fn(m.rows(), m.cols(), |i, j| m[(i, j)].eval(q, &value));
    let lambda = num(&hydro.lambda);
    let omega = num(&hydro.omega);
    let e = num(&hydro.stiffness);
    let h0 = DMatrix::from_fn(n, n, |i, j| {
        dynamics.inertia[(i, j)].at_zero_angles().eval(&[], &value)
    });
    let m = &lambda + &h0;
    let (a, b) = state_space(&m, &omega, &e)?;
    Ok(Numbers {
        h: num(&dynamics.inertia),
        c: dynamics
            .coriolis
            .iter()
            .map(|x| x.eval(q, &value))
            .collect(),
        cmat: num(&dynamics.coriolis_matrix),
        tau: dynamics.torque.iter().map(|t| t.eval(q, &value)).collect(),
        lambda,
        omega,
        e,
        m,
        a,
        b,
    })
}

/// Runs `fishdyn eval`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = vehicle::load(args.geometry.as_deref())?;
    let n = v.links.len();
    check("--q", &args.q, n)?;
    let qd = args.qd.clone().unwrap_or_else(|| vec![0.0; n]);
    check("--qd", &qd, n)?;
    let qdd = args.qdd.clone().unwrap_or_else(|| vec![0.0; n]);
    check("--qdd", &qdd, n)?;
    let q = &args.q;
    let x = if n <= generated::MAX_RUNTIME_LINKS {
        let model = vehicle::model(&v, args.geometry.is_none())?;
        generated_numbers(&model, q, &qd, &qdd)
    } else {
        eprintln!(
            "fishdyn: note: no precompiled dynamics for {n} links; evaluating the symbolic expressions instead (slower)"
        );
        symbolic_numbers(&v, q, &qd, &qdd)?
    };
    let mut out = json!({
        "H": rows(&x.h),
        "c": x.c,
        "C": rows(&x.cmat),
        "Lambda": rows(&x.lambda),
        "Omega": rows(&x.omega),
        "E": rows(&x.e),
        "M": rows(&x.m),
        "A": rows(&x.a),
        "B": rows(&x.b),
        "U": v.gait.speed,
        "rho": v.rho,
        "depth": {"x": v.depth.x, "s": v.depth.s},
        "moments": vehicle::moments(&v),
    });
    if args.qdd.is_some() {
        out["tau"] = json!(x.tau);
    }
    super::print(&format!(
        "{}\n",
        serde_json::to_string(&out).expect("finite numbers serialize")
    ))
}
