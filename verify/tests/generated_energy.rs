//! Property 5: energy. With no hydrodynamics and no torque, an RK4 simulation driven by
//! the GENERATED forward dynamics conserves the kinetic energy (computed independently
//! from forward kinematics, `verify::kinetic_energy`) to the integrator's order; with a
//! torque applied, the energy changes by the work done, dT/dt = q̇·τ, both pointwise and
//! integrated along a simulation.

mod common;

use common::{Case, Dynamics, Mutant, Mutation, ROUND, Scales, State, best_step, derivative};
use nalgebra::DVector;
use proptest::prelude::*;
use verify::{Chain, kinetic_energy};

/// Checks dT/dt = q̇·τ at (q, q̇) under joint torques τ, with q̈ from the model's forward
/// dynamics and T from forward kinematics.
///
/// g(t) = T(q + t q̇, q̇ + t q̈) has g'(0) = ∂T/∂q · q̇ + ∂T/∂q̇ · q̈ = dT/dt. With
/// w(t) = q̇ + t q̈, g = ½ Σ_ij w_i w_j H_ij(q + t q̇) and, by Leibniz (w_i w_j is quadratic
/// in t) and |dᵖ H_ij| ≤ s_ij |q̇|₁ᵖ ([`Scales`]),
/// |g⁽⁵⁾| ≤ ½ Σ_ij s_ij [W_i W_j V⁵ + 5 (A_i W_j + W_i A_j) V⁴ + 20 A_i A_j V³] with
/// V = |q̇|₁, A = |q̈|, W = |q̇| + 0.2 A (bounding |w| on the stencil, whose steps are
/// ≤ 0.1 s). Values carry ROUND · ½ WᵀSW. The step minimizes the resulting bound
/// ([`best_step`]). The model's q̈ is the output of a backward-stable solve, so the
/// identity holds with a residual of ROUND · |q̇|·(|τ| + [`Scales::torque`]) on top.
/// Tolerance: twice the sum.
fn check_power(
    model: &dyn Dynamics,
    chain: &Chain,
    q: &DVector<f64>,
    qd: &DVector<f64>,
    tau: &DVector<f64>,
) -> Result<(), String> {
    let n = q.len();
    let scales = Scales::new(chain);
    let s = &scales.inertia;
    let qdd = model.forward_dynamics(q, qd, tau);
    let (v, a) = (qd.abs().sum(), qdd.abs());
    let w = qd.abs() + 0.2 * &a;
    let mut d5 = 0.0;
    for i in 0..n {
        for j in 0..n {
            d5 += 0.5
                * s[(i, j)]
                * (w[i] * w[j] * v.powi(5)
                    + 5.0 * (a[i] * w[j] + w[i] * a[j]) * v.powi(4)
                    + 20.0 * a[i] * a[j] * v.powi(3));
        }
    }
    let (step, fd_error) = best_step(d5, ROUND * scales.energy(&w));
    let rate = derivative(step, |t| {
        kinetic_energy(chain, &(q + t * qd), &(qd + t * &qdd)).unwrap_or(f64::NAN)
    });
    let power = qd.dot(tau);
    let tol = 2.0 * (fd_error + ROUND * qd.abs().dot(&(tau.abs() + scales.torque(qd, &qdd))));
    let err = (rate - power).abs();
    if err <= tol {
        Ok(())
    } else {
        Err(format!(
            "dT/dt − q̇·τ (power): dT/dt = {rate:e} W, q̇·τ = {power:e} W, error {err:e} > tolerance {tol:e}"
        ))
    }
}

/// A smooth, dissipative joint torque τ_i = −γ_i (1 + ½ sin(ν t + φ_i)) q̇_i, N·m, with
/// γ_i ≥ 0 in N·m·s: its power −Σ γ_i (1 + ½ sin) q̇_i² is never positive, so T ≤ T0 and
/// the rates stay bounded however the chain moves.
#[derive(Debug, Clone, PartialEq)]
struct Torque {
    gain: Vec<f64>,
    frequency: f64,
    phase: Vec<f64>,
}

