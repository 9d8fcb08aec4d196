//! Documented estimates of what the thesis does not give: the forebody's mass, centroid and
//! yaw inertia from neutral buoyancy, the body's wetted area, and its friction drag
//! (docs/model.md §11.2 and §11.4). The VCUUV's `[forebody]` and `[drag]` tables hold the
//! numbers these functions give, rounded; the tests recompute them, so the file's values are
//! reproducible rather than typed.
//!
//! **The section model.** Every cross-section of the hull is taken as an ellipse of depth s(x)
//! (the depth profile) and width κ s(x), with one width-to-depth ratio κ along the body.
//! Its area is (π/4) κ s², so a neutrally buoyant body of uniform density ρ (the water's)
//! has, per unit length, the mass κ m_a(x) with m_a = (π/4) ρ s² the sway added mass of
//! docs/model.md §5.1 (which for an ellipse does not depend on its width). κ is not given
//! by the thesis: [`width_ratio`] infers it from link 1, which the thesis describes as
//! free-flooded and neutrally buoyant with its mass "lumped as water mass" (Table 2.2).

use std::f64::consts::PI;

use crate::model::{DepthProfile, Drag, Forebody, Vehicle};

/// 3-point Gauss–Legendre on [−1, 1], exact for polynomials of degree ≤ 5.
const GAUSS: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// ∫_a^b g(x, s(x)) dx with s the profile, split at the knots, 3-point Gauss on each piece:
/// exact when g is a polynomial of degree ≤ 5 in x and s.
fn integrate(depth: &DepthProfile, a: f64, b: f64, g: impl Fn(f64, f64) -> f64) -> f64 {
    let mut cuts = vec![a];
    cuts.extend(depth.x.iter().copied().filter(|&k| a < k && k < b));
    cuts.push(b);
    cuts.windows(2)
        .map(|w| {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            GAUSS
                .iter()
                .map(|&(t, wt)| {
                    let x = mid + half * t;
                    wt * half * g(x, depth.depth_at(x))
                })
                .sum::<f64>()
        })
        .sum()
}

/// The width-to-depth ratio κ of the hull's elliptical sections implied by link 1: its mass
/// (Table 2.2, free-flood water included) over the mass of water its sections of depth s
/// would displace if they were circles, κ = m_1 / ∫ (π/4) ρ s² dx over link 1. For the VCUUV
/// 26.58 kg / 44.9 kg = 0.592. The displaced water is geometry: the added-mass coefficient
/// C_a that multiplies the link's added-mass moments is divided back out. `None` for a
/// vehicle without links.
#[must_use]
pub fn width_ratio(vehicle: &Vehicle) -> Option<f64> {
    let link = vehicle.links.first()?;
    let m0 = vehicle.link_moments().first()?.m0;
    (m0 > 0.0).then(|| link.mass * vehicle.added_mass_coefficient / m0)
}

/// The forebody of a neutrally buoyant hull of uniform density `rho` (kg/m³) with elliptical
/// sections of depth s(x) and width κ s(x) (`kappa`), from the nose (the profile's first
/// knot) to joint 1: mass m = ρ κ ∫ (π/4) s² dx, centroid ξ_c = ∫ ξ dm / m forward of joint 1
/// (ξ = −x), and yaw inertia about the centroid Ic = ∫ [(ξ − ξ_c)² + (κ s)²/16] dm, the second
/// term each elliptical lamina's own ∫ y² dA = A (κ s/2)²/4. `None` when the profile does not
/// reach forward of joint 1.
///
/// Uniform density is the estimate: the VCUUV's hull carries batteries, electronics, ballast
/// and the hydraulic power unit (Anderson and Chhabra 2002), whose placement is not published.
#[must_use]
pub fn neutral_buoyancy_forebody(depth: &DepthProfile, rho: f64, kappa: f64) -> Option<Forebody> {
    let nose = *depth.x.first()?;
    if nose >= 0.0 {
        return None;
    }
    let dm = |s: f64| rho * kappa * 0.25 * PI * s * s;
    let mass = integrate(depth, nose, 0.0, |_, s| dm(s));
    let centroid = integrate(depth, nose, 0.0, |x, s| -x * dm(s)) / mass;
    let inertia = integrate(depth, nose, 0.0, |x, s| {
        let d = -x - centroid;
        (d * d + kappa * kappa * s * s / 16.0) * dm(s)
    });
    Some(Forebody {
        mass,
        inertia,
        centroid,
    })
}

/// Perimeter of an ellipse with semi-axes a and b, by Ramanujan's first approximation
/// π [3(a + b) − √((3a + b)(a + 3b))] (exact for a circle, within 0.04 % for b/a ≥ 0.5).
#[must_use]
pub fn ellipse_perimeter(a: f64, b: f64) -> f64 {
    PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt())
}

/// Wetted area of the body, m²: the elliptical sections' perimeter (depth s, width κ s) from
/// the nose to the fin's pivot (joint N), and both faces of the fin, 2 ∫ s dx, over the last
/// link (a thin plate of span s).
#[must_use]
pub fn wetted_area(vehicle: &Vehicle, kappa: f64) -> f64 {
    let d = &vehicle.depth;
    let lengths: Vec<f64> = vehicle.links.iter().map(|l| l.length).collect();
    let tip: f64 = lengths.iter().sum();
    let pivot = tip - lengths.last().copied().unwrap_or(0.0);
    let start = d.x.first().copied().unwrap_or(0.0).min(0.0);
    let hull = integrate(d, start, pivot, |_, s| {
        ellipse_perimeter(0.5 * s, 0.5 * kappa * s)
    });
    let fin = integrate(d, pivot, tip, |_, s| 2.0 * s);
    hull + fin
}

