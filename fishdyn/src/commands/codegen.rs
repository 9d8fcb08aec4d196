//! `fishdyn codegen`: the generated dynamics as a standalone `.rs` file (or, with
//! `--lang c`, as C99: `-o DIR/NAME.c` writes `NAME.c` and its header `NAME.h` beside it,
//! the same functions as the Rust with the module name as prefix; docs/generator.md §17),
//! and the operation counts of every function.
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
//! `"regressor"` (Y, N × 8N) and `"base_regressor"` (Y_B, N × (5N − 2)), each with its
//! `"expanded"` counts.

use clap::ValueEnum;
use codegen::{Emitted, GeneralFunction, OpCount, ParamMode, Parameters, Request, Support};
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

/// Language of the emitted code.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq, Default)]
pub enum Lang {
    /// One dependency-free `.rs` file (the code `planar_chain!` expands to).
    #[default]
    Rust,
    /// C99 with libm only: `NAME.c` and the header `NAME.h` (needs `-o DIR/NAME.c`).
    C,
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
    /// Name of the emitted module (in C, the prefix of every name).
    #[arg(long, default_value = "dynamics")]
    pub module: String,
    /// Language of the emitted code.
    #[arg(long, value_enum, default_value = "rust")]
    pub lang: Lang,
    /// Also emit the derivatives of the dynamics (docs/model.md §15): ∂τ/∂q, ∂τ/∂q̇ of the
    /// inverse dynamics and q̈, ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ of the forward dynamics, rigid and
    /// with the water (`_hydro`), in Rust or C.
    #[arg(long)]
    pub derivatives: bool,
}

/// The `.h` beside `-o DIR/NAME.c`, checking the combination of flags `--lang c` needs.
fn c_paths(args: &Args) -> Result<(PathBuf, PathBuf), CliError> {
    if args.stats {
        return Err(CliError::Argument {
            flag: "--stats",
            problem:
                "counts the emitted operations, which are the same in C and Rust: drop `--lang c`"
                    .into(),
        });
    }
    let problem =
        "`--lang c` writes two files: give `-o DIR/NAME.c` (the header NAME.h goes beside it)";
    let source = args.output.clone().ok_or_else(|| CliError::Argument {
        flag: "-o",
        problem: problem.into(),
    })?;
    if source.extension().and_then(|e| e.to_str()) != Some("c") {
        return Err(CliError::Argument {
            flag: "-o",
            problem: format!("{problem}; got `{}`", source.display()),
        });
    }
    Ok((source.clone(), source.with_extension("h")))
}

/// The command as typed (canonical order), for the emitted files' header.
fn command_line(args: &Args) -> String {
    let mut c = vec!["fishdyn codegen".to_string()];
    if args.lang == Lang::C {
        c.push("--lang c".into());
    }
    c.push(format!("--module {}", args.module));
    if let Some(n) = args.links {
        c.push(format!("--links {n}"));
    }
    if let Some(p) = args.geometry.path() {
        c.push(format!("--geometry {}", p.display()));
    }
    match args.params {
        Some(Params::Baked) => c.push("--params baked".into()),
        Some(Params::Runtime) => c.push("--params runtime".into()),
        None => {}
    }
    if args.derivatives {
        c.push("--derivatives".into());
    }
    if let Some(o) = &args.output {
        c.push(format!("-o {}", o.display()));
    }
    c.join(" ")
}

fn counts_json(c: &OpCount) -> Value {
    json!({"add": c.add, "mul": c.mul, "div": c.div, "trig": c.trig})
}

/// Runs `fishdyn codegen`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (mut request, values) = request_of(args)?;
    if args.derivatives {
        request.general = vec![GeneralFunction::Derivatives];
    }
    if args.lang == Lang::C {
        return write_c(args, &request);
    }
    if args.stats {
        // The general emission path on H and c, beside the templates, and the
        // identification regressors, which only it emits.
        // The regressors have no load columns, and the general path's H has no armature,
        // so a chain with loads goes without them.
        let loads = request.loads.as_ref().filter(|l| !l.is_none());
        request.general = vec![GeneralFunction::Coriolis];
        if loads.is_none_or(|l| l.terms.iter().all(|t| t.armature == 0.0)) {
            request.general.insert(0, GeneralFunction::Inertia);
        }
        if loads.is_none() {
            request
                .general
                .extend([GeneralFunction::Regressor, GeneralFunction::BaseRegressor]);
        }
        if args.derivatives {
            request.general.push(GeneralFunction::Derivatives);
        }
    }
    let emitted = codegen::emit(&request).map_err(emit_error)?;
    if args.stats {
        return print(&stats_text(args, &request, &emitted, values.as_ref())?);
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
    let text = codegen::render_file(&emitted.tokens, &header)?;
    match &args.output {
        Some(path) => std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        }),
        None => print(&text),
    }
}