impl Torque {
    fn none(n: usize) -> Torque {
        Torque {
            gain: vec![0.0; n],
            frequency: 0.0,
            phase: vec![0.0; n],
        }
    }
    fn at(&self, t: f64, qd: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(self.gain.len(), |i, _| {
            -self.gain[i] * (1.0 + 0.5 * (self.frequency * t + self.phase[i]).sin()) * qd[i]
        })
    }
}

/// One RK4 run: the largest energy-balance defect, the largest |W| and the largest
/// absolute link rate seen.
struct Run {
    defect: f64,
    work: f64,
    rate: f64,
}

/// RK4 run of `steps` steps of `h` s from (q0, q̇0) with the model's forward dynamics,
/// tracking the energy-balance defect |T(t) − T(0) − W(t)| (J) at every step, where
/// W = ∫ q̇·τ dt is integrated with the same RK4 stages, so that both sides carry only the
/// method's error.
fn run(
    model: &dyn Dynamics,
    chain: &Chain,
    q0: &DVector<f64>,
    qd0: &DVector<f64>,
    torque: &Torque,
    h: f64,
    steps: usize,
) -> Result<Run, String> {
    let energy = |q: &DVector<f64>, qd: &DVector<f64>| {
        kinetic_energy(chain, q, qd).map_err(|e| format!("energy balance: {e}"))
    };
    let t0 = energy(q0, qd0)?;
    let rate = |t: f64, q: &DVector<f64>, qd: &DVector<f64>| {
        let tau = torque.at(t, qd);
        let qdd = model.forward_dynamics(q, qd, &tau);
        (qd.clone(), qdd, qd.dot(&tau))
    };
    let (mut q, mut qd, mut work) = (q0.clone(), qd0.clone(), 0.0);
    let mut out = Run {
        defect: 0.0,
        work: 0.0,
        rate: 0.0,
    };
    for k in 0..steps {
        let t = k as f64 * h;
        let k1 = rate(t, &q, &qd);
        let k2 = rate(
            t + 0.5 * h,
            &(&q + 0.5 * h * &k1.0),
            &(&qd + 0.5 * h * &k1.1),
        );
        let k3 = rate(
            t + 0.5 * h,
            &(&q + 0.5 * h * &k2.0),
            &(&qd + 0.5 * h * &k2.1),
        );
        let k4 = rate(t + h, &(&q + h * &k3.0), &(&qd + h * &k3.1));
        q += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        qd += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        work += h / 6.0 * (k1.2 + 2.0 * k2.2 + 2.0 * k3.2 + k4.2);
        out.defect = out.defect.max((energy(&q, &qd)? - t0 - work).abs());
        out.work = out.work.max(work.abs());
        let omega = chain
            .angular_velocities(&qd)
            .map_err(|e| format!("energy balance: {e}"))?;
        out.rate = out.rate.max(omega.abs().max());
    }
    Ok(out)
}

/// RK4 steps per radian of the fastest possible link rotation in the coarse run; the
/// fine run takes twice as many.
const STEPS: usize = 64;

/// Cap on the coarse run's steps (keeps random chains with a 1e-4 kg·m² link next to a
/// 50 kg one affordable; their bound ω̄ is far above the rates actually reached).
const MAX_STEPS: usize = 4000;

