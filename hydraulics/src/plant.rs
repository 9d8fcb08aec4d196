//! The hydraulic plant along a motion history (docs/model.md §9, thesis §2.4 and Appendix C):
//! from joint angles, rates and torques to piston force, chamber pressure, flow, valve
//! pressure drop, servovalve current, power and efficiency, with every instant flagged
//! where the request exceeds the supply pressure or the valve's current range.
//!
//! **Model, per cylinder i and instant** (all SI):
//!
//! * kinematics from [`crate::piston`]: extension `s`, rate `ṡ = (∂s/∂q) q̇`, moment arm
//!   `∂s/∂q`;
//! * force along the extension `F = τ / (∂s/∂q)` (virtual work, so `F ṡ = τ q̇`);
//! * the driving chamber by the direction of motion and the orientation: a bore-proximal
//!   cylinder extends on the bore side and retracts on the rod-side annulus, a rod-proximal
//!   one the other way round (`ṡ = 0` counts as extending);
//! * chamber pressure `P = F·sign(ṡ) / A` over that chamber's area `A`: the pressure the
//!   supply must hold in the driving chamber, return side at zero gauge. It is negative
//!   when the load drives the piston (torque against motion); the thesis keeps that
//!   simplification (its Fig. C-2 shows negative cylinder pressures), and so does this model;
//! * flow `f = A ṡ` (signed with the motion; the supply delivers `|f|`);
//! * valve drop `ΔP = P_sys − P` (the two add up to the header pressure, Fig. C-2);
//! * servovalve current by Darcy's orifice law, flow ∝ spool opening × √ΔP:
//!   `I = (f / K) √(ΔP_ref / ΔP)`, K the valve gain at the reference drop `ΔP_ref`
//!   (signed with the flow). Where `ΔP ≤ 0` no opening delivers the flow: the current is
//!   `None` and the instant is flagged **over pressure**; `|I|` above the rated current is
//!   flagged **over current**;
//! * power: in `P_sys Σ|f|`, out `Σ F ṡ` (= Σ P |f|), valve loss `Σ ΔP |f|`, so
//!   in = out + loss exactly; efficiency out / in.

use geometry::{Hydraulics, Orientation, Vehicle};

use crate::error::{HydraulicsError, finite, positive};
use crate::piston::{Piston, areas};

/// Which side of the piston the supply drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chamber {
    /// The full bore area.
    Bore,
    /// The rod-side annulus.
    Annulus,
}

/// One cylinder's hydraulic sizes and mounting, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator {
    /// Full bore area, m² (> 0).
    pub bore_area: f64,
    /// Rod-side annulus area, m² (> 0, ≤ bore area).
    pub annulus_area: f64,
    /// Mounting orientation: which chamber extends the piston.
    pub orientation: Orientation,
}

impl Actuator {
    /// The actuator of a cylinder with `bore` and `rod` diameters (m) mounted `orientation`;
    /// `joint` (1-based) only names it in errors.
    pub fn new(
        joint: usize,
        bore: f64,
        rod: f64,
        orientation: Orientation,
    ) -> Result<Self, HydraulicsError> {
        let (bore_area, annulus_area) = areas(joint, bore, rod)?;
        Ok(Self {
            bore_area,
            annulus_area,
            orientation,
        })
    }

    /// The chamber the supply drives when the piston moves at rate `rate` (m/s).
    pub fn chamber(&self, rate: f64) -> Chamber {
        let extending = rate >= 0.0;
        match (self.orientation, extending) {
            (Orientation::BoreProximal, true) | (Orientation::RodProximal, false) => Chamber::Bore,
            _ => Chamber::Annulus,
        }
    }

    /// Effective area of `chamber`, m².
    pub fn area(&self, chamber: Chamber) -> f64 {
        match chamber {
            Chamber::Bore => self.bore_area,
            Chamber::Annulus => self.annulus_area,
        }
    }
}

