//! Every reading fishdyn makes where the thesis is ambiguous or silent, in one table: what
//! the thesis leaves open, what fishdyn does, and where the choice is argued.

use super::document::{Document, Table};
use super::num;
use crate::error::CliError;
use control::actuator::{ActuatorLimits, THESIS_U_MAX_IN_LBF};
use control::lqr::JointErrorBounds;
use control::simulation::{
    DEFAULT_DURATION, DIGITAL_RATE, Quantizer, Scenario, SensorNoise, TorqueDisturbance,
};
use geometry::units::{DEGREE, IN_LBF, INCH, PSI};
use geometry::{Hydraulics, Vehicle};
use study::kinematics::TABLE_2_1_TIP;
use swim::gait::JointTrajectory;

/// One interpretation: `(topic, what the thesis leaves open, fishdyn's choice, where argued)`.
pub type Interpretation = (&'static str, String, String, &'static str);

/// What the catalogue's numbers are formatted from: the embedded VCUUV and what follows
/// from it (its gait's trajectory, the feedforward table, the Appendix C study, the
/// actuator limits), and the controller's and simulator's constants.
struct Inputs {
    /// The embedded VCUUV.
    v: Vehicle,
    /// Its joint amplitudes, in degrees, as a list.
    amplitudes: String,
    /// The computed-torque feedforward table on its linear model.
    table: control::feedforward::FeedforwardTable,
    /// The Appendix C sizing study on its joint amplitudes.
    study: hydraulics::study::AppendixC,
    /// Its hydraulic plant.
    hydraulics: Hydraulics,
    /// The frequency of Table C.2's torques, Hz.
    c2_frequency: f64,
    /// The largest difference between its u_max and the thesis's table, %.
    u_max_agreement: f64,
    /// The integrator LQR's allowed errors.
    bounds: JointErrorBounds,
    /// The thesis's sensor noise.
    noise: SensorNoise,
    /// The increased sensor noise.
    high: SensorNoise,
    /// The digital controller's quantizer.
    quantizer: Quantizer,
    /// The fin disturbance.
    disturbance: TorqueDisturbance,
    /// The sensor noise in quantization levels.
    levels: f64,
}

impl Inputs {
    /// Computes everything the catalogue formats, for the embedded VCUUV.
    fn of_vcuuv() -> Result<Self, CliError> {
        let v = Vehicle::vcuuv();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait)?;
        let amplitudes = trajectory
            .amplitudes()
            .iter()
            .map(|a| degrees(*a))
            .collect::<Vec<_>>()
            .join(", ");
        let (_, linear) = study::design::linear_model(&v)?;
        let table = control::feedforward::FeedforwardTable::build(
            &trajectory,
            &linear,
            control::feedforward::DEFAULT_TABLE_SAMPLES,
        )?;
        let study = hydraulics::study::AppendixC::thesis(trajectory.amplitudes())?;
        let hydraulics = v
            .hydraulics
            .clone()
            .ok_or_else(|| hydraulics::HydraulicsError::NoPlant(v.name.clone()))?;
        let c2_frequency = hydraulics::study::AppendixC::thesis(trajectory.amplitudes())?.frequency;
        let noise = SensorNoise::QUANTIZATION_LEVELS;
        let quantizer = Quantizer::TWELVE_BIT;
        let levels = noise.position / quantizer.level();
        let u_max = ActuatorLimits::of_vehicle(&v)?;
        let u_max_agreement = u_max
            .u_max()
            .iter()
            .zip(THESIS_U_MAX_IN_LBF)
            .map(|(ours, thesis)| 100.0 * (ours / IN_LBF - thesis).abs() / thesis)
            .fold(0.0, f64::max);
        Ok(Self {
            v,
            amplitudes,
            table,
            study,
            hydraulics,
            c2_frequency,
            u_max_agreement,
            bounds: JointErrorBounds::THESIS,
            noise,
            high: SensorNoise::INCREASED,
            quantizer,
            disturbance: TorqueDisturbance::thesis(),
            levels,
        })
    }

    /// The rod diameter (in) of the cylinder whose bore is `bore_in` inches, or a dash.
    fn rod_of(&self, bore_in: f64) -> String {
        self.hydraulics
            .cylinders
            .iter()
            .find(|c| (c.bore / INCH - bore_in).abs() < 1e-9)
            .map(|c| num(c.rod / INCH))
            .unwrap_or_else(|| "—".into())
    }
}

