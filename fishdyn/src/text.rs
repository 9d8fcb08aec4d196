//! Text and JSON of the analyses' results that several commands and the report share.

use control::actuator::ActuatorLimits;
use control::stability::Realism;
use geometry::units::IN_LBF;
use nalgebra::Complex;
use serde_json::json;

/// `u_max` as text: N·m and in·lbf, and where the limits came from.
pub fn limits_label(u: &ActuatorLimits) -> String {
    let list = |scale: f64, decimals: usize| {
        u.u_max()
            .iter()
            .map(|x| format!("{:.decimals$}", x / scale))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "u_max = {} N·m = {} in·lbf, from {}",
        list(1.0, 3),
        list(IN_LBF, 1),
        u.source()
    )
}

/// [`Realism`] as the `realism` JSON object (see the module docs).
pub fn realism_json(r: &Realism) -> serde_json::Value {
    let pair = |c: Complex<f64>| [c.re, c.im];
    json!({
        "closed_loop_bandwidth_rad_s": r.closed_loop_bandwidth,
        "fastest_pole": pair(r.fastest),
        "actuator_bandwidth_rad_s": r.actuator_bandwidth,
        "followable": r.followable(),
        "lagged_stable": r.lagged_stable(),
        "lagged_poles": r.lagged.as_ref().map(|l| poles_json(l)),
        "digital": {
            "rate_hz": r.digital.rate,
            "spectral_radius": r.digital.radius,
            "eigenvalue": pair(r.digital.eigenvalue),
            "stable": r.digital.is_stable(),
            "poles_beyond_nyquist": poles_json(&r.digital.beyond_nyquist),
            "stable_from_hz": r.digital.stable_from,
        },
    })
}

/// Poles as `[re, im]` pairs, rad/s (for JSON).
pub fn poles_json(p: &[Complex<f64>]) -> Vec<[f64; 2]> {
    p.iter().map(|c| [c.re, c.im]).collect()
}
