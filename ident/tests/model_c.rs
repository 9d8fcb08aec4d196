//! The model-C round trip (docs/model.md §12.11): the VCUUV's torques from Lighthill's
//! continuous elongated-body theory along eight swimming gaits, 1 % noise, identified with
//! the discrete-EBT regressor and validated on the vehicle's own gait; the same pipeline on
//! model-D data is the control. `cargo run --release -p ident --example model_c` prints
//! the numbers.

mod common;

use common::model_c::{Water, round_trip};

/// The seed of the noise (the example's).
const SEED: u64 = 0x00c0_ffee;

/// The bounds, each from what the two data sets share and where they differ:
///
/// - Model-D data (the control) hold only noise: the prior (the depth profile's β) is the
///   truth, so it predicts the noise-free torques to rounding, and every fitted base
///   parameter is within 3σ of it.
/// - Model-C data come from a body the discrete model does not describe, so the fitted
///   model's error on noise-free validation torques is larger than the control's (which is
///   only the noise propagated through the fit): the mismatch is structural.
/// - The acceptance criterion for identified models (docs/model.md §12.11): the fitted
///   model predicts the measured validation torques within 2 % RMS relative.
/// - The prior is one member of the discrete model's family, and the fit minimizes the
///   error over the family on the training gaits, so on a gait between them identification
///   must predict model C better than the unfitted depth-profile model does.
#[test]
fn continuous_ebt_data_fitted_with_the_discrete_regressor() {
    let v = geometry::Vehicle::vcuuv();
    let d = round_trip(&v, Water::Discrete, SEED);
    assert!(d.prior < 1e-12, "the prior is model D itself: {}", d.prior);
    assert!(
        d.shifted.is_empty(),
        "model-D parameters outside 3σ: {:?}",
        d.shifted
    );
    let c = round_trip(&v, Water::Continuous, SEED);
    assert!(
        c.validation_model > d.validation_model,
        "model C {} against the control {}",
        c.validation_model,
        d.validation_model
    );
    assert!(c.validation < 0.02, "validation {}", c.validation);
    assert!(
        c.validation_model < c.prior,
        "the fit {} does not improve on the prior {}",
        c.validation_model,
        c.prior
    );
}
