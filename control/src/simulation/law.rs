//! The controller as the loop runs it: the continuous computed-torque law with its
//! measurement noise, the digital controller's sample-and-hold, and the compensation of a
//! plant's gravity and friction (see the module docs of [`super`], "Controller").

use dynamics::Dynamics;

use super::{ControllerTiming, Quantizer, SimulationConfig, SimulationError};
use crate::actuator::ActuatorLimits;
use crate::computed_torque::ComputedTorque;
use crate::feedforward::Feedforward;

/// Working buffers of the step loop (allocated once per run); every vector has one value per
/// joint unless said otherwise.
pub(super) struct Work {
    /// Desired angles, rad (from the feedforward, or the exact series for the metrics).
    pub q_d: Vec<f64>,
    /// Desired rates, rad/s.
    pub qd_d: Vec<f64>,
    /// Desired accelerations, rad/s².
    pub qdd_d: Vec<f64>,
    /// Feedforward torque, N·m.
    pub tau_ff: Vec<f64>,
    /// Measured angles, rad.
    pub q_meas: Vec<f64>,
    /// Measured rates, rad/s.
    pub qd_meas: Vec<f64>,
    /// Proportional feedback, N·m.
    pub up: Vec<f64>,
    /// Derivative feedback, N·m.
    pub ud: Vec<f64>,
    /// Actuator torque (after saturation; plus the load inside the vector field), N·m.
    pub u: Vec<f64>,
    /// Disturbance torque of this step, N·m.
    pub load: Vec<f64>,
    /// Plant accelerations, rad/s².
    pub qdd: Vec<f64>,
    /// The next state of an exact step, 2N.
    pub stage: Vec<f64>,
    /// The exact step's input at the step's start, middle and end (and a spare), 2N each.
    pub k: [Vec<f64>; 4],
}

impl Work {
    /// Buffers for `n` joints.
    pub fn new(n: usize) -> Self {
        let v = || vec![0.0; n];
        Self {
            q_d: v(),
            qd_d: v(),
            qdd_d: v(),
            tau_ff: v(),
            q_meas: v(),
            qd_meas: v(),
            up: v(),
            ud: v(),
            u: v(),
            load: v(),
            qdd: v(),
            stage: vec![0.0; 2 * n],
            k: [
                vec![0.0; 2 * n],
                vec![0.0; 2 * n],
                vec![0.0; 2 * n],
                vec![0.0; 2 * n],
            ],
        }
    }
}

/// The computed-torque law u = τ_ff(t) + K_p (q_d − q_meas) + K_d (q̇_d − q̇_meas), clamped
/// to the actuator limits when the run saturates, with the plant's gravity and friction
/// compensated in the feedforward.
pub(super) struct ControlLaw<'a, D: ?Sized> {
    /// The plant whose gravity and friction are compensated.
    pub plant: &'a D,
    /// The designed controller.
    pub controller: &'a ComputedTorque,
    /// The desired state and feedforward.
    pub feedforward: &'a mut Feedforward,
    /// The plant's gravity and friction, as the feedforward adds them.
    pub compensation: Compensation,
    /// The actuator limits.
    pub limits: &'a ActuatorLimits,
    /// Whether the torque is clamped to the limits.
    pub saturation: bool,
}

impl<D: Dynamics + ?Sized> ControlLaw<'_, D> {
    /// The torque at time `t` from the measurement in `w.q_meas`, `w.qd_meas`: `w.u` and its
    /// parts `w.tau_ff`, `w.up`, `w.ud` (N·m); returns the bit mask of clamped joints.
    pub fn measured(&mut self, t: f64, w: &mut Work) -> Result<u64, SimulationError> {
        self.feedforward
            .eval_into(t, &mut w.q_d, &mut w.qd_d, &mut w.tau_ff)?;
        self.compensation
            .apply(self.plant, &w.q_d, &w.qd_d, &mut w.tau_ff);
        self.controller
            .feedback_into(&w.q_d, &w.qd_d, &w.q_meas, &w.qd_meas, &mut w.up, &mut w.ud);
        for i in 0..w.u.len() {
            w.u[i] = w.tau_ff[i] + w.up[i] + w.ud[i];
        }
        Ok(if self.saturation {
            self.limits.saturate(&mut w.u)
        } else {
            0
        })
    }

    /// The continuous law at `(t, state)`: the state measured with the noise sample `noise`
    /// (`[position (N); velocity (N)]`, none without noise), then [`Self::measured`].
    pub fn continuous(
        &mut self,
        t: f64,
        state: &[f64],
        noise: Option<&[f64]>,
        w: &mut Work,
    ) -> Result<u64, SimulationError> {
        let n = w.u.len();
        for i in 0..n {
            w.q_meas[i] = state[i] + noise.map_or(0.0, |r| r[i]);
            w.qd_meas[i] = state[n + i] + noise.map_or(0.0, |r| r[n + i]);
        }
        self.measured(t, w)
    }
}

/// A digital controller's memory: it samples every `period` seconds, measures the quantized
/// position and its backward difference, and holds the torque until the next sample.
pub(super) struct DigitalSampler {
    /// Integration steps between samples.
    every: usize,
    /// Sample period, s.
    period: f64,
    /// The position quantizer, if any.
    quantizer: Option<Quantizer>,
    /// The previous sample's measured position, rad.
    q_prev: Vec<f64>,
    /// The held torque and its parts `[u; τ_ff; u_p; u_d]`, N·m.
    held: Vec<f64>,
    /// The last sample's measurement error `[position (rad); velocity (rad/s)]`.
    error: Vec<f64>,
    /// Whether no sample has been taken yet.
    first: bool,
    /// The clamped joints of the held torque.
    mask: u64,
}

