//! The vehicle and its linear model: links, gait, H(0), Λ, Ω, E, M, A, B and the open-loop
//! poles (thesis §2.2, Table 2.2; docs/model.md §2, §6).

use super::document::{Document, Table};
use super::{Context, matrix_table, num};
use crate::error::CliError;
use geometry::units::{DEGREE, INCH, LBM, LBM_IN2};
use nalgebra::DMatrix;

/// Table 2.2 of the thesis: per link mass (lbm), inertia (lbm·in²), length (in), centroid (in).
const TABLE_2_2: [[f64; 4]; 4] = [
    [58.6, 787.0, 11.45, 5.01],
    [18.2, 185.0, 11.20, 4.18],
    [4.32, 44.0, 10.33, 4.47],
    [1.69, 8.00, 15.50, 4.72],
];

/// Writes the model section.
pub fn section(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let v = &ctx.vehicle;
    let n = v.links.len();
    doc.heading(2, "1. The vehicle and its linear model");
    doc.paragraph(format!(
        "{} links from the bridge aft; SI inside, the thesis's units beside them. The rigid-body \
         terms are the generated code's ({}); Λ, Ω and E are Lighthill's discrete elongated-body \
         matrices at U = {:.3} m/s from the depth profile `[depth]`.",
        n,
        if ctx.embedded {
            "the baked VCUUV module"
        } else {
            "the precompiled run-time chain with this geometry's parameters"
        },
        v.gait.speed
    ));
    let thesis = n == TABLE_2_2.len() && ctx.embedded;
    let mut header = vec![
        "link",
        "mass (kg)",
        "mass (lbm)",
        "inertia (kg·m²)",
        "inertia (lbm·in²)",
        "length (m)",
        "length (in)",
        "centroid (m)",
        "centroid (in)",
    ];
    if thesis {
        header.push("Table 2.2 (lbm, lbm·in², in, in)");
    }
    let mut links = Table::new(
        "Links: free-flood mass, centroidal inertia about the vertical axis, joint-to-joint length, \
         centroid aft of the link's own joint",
        &header,
    );
    for (i, l) in v.links.iter().enumerate() {
        let mut row = vec![
            format!("{}", i + 1),
            num(l.mass),
            num(l.mass / LBM),
            num(l.inertia),
            num(l.inertia / LBM_IN2),
            num(l.length),
            num(l.length / INCH),
            num(l.centroid),
            num(l.centroid / INCH),
        ];
        if thesis {
            row.push(
                TABLE_2_2[i]
                    .iter()
                    .map(|x| x.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            );
        }
        links.row(row);
    }
    doc.table(links);

    let g = &v.gait;
    let mut gait = Table::new(
        "Gait (Barrett's carangiform motion, thesis Table 2.1, docs/model.md §3)",
        &["quantity", "value", "thesis units"],
    );
    for (q, value, thesis) in [
        (
            "frequency",
            format!("{} Hz", num(g.frequency)),
            String::new(),
        ),
        (
            "forward speed U",
            format!("{} m/s", num(g.speed)),
            format!("{} body lengths/s", num(g.speed / g.body_length)),
        ),
        (
            "wavelength",
            format!("{} m", num(g.wavelength)),
            format!("{} in", num(g.wavelength / INCH)),
        ),
        (
            "body length",
            format!("{} m", num(g.body_length)),
            format!("{} in", num(g.body_length / INCH)),
        ),
        ("c1", num(g.c1), String::new()),
        (
            "c2",
            format!("{} 1/m", num(g.c2)),
            format!("{} 1/in", num(g.c2 * INCH)),
        ),
        (
            "fin amplitude θ0 (absolute angle)",
            format!("{} rad", num(g.theta0)),
            format!("{}°", num(g.theta0 / DEGREE)),
        ),
        (
            "fin phase ψ",
            format!("{} rad", num(g.psi)),
            format!("{}°", num(g.psi / DEGREE)),
        ),
    ] {
        gait.row(vec![q.to_owned(), value, thesis]);
    }
    doc.table(gait);

    let mut h0 = vec![0.0; n * n];
    ctx.model.inertia(&vec![0.0; n], &mut h0);
    let (mut lambda, mut omega, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
    ctx.model.hydro(&mut lambda, &mut omega, &mut e);
    let square = |m: &[f64]| DMatrix::from_row_slice(n, n, m);
    doc.heading(3, "Model matrices (docs/model.md §4–§6)");
    doc.paragraph(
        "Model F, the design model of every controller: (Λ + H(0)) q̈ + Ω q̇ + E q = τ. Rows are \
         joints' equations, columns the joints' coordinates.",
    );
    let joints: Vec<String> = (1..=n).map(|j| format!("q{j}")).collect();
    let equations: Vec<String> = (1..=n).map(|i| format!("row {i}")).collect();
    for (caption, m) in [
        (
            "H(0), rigid-body inertia at the straight tail (kg·m²)",
            square(&h0),
        ),
        ("Λ, added inertia (kg·m²)", square(&lambda)),
        ("Ω, hydrodynamic damping (N·m·s/rad)", square(&omega)),
        ("E, hydrodynamic stiffness (N·m/rad)", square(&e)),
        ("M = Λ + H(0) (kg·m²)", ctx.linear.mass().clone()),
    ] {
        doc.table(matrix_table(caption, &m, &equations, &joints));
    }
    let states: Vec<String> = (1..=n)
        .map(|j| format!("q{j}"))
        .chain((1..=n).map(|j| format!("q̇{j}")))
        .collect();
    let inputs: Vec<String> = (1..=n).map(|j| format!("τ{j}")).collect();
    let derivatives: Vec<String> = states.iter().map(|x| format!("d{x}/dt")).collect();
    doc.table(matrix_table(
        "A = [[0, I], [−M⁻¹E, −M⁻¹Ω]] (eq 3.13; 1/s² left, 1/s right)",
        ctx.linear.a(),
        &derivatives,
        &states,
    ));
    doc.table(matrix_table(
        "B = [0; M⁻¹] (eq 3.14; 1/(kg·m²))",
        ctx.linear.b(),
        &derivatives,
        &inputs,
    ));
    let poles = ctx
        .linear
        .open_loop_poles()
        .map_err(|e| CliError::Numeric(e.to_string()))?;
    let unstable: Vec<String> = poles
        .iter()
        .filter(|p| p.re > 0.0)
        .map(|p| super::complex(*p))
        .collect();
    doc.paragraph(format!(
        "Open-loop poles (eigenvalues of A, rad/s): {}.",
        poles
            .iter()
            .map(|p| super::complex(*p))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    if unstable.is_empty() {
        doc.paragraph("The linear model is open-loop stable.");
    } else {
        let text = format!(
            "Model F is **open-loop unstable**: {} in the right half-plane. The U² terms of E act \
             as a negative stiffness (the destabilizing Munk moment of a slender body, docs/model.md \
             §6); the thesis does not mention it (docs/model.md's estimate for the VCUUV: 3.2 ± 0.55j \
             and 1.1 rad/s).",
            unstable.join(", ")
        );
        ctx.findings.push(format!(
            "Model F is open-loop unstable: poles {} rad/s (Munk moment; not in the thesis).",
            unstable.join(", ")
        ));
        doc.paragraph(text);
    }
    Ok(())
}
