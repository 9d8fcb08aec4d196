//! `fishdyn kinematics`: the desired joint trajectories of the gait (docs/model.md §3).
//!
//! Fits the chain to Barrett's spine wave and caudal-fin motion ([`swim::gait`]) and writes,
//! into `--out` (default `./kinematics`, created if needed):
//!
//! * `kinematics.csv`: `t_s`, then `q1_rad…qN_rad`, `qd1_rad_s…`, `qdd1_rad_s2…`, sampled at
//!   `--rate` samples per second over `--cycles` periods from `t = 0`;
//! * `fig2-2_tail_shape.png`: the linkage at ten instants of one period (thesis Fig. 2-2);
//! * `fig2-14_joint_angles.png`: the relative joint angles over one period (thesis Fig. 2-14);
//! * `tail_shape.csv`: the data of Fig. 2-2 (`t_s`, `instant`, `point`, `x_m`, `y_m`).
//!
//! It prints each joint's amplitude (peak `|q_i|`) next to the thesis's stated values, the
//! spectral fit's truncation bound, the fin's peak angle of attack and the tip excursion.
//!
//! With `--json` it prints one JSON object instead of the table and writes no files unless
//! `--out` names a folder (`files` then lists them; it is empty otherwise). Keys (a public contract): `frequency_hz` (Hz), `amplitude_rad` (peak relative
//! joint angle per joint, rad), and also `period_s`, `harmonics`, `truncation_bound`
//! (`{"position_rad", "velocity_rad_s", "acceleration_rad_s2"}`),
//! `max_angle_of_attack_rad`, `tip_excursion_body_lengths` (peak-to-peak, linkage tip),
//! `spine_tip_excursion_body_lengths` (peak-to-peak, spine wave at the tip station),
//! `samples` and `files` (paths written).

use fishdyn::files::kinematics::{sample_times, write_outputs};
use fishdyn::output::print;
use fishdyn::table::Table;
use fishdyn::{CliError, GeometryArgs};
use serde_json::json;
use std::fmt::Write;
use std::path::PathBuf;
use study::kinematics::{TABLE_2_1_ALPHA_DEG, TABLE_2_1_TIP, THESIS_STATED_DEG};
use swim::gait::JointTrajectory;

/// Arguments of `fishdyn kinematics`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The vehicle.
    #[command(flatten)]
    pub geometry: GeometryArgs,
    /// Number of gait periods sampled into the CSV (> 0; fractions allowed).
    #[arg(
        long,
        value_name = "K",
        default_value_t = 1.0,
        allow_hyphen_values = true
    )]
    pub cycles: f64,
    /// Sampling rate of the CSV, samples per second (> 0).
    #[arg(
        long,
        value_name = "HZ",
        default_value_t = 200.0,
        allow_hyphen_values = true
    )]
    pub rate: f64,
    /// Output directory (created if missing).
    /// Default `./kinematics`; with `--json`, no files unless given.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `fishdyn kinematics`.
pub fn run(args: &Args) -> Result<(), CliError> {
    let v = args.geometry.load_for_water()?;
    let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
    let n = trajectory.joints();
    let times = sample_times(trajectory.period(), args.cycles, args.rate)?;
    let out_dir = match (&args.out, args.json) {
        (Some(dir), _) => Some(dir.clone()),
        (None, false) => Some(PathBuf::from("kinematics")),
        (None, true) => None,
    };
    let files: Vec<String> = match &out_dir {
        Some(dir) => write_outputs(dir, &trajectory, &v.name, &times)?
            .iter()
            .map(|p| p.display().to_string())
            .collect(),
        None => Vec::new(),
    };

    let bound = trajectory.truncation_error_bound();
    let amplitudes = trajectory.amplitudes();
    let alpha = trajectory.max_angle_of_attack();
    let tip = trajectory.tip_excursion();
    let spine_tip = trajectory.spine_tip_excursion();
    if args.json {
        let out = json!({
            "frequency_hz": trajectory.spine().frequency(),
            "amplitude_rad": amplitudes,
            "period_s": trajectory.period(),
            "harmonics": trajectory.harmonics(),
            "truncation_bound": {
                "position_rad": bound.position,
                "velocity_rad_s": bound.velocity,
                "acceleration_rad_s2": bound.acceleration,
            },
            "max_angle_of_attack_rad": alpha,
            "tip_excursion_body_lengths": tip,
            "spine_tip_excursion_body_lengths": spine_tip,
            "samples": times.len(),
            "files": files,
        });
        return print(&format!(
            "{}\n",
            serde_json::to_string(&out).expect("finite numbers serialize")
        ));
    }

    // The thesis's values describe the VCUUV's four joints; show them for four-link chains.
    let references = n == THESIS_STATED_DEG.len();
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{}: {n} links, gait {} Hz, U = {:.3} m/s ({:.3} body lengths/s)",
        v.name,
        trajectory.spine().frequency(),
        trajectory.speed(),
        trajectory.speed() / trajectory.body_length()
    );
    let mut header = vec!["joint", "amplitude (rad)", "amplitude (deg)"];
    if references {
        header.push("thesis text (deg)");
    }
    let mut peaks = Table::new("\nPeak relative joint angle |q_i| over a period", &header);
    for (j, a) in amplitudes.iter().enumerate() {
        let mut row = vec![
            (j + 1).to_string(),
            format!("{a:.4}"),
            format!("{:.2}", a.to_degrees()),
        ];
        if references {
            row.push(THESIS_STATED_DEG[j].to_string());
        }
        peaks.row(row);
    }
    text.push_str(&peaks.to_text());
    if references {
        let _ = writeln!(
            text,
            "(the thesis's text states \"7–10° and 16°\"; docs/model.md §3 and §14 record how each reading compares)"
        );
    }
    let _ = writeln!(
        text,
        "\nSpectral fit: {} harmonics from {} samples per period; truncation bound \
         |Δq| ≤ {:.2e} rad, |Δq̇| ≤ {:.2e} rad/s, |Δq̈| ≤ {:.2e} rad/s²",
        trajectory.harmonics(),
        trajectory.samples(),
        bound.position,
        bound.velocity,
        bound.acceleration
    );
    let _ = writeln!(
        text,
        "Caudal fin: peak angle of attack α_max = {:.2}° (Table 2.1: {TABLE_2_1_ALPHA_DEG}°; \
         a diagnostic, θ0 = {:.2}° is an input)",
        alpha.to_degrees(),
        v.gait.theta0.to_degrees()
    );
    let _ = writeln!(
        text,
        "Tip excursion, peak-to-peak: linkage {:.4} body lengths, spine wave at the tip {:.4} \
         (Table 2.1: {TABLE_2_1_TIP})",
        tip, spine_tip
    );
    let _ = writeln!(text, "\nWrote {} ({} samples)", files[0], times.len());
    for f in &files[1..] {
        let _ = writeln!(text, "Wrote {f}");
    }
    print(&text)
}
