/* libFuzzer harness for tri_controller_init / tri_controller_step (verify/checks/fuzzing.py builds it with
 * clang -fsanitize=fuzzer,address,undefined, once in double and once with -DTRI_SINGLE_PRECISION, and
 * writes fuzz_switches.h beside it from airframes.tricopter.tables).
 *
 * The input is a 2-byte header, then 9-byte records over one flat vector v = [tri_params | tri_gains |
 * tri_measurement | tri_reference | dt] of tri_real, which starts at the default vehicle, the default
 * gains (tri_gains_default), a tilted hover and dt = 1 ms.
 *   - header byte 0: the law, fuzz_laws[byte % FUZZ_N_LAWS] (airframes.tricopter.tables.LAW_NAMES: RISE, PD, PAPER);
 *   - header byte 1: bit e switches extension e of fuzz_switches.h (airframes.tricopter.tables.PAPER_OFF's fields, in
 *     order: envelope, observer, filter_hz, motor_lead, servo_lag) on, at its fuzz_switch on-value, or off
 *     (its PAPER_OFF entries 0); the records may then move any gain within its valid range or out of it.
 *   - record (op, 8 bytes), index = (op & 127) % (N_V + 1): index N_V runs 1 + (byte 1 % 16) steps (after
 *     tri_controller_init if params or gains changed); otherwise, if op >= 128, v[index] = the 8 bytes as a
 *     double (so NaN, Inf, huge, subnormal), else v[index] = v[index] 2^(s / 16) + x, with s the signed
 *     byte 5 and x the signed fixed-point bytes 1..4 in [-128, 128): a scale keeps a gain's sign and
 *     walks it across its range.
 * A value beyond the range of tri_real becomes +-Inf (as IEEE 754 rounds it, without C's undefined cast).
 * After every init and step it traps unless:
 *   - the status is a tri_status code, and cmd->f, cmd->delta and every other member are finite;
 *   - the status is not TRI_OK whenever an input is not finite: a params or gains entry given to init,
 *     or a measurement, reference entry or dt given to the step;
 *   - f is within [f_min, f_max] and |delta| <= delta_max of the parameters the controller holds,
 *     and two consecutive good steps move delta by at most delta_rate_max dt, plus two ulps of 1 for
 *     the rounding of the clamp (f = 0, delta = 0 when init failed);
 *   - with the envelope on, no step is refused for its thrust (TRI_ERR_THRUST), and a good step's
 *     thrust demand T is within T_max (to TOL) and its reference attitude tilts at most tilt_max (to ANGLE_TOL);
 *   - every tri_real of the controller's state (w onwards: the RISE, observer, filter, lead and servo
 *     states, and init's constants) is finite. */
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "tricopter.h"
#include "fuzz_switches.h"

#define N_V (TRI_N_PARAMS + TRI_N_GAINS + TRI_NX + TRI_N_REFERENCE + 1)
#define GAINS TRI_N_PARAMS
#define MEASUREMENT (TRI_N_PARAMS + TRI_N_GAINS)
#define REFERENCE (MEASUREMENT + TRI_NX)
#define HEADER 2
#define RECORD 9
#ifdef TRI_SINGLE_PRECISION
#define EPS FLT_EPSILON
#define REAL_MAX FLT_MAX
#define TOL 1e-5 /* relative tolerance of the envelope's thrust bound: rounding in tri_real */
#else
#define EPS DBL_EPSILON
#define REAL_MAX DBL_MAX
#define TOL 1e-9
#endif
/* The tilt bound holds to the rounding of the angles, an absolute error: near pi/2 a relative bound on
   cos(tilt) asks for more than tri_real has (float, tilt_max 1.569: cos off by 1.9e-5 relative while the
   angle is 2.8e-8 rad, 0.2 ulp, beyond tilt_max; the worst measured was 7.2e-8 rad in float, 2.2e-16 in
   double). 16 ulps of 1 rad. */
#define ANGLE_TOL (16 * EPS)

typedef char params_are_flat[sizeof(tri_params) == TRI_N_PARAMS * sizeof(tri_real) ? 1 : -1];
typedef char gains_are_flat[sizeof(tri_gains) == TRI_N_GAINS * sizeof(tri_real) ? 1 : -1];
typedef char measurement_is_flat[sizeof(tri_measurement) == TRI_NX * sizeof(tri_real) ? 1 : -1];
typedef char reference_is_flat[sizeof(tri_reference) == TRI_N_REFERENCE * sizeof(tri_real) ? 1 : -1];
typedef char state_is_flat[(sizeof(tri_controller) - offsetof(tri_controller, w)) % sizeof(tri_real) == 0 ? 1 : -1];

static int is_finite(tri_real x) { return x - x == 0; }

static int all_finite(const tri_real *x, size_t n) {
  size_t i;
  for (i = 0; i < n; ++i)
    if (!is_finite(x[i])) return 0;
  return 1;
}

/* The tilt of the thrust axis z_B from the vertical at roll phi and pitch theta [rad]: cos(tilt) =
   cos(phi) cos(theta), written as an atan2 that stays accurate at small tilts and near pi/2. */
static double tilt(tri_real phi, tri_real theta) {
  const double sp = sin((double)phi), cp = cos((double)phi), st = sin((double)theta), ct = cos((double)theta);
  return atan2(sqrt(sp * sp + cp * cp * st * st), cp * ct);
}

