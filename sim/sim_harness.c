/* Closed-loop harness for `tririse simulate`: the controller (sim_controller.c, double or float)
 * drives the generated 6-DOF plant (tri_dynamics, double), integrated by classical RK4.  Not part
 * of generated/: it is the test bench, built with the generated sources.
 *
 * Its configuration and logs are the structs of sim_abi.h, which sim/closed_loop.py renders from its
 * tables (and from the dataclasses of sim/scenario.py) and fills by member name; see there for each
 * member and its unit.
 *
 * The controller runs every dt; its command (f, delta) is held over the n_sub RK4 steps of
 * h = dt / n_sub that follow.  It measures the plant state effects.delay samples ago (the initial state
 * before the run had that many), plus the row of noise for the step (noise: n_steps rows of TRI_NX,
 * or NULL for none).  The disturbance torque is a sum of sines and steps, evaluated at every RK4
 * stage time i h / 2, in order.  Each sine advances by a fixed rotation per stage time instead of
 * calling sin (the recurrence drifts by about i * 1e-16 relative: 1e-10 over 10^6 stage times).
 * Force disturbances act in {I} (kind 0 a step, 1 a gust 1 - cos, 2 a sine); they are evaluated at
 * every RK4 stage time and enter as F_I / m in the velocity derivative, as does the rotor drag of
 * sim_effects, evaluated from each stage's state.  Motors: each rotor thrust lags its
 * command by a first-order lag, time constant tau_up when rising and tau_down when falling (0 for
 * none); over each RK4 step the thrust is held at its exact average under that lag, and starts at
 * the first command.  Servo: with a lag or a rate limit, the angle moves towards its command by
 * the lag's exact step, clipped to the rate limit, and the RK4 step flies the mean of its angles at
 * the step's ends; without either it is the command.
 * Arrays are flat and row-major: ref has n_steps rows of TRI_N_REFERENCE, logs->x n_steps + 1 rows
 * of TRI_NX, logs->cmd n_steps rows of TRI_N_COMMAND (the tri_command members in order), logs->tau
 * n_steps rows of 3 (the disturbance at each controller sample time), logs->servo n_steps rows of
 * the servo's angle at the end of each step.  logs->summary gets, over the steps flown, what a Monte
 * Carlo campaign keeps of a run without reading the logs: attitude, the largest true attitude error
 * |wrap(eta - eta_d)| [rad] from t_from on, position, the sum of |xi - xi_d|^2 [m^2], and finite, 1 if
 * every command was finite (the state of a flown step always is).
 */
#include <math.h>
#include <stddef.h>

#include "tricopter.h"
#include "sim_abi.h"

/* The most sines a run holds; sim/disturbances.py reads this line and refuses more at load. */
#define MAX_SINES 64

typedef struct {
  int n_sines, n_steps;
  const sim_sine *sines;
  const sim_step *steps;
  double half_h; /* [s] the spacing of the stage times */
  long i;        /* the stage time index the phasors are at */
  double c[MAX_SINES], s[MAX_SINES], dc[MAX_SINES], ds[MAX_SINES];
} disturbance;

int sim_controller_init(const double *params, const double *gains, int law);
int sim_controller_step(const double *y, const double *r, double dt, double *command, int *saturation);

typedef struct {
  int n;
  const sim_force *rows;
} forces;

/* The entry of eta_d in a row of logs->cmd (the harness is built in double: tri_real is double). */
#define ETA_D_AT (offsetof(tri_command, eta_d) / sizeof(tri_real))

int tri_sim_run(const sim_run *run, sim_logs *logs);

/* The force disturbance [N] in {I} at time t [s]. */
static void force_at(const forces *d, double t, double out[3]) {
  int k;
  out[0] = out[1] = out[2] = 0.0;
  for (k = 0; k < d->n; ++k) {
    const sim_force *r = d->rows + k;
    const double since = t - r->at;
    double value = 0.0;
    if (since < 0.0) continue;
    if (r->kind == 0) value = r->amplitude;
    else if (r->kind == 1)
      value = since < r->duration ? r->amplitude * 0.5 * (1.0 - cos(2.0 * 3.141592653589793 * since / r->duration)) : 0.0;
    else value = r->amplitude * sin(2.0 * 3.141592653589793 * r->frequency * since + r->phase);
    out[r->axis] += value;
  }
}

/* A first-order lag over a step of h: the fraction of f - u left at its end, exp(-h / tau), and in
 * its average over the step, tau / h (1 - exp(-h / tau)); (0, 0) without a lag (tau = 0). */
typedef struct {
  double end, mean;
} lag;

static lag lag_over(double tau, double h) {
  lag out = {0.0, 0.0};
  if (tau > 0.0) {
    out.end = exp(-h / tau);
    out.mean = tau / h * (1.0 - out.end);
  }
  return out;
}

