/* Closed-loop harness for `tririse simulate`: the controller (sim_controller.c, double or float)
 * drives the generated 6-DOF plant (tri_dynamics, double), integrated by classical RK4.  Not part
 * of generated/: it is the test bench, built with the generated sources.
 *
 * The controller runs every dt with the plant state as its measurement; its command (f, delta)
 * is held over the n_sub RK4 steps of h = dt / n_sub that follow.  The disturbance torque is
 * sampled by the caller at every RK4 stage time t_j, t_j + h/2, t_j + h of RK4 step j, so
 * tau_d holds 2 * n_steps * n_sub + 1 rows of 3: row 2j is t_j, row 2j + 1 is t_j + h/2.
 * Arrays are flat and row-major: ref has n_steps rows of TRI_N_REFERENCE, x_log n_steps + 1 rows
 * of TRI_NX, cmd_log n_steps rows of TRI_N_COMMAND (the tri_command members in order).
 */
#include "tricopter.h"

int sim_controller_init(const double *params, const double *gains, int law);
int sim_controller_step(const double *y, const double *r, double dt, double *command);
int tri_sim_run(const double *plant, const double *ctrl_params, const double *gains, int law,
                const double *x0, const double *ref, const double *tau_d, long n_steps, int n_sub,
                double dt, double *x_log, double *cmd_log);

static void axpy(double *out, const double *x, double a, const double *d) {
  int i;
  for (i = 0; i < TRI_NX; ++i) out[i] = x[i] + a * d[i];
}

static void rk4(const tri_params *p, double *x, const double f[3], double delta, const double *tau_d,
                double h) {
  double k1[TRI_NX], k2[TRI_NX], k3[TRI_NX], k4[TRI_NX], tmp[TRI_NX];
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

/* Returns TRI_OK, or the first non-OK status of the controller's init or step. */
int tri_sim_run(const double *plant, const double *ctrl_params, const double *gains, int law,
                const double *x0, const double *ref, const double *tau_d, long n_steps, int n_sub,
                double dt, double *x_log, double *cmd_log) {
  tri_params p;
  double x[TRI_NX], *pv = (double *)&p;
  long k;
  int i, j, status = sim_controller_init(ctrl_params, gains, law);
  if (status != TRI_OK) return status;
  for (i = 0; i < TRI_N_PARAMS; ++i) pv[i] = plant[i];
  for (i = 0; i < TRI_NX; ++i) x[i] = x_log[i] = x0[i];
  for (k = 0; k < n_steps; ++k) {
    double *cmd = cmd_log + k * TRI_N_COMMAND;
    status = sim_controller_step(x, ref + k * TRI_N_REFERENCE, dt, cmd);
    if (status != TRI_OK) return status;
    for (j = 0; j < n_sub; ++j) rk4(&p, x, cmd, cmd[3], tau_d + 6 * (k * n_sub + j), dt / n_sub);
    for (i = 0; i < TRI_NX; ++i) x_log[(k + 1) * TRI_NX + i] = x[i];
  }
  return TRI_OK;
}
