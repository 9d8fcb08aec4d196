//! The model-C round trip of docs/model.md §12.11, printed: the VCUUV's torques made with
//! Lighthill's continuous elongated-body theory (block C) along eight swimming gaits, 1 %
//! noise, identified with the discrete-EBT regressor and validated on the vehicle's own
//! gait; beside it the same pipeline on model-D data (only noise to fit) and the error of
//! the unfitted depth-profile model.
//!
//!     cargo run --release -p ident --example model_c
//!
//! The scenario is `ident/tests/common/model_c.rs`, shared with the test that holds its
//! bounds (`ident/tests/model_c.rs`).

#[path = "../tests/common/mod.rs"]
mod common;

use common::model_c::{Water, round_trip};

fn main() {
    // The as-printed reading (docs/model.md §14.4), on which docs/model.md §12.11's table and
    // the bounds of ident/tests/model_c.rs were set.
    let v = geometry::Vehicle::vcuuv_as_printed();
    let seed = 0x00c0_ffee;
    println!(
        "{}: {} links, training: 8 swimming gaits (frequency ×0.6, ×1.4; speed ×0.5, ×1.25; \
         wavelength ×0.8, ×1.25), validation: its own gait ({} Hz, {:.3} m/s), 1 % torque noise",
        v.name,
        v.links.len(),
        v.gait.frequency,
        v.gait.speed
    );
    for (label, water) in [
        ("model C (continuous EBT)", Water::Continuous),
        ("model D (discrete EBT)  ", Water::Discrete),
    ] {
        let o = round_trip(&v, water, seed);
        println!("\n{label}: {} training samples", o.samples);
        println!(
            "  condition number {:.1}, rms residual {:.4} N·m",
            o.fit.condition_number, o.fit.rms_residual
        );
        println!(
            "  validation RMS relative: {:.4} % (noisy torques), {:.4} % (noise-free: model error)",
            100.0 * o.validation,
            100.0 * o.validation_model
        );
        println!(
            "  the unfitted depth-profile model on the same validation: {:.4} %",
            100.0 * o.prior
        );
        let joints: Vec<String> = o
            .per_joint
            .iter()
            .map(|e| format!("{:.3} %", 100.0 * e))
            .collect();
        println!("  per joint (noise-free): {}", joints.join(", "));
        if o.shifted.is_empty() {
            println!("  every base parameter within 3σ of the depth profile's value");
        } else {
            let list: Vec<String> = o
                .shifted
                .iter()
                .map(|(name, z)| format!("{name} ({z:+.1}σ)"))
                .collect();
            println!(
                "  {} of {} base parameters more than 3σ from the depth profile's: {}",
                o.shifted.len(),
                o.fit.beta.len(),
                list.join(", ")
            );
        }
        if o.violations.is_empty() {
            println!("  no physical-consistency rule broken by more than 3σ");
        } else {
            println!("  broken by more than 3σ: {}", o.violations.join("; "));
        }
    }
}
