//! `fishdyn identify`: fit the base parameters of the regressor to measured torques
//! (the `ident` crate; docs/model.md §12).
//!
//! JSON keys (a public contract): `base_parameters` (a list of {`name`, `formula`,
//! `value`, `std`}, SI), `rms_residual` (N·m), `validation_rms` (N·m, null without
//! `--validate`), `validation_rms_relative`, `condition_number`, and `noise` (per-joint
//! σ, N·m), `samples`, `consistency` (broken rules: {`name`, `rule`, `excess`,
//! `significant`}).

use fishdyn::{CliError, GeometryArgs};
use ident::identification::{self, Options};
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;

/// Arguments of `fishdyn identify`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Measurements: CSV with columns t, q1..qN, tau1..tauN (SI), optionally
    /// qd1..qdN, qdd1..qddN and U.
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// A second record to validate the fitted model on.
    #[arg(long, value_name = "FILE2.csv")]
    pub validate: Option<PathBuf>,
    /// Swimming speed U (m/s) when the files have no U column.
    #[arg(long, value_name = "M_PER_S")]
    pub speed: Option<f64>,
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Half-width of the differentiating filter in samples (default: about 10 ms).
    #[arg(long)]
    pub half_width: Option<usize>,
    /// Write a geometry file whose dynamics (model D) equal the fitted model: the prior
    /// with the fitted links and per-link added-mass moments, chosen among those that
    /// reproduce the fitted base parameters as the physically consistent ones nearest the
    /// prior (when none reproduces them exactly, the consistent ones nearest the fit in its
    /// standard errors), and the record's mean speed U as the gait's speed (docs/model.md
    /// §12.9).
    #[arg(long, value_name = "FITTED.toml")]
    pub out: Option<PathBuf>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `fishdyn identify`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load_for_identification()?;
    if let Some(u) = args.speed
        && !(u.is_finite() && u >= 0.0)
    {
        return Err(CliError::Argument {
            flag: "--speed",
            problem: format!("must be finite and ≥ 0 m/s, got {u}"),
        });
    }
    let lengths: Vec<f64> = v.links.iter().map(|l| l.length).collect();
    let options = Options {
        data: args.data.clone(),
        validate: args.validate.clone(),
        speed: args.speed,
        half_width: args.half_width,
    };
    let id = identification::identify(&lengths, &options)?;
    let f = &id.fit;
    let params = id.model.base_parameters();
    if let Some(path) = &args.out {
        let prior = symbolic::mechanics::regressor::standard_values(&v.links, &v.link_moments());
        let nearest = ident::nearest::nearest_consistent(&id.model, &f.beta, &prior);
        let pi = if nearest.consistent {
            nearest.pi
        } else if let Some(fit) =
            ident::nearest::nearest_consistent_fit(&id.model, &f.beta, &f.std, &prior)
        {
            eprintln!(
                "identify: no physically consistent parameters reproduce the fit exactly (positive mass and centroidal inertia per link, positive added-mass moments); {} carries the consistent ones nearest the fit, which move its base parameters by at most {:.2} standard errors",
                path.display(),
                fit.largest_deviation
            );
            fit.pi
        } else {
            eprintln!(
                "identify: no physically consistent parameters reproduce the fit (positive mass and centroidal inertia per link, positive added-mass moments); {} carries the nearest to the prior",
                path.display()
            );
            nearest.pi
        };
        let (links, moments) =
            ident::fitted::physical(&pi, &lengths).map_err(|source| CliError::Fitted {
                path: path.display().to_string(),
                source,
            })?;
        // The file carries no [hydraulics]: their limits are kept as stated limits.
        let actuators = match control::actuator::ActuatorLimits::of_vehicle(&v) {
            Ok(l) => Some(geometry::Actuators {
                torque_limit: Some(l.u_max().to_vec()),
                bandwidth: v.actuators.as_ref().and_then(|a| a.bandwidth.clone()),
                velocity_limit: v.actuators.as_ref().and_then(|a| a.velocity_limit.clone()),
            }),
            Err(_) => v.actuators.clone(),
        };
        let fitted = geometry::Vehicle {
            name: format!("{} (identified from {})", v.name, args.data.display()),
            links,
            added_mass: Some(moments),
            hydraulics: None,
            actuators,
            gait: geometry::Gait {
                speed: id.speed,
                ..v.gait.clone()
            },
            ..v.clone()
        };
        let text = format!(
            "# Written by `fishdyn identify`: the prior {:?} with the links and added-mass\n\
             # moments of the fit (docs/model.md §12.9), the consistent ones nearest the prior\n\
             # (or, when none reproduces the fit exactly, nearest the fit),\n\
             # and the gait speed of the record, U = {} m/s; [depth] serves model C only.\n{}",
            v.name,
            id.speed,
            fitted.to_toml()
        );
        geometry::Vehicle::from_toml_str(&text, "<fitted geometry>")?;
        std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        })?;
    }
    if args.json {
        let out = json!({
            "base_parameters": params.iter().enumerate().map(|(b, p)| json!({
                "name": p.name, "formula": p.formula, "value": f.beta[b], "std": f.std[b],
            })).collect::<Vec<_>>(),
            "rms_residual": f.rms_residual,
            "validation_rms": id.validation.map(|p| p.rms),
            "validation_rms_relative": id.validation.map(|p| p.relative),
            "condition_number": f.condition_number,
            "noise": f.noise,
            "samples": f.samples,
            "consistency": id.violations.iter().map(|x| json!({
                "name": x.name, "rule": x.rule, "excess": x.excess, "significant": x.significant,
            })).collect::<Vec<_>>(),
        });
        return fishdyn::output::print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&out).expect("finite numbers serialize")
        ));
    }
    let mut out = format!(
        "# {} base parameters of a {}-link chain (lengths from {}), {} samples\n",
        params.len(),
        lengths.len(),
        v.name,
        f.samples
    );
    for (b, p) in params.iter().enumerate() {
        let _ = writeln!(
            out,
            "{:<8} = {:>14.6e} ± {:<10.3e}  ({})",
            p.name, f.beta[b], f.std[b], p.formula
        );
    }
    let _ = writeln!(out, "rms residual      {:.6e} N·m", f.rms_residual);
    if let Some(p) = id.validation {
        let _ = writeln!(
            out,
            "validation rms    {:.6e} N·m ({:.3} % of the measured RMS)",
            p.rms,
            100.0 * p.relative
        );
    }
    let _ = writeln!(out, "condition number  {:.4e}", f.condition_number);
    for x in &id.violations {
        let _ = writeln!(
            out,
            "{}: {} broken by {:.3e}{}",
            if x.significant {
                "inconsistent"
            } else {
                "within noise"
            },
            x.rule,
            x.excess,
            if x.significant {
                " (> 3σ: no real vehicle)"
            } else {
                ""
            }
        );
    }
    fishdyn::output::print(&out)
}