/// Checks the energy balance T(t) − T(0) = ∫ q̇·τ dt along RK4 runs over one radian of
/// the fastest initial link rotation (duration 1/ω₀, ω₀ = max_i |θ̇_i(0)| ≥ 0.1 rad/s),
/// with a step h such that ω̄ h = 1/[`STEPS`], ω̄ = max(ω₀, max_i √(2 T0 / Ic_i)) a bound
/// on every link's absolute rate during the run (½ Ic_i θ̇_i² ≤ T ≤ T0, as the torque is
/// zero or dissipative), at most [`MAX_STEPS`] steps, and again with h/2.
///
/// RK4's global error is O(h⁴): halving h divides the defect by 16 in the asymptotic
/// regime. We require a factor of at least 8 — third order would give exactly 8 —
/// unless the fine run's defect is at the rounding floor, 1e-12 · (T0 + max|W|) · steps
/// (each step adds a few ε of rounding to energy and work). A wrong model has an O(1)
/// defect that does not shrink with h.
fn check_energy_balance(
    model: &dyn Dynamics,
    chain: &Chain,
    q0: &DVector<f64>,
    qd0: &DVector<f64>,
    torque: &Torque,
) -> Result<(), String> {
    let omega0 = chain
        .angular_velocities(qd0)
        .map_err(|e| e.to_string())?
        .abs()
        .max()
        .max(0.1);
    let t0 = kinetic_energy(chain, q0, qd0).map_err(|e| e.to_string())?;
    // ½ Ic_i θ̇_i² ≤ T ≤ T0 (no torque, or a dissipative one) bounds every link's rate.
    let fastest = chain
        .links()
        .iter()
        .map(|l| (2.0 * t0 / l.inertia).sqrt())
        .fold(omega0, f64::max);
    let steps = ((STEPS as f64 * fastest / omega0).ceil() as usize).min(MAX_STEPS);
    let coarse = run(
        model,
        chain,
        q0,
        qd0,
        torque,
        1.0 / (omega0 * steps as f64),
        steps,
    )?;
    let h = 1.0 / (omega0 * steps as f64);
    let fine = run(model, chain, q0, qd0, torque, h / 2.0, 2 * steps)?;
    let floor = 1e-12 * (t0 + fine.work) * (2 * steps) as f64;
    if fine.defect <= coarse.defect / 8.0 + floor {
        Ok(())
    } else {
        Err(format!(
            "energy balance not fourth order: defect {:e} J at h = {h:e} s, {:e} J at h/2 \
             (ratio {:.3}; T0 = {t0:e} J, max |W| = {:e} J, max rate {:e} rad/s, floor {floor:e} J)",
            coarse.defect,
            fine.defect,
            coarse.defect / fine.defect,
            fine.work,
            fine.rate
        ))
    }
}

/// A random dissipative torque for a run from `state`: gains γ_i = k_i ω₀ λ_min (k_i in
/// [0, 1], λ_min the smallest eigenvalue of the reference H(q0)), modulation frequency ω₀.
/// The damping then relaxes the rates at most at about k ω₀, no faster than the motion
/// itself, so the explicit RK4 steps chosen for the motion also resolve the damping
/// (gains of the size of H's diagonal instead make the damping stiff for light links and
/// RK4 unstable).
fn torque_for(case: &Case, state: &State, k: &[f64], phase: &[f64]) -> Torque {
    let omega0 = case
        .chain
        .angular_velocities(&state.qd())
        .unwrap()
        .abs()
        .max()
        .max(0.1);
    let h = verify::mass_matrix(&case.chain, &state.q()).unwrap();
    let smallest = h.symmetric_eigenvalues().min();
    Torque {
        gain: k.iter().map(|k| k.abs() * omega0 * smallest).collect(),
        frequency: omega0,
        phase: phase.to_vec(),
    }
}

fn case_state_coefficients() -> impl Strategy<Value = (Case, State, Vec<f64>, Vec<f64>)> {
    common::with_state(common::vacuum_case(1..=8)).prop_flat_map(|(c, s)| {
        let n = c.joints();
        (
            Just(c),
            Just(s),
            proptest::collection::vec(0.0..=1.0_f64, n),
            proptest::collection::vec(0.0..=std::f64::consts::TAU, n),
        )
    })
}

proptest! {
    #![proptest_config(verify::strategies::config(48))]

    /// Pointwise power balance: random chains, states and torques (τ = H q̈ + c of the
    /// random q̈, so the accelerations are those of the state strategy).
    #[test]
    fn generated_forward_dynamics_balances_power((case, s) in common::with_state(common::vacuum_case(1..=8))) {
        let model = case.model();
        let tau = Dynamics::inverse_dynamics(&model, &s.q(), &s.qd(), &s.qdd());
        let result = check_power(&model, &case.chain, &s.q(), &s.qd(), &tau);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// Energy conservation without torque along RK4 runs of the generated dynamics.
    #[test]
    fn generated_forward_dynamics_conserves_energy((case, s) in common::with_state(common::vacuum_case(1..=8))) {
        let result = check_energy_balance(&case.model(), &case.chain, &s.q(), &s.qd(), &Torque::none(case.joints()));
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }

    /// T(t) − T(0) = work, with random smooth torques.
    #[test]
    fn generated_forward_dynamics_gains_the_work_done((case, s, k, phase) in case_state_coefficients()) {
        let torque = torque_for(&case, &s, &k, &phase);
        let result = check_energy_balance(&case.model(), &case.chain, &s.q(), &s.qd(), &torque);
        prop_assert!(result.is_ok(), "{}", result.unwrap_err());
    }
}

/// The baked VCUUV: conservation and work balance from a bent, fast state.
#[test]
fn baked_vcuuv_energy_balance() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    let none = Torque::none(4);
    check_energy_balance(&common::VCUUV, &case.chain, &s.q(), &s.qd(), &none).unwrap();
    let torque = torque_for(&case, &s, &[0.5, 0.3, 0.8, 0.2], &[0.0, 1.0, 2.0, 3.0]);
    check_energy_balance(&common::VCUUV, &case.chain, &s.q(), &s.qd(), &torque).unwrap();
    let tau = DVector::from_vec(vec![3.0, -1.0, 0.5, 0.2]);
    check_power(&common::VCUUV, &case.chain, &s.q(), &s.qd(), &tau).unwrap();
}

