/*
 * A computed-torque controller in C on the dynamics fishdyn emitted for this example's own
 * geometry (tail.toml -> tail.c, tail.h by `make generate`): the step firmware runs every
 * control period, and a three-second closed-loop simulation of the nonlinear plant (the same
 * emitted model: rigid chain plus the discrete elongated-body hydrodynamics) showing that it
 * tracks a swimming gait. Exits 1 if the tracking error does not settle below 5 mrad (what
 * remains is the torque held over each 1 ms period while the gait moves on).
 *
 * All quantities SI: rad, rad/s, rad/s^2, N m.
 */
#include "tail.h"

#include <math.h>
#include <stdio.h>

#define N TAIL_LINKS

/* Error dynamics e'' + KD e' + KP e = 0, critically damped at 5 Hz: KP = w^2, KD = 2 w. */
#define OMEGA_N (2.0 * 3.14159265358979323846 * 5.0)
static const double KP = OMEGA_N * OMEGA_N;
static const double KD = 2.0 * OMEGA_N;

/* The gait to track: joint i at amplitude A_i, 1.5 Hz, each joint lagging the previous one. */
static const double AMPLITUDE[N] = {0.30, 0.25, 0.20};
#define FREQUENCY_HZ 1.5
#define LAG 0.9

static void desired(double t, double q_d[N], double qd_d[N], double qdd_d[N])
{
    const double w = 2.0 * 3.14159265358979323846 * FREQUENCY_HZ;
    int i;
    for (i = 0; i < N; ++i) {
        const double phase = w * t - LAG * (double)i;
        q_d[i] = AMPLITUDE[i] * sin(phase);
        qd_d[i] = AMPLITUDE[i] * w * cos(phase);
        qdd_d[i] = -AMPLITUDE[i] * w * w * sin(phase);
    }
}

/*
 * One control step: the joint torques that give the tracking error the dynamics
 * e'' + KD e' + KP e = 0 on the model with the water, tau = (H + Lambda) v + c + Omega qd + E q
 * with v = qdd_d + KD (qd_d - qd) + KP (q_d - q): one call of the emitted inverse dynamics.
 */
static void computed_torque(const double q[N], const double qd[N], const double q_d[N],
                            const double qd_d[N], const double qdd_d[N], double tau[N])
{
    double v[N];
    int i;
    for (i = 0; i < N; ++i) {
        v[i] = qdd_d[i] + KD * (qd_d[i] - qd[i]) + KP * (q_d[i] - q[i]);
    }
    tail_inverse_dynamics_hydro(q, qd, v, tau);
}

/* The plant: x = [q; qd], x' = [qd; forward dynamics with the water at the held torque]. */
static void plant(const double x[2 * N], const double tau[N], double dx[2 * N])
{
    int i;
    tail_forward_dynamics_hydro(x, x + N, tau, dx + N);
    for (i = 0; i < N; ++i) {
        dx[i] = x[N + i];
    }
}

/* One classical Runge-Kutta step of the plant over dt at the held torque tau. */
static void rk4_step(double x[2 * N], const double tau[N], double dt)
{
    double k1[2 * N], k2[2 * N], k3[2 * N], k4[2 * N], y[2 * N];
    int i;
    plant(x, tau, k1);
    for (i = 0; i < 2 * N; ++i) {
        y[i] = x[i] + 0.5 * dt * k1[i];
    }
    plant(y, tau, k2);
    for (i = 0; i < 2 * N; ++i) {
        y[i] = x[i] + 0.5 * dt * k2[i];
    }
    plant(y, tau, k3);
    for (i = 0; i < 2 * N; ++i) {
        y[i] = x[i] + dt * k3[i];
    }
    plant(y, tau, k4);
    for (i = 0; i < 2 * N; ++i) {
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

int main(void)
{
    /* A 1 kHz controller, the torque held between periods; the chain starts straight at rest. */
    const double dt = 1e-3;
    const int steps = 3000;
    double x[2 * N] = {0.0};
    double worst_settled = 0.0;
    double peak_torque = 0.0;
    int k, i;
    for (k = 0; k < steps; ++k) {
        const double t = dt * (double)k;
        double q_d[N], qd_d[N], qdd_d[N], tau[N];
        desired(t, q_d, qd_d, qdd_d);
        computed_torque(x, x + N, q_d, qd_d, qdd_d, tau);
        for (i = 0; i < N; ++i) {
            if (fabs(tau[i]) > peak_torque) {
                peak_torque = fabs(tau[i]);
            }
            /* After two seconds (ten time constants of the error dynamics) the start is forgotten. */
            if (t >= 2.0 && fabs(q_d[i] - x[i]) > worst_settled) {
                worst_settled = fabs(q_d[i] - x[i]);
            }
        }
        rk4_step(x, tau, dt);
    }
    printf("computed torque on the emitted %d-link model: peak torque %.4f N m, "
           "tracking error after 2 s at most %.3e rad\n",
           N, peak_torque, worst_settled);
    return worst_settled < 5e-3 ? 0 : 1;
}