/// An angle in radians as degrees: `7.12°`.
fn degrees(x: f64) -> String {
    format!("{:.2}°", x / DEGREE)
}

/// The catalogue, in the order of the report's sections. Every number that fishdyn chose or
/// computed is formatted here from the value the code uses (the embedded VCUUV's geometry,
/// the controller's and simulator's constants); the numbers left in the text are the
/// thesis's own words, quoted.
pub fn interpretations() -> Result<Vec<Interpretation>, CliError> {
    let inputs = Inputs::of_vcuuv()?;
    let mut all = model(&inputs);
    all.extend(hydraulic_plant(&inputs));
    all.extend(controller(&inputs));
    all.extend(appendix_c(&inputs));
    Ok(all)
}

/// The model's readings: the body's depth profile, the water, the amplitude envelope's
/// units, the forward speed, the caudal fin's motion and the joint amplitudes.
fn model(inputs: &Inputs) -> Vec<Interpretation> {
    let (v, amplitudes) = (&inputs.v, &inputs.amplitudes);
    let g = &v.gait;
    vec![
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
            format!(
                "x and a in inches, the envelope measured from the nose ({} in forward of joint 1) \
                 and scaled by κ = {} so that joints 1–3 swing Fig. 2-14's 7–10° (the calibrated \
                 reading; Table 2.1 read literally is `fishdyn geometry --example vcuuv-as-printed`)",
                num(g.envelope_origin / INCH),
                g.amplitude_scale
            ),
            "docs/model.md §14.2",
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
                "θ0 is the amplitude of the fin's absolute angle, {} ({} rad), chosen so the fin \
                 joint swings §2.5's 16° (Fig. 2-14; Table 2.1's {TABLE_2_1_TIP} body-length tip \
                 excursion is then a validation number); φ = the pivot heave's phase + ψ with \
                 ψ = {:.0}°, the middle of 75–95°; α_max is reported as a diagnostic",
                degrees(g.theta0).replace('-', "−"),
                format!("{:.3}", g.theta0).replace('-', "−"),
                g.psi / DEGREE
            ),
            "docs/model.md §3",
        ),
        (
            "joint amplitudes",
            "the text says \"7–10° and 16°\"; Table 2.1's wave read literally gives less at joints 1–3".into(),
            format!("the chord fit of the calibrated wave ({amplitudes} for the VCUUV), both printed"),
            "docs/model.md §14.2",
        ),
    ]
}

/// The hydraulic plant's readings: the attachment points, the rods, the cylinders'
/// orientation and the actuator limits u_max.
fn hydraulic_plant(inputs: &Inputs) -> Vec<Interpretation> {
    let (hydraulics, u_max_agreement) = (&inputs.hydraulics, inputs.u_max_agreement);
    let rod_of = |bore_in: f64| inputs.rod_of(bore_in);
    vec![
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
    ]
}

/// The controller's and simulator's readings: the thesis's gains, the LQR weights, the
/// initial state, the feedforward table, the sensor noise, the fin disturbance, the model
/// error, the nonlinear plant and the digital controller.
fn controller(inputs: &Inputs) -> Vec<Interpretation> {
    let Inputs {
        bounds,
        table,
        levels,
        quantizer,
        noise,
        high,
        disturbance,
        ..
    } = inputs;
    vec![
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
                 {:.4} rad/s (Fig. 3-17's derivative effort), resampled every {} ms, seed {}; high noise {} rad and {} rad/s",
                quantizer.bits,
                quantizer.range,
                noise.position,
                noise.velocity,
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
                "a +{} in·lbf pulse of {} s on joint {} from {} s, added after the saturation clamp",
                num(disturbance.torque / IN_LBF),
                disturbance.duration,
                disturbance.joint + 1,
                disturbance.onset
            ),
            "docs/model.md §14.5",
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
    ]
}

