//! The files of the torque comparison ([`study::torques`]): `compare.csv` and the thesis's
//! Figs. 2-15 to 2-18. `fishdyn compare` writes them; section 3 of the report shows them.

use crate::error::CliError;
use crate::output::{joint_columns, output_dir, write_csv};
use figures::{Figure, Panel, Series};
use std::path::{Path, PathBuf};
use study::torques::{A, B, C, CORIOLIS, D, E, F, Histories, MODELS};

/// Pixel size of the figures.
const FIGURE_SIZE: (u32, u32) = (1000, 800);

/// The panel of one model's torques, N·m against s, one series per joint.
fn panel(histories: &Histories, model: usize) -> Panel {
    let (key, _, formula) = MODELS[model];
    let title = if key == "Coriolis" {
        format!("Coriolis/centrifugal part {formula} of model A")
    } else {
        format!("model {key}: {formula}")
    };
    let mut panel = Panel::new("joint torque, τ (N·m)").titled(title);
    for (j, ys) in histories.torque[model].iter().enumerate() {
        panel
            .push(Series::new(format!("τ{}", j + 1), histories.t.clone(), ys.clone()).joint(j + 1));
    }
    panel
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
            figure.push(panel(histories, m));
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
