{{ banner }}
#include "tricopter.h"

#include <math.h>
{% macro all_finite(terms) %}(TRI_C(0.0) * {{ terms|join(" + TRI_C(0.0) * ") }} == TRI_C(0.0)){% endmacro %}

/* Maths in the precision of tri_real (and TRI_C literals, tricopter.h), so float builds do no
 * double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}f
{% endfor %}
#else
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}
{% endfor %}
#endif

/* 0 x is 0 for every finite x and NaN for NaN and +-Inf, so one comparison of the sum tests a
 * whole struct for finiteness (all_finite below), at two flops a member. */

void tri_params_default(tri_params *p) {
  if (!p) return;
{% for lhs, rhs in param_defaults %}
  {{ lhs }} = {{ rhs }};
{% endfor %}
}

void tri_gains_default(tri_gains *g) {
  if (!g) return;
{% for lhs, rhs in gain_defaults %}
  {{ lhs }} = {{ rhs }};
{% endfor %}
}
{% for fn in functions %}

/* {{ fn.eq }}: {{ fn.doc }}.  CasADi: {{ fn.n_instructions }} instructions, {{ fn.n_operations }} operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int {{ fn.name }}_body({{ fn.c_params }}) {
{% if fn.checked %}
  tri_real probe; /* the sum of the results the others reach (codegen/nonfinite.py): finite if they all are */
{% endif %}
{% for name in fn.unused %}
  (void){{ name }};
{% endfor %}
  {
{% for line in fn.body %}
  {{ line }}
{% endfor %}
  }
{% if fn.checked %}
  if (!(probe - probe == TRI_C(0.0))) return TRI_ERR_NUMERIC;
{% endif %}
  return TRI_OK;
}

int {{ fn.name }}({{ fn.c_params }}) {
  if ({{ fn.null_check }}) return TRI_ERR_NULL;
  return {{ fn.name }}_body({{ fn.arg_names }});
}
{% endfor %}

/* Disarm *c: every step returns status and holds f = 0, delta = 0. */
static int tri_disarm(tri_controller *c, int status) {
  int i;
  c->status = status;
  c->started = 0;
  c->side_force = c->thrust_last = TRI_C(0.0);
  c->delta_last = TRI_C(0.0);
  for (i = 0; i < 3; ++i) c->w[i] = c->z[i] = c->d[i] = c->q[i] = c->f_last[i] = TRI_C(0.0);
{% for term in filter_terms %}
  {{ term.state }} = TRI_C(0.0);
{% endfor %}
  return status;
}

{% macro checker(name, ctype, ptr, checks) %}
/* The first field of *{{ ptr }} out of range (documented at tri_controller_init), or TRI_OK. */
static int {{ name }}(const {{ ctype }} *{{ ptr }}) {
  int i;
{% for check in checks %}
  {{ check }}
{% endfor %}
  return TRI_OK;
}
{% endmacro %}
{{ checker("tri_check_params", "tri_params", "p", invalid_params) }}
{{ checker("tri_check_gains", "tri_gains", "g", invalid_gains) }}
int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law) {
  int i, status;
  if (!c || !p || !g) return TRI_ERR_NULL;
  if (law != TRI_LAW_RISE && law != TRI_LAW_PD && law != TRI_LAW_PAPER) return tri_disarm(c, TRI_ERR_ARG);
  status = tri_check_params(p);
  if (status == TRI_OK) status = tri_check_gains(g);
  if (status != TRI_OK) return tri_disarm(c, status);
  (void)tri_disarm(c, TRI_OK);
  c->params = *p;
  c->gains = *g;
  if (law == TRI_LAW_PAPER) {
{% for term in paper_off %}
    {{ term }} = TRI_C(0.0);
{% endfor %}
  }
  c->law = law;
  for (i = 0; i < 3; ++i) c->f_last[i] = p->f_min;
  (void)tri_allocation_inverse_body(p, c->A_inv);
  (void)tri_envelope_limits_body(p, &c->gains, c->limits);
  return TRI_OK;
}

