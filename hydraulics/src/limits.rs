//! Actuator torque limits from the geometry (docs/model.md §7): the largest joint torque each
//! cylinder produces at a given supply pressure.
//!
//! docs/model.md §7 (thesis Table 3.x, the LQR's Bryson weights) gives 1265, 661.8, 163.6 and
//! 131.0 in·lbf at 700 psi, computed as pressure × full bore area × the constant moment arm
//! of Table 2.3 (the lateral offset of the distal attachment). [`ActuatorLimit::torque`]
//! reproduces that convention from the geometry file; the other fields give the exact
//! moment arm at rest (`|∂s/∂q|` at q = 0, see [`crate::piston`]) and the weaker direction
//! driven on the rod-side annulus, which a controller designer may prefer.

use geometry::Vehicle;

use crate::error::{HydraulicsError, positive};
use crate::piston::{Piston, areas};

/// Full bore (piston) area `(π/4) bore²`, m², of a cylinder of diameter `bore` (m).
pub fn bore_area(bore: f64) -> f64 {
    std::f64::consts::FRAC_PI_4 * bore * bore
}

/// docs/model.md §7's actuator limit `u_max = P · (π/4) bore² · |y|`, N·m: supply pressure
/// `pressure` (Pa) on the full bore of diameter `bore` (m) at the constant moment arm `arm`
/// (m, the distal attachment's lateral offset |y|). The one place this formula is written:
/// [`actuator_limits`] and `control::actuator::ActuatorLimits::from_hydraulics` both call it.
pub fn torque_limit(pressure: f64, bore: f64, arm: f64) -> f64 {
    pressure * bore_area(bore) * arm
}

/// The torque capacity of one actuator at one supply pressure, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimit {
    /// 1-based joint number.
    pub joint: usize,
    /// Supply pressure the limits are computed at, Pa.
    pub pressure: f64,
    /// Full bore (piston) area, m².
    pub bore_area: f64,
    /// Rod-side annulus area, m².
    pub annulus_area: f64,
    /// The thesis's constant moment arm: the distal attachment's lateral offset, m.
    pub lateral_offset: f64,
    /// The exact moment arm at rest, `|∂s/∂q|` at q = 0, m.
    pub moment_arm_at_rest: f64,
    /// docs/model.md §7's limit: pressure × bore area × lateral offset, N·m.
    pub torque: f64,
    /// Pressure × bore area × exact moment arm at rest, N·m.
    pub torque_exact: f64,
    /// Pressure × annulus area × exact moment arm at rest (the weaker direction), N·m.
    pub torque_annulus: f64,
}

/// The actuator limits of `vehicle`'s plant at supply pressure `pressure` (Pa), one per
/// joint. Use `vehicle.hydraulics`' own `system_pressure` for the plant as built.
///
/// Fails if the vehicle has no plant, the pressure is not positive, or a cylinder is
/// degenerate.
pub fn actuator_limits(
    vehicle: &Vehicle,
    pressure: f64,
) -> Result<Vec<ActuatorLimit>, HydraulicsError> {
    let pressure = positive("supply pressure", pressure)?;
    let pistons = Piston::for_vehicle(vehicle)?;
    let plant = vehicle
        .hydraulics
        .as_ref()
        .ok_or_else(|| HydraulicsError::NoPlant(vehicle.name.clone()))?;
    pistons
        .iter()
        .zip(&plant.cylinders)
        .map(|(piston, cylinder)| {
            let (bore_area, annulus_area) = areas(piston.joint(), cylinder.bore, cylinder.rod)?;
            let arm = piston.moment_arm(0.0)?.abs();
            Ok(ActuatorLimit {
                joint: piston.joint(),
                pressure,
                bore_area,
                annulus_area,
                lateral_offset: piston.lateral_offset(),
                moment_arm_at_rest: arm,
                torque: torque_limit(pressure, cylinder.bore, piston.lateral_offset()),
                torque_exact: pressure * bore_area * arm,
                torque_annulus: pressure * annulus_area * arm,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::units::{IN_LBF, PSI};

    /// docs/model.md §7: u_max at 700 psi = 1265, 661.8, 163.6, 131.0 in·lbf, held here to 0.5 %,
    /// since the thesis rounded its inputs: actuator 2 comes out 663.0
    /// in·lbf from 700 · π/4 · 0.75² · 2.144 (0.18 % above the printed 661.8), the others
    /// within 0.05 %.
    #[test]
    fn limits_reproduce_model_section_7_to_half_a_percent() {
        let v = Vehicle::vcuuv();
        let limits = actuator_limits(&v, 700.0 * PSI).unwrap();
        let printed = [1265.0, 661.8, 163.6, 131.0];
        assert_eq!(limits.len(), 4);
        for (l, p) in limits.iter().zip(printed) {
            let got = l.torque / IN_LBF;
            assert!(
                ((got - p) / p).abs() < 0.005,
                "joint {}: {got} vs {p}",
                l.joint
            );
        }
    }

    /// The exact arm differs from the lateral offset only where the piston is inclined to
    /// its link: cylinders 1 and 2 are parallel to their links (equal y at both ends), 3 and
    /// 4 are not (the ratio is cos of the inclination, hand-computed from Table 2.3:
    /// 9.35/|(9.35, 0.31)| and 9.23/|(9.23, 0.953)|). The annulus limit is the exact one
    /// scaled by the area ratio 1 − (rod/bore)².
    #[test]
    fn exact_and_annulus_limits_follow_from_the_inclination_and_the_rod() {
        let v = Vehicle::vcuuv();
        let h = v.hydraulics.as_ref().unwrap();
        let limits = actuator_limits(&v, h.system_pressure).unwrap();
        let cosines = [
            1.0,
            1.0,
            9.35 / 9.35f64.hypot(0.31),
            9.23 / 9.23f64.hypot(0.953),
        ];
        for ((l, c), cyl) in limits.iter().zip(cosines).zip(&h.cylinders) {
            assert!((l.torque_exact / l.torque - c).abs() < 1e-12);
            let ratio = 1.0 - (cyl.rod / cyl.bore).powi(2);
            assert!((l.torque_annulus / l.torque_exact - ratio).abs() < 1e-12);
        }
    }

    #[test]
    fn missing_plant_and_bad_pressure_are_errors() {
        let mut v = Vehicle::vcuuv();
        assert!(actuator_limits(&v, 0.0).is_err());
        assert!(actuator_limits(&v, f64::NAN).is_err());
        v.hydraulics = None;
        assert!(matches!(
            actuator_limits(&v, 1e6),
            Err(HydraulicsError::NoPlant(_))
        ));
    }
}
