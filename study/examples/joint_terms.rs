//! The two treatments of the joint terms (docs/model.md §5.4, §14.7) measured against each
//! other on a vehicle's gait: models C and D of Fig. 2-17 with the joint terms (as fishdyn
//! computes them) and without them (block C minus its pivot kink, block D minus
//! K q, K_ij = U² m_a(x_j)(x_j − x_i) for joints i < j), over two periods at 200 samples/s.
//! Prints, per joint, the peak torques and the RMS difference C − D of each treatment.
//!
//! `cargo run --release -p study --example joint_terms [geometry.toml]`

use geometry::Vehicle;
use study::kinematics::samples;
use study::torques::{C, D, evaluate};
use swim::gait::JointTrajectory;
use swim::lighthill::{ContinuousEbt, Quadrature};

const IN_LBF: f64 = 0.112_984_829;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let vehicle = match std::env::args().nth(1) {
        Some(path) => Vehicle::from_toml_str(&std::fs::read_to_string(&path)?, &path)?,
        None => Vehicle::vcuuv(),
    };
    let model = study::vehicle::model(&vehicle)?;
    let trajectory = JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;
    let ebt = ContinuousEbt::from_vehicle(&vehicle, Quadrature::default())?;
    let times = samples(trajectory.period(), 2.0, 200.0);
    let with = evaluate(&*model, &trajectory, &ebt, &times)?;

    // Joint stations x_j aft of joint 1 on the straight body, m.
    let n = vehicle.links.len();
    let stations: Vec<f64> = vehicle
        .links
        .iter()
        .scan(0.0, |x, link| {
            let at = *x;
            *x += link.length;
            Some(at)
        })
        .collect();
    let u2 = vehicle.gait.speed * vehicle.gait.speed;
    let mut without = with.torque.clone();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (k, &t) in times.iter().enumerate() {
        trajectory.eval_into(t, &mut q, &mut qd, &mut qdd)?;
        for i in 0..n {
            let joint_terms: f64 = (i + 1..n)
                .map(|j| {
                    u2 * vehicle.added_mass_at(stations[j]) * (stations[j] - stations[i]) * q[j]
                })
                .sum();
            without[D][i][k] -= joint_terms;
        }
        for (x, force) in ebt.point_forces(t) {
            for i in 0..n {
                if stations[i] < x {
                    without[C][i][k] -= (x - stations[i]) * force;
                }
            }
        }
    }

    let rms = |c: &[f64], d: &[f64]| {
        (c.iter().zip(d).map(|(a, b)| (a - b) * (a - b)).sum::<f64>() / c.len() as f64).sqrt()
    };
    let peak = |s: &[f64]| s.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!(
        "{}: models C and D along two periods of the gait",
        vehicle.name
    );
    for (label, torque) in [
        ("with the joint terms", &with.torque),
        ("without", &without),
    ] {
        println!("{label}");
        for (i, (c, d)) in torque[C].iter().zip(&torque[D]).enumerate() {
            println!(
                "  joint {}: peak C {:7.2} N·m ({:6.1} in·lbf), D {:7.2} N·m ({:6.1} in·lbf), RMS C − D {:.3} N·m",
                i + 1,
                peak(c),
                peak(c) / IN_LBF,
                peak(d),
                peak(d) / IN_LBF,
                rms(c, d)
            );
        }
    }
    Ok(())
}
