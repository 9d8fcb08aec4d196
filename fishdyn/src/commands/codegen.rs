//! `fishdyn codegen`: the generated dynamics as a standalone `.rs` file, and the
//! operation counts of every function.
//!
//! The file is the same code `planar_chain!` expands to; it depends on nothing (plain
//! arrays, its own `sin_cos`, and a copy of the `dynamics` interface as the module
//! `fishdyn_dynamics`, which the emitted module implements), compiles with `rustc` and
//! works in `no_std`.
//! `--stats --json` prints one object keyed by function name, each
//! `{"add", "mul", "div", "trig"}` (subtractions count as additions, negations are
//! free, a sin and a cos count one each) plus, where it applies, `"expanded"`: the same
//! counts for the unoptimized term-by-term expansion of the canonical series, and for
//! `inertia` and `coriolis` `"general"`: the counts of the same matrices emitted through the
//! general emission path instead of the hand-shaped templates. The identification
//! regressors, which only the general path emits, are listed under their own names,
//! `"regressor"` (Y, N × 8N) and `"base_regressor"` (Y_B, N × (6N − 3)), each with its
//! `"expanded"` counts.

use clap::ValueEnum;
use codegen::{GeneralFunction, OpCount, ParamMode, Parameters, Request, Support};
use fishdyn::operations::{expanded, expanded_regressors};
use fishdyn::output::print;
use fishdyn::{CliError, GeometryArgs};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::PathBuf;

/// Parameter mode of the emitted code.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Params {
    /// The geometry's numbers folded into constants.
    Baked,
    /// A `Params` struct filled at run time (one compiled model per link count).
    Runtime,
}

/// Arguments of `fishdyn codegen`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Generate for a generic N-link chain (implies `--params runtime`).
    #[arg(long, value_name = "N", conflicts_with = "geometry")]
    pub links: Option<usize>,
    /// Parameter mode; default baked for a geometry, runtime for `--links`.
    #[arg(long, value_enum)]
    pub params: Option<Params>,
    /// Print per-function operation counts instead of the code.
    #[arg(long)]
    pub stats: bool,
    /// With `--stats`, print them as one JSON object.
    #[arg(long, requires = "stats")]
    pub json: bool,
    /// Write the code to FILE instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Name of the emitted module.
    #[arg(long, default_value = "dynamics")]
    pub module: String,
}

fn counts_json(c: &OpCount) -> Value {
    json!({"add": c.add, "mul": c.mul, "div": c.div, "trig": c.trig})
}

/// Runs `fishdyn codegen`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (request, values) = match args.links {
        Some(n) => {
            if args.params == Some(Params::Baked) {
                return Err(CliError::Argument {
                    flag: "--params",
                    problem:
                        "baked parameters need a geometry; `--links` generates run-time parameters"
                            .into(),
                });
            }
            let req = Request {
                module: args.module.clone(),
                links: n,
                params: ParamMode::Runtime,
                functions: vec![],
                origin: format!("a generic {n}-link chain"),
                general: vec![],
                support: Support::Inline,
                base: codegen::Base::Fixed,
            };
            (req, None)
        }
        None => {
            let v = args.geometry.load_for_water()?;
            let origin = match args.geometry.path() {
                Some(p) => format!("geometry `{}` ({})", p.display(), v.name),
                None => format!("the embedded {} geometry", v.name),
            };
            let baked = Parameters::from_vehicle(&v);
            let runtime = args.params == Some(Params::Runtime);
            let req = Request {
                module: args.module.clone(),
                links: v.links.len(),
                params: if runtime {
                    ParamMode::Runtime
                } else {
                    ParamMode::Baked(baked.clone())
                },
                functions: vec![],
                origin,
                support: Support::Inline,
                general: vec![],
                base: codegen::Base::Fixed,
            };
            (req, (!runtime).then_some(baked))
        }
    };
    let emit_error = |e: codegen::EmitError| match e {
        codegen::EmitError::ModuleName(name) => CliError::Argument {
            flag: "--module",
            problem: format!(
                "`{name}` is not a Rust identifier (nor a keyword, nor `{}`)",
                codegen::INLINE_SUPPORT_MODULE
            ),
        },
        e => CliError::Numeric(e.to_string()),
    };
    let mut request = request;
    if args.stats {
        // The general emission path on H and c, beside the templates, and the
        // identification regressors, which only it emits.
        request.general = vec![
            GeneralFunction::Inertia,
            GeneralFunction::Coriolis,
            GeneralFunction::Regressor,
            GeneralFunction::BaseRegressor,
        ];
    }
    let emitted = codegen::emit(&request).map_err(emit_error)?;
    if args.stats {
        let general = |name: &str| {
            emitted
                .stats
                .iter()
                .find(|(f, _)| *f == format!("{name}_general"))
                .map(|(_, c)| *c)
        };
        let templates = emitted
            .stats
            .iter()
            .filter(|(f, _)| !f.ends_with("_general"));
        let mut exp = expanded(request.links, values.as_ref())?;
        exp.extend(expanded_regressors(request.links, values.as_ref())?);
        let text = if args.json {
            let mut m = Map::new();
            for (name, c) in templates {
                let mut o = counts_json(c);
                if let Some((_, e)) = exp.iter().find(|(f, _)| f == name) {
                    o["expanded"] = counts_json(e);
                }
                if let Some(g) = general(name) {
                    o["general"] = counts_json(&g);
                }
                m.insert(name.clone(), o);
            }
            format!(
                "{}\n",
                serde_json::to_string_pretty(&Value::Object(m)).expect("counts serialize")
            )
        } else {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "# {} — operation counts per call (expanded = term-by-term series; general = \
                 the general emission path, beside the hand-shaped template)",
                request.origin
            );
            let _ = writeln!(
                out,
                "{:<26} {:>5} {:>5} {:>5} {:>5}   {:>21}   {:>20}",
                "function",
                "add",
                "mul",
                "div",
                "trig",
                "expanded add/mul/trig",
                "general add/mul/trig"
            );
            let triple = |c: &OpCount| format!("{}/{}/{}", c.add, c.mul, c.trig);
            for (name, c) in templates {
                let e = exp
                    .iter()
                    .find(|(f, _)| f == name)
                    .map(|(_, e)| triple(e))
                    .unwrap_or_default();
                let g = general(name).map(|g| triple(&g)).unwrap_or_default();
                let _ = writeln!(
                    out,
                    "{name:<26} {:>5} {:>5} {:>5} {:>5}   {e:>21}   {g:>20}",
                    c.add, c.mul, c.div, c.trig
                );
            }
            out
        };
        return print(&text);
    }
    let header = vec![
        format!(
            "Generated by fishdyn {} (`fishdyn codegen`) from {}.",
            env!("CARGO_PKG_VERSION"),
            request.origin
        ),
        "Do not edit: regenerate with `fishdyn codegen`. Depends on nothing but `core`."
            .to_string(),
    ];
    let text = codegen::render_file(&emitted.tokens, &header)
        .map_err(|e| CliError::Numeric(e.to_string()))?;
    match &args.output {
        Some(path) => std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        }),
        None => print(&text),
    }
}