/// The servovalves and the supply, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Supply {
    /// Header (supply) pressure P_sys, Pa (> 0).
    pub pressure: f64,
    /// Valve flow gain K = flow / current at the reference drop, (m³/s)/A (> 0).
    pub valve_gain: f64,
    /// Reference valve drop ΔP_ref at which K is rated, Pa (> 0).
    pub reference_pressure: f64,
    /// Rated maximum valve current, A (> 0).
    pub max_current: f64,
}

impl Supply {
    /// Checks every value is finite and positive.
    pub fn new(
        pressure: f64,
        valve_gain: f64,
        reference_pressure: f64,
        max_current: f64,
    ) -> Result<Self, HydraulicsError> {
        Ok(Self {
            pressure: positive("system pressure", pressure)?,
            valve_gain: positive("valve gain", valve_gain)?,
            reference_pressure: positive("valve reference pressure", reference_pressure)?,
            max_current: positive("valve maximum current", max_current)?,
        })
    }

    /// The supply of a geometry file's `[hydraulics]` table.
    pub fn of(plant: &Hydraulics) -> Result<Self, HydraulicsError> {
        Self::new(
            plant.system_pressure,
            plant.valve_gain,
            plant.valve_reference_pressure,
            plant.valve_max_current,
        )
    }
}

/// One cylinder at one instant, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CylinderState {
    /// Piston extension from its length at q = 0, m.
    pub extension: f64,
    /// Extension rate ṡ, m/s.
    pub rate: f64,
    /// Signed moment arm ∂s/∂q, m.
    pub moment_arm: f64,
    /// Joint torque asked of the actuator, N·m.
    pub torque: f64,
    /// Piston force along the extension, N.
    pub force: f64,
    /// The chamber the supply drives.
    pub chamber: Chamber,
    /// Its area, m².
    pub area: f64,
    /// Pressure in the driving chamber, Pa (negative when the load drives the piston).
    pub pressure: f64,
    /// Flow A ṡ, m³/s, signed with the motion; the supply delivers its magnitude.
    pub flow: f64,
    /// Pressure drop across the servovalve P_sys − P, Pa.
    pub valve_drop: f64,
    /// Servovalve current, A, signed with the flow; `None` where the drop is not positive.
    pub current: Option<f64>,
    /// Mechanical output power F ṡ, W.
    pub power: f64,
    /// Power throttled in the valve ΔP |f|, W.
    pub valve_loss: f64,
    /// The chamber pressure reaches or exceeds the supply pressure.
    pub over_pressure: bool,
    /// |current| exceeds the valve's rated current.
    pub over_current: bool,
}

impl CylinderState {
    /// The hydraulic state of `actuator` fed by `supply` when its piston is at `extension`
    /// (m) moving at `rate` (m/s) through moment arm `moment_arm` (m, signed ∂s/∂q) and must
    /// produce joint torque `torque` (N·m). `joint` and `sample` (1-based) name the error.
    ///
    /// Fails on non-finite input, or a zero moment arm with a non-zero torque.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        actuator: &Actuator,
        supply: &Supply,
        extension: f64,
        rate: f64,
        moment_arm: f64,
        torque: f64,
        joint: usize,
        sample: usize,
    ) -> Result<Self, HydraulicsError> {
        for (what, v) in [
            ("extension", extension),
            ("rate", rate),
            ("moment arm", moment_arm),
            ("torque", torque),
        ] {
            if !v.is_finite() {
                return Err(HydraulicsError::History {
                    sample,
                    problem: format!("cylinder {joint} {what} is {v}, not a finite number"),
                });
            }
        }
        let force = if moment_arm == 0.0 {
            if torque != 0.0 {
                return Err(HydraulicsError::ZeroMomentArm {
                    cylinder: joint,
                    sample,
                    torque,
                });
            }
            0.0
        } else {
            torque / moment_arm
        };
        let chamber = actuator.chamber(rate);
        let area = actuator.area(chamber);
        let direction = if rate >= 0.0 { 1.0 } else { -1.0 };
        let pressure = direction * force / area;
        let flow = area * rate;
        let valve_drop = supply.pressure - pressure;
        let current = (valve_drop > 0.0)
            .then(|| flow / supply.valve_gain * (supply.reference_pressure / valve_drop).sqrt());
        let over_current = current.is_some_and(|i| i.abs() > supply.max_current);
        let state = Self {
            extension,
            rate,
            moment_arm,
            torque,
            force,
            chamber,
            area,
            pressure,
            flow,
            valve_drop,
            current,
            power: force * rate,
            valve_loss: valve_drop * flow.abs(),
            over_pressure: valve_drop <= 0.0,
            over_current,
        };
        let all_finite = [
            force,
            pressure,
            flow,
            valve_drop,
            state.power,
            state.valve_loss,
        ]
        .iter()
        .chain(current.as_ref())
        .all(|v| v.is_finite());
        if all_finite {
            Ok(state)
        } else {
            Err(HydraulicsError::History {
                sample,
                problem: format!(
                    "cylinder {joint}: the request overflows (force {force} N, pressure {pressure} Pa)"
                ),
            })
        }
    }
}

