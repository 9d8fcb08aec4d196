use freeswim::swimming::{Settings, Steering, swim};
use freeswim::Medium;
fn main() {
    let v = geometry::Vehicle::vcuuv();
    let mut s = Settings::of_vehicle(&v, Medium::Vacuum);
    s.duration = 5.0;
    let o = swim(&v, &s).unwrap();
    println!("vacuum drift {:e} recoil {}", o.summary.momentum_drift, o.summary.yaw_recoil.to_degrees());
    for b in [0.0, 10.0, -10.0] {
        let mut s = Settings::of_vehicle(&v, Medium::Water);
        s.steering = Steering::Bias(f64::to_radians(b));
        s.duration = 30.0;
        let o = swim(&v, &s).unwrap();
        let m = &o.summary;
        println!("bias {b}: U {:.3} m/s {:.3} BL/s, turn {:.2} deg/s, R {:?}, yaw pp {:.3} deg, sway {:.4} m, torque {:?}", m.speed, m.speed_body_lengths, m.turn_rate.to_degrees(), m.path_radius, m.yaw_recoil.to_degrees(), m.sway_recoil, m.peak_torque);
        let n = o.trace.surge.len();
        for k in (0..n).step_by(n/10) { print!("{:.3} ", o.trace.surge[k]); }
        println!();
    }
    let mut s = Settings::of_vehicle(&v, Medium::Water);
    s.steering = Steering::HeadingStep{step: 30f64.to_radians(), at: 2.0};
    s.duration = 30.0;
    let o = swim(&v, &s).unwrap();
    println!("{:?}", o.summary.heading);
}
