/* The controller seen by sim_harness.c through flat double arrays, so that the harness's double
 * plant can drive tri_controller built in double or, with -DTRI_SINGLE_PRECISION and its symbols
 * renamed (sim/closed_loop.py), in float.  Test bench only: one controller, in a static. */
#include "tricopter.h"

int sim_controller_init(const double *params, const double *gains, int law);
int sim_controller_step(const double *y, const double *r, double dt, double *command, int *saturation);

/* Every struct below holds only tri_real members, laid out as its TRI_N_* flat vector. */
typedef char params_are_flat[sizeof(tri_params) == TRI_N_PARAMS * sizeof(tri_real) ? 1 : -1];
typedef char gains_are_flat[sizeof(tri_gains) == TRI_N_GAINS * sizeof(tri_real) ? 1 : -1];
typedef char measurement_is_flat[sizeof(tri_measurement) == TRI_NX * sizeof(tri_real) ? 1 : -1];
typedef char reference_is_flat[sizeof(tri_reference) == TRI_N_REFERENCE * sizeof(tri_real) ? 1 : -1];

static tri_controller controller;

static void load(tri_real *dst, const double *src, int n) {
  int i;
  for (i = 0; i < n; ++i) dst[i] = (tri_real)src[i];
}

int sim_controller_init(const double *params, const double *gains, int law) {
  tri_params p;
  tri_gains g;
  load((tri_real *)&p, params, TRI_N_PARAMS);
  load((tri_real *)&g, gains, TRI_N_GAINS);
  return tri_controller_init(&controller, &p, &g, law);
}

int sim_controller_step(const double *y, const double *r, double dt, double *command, int *saturation) {
  tri_measurement m;
  tri_reference ref;
  tri_command cmd;
  const tri_real *out = (const tri_real *)&cmd;
  int i, status;
  load((tri_real *)&m, y, TRI_NX);
  load((tri_real *)&ref, r, TRI_N_REFERENCE);
  status = tri_controller_step(&controller, &m, &ref, (tri_real)dt, &cmd);
  for (i = 0; i < TRI_N_COMMAND; ++i) command[i] = (double)out[i]; /* the tri_real members precede status */
  *saturation = cmd.saturation;
  return status;
}
