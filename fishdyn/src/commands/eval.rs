//! `fishdyn eval`: numeric dynamics at one state, as one JSON object in SI units.
//!
//! Keys (a public contract): `H` (N×N, kg·m²), `c` (N, N·m), `C` (N×N, kg·m²/s),
//! `tau` (N, N·m, only with `--qdd`), `Lambda`, `Omega`, `E` (the discrete EBT
//! matrices), `M` = Λ + H(0), `A` (2N×2N) and `B` (2N×N) of the linear model F at the
//! gait speed, `U` (m/s), `rho` (kg/m³), `depth` (`{"x": […], "s": […]}`, m, x aft of
//! joint 1 along the straight tail) and `moments` (per link `[∫m_a dx, ∫x m_a dx,
//! ∫x² m_a dx, m_a(0), m_a(l)]`, x local to the link), and `evaluator` (which model
//! computed the numbers; `--evaluator` chooses). For identification: `Y` (N×P, the
//! regressor in the standard parameters at the state and gait speed, N·m per unit of
//! each parameter), `pi` (the geometry's P standard parameters, SI) and `pi_names`
//! (their symbols, docs/model.md §12.1), with Y·pi = the torque of model D.
//! `g` (N, N·m): the gravity and buoyancy torque g(q) = ∂V/∂q; `friction` (N, N·m): the
//! joint friction d q̇ + f sign(q̇) (sign(0) = 0); both zero without `[environment]` gravity
//! or joint terms (docs/model.md §13). `tau` = (H + diag(armature)) q̈ + c + g + friction,
//! and `H` includes the armature.
//!
//! Derivatives at the state (every matrix row-major as a list of rows: row i is output i,
//! column j is input j; SI). With `--qdd`: `dtau_dq` (N×N, ∂τ/∂q, N·m/rad) and `dtau_dqd`
//! (N×N, ∂τ/∂q̇, N·m·s/rad) of the rigid inverse dynamics τ = H q̈ + c (+ g + friction, as `tau`), and `dtau_dq_hydro`,
//! `dtau_dqd_hydro` of model D's τ_D = (H + Λ) q̈ + c + Ω q̇ + E q at the gait speed U. With
//! `--tau`: `qdd` (N, rad/s², the rigid forward dynamics H⁻¹(τ − c) (− g − friction, with the smooth
//! Coulomb law of docs/model.md §13)), `dqdd_dq` (N×N,
//! ∂q̈/∂q, 1/s²), `dqdd_dqd` (N×N, ∂q̈/∂q̇, 1/s) and `dqdd_dtau` (N×N, ∂q̈/∂τ = H⁻¹,
//! 1/(kg·m²)), and the same for model D, q̈ = (H + Λ)⁻¹(τ − c − Ω q̇ − E q), as `qdd_hydro`,
//! `dqdd_dq_hydro`, `dqdd_dqd_hydro`, `dqdd_dtau_hydro` (docs/model.md §15).

use dynamics::Dynamics;
use fishdyn::output::rows;
use fishdyn::vehicle;
use fishdyn::{CliError, GeometryArgs};
use nalgebra::DMatrix;
use serde_json::json;

/// Arguments of `fishdyn eval`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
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
    /// Joint accelerations (rad/s²); when given, `tau` = H q̈ + c + g + friction is printed.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, num_args = 1)]
    pub qdd: Option<Vec<f64>>,
    /// Joint torques τ1,τ2,… (N·m); when given, the forward dynamics `qdd` = H⁻¹(τ − c),
    /// its derivatives and those of model D are printed.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, num_args = 1)]
    pub tau: Option<Vec<f64>>,
    /// Which evaluator computes the numbers: the fastest available (generated code for the
    /// VCUUV and 1 to 8 links, the loop model beyond), the loop model, or the symbolic
    /// reference (the Poisson series evaluated term by term).
    #[arg(long, value_enum, default_value = "fastest")]
    pub evaluator: Evaluator,
}

/// The evaluators `fishdyn eval` offers.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Evaluator {
    /// Generated code where a module exists, else the loop model.
    Fastest,
    /// The loop model (any link count).
    Loop,
    /// The symbolic reference.
    Symbolic,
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

/// The numbers `eval` prints, row-major matrices.
struct Numbers {
    h: DMatrix<f64>,
    c: Vec<f64>,
    cmat: DMatrix<f64>,
    tau: Vec<f64>,
    g: Vec<f64>,
    friction: Vec<f64>,
    lambda: DMatrix<f64>,
    omega: DMatrix<f64>,
    e: DMatrix<f64>,
    m: DMatrix<f64>,
    a: DMatrix<f64>,
    b: DMatrix<f64>,
}

/// Evaluates every quantity through one model of the dynamics interface.
fn numbers(model: &dyn Dynamics, q: &[f64], qd: &[f64], qdd: &[f64]) -> Numbers {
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
        g: vec(&|out| model.gravity(q, out)),
        friction: vec(&|out| model.joint_friction(qd, out)),
        lambda: DMatrix::from_row_slice(n, n, &l),
        omega: DMatrix::from_row_slice(n, n, &o),
        e: DMatrix::from_row_slice(n, n, &e),
        m: mat(n, n, &|out| model.mass_linear(out)),
        a: DMatrix::from_row_slice(2 * n, 2 * n, &a),
        b: DMatrix::from_row_slice(2 * n, n, &b),
    }
}

