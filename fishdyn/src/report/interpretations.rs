//! Every reading fishdyn makes where the thesis is ambiguous or silent, in one table: what
//! the thesis leaves open, what fishdyn does, and where the choice is argued.

use super::document::{Document, Table};
use super::num;
use crate::error::CliError;
use crate::kinematics::TABLE_2_1_TIP;
use control::actuator::{ActuatorLimits, THESIS_U_MAX_IN_LBF};
use control::lqr::JointErrorBounds;
use control::simulation::{
    DEFAULT_DURATION, DIGITAL_RATE, Quantizer, Scenario, SensorNoise, TorqueDisturbance,
};
use geometry::Vehicle;
use geometry::units::{DEGREE, IN_LBF, INCH, PSI};
use swim::gait::JointTrajectory;

/// One interpretation: `(topic, what the thesis leaves open, fishdyn's choice, where argued)`.
pub type Interpretation = (&'static str, String, String, &'static str);

/// The catalogue, in the order of the report's sections. Every number that fishdyn chose or
/// computed is formatted here from the value the code uses (the embedded VCUUV's geometry,
/// the controller's and simulator's constants); the numbers left in the text are the
/// thesis's own words, quoted.
pub fn interpretations() -> Result<Vec<Interpretation>, CliError> {
    let v = Vehicle::vcuuv();
    let g = &v.gait;
    let trajectory = JointTrajectory::from_gait(&v.links, g)?;
    let degrees = |x: f64| format!("{:.2}°", x / DEGREE);
    let amplitudes = trajectory
        .amplitudes()
        .iter()
        .map(|a| degrees(*a))
        .collect::<Vec<_>>()
        .join(", ");
    let (_, linear) = crate::design::linear_model(&v)?;
    let table = control::feedforward::FeedforwardTable::build(
        &trajectory,
        &linear,
        control::feedforward::DEFAULT_TABLE_SAMPLES,
    )
    .map_err(|e| CliError::Numeric(e.to_string()))?;
    let study = hydraulics::study::AppendixC::thesis(trajectory.amplitudes())
        .map_err(|e| CliError::Numeric(e.to_string()))?;
    let hydraulics = v
        .hydraulics
        .as_ref()
        .ok_or_else(|| CliError::Numeric("the VCUUV file has no [hydraulics]".into()))?;
    let rod_of = |bore_in: f64| {
        hydraulics
            .cylinders
            .iter()
            .find(|c| (c.bore / INCH - bore_in).abs() < 1e-9)
            .map(|c| num(c.rod / INCH))
            .unwrap_or_else(|| "—".into())
    };
    let c2_frequency = hydraulics::study::AppendixC::thesis(trajectory.amplitudes())
        .map_err(|e| CliError::Numeric(e.to_string()))?
        .frequency;
    let bounds = JointErrorBounds::THESIS;
    let noise = SensorNoise::QUANTIZATION_LEVELS;
    let high = SensorNoise::INCREASED;
    let quantizer = Quantizer::TWELVE_BIT;
    let disturbance = TorqueDisturbance::thesis();
    let levels = noise.position / quantizer.level();
    let u_max = ActuatorLimits::of_vehicle(&v).map_err(|e| CliError::Numeric(e.to_string()))?;
    let u_max_agreement = u_max
        .u_max()
        .iter()
        .zip(THESIS_U_MAX_IN_LBF)
        .map(|(ours, thesis)| 100.0 * (ours / IN_LBF - thesis).abs() / thesis)
        .fold(0.0, f64::max);
    Ok(vec![
        (
            "depth profile s(x)",
            "the hull-envelope data behind the added mass are not in the scan".into(),
            "an estimate from yellowfin-tuna proportions pinned to the thesis's 19.54 in maximum \
             depth of the forebody (§2.3; `[depth]` of the geometry file); a geometry file can \
             replace it"
                .into(),
            "docs/model.md §2",
        ),
        (
            "water density",
            "not stated".into(),
            format!("sea water, {} kg/m³", num(v.rho)),
            "docs/model.md §2",
        ),
        (
            "units of a(x) = c1 x + c2 x²",
            "the units of x and a are not given".into(),
            "x and a in inches aft of joint 1, c1 dimensionless, c2 in 1/in: the only reading that \
             reproduces Table 2.1's tip amplitude".into(),
            "docs/model.md §3",
        ),
        (
            "forward speed U",
            "Table 2.1's Strouhal number is inconsistent with its own frequency and amplitude".into(),
            format!(
                "U = {:.3} body lengths/s at {:.1} Hz (Dewar and Graham), {:.3} m/s for the {} in body",
                g.speed / g.body_length,
                g.frequency,
                g.speed,
                num(g.body_length / INCH)
            ),
            "docs/model.md §3",
        ),
        (
            "caudal fin motion",
            "the fin's pitch amplitude and phase convention are not defined unambiguously".into(),
            format!(
                "θ0 is the amplitude of the fin's absolute angle, {} ({} rad), chosen so the tip \
                 reproduces Table 2.1's {TABLE_2_1_TIP} body-length excursion; φ = (π − k x_p) + ψ \
                 with ψ = {:.0}°, the middle of 75–95°; α_max is reported as a diagnostic",
                degrees(g.theta0).replace('-', "−"),
                format!("{:.3}", g.theta0).replace('-', "−"),
                g.psi / DEGREE
            ),
            "docs/model.md §3",
        ),
        (
            "joint amplitudes",
            "the text says \"7–10° and 16°\"; the chord fit of Table 2.1's wave gives less at joints 1–3".into(),
            format!("the chord fit ({amplitudes} for the VCUUV), both printed"),
            "docs/model.md §3",
        ),
        (
            "hydraulic attachment points",
            "Table 2.3 does not say which body each point is fixed to".into(),
            "A on the bridge, B on link 1; C on link 1, D on link 2; E on link 2, F on link 3; G on \
             link 3, H on link 4, each in its body's frame".into(),
            "docs/model.md §9",
        ),
        (
            "rods of the 1.0 and 0.75 in bores",
            "only the 0.5 in bore's 0.243 in rod is given".into(),
            format!(
                "{} in and {} in in the geometry file (rod/bore about 1/2, as Appendix C's)",
                rod_of(1.0),
                rod_of(0.75)
            ),
            "geometry/vcuuv.toml",
        ),
        (
            "cylinder orientation",
            "\"alternating\", without the first".into(),
            "hip bore-proximal, then alternating (the totals are the same either way)".into(),
            "docs/hydraulics.md",
        ),
        (
            "actuator limits u_max",
            format!(
                "the moment arm of the {} psi limits",
                num(hydraulics.system_pressure / PSI)
            ),
            format!(
                "pressure × bore area × lateral offset of the distal attachment (reproduces the \
                 thesis's table within {:.1} %); the exact arm and the annulus side are reported \
                 beside it",
                u_max_agreement
            ),
            "docs/model.md §7",
        ),
        (
            "thesis gains",
            "the OCR order of K_prop and K_deriv is uncertain".into(),
            "rows = actuators, columns = joint errors, as docs/model.md §8 reads them; compared, never used".into(),
            "docs/model.md §8",
        ),
        (
            "integrator LQR weights",
            "the integral-error bound's units".into(),
            format!(
                "{} rad·s, with {} rad and {} rad/s for the other states",
                bounds.integral,
                bounds.position,
                bounds.velocity
            ),
            "docs/model.md §7",
        ),
        (
            "initial state and metrics window",
            "not stated; Fig. 3-10 shows nominal errors on a 10⁻⁴ scale over the whole run".into(),
            format!(
                "runs start on the desired trajectory and the metrics cover the whole {DEFAULT_DURATION} s \
                 (`fishdyn simulate --start rest` starts at rest and excludes the first cycle)"
            ),
            "docs/control.md",
        ),
        (
            "feedforward",
            "\"may be precomputed into a periodic look-up table\"".into(),
            format!(
                "a {}-sample periodic cubic-Hermite table with exact slopes, within {} rad of \
                 the series (its a priori bound h⁴/384 · max|q_d⁗|)",
                table.samples(),
                num(table.error_bound().position)
            ),
            "docs/control.md",
        ),
        (
            "sensor noise",
            "\"about 20 quantization levels\" of a converter whose range is not given".into(),
            format!(
                "uniform noise of {levels:.0} levels of {} bits over ±{} rad = {:.5} rad, velocity noise \
                 {:.0} times that in rad/s, resampled every {} ms, seed {}; high noise {} rad and {} rad/s",
                quantizer.bits,
                quantizer.range,
                noise.position,
                noise.velocity / noise.position,
                noise.interval * 1e3,
                noise.seed,
                high.position,
                high.velocity
            ),
            "docs/model.md §8",
        ),
        (
            "fin disturbance",
            "the timing of the 150 in·lbf disturbance (Fig. 3-13 shows it rising)".into(),
            format!(
                "a +{} in·lbf step on joint {} from {} s, added after the saturation clamp",
                num(disturbance.torque / IN_LBF),
                disturbance.joint + 1,
                disturbance.onset
            ),
            "docs/model.md §8",
        ),
        (
            "model error",
            "which matrices are 25 % off and whether the gains follow".into(),
            format!(
                "M, Ω and E of the controller's model all scaled by {} or {}, the gains \
                 redesigned on the scaled model (the designer knows only that model)",
                Scenario::ModelOver.config().model_scale,
                Scenario::ModelUnder.config().model_scale
            ),
            "docs/control.md",
        ),
        (
            "nonlinear plant",
            "not simulated in the thesis".into(),
            "full Lagrange H(q), h(q, q̇) plus the discrete EBT loads Λq̈ + Ωq̇ + Eq".into(),
            "docs/control.md",
        ),
        (
            "digital controller",
            "not simulated (\"may have a significant effect\")".into(),
            format!(
                "{} Hz zero-order hold, {}-bit quantizer over ±{} rad, velocity by backward \
                 difference, with saturation",
                DIGITAL_RATE,
                quantizer.bits,
                quantizer.range
            ),
            "docs/model.md §8",
        ),
        (
            "Appendix C waveforms and amplitudes",
            "the joint amplitudes and the torque–motion phase of the sizing study".into(),
            format!(
                "sinusoids with {} lag; amplitudes the peak joint angles of the default gait; \
                 torque leading displacement by {} (the efficiency depends almost only on this \
                 phase)",
                degrees(study.phase_lag),
                degrees(study.torque_phase)
            ),
            "docs/hydraulics.md",
        ),
        (
            "Appendix C rods and current",
            "the rods of the 1 in and 0.75 in bores of the study; what \"control current\" totals".into(),
            format!(
                "{} in rods (the largest fractional-inch rods that let {} psi drive the stated \
                 torques); the total Σ|I| of the four valves, as Fig. C-6 plots",
                study
                    .rods
                    .iter()
                    .map(|r| num(r / INCH))
                    .collect::<Vec<_>>()
                    .join(", "),
                num(study.supply.pressure / PSI)
            ),
            "docs/hydraulics.md",
        ),
        (
            "Table C.2's torques",
            "the speed at which its maximum torques at 0.5 Hz hold".into(),
            format!(
                "the speed scaled with the frequency, {} m/s at {} Hz (the gait's shape kept, \
                 so every torque scales as f²), for the fit of the thesis's load scale",
                num(g.speed * c2_frequency / g.frequency),
                num(c2_frequency)
            ),
            "docs/model.md §12.10",
        ),
        (
            "plant along the gait",
            "the thesis sizes the plant on estimated torques, not on a closed-loop run".into(),
            "the computed-torque feedforward τ = M q̈ + Ω q̇ + E q along the desired motion".into(),
            "docs/hydraulics.md",
        ),
    ])
}

