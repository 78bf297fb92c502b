/* Closed-loop harness for `tririse simulate`: the controller (sim_controller.c, double or float)
 * drives the generated 6-DOF plant (tri_dynamics, double), integrated by classical RK4.  Not part
 * of generated/: it is the test bench, built with the generated sources.
 *
 * The controller runs every dt with the plant state as its measurement; its command (f, delta)
 * is held over the n_sub RK4 steps of h = dt / n_sub that follow.  The disturbance torque is a
 * sum of sines (rows of sines: axis, amplitude [N m], frequency [Hz], phase [rad]) and steps
 * (rows of steps: axis, amplitude [N m], time [s]), evaluated at every RK4 stage time i h / 2,
 * in order.  Each sine advances by a fixed rotation per stage time instead of calling sin (the
 * recurrence drifts by about i * 1e-16 relative: 1e-10 over 10^6 stage times).
 * Arrays are flat and row-major: ref has n_steps rows of TRI_N_REFERENCE, x_log n_steps + 1 rows
 * of TRI_NX, cmd_log n_steps rows of TRI_N_COMMAND (the tri_command members in order), tau_log
 * n_steps rows of 3 (the disturbance at each controller sample time).
 */
#include <math.h>

#include "tricopter.h"

#define MAX_SINES 64

typedef struct {
  int n_sines, n_steps;
  const double *sines, *steps;
  double half_h; /* [s] the spacing of the stage times */
  long i;        /* the stage time index the phasors are at */
  double c[MAX_SINES], s[MAX_SINES], dc[MAX_SINES], ds[MAX_SINES];
} disturbance;

int sim_controller_init(const double *params, const double *gains, int law);
int sim_controller_step(const double *y, const double *r, double dt, double *command);
int tri_sim_run(const double *plant, const double *ctrl_params, const double *gains, int law,
                const double *x0, const double *ref, int n_sines, const double *sines, int n_dsteps,
                const double *dsteps, long n_steps, int n_sub, double dt, double *x_log, double *cmd_log,
                double *tau_log, int *status_log, long *flown);

static int start(disturbance *d) {
  int k;
  if (d->n_sines > MAX_SINES) return -1;
  d->i = 0;
  for (k = 0; k < d->n_sines; ++k) {
    const double w = 2.0 * 3.141592653589793 * d->sines[4 * k + 2] * d->half_h;
    d->c[k] = cos(d->sines[4 * k + 3]);
    d->s[k] = sin(d->sines[4 * k + 3]);
    d->dc[k] = cos(w);
    d->ds[k] = sin(w);
  }
  return 0;
}

/* tau_d [N m] at the current stage time index, then advance to the next. */
static void next_torque(disturbance *d, double out[3]) {
  const double t = (double)d->i * d->half_h;
  int k;
  out[0] = out[1] = out[2] = 0.0;
  for (k = 0; k < d->n_sines; ++k) {
    const double c = d->c[k], s = d->s[k];
    out[(int)d->sines[4 * k]] += d->sines[4 * k + 1] * s;
    d->c[k] = c * d->dc[k] - s * d->ds[k];
    d->s[k] = s * d->dc[k] + c * d->ds[k];
  }
  for (k = 0; k < d->n_steps; ++k) {
    const double *s = d->steps + 3 * k;
    if (t >= s[2]) out[(int)s[0]] += s[1];
  }
  ++d->i;
}

static void axpy(double *out, const double *x, double a, const double *d) {
  int i;
  for (i = 0; i < TRI_NX; ++i) out[i] = x[i] + a * d[i];
}

/* One RK4 step of h under the rotor force F_B and torque tau_B (held) plus the disturbance;
 * tau_d[0..2] holds the disturbance at its start and is left at its end. */
static void rk4(const tri_params *p, double *x, const double F_B[3], const double tau_B[3], disturbance *d,
                double tau_d[9], double h) {
  double k1[TRI_NX], k2[TRI_NX], k3[TRI_NX], k4[TRI_NX], tmp[TRI_NX], torque[9];
  int i;
  next_torque(d, tau_d + 3);
  next_torque(d, tau_d + 6);
  for (i = 0; i < 9; ++i) torque[i] = tau_B[i % 3] + tau_d[i];
  (void)tri_rigid_body(p, x, F_B, torque, k1);
  axpy(tmp, x, h / 2, k1);
  (void)tri_rigid_body(p, tmp, F_B, torque + 3, k2);
  axpy(tmp, x, h / 2, k2);
  (void)tri_rigid_body(p, tmp, F_B, torque + 3, k3);
  axpy(tmp, x, h, k3);
  (void)tri_rigid_body(p, tmp, F_B, torque + 6, k4);
  for (i = 0; i < TRI_NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  for (i = 0; i < 3; ++i) tau_d[i] = tau_d[6 + i];
}

/* Flies n_steps controller steps, as firmware would: a step that fails holds the last good command
 * (tri_controller_step does) and the flight goes on; status_log gets every step's status.  Stops
 * early only when the plant state is no longer finite.  *flown is the number of steps whose end
 * state is finite (x_log rows 0 .. *flown are the flight); returns TRI_OK, or init's status (then
 * nothing is flown). */
int tri_sim_run(const double *plant, const double *ctrl_params, const double *gains, int law,
                const double *x0, const double *ref, int n_sines, const double *sines, int n_dsteps,
                const double *dsteps, long n_steps, int n_sub, double dt, double *x_log, double *cmd_log,
                double *tau_log, int *status_log, long *flown) {
  disturbance d;
  tri_params p;
  double x[TRI_NX], tau_d[9], F_B[3], tau_B[3], *pv = (double *)&p;
  long k;
  int i, j, status = sim_controller_init(ctrl_params, gains, law);
  *flown = 0;
  if (status != TRI_OK) return status;
  d.n_sines = n_sines;
  d.n_steps = n_dsteps;
  d.sines = sines;
  d.steps = dsteps;
  d.half_h = dt / n_sub / 2;
  if (start(&d) != 0) return TRI_ERR_ARG;
  next_torque(&d, tau_d);
  for (i = 0; i < TRI_N_PARAMS; ++i) pv[i] = plant[i];
  for (i = 0; i < TRI_NX; ++i) x[i] = x_log[i] = x0[i];
  for (k = 0; k < n_steps; ++k) {
    double *cmd = cmd_log + k * TRI_N_COMMAND;
    double sum = 0.0;
    status_log[k] = sim_controller_step(x, ref + k * TRI_N_REFERENCE, dt, cmd);
    for (i = 0; i < 3; ++i) tau_log[3 * k + i] = tau_d[i];
    (void)tri_rotor_forces(&p, cmd, cmd[3], F_B, tau_B); /* the command is held over the step */
    for (j = 0; j < n_sub; ++j) rk4(&p, x, F_B, tau_B, &d, tau_d, dt / n_sub);
    for (i = 0; i < TRI_NX; ++i) sum += 0.0 * x[i];
    if (sum != 0.0) break; /* NaN: the state left the reals, and nothing after this is a flight */
    for (i = 0; i < TRI_NX; ++i) x_log[(k + 1) * TRI_NX + i] = x[i];
    *flown = k + 1;
  }
  return TRI_OK;
}