fn vcuuv_state() -> State {
    State::new(&[0.3, -0.2, 0.4, -0.5], &[1.0, -2.0, 3.0, -4.0], &[0.0; 4])
}

/// The checks have teeth: forward dynamics without the Coriolis term, with its sign
/// flipped, or with one acceleration 1 % off breaks both the pointwise power balance and
/// the conservation of energy along a simulation.
#[test]
fn energy_checks_reject_wrong_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    let tau = DVector::from_vec(vec![3.0, -1.0, 0.5, 0.2]);
    let none = Torque::none(4);
    for mutation in [
        Mutation::ForwardDynamicsWithoutCoriolis,
        Mutation::ForwardDynamicsCoriolisSignFlipped,
        Mutation::ForwardDynamicsEntry(2),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        common::assert_rejects(
            &format!("{mutation:?}, power"),
            check_power(&mutant, &case.chain, &s.q(), &s.qd(), &tau),
            "power",
        );
        common::assert_rejects(
            &format!("{mutation:?}, simulation"),
            check_energy_balance(&mutant, &case.chain, &s.q(), &s.qd(), &none),
            "energy balance",
        );
    }
}

/// The work balance has teeth of its own: forward dynamics that drops the joint torque, flips
/// its sign, or takes one joint's torque 1 % too large is exact when no torque acts (the
/// torque-free power and conservation checks accept it, so only the torque-driven property can
/// tell), but breaks dT/dt = q̇·τ pointwise and T(t) − T(0) = ∫ q̇·τ dt along a run driven by
/// the dissipative torque.
#[test]
fn work_balance_checks_reject_wrong_torque_models() {
    let case = Case::vcuuv();
    let s = vcuuv_state();
    let tau = DVector::from_vec(vec![3.0, -1.0, 0.5, 0.2]);
    let zero = DVector::zeros(4);
    let none = Torque::none(4);
    let driven = torque_for(&case, &s, &[0.5, 0.3, 0.8, 0.2], &[0.0, 1.0, 2.0, 3.0]);
    check_energy_balance(&case.model(), &case.chain, &s.q(), &s.qd(), &driven).unwrap();
    for mutation in [
        Mutation::ForwardDynamicsWithoutTorque,
        Mutation::ForwardDynamicsTorqueSignFlipped,
        Mutation::ForwardDynamicsTorqueEntry(0),
        Mutation::ForwardDynamicsTorqueEntry(3),
    ] {
        let mutant = Mutant {
            model: case.model(),
            mutation,
        };
        check_power(&mutant, &case.chain, &s.q(), &s.qd(), &zero)
            .unwrap_or_else(|e| panic!("{mutation:?} without torque: {e}"));
        check_energy_balance(&mutant, &case.chain, &s.q(), &s.qd(), &none)
            .unwrap_or_else(|e| panic!("{mutation:?} without torque: {e}"));
        common::assert_rejects(
            &format!("{mutation:?}, power"),
            check_power(&mutant, &case.chain, &s.q(), &s.qd(), &tau),
            "power",
        );
        common::assert_rejects(
            &format!("{mutation:?}, driven simulation"),
            check_energy_balance(&mutant, &case.chain, &s.q(), &s.qd(), &driven),
            "energy balance",
        );
    }
}
