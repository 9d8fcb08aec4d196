//! The vehicle and its linear model: links, gait, H(0), Λ, Ω, E, M, A, B and the open-loop
//! poles (thesis §2.2, Table 2.2; docs/model.md §2, §6).

use super::document::{Document, Table};
use super::{Context, matrix_table, num};
use crate::error::CliError;
use geometry::units::{DEGREE, INCH, LBM, LBM_IN2};
use geometry::{Gait, Vehicle};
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
    doc.table(links_table(v, thesis));
    doc.table(gait_table(&v.gait));
    model_matrices(ctx, doc);
    open_loop_poles(ctx, doc)
}

/// The links in SI and the thesis's units: mass (kg, lbm), centroidal inertia (kg·m²,
/// lbm·in²), length and centroid (m, in), beside Table 2.2 when `thesis`.
fn links_table(v: &Vehicle, thesis: bool) -> Table {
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
    links
}

/// The gait's parameters (thesis Table 2.1) in SI and the thesis's units.
fn gait_table(g: &Gait) -> Table {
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
    gait
}

/// The model matrices of model F: H(0), Λ, Ω, E and M (n × n), and the state-space A and
/// B of the linear model.
fn model_matrices(ctx: &Context, doc: &mut Document) {
    let n = ctx.vehicle.links.len();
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
}