/* The exact average over a step of a motor thrust f lagging towards its command u (lags[0] rising,
 * lags[1] falling), and f advanced to the end of the step. */
static double motor_average(double *f, double u, const lag lags[2]) {
  const lag l = lags[u > *f ? 0 : 1];
  const double average = u + (*f - u) * l.mean;
  *f = u + (*f - u) * l.end;
  return average;
}

static int start(disturbance *d) {
  int k;
  if (d->n_sines > MAX_SINES) return -1;
  d->i = 0;
  for (k = 0; k < d->n_sines; ++k) {
    const double w = 2.0 * 3.141592653589793 * d->sines[k].frequency * d->half_h;
    d->c[k] = cos(d->sines[k].phase);
    d->s[k] = sin(d->sines[k].phase);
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
    out[d->sines[k].axis] += d->sines[k].amplitude * s;
    d->c[k] = c * d->dc[k] - s * d->ds[k];
    d->s[k] = s * d->dc[k] + c * d->ds[k];
  }
  for (k = 0; k < d->n_steps; ++k) {
    const sim_step *s = d->steps + k;
    if (t >= s->at) out[s->axis] += s->amplitude;
  }
  ++d->i;
}

static void axpy(double *out, const double *x, double a, const double *d) {
  int i;
  for (i = 0; i < TRI_NX; ++i) out[i] = x[i] + a * d[i];
}

/* The servo angle after a step of h from delta towards its command u: the first-order lag's exact
 * step (end = exp(-h / tau), 0 without a lag), no larger than the rate limit allows. */
static double servo_move(double delta, double u, double end, double rate, double h) {
  double step = (u - delta) * (1.0 - end);
  if (rate > 0.0 && fabs(step) > rate * h) step = step > 0.0 ? rate * h : -rate * h;
  return delta + step;
}

/* x_dot under the body wrench, plus the inertial force F_I [N] and the rotor drag as force / m in
 * the velocity derivative. */
static void plant_rate(const tri_params *p, const double *x, const double F_B[3], const double tau[3],
                       const double F_I[3], double drag, double *out) {
  double F[3] = {F_I[0], F_I[1], F_I[2]};
  int i;
  (void)tri_rigid_body(p, x, F_B, tau, out);
  if (drag > 0.0) {
    double R[9], v_B[2];
    (void)tri_rotation(p, x + TRI_X_ETA, R);
    for (i = 0; i < 2; ++i) /* the velocity in {B}, R^T xi_dot, without its z_B component */
      v_B[i] = R[i] * x[TRI_X_XI_DOT] + R[3 + i] * x[TRI_X_XI_DOT + 1] + R[6 + i] * x[TRI_X_XI_DOT + 2];
    for (i = 0; i < 3; ++i) F[i] -= drag * (R[3 * i] * v_B[0] + R[3 * i + 1] * v_B[1]);
  }
  for (i = 0; i < 3; ++i) out[TRI_X_XI_DOT + i] += F[i] / p->m;
}

/* One RK4 step of h from time t under the rotor force F_B and torque tau_B (held) plus the
 * disturbances; tau_d[0..2] holds the torque at its start and is left at its end; turbulence, NULL for none,
 * the turbulence force at the step's three stage times (3 rows of 3). */
