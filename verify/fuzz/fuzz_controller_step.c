/* libFuzzer harness for tri_controller_init / tri_controller_step (verify/checks/fuzzing.py builds it with
 * clang -fsanitize=fuzzer,address,undefined).
 *
 * The input is a list of 9-byte records over one flat vector v = [tri_params | tri_gains |
 * tri_measurement | tri_reference | dt], which starts at the default vehicle, the default gains
 * (tri_gains_default: the paper's, with every extension on), a tilted hover and dt = 1 ms.  Record (op, 8 bytes): op % (N + 1) == N runs a step (after
 * tri_controller_init if params or gains changed); otherwise it sets v[op % (N + 1)] to the 8 bytes
 * as a double if op >= 128 (so NaN, Inf, huge, subnormal), or adds their first 4 bytes as a signed
 * fixed-point number in [-128, 128).  After every step it traps unless:
 *   - the status is a tri_status code, and cmd->f, cmd->delta and every other member are finite;
 *   - f is within [f_min, f_max] and |delta| <= delta_max of the parameters the controller holds,
 *     and two consecutive good steps move delta by at most delta_rate_max dt, plus an ulp of delta
 *     for the rounding of the clamp (f = 0, delta = 0 when
 *     init failed);
 *   - with the envelope on, no step is refused for its thrust (TRI_ERR_THRUST), and a good step's
 *     thrust demand T is within T_max and its reference attitude tilts at most tilt_max (to 1e-9);
 *   - the controller state (w, z, d, q, y_f, side_force, thrust_last, f_last, delta_last, servo_est) is finite. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "tricopter.h"

#define N_V (TRI_N_PARAMS + TRI_N_GAINS + TRI_NX + TRI_N_REFERENCE + 1)
#define RECORD 9

typedef char params_are_flat[sizeof(tri_params) == TRI_N_PARAMS * sizeof(tri_real) ? 1 : -1];
typedef char gains_are_flat[sizeof(tri_gains) == TRI_N_GAINS * sizeof(tri_real) ? 1 : -1];

static int is_finite(double x) { return x - x == 0.0; }

static void check(int ok) {
  if (!ok) __builtin_trap();
}

static void start(double *v) {
  static const double y[TRI_NX] = {1.5, -0.5, 1.5, 0, 0, 0, 0.0873, -0.0873, 0.1745, 0, 0, 0};
  static const double r[TRI_N_REFERENCE] = {2, 0, 2, 0, 0.0628, 0, -0.00197, 0, 0, 0, -6.2e-5, 0, 0, 0};
  tri_params p;
  tri_gains g;
  tri_params_default(&p);
  tri_gains_default(&g);
  memcpy(v, &p, sizeof p);
  memcpy(v + TRI_N_PARAMS, &g, sizeof g);
  memcpy(v + TRI_N_PARAMS + TRI_N_GAINS, y, sizeof y);
  memcpy(v + TRI_N_PARAMS + TRI_N_GAINS + TRI_NX, r, sizeof r);
  v[N_V - 1] = 1e-3;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  double v[N_V], last_delta = 0.0;
  tri_controller c;
  tri_measurement y;
  tri_reference r;
  tri_command cmd;
  int configured = 0, last_ok = 0, status, i;
  size_t k;
  start(v);
  for (k = 0; k + RECORD <= size; k += RECORD) {
    const unsigned op = data[k], index = op % (N_V + 1);
    double value;
    if (index < N_V) {
      if (op >= 128) {
        memcpy(&value, data + k + 1, sizeof value);
      } else {
        int32_t fixed;
        memcpy(&fixed, data + k + 1, sizeof fixed);
        value = v[index] + (double)fixed / 16777216.0;
      }
      v[index] = value;
      if (index < TRI_N_PARAMS + TRI_N_GAINS) configured = 0;
      continue;
    }
    if (!configured) {
      tri_params p;
      tri_gains g;
      memcpy(&p, v, sizeof p);
      memcpy(&g, v + TRI_N_PARAMS, sizeof g);
      status = tri_controller_init(&c, &p, &g, TRI_LAW_RISE);
      check(status == c.status && status >= TRI_OK && status <= TRI_ERR_NUMERIC && status != TRI_ERR_NULL);
      configured = 1;
      last_ok = 0;
    }
    memcpy(&y, v + TRI_N_PARAMS + TRI_N_GAINS, sizeof y);
    memcpy(&r, v + TRI_N_PARAMS + TRI_N_GAINS + TRI_NX, sizeof r);
    status = tri_controller_step(&c, &y, &r, v[N_V - 1], &cmd);
    check(status == cmd.status && status >= TRI_OK && status <= TRI_ERR_NUMERIC && status != TRI_ERR_NULL);
    for (i = 0; i < TRI_N_COMMAND; ++i) check(is_finite(((const tri_real *)&cmd)[i]));
    if (c.status != TRI_OK) {
      check(cmd.f[0] == 0.0 && cmd.f[1] == 0.0 && cmd.f[2] == 0.0 && cmd.delta == 0.0);
    } else {
      for (i = 0; i < 3; ++i) check(cmd.f[i] >= c.params.f_min && cmd.f[i] <= c.params.f_max);
      check(cmd.delta >= -c.params.delta_max && cmd.delta <= c.params.delta_max);
      if (status == TRI_OK && last_ok) {
        /* the clamp rounds delta_last +- slew: allow an ulp of |delta| < 2 (found by this harness at a
           slew of 7e-12 rad) */
        const double slew = c.params.delta_rate_max * v[N_V - 1] + 0x1p-51;
        check(cmd.delta - last_delta <= slew && last_delta - cmd.delta <= slew);
      }
    }
    if (c.status == TRI_OK && c.gains.envelope == 1.0) {
      check(status != TRI_ERR_THRUST);
      if (status == TRI_OK) {
        check(cmd.T <= 3.0 * c.params.f_max * c.gains.thrust_range[1] * (1.0 + 1e-9));
        check(cos(cmd.eta_d[0]) * cos(cmd.eta_d[1]) >= cos(c.gains.tilt_max) * (1.0 - 1e-9));
      }
    }
    for (i = 0; i < 3; ++i)
      check(is_finite(c.w[i]) && is_finite(c.z[i]) && is_finite(c.d[i]) && is_finite(c.q[i]) && is_finite(c.f_last[i]));
    for (i = 0; i < TRI_NX; ++i) check(is_finite(((const tri_real *)&c.y_f)[i]));
    check(is_finite(c.side_force) && is_finite(c.thrust_last) && is_finite(c.delta_last) && is_finite(c.servo_est));
    if (status == TRI_OK) {
      last_ok = 1;
      last_delta = cmd.delta;
    }
  }
  return 0;
}
