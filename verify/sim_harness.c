/* Closed-loop harness for `tririse simulate`: the generated controller drives the generated
 * 6-DOF plant (tri_dynamics), integrated by classical RK4.  Not part of generated/: it is the
 * test bench, built with the generated sources in double precision.
 *
 * The controller runs every dt with the plant state as its measurement; its command (f, delta)
 * is held over the n_sub RK4 steps of h = dt / n_sub that follow.  The disturbance torque is
 * sampled by the caller at every RK4 stage time t_j, t_j + h/2, t_j + h of RK4 step j, so
 * tau_d holds 2 * n_steps * n_sub + 1 rows of 3: row 2j is t_j, row 2j + 1 is t_j + h/2.
 */
#include "tricopter.h"

int tri_sim_run(const tri_params *plant, const tri_params *ctrl_params, const tri_gains *gains,
                int law, const tri_real *x0, const tri_reference *ref, const tri_real *tau_d,
                long n_steps, int n_sub, tri_real dt, tri_real *x_log, tri_command *cmd_log);

static void axpy(tri_real *out, const tri_real *x, tri_real a, const tri_real *d) {
  int i;
  for (i = 0; i < TRI_NX; ++i) out[i] = x[i] + a * d[i];
}

static void rk4(const tri_params *p, tri_real *x, const tri_real f[3], tri_real delta,
                const tri_real *tau_d, tri_real h) {
  tri_real k1[TRI_NX], k2[TRI_NX], k3[TRI_NX], k4[TRI_NX], tmp[TRI_NX];
  int i;
  (void)tri_dynamics(p, x, f, delta, tau_d, k1);
  axpy(tmp, x, h / 2, k1);
  (void)tri_dynamics(p, tmp, f, delta, tau_d + 3, k2);
  axpy(tmp, x, h / 2, k2);
  (void)tri_dynamics(p, tmp, f, delta, tau_d + 3, k3);
  axpy(tmp, x, h, k3);
  (void)tri_dynamics(p, tmp, f, delta, tau_d + 6, k4);
  for (i = 0; i < TRI_NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Returns TRI_OK, or the first non-OK status of tri_controller_init / tri_controller_step. */
int tri_sim_run(const tri_params *plant, const tri_params *ctrl_params, const tri_gains *gains,
                int law, const tri_real *x0, const tri_reference *ref, const tri_real *tau_d,
                long n_steps, int n_sub, tri_real dt, tri_real *x_log, tri_command *cmd_log) {
  tri_controller c;
  tri_measurement y;
  tri_real x[TRI_NX];
  long k;
  int i, j, status = tri_controller_init(&c, ctrl_params, gains, law);
  if (status != TRI_OK) return status;
  for (i = 0; i < TRI_NX; ++i) x[i] = x_log[i] = x0[i];
  for (k = 0; k < n_steps; ++k) {
    for (i = 0; i < 3; ++i) {
      y.xi[i] = x[TRI_X_XI + i];
      y.xi_dot[i] = x[TRI_X_XI_DOT + i];
      y.eta[i] = x[TRI_X_ETA + i];
      y.omega_body[i] = x[TRI_X_OMEGA_BODY + i];
    }
    status = tri_controller_step(&c, &y, &ref[k], dt, &cmd_log[k]);
    if (status != TRI_OK) return status;
    for (j = 0; j < n_sub; ++j) {
      rk4(plant, x, cmd_log[k].f, cmd_log[k].delta, tau_d + 6 * (k * n_sub + j), dt / n_sub);
    }
    for (i = 0; i < TRI_NX; ++i) x_log[(k + 1) * TRI_NX + i] = x[i];
  }
  return TRI_OK;
}