static void check(int ok) {
  if (!ok) __builtin_trap();
}

static tri_real to_real(double x) {
  if (x > REAL_MAX) return (tri_real)INFINITY;
  if (x < -REAL_MAX) return (tri_real)-INFINITY;
  return (tri_real)x;
}

static void start(tri_real *v, unsigned switches) {
  static const double y[TRI_NX] = {1.5, -0.5, 1.5, 0, 0, 0, 0.0873, -0.0873, 0.1745, 0, 0, 0};
  static const double r[TRI_N_REFERENCE] = {2, 0, 2, 0, 0.0628, 0, -0.00197, 0, 0, 0, -6.2e-5, 0, 0, 0};
  tri_params p;
  tri_gains g;
  int i;
  tri_params_default(&p);
  tri_gains_default(&g);
  memcpy(v, &p, sizeof p);
  memcpy(v + GAINS, &g, sizeof g);
  for (i = 0; i < FUZZ_N_SWITCH; ++i)
    v[GAINS + fuzz_switch[i].entry] = (switches >> fuzz_switch[i].extension & 1u) ? to_real(fuzz_switch[i].on) : 0;
  for (i = 0; i < TRI_NX; ++i) v[MEASUREMENT + i] = (tri_real)y[i];
  for (i = 0; i < TRI_N_REFERENCE; ++i) v[REFERENCE + i] = (tri_real)r[i];
  v[N_V - 1] = (tri_real)1e-3;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  tri_real v[N_V], last_delta = 0;
  tri_controller c;
  tri_measurement y;
  tri_reference r;
  tri_command cmd;
  int configured = 0, last_ok = 0, config_finite = 1, law, status, i;
  size_t k;
  if (size < HEADER) return 0;
  law = fuzz_laws[data[0] % FUZZ_N_LAWS];
  start(v, data[1]);
  memset(&c, 0, sizeof c); /* init leaves its constants (A_inv, ...) unwritten when it fails */
  for (k = HEADER; k + RECORD <= size; k += RECORD) {
    const unsigned op = data[k], index = (op & 127u) % (N_V + 1);
    unsigned repeat;
    if (index < N_V) {
      if (op >= 128) {
        double value;
        memcpy(&value, data + k + 1, sizeof value);
        v[index] = to_real(value);
      } else {
        int32_t fixed;
        memcpy(&fixed, data + k + 1, sizeof fixed);
        v[index] = to_real((double)v[index] * exp2((int8_t)data[k + 5] / 16.0) + (double)fixed / 16777216.0);
      }
      if (index < MEASUREMENT) configured = 0;
      continue;
    }
    if (!configured) {
      tri_params p;
      tri_gains g;
      memcpy(&p, v, sizeof p);
      memcpy(&g, v + GAINS, sizeof g);
      config_finite = all_finite(v, MEASUREMENT);
      status = tri_controller_init(&c, &p, &g, law);
      check(status == c.status && status >= TRI_OK && status <= TRI_ERR_NUMERIC && status != TRI_ERR_NULL &&
            status != TRI_ERR_ARG);
      check(config_finite || status != TRI_OK);
      configured = 1;
      last_ok = 0;
    }
    for (repeat = 1u + data[k + 1] % 16u; repeat > 0; --repeat) {
      const tri_real dt = v[N_V - 1];
      const int finite_input = config_finite && all_finite(v + MEASUREMENT, TRI_NX + TRI_N_REFERENCE + 1);
      memcpy(&y, v + MEASUREMENT, sizeof y);
      memcpy(&r, v + REFERENCE, sizeof r);
      status = tri_controller_step(&c, &y, &r, dt, &cmd);
      check(status == cmd.status && status >= TRI_OK && status <= TRI_ERR_NUMERIC && status != TRI_ERR_NULL);
      check(finite_input || status != TRI_OK);
      check(all_finite((const tri_real *)&cmd, TRI_N_COMMAND));
      if (c.status != TRI_OK) {
        check(cmd.f[0] == 0 && cmd.f[1] == 0 && cmd.f[2] == 0 && cmd.delta == 0);
      } else {
        for (i = 0; i < 3; ++i) check(cmd.f[i] >= c.params.f_min && cmd.f[i] <= c.params.f_max);
        check(cmd.delta >= -c.params.delta_max && cmd.delta <= c.params.delta_max);
        if (status == TRI_OK && last_ok) {
          /* the clamp rounds delta_last +- slew: allow two ulps of 1 for |delta| < 2 (found by this harness
             at a slew of 7e-12 rad) */
          const tri_real slew = c.params.delta_rate_max * dt;
          check((double)cmd.delta - last_delta <= (double)slew + 2 * EPS &&
                (double)last_delta - cmd.delta <= (double)slew + 2 * EPS);
        }
      }
      if (c.status == TRI_OK && c.gains.envelope == 1) {
        check(status != TRI_ERR_THRUST);
        if (status == TRI_OK) {
          check(cmd.T <= 3.0 * c.params.f_max * c.gains.thrust_range[1] * (1.0 + TOL));
          check(tilt(cmd.eta_d[0], cmd.eta_d[1]) <= (double)c.gains.tilt_max + ANGLE_TOL);
        }
      }
      check(all_finite(c.w, (sizeof c - offsetof(tri_controller, w)) / sizeof(tri_real)));
      if (status == TRI_OK) {
        last_ok = 1;
        last_delta = cmd.delta;
      }
    }
  }
  return 0;
}