/* Whether the exact inverse (f, delta, tail_a = f3 cos(delta)) is within every limit, the servo
 * within [lo, hi]; then it is the command.  Inline, so that an unsaturated step pays a few compares
 * and no call. */
static int tri_within_limits(const tri_params *p, tri_real lo, tri_real hi, tri_real tail_a, const tri_real f[3],
                             tri_real delta) {
  return tail_a > TRI_C(0.0) && delta >= lo && delta <= hi && f[0] >= p->f_min && f[0] <= p->f_max &&
         f[1] >= p->f_min && f[1] <= p->f_max && f[2] >= p->f_min && f[2] <= p->f_max;
}

/* The saturating allocation (documented at tri_controller_step) of an exact inverse that is not
 * tri_within_limits, for servo angles in [lo, hi].  In: f and *delta of the exact inverse, tail_a =
 * f3 cos(delta) and *side_force = f3 sin(delta) of it.  Out: the command and its side force.
 * Returns the TRI_SAT_* bits. */
static int tri_saturate(const tri_params *p, tri_real lo, tri_real hi, tri_real T, const tri_real tau[3],
                        tri_real tail_a, tri_real f[3], tri_real *delta, tri_real *side_force) {
  tri_real d = *delta, F[9], dir[3], rp[3], lambda = TRI_C(1.0), t_lo, t_hi, t = T;
  int i, j, flags = TRI_SAT_YAW;
  /* a3 <= 0: the tail would have to push down; tilt as far as allowed towards the side force. */
  if (!(tail_a > TRI_C(0.0))) d = *side_force >= TRI_C(0.0) ? hi : lo;
  if (d < lo) d = lo;
  if (d > hi) d = hi;
  if (d != *delta) flags |= TRI_SAT_SERVO;
  (void)tri_allocation_fixed_servo_body(p, d, F);
  for (i = 0; i < 3; ++i) {
    dir[i] = F[3 * i];
    rp[i] = F[3 * i + 1] * tau[0] + F[3 * i + 2] * tau[1];
  }
  /* Largest lambda with max_i (f_min - lambda rp_i) / dir_i <= min_j (f_max - lambda rp_j) / dir_j. */
  for (i = 0; i < 3; ++i) {
    for (j = 0; j < 3; ++j) {
      const tri_real slope = rp[j] / dir[j] - rp[i] / dir[i], room = p->f_max / dir[j] - p->f_min / dir[i];
      if (slope * lambda > room) lambda = room > TRI_C(0.0) ? room / slope : TRI_C(0.0);
    }
  }
  if (lambda < TRI_C(1.0)) flags |= TRI_SAT_ROLL_PITCH;
  t_lo = (p->f_min - lambda * rp[0]) / dir[0];
  t_hi = (p->f_max - lambda * rp[0]) / dir[0];
  for (i = 1; i < 3; ++i) {
    const tri_real a = (p->f_min - lambda * rp[i]) / dir[i], b = (p->f_max - lambda * rp[i]) / dir[i];
    if (a > t_lo) t_lo = a;
    if (b < t_hi) t_hi = b;
  }
  if (t < t_lo) t = t_lo;
  if (t > t_hi) t = t_hi;
  if (t != T) flags |= TRI_SAT_THRUST;
  /* Moving the thrust or scaling roll-pitch is what puts a motor on a limit. */
  if (flags & (TRI_SAT_THRUST | TRI_SAT_ROLL_PITCH)) flags |= TRI_SAT_MOTOR;
  for (i = 0; i < 3; ++i) {
    f[i] = dir[i] * t + lambda * rp[i];
    if (f[i] < p->f_min) f[i] = p->f_min; /* rounding, or a thrust range no direction fits */
    if (f[i] > p->f_max) f[i] = p->f_max;
  }
  *delta = d;
  *side_force = f[2] * TRI_SIN(d);
  return flags;
}