impl DigitalSampler {
    /// The sampler of `config`'s digital controller on `n` joints, sampling every `every`
    /// integration steps of `h` seconds; `None` for a continuous controller.
    pub fn of(config: &SimulationConfig, n: usize, every: Option<usize>, h: f64) -> Option<Self> {
        let ControllerTiming::Digital { quantizer, .. } = config.timing else {
            return None;
        };
        let every = every?;
        Some(DigitalSampler {
            every,
            period: every as f64 * h,
            quantizer,
            q_prev: vec![0.0; n],
            held: vec![0.0; 4 * n],
            error: vec![0.0; 2 * n],
            first: true,
            mask: 0,
        })
    }

    /// Whether the controller samples at integration step `s`.
    pub fn due(&self, s: usize) -> bool {
        s.is_multiple_of(self.every)
    }

    /// Takes a sample at time `t` of the true state `x` with the noise sample `noise`, and
    /// holds the torque `law` computes from it. At the first sample the previous position is
    /// the current one (velocity estimate 0 plus noise).
    pub fn sample<D: Dynamics + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        noise: Option<&[f64]>,
        law: &mut ControlLaw<'_, D>,
        w: &mut Work,
    ) -> Result<(), SimulationError> {
        let n = self.q_prev.len();
        for i in 0..n {
            let mut q = x[i] + noise.map_or(0.0, |r| r[i]);
            if let Some(qz) = &self.quantizer {
                q = qz.quantize(q);
            }
            if self.first {
                self.q_prev[i] = q;
            }
            let qd = (q - self.q_prev[i]) / self.period + noise.map_or(0.0, |r| r[n + i]);
            self.q_prev[i] = q;
            w.q_meas[i] = q;
            w.qd_meas[i] = qd;
            self.error[i] = q - x[i];
            self.error[n + i] = qd - x[n + i];
        }
        self.first = false;
        self.mask = law.measured(t, w)?;
        self.held[..n].copy_from_slice(&w.u);
        self.held[n..2 * n].copy_from_slice(&w.tau_ff);
        self.held[2 * n..3 * n].copy_from_slice(&w.up);
        self.held[3 * n..].copy_from_slice(&w.ud);
        Ok(())
    }

    /// The held torque u, N·m.
    pub fn torque(&self) -> &[f64] {
        &self.held[..self.q_prev.len()]
    }

    /// The held torque's parts: feedforward, proportional and derivative, N·m.
    pub fn parts(&self) -> [&[f64]; 3] {
        let n = self.q_prev.len();
        [
            &self.held[n..2 * n],
            &self.held[2 * n..3 * n],
            &self.held[3 * n..],
        ]
    }

    /// The last sample's position (rad) and velocity (rad/s) measurement errors.
    pub fn measurement_error(&self) -> [&[f64]; 2] {
        let n = self.q_prev.len();
        [&self.error[..n], &self.error[n..]]
    }

    /// The clamped joints of the held torque.
    pub fn mask(&self) -> u64 {
        self.mask
    }
}

/// The nonlinear part of the computed-torque feedforward of a plant with gravity or joint
/// friction (docs/model.md §13.2): the linear feedforward M q̈_d + Ω' q̇_d + E' q_d already
/// holds the damping and the gravity stiffness at q = 0, so this adds
/// g(q_d) − ∂g/∂q(0) q_d + (τ_f(q̇_d) − d q̇_d), from the plant's own gravity and friction
/// (the model-error study scales M, Ω, E only). Nothing for a plant without them.
pub(super) struct Compensation {
    /// ∂g/∂q(0), row-major, and the damping coefficients; `None` without gravity or friction.
    terms: Option<(Vec<f64>, Vec<f64>)>,
}

impl Compensation {
    /// The compensation of `plant`: its gravity stiffness at q = 0 and joint damping, kept
    /// only when it has gravity or friction at all.
    pub fn of<D: Dynamics + ?Sized>(plant: &D) -> Compensation {
        let n = plant.links();
        let (mut k, mut d) = (vec![0.0; n * n], vec![0.0; n]);
        plant.gravity_stiffness(&vec![0.0; n], &mut k);
        plant.joint_damping(&mut d);
        // A plant has gravity or friction when g or τ_f is non-zero at a generic state.
        let probe: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let (mut g, mut f) = (vec![0.0; n], vec![0.0; n]);
        plant.gravity(&probe, &mut g);
        plant.joint_friction(&probe, &mut f);
        let active = g.iter().chain(&f).chain(&k).chain(&d).any(|x| *x != 0.0);
        Compensation {
            terms: active.then_some((k, d)),
        }
    }

    /// Adds the nonlinear gravity and friction at the desired state (`q_d` rad, `qd_d`
    /// rad/s) to the feedforward torque `tau` (N·m).
    pub fn apply<D: Dynamics + ?Sized>(
        &self,
        plant: &D,
        q_d: &[f64],
        qd_d: &[f64],
        tau: &mut [f64],
    ) {
        let Some((k, d)) = &self.terms else {
            return;
        };
        let n = q_d.len();
        let (mut g, mut f) = (vec![0.0; n], vec![0.0; n]);
        plant.gravity(q_d, &mut g);
        plant.joint_friction(qd_d, &mut f);
        for i in 0..n {
            let kq: f64 = (0..n).map(|j| k[i * n + j] * q_d[j]).sum();
            tau[i] += g[i] - kq + f[i] - d[i] * qd_d[i];
        }
    }
}