/// The whole plant at one instant, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Instant {
    /// Time, s.
    pub t: f64,
    /// One state per cylinder, in joint order.
    pub cylinders: Vec<CylinderState>,
    /// Total flow drawn from the supply Σ|f|, m³/s.
    pub total_flow: f64,
    /// Total servovalve current Σ|I|, A; `None` if any valve's drop is not positive.
    pub total_current: Option<f64>,
    /// Hydraulic input power P_sys Σ|f|, W.
    pub power_in: f64,
    /// Mechanical output power Σ F ṡ, W.
    pub power_out: f64,
    /// Power throttled in the valves Σ ΔP |f|, W (= input − output).
    pub valve_loss: f64,
}

impl Instant {
    /// Combines the cylinders' states at time `t` (s) into the plant's totals.
    pub fn new(t: f64, cylinders: Vec<CylinderState>, supply: &Supply) -> Self {
        let total_flow = cylinders.iter().map(|c| c.flow.abs()).sum::<f64>();
        let total_current = cylinders
            .iter()
            .map(|c| c.current.map(f64::abs))
            .sum::<Option<f64>>();
        Self {
            t,
            total_flow,
            total_current,
            power_in: supply.pressure * total_flow,
            power_out: cylinders.iter().map(|c| c.power).sum(),
            valve_loss: cylinders.iter().map(|c| c.valve_loss).sum(),
            cylinders,
        }
    }

    /// Instantaneous efficiency output / input; `None` when no flow is drawn.
    pub fn efficiency(&self) -> Option<f64> {
        (self.power_in > 0.0).then(|| self.power_out / self.power_in)
    }

    /// Some cylinder asks for at least the supply pressure.
    pub fn over_pressure(&self) -> bool {
        self.cylinders.iter().any(|c| c.over_pressure)
    }

    /// Some valve needs more than its rated current.
    pub fn over_current(&self) -> bool {
        self.cylinders.iter().any(|c| c.over_current)
    }
}