/// Writes the interpretations section.
pub fn section(doc: &mut Document) -> Result<(), CliError> {
    doc.heading(2, "10. Interpretations where the thesis is ambiguous");
    doc.paragraph(
        "Each reading is marked **Interpretation** in `docs/model.md` or argued in the \
         document named; every number in this report follows from them.",
    );
    let mut table = Table::new(
        "Interpretations and choices",
        &["topic", "the thesis leaves open", "fishdyn", "argued in"],
    );
    for (topic, open, choice, source) in interpretations()? {
        table.row(vec![topic.to_owned(), open, choice, format!("`{source}`")]);
    }
    doc.table(table);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The numbers the table states, as docs/model.md and the geometry file record them
    /// (typed from there, not from this code): each must come out of the computation.
    #[test]
    fn the_stated_numbers_are_the_computed_ones() {
        let rows = interpretations().unwrap();
        let text: String = rows
            .iter()
            .map(|(t, o, c, _)| format!("{t}: {o} | {c}\n"))
            .collect();
        for stated in [
            "sea water, 1025 kg/m³",
            "U = 0.656 body lengths/s at 1.0 Hz (Dewar and Graham), 1.433 m/s for the 86 in body",
            "−17.19° (−0.300 rad)",
            "Table 2.1's 0.115 body-length excursion",
            "ψ = 85°",
            "the chord fit (1.52°, 3.70°, 6.14°, 16.47° for the VCUUV)",
            "0.5 in and 0.375 in in the geometry file",
            "the moment arm of the 700 psi limits",
            "table within 0.2 %",
            "0.1 rad·s, with 0.1 rad and 0.1 rad/s",
            "cover the whole 5 s",
            "20 levels of 12 bits over ±0.5 rad = 0.00488 rad, velocity noise 10 times",
            "resampled every 1 ms, seed 1998; high noise 0.02 rad and 0.2 rad/s",
            "a +150 in·lbf step on joint 4 from 2.5 s",
            "scaled by 1.25 or 0.75",
            "100 Hz zero-order hold, 12-bit quantizer over ±0.5 rad",
            // docs/model.md §8.3's bound (3.1e-10 rad), Appendix C's 30° lag and 320 psi
            // (thesis), docs/hydraulics.md's 45° phase and 3/8, 5/16 in rods.
            "within 3.058e-10 rad of the series",
            "sinusoids with 30.00° lag",
            "leading displacement by 45.00°",
            "0.375, 0.3125, 0.3125, 0.3125 in rods",
            "let 320 psi drive",
        ] {
            assert!(text.contains(stated), "`{stated}` not in:\n{text}");
        }
    }
}
