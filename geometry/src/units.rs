//! Conversion factors from the thesis's US customary units to SI (docs/model.md §1).
//!
//! Each constant is the number of SI units in one unit of the named quantity, so a value
//! `v` in that unit is `v * CONSTANT` in SI and an SI value `w` is `w / CONSTANT` in it.
//!
//! The factors are built from the exact international definitions (1 in = 0.0254 m,
//! 1 lbm = 0.45359237 kg, standard gravity 9.80665 m/s², 1 US gallon = 231 in³) rather than
//! copied as rounded decimals, so that derived units are mutually consistent
//! (`PSI == LBF / (INCH * INCH)` holds to the last bit of the arithmetic). docs/model.md §1
//! prints them rounded to 7–14 significant figures; the tests check that every constant
//! agrees with that table to the precision printed there.

/// Standard acceleration of gravity g₀, m/s² (exact by definition, CGPM 1901).
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// One pound-mass in kilograms: 1 lbm = 0.45359237 kg (exact).
pub const LBM: f64 = 0.45359237;

/// One inch in metres: 1 in = 0.0254 m (exact).
pub const INCH: f64 = 0.0254;

/// One pound-mass square inch (moment of inertia) in kg·m²: 1 lbm·in² ≈ 2.926397e-4 kg·m².
pub const LBM_IN2: f64 = LBM * INCH * INCH;

/// One pound-force in newtons: 1 lbf = 1 lbm × g₀ = 4.4482216152605 N (exact).
pub const LBF: f64 = LBM * STANDARD_GRAVITY;

/// One inch pound-force (torque) in newton metres: 1 in·lbf ≈ 0.112984829 N·m.
pub const IN_LBF: f64 = INCH * LBF;

/// One pound-force per square inch in pascals: 1 psi ≈ 6894.757 Pa.
pub const PSI: f64 = LBF / (INCH * INCH);

/// One US gallon per minute in m³/s: 1 gpm = 231 in³ / 60 s ≈ 6.30901964e-5 m³/s.
pub const GPM: f64 = 231.0 * INCH * INCH * INCH / 60.0;

/// The gravitational constant g_c of the lbm–lbf system, in (lbm·in/s²)/lbf:
/// g_c = g₀ / (1 in) ≈ 386.0886. A torque computed in lbm·in²/s² (mass in lbm, lengths in
/// inches) divided by `G_C` is in in·lbf. Dimensionless with respect to SI: it only
/// converts between two non-SI systems.
pub const G_C: f64 = STANDARD_GRAVITY / INCH;

/// One degree in radians: π/180.
pub const DEGREE: f64 = std::f64::consts::PI / 180.0;

/// One milliampere in amperes: 1e-3 A.
pub const MILLIAMPERE: f64 = 1e-3;

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative difference |a − b| / |b|.
    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    /// Every factor agrees with the rounded value printed in docs/model.md §1. The tolerance is
    /// half a unit in the last printed digit, relative to the printed value: e.g.
    /// 2.926397e-4 is printed to 7 significant figures, so the exact value may differ by
    /// up to 0.5e-10 absolute, i.e. 1.7e-7 relative.
    #[test]
    fn factors_match_model_table() {
        let table = [
            ("lbm", LBM, 0.45359237, 0.5e-8),
            ("in", INCH, 0.0254, 0.5e-4),
            ("lbm*in^2", LBM_IN2, 2.926397e-4, 0.5e-10),
            ("lbf", LBF, 4.4482216152605, 0.5e-13),
            ("in*lbf", IN_LBF, 0.112984829, 0.5e-9),
            ("psi", PSI, 6894.757, 0.5e-3),
            ("gpm", GPM, 6.30901964e-5, 0.5e-13),
            ("g_c", G_C, 386.0886, 0.5e-4),
        ];
        for (name, value, printed, half_ulp) in table {
            assert!(
                (value - printed).abs() <= half_ulp,
                "{name}: {value} vs docs/model.md {printed}"
            );
        }
    }

    /// Torque consistency (docs/model.md §1): m [lbm] · r² [in²] · α [1/s²] / g_c is in in·lbf,
    /// and must equal the same torque computed in SI and converted with IN_LBF. Both sides
    /// are products of the same exact definitions, so only rounding (≈1e-16) separates them.
    #[test]
    fn g_c_converts_lbm_in2_per_s2_to_in_lbf() {
        let (m_lbm, r_in, alpha) = (58.6, 5.01, 3.0);
        let torque_in_lbf = m_lbm * r_in * r_in * alpha / G_C;
        let torque_si = (m_lbm * LBM) * (r_in * INCH).powi(2) * alpha;
        assert!(rel(torque_si / IN_LBF, torque_in_lbf) < 1e-14);
    }

    /// Derived units are the products of base units (within rounding, 1e-15 relative).
    #[test]
    fn derived_units_are_consistent() {
        assert!(rel(PSI * INCH * INCH, LBF) < 1e-15);
        assert!(rel(IN_LBF, LBF * INCH) < 1e-15);
        // 1 US gallon is 3.785411784 L exactly.
        assert!(rel(GPM * 60.0, 3.785411784e-3) < 1e-15);
        assert!(rel(180.0 * DEGREE, std::f64::consts::PI) < 1e-15);
    }
}
