/* examples/firmware_loop.c: tri_controller_step at 1 kHz in flight firmware, the default gains
 * (tri_gains_default: the paper's, with every extension).  The five extern functions are the board's; everything else is
 * generated/.  Build with -DTRI_SINGLE_PRECISION on an FPU-single MCU such as the STM32F4. */
#include "tricopter.h"

void wait_for_1khz_tick(void);                            /* timer interrupt or RTOS delay */
void read_state(tri_measurement *y);                      /* estimator: xi, xi_dot, eta, omega_body */
void read_setpoint(tri_reference *r);                     /* guidance: xi_d and derivatives, psi_d */
void write_actuators(const tri_real f[3], tri_real delta); /* ESC thrusts [N], servo [rad] */
void fail_safe(int status);                               /* enum tri_status */
void control_task(void);


void control_task(void) {
  static tri_controller controller; /* plain data: no heap, no hidden state */
  tri_params params;
  tri_gains gains;
  tri_params_default(&params); /* the vehicle of the parameter file; adjust at run time if needed */
  tri_gains_default(&gains);   /* the paper's gains, every extension on */
  if (tri_controller_init(&controller, &params, &gains, TRI_LAW_RISE) != TRI_OK) fail_safe(TRI_ERR_ARG);
  for (;;) {
    tri_measurement y;
    tri_reference r;
    tri_command cmd;
    wait_for_1khz_tick();
    read_state(&y);
    read_setpoint(&r);
    if (tri_controller_step(&controller, &y, &r, (tri_real)0.001, &cmd) != TRI_OK) {
      fail_safe(cmd.status);
      continue;
    }
    write_actuators(cmd.f, cmd.delta);
  }
}
