//! The hydraulic plant (docs/model.md §9) along the gait: the feedforward history that drives
//! it. `fishdyn hydraulics` runs the plant on it and prints its summary and the Appendix C
//! study; section 6 of the report shows them.

use crate::StudyError;
use crate::vehicle;
use geometry::Vehicle;
use hydraulics::History;

/// The feedforward history τ = M q̈ + Ω q̇ + E q (N·m) along the vehicle's desired gait,
/// `periods` gait periods at `samples` samples per period.
pub fn feedforward(
    vehicle: &Vehicle,
    periods: usize,
    samples: usize,
) -> Result<History, StudyError> {
    if periods == 0 || samples < 2 {
        return Err(StudyError::TooFewSamples);
    }
    let trajectory = swim::gait::JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    let model = vehicle::model(vehicle)?;
    let n = model.links();
    let (mut m, mut lambda, mut omega, mut e) = (
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n * n],
        vec![0.0; n * n],
    );
    model.mass_linear(&mut m);
    model.hydro(&mut lambda, &mut omega, &mut e);
    let steps = periods * samples;
    let duration = periods as f64 * trajectory.period();
    let mut history = History::default();
    for k in 0..=steps {
        let t = duration * k as f64 / steps as f64;
        let s = trajectory.eval(t)?;
        let tau: Vec<f64> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        m[i * n + j] * s.qdd[j] + omega[i * n + j] * s.qd[j] + e[i * n + j] * s.q[j]
                    })
                    .sum()
            })
            .collect();
        history.t.push(t);
        history.q.push(s.q);
        history.qd.push(s.qd);
        history.tau.push(tau);
    }
    Ok(history)
}
