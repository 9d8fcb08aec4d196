//! The host side of the example: one control step of the no_std controller, H and c of the
//! generated module at a state (JSON, SI, for comparison with any rigid-body library), and a
//! closed-loop run of fishdyn's simulation on the generated module through the
//! `planar_chain::Dynamics` interface (the `dynamics` crate's, re-exported).
//!
//! `cargo run --release` in `examples/controller/` prints one JSON object.

use fish_controller::{ComputedTorque, JOINTS, robot};
use planar_chain::Dynamics;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/robot.toml");
    let vehicle = geometry::Vehicle::from_path(path.as_ref())?;
    let trajectory = swim::gait::JointTrajectory::from_gait(&vehicle.links, &vehicle.gait)?;

    // One step of the no_std controller, from rest towards the gait's first set point.
    let (mut q_d, mut qd_d, mut qdd_d) = ([0.0; JOINTS], [0.0; JOINTS], [0.0; JOINTS]);
    trajectory.eval_into(0.0, &mut q_d, &mut qd_d, &mut qdd_d)?;
    let ct = ComputedTorque::new(diagonal(400.0), diagonal(40.0));
    let (q, qd) = ([0.0; JOINTS], [0.0; JOINTS]);
    let mut tau = [0.0; JOINTS];
    ct.torque(&robot::Model, &q, &qd, &q_d, &qd_d, &qdd_d, &mut tau);

    // H and c of the generated module at a test state.
    let (q_test, qd_test) = ([0.3, -0.5, 0.7], [1.1, -0.4, 2.0]);
    let (h, c) = robot::inertia_and_coriolis(&q_test, &qd_test);

    // fishdyn's closed loop (LQR-designed computed torque on the linear model F, the
    // nonlinear plant integrated) on this crate's module, through the trait.
    let limits = control::actuator::ActuatorLimits::of_vehicle(&vehicle)?;
    let mut config = control::simulation::SimulationConfig::nominal();
    config.plant = control::plant::PlantKind::Nonlinear;
    let sim = control::simulation::simulate(&robot::Model, &trajectory, &limits, &config)?;
    let m = &sim.metrics;

    println!(
        "{{\"evaluator\": {:?}, \"step_torque\": {:?}, \"q\": {:?}, \"qd\": {:?}, \"H\": {:?}, \"c\": {:?}, \"mean_pos_err\": {:?}, \"mean_vel_err\": {:?}}}",
        robot::Model.evaluator(),
        tau,
        q_test,
        qd_test,
        h,
        c,
        m.mean_pos_err,
        m.mean_vel_err
    );
    Ok(())
}

fn diagonal(v: f64) -> [[f64; JOINTS]; JOINTS] {
    core::array::from_fn(|i| core::array::from_fn(|j| if i == j { v } else { 0.0 }))
}
