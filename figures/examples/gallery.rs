//! Writes one figure of each kind the fishdyn commands produce, to check the house style by eye.
//!
//! `cargo run -p figures --example gallery -- OUT_DIR` (default: the system temp directory).
//! The time histories are made-up sinusoids standing in for simulation output; the shape plot
//! is the spine wave of docs/model.md §3 with Table 2.1's coefficients.

use std::f64::consts::{PI, TAU};
use std::path::PathBuf;

use figures::{Figure, FigureError, Panel, Series, ShapePlot};

fn main() -> Result<(), FigureError> {
    let dir = std::env::args_os()
        .nth(1)
        .map_or_else(std::env::temp_dir, PathBuf::from);
    let t: Vec<f64> = (0..=400).map(|k| f64::from(k) * 0.005).collect();
    let omega = TAU; // 1.0 Hz

    // Four joints stacked, desired dashed and actual solid.
    let amplitude = [0.1, 0.15, 0.2, 0.3];
    let mut tracking = Figure::new("Computed-torque tracking at 1.0 Hz", "time (s)");
    for (j, a) in amplitude.iter().enumerate() {
        let phase = 0.6 * j as f64;
        let desired: Vec<f64> = t.iter().map(|&t| a * (omega * t - phase).sin()).collect();
        let actual: Vec<f64> = t
            .iter()
            .map(|&t| a * (omega * t - phase - 0.05).sin() * (1.0 - (-4.0 * t).exp() * 0.5))
            .collect();
        tracking.push(
            Panel::new("angle (rad)")
                .titled(format!("joint {}", j + 1))
                .with(
                    Series::new("desired", t.clone(), desired)
                        .joint(j + 1)
                        .dashed(),
                )
                .with(Series::new("actual", t.clone(), actual).joint(j + 1)),
        );
    }
    tracking.save_png(dir.join("gallery_tracking.png"), 1000, 1100)?;

    // Model A above model B, all four joints in each.
    let mut torques = Figure::new("Joint torques over two cycles", "time (s)");
    for (model, skew) in [("model A", 0.0), ("model B", 0.15)] {
        let mut panel = Panel::new("torque (N·m)").titled(model);
        for j in 0..4 {
            let amp = 40.0 / (j as f64 + 1.0);
            let ys: Vec<f64> = t
                .iter()
                .map(|&t| {
                    amp * (omega * t - 0.7 * j as f64).sin() + skew * amp * (2.0 * omega * t).sin()
                })
                .collect();
            panel.push(Series::new(format!("τ{}", j + 1), t.clone(), ys).joint(j + 1));
        }
        torques.push(panel);
    }
    torques.save_png(dir.join("gallery_torques.png"), 1000, 700)?;

    // Spine shape y = a(x) sin(kx − ωt) at ten instants of one period (thesis Fig. 2-2), x in
    // inches aft of joint 1 as docs/model.md §3 reads Table 2.1, plotted in metres.
    let inch = 0.0254;
    let (c1, c2, lambda) = (0.00372, 0.002, 109.2);
    let k = TAU / lambda;
    let xs_in: Vec<f64> = (0..=100).map(|i| 48.48 * f64::from(i) / 100.0).collect();
    let mut shape = ShapePlot::new(
        "Spine shape at ten instants of one period",
        "distance aft of joint 1 (m)",
        "lateral displacement (m)",
    );
    for n in 0..10 {
        let phase = 2.0 * PI * f64::from(n) / 10.0;
        let ys: Vec<f64> = xs_in
            .iter()
            .map(|&x| (c1 * x + c2 * x * x) * (k * x - phase).sin() * inch)
            .collect();
        let xs: Vec<f64> = xs_in.iter().map(|x| x * inch).collect();
        shape.push(Series::new(
            format!("t = {:.1} T", f64::from(n) / 10.0),
            xs,
            ys,
        ));
    }
    shape.save_png(dir.join("gallery_shape.png"), 1000, 520)?;
    println!(
        "wrote gallery_tracking.png, gallery_torques.png, gallery_shape.png to {}",
        dir.display()
    );
    Ok(())
}