/// Peak and time-averaged values over a run, SI. Averages are time averages (trapezoidal
/// rule over the samples' times); a single sample is its own average.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Time spanned by the samples, s.
    pub duration: f64,
    /// Number of instants.
    pub samples: usize,
    /// Peak total flow Σ|f|, m³/s.
    pub flow_peak: f64,
    /// Mean total flow, m³/s.
    pub flow_mean: f64,
    /// Peak total current Σ|I| over the instants where it is defined, A (0 if none).
    pub current_peak: f64,
    /// Mean total current over the instants where it is defined, A (0 if none).
    pub current_mean: f64,
    /// Peak input power, W.
    pub power_in_peak: f64,
    /// Mean input power, W.
    pub power_in_mean: f64,
    /// Peak output power, W.
    pub power_out_peak: f64,
    /// Mean output power, W.
    pub power_out_mean: f64,
    /// Mean valve loss, W.
    pub valve_loss_mean: f64,
    /// Mean efficiency: mean output over mean input power; `None` if no flow is drawn.
    pub efficiency: Option<f64>,
    /// Per cylinder: peak |flow|, m³/s.
    pub cylinder_flow_peak: Vec<f64>,
    /// Per cylinder: peak |current| where defined, A.
    pub cylinder_current_peak: Vec<f64>,
    /// Per cylinder: highest chamber pressure, Pa.
    pub cylinder_pressure_peak: Vec<f64>,
    /// Per cylinder: lowest valve drop, Pa.
    pub cylinder_valve_drop_min: Vec<f64>,
    /// Per cylinder: peak |force|, N.
    pub cylinder_force_peak: Vec<f64>,
    /// Instants where some chamber pressure reaches the supply pressure.
    pub over_pressure_samples: usize,
    /// Instants where some valve current exceeds its rating.
    pub over_current_samples: usize,
    /// Time of the first flagged instant (either flag), s.
    pub first_flag: Option<f64>,
}

/// Time average of `values` sampled at `t` (trapezoidal rule).
fn time_mean(t: &[f64], values: &[f64]) -> f64 {
    match values.len() {
        0 => 0.0,
        1 => values[0],
        _ => {
            let span = t[t.len() - 1] - t[0];
            let area: f64 = t
                .windows(2)
                .zip(values.windows(2))
                .map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0]))
                .sum();
            area / span
        }
    }
}

/// Largest of non-negative values (0 for none).
fn peak(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, f64::max)
}

/// Largest of signed values (0 for none).
fn signed_peak(values: &[f64]) -> f64 {
    values.iter().copied().reduce(f64::max).unwrap_or(0.0)
}

impl Summary {
    /// Summarises `instants` (at least one, times strictly increasing).
    pub fn of(instants: &[Instant]) -> Self {
        let t: Vec<f64> = instants.iter().map(|i| i.t).collect();
        let series = |f: &dyn Fn(&Instant) -> f64| -> Vec<f64> { instants.iter().map(f).collect() };
        let flow = series(&|i| i.total_flow);
        let power_in = series(&|i| i.power_in);
        let power_out = series(&|i| i.power_out);
        let loss = series(&|i| i.valve_loss);
        let (current_t, current): (Vec<f64>, Vec<f64>) = instants
            .iter()
            .filter_map(|i| i.total_current.map(|c| (i.t, c)))
            .unzip();
        let n = instants.first().map_or(0, |i| i.cylinders.len());
        let per = |f: &dyn Fn(&CylinderState) -> f64, fold: fn(f64, f64) -> f64, init: f64| {
            (0..n)
                .map(|k| instants.iter().map(|i| f(&i.cylinders[k])).fold(init, fold))
                .collect::<Vec<f64>>()
        };
        let power_in_mean = time_mean(&t, &power_in);
        let power_out_mean = time_mean(&t, &power_out);
        Self {
            duration: t.last().zip(t.first()).map_or(0.0, |(b, a)| b - a),
            samples: instants.len(),
            flow_peak: peak(flow.iter().copied()),
            flow_mean: time_mean(&t, &flow),
            current_peak: peak(current.iter().copied()),
            current_mean: time_mean(&current_t, &current),
            power_in_peak: peak(power_in.iter().copied()),
            power_in_mean,
            power_out_peak: signed_peak(&power_out),
            power_out_mean,
            valve_loss_mean: time_mean(&t, &loss),
            efficiency: (power_in_mean > 0.0).then(|| power_out_mean / power_in_mean),
            cylinder_flow_peak: per(&|c| c.flow.abs(), f64::max, 0.0),
            cylinder_current_peak: per(&|c| c.current.map_or(0.0, f64::abs), f64::max, 0.0),
            cylinder_pressure_peak: per(&|c| c.pressure, f64::max, f64::NEG_INFINITY),
            cylinder_valve_drop_min: per(&|c| c.valve_drop, f64::min, f64::INFINITY),
            cylinder_force_peak: per(&|c| c.force.abs(), f64::max, 0.0),
            over_pressure_samples: instants.iter().filter(|i| i.over_pressure()).count(),
            over_current_samples: instants.iter().filter(|i| i.over_current()).count(),
            first_flag: instants
                .iter()
                .find(|i| i.over_pressure() || i.over_current())
                .map(|i| i.t),
        }
    }
}

