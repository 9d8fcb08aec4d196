//! `fishdyn derive`: the symbolic dynamics, printed as text, LaTeX or JSON.
//!
//! With `--links N` the parameters stay symbolic (`m1…mN`, `Ic1…`, `L1…`, `Lc1…`, the
//! added-mass moments `Ma0_k`, `Ma1_k`, `Ma2_k`, end values `mas_k`, `mae_k`, speed `U`);
//! otherwise the geometry's numbers (SI) are folded into the coefficients.

use clap::ValueEnum;
use fishdyn::output::print;
use fishdyn::vehicle;
use fishdyn::{CliError, GeometryArgs};
use serde_json::{Value, json};
use std::collections::HashMap;
use std::fmt::Write;
use symbolic::mechanics::chain::Chain;
use symbolic::mechanics::ebt::Hydrodynamics;
use symbolic::mechanics::lagrange::Dynamics;
use symbolic::print::{Syntax, render};
use symbolic::{Matrix, Series, Symbol};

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
}

/// Every derived quantity rendered in one syntax.
struct Rendered {
    jl: Vec<Vec<Vec<String>>>,
    ja: Vec<Vec<String>>,
    h: Vec<Vec<String>>,
    hijk: Vec<(usize, usize, usize, String)>,
    c: Vec<String>,
    lambda: Vec<Vec<String>>,
    omega: Vec<Vec<String>>,
    e: Vec<Vec<String>>,
}

fn render_all(
    chain: &Chain,
    dynamics: &Dynamics,
    hydro: &Hydrodynamics,
    values: Option<&HashMap<Symbol, f64>>,
    syntax: Syntax,
) -> Rendered {
    let show = |s: &Series| match values {
        Some(v) => render(&s.bind(&|x| v.get(&x).copied()), syntax),
        None => render(s, syntax),
    };
    let mat = |m: &Matrix<Series>| m.map(show).to_rows();
    let n = chain.links();
    let hijk = (0..n)
        .flat_map(|i| (0..n).flat_map(move |j| (0..n).map(move |k| (i, j, k))))
        .filter_map(|(i, j, k)| {
            let e = &dynamics.coriolis_coefficients[(i * n + j) * n + k];
            (!e.is_zero()).then(|| (i, j, k, show(e)))
        })
        .collect();
    Rendered {
        jl: (0..n).map(|i| mat(&chain.linear_jacobian(i))).collect(),
        ja: (0..n)
            .map(|i| {
                chain
                    .angular_jacobian(i)
                    .iter()
                    .map(|r| r.to_string())
                    .collect()
            })
            .collect(),
        h: mat(&dynamics.inertia),
        hijk,
        c: dynamics.coriolis.iter().map(show).collect(),
        lambda: mat(&hydro.lambda),
        omega: mat(&hydro.omega),
        e: mat(&hydro.stiffness),
    }
}

fn to_json(r: &Rendered) -> Value {
    json!({
        "J_L": r.jl,
        "J_A": r.ja,
        "H": r.h,
        "h": r.hijk.iter().map(|(i, j, k, s)| json!({"i": i + 1, "j": j + 1, "k": k + 1, "value": s})).collect::<Vec<_>>(),
        "c": r.c,
        "Lambda": r.lambda,
        "Omega": r.omega,
        "E": r.e,
    })
}

fn text_matrix(out: &mut String, name: &str, m: &[Vec<String>], latex: bool) {
    for (i, row) in m.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            if e == "0" {
                continue;
            }
            if latex {
                let _ = writeln!(out, "{name}_{{{}{}}} &= {e} \\\\", i + 1, j + 1);
            } else {
                let _ = writeln!(out, "{name}[{},{}] = {e}", i + 1, j + 1);
            }
        }
    }
}

fn to_text(r: &Rendered, header: &str, latex: bool) -> String {
    let mut out = String::new();
    let comment = if latex { "%" } else { "#" };
    let _ = writeln!(out, "{comment} {header}");
    let (jl, ja, h, lam, om, e) = if latex {
        (r"J_{L}", r"J_{A}", "H", r"\Lambda", r"\Omega", "E")
    } else {
        ("J_L", "J_A", "H", "Lambda", "Omega", "E")
    };
    if latex {
        out.push_str("\\begin{align*}\n");
    }
    for (i, m) in r.jl.iter().enumerate() {
        text_matrix(&mut out, &format!("{jl}({})", i + 1), m, latex);
    }
    for (i, row) in r.ja.iter().enumerate() {
        if latex {
            let _ = writeln!(out, "{ja}({}) &= [{}] \\\\", i + 1, row.join(",\\ "));
        } else {
            let _ = writeln!(out, "{ja}({}) = [{}]", i + 1, row.join(", "));
        }
    }
    text_matrix(&mut out, h, &r.h, latex);
    for (i, j, k, s) in &r.hijk {
        if latex {
            let _ = writeln!(out, "h_{{{}{}{}}} &= {s} \\\\", i + 1, j + 1, k + 1);
        } else {
            let _ = writeln!(out, "h[{},{},{}] = {s}", i + 1, j + 1, k + 1);
        }
    }
    for (i, s) in r.c.iter().enumerate() {
        if latex {
            let _ = writeln!(out, "c_{{{}}} &= {s} \\\\", i + 1);
        } else {
            let _ = writeln!(out, "c[{}] = {s}", i + 1);
        }
    }
    text_matrix(&mut out, lam, &r.lambda, latex);
    text_matrix(&mut out, om, &r.omega, latex);
    text_matrix(&mut out, e, &r.e, latex);
    if latex {
        out.push_str("\\end{align*}\n");
    }
    out
}

/// Runs `fishdyn derive`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let (chain, values, header) = match args.links {
        Some(n) => {
            let chain = Chain::new(n)?;
            (
                chain,
                None,
                format!("{n}-link chain, symbolic parameters (SI)"),
            )
        }
        None => {
            let v = args.geometry.load()?;
            let chain = Chain::new(v.links.len())?;
            let hydro = Hydrodynamics::derive(&chain);
            let b = vehicle::bindings(&v, &chain, &hydro);
            let header = format!(
                "{} ({} links), parameters in SI folded into coefficients, U = {} m/s",
                v.name,
                v.links.len(),
                v.gait.speed
            );
            (chain, Some(b), header)
        }
    };
    let dynamics = Dynamics::derive(&chain);
    let hydro = Hydrodynamics::derive(&chain);
    let text = match args.format {
        Format::Text => to_text(
            &render_all(&chain, &dynamics, &hydro, values.as_ref(), Syntax::Text),
            &header,
            false,
        ),
        Format::Latex => to_text(
            &render_all(&chain, &dynamics, &hydro, values.as_ref(), Syntax::Latex),
            &header,
            true,
        ),
        Format::Json => {
            let t = render_all(&chain, &dynamics, &hydro, values.as_ref(), Syntax::Text);
            let l = render_all(&chain, &dynamics, &hydro, values.as_ref(), Syntax::Latex);
            let v = json!({
                "links": chain.links(),
                "parameters": if values.is_some() { "numeric" } else { "symbolic" },
                "description": header,
                "text": to_json(&t),
                "latex": to_json(&l),
            });
            format!(
                "{}\n",
                serde_json::to_string_pretty(&v).expect("JSON of strings serializes")
            )
        }
    };
    print(&text)
}