/// The open-loop poles of the linear model (rad/s) and, when any lies in the right
/// half-plane, the paragraph and finding saying so.
fn open_loop_poles(ctx: &mut Context, doc: &mut Document) -> Result<(), CliError> {
    let poles = ctx.linear.open_loop_poles()?;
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

#[cfg(test)]
mod tests {
    use super::super::testing::{cell, context_of, printed, table, text, vcuuv};
    use super::*;
    use nalgebra::DMatrix;

    /// H(0) of a straight chain, by hand: H_ij = Σ_{k ≥ max(i,j)} I_k + m_k (x_k − X_i)(x_k − X_j)
    /// with X_i joint i's distance aft of joint 1 and x_k link k's centroid's (every link
    /// along one line, so the cross terms are products of distances).
    fn straight_inertia(v: &geometry::Vehicle) -> DMatrix<f64> {
        let n = v.links.len();
        let mut joint = vec![0.0; n];
        for k in 1..n {
            joint[k] = joint[k - 1] + v.links[k - 1].length;
        }
        DMatrix::from_fn(n, n, |i, j| {
            (i.max(j)..n)
                .map(|k| {
                    let l = &v.links[k];
                    let x = joint[k] + l.centroid;
                    l.inertia + l.mass * (x - joint[i]) * (x - joint[j])
                })
                .sum()
        })
    }

    /// A of model F from the hand-computed H(0) and the model's Λ, Ω, E: [[0, I], [−M⁻¹E,
    /// −M⁻¹Ω]], M = Λ + H(0).
    fn state_matrix(ctx: &Context) -> DMatrix<f64> {
        let n = ctx.vehicle.links.len();
        let (mut l, mut o, mut e) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        ctx.model.hydro(&mut l, &mut o, &mut e);
        let m = straight_inertia(&ctx.vehicle) + DMatrix::from_row_slice(n, n, &l);
        let inv = m.try_inverse().unwrap();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
        }
        let lower_e = -&inv * DMatrix::from_row_slice(n, n, &e);
        let lower_o = -&inv * DMatrix::from_row_slice(n, n, &o);
        a.view_mut((n, 0), (n, n)).copy_from(&lower_e);
        a.view_mut((n, n), (n, n)).copy_from(&lower_o);
        a
    }

    fn render(ctx: &mut Context) -> Document {
        let mut doc = Document::default();
        section(ctx, &mut doc).unwrap();
        doc
    }

    #[test]
    fn link_table_is_thesis_table_2_2() {
        let (mut ctx, _dir) = vcuuv("model-links");
        let doc = render(&mut ctx);
        let links = table(&doc, "Links:");
        // Table 2.2 (thesis) printed to three or four digits: 58.6 lbm, 787 lbm·in², 11.45 in,
        // 5.01 in for link 1; 1.69 lbm, 8.00 lbm·in², 15.50 in, 4.72 in for link 4.
        for (row, [mass, inertia, length, centroid]) in [("1", TABLE_2_2[0]), ("4", TABLE_2_2[3])] {
            for (column, value) in [
                ("mass (lbm)", mass),
                ("inertia (lbm·in²)", inertia),
                ("length (in)", length),
                ("centroid (in)", centroid),
            ] {
                let got = super::super::testing::number(cell(links, row, column));
                assert!(
                    (got - value).abs() <= 0.006 * value,
                    "link {row} {column}: {got} vs Table 2.2's {value}"
                );
            }
        }
        // The SI column is the thesis's unit converted: 58.6 lbm × 0.45359237 kg/lbm.
        printed(cell(links, "1", "mass (kg)"), 58.6 * 0.453_592_37, 3);
        let gait = table(&doc, "Gait");
        // docs/model.md §3: U = 0.656 body lengths/s.
        printed(cell(gait, "forward speed U", "thesis units"), 0.656, 3);
    }

    #[test]
    fn inertia_state_matrix_and_poles_follow_the_links() {
        let (mut ctx, _dir) = vcuuv("model-matrices");
        let doc = render(&mut ctx);
        let h = straight_inertia(&ctx.vehicle);
        let h0 = table(&doc, "H(0)");
        for (i, j) in [(0, 0), (0, 3), (2, 1), (3, 3)] {
            printed(
                cell(h0, &format!("row {}", i + 1), &format!("q{}", j + 1)),
                h[(i, j)],
                4,
            );
        }
        let a = state_matrix(&ctx);
        let at = table(&doc, "A = ");
        for (i, j) in [(4, 0), (5, 2), (7, 7), (4, 5)] {
            let rows = ["q1", "q2", "q3", "q4", "q̇1", "q̇2", "q̇3", "q̇4"];
            printed(cell(at, &format!("d{}/dt", rows[i]), rows[j]), a[(i, j)], 4);
        }
        // The poles the paragraph lists are the eigenvalues of that A; docs/model.md §6.4
        // gives 6.75, 3.63 and 2.16 rad/s for the unstable ones of the calibrated VCUUV.
        let poles = a.complex_eigenvalues();
        let words = text(&doc);
        let unstable: Vec<_> = poles.iter().filter(|p| p.re > 0.0).collect();
        assert_eq!(unstable.len(), 3, "{poles:?}");
        for p in &unstable {
            let printed = super::super::complex(**p);
            assert!(words.contains(&printed), "pole {printed} not in: {words}");
        }
        let mut re: Vec<f64> = unstable.iter().map(|p| p.re).collect();
        re.sort_by(f64::total_cmp);
        assert!(
            (re[0] - 2.16).abs() < 0.01
                && (re[1] - 3.63).abs() < 0.01
                && (re[2] - 6.75).abs() < 0.01,
            "{re:?}"
        );
    }

    /// Doubling link 1's mass changes the H(0) cell, and the cell follows the hand
    /// computation for the new mass.
    #[test]
    fn a_heavier_link_changes_the_inertia_cell() {
        let mut v = geometry::Vehicle::vcuuv();
        let before = straight_inertia(&v)[(0, 0)];
        v.links[0].mass *= 2.0;
        let after = straight_inertia(&v)[(0, 0)];
        assert!(after > 1.01 * before);
        let (mut ctx, _dir) = context_of(v, false, "model-heavier");
        let doc = render(&mut ctx);
        printed(cell(table(&doc, "H(0)"), "row 1", "q1"), after, 4);
        printed(
            cell(table(&doc, "Links:"), "1", "mass (lbm)"),
            2.0 * geometry::Vehicle::vcuuv().links[0].mass / LBM,
            4,
        );
    }
}
