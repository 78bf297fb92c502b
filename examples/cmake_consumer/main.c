/* examples/cmake_consumer/main.c: one controller step from a level hover 10 cm below the setpoint,
 * using only the public header: its defaults, its limits and its status codes.  Exits 0 when the
 * step succeeds, its thrusts lie within the motor limits and its servo angle within delta_max. */
#include "tricopter.h"

int main(void) {
  tri_controller c;
  tri_params p;
  tri_gains g;
  tri_measurement y = {{0, 0, TRI_C(1.9)}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  tri_reference r = {{0, 0, 2}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0, 0};
  tri_command cmd;
  const tri_real dt = TRI_DT_MAX / 100; /* 1 kHz */
  int i;
  tri_params_default(&p);
  tri_gains_default(&g);
  if (tri_controller_init(&c, &p, &g, TRI_LAW_RISE) != TRI_OK) return 1;
  if (y.eta[1] >= TRI_PITCH_LIMIT || y.eta[1] <= -TRI_PITCH_LIMIT) return 2;
  if (tri_controller_step(&c, &y, &r, dt, &cmd) != TRI_OK) return 3;
  for (i = 0; i < 3; ++i) {
    if (!(cmd.f[i] >= p.f_min && cmd.f[i] <= p.f_max)) return 4;
  }
  return cmd.delta >= -p.delta_max && cmd.delta <= p.delta_max ? 0 : 5;
}