/// The ITTC 1957 model–ship correlation line, the skin-friction coefficient of a turbulent
/// boundary layer at Reynolds number `re` (on the length): C_F = 0.075 / (log₁₀ Re − 2)².
#[must_use]
pub fn ittc_friction(re: f64) -> f64 {
    0.075 / (re.log10() - 2.0).powi(2)
}

/// Hoerner's form factor of a streamlined body of thickness ratio d/l (Fluid-Dynamic Drag,
/// 1965, chapter 6): C_D / C_F = 1 + 1.5 (d/l)^(3/2) + 7 (d/l)³, on the wetted area.
#[must_use]
pub fn form_factor(thickness_ratio: f64) -> f64 {
    1.0 + 1.5 * thickness_ratio.powf(1.5) + 7.0 * thickness_ratio.powi(3)
}

/// Kinematic viscosity of sea water at 15 °C (salinity 35 g/kg), m²/s: 1.1892e-6, the
/// value of the ITTC's fresh- and sea-water property tables (ITTC Recommended Procedure
/// 7.5-02-01-03, 2011).
pub const SEA_WATER_VISCOSITY: f64 = 1.1892e-6;

/// Cross-flow drag coefficient of a circular cylinder in subcritical flow, 1.2 (Hoerner,
/// Fluid-Dynamic Drag, 1965, chapter 3): the default of `[drag].crossflow_coefficient`.
pub const CROSSFLOW_COEFFICIENT: f64 = 1.2;

/// The documented default drag of a vehicle whose file has no `[drag]` table
/// (docs/model.md §11.4): the axial coefficient is the ITTC 1957 friction line at the gait's
/// Reynolds number U L / ν (sea water, [`SEA_WATER_VISCOSITY`]) times Hoerner's form factor
/// of the body's thickness ratio (largest depth forward of the fin over the body length), on
/// the [`wetted_area`] of sections [`width_ratio`] wide; the cross-flow coefficient is
/// [`CROSSFLOW_COEFFICIENT`]. `None` when link 1 gives no width ratio or the gait speed is
/// zero (no Reynolds number).
#[must_use]
pub fn default_drag(vehicle: &Vehicle) -> Option<Drag> {
    let kappa = width_ratio(vehicle)?;
    let re = vehicle.gait.speed * vehicle.gait.body_length / SEA_WATER_VISCOSITY;
    if !(re > 100.0 && re.is_finite()) {
        return None;
    }
    let tip: f64 = vehicle.links.iter().map(|l| l.length).sum();
    let pivot = tip - vehicle.links.last().map_or(0.0, |l| l.length);
    let depth = vehicle
        .depth
        .x
        .iter()
        .zip(&vehicle.depth.s)
        .filter(|(x, _)| **x <= pivot)
        .fold(0.0_f64, |m, (_, s)| m.max(*s));
    Some(Drag {
        axial_coefficient: ittc_friction(re) * form_factor(depth / vehicle.gait.body_length),
        wetted_area: wetted_area(vehicle, kappa),
        crossflow_coefficient: CROSSFLOW_COEFFICIENT,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// A prolate spheroid-like check: a forebody of constant depth s over length l is an
    /// elliptic cylinder: m = ρ κ (π/4) s² l, centroid l/2, Ic = m (l²/12 + κ² s²/16).
    #[test]
    fn uniform_forebody_is_an_elliptic_cylinder() {
        let (rho, kappa, s, l) = (1000.0, 0.6, 0.3, 0.8);
        let depth = DepthProfile {
            x: vec![-l, 0.0, 0.5],
            s: vec![s, s, s],
        };
        let f = neutral_buoyancy_forebody(&depth, rho, kappa).unwrap();
        let m = rho * kappa * 0.25 * PI * s * s * l;
        assert!(rel(f.mass, m) < 1e-13);
        assert!(rel(f.centroid, l / 2.0) < 1e-13);
        assert!(rel(f.inertia, m * (l * l / 12.0 + kappa * kappa * s * s / 16.0)) < 1e-13);
        let no_nose = DepthProfile {
            x: vec![0.0, 0.5],
            s: vec![s, s],
        };
        assert_eq!(neutral_buoyancy_forebody(&no_nose, rho, kappa), None);
    }

    /// A circle's perimeter is exact (2πr); a 2:1 ellipse's is π (9 − √35) = 9.688421 by
    /// the formula, 2.8e-6 relative below the exact 8 E(√3/2) = 9.688448 (the complete elliptic
    /// integral of the second kind, E = 1.2110560).
    #[test]
    fn ramanujan_perimeter() {
        assert!(rel(ellipse_perimeter(1.0, 1.0), 2.0 * PI) < 1e-15);
        assert!(rel(ellipse_perimeter(2.0, 1.0), PI * (9.0 - 35f64.sqrt())) < 1e-15);
        assert!(rel(ellipse_perimeter(2.0, 1.0), 9.688_448) < 3e-6);
    }

    /// ITTC 1957 at Re = 10⁷: 0.075 / 5² = 0.003; Hoerner's factor at d/l = 0.25:
    /// 1 + 1.5 · 0.125 + 7 · 0.015625 = 1.296875.
    #[test]
    fn friction_line_and_form_factor() {
        assert!(rel(ittc_friction(1e7), 0.003) < 1e-15);
        assert!(rel(form_factor(0.25), 1.296_875) < 1e-15);
    }
}
