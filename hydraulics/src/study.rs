//! The thesis's Appendix C hydraulic sizing study, reproduced as a self-contained model
//! with its stated inputs and compared with its Table C.2.
//!
//! **What the thesis states** (Appendix C.3–C.5, Table C.2): four joints; a tail-beat
//! frequency of 0.5 Hz; a 30° phase lag between successive joints; maximum torques 950,
//! 500, 200 and 150 in·lbf; moment arms 4.76, 4.76, 3.18 and 1.59 in; cylinders of 1 in
//! (hip) and 0.75 in (others) diameter mounted in alternating orientation; a 320 psi
//! supply; the HR Textron servovalve (0.4 gpm at 50 mA and 1000 psi); the 0.5 in Oildyne
//! cylinder's 0.243 in rod; piston motion = moment arm × sine of the joint angle
//! ("taking the sine of the maximum angular deflection and multiplying it by an estimated
//! moment arm"); force = torque / moment arm; pressure = force / area of the side in use;
//! flow = area × piston velocity; current from the valve gain adjusted by Darcy's law;
//! input power = header pressure × total flow; output power = Σ force × velocity;
//! efficiency from the two.
//!
//! **What it leaves open, and the choices here** (each a field of [`AppendixC`]):
//!
//! * *Waveforms.* Piston displacement `s_i(t) = d_i sin θ_i sin(ωt − (i−1)·30°)` and torque
//!   `τ_i(t) = τ_max,i sin(ωt − (i−1)·30° + ψ)`: pure sinusoids at the stated frequency and
//!   lag, with the stated amplitude `d_i sin θ_i` for the piston (Fig. C-1 shows sinusoids).
//! * *Joint amplitudes θ_i.* Not given. [`AppendixC::thesis`] takes them as an argument; the
//!   command line passes the joint amplitudes of the project's default gait (Barrett's
//!   motion on the VCUUV linkage), the "maximum angular positions" the thesis's swimming
//!   motion produces.
//! * *Torque–motion phase ψ.* Not given. ψ = 0 (torque in phase with displacement, a purely
//!   reactive load) would give zero mean output power and contradict the 39 % efficiency;
//!   ψ = 90° (torque in phase with velocity, a purely resistive load) is the other extreme.
//!   The default is the midpoint, ψ = 45°: a load of equal reactive and resistive parts.
//! * *Rods of the 1 in and 0.75 in cylinders.* Not given. With alternating orientation the
//!   peak force is met on the annulus side in one direction, so the 320 psi supply can only
//!   drive the stated torques if the hip rod is under 0.453 in and the 0.75 in rods under
//!   0.380 in. The largest fractional-inch rods with margin are 3/8 in (hip) and 5/16 in.
//! * *Orientation.* Alternating, hip bore-proximal. With pure sinusoids the other start
//!   gives the same totals (it is the same motion half a period later).
//! * *Current.* Table C.2's "control current" is read as the total of all four valves'
//!   |I|, the quantity of Fig. C-6 ("Total Servovalve Current"); its peak and time average.
//! * *Averages* are time averages over the thesis's 2 s plotting window (one period is
//!   2 s at 0.5 Hz).

use geometry::Orientation;
use geometry::units::{GPM, IN_LBF, INCH, MILLIAMPERE, PSI};

use crate::error::{HydraulicsError, finite, positive};
use crate::plant::{Actuator, CylinderState, Instant, Summary, Supply};

/// Table C.2's quantities, SI (m³/s, W, A; efficiency a fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableC2 {
    /// Peak total flow, m³/s.
    pub flow_max: f64,
    /// Mean total flow, m³/s.
    pub flow_avg: f64,
    /// Peak input power, W.
    pub power_in_peak: f64,
    /// Mean input power, W.
    pub power_in_avg: f64,
    /// Peak output power, W.
    pub power_out_peak: f64,
    /// Mean output power, W.
    pub power_out_avg: f64,
    /// Mean efficiency (mean output over mean input), fraction.
    pub efficiency_avg: f64,
    /// Peak total servovalve current, A.
    pub current_peak: f64,
    /// Mean total servovalve current, A.
    pub current_avg: f64,
}

/// The thesis's printed Table C.2 (Appendix C.5), converted to SI.
pub const THESIS_TABLE_C2: TableC2 = TableC2 {
    flow_max: 0.46 * GPM,
    flow_avg: 0.35 * GPM,
    power_in_peak: 64.5,
    power_in_avg: 48.7,
    power_out_peak: 23.5,
    power_out_avg: 18.7,
    efficiency_avg: 0.39,
    current_peak: 136.0 * MILLIAMPERE,
    current_avg: 110.0 * MILLIAMPERE,
};