/// Appendix C's readings: the sizing study's waveforms, amplitudes, rods and current, the
/// speed of Table C.2's torques, and the plant driven along the gait.
fn appendix_c(inputs: &Inputs) -> Vec<Interpretation> {
    let (study, c2_frequency) = (&inputs.study, inputs.c2_frequency);
    let g = &inputs.v.gait;
    vec![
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
            "the rods of the 1 in and 0.75 in bores of the study; what \"control current\" totals"
                .into(),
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
    ]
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

    /// The row on `topic`, as "what the thesis leaves open | fishdyn's choice".
    fn row(topic: &str) -> String {
        let rows = interpretations().unwrap();
        let (_, open, choice, _) = rows
            .iter()
            .find(|(t, ..)| *t == topic)
            .unwrap_or_else(|| panic!("no row `{topic}`"));
        format!("{open} | {choice}")
    }

    /// Asserts that the row on `topic` states `stated`.
    #[track_caller]
    fn states(topic: &str, stated: &str) {
        let text = row(topic);
        assert!(
            text.contains(stated),
            "`{stated}` not in the row `{topic}`: {text}"
        );
    }

    // Each number below is typed from docs/model.md, docs/hydraulics.md, the geometry file
    // or the thesis, or computed here independently of the code that prints it.

    #[test]
    fn water_density() {
        // geometry/vcuuv.toml's rho, docs/model.md §2.
        states("water density", "sea water, 1025 kg/m³");
    }

    #[test]
    fn forward_speed() {
        // 0.656 body lengths/s × 94.5 in × 0.0254 m/in = 1.575 m/s (docs/model.md §14.2).
        assert!((0.656_f64 * 94.5 * 0.0254 - 1.575).abs() < 5e-4);
        states(
            "forward speed U",
            "U = 0.656 body lengths/s at 1.0 Hz (Dewar and Graham), 1.575 m/s for the 94.5 in body",
        );
    }

    #[test]
    fn fin_amplitude_and_phase() {
        // docs/model.md §14.2: θ0 = −14.98° = −0.261 rad, ψ = 85°, the fin's 16°.
        assert!((-14.98_f64.to_radians() + 0.2615).abs() < 5e-4);
        states("caudal fin motion", "−14.98° (−0.261 rad)");
        states("caudal fin motion", "the fin joint swings §2.5's 16°");
        states("caudal fin motion", "ψ = 85°");
    }

    #[test]
    fn joint_amplitudes() {
        // docs/model.md §14.2's peaks of the calibrated gait.
        states(
            "joint amplitudes",
            "the chord fit of the calibrated wave (8.24°, 7.73°, 9.53°, 16.00° for the VCUUV)",
        );
    }

    #[test]
    fn assumed_rods() {
        // geometry/vcuuv.toml: rod = 0.5 (1.0 in bore) and 0.375 (0.75 in bore).
        states(
            "rods of the 1.0 and 0.75 in bores",
            "0.5 in and 0.375 in in the geometry file",
        );
    }

    #[test]
    fn actuator_limit_agreement() {
        states(
            "actuator limits u_max",
            "the moment arm of the 700 psi limits",
        );
        // By hand: 700 psi × (π/4) bore² × lateral offset (bores 1, 0.75, 0.5, 0.5 in; offsets
        // 2.3, 2.144, 1.19, 0.953 in) against the thesis's 1265, 661.8, 163.6, 131.0 in·lbf:
        // the largest difference is actuator 2's, 663.03 vs 661.8, 0.19 %.
        let area = |b: f64| std::f64::consts::FRAC_PI_4 * b * b;
        let ours = [
            700.0 * area(1.0) * 2.3,
            700.0 * area(0.75) * 2.144,
            700.0 * area(0.5) * 1.19,
            700.0 * area(0.5) * 0.953,
        ];
        let worst = ours
            .iter()
            .zip([1265.0, 661.8, 163.6, 131.0])
            .map(|(o, t)| 100.0 * (o - t).abs() / t)
            .fold(0.0, f64::max);
        let expected = format!("table within {worst:.1} %");
        assert_eq!(expected, "table within 0.2 %");
        states("actuator limits u_max", &expected);
    }

    #[test]
    fn integrator_weights() {
        // docs/model.md §7.
        states(
            "integrator LQR weights",
            "0.1 rad·s, with 0.1 rad and 0.1 rad/s",
        );
    }

    #[test]
    fn metrics_window() {
        // docs/model.md §8: 5 s runs.
        states("initial state and metrics window", "cover the whole 5 s");
    }

    #[test]
    fn sensor_noise() {
        // docs/model.md §8: 20 levels of a 12-bit converter over ±0.5 rad: 20 × 1/4096 rad.
        let levels = format!("{:.5}", 20.0 * 1.0 / 4096.0);
        assert_eq!(levels, "0.00488");
        states(
            "sensor noise",
            &format!(
                "20 levels of 12 bits over ±0.5 rad = {levels} rad, velocity noise 0.0079 rad/s"
            ),
        );
        states(
            "sensor noise",
            "resampled every 1 ms, seed 1998; high noise 0.02 rad and 0.2 rad/s",
        );
    }

    #[test]
    fn fin_disturbance() {
        // docs/model.md §8, thesis Fig. 3-13.
        states(
            "fin disturbance",
            "a +150 in·lbf pulse of 0.1 s on joint 4 from 2.5 s",
        );
    }

    #[test]
    fn model_error() {
        // Thesis §3.6.2: 25 % over and under.
        states("model error", "scaled by 1.25 or 0.75");
    }

    #[test]
    fn digital_controller() {
        // docs/model.md §8.
        states(
            "digital controller",
            "100 Hz zero-order hold, 12-bit quantizer over ±0.5 rad",
        );
    }

    /// The look-up table's bound h⁴/384 · max_i Σ_k (kω)⁴ |c_(i,k)|, h = T/256, computed here
    /// from a discrete Fourier transform of the exact chord fit's joint angles (1024 samples
    /// of one period, harmonics 1 to 64), not from the series the table reads; docs/model.md
    /// §8.3 and control/src/feedforward.rs state 5.0e-10 rad.
    #[test]
    fn feedforward_bound() {
        let v = Vehicle::vcuuv();
        let trajectory = JointTrajectory::from_gait(&v.links, &v.gait).unwrap();
        let chord = trajectory.chord_fit();
        let period = 1.0 / v.gait.frequency;
        let omega = 2.0 * std::f64::consts::PI * v.gait.frequency;
        let m = 1024;
        let samples: Vec<Vec<f64>> = (0..m)
            .map(|k| {
                chord
                    .shape(k as f64 / m as f64 * period)
                    .unwrap()
                    .relative_angles()
            })
            .collect();
        let n = samples[0].len();
        let fourth = (0..n)
            .map(|i| {
                (1..=64)
                    .map(|h| {
                        let (mut re, mut im) = (0.0, 0.0);
                        for (k, q) in samples.iter().enumerate() {
                            let phase = 2.0 * std::f64::consts::PI * (h * k) as f64 / m as f64;
                            re += q[i] * phase.cos();
                            im += q[i] * phase.sin();
                        }
                        // Amplitude of harmonic h: 2|X_h|/M.
                        let amplitude = 2.0 * re.hypot(im) / m as f64;
                        (h as f64 * omega).powi(4) * amplitude
                    })
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        let bound = (period / 256.0).powi(4) / 384.0 * fourth;
        assert!((bound / 5.0e-10 - 1.0).abs() < 0.02, "{bound:e}");
        states(
            "feedforward",
            &format!(
                "a 256-sample periodic cubic-Hermite table with exact slopes, within {} rad of the series",
                num(bound)
            ),
        );
    }

    #[test]
    fn appendix_c_lag_and_phase() {
        // Thesis C.3: 30° between joints; docs/hydraulics.md: ψ = 45°.
        states(
            "Appendix C waveforms and amplitudes",
            "sinusoids with 30.00° lag",
        );
        states(
            "Appendix C waveforms and amplitudes",
            "leading displacement by 45.00°",
        );
    }

    #[test]
    fn appendix_c_rods_and_pressure() {
        // docs/hydraulics.md: 3/8 in and 5/16 in rods; thesis Table C.2: 320 psi.
        states(
            "Appendix C rods and current",
            "0.375, 0.3125, 0.3125, 0.3125 in rods",
        );
        states("Appendix C rods and current", "let 320 psi drive");
    }

    #[test]
    fn table_c2_speed() {
        // docs/model.md §12.10: U · 0.5 Hz / 1.0 Hz with U = 0.656 × 94.5 in/s (thesis Table
        // C.2's 0.5 Hz): 0.656 × 94.5 × 0.0254 × 0.5 = 0.78730 m/s.
        let speed = 0.656 * 94.5 * 0.0254 * 0.5;
        assert!((speed - 0.7873_f64).abs() < 5e-5);
        states(
            "Table C.2's torques",
            "the speed scaled with the frequency, 0.7873 m/s at 0.5 Hz",
        );
    }
}
