//! Every reading fishdyn makes where the thesis is ambiguous or silent, in one table: what
//! the thesis leaves open, what fishdyn does, and where the choice is argued.

use super::document::{Document, Table};

/// One interpretation: `(topic, what the thesis leaves open, fishdyn's choice, where argued)`.
pub type Interpretation = (&'static str, &'static str, &'static str, &'static str);

/// The catalogue, in the order of the report's sections.
pub const INTERPRETATIONS: [Interpretation; 22] = [
    (
        "depth profile s(x)",
        "the hull-envelope data behind the added mass are not in the scan",
        "an estimate from yellowfin-tuna proportions pinned to the VCUUV's 19.54 in maximum depth \
         (`[depth]` of the geometry file); a geometry file can replace it",
        "docs/model.md §2",
    ),
    (
        "water density",
        "not stated",
        "sea water, 1025 kg/m³",
        "docs/model.md §2",
    ),
    (
        "units of a(x) = c1 x + c2 x²",
        "the units of x and a are not given",
        "x and a in inches aft of joint 1, c1 dimensionless, c2 in 1/in: the only reading that \
         reproduces Table 2.1's tip amplitude",
        "docs/model.md §3",
    ),
    (
        "forward speed U",
        "Table 2.1's Strouhal number is inconsistent with its own frequency and amplitude",
        "U = 0.656 body lengths/s at 1.0 Hz (Dewar and Graham), 1.433 m/s for the 86 in body",
        "docs/model.md §3",
    ),
    (
        "caudal fin motion",
        "the fin's pitch amplitude and phase convention are not defined unambiguously",
        "θ0 is the amplitude of the fin's absolute angle, −17.19° (−0.300 rad), chosen so the tip \
         reproduces Table 2.1's 0.115 body-length excursion; φ = (π − k x_p) + ψ with ψ = 85°, \
         the middle of 75–95°; α_max is reported as a diagnostic",
        "docs/model.md §3",
    ),
    (
        "joint amplitudes",
        "the text says \"7–10° and 16°\"; the chord fit of Table 2.1's wave gives less at joints 1–3",
        "the chord fit (1.52°, 3.70°, 6.14°, 16.47° for the VCUUV), both printed",
        "docs/model.md §3",
    ),
    (
        "hydraulic attachment points",
        "Table 2.3 does not say which body each point is fixed to",
        "A on the bridge, B on link 1; C on link 1, D on link 2; E on link 2, F on link 3; G on \
         link 3, H on link 4, each in its body's frame",
        "docs/model.md §9",
    ),
    (
        "rods of the 1.0 and 0.75 in bores",
        "only the 0.5 in bore's 0.243 in rod is given",
        "0.5 in and 0.375 in in the geometry file (rod/bore about 1/2, as Appendix C's)",
        "geometry/vcuuv.toml",
    ),
    (
        "cylinder orientation",
        "\"alternating\", without the first",
        "hip bore-proximal, then alternating (the totals are the same either way)",
        "docs/hydraulics.md",
    ),
    (
        "actuator limits u_max",
        "the moment arm of the 700 psi limits",
        "pressure × bore area × lateral offset of the distal attachment (reproduces the thesis's \
         table within 0.2 %); the exact arm and the annulus side are reported beside it",
        "docs/model.md §7",
    ),
    (
        "thesis gains",
        "the OCR order of K_prop and K_deriv is uncertain",
        "rows = actuators, columns = joint errors, as docs/model.md §8 reads them; compared, never used",
        "docs/model.md §8",
    ),
    (
        "integrator LQR weights",
        "the integral-error bound's units",
        "0.1 rad·s, with 0.1 rad and 0.1 rad/s for the other states",
        "docs/model.md §7",
    ),
    (
        "initial state and metrics window",
        "not stated; Fig. 3-10 shows nominal errors on a 10⁻⁴ scale over the whole run",
        "runs start on the desired trajectory and the metrics cover the whole 5 s \
         (`fishdyn simulate --start rest` starts at rest and excludes the first cycle)",
        "docs/control.md",
    ),
    (
        "feedforward",
        "\"may be precomputed into a periodic look-up table\"",
        "a 256-sample periodic cubic-Hermite table with exact slopes, 3·10⁻¹⁰ rad from the series",
        "docs/control.md",
    ),
    (
        "sensor noise",
        "\"about 20 quantization levels\" of a converter whose range is not given",
        "uniform noise of 20 levels of 12 bits over ±0.5 rad = 0.00488 rad, velocity noise ten \
         times that in rad/s, resampled every 1 ms, seed 1998; high noise 0.02 rad and 0.2 rad/s",
        "docs/model.md §8",
    ),
    (
        "fin disturbance",
        "the timing of the 150 in·lbf disturbance (Fig. 3-13 shows it rising)",
        "a +150 in·lbf step on joint 4 from 2.5 s, added after the saturation clamp",
        "docs/model.md §8",
    ),
    (
        "model error",
        "which matrices are 25 % off and whether the gains follow",
        "M, Ω and E of the controller's model all scaled by 1.25 or 0.75, the gains redesigned on \
         the scaled model (the designer knows only that model)",
        "docs/control.md",
    ),
    (
        "nonlinear plant",
        "not simulated in the thesis",
        "full Lagrange H(q), h(q, q̇) plus the discrete EBT loads Λq̈ + Ωq̇ + Eq",
        "docs/control.md",
    ),
    (
        "digital controller",
        "not simulated (\"may have a significant effect\")",
        "100 Hz zero-order hold, 12-bit quantizer over ±0.5 rad, velocity by backward difference, \
         with saturation",
        "docs/model.md §8",
    ),
    (
        "Appendix C waveforms and amplitudes",
        "the joint amplitudes and the torque–motion phase of the sizing study",
        "sinusoids with 30° lag; amplitudes the peak joint angles of the default gait; torque \
         leading displacement by 45° (the efficiency depends almost only on this phase)",
        "docs/hydraulics.md",
    ),
    (
        "Appendix C rods and current",
        "the rods of the 1 in and 0.75 in bores of the study; what \"control current\" totals",
        "3/8 in and 5/16 in rods (the largest that let 320 psi drive the stated torques); the \
         total Σ|I| of the four valves, as Fig. C-6 plots",
        "docs/hydraulics.md",
    ),
    (
        "plant along the gait",
        "the thesis sizes the plant on estimated torques, not on a closed-loop run",
        "the computed-torque feedforward τ = M q̈ + Ω q̇ + E q along the desired motion",
        "docs/hydraulics.md",
    ),
];

/// Writes the interpretations section.
pub fn section(doc: &mut Document) {
    doc.heading(2, "8. Interpretations where the thesis is ambiguous");
    doc.paragraph(
        "Each reading is marked **Interpretation** in `docs/model.md` or argued in the \
         document named; every number in this report follows from them.",
    );
    let mut table = Table::new(
        "Interpretations and choices",
        &["topic", "the thesis leaves open", "fishdyn", "argued in"],
    );
    for (topic, open, choice, source) in INTERPRETATIONS {
        table.row(vec![
            topic.to_owned(),
            open.to_owned(),
            choice.to_owned(),
            format!("`{source}`"),
        ]);
    }
    doc.table(table);
}