/// What to emit: a generic chain of `--links` links with run-time parameters, or the
/// geometry's chain, baked or with run-time parameters; with the baked parameters when
/// they are baked (the expanded counts of `--stats` fold them in).
fn request_of(args: &Args) -> Result<(Request, Option<Parameters>), CliError> {
    match args.links {
        Some(n) => {
            if args.params == Some(Params::Baked) {
                return Err(CliError::Argument {
                    flag: "--params",
                    problem:
                        "baked parameters need a geometry; `--links` generates run-time parameters"
                            .into(),
                });
            }
            let req = Request::new(args.module.clone(), n, ParamMode::Runtime)
                .with_origin(format!("a generic {n}-link chain"))
                .with_support(Support::Inline);
            Ok((req, None))
        }
        None => {
            let v = args.geometry.load_for_water()?;
            let origin = match args.geometry.path() {
                Some(p) => format!("geometry `{}` ({})", p.display(), v.name),
                None => format!("the embedded {} geometry", v.name),
            };
            let baked = Parameters::from_vehicle(&v);
            let runtime = args.params == Some(Params::Runtime);
            let params = if runtime {
                ParamMode::Runtime
            } else {
                ParamMode::Baked(baked.clone())
            };
            let req = Request::new(args.module.clone(), v.links.len(), params)
                .with_origin(origin)
                .with_support(Support::Inline)
                .with_loads(codegen::Loads::from_vehicle(&v));
            Ok((req, (!runtime).then_some(baked)))
        }
    }
}

/// An emission error of the Rust module as the CLI's: a bad `--module` named as such.
fn emit_error(e: codegen::EmitError) -> CliError {
    match e {
        codegen::EmitError::ModuleName(name) => CliError::Argument {
            flag: "--module",
            problem: format!(
                "`{name}` is not a Rust identifier (nor a keyword, nor `{}`)",
                codegen::INLINE_SUPPORT_MODULE
            ),
        },
        e => e.into(),
    }
}

/// `--lang c`: emits `request` as C99 and writes the header and the source that `-o`
/// names, each commented with the command that made it.
fn write_c(args: &Args, request: &Request) -> Result<(), CliError> {
    let (source, header) = c_paths(args)?;
    let header_name = header
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let comment = vec![format!(
        "Generated by fishdyn {} (`{}`) from {}.",
        env!("CARGO_PKG_VERSION"),
        command_line(args),
        request.origin
    )];
    let c_error = |e: codegen::EmitError| match e {
        codegen::EmitError::ModuleName(name) => CliError::Argument {
            flag: "--module",
            problem: format!(
                "`{name}` cannot name a C module (letters, digits and `_`, no keyword of C or Rust)"
            ),
        },
        e => e.into(),
    };
    let emitted = codegen::emit_c(request, &comment, &header_name).map_err(c_error)?;
    for (path, text) in [(&header, &emitted.header), (&source, &emitted.source)] {
        std::fs::write(path, text).map_err(|source| CliError::Io {
            path: path.display().to_string(),
            source,
        })?;
    }
    Ok(())
}

/// `--stats`: the operation counts of every emitted function, with the counts of the
/// term-by-term expansion (`values`: the baked parameters, if any) and of the general
/// emission path beside them, as JSON (`--json`) or a table.
fn stats_text(
    args: &Args,
    request: &Request,
    emitted: &Emitted,
    values: Option<&Parameters>,
) -> Result<String, CliError> {
    let mut exp = expanded(request.links, values)?;
    exp.extend(expanded_regressors(request.links, values)?);
    Ok(if args.json {
        stats_json(&emitted.stats, &exp)
    } else {
        stats_table(&request.origin, &emitted.stats, &exp)
    })
}

/// The general emission path's counts of the function `name` in `stats`, if it emitted it.
fn general_counts(stats: &[(String, OpCount)], name: &str) -> Option<OpCount> {
    stats
        .iter()
        .find(|(f, _)| *f == format!("{name}_general"))
        .map(|(_, c)| *c)
}

/// The hand-shaped templates' counts in `stats` (those not of the general path).
fn templates(stats: &[(String, OpCount)]) -> impl Iterator<Item = &(String, OpCount)> {
    stats.iter().filter(|(f, _)| !f.ends_with("_general"))
}

/// The counts as one JSON object keyed by function name, each with its `expanded` (from
/// `exp`) and `general` counts where they apply.
fn stats_json(stats: &[(String, OpCount)], exp: &[(&str, OpCount)]) -> String {
    let mut m = Map::new();
    for (name, c) in templates(stats) {
        let mut o = counts_json(c);
        if let Some((_, e)) = exp.iter().find(|(f, _)| f == name) {
            o["expanded"] = counts_json(e);
        }
        if let Some(g) = general_counts(stats, name) {
            o["general"] = counts_json(&g);
        }
        m.insert(name.clone(), o);
    }
    format!(
        "{}\n",
        serde_json::to_string_pretty(&Value::Object(m)).expect("counts serialize")
    )
}

/// The counts as a table headed by the chain's `origin`: per function its additions,
/// multiplications, divisions and trigonometric calls, beside the expanded (from `exp`)
/// and general counts.
fn stats_table(origin: &str, stats: &[(String, OpCount)], exp: &[(&str, OpCount)]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {} — operation counts per call (expanded = term-by-term series; general = \
         the general emission path, beside the hand-shaped template)",
        origin
    );
    let _ = writeln!(
        out,
        "{:<26} {:>5} {:>5} {:>5} {:>5}   {:>21}   {:>20}",
        "function", "add", "mul", "div", "trig", "expanded add/mul/trig", "general add/mul/trig"
    );
    let triple = |c: &OpCount| format!("{}/{}/{}", c.add, c.mul, c.trig);
    for (name, c) in templates(stats) {
        let e = exp
            .iter()
            .find(|(f, _)| f == name)
            .map(|(_, e)| triple(e))
            .unwrap_or_default();
        let g = general_counts(stats, name)
            .map(|g| triple(&g))
            .unwrap_or_default();
        let _ = writeln!(
            out,
            "{name:<26} {:>5} {:>5} {:>5} {:>5}   {e:>21}   {g:>20}",
            c.add, c.mul, c.div, c.trig
        );
    }
    out
}