int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation) {
  tri_real side_force, tail_a;
  int status;
  if (!p || !wrench || !f || !delta || !saturation) return TRI_ERR_NULL;
  status = tri_check_params(p);
  if (status != TRI_OK) return status;
  if (!({{ all_finite(["wrench[0]", "wrench[1]", "wrench[2]", "wrench[3]"]) }} && delta_lo <= delta_hi)) return TRI_ERR_ARG;
  if (delta_lo < -p->delta_max) delta_lo = -p->delta_max;
  if (delta_hi > p->delta_max) delta_hi = p->delta_max;
  if (delta_lo > delta_hi) return TRI_ERR_ARG;
  if (tri_wrench_inverse_body(p, wrench, f, delta) != TRI_OK) return TRI_ERR_NUMERIC;
  side_force = f[2] * TRI_SIN(*delta);
  tail_a = f[2] * TRI_COS(*delta);
  *saturation = tri_within_limits(p, delta_lo, delta_hi, tail_a, f, *delta)
                    ? 0
                    : tri_saturate(p, delta_lo, delta_hi, wrench[0], wrench + 1, tail_a, f, delta, &side_force);
  if (!{{ all_finite(["f[0]", "f[1]", "f[2]", "*delta"]) }}) return TRI_ERR_NUMERIC;
  return TRI_OK;
}

/* Why a step whose results are not all finite failed: a NaN or Inf in its inputs, or an overflow. */
static int tri_nonfinite_cause(const tri_measurement *y, const tri_reference *r) {
  if (!{{ all_finite(measurement_terms) }}) return TRI_ERR_MEASUREMENT;
  if (!{{ all_finite(reference_terms) }}) return TRI_ERR_REFERENCE;
  return TRI_ERR_NUMERIC;
}

/* A failed step: hold the last good actuator command, zero the rest. */
static int tri_hold(const tri_controller *c, tri_command *cmd, int status) {
  int i;
{% for term in command_terms %}
  {{ term }} = TRI_C(0.0);
{% endfor %}
  for (i = 0; i < 3; ++i) cmd->f[i] = c->f_last[i];
  cmd->delta = c->delta_last;
  cmd->saturation = 0;
  cmd->status = status;
  return status;
}

/* The measurement the step uses: each field low-passed from the last good step's by backward Euler,
 * x_f += k (x - x_f) with k = w dt / (1 + w dt), w = 2 pi filter_hz of the field (stable at any
 * cutoff), the yaw through its difference wrapped to [-pi, pi); a cutoff of 0, or the first step,
 * passes y through. */
static void tri_filter(const tri_controller *c, const tri_measurement *y, tri_real dt, tri_measurement *out) {
  const tri_real two_pi_dt = TRI_C(6.283185307179586) * dt;
  tri_real k, step;
  if (!c->started) {
    *out = *y;
    return;
  }
{% for field in filter_fields %}
  if (c->gains.filter_hz[{{ field.index }}] != TRI_C(0.0)) {
    k = c->gains.filter_hz[{{ field.index }}] * two_pi_dt;
    k = k / (TRI_C(1.0) + k);
{% for term in field.terms %}
    step = {{ term.input }} - {{ term.state }};
{% if term.wrapped %}
    if (step >= TRI_C(3.141592653589793) || step < -TRI_C(3.141592653589793)) /* the floor only off [-pi, pi) */
      step -= TRI_C(6.283185307179586) * TRI_FLOOR((step + TRI_C(3.141592653589793)) / TRI_C(6.283185307179586));
{% endif %}
    {{ term.output }} = {{ term.state }} + k * step;
{% endfor %}
  } else {
{% for term in field.terms %}
    {{ term.output }} = {{ term.input }};
{% endfor %}
  }
{% endfor %}
}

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