impl TableC2 {
    /// The table's entries from a run's summary.
    pub fn from_summary(summary: &Summary) -> Self {
        Self {
            flow_max: summary.flow_peak,
            flow_avg: summary.flow_mean,
            power_in_peak: summary.power_in_peak,
            power_in_avg: summary.power_in_mean,
            power_out_peak: summary.power_out_peak,
            power_out_avg: summary.power_out_mean,
            efficiency_avg: summary.efficiency.unwrap_or(0.0),
            current_peak: summary.current_peak,
            current_avg: summary.current_mean,
        }
    }

    /// The entries as (JSON key, value in the table's unit, unit), in the thesis's units:
    /// gpm, W, fraction, mA. The keys are a public contract of `fishdyn hydraulics`.
    pub fn entries(&self) -> [(&'static str, f64, &'static str); 9] {
        [
            ("flow_gpm_max", self.flow_max / GPM, "gpm"),
            ("flow_gpm_avg", self.flow_avg / GPM, "gpm"),
            ("power_in_w_peak", self.power_in_peak, "W"),
            ("power_in_w_avg", self.power_in_avg, "W"),
            ("power_out_w_peak", self.power_out_peak, "W"),
            ("power_out_w_avg", self.power_out_avg, "W"),
            ("efficiency_avg", self.efficiency_avg, ""),
            ("current_ma_peak", self.current_peak / MILLIAMPERE, "mA"),
            ("current_ma_avg", self.current_avg / MILLIAMPERE, "mA"),
        ]
    }
}

/// The Appendix C model: every input, SI (see the module documentation for which are the
/// thesis's and which are choices).
#[derive(Debug, Clone, PartialEq)]
pub struct AppendixC {
    /// Tail-beat frequency, Hz (thesis: 0.5).
    pub frequency: f64,
    /// Phase lag between successive joints, rad (thesis: 30°).
    pub phase_lag: f64,
    /// Maximum joint torques, N·m (thesis: 950, 500, 200, 150 in·lbf).
    pub max_torques: Vec<f64>,
    /// Constant moment arms, m (thesis: 4.76, 4.76, 3.18, 1.59 in).
    pub moment_arms: Vec<f64>,
    /// Bore diameters, m (thesis: 1, 0.75, 0.75, 0.75 in).
    pub bores: Vec<f64>,
    /// Rod diameters, m (choice: 3/8, 5/16, 5/16, 5/16 in).
    pub rods: Vec<f64>,
    /// Mounting orientations (thesis: alternating; choice: hip bore-proximal).
    pub orientations: Vec<Orientation>,
    /// Joint amplitudes θ_i, rad (not in the thesis).
    pub amplitudes: Vec<f64>,
    /// Phase ψ by which each torque leads its joint's displacement, rad (choice: 45°).
    pub torque_phase: f64,
    /// Supply and valves (thesis: 320 psi; 0.4 gpm at 50 mA and 1000 psi).
    pub supply: Supply,
    /// Simulated time from t = 0, s (thesis's plots: 2 s).
    pub duration: f64,
    /// Number of time steps (samples − 1).
    pub steps: usize,
}

/// One run of the study: every instant, the summary and Table C.2's entries.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyRun {
    /// The plant at each sample.
    pub instants: Vec<Instant>,
    /// Peaks and averages.
    pub summary: Summary,
    /// Table C.2's quantities.
    pub table: TableC2,
}

impl AppendixC {
    /// The thesis's stated inputs with this module's documented choices, for joint
    /// amplitudes `amplitudes` (rad, one per joint, four).
    pub fn thesis(amplitudes: &[f64]) -> Result<Self, HydraulicsError> {
        if amplitudes.len() != 4 {
            return Err(HydraulicsError::Parameter {
                what: "Appendix C joint amplitudes".into(),
                problem: format!(
                    "the study has 4 joints, got {} amplitudes",
                    amplitudes.len()
                ),
            });
        }
        let inch = |v: [f64; 4]| v.iter().map(|x| x * INCH).collect::<Vec<f64>>();
        Ok(Self {
            frequency: 0.5,
            phase_lag: 30f64.to_radians(),
            max_torques: [950.0, 500.0, 200.0, 150.0]
                .iter()
                .map(|t| t * IN_LBF)
                .collect(),
            moment_arms: inch([4.76, 4.76, 3.18, 1.59]),
            bores: inch([1.0, 0.75, 0.75, 0.75]),
            rods: inch([0.375, 0.3125, 0.3125, 0.3125]),
            orientations: vec![
                Orientation::BoreProximal,
                Orientation::RodProximal,
                Orientation::BoreProximal,
                Orientation::RodProximal,
            ],
            amplitudes: amplitudes.to_vec(),
            torque_phase: 45f64.to_radians(),
            supply: Supply::new(
                320.0 * PSI,
                0.4 * GPM / (50.0 * MILLIAMPERE),
                1000.0 * PSI,
                50.0 * MILLIAMPERE,
            )?,
            duration: 2.0,
            steps: 4000,
        })
    }