static void rk4(const tri_params *p, double *x, const double F_B[3], const double tau_B[3], disturbance *d,
                const forces *fd, const double *turbulence, double drag, double t, double tau_d[9], double h) {
  double k1[TRI_NX], k2[TRI_NX], k3[TRI_NX], k4[TRI_NX], tmp[TRI_NX], torque[9], F_I[9];
  int i;
  next_torque(d, tau_d + 3);
  next_torque(d, tau_d + 6);
  for (i = 0; i < 9; ++i) torque[i] = tau_B[i % 3] + tau_d[i];
  for (i = 0; i < 3; ++i) force_at(fd, t + i * h / 2, F_I + 3 * i);
  if (turbulence)
    for (i = 0; i < 9; ++i) F_I[i] += turbulence[i];
  plant_rate(p, x, F_B, torque, F_I, drag, k1);
  axpy(tmp, x, h / 2, k1);
  plant_rate(p, tmp, F_B, torque + 3, F_I + 3, drag, k2);
  axpy(tmp, x, h / 2, k2);
  plant_rate(p, tmp, F_B, torque + 3, F_I + 3, drag, k3);
  axpy(tmp, x, h, k3);
  plant_rate(p, tmp, F_B, torque + 6, F_I + 6, drag, k4);
  for (i = 0; i < TRI_NX; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  for (i = 0; i < 3; ++i) tau_d[i] = tau_d[6 + i];
}

/* Flies run->n_steps controller steps, as firmware would: a step that fails holds the last good
 * command (tri_controller_step does) and the flight goes on; logs->status and logs->saturation get every
 * step's status and saturation bits.  Stops early only when the plant state is no longer finite.
 * logs->flown is the number of steps whose end state is finite (logs->x rows 0 .. flown are the
 * flight); returns TRI_OK, or init's status (then nothing is flown). */
int tri_sim_run(const sim_run *run, sim_logs *logs) {
  disturbance d;
  forces fd;
  tri_params p;
  const sim_effects *fx = &run->effects;
  const int n_sub = run->n_sub;
  const double dt = run->dt, h = dt / n_sub, *ref = run->ref, *noise = run->noise;
  double x[TRI_NX], y[TRI_NX], tau_d[9], F_B[3], tau_B[3], motor[3], servo = 0.0, *pv = (double *)&p;
  double *x_log = logs->x;
  sim_summary *summary = &logs->summary;
  const lag lags[2] = {lag_over(fx->motor_tau_up, h), lag_over(fx->motor_tau_down, h)};
  const double servo_end = lag_over(fx->servo_tau, h).end;
  const int servo_model = fx->servo_tau > 0.0 || fx->servo_rate > 0.0;
  const long delay = fx->delay;
  long k;
  int i, j, status = sim_controller_init(run->ctrl_params, run->gains, run->law);
  logs->flown = 0;
  summary->attitude = summary->position = 0.0;
  summary->finite = 1.0;
  if (status != TRI_OK) return status;
  d.n_sines = run->n_sines;
  d.n_steps = run->n_dsteps;
  d.sines = run->sines;
  d.steps = run->dsteps;
  d.half_h = h / 2;
  fd.n = run->n_forces;
  fd.rows = run->forces;
  if (start(&d) != 0 || delay < 0) return TRI_ERR_ARG;
  next_torque(&d, tau_d);
  for (i = 0; i < TRI_N_PARAMS; ++i) pv[i] = run->plant[i];
  for (i = 0; i < TRI_NX; ++i) x[i] = x_log[i] = run->x0[i];
  for (k = 0; k < run->n_steps; ++k) {
    double *cmd = logs->cmd + k * TRI_N_COMMAND;
    const double *seen = x_log + (k > delay ? k - delay : 0) * TRI_NX;
    double sum = 0.0, attitude = 0.0, position = 0.0, command = 0.0;
    for (i = 0; i < TRI_NX; ++i) y[i] = seen[i] + (noise ? noise[k * TRI_NX + i] : 0.0);
    logs->status[k] = sim_controller_step(y, ref + k * TRI_N_REFERENCE, dt, cmd, logs->saturation + k);
    for (i = 0; i < 3; ++i) logs->tau[3 * k + i] = tau_d[i];
    for (i = 0; i < 3; ++i) { /* this step's errors, from x = x(t_k), counted once the step is flown */
      double e = x[TRI_X_ETA + i] - cmd[ETA_D_AT + i], d = x[TRI_X_XI + i] - ref[k * TRI_N_REFERENCE + i];
      if (i == 2) e = tri_wrap_angle(e);
      if (fabs(e) > attitude) attitude = fabs(e);
      position += d * d;
    }
    for (i = 0; i < TRI_N_COMMAND; ++i) command += 0.0 * cmd[i];
    if (k == 0) {
      for (i = 0; i < 3; ++i) motor[i] = cmd[i];
      servo = cmd[3];
    }
    for (j = 0; j < n_sub; ++j) {
      double f[3], delta = cmd[3];
      for (i = 0; i < 3; ++i) f[i] = motor_average(&motor[i], cmd[i], lags);
      if (servo_model) {
        const double next = servo_move(servo, cmd[3], servo_end, fx->servo_rate, h);
        delta = 0.5 * (servo + next);
        servo = next;
      }
      (void)tri_rotor_forces(&p, f, delta, F_B, tau_B);
      rk4(&p, x, F_B, tau_B, &d, &fd, run->turbulence ? run->turbulence + 6 * (k * n_sub + j) : NULL, fx->rotor_drag,
          (double)(k * n_sub + j) * h, tau_d, h);
    }
    logs->servo[k] = servo_model ? servo : cmd[3];
    for (i = 0; i < TRI_NX; ++i) sum += 0.0 * x[i];
    if (sum != 0.0) break; /* NaN: the state left the reals, and nothing after this is a flight */
    for (i = 0; i < TRI_NX; ++i) x_log[(k + 1) * TRI_NX + i] = x[i];
    logs->flown = k + 1;
    if ((double)k * dt >= run->t_from && attitude > summary->attitude) summary->attitude = attitude;
    summary->position += position;
    if (command != 0.0) summary->finite = 0.0;
  }
  return TRI_OK;
}
