//! Prints the VCUUV's swimming kinematics and block C torques at 1.0 Hz for a few fin
//! amplitudes θ0: joint amplitudes, fit accuracy, fin angle of attack, tip excursion and the
//! peak continuous EBT torques with docs/model.md §2's default depth profile.
//!
//! `cargo run -p swim --example vcuuv_swim`

use geometry::{Gait, Link};
use swim::gait::{JointTrajectory, theta0_for_tip_excursion};
use swim::lighthill::{AddedMass, ContinuousEbt, PrescribedBody, Quadrature};

const IN: f64 = 0.0254;
const IN_LBF: f64 = 0.112984829;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let links: Vec<Link> = [11.45, 11.20, 10.33, 15.50]
        .iter()
        .map(|&l| Link {
            mass: 1.0,
            inertia: 1.0,
            length: l * IN,
            centroid: 0.0,
            lateral_centroid: 0.0,
        })
        .collect();
    let body_length = 86.0 * IN;
    let gait = |theta0: f64| Gait {
        frequency: 1.0,
        speed: 0.656 * body_length,
        c1: 0.00372,
        c2: 0.002 / IN,
        wavelength: 109.2 * IN,
        body_length,
        theta0,
        psi: 85f64.to_radians(),
        envelope_origin: 0.0,
        amplitude_scale: 1.0,
    };
    let x: Vec<f64> = [
        0.0, 5.5, 11.45, 14.1, 18.4, 22.65, 27.0, 31.3, 32.98, 35.6, 38.2, 41.6, 45.1, 48.48,
    ]
    .iter()
    .map(|v| v * IN)
    .collect();
    let s: Vec<f64> = [
        18.5, 17.2, 15.1, 13.8, 11.2, 8.6, 6.0, 3.6, 3.0, 2.4, 8.6, 15.5, 19.8, 21.5,
    ]
    .iter()
    .map(|v| v * IN)
    .collect();
    let added_mass = AddedMass::new(&x, &s, 1025.0)?;
    let lengths: Vec<f64> = links.iter().map(|l| l.length).collect();

    let recommended = theta0_for_tip_excursion(&links, &gait(0.0), 0.115)?;
    println!(
        "theta0 for Table 2.1's A_tip = 0.115 BL (feathering branch): {recommended:.6} rad = {:.3}°\n",
        recommended.to_degrees()
    );
    let candidates = [
        ("A_tip = 0.115 (recommended)", recommended),
        ("alpha_max = 16.2° at pivot", 1.84f64.to_radians()),
        ("zero (rigid fin)", 0.0),
        ("+20°, an arbitrary positive amplitude", 20f64.to_radians()),
    ];
    for (label, theta0) in candidates {
        let g = gait(theta0);
        let trajectory = JointTrajectory::from_gait(&links, &g)?;
        let amplitudes: Vec<String> = trajectory
            .amplitudes()
            .iter()
            .map(|a| format!("{:.3}", a.to_degrees()))
            .collect();
        let bound = trajectory.truncation_error_bound();
        println!("θ0 = {:+.4} rad ({label})", theta0);
        println!("  joint amplitudes (deg): {}", amplitudes.join(", "));
        println!(
            "  harmonics {} from {} samples/period; bound {:.2e} rad, {:.2e} rad/s, {:.2e} rad/s² \
             (measured {:.2e} rad)",
            trajectory.harmonics(),
            trajectory.samples(),
            bound.position,
            bound.velocity,
            bound.acceleration,
            bound.measured
        );
        println!(
            "  alpha_max {:.3}°, tip excursion {:.4} BL (spine wave at the tip {:.4} BL)",
            trajectory.max_angle_of_attack().to_degrees(),
            trajectory.tip_excursion(),
            trajectory.spine_tip_excursion()
        );
        let motion = PrescribedBody::new(&links, &g)?;
        let ebt = ContinuousEbt::new(
            motion,
            &added_mass,
            &lengths,
            g.speed,
            Quadrature::default(),
        )?;
        let mut peaks = [0.0f64; 4];
        let mut kink = 0.0f64;
        let steps = 2000;
        for j in 0..steps {
            let t = j as f64 / steps as f64;
            for (p, tau) in peaks.iter_mut().zip(ebt.torques(t)?) {
                *p = p.max(tau.abs());
            }
            // The joint term at the pivot's slope jump, U² m_a(x_p) Δslope (included in the
            // torques above), as a torque about joint 1 (lever x_p).
            for (x, force) in ebt.point_forces(t) {
                kink = kink.max((x * force).abs());
            }
        }
        println!(
            "  block C peak |τ| (N·m): {}",
            peaks.map(|p| format!("{p:.2}")).join(", ")
        );
        println!(
            "  block C peak |τ| (in·lbf): {}",
            peaks.map(|p| format!("{:.1}", p / IN_LBF)).join(", ")
        );
        println!(
            "  of which the pivot's joint term, peak torque at joint 1: {kink:.2} N·m ({:.1} in·lbf)\n",
            kink / IN_LBF
        );
    }
    Ok(())
}