int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd) {
  tri_update upd;
  tri_measurement y_f;
  int i;
  if (!c || !y || !r || !cmd) return TRI_ERR_NULL;
  if (c->status != TRI_OK) return tri_hold(c, cmd, c->status);
  if (!(dt > TRI_C(0.0) && dt <= (tri_real)TRI_DT_MAX)) return tri_hold(c, cmd, TRI_ERR_DT);
  tri_filter(c, y, dt, &y_f);
  {
    /* RISE starts bumpless: its first step, from the w = 0 of init, sets w = (k_s + 1) s, so u(0) = 0;
       PD keeps w = 0.
       The update tests its results for NaN and Inf (a sum of them beyond the range, of results
       near 1e306, counts as an overflow); only when one is not finite are the inputs searched
       for the cause. */
    const int finite =
        tri_controller_update_body(&c->params, &c->gains, &y_f, r, c->A_inv, c->limits, c->side_force, c->thrust_last,
                                   c->w, c->z, c->d, (c->law != TRI_LAW_PD && !c->started) ? TRI_C(1.0) : TRI_C(0.0),
                                   c->started ? TRI_C(0.0) : TRI_C(1.0), dt, cmd, &upd) == TRI_OK;
    const int cause = finite ? TRI_OK : tri_nonfinite_cause(y, r);
    if (cause == TRI_ERR_MEASUREMENT || cause == TRI_ERR_REFERENCE) return tri_hold(c, cmd, cause);
    if (!(y->eta[1] < TRI_PITCH_LIMIT && y->eta[1] > -TRI_PITCH_LIMIT)) return tri_hold(c, cmd, TRI_ERR_ATTITUDE);
    if (!(upd.lift > TRI_C(0.0))) return tri_hold(c, cmd, TRI_ERR_THRUST);
    if (!finite) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
  }
  {
    /* the servo's travel, and from the second step its slew from the last command */
    const tri_real slew = c->params.delta_rate_max * dt;
    tri_real lo = -c->params.delta_max, hi = c->params.delta_max;
    if (c->started && c->delta_last - slew > lo) lo = c->delta_last - slew;
    if (c->started && c->delta_last + slew < hi) hi = c->delta_last + slew;
    if (tri_within_limits(&c->params, lo, hi, upd.tail_a, cmd->f, cmd->delta)) {
      cmd->saturation = 0;
      c->thrust_last = cmd->T;
    } else {
      cmd->saturation = tri_saturate(&c->params, lo, hi, cmd->T, cmd->tau, upd.tail_a, cmd->f, &cmd->delta,
                                     &upd.side_force);
      /* the re-solve at a clamped servo angle divides by the geometry: with degenerate parameters
         (l sin(alpha) underflowing, found by the fuzzer) it can overflow, and such a command is
         never returned */
      if (!(TRI_C(0.0) * (cmd->f[0] + cmd->f[1] + cmd->f[2] + cmd->delta + upd.side_force) == TRI_C(0.0)))
        return tri_hold(c, cmd, TRI_ERR_NUMERIC);
      c->thrust_last = cmd->f[0] + cmd->f[1] + cmd->f[2] * TRI_COS(cmd->delta);
    }
  }
  if (c->law != TRI_LAW_PD) {
    const int roll_pitch = cmd->saturation & TRI_SAT_ROLL_PITCH, yaw = cmd->saturation & TRI_SAT_YAW;
    c->w[0] = roll_pitch ? upd.w_now[0] : upd.w_next[0];
    c->w[1] = roll_pitch ? upd.w_now[1] : upd.w_next[1];
    c->w[2] = yaw ? upd.w_now[2] : upd.w_next[2];
  }
  /* the observer's model (thrust_last) is the allocated thrust, which the lead makes the motors deliver */
  if (c->gains.motor_lead[0] > TRI_C(0.0)) tri_lead(c, dt, cmd->f);
  for (i = 0; i < 3; ++i) {
    c->f_last[i] = cmd->f[i];
    c->z[i] = upd.z_next[i];
    c->d[i] = upd.d_next[i];
  }
  c->y_f = y_f;
  c->delta_last = cmd->delta;
  c->side_force = upd.side_force;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
