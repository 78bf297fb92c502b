{# The tricopter's actuator terms of tri_controller_step: the motor lead of its three motors and the
   servo-aware thrusts of its tail servo, included by codegen/templates/tricopter.in.c; verify/oracle/controller.py
   is their specification. #}
/* The motor lead (motor_lead = (tau_m, tau_f), tau_m > 0): each command f led by
 * (tau_m s + 1) / (tau_f s + 1) = tau_m / tau_f + (1 - tau_m / tau_f) / (tau_f s + 1), by backward
 * Euler: q += dt / (tau_f + dt) (f - q), f = q + tau_m / tau_f (f - q), clipped to [f_min, f_max].
 * A first-order motor of time constant tau_m then answers as one of tau_f. */
static void tri_lead(tri_controller *c, tri_real dt, tri_real f[3]) {
  const tri_real b = dt / (c->gains.motor_lead[1] + dt), gain = c->gains.motor_lead[0] / c->gains.motor_lead[1];
  int i;
  for (i = 0; i < 3; ++i) {
    c->q[i] = c->started ? c->q[i] + b * (f[i] - c->q[i]) : f[i];
    f[i] = c->q[i] + gain * (f[i] - c->q[i]);
    if (f[i] < c->params.f_min) f[i] = c->params.f_min;
    if (f[i] > c->params.f_max) f[i] = c->params.f_max;
  }
}

/* Whether a saturating allocation's command, side force and thrust are finite: one that overflowed
 * (extreme parameters) is never returned.  The exact inverse's are (tri_controller_update's test). */
static int tri_allocated(const tri_command *cmd, tri_real side_force, tri_real thrust) {
  return TRI_C(0.0) * (cmd->f[0] + cmd->f[1] + cmd->f[2] + cmd->delta + side_force + thrust) == TRI_C(0.0);
}

/* The servo-aware thrusts (servo_lag = tau > 0).  The servo is modelled as a first-order lag of tau
 * behind its command u, no faster than delta_rate_max, from its estimate d0 (the first command at the
 * first step): over the step it moves by (u - d0) (1 - exp(-dt / tau)), or by delta_rate_max dt at
 * most, and its mean angle is u + (d0 - u) tau / dt (1 - exp(-dt / tau)), or d0 + half the step at
 * the rate limit.  The thrusts are allocated again for that mean angle held (a window of one angle)
 * while delta stays commanded for the demand: roll, pitch and thrust come as demanded from where the
 * servo is.  What that gives up of roll-pitch and thrust is flagged, and the motors' limits; the yaw
 * the lagging servo cannot give is not (it would hold the yaw integrator through every turn).
 * Returns the estimate at the end of the step; c keeps only 1 - exp(-dt / tau) for dt.  As dt -> 0 the
 * mean tends to d0 and the step to 0, and a subnormal dt gets that limit (to rounding). */
static tri_real tri_servo_aware(tri_controller *c, tri_real dt, tri_command *cmd, tri_real *side_force,
                                tri_real *thrust) {
  const tri_real tau = c->gains.servo_lag, u = cmd->delta, d0 = c->started ? c->servo_est : u;
  const tri_real most = c->params.delta_rate_max * dt;
  tri_real step, mean;
  /* 1 - exp(-x), x = dt / tau, by expm1: exact for a tiny x, where 1 - exp(-x) rounds to 0 */
  if (dt != c->servo_end[0]) c->servo_end[0] = dt, c->servo_end[1] = -TRI_EXPM1(-dt / tau);
  step = (u - d0) * c->servo_end[1];
  if (TRI_FABS(step) > most) {
    step = step > TRI_C(0.0) ? most : -most;
    mean = d0 + TRI_C(0.5) * step;
  } else {
    /* (1 - exp(-x)) / x, which is 1 in the limit x -> 0 (a subnormal dt; x may underflow to 0) */
    const tri_real x = dt / tau;
    mean = u + (d0 - u) * (x > TRI_C(0.0) ? c->servo_end[1] / x : TRI_C(1.0));
  }
  if (mean != u) { /* else the servo is where it is commanded */
    tri_real edges[4], delta, cs[2];
    tri_alloc s;
    edges[0] = edges[2] = TRI_COS(mean);
    edges[1] = edges[3] = TRI_SIN(mean);
    tri_alloc_setup(&s, &c->params, c->A, c->alloc, mean, mean, edges);
    cmd->saturation |= tri_saturate(&s, cmd->T, cmd->tau, cmd->f, &delta, side_force, thrust, cs) &
                       (TRI_SAT_ROLL_PITCH | TRI_SAT_THRUST | TRI_SAT_MOTOR);
  }
  return d0 + step;
}
