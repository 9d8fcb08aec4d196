//! `fishdyn derive`: the symbolic dynamics, printed as text, LaTeX or JSON.
//!
//! With `--links N` the parameters stay symbolic (`m1…mN`, `Ic1…`, `L1…`, `Lc1…`, the
//! added-mass moments `Ma0_k`, `Ma1_k`, `Ma2_k`, end values `mas_k`, `mae_k`, speed `U`);
//! otherwise the geometry's numbers (SI) are folded into the coefficients. `--only`
//! picks quantities by the names the output uses. The listing itself (layout, JSON keys,
//! streaming) is `symbolic::mechanics::derivation`.

use clap::ValueEnum;
use fishdyn::vehicle;
use fishdyn::{CliError, GeometryArgs};
use std::io::{BufWriter, Write};
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::derivation::{Derivation, Listing, Quantity, Selection};

/// Output format.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    /// Human-readable plain text.
    Text,
    /// LaTeX math, one equation per entry.
    Latex,
    /// One JSON object with plain-text and LaTeX renderings.
    Json,
}

/// Arguments of `fishdyn derive`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Derive for N links with symbolic parameters instead of a geometry's numbers.
    #[arg(long, value_name = "N", conflicts_with = "geometry")]
    pub links: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Print the identification model instead: the standard parameters of the regressor
    /// τ = Y π and the exact base parameters β = K π as formulas (docs/model.md §12).
    #[arg(long)]
    pub regressor: bool,
    /// Print only these quantities, comma-separated: J_L, J_A, H, h, c, Lambda, Omega, E
    /// (default: all).
    #[arg(long, value_name = "NAMES", value_delimiter = ',', num_args = 1)]
    pub only: Option<Vec<String>>,
}

/// The base parameters of an N-link chain: text, LaTeX or JSON.
fn regressor(n: usize, format: Format) -> Result<String, CliError> {
    use serde_json::json;
    use std::fmt::Write as _;
    use symbolic::mechanics::base_parameters::{BaseParameters, Part, expected_count};
    use symbolic::mechanics::regressor::Regressor;
    use symbolic::print::{Syntax, render};
    let chain = Chain::new(n)?;
    let y = Regressor::derive(&chain).map_err(|source| CliError::Regressor { links: n, source })?;
    let base =
        BaseParameters::of(&y).map_err(|source| CliError::BaseParameters { links: n, source })?;
    let b = base.count();
    let header = format!(
        "{n}-link chain: {} standard parameters, {b} base parameters (theory 5N - 2 = {})",
        y.parameters.len(),
        expected_count(n, Part::Combined)
    );
    let dependent: Vec<String> = base
        .dependent()
        .iter()
        .map(|&d| base.parameters[d].name())
        .collect();
    Ok(match format {
        Format::Json => {
            let v = json!({
                "links": n,
                "standard_parameters": y.parameters.iter().map(|p| json!({
                    "name": p.name(), "unit": p.kind.unit(), "meaning": p.kind.meaning(),
                })).collect::<Vec<_>>(),
                "base_parameters": (0..b).map(|i| json!({
                    "name": base.name(i),
                    "formula": render(&base.formula(i), Syntax::Text),
                    "latex": render(&base.formula(i), Syntax::Latex),
                    "leading": base.parameters[base.kept[i]].name(),
                })).collect::<Vec<_>>(),
                "count": b,
                "expected_count": expected_count(n, Part::Combined),
                "regrouped_or_unidentifiable": dependent,
            });
            format!(
                "{}\n",
                serde_json::to_string_pretty(&v).expect("JSON of strings serializes")
            )
        }
        Format::Text => {
            let mut out = format!("# {header}\n");
            for i in 0..b {
                let _ = writeln!(
                    out,
                    "{} = {}",
                    base.name(i),
                    render(&base.formula(i), Syntax::Text)
                );
            }
            let _ = writeln!(
                out,
                "# regrouped or without effect: {}",
                dependent.join(", ")
            );
            out
        }
        Format::Latex => {
            let mut out = format!("% {header}\n\\begin{{align*}}\n");
            for i in 0..b {
                let name = base.name(i);
                let _ = writeln!(
                    out,
                    "\\beta_{{{}}} &= {} \\\\",
                    name.replace('_', ""),
                    render(&base.formula(i), Syntax::Latex)
                );
            }
            out.push_str("\\end{align*}\n");
            out
        }
    })
}

/// Runs `fishdyn derive`.
pub fn run(args: &Args) -> Result<(), CliError> {
    if args.regressor {
        let n = match args.links {
            Some(n) => n,
            None => args.geometry.load()?.links.len(),
        };
        return fishdyn::output::print(&regressor(n, args.format)?);
    }
    let selection = match &args.only {
        Some(names) => names
            .iter()
            .map(|s| s.parse::<Quantity>())
            .collect::<Result<Selection, _>>()
            .map_err(|e| CliError::Argument {
                flag: "--only",
                problem: e.to_string(),
            })?,
        None => Selection::ALL,
    };
    let (derivation, values, description) = match args.links {
        Some(n) => (
            Derivation::derive(&Chain::new(n)?, selection),
            None,
            format!("{n}-link chain, symbolic parameters (SI)"),
        ),
        None => {
            let v = args.geometry.load()?;
            let derivation = Derivation::derive(&Chain::new(v.links.len())?, selection);
            let values = vehicle::bindings(&v, derivation.chain());
            let description = format!(
                "{} ({} links), parameters in SI folded into coefficients, U = {} m/s",
                v.name,
                v.links.len(),
                v.gait.speed
            );
            (derivation, Some(values), description)
        }
    };
    let mut listing = Listing::new(&derivation, &description);
    if let Some(values) = &values {
        listing = listing.bind(values);
    }
    let mut out = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match args.format {
        Format::Text => listing.write_text(&mut out),
        Format::Latex => listing.write_latex(&mut out),
        Format::Json => listing.write_json(&mut out),
    }
    .and_then(|()| out.flush())
    .map_err(|source| CliError::Io {
        path: "<stdout>".into(),
        source,
    })
}
