//! Text and JSON of the analyses' results that several commands and the report share.

use control::actuator::ActuatorLimits;
use control::stability::Realism;
use geometry::units::IN_LBF;
use nalgebra::Complex;
use serde_json::json;
use study::thesis::{Published, Role, Row};

use crate::table::Table;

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

/// The thesis's published value or range as text: `0.115 ± 5 %` or `7 to 10`.
pub fn published_text(p: &Published) -> String {
    match *p {
        Published::Value { value, tolerance } => format!("{value} ± {:.0} %", 100.0 * tolerance),
        Published::Range(low, high) => format!("{low} to {high}"),
    }
}

/// The thesis's published numbers beside fishdyn's calibrated and as-printed readings
/// (docs/model.md §14), one row per number: id, source, the thesis's value or range, the two
/// readings (4 decimals, in the number's unit), whether the calibrated one holds, and its set.
pub fn published_numbers(caption: impl Into<String>, rows: &[Row]) -> Table {
    let mut t = Table::new(
        caption,
        &[
            "id",
            "source",
            "thesis",
            "fishdyn",
            "as printed",
            "unit",
            "holds",
            "set",
        ],
    );
    for r in rows {
        t.row(vec![
            r.number.id.to_string(),
            r.number.source.to_string(),
            published_text(&r.number.thesis),
            format!("{:.4}", r.fishdyn),
            format!("{:.4}", r.as_printed),
            r.number.unit.to_string(),
            (if r.holds { "yes" } else { "no" }).to_string(),
            match r.number.role {
                Role::Calibration => "calibration",
                Role::Validation => "validation",
            }
            .to_string(),
        ]);
    }
    t
}