    /// Runs the study.
    ///
    /// Fails if the per-joint inputs differ in length, or a value is out of range.
    pub fn run(&self) -> Result<StudyRun, HydraulicsError> {
        let n = self.max_torques.len();
        for (what, len) in [
            ("moment arms", self.moment_arms.len()),
            ("bores", self.bores.len()),
            ("rods", self.rods.len()),
            ("orientations", self.orientations.len()),
            ("amplitudes", self.amplitudes.len()),
        ] {
            if len != n {
                return Err(HydraulicsError::Parameter {
                    what: format!("Appendix C {what}"),
                    problem: format!("{len} values for {n} joints"),
                });
            }
        }
        let omega = std::f64::consts::TAU * positive("frequency", self.frequency)?;
        let lag = finite("phase lag", self.phase_lag)?;
        let psi = finite("torque phase", self.torque_phase)?;
        let duration = positive("duration", self.duration)?;
        if self.steps == 0 {
            return Err(HydraulicsError::Parameter {
                what: "steps".into(),
                problem: "at least one time step is needed".into(),
            });
        }
        let mut strokes = Vec::with_capacity(n);
        let mut actuators = Vec::with_capacity(n);
        for k in 0..n {
            let arm = positive(format!("joint {} moment arm", k + 1), self.moment_arms[k])?;
            let theta = finite(format!("joint {} amplitude", k + 1), self.amplitudes[k])?;
            finite(
                format!("joint {} maximum torque", k + 1),
                self.max_torques[k],
            )?;
            strokes.push(arm * theta.sin());
            actuators.push(Actuator::new(
                k + 1,
                self.bores[k],
                self.rods[k],
                self.orientations[k],
            )?);
        }
        let instants = (0..=self.steps)
            .map(|j| {
                let t = duration * j as f64 / self.steps as f64;
                let cylinders = (0..n)
                    .map(|k| {
                        let x = omega * t - k as f64 * lag;
                        CylinderState::new(
                            &actuators[k],
                            &self.supply,
                            strokes[k] * x.sin(),
                            strokes[k] * omega * x.cos(),
                            self.moment_arms[k],
                            self.max_torques[k] * (x + psi).sin(),
                            k + 1,
                            j + 1,
                        )
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(Instant::new(t, cylinders, &self.supply))
            })
            .collect::<Result<Vec<_>, HydraulicsError>>()?;
        let summary = Summary::of(&instants);
        let table = TableC2::from_summary(&summary);
        Ok(StudyRun {
            instants,
            summary,
            table,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn amplitudes() -> Vec<f64> {
        [1.5, 3.7, 6.1, 16.5]
            .iter()
            .map(|d: &f64| d.to_radians())
            .collect()
    }

    /// Closed forms for sinusoids over whole periods: the mean of |cos| is 2/π, so the mean
    /// total flow is Σ A_i S_i ω 2/π when both chambers have the same area (rod = 0), and
    /// the mean of F ṡ = τ_max sin θ ω sin(x + ψ) cos x is τ_max sin θ ω sin ψ / 2. The
    /// trapezoidal rule is exact to rounding for the smooth F ṡ over whole periods and
    /// errs by O(h²) ≈ 1e-7 relative at the four kinks of |cos| per period with 4000 steps;
    /// 1e-6 bounds both.
    #[test]
    fn means_match_closed_forms_for_sinusoids() {
        let mut study = AppendixC::thesis(&amplitudes()).unwrap();
        study.rods = vec![0.0; 4];
        study.torque_phase = 70f64.to_radians();
        let run = study.run().unwrap();
        let omega = std::f64::consts::PI;
        let (mut flow, mut power) = (0.0, 0.0);
        for k in 0..4 {
            let area = std::f64::consts::FRAC_PI_4 * study.bores[k].powi(2);
            let stroke = study.moment_arms[k] * study.amplitudes[k].sin();
            flow += area * stroke * omega * 2.0 / std::f64::consts::PI;
            power +=
                study.max_torques[k] * study.amplitudes[k].sin() * omega * study.torque_phase.sin()
                    / 2.0;
        }
        let s = &run.summary;
        assert!(
            (s.flow_mean / flow - 1.0).abs() < 1e-6,
            "{} vs {flow}",
            s.flow_mean
        );
        assert!(
            (s.power_out_mean / power - 1.0).abs() < 1e-6,
            "{} vs {power}",
            s.power_out_mean
        );
        assert!((s.power_in_mean / (study.supply.pressure * flow) - 1.0).abs() < 1e-6);
    }

    /// With the default phase (45°) the peak force of each joint is met on the annulus
    /// side, so the peak chamber pressure is τ_max / d / A_annulus, hand-computed in psi:
    /// hip 950/4.76/(π/4·(1 − 0.375²)) = 295.7, joint 2 500/4.76/(π/4·(0.75² − 0.3125²))
    /// = 287.7, joint 3 200/3.18/0.36507 = 172.3, joint 4 150/1.59/0.36507 = 258.4.
    /// Sampling 4000 steps in 2 s puts a sample within 0.0008 rad of each peak, so the
    /// sampled peak is low by at most 1 − cos(0.0008) ≈ 3e-7; the hand values are rounded
    /// to 0.1 psi, 2e-4 relative: tolerance 5e-4. Below 320 psi: no instant is flagged.
    #[test]
    fn peak_pressures_are_met_on_the_annulus_side_below_the_supply() {
        let run = AppendixC::thesis(&amplitudes()).unwrap().run().unwrap();
        let expected = [295.7, 287.7, 172.3, 258.4];
        for (got, want) in run.summary.cylinder_pressure_peak.iter().zip(expected) {
            let got = got / PSI;
            assert!((got / want - 1.0).abs() < 5e-4, "{got} vs {want}");
        }
        assert_eq!(run.summary.over_pressure_samples, 0);
    }

    /// Energy conservation at every instant: P_sys Σ|f| = Σ F ṡ + Σ ΔP |f|, to rounding
    /// (terms of order 100 W, relative 1e-12).
    #[test]
    fn input_power_is_output_plus_valve_losses() {
        let run = AppendixC::thesis(&amplitudes()).unwrap().run().unwrap();
        for i in &run.instants {
            assert!((i.power_in - i.power_out - i.valve_loss).abs() <= 1e-12 * i.power_in.max(1.0));
        }
    }

    /// A half-period shift maps the bore-proximal hip onto a rod-proximal one (motion and
    /// torque both change sign), so flipping every orientation leaves the totals unchanged
    /// over whole periods.
    #[test]
    fn the_starting_orientation_does_not_change_the_totals() {
        let base = AppendixC::thesis(&amplitudes()).unwrap();
        let mut flipped = base.clone();
        for o in &mut flipped.orientations {
            *o = match o {
                Orientation::BoreProximal => Orientation::RodProximal,
                Orientation::RodProximal => Orientation::BoreProximal,
            };
        }
        let (a, b) = (base.run().unwrap().table, flipped.run().unwrap().table);
        for ((_, x, _), (_, y, _)) in a.entries().iter().zip(b.entries()) {
            // Means agree to the O(h²) quadrature error, peaks to the sampling: 1e-5.
            assert!((x - y).abs() <= 1e-5 * x.abs().max(1e-9), "{x} vs {y}");
        }
    }

    #[test]
    fn bad_inputs_are_errors() {
        assert!(AppendixC::thesis(&[0.1; 3]).is_err());
        let mut s = AppendixC::thesis(&[0.1; 4]).unwrap();
        s.steps = 0;
        assert!(s.run().is_err());
        let mut s = AppendixC::thesis(&[0.1; 4]).unwrap();
        s.rods[0] = s.bores[0];
        assert!(s.run().is_err());
        let mut s = AppendixC::thesis(&[0.1; 4]).unwrap();
        s.amplitudes[2] = f64::NAN;
        assert!(s.run().is_err());
        let mut s = AppendixC::thesis(&[0.1; 4]).unwrap();
        s.moment_arms.pop();
        assert!(s.run().is_err());
    }
}