/// A torque and motion history: per sample a time and per joint an angle, a rate and a
/// torque, SI (s, rad, rad/s, N·m). Times must be strictly increasing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    /// Sample times, s.
    pub t: Vec<f64>,
    /// Relative joint angles per sample, rad.
    pub q: Vec<Vec<f64>>,
    /// Joint rates per sample, rad/s.
    pub qd: Vec<Vec<f64>>,
    /// Joint torques per sample, N·m.
    pub tau: Vec<Vec<f64>>,
}

impl History {
    /// Checks the shape (`joints` values per field and sample, equal sample counts, at least
    /// one sample), finiteness and strictly increasing time.
    pub fn validate(&self, joints: usize) -> Result<(), HydraulicsError> {
        let n = self.t.len();
        if n == 0 {
            return Err(HydraulicsError::History {
                sample: 0,
                problem: "the history has no samples".into(),
            });
        }
        for (name, field) in [("q", &self.q), ("qd", &self.qd), ("tau", &self.tau)] {
            if field.len() != n {
                return Err(HydraulicsError::History {
                    sample: field.len().min(n) + 1,
                    problem: format!("{} values of {name} for {n} times", field.len()),
                });
            }
            for (k, row) in field.iter().enumerate() {
                if row.len() != joints {
                    return Err(HydraulicsError::History {
                        sample: k + 1,
                        problem: format!("{name} has {} values for {joints} joints", row.len()),
                    });
                }
                if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                    return Err(HydraulicsError::History {
                        sample: k + 1,
                        problem: format!("{name} value {v} is not a finite number"),
                    });
                }
            }
        }
        if let Some(k) = self.t.iter().position(|t| !t.is_finite()) {
            return Err(HydraulicsError::History {
                sample: k + 1,
                problem: format!("time {} is not a finite number", self.t[k]),
            });
        }
        for (k, w) in self.t.windows(2).enumerate() {
            if w[1] <= w[0] {
                return Err(HydraulicsError::History {
                    sample: k + 2,
                    problem: format!("time {} s does not follow {} s", w[1], w[0]),
                });
            }
        }
        Ok(())
    }
}

/// A run of the plant along a history: every instant and their summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The plant at every sample.
    pub instants: Vec<Instant>,
    /// Peaks and averages.
    pub summary: Summary,
}

/// The hydraulic plant of one vehicle: its pistons' kinematics, actuators and supply.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    pistons: Vec<Piston>,
    actuators: Vec<Actuator>,
    supply: Supply,
}