/// The model `--evaluator` asks for.
fn model(v: &geometry::Vehicle, evaluator: Evaluator) -> Result<vehicle::Model, CliError> {
    let params = || models::Parameters::from_vehicle(v);
    let failed = |source: models::ModelError| CliError::Evaluator {
        vehicle: v.name.clone(),
        source,
    };
    let rigid: vehicle::Model = match evaluator {
        Evaluator::Fastest => return Ok(vehicle::model(v)?),
        Evaluator::Loop => Box::new(models::AnyChain::new(&params()).map_err(failed)?),
        Evaluator::Symbolic => Box::new(models::SymbolicChain::new(&params()).map_err(failed)?),
    };
    generated::with_loads(rigid, models::Loads::from_vehicle(v)).map_err(|source| {
        CliError::Study(study::StudyError::Model {
            vehicle: v.name.clone(),
            source,
        })
    })
}

/// Runs `fishdyn eval`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load()?;
    let n = v.links.len();
    check("--q", &args.q, n)?;
    let qd = args.qd.clone().unwrap_or_else(|| vec![0.0; n]);
    check("--qd", &qd, n)?;
    let qdd = args.qdd.clone().unwrap_or_else(|| vec![0.0; n]);
    check("--qdd", &qdd, n)?;
    if let Some(tau) = &args.tau {
        check("--tau", tau, n)?;
    }
    let model = model(&v, args.evaluator)?;
    let x = numbers(&*model, &args.q, &qd, &qdd);
    let mut out = json!({
        "H": rows(&x.h),
        "c": x.c,
        "g": x.g,
        "friction": x.friction,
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
        "moments": v.link_moments().iter().map(|m| m.to_array()).collect::<Vec<_>>(),
        "evaluator": model.evaluator(),
    });
    if args.qdd.is_some() {
        out["tau"] = json!(x.tau);
        let inverse = |hydro: bool| {
            let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
            if hydro {
                model.inverse_dynamics_hydro_derivatives(&args.q, &qd, &qdd, &mut dq, &mut dqd);
            } else {
                model.inverse_dynamics_derivatives(&args.q, &qd, &qdd, &mut dq, &mut dqd);
            }
            (dq, dqd)
        };
        for (hydro, suffix) in [(false, ""), (true, "_hydro")] {
            let (dq, dqd) = inverse(hydro);
            out[format!("dtau_dq{suffix}")] = json!(dq.chunks(n).collect::<Vec<_>>());
            out[format!("dtau_dqd{suffix}")] = json!(dqd.chunks(n).collect::<Vec<_>>());
        }
    }
    if let Some(tau) = &args.tau {
        for (hydro, suffix) in [(false, ""), (true, "_hydro")] {
            let mut acc = vec![0.0; n];
            let (mut dq, mut dqd, mut dtau) =
                (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
            if hydro {
                model.forward_dynamics_hydro_derivatives(
                    &args.q, &qd, tau, &mut acc, &mut dq, &mut dqd, &mut dtau,
                );
            } else {
                model.forward_dynamics_derivatives(
                    &args.q, &qd, tau, &mut acc, &mut dq, &mut dqd, &mut dtau,
                );
            }
            let all = acc.iter().chain(&dq).chain(&dqd).chain(&dtau);
            if let Some(x) = all.into_iter().find(|x| !x.is_finite()) {
                return Err(CliError::NonFiniteDynamics {
                    vehicle: v.name.clone(),
                    suffix: suffix.to_string(),
                    value: *x,
                });
            }
            out[format!("qdd{suffix}")] = json!(acc);
            out[format!("dqdd_dq{suffix}")] = json!(dq.chunks(n).collect::<Vec<_>>());
            out[format!("dqdd_dqd{suffix}")] = json!(dqd.chunks(n).collect::<Vec<_>>());
            out[format!("dqdd_dtau{suffix}")] = json!(dtau.chunks(n).collect::<Vec<_>>());
        }
    }
    let lengths: Vec<f64> = v.links.iter().map(|l| l.length).collect();
    let y =
        ident::NumericRegressor::new(&lengths).map_err(|source| CliError::NumericRegressor {
            vehicle: v.name.clone(),
            source,
        })?;
    let p = y.standard_count();
    let mut ym = vec![0.0; n * p];
    y.standard(&args.q, &qd, &qdd, v.gait.speed, &mut ym);
    out["Y"] = json!(ym.chunks(p).collect::<Vec<_>>());
    out["pi"] = json!(symbolic::mechanics::regressor::standard_values(
        &v.links,
        &v.link_moments()
    ));
    out["pi_names"] = json!(y.standard_names());
    fishdyn::output::print(&format!(
        "{}\n",
        serde_json::to_string(&out).expect("finite numbers serialize")
    ))
}
