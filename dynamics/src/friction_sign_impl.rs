// The Coulomb law's two signs, the exact one of inverse dynamics and the smooth one of
// simulation, shared by `dynamics::loads` (which `include!`s this file) and the modules the
// code generator emits for joints with Coulomb friction (which copy what they call from
// `dynamics::loads::FRICTION_SIGN_SOURCE`). No `std`: `core` arithmetic only.

/// The smoothing rate ω_s of the simulated Coulomb friction f tanh(q̇ / ω_s), rad/s: at
/// |q̇| = 3 ω_s the smooth law is within 1 % of f sign(q̇), and its slope at q̇ = 0 is f / ω_s.
pub const FRICTION_SMOOTHING_RATE: f64 = 0.01;

/// sign(v) with sign(0) = 0: the exact Coulomb law f sign(q̇) of inverse dynamics (what a
/// torque measurement sees).
#[inline]
#[must_use]
pub fn coulomb_sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The smooth sign of simulation, σ(v) = tanh(v / ω_s) with ω_s = [`FRICTION_SMOOTHING_RATE`]
/// (v a joint rate, rad/s): the Coulomb torque f σ(q̇) of forward dynamics.
#[inline]
#[must_use]
pub fn smooth_sign(v: f64) -> f64 {
    tanh(v / FRICTION_SMOOTHING_RATE)
}

/// x rounded to the nearest integer (ties away from zero), for |x| < 2⁵².
fn round(x: f64) -> f64 {
    let t = (x.abs() + 0.5) as i64 as f64;
    if x < 0.0 { -t } else { t }
}

/// tanh x without `std`: ±1 beyond |x| = 20 (where 1 − tanh < 1e-17), else
/// (1 − e^(−2|x|)) / (1 + e^(−2|x|)) with e^(−2|x|) from [`exp_neg`].
fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let t = if a > 20.0 {
        1.0
    } else {
        let e = exp_neg(2.0 * a);
        (1.0 - e) / (1.0 + e)
    };
    if x < 0.0 { -t } else { t }
}

/// e^(−y) for 0 ≤ y ≤ 40: y split as k ln 2 + r with |r| ≤ ln 2 / 2, e^(−r) by its Taylor
/// series to degree 20 and the power of two by repeated halving.
fn exp_neg(y: f64) -> f64 {
    const LN2: f64 = core::f64::consts::LN_2;
    let k = round(y / LN2);
    let r = y - k * LN2;
    let mut e = 1.0;
    for m in (1..=20).rev() {
        e = 1.0 - e * r / f64::from(m);
    }
    let mut p = 1.0;
    for _ in 0..(k as i64).max(0) {
        p *= 0.5;
    }
    e * p
}