impl Plant {
    /// The plant described by `vehicle`'s `[hydraulics]` table.
    pub fn new(vehicle: &Vehicle) -> Result<Self, HydraulicsError> {
        let pistons = Piston::for_vehicle(vehicle)?;
        let plant = vehicle
            .hydraulics
            .as_ref()
            .ok_or_else(|| HydraulicsError::NoPlant(vehicle.name.clone()))?;
        let actuators = plant
            .cylinders
            .iter()
            .enumerate()
            .map(|(k, c)| Actuator::new(k + 1, c.bore, c.rod, c.orientation))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            pistons,
            actuators,
            supply: Supply::of(plant)?,
        })
    }

    /// Number of joints (cylinders).
    pub fn joints(&self) -> usize {
        self.pistons.len()
    }

    /// The pistons' kinematics, in joint order.
    pub fn pistons(&self) -> &[Piston] {
        &self.pistons
    }

    /// The actuators, in joint order.
    pub fn actuators(&self) -> &[Actuator] {
        &self.actuators
    }

    /// The supply and valves.
    pub fn supply(&self) -> &Supply {
        &self.supply
    }

    /// The plant at time `t` (s) with joint angles `q` (rad), rates `qd` (rad/s) and torques
    /// `tau` (N·m), one per joint; `sample` (1-based) names errors.
    pub fn instant(
        &self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        sample: usize,
    ) -> Result<Instant, HydraulicsError> {
        let n = self.joints();
        if q.len() != n || qd.len() != n || tau.len() != n {
            return Err(HydraulicsError::History {
                sample,
                problem: format!(
                    "{} angles, {} rates and {} torques for {n} joints",
                    q.len(),
                    qd.len(),
                    tau.len()
                ),
            });
        }
        finite("time", t)?;
        let cylinders = self
            .pistons
            .iter()
            .zip(&self.actuators)
            .enumerate()
            .map(|(k, (piston, actuator))| {
                let arm = piston.moment_arm(q[k])?;
                CylinderState::new(
                    actuator,
                    &self.supply,
                    piston.extension(q[k])?,
                    arm * finite(format!("joint {} rate", k + 1), qd[k])?,
                    arm,
                    tau[k],
                    k + 1,
                    sample,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Instant::new(t, cylinders, &self.supply))
    }

    /// The plant along `history`, with its summary.
    pub fn run(&self, history: &History) -> Result<Run, HydraulicsError> {
        history.validate(self.joints())?;
        let instants = (0..history.t.len())
            .map(|k| {
                self.instant(
                    history.t[k],
                    &history.q[k],
                    &history.qd[k],
                    &history.tau[k],
                    k + 1,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let summary = Summary::of(&instants);
        Ok(Run { instants, summary })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geometry::units::{GPM, IN_LBF, INCH, MILLIAMPERE, PSI};

    fn plant() -> Plant {
        Plant::new(&Vehicle::vcuuv()).expect("the VCUUV has a plant")
    }

    /// One instant worked by hand in the thesis's units for the hip cylinder (bore 1 in,
    /// rod 0.5 in, bore-proximal, moment arm −2.3 in at q = 0), 700 psi, K = 0.008 gpm/mA at
    /// 1000 psi. q̇1 = −0.1 rad/s: ṡ = +0.23 in/s (extending, bore side, A = π/4 in²);
    /// τ1 = −100 in·lbf: F = −100/−2.3 = 43.478 lbf, P = F/A = 55.358 psi; f = 0.18064
    /// in³/s = 0.046920 gpm; ΔP = 644.642 psi; I = f/K·√(1000/ΔP) = 7.3049 mA.
    /// Then retracting (q̇1 = +0.1, ṡ = −0.23 in/s) against τ1 = +100 in·lbf: annulus side,
    /// A = π/4·0.75 in² = 0.58905 in², F = 100/−2.3 = −43.478 lbf (pulling), so the annulus
    /// pressure is P = −F/A = 73.811 psi.
    /// Tolerance 1e-4 relative: the hand values are rounded to 5 significant figures.
    #[test]
    fn one_instant_matches_hand_computation_in_thesis_units() {
        let p = plant();
        let i = p
            .instant(
                0.0,
                &[0.0; 4],
                &[-0.1, 0.0, 0.0, 0.0],
                &[-100.0 * IN_LBF, 0.0, 0.0, 0.0],
                1,
            )
            .unwrap();
        let c = &i.cylinders[0];
        let close = |got: f64, want: f64| (got / want - 1.0).abs() < 1e-4;
        assert_eq!(c.chamber, Chamber::Bore);
        assert!(close(c.rate / INCH, 0.23));
        assert!(close(c.force / geometry::units::LBF, 43.478));
        assert!(close(c.pressure / PSI, 55.358));
        assert!(close(c.flow / GPM, 0.046920));
        assert!(close(c.valve_drop / PSI, 644.642));
        assert!(close(c.current.unwrap() / MILLIAMPERE, 7.3049));
        assert!(!c.over_pressure && !c.over_current);
        // The other cylinders are at rest with no torque: no flow, no current.
        assert!(
            i.cylinders[1..]
                .iter()
                .all(|c| c.flow == 0.0 && c.current == Some(0.0))
        );

        let i = p
            .instant(
                0.0,
                &[0.0; 4],
                &[0.1, 0.0, 0.0, 0.0],
                &[100.0 * IN_LBF, 0.0, 0.0, 0.0],
                1,
            )
            .unwrap();
        let c = &i.cylinders[0];
        assert_eq!(c.chamber, Chamber::Annulus);
        // F = 100/−2.3 = −43.478 lbf (pulling), moving in retraction: P = 43.478/0.58905.
        assert!(close(c.pressure / PSI, 73.811));
        assert!(c.current.unwrap() < 0.0);
    }

    #[test]
    fn chamber_follows_direction_and_orientation() {
        let a = |o| Actuator::new(1, 0.02, 0.01, o).unwrap();
        let bore = a(Orientation::BoreProximal);
        let rod = a(Orientation::RodProximal);
        assert_eq!(bore.chamber(0.1), Chamber::Bore);
        assert_eq!(bore.chamber(-0.1), Chamber::Annulus);
        assert_eq!(bore.chamber(0.0), Chamber::Bore);
        assert_eq!(rod.chamber(0.1), Chamber::Annulus);
        assert_eq!(rod.chamber(-0.1), Chamber::Bore);
        assert!(bore.area(Chamber::Annulus) < bore.area(Chamber::Bore));
    }

    /// A history along smooth joint motion with torques of arbitrary phase: at every instant
    /// the input power equals output plus valve losses (to rounding, 1e-12 relative), and the
    /// output power equals the mechanical joint power Σ τ q̇ computed straight from the
    /// history (virtual work through the exact moment arm).
    #[test]
    fn power_balance_and_output_equals_joint_power() {
        let p = plant();
        let mut h = History::default();
        for k in 0..=400 {
            let t = k as f64 * 0.005;
            let w = std::f64::consts::TAU;
            let amp = [0.03, 0.06, 0.1, 0.3];
            let torque = [80.0, 50.0, 20.0, 10.0];
            h.t.push(t);
            h.q.push((0..4).map(|i| amp[i] * (w * t - i as f64).sin()).collect());
            h.qd.push(
                (0..4)
                    .map(|i| amp[i] * w * (w * t - i as f64).cos())
                    .collect(),
            );
            h.tau.push(
                (0..4)
                    .map(|i| torque[i] * (w * t - i as f64 + 0.7).sin())
                    .collect(),
            );
        }
        let run = p.run(&h).unwrap();
        for (k, i) in run.instants.iter().enumerate() {
            let scale = i.power_in.abs().max(1.0);
            assert!((i.power_in - i.power_out - i.valve_loss).abs() <= 1e-12 * scale);
            let joint: f64 = h.tau[k].iter().zip(&h.qd[k]).map(|(t, w)| t * w).sum();
            assert!((i.power_out - joint).abs() <= 1e-12 * joint.abs().max(1.0));
        }
        let s = &run.summary;
        assert_eq!(s.samples, 401);
        assert!((s.duration - 2.0).abs() < 1e-12);
        assert!(s.power_in_mean > 0.0 && s.flow_peak >= s.flow_mean);
        assert!((s.power_in_mean - s.power_out_mean - s.valve_loss_mean).abs() < 1e-9);
    }

    /// A torque needing more than 700 psi is flagged and gets no current; a fast motion at a
    /// light load needs more than the rated 50 mA and is flagged as over current.
    #[test]
    fn requests_beyond_pressure_or_current_are_flagged() {
        let p = plant();
        // 1265 in·lbf is the hip's limit at 700 psi on the bore side (docs/model.md §7); 2000 is over.
        let i = p
            .instant(
                0.0,
                &[0.0; 4],
                &[-0.1, 0.0, 0.0, 0.0],
                &[-2000.0 * IN_LBF, 0.0, 0.0, 0.0],
                1,
            )
            .unwrap();
        assert!(i.over_pressure() && i.cylinders[0].current.is_none() && i.total_current.is_none());
        // 0.4 gpm at 1000 psi needs 50 mA; at a 700 psi drop the same flow needs
        // 50·√(1000/700) = 59.8 mA. The hip's flow is π/4 in² × 2.3 in × q̇: q̇ = 1 rad/s gives
        // 1.806 in³/s = 0.469 gpm, well over.
        let i = p
            .instant(0.0, &[0.0; 4], &[-1.0, 0.0, 0.0, 0.0], &[0.0; 4], 1)
            .unwrap();
        assert!(i.over_current() && !i.over_pressure());
        let run = p
            .run(&History {
                t: vec![0.0, 1.0],
                q: vec![vec![0.0; 4]; 2],
                qd: vec![vec![0.0; 4], vec![-1.0, 0.0, 0.0, 0.0]],
                tau: vec![vec![0.0; 4]; 2],
            })
            .unwrap();
        assert_eq!(run.summary.over_current_samples, 1);
        assert_eq!(run.summary.first_flag, Some(1.0));
    }

    #[test]
    fn malformed_histories_and_zero_arms_are_errors() {
        let p = plant();
        let good = History {
            t: vec![0.0, 0.1],
            q: vec![vec![0.0; 4]; 2],
            qd: vec![vec![0.0; 4]; 2],
            tau: vec![vec![0.0; 4]; 2],
        };
        assert!(p.run(&good).is_ok());
        let mut h = good.clone();
        h.t[1] = 0.0;
        assert!(matches!(
            p.run(&h),
            Err(HydraulicsError::History { sample: 2, .. })
        ));
        let mut h = good.clone();
        h.tau[0].pop();
        assert!(p.run(&h).is_err());
        let mut h = good.clone();
        h.qd[1][2] = f64::NAN;
        assert!(p.run(&h).is_err());
        assert!(p.run(&History::default()).is_err());
        let supply = Supply::new(1e6, 1e-3, 1e7, 0.05).unwrap();
        let a = Actuator::new(1, 0.02, 0.01, Orientation::BoreProximal).unwrap();
        assert!(matches!(
            CylinderState::new(&a, &supply, 0.0, 0.1, 0.0, 5.0, 1, 3),
            Err(HydraulicsError::ZeroMomentArm { sample: 3, .. })
        ));
        assert!(CylinderState::new(&a, &supply, 0.0, 0.1, 0.0, 0.0, 1, 3).is_ok());
        assert!(Supply::new(0.0, 1.0, 1.0, 1.0).is_err());
        let mut v = Vehicle::vcuuv();
        v.hydraulics.as_mut().unwrap().cylinders.pop();
        assert!(matches!(
            Plant::new(&v),
            Err(HydraulicsError::CylinderCount { .. })
        ));
    }

    /// The trapezoidal time mean is exact for piecewise-linear data on uneven steps.
    #[test]
    fn time_mean_is_trapezoidal() {
        let t = [0.0, 1.0, 3.0];
        let v = [0.0, 2.0, 2.0];
        // ∫ = 1 (ramp) + 4 (flat) over 3 s.
        assert!((time_mean(&t, &v) - 5.0 / 3.0).abs() < 1e-15);
        assert_eq!(time_mean(&[2.0], &[7.0]), 7.0);
    }
}
