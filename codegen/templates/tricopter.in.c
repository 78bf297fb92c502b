{{ banner }}
#include "tricopter.h"

#include <float.h>
#include <math.h>

/* Every NaN and Inf test below is IEEE-754 arithmetic (0 x == 0, x - x == 0), which
   -ffinite-math-only (also part of -ffast-math and -Ofast) lets the compiler fold to "true": a NaN
   measurement would then return TRI_OK with f = 0.  Such a build is refused rather than disarmed;
   the other fast-math flags are harmless, so add -fno-finite-math-only after them for this file
   (generated/CMakeLists.txt does). */
#if defined(__clang__)
/* clang's -fassociative-math with -fno-signed-zeros (in -ffast-math, with no macro to tell) folds
   0 x == 0 too: this file keeps IEEE semantics whatever the flags */
#pragma float_control(precise, on)
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#if defined(__FAST_MATH__)
#error "tricopter.c: -ffast-math (or -Ofast) implies -ffinite-math-only, which removes the NaN/Inf checks of tri_controller_step: add -fno-finite-math-only after it for this file"
#else
#error "tricopter.c: -ffinite-math-only removes the NaN/Inf checks of tri_controller_step: compile this file without it (or add -fno-finite-math-only)"
#endif
#endif
{% macro all_finite(terms) %}(TRI_C(0.0) * {{ terms|join(" + TRI_C(0.0) * ") }} == TRI_C(0.0)){% endmacro %}

/* Maths in the precision of tri_real (and TRI_C literals, tricopter.h), so float builds do no
 * double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}f
{% endfor %}
#define TRI_EPS FLT_EPSILON
#else
{% for fn in math_functions %}
#define TRI_{{ fn|upper }} {{ fn }}
{% endfor %}
#define TRI_EPS DBL_EPSILON
#endif
#define TRI_INF ((tri_real)HUGE_VAL)
#define TRI_ALLOC_TOL (TRI_C({{ allocation_rounding }}) * TRI_EPS) /* airframes.tricopter.tables.ALLOCATION_ROUNDING */
/* Out of line: the allocation's rare last resort, whose registers would otherwise be saved on its
   common paths too. */
#if defined(__GNUC__)
#define TRI_NOINLINE __attribute__((noinline))
#else
#define TRI_NOINLINE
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
  tri_real probe; /* the sum of the results the others reach and of the inputs no result reaches
                     (codegen/nonfinite.py): finite if they all are */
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
{% if not fn.internal %}

int {{ fn.name }}({{ fn.c_params }}) {
  if ({{ fn.null_check }}) return TRI_ERR_NULL;
  return {{ fn.name }}_body({{ fn.arg_names }});
}
{% endif %}
{% endfor %}

/* Disarm *c: every step returns status and holds f = 0, delta = 0. */
static int tri_disarm(tri_controller *c, int status) {
  int i;
  c->status = status;
  c->started = 0;
  c->side_force = c->thrust_last = TRI_C(0.0);
  c->delta_last = TRI_C(0.0);
  c->servo_cs[0] = TRI_C(1.0), c->servo_cs[1] = TRI_C(0.0);
  c->servo_est = c->servo_end[0] = c->servo_end[1] = TRI_C(0.0);
  for (i = 0; i < 3; ++i) c->w[i] = c->z[i] = c->d[i] = c->q[i] = c->f_last[i] = c->slew_cs[i] = TRI_C(0.0);
  for (i = 0; i < {{ n_estimate }}; ++i) c->est[i] = TRI_C(0.0);
  /* no slew kept yet: a slew delta_rate_max dt is never negative, so the first saturated step computes its cos
     and sin, also when a subnormal dt makes it 0 (which the cached 0 had matched, with cos and sin 0) */
  c->slew_cs[0] = TRI_C(-1.0);
{% for term in filter_terms %}
  {{ term.state }} = TRI_C(0.0);
{% endfor %}
  return status;
}

{% include "tricopter/templates/allocation.in.c" %}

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
  {
    /* A build that assumes finite maths by a route the #error above cannot see (-U__FINITE_MATH_ONLY__ with
       -ffast-math, a pragma) folds every step's NaN and Inf tests to "finite": it does not arm.  The
       volatile keeps the NaN unknown to the compiler, and the test is the steps' own. */
    volatile tri_real probe = (tri_real)NAN;
    const tri_real nan_probe = probe;
    if ({{ all_finite(["nan_probe"]) }}) return tri_disarm(c, TRI_ERR_NUMERIC);
  }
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
  (void)tri_allocation_matrix_body(p, c->A);
  (void)tri_allocation_constants_body(p, c->A, c->alloc);
  (void)tri_envelope_limits_body(p, &c->gains, c->limits);
  return TRI_OK;
}

int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation) {
  int status;
  if (!p || !wrench || !f || !delta || !saturation) return TRI_ERR_NULL;
  status = tri_check_params(p);
  if (status != TRI_OK) return status;
  if (!({{ all_finite(["wrench[0]", "wrench[1]", "wrench[2]", "wrench[3]"]) }} && delta_lo <= delta_hi)) return TRI_ERR_ARG;
  if (delta_lo < -p->delta_max) delta_lo = -p->delta_max;
  if (delta_hi > p->delta_max) delta_hi = p->delta_max;
  if (delta_lo > delta_hi) return TRI_ERR_ARG;
  if (tri_wrench_inverse_body(p, wrench, f, delta) != TRI_OK) return TRI_ERR_NUMERIC;
  if (tri_within_limits(p, delta_lo, delta_hi, f[2] * TRI_COS(*delta), f, *delta)) {
    *saturation = 0;
  } else {
    tri_alloc s;
    tri_real side_force, thrust, servo_cs[2], A[16], consts[TRI_N_ALLOC];
    const tri_real edges[4] = {TRI_COS(delta_lo), TRI_SIN(delta_lo), TRI_COS(delta_hi), TRI_SIN(delta_hi)};
    (void)tri_allocation_matrix_body(p, A);
    (void)tri_allocation_constants_body(p, A, consts);
    tri_alloc_setup(&s, p, A, consts, delta_lo, delta_hi, edges);
    *saturation = tri_saturate(&s, wrench[0], wrench + 1, f, delta, &side_force, &thrust, servo_cs);
  }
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

tri_real tri_wrap_angle(tri_real angle) {
  if (angle >= TRI_C(3.141592653589793) || angle < -TRI_C(3.141592653589793)) /* the floor only off [-pi, pi) */
    angle -= TRI_C(6.283185307179586) * TRI_FLOOR((angle + TRI_C(3.141592653589793)) / TRI_C(6.283185307179586));
  return angle;
}

/* The measurement the step uses: each field low-passed from the last good step's by backward Euler,
 * x_f += blend (x - x_f) with blend = w dt / (1 + w dt), w = 2 pi filter_hz of the field (stable at any
 * cutoff), the yaw through its difference wrapped to [-pi, pi); a cutoff of 0, or the first step,
 * passes y through. */
static void tri_filter(const tri_controller *c, const tri_measurement *y, tri_real dt, tri_measurement *out) {
  const tri_real two_pi_dt = TRI_C(6.283185307179586) * dt;
  tri_real blend, step;
  if (!c->started) {
    *out = *y;
    return;
  }
{% for field in filter_fields %}
  if (c->gains.filter_hz[{{ field.index }}] != TRI_C(0.0)) {
    blend = c->gains.filter_hz[{{ field.index }}] * two_pi_dt;
    blend = blend / (TRI_C(1.0) + blend);
{% for term in field.terms %}
{% if term.wrapped %}
    step = tri_wrap_angle({{ term.input }} - {{ term.state }});
{% else %}
    step = {{ term.input }} - {{ term.state }};
{% endif %}
    {{ term.output }} = {{ term.state }} + blend * step;
{% endfor %}
  } else {
{% for term in field.terms %}
    {{ term.output }} = {{ term.input }};
{% endfor %}
  }
{% endfor %}
}

{% include "tricopter/templates/actuators.in.c" %}

/* tri_controller_update on *c's state, the observer's from its start (z, d and est 0, observer_start 1) when
 * fresh; whether every result is finite.  RISE starts on the controller's first step whatever the observer does. */
static int tri_run_update(const tri_controller *c, const tri_measurement *y_f, const tri_reference *r, tri_real dt,
                      int fresh, tri_command *cmd, tri_update *upd) {
  static const tri_real zero[{{ n_estimate }}] = {TRI_C(0.0)};
  const tri_real rise_start = (c->law != TRI_LAW_PD && !c->started) ? TRI_C(1.0) : TRI_C(0.0);
  return tri_controller_update_body(&c->params, &c->gains, y_f, r, c->A_inv, c->limits, c->side_force, c->thrust_last,
                                    c->w, fresh ? zero : c->z, fresh ? zero : c->d, fresh ? zero : c->est, rise_start,
                                    fresh ? TRI_C(1.0) : TRI_C(0.0), dt, cmd, upd) == TRI_OK;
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
       The update tests its results, and the inputs a select or clamp drops (the envelope's
       clamped vertical demand drops xi_d_dddot[2]), for NaN and Inf (a sum of them beyond the
       range, of results near 1e306, counts as an overflow); only when one is not finite are the
       inputs searched for the cause. */
    int finite = tri_run_update(c, &y_f, r, dt, !c->started, cmd, &upd);
    int cause = finite ? TRI_OK : tri_nonfinite_cause(y, r);
    if (cause == TRI_ERR_NUMERIC && c->started) {
      /* An estimate that overflowed (a huge but finite measurement went into it) would refuse every later step,
         since a refused step keeps its state: the observer restarts from this measurement, as on the first step. */
      finite = tri_run_update(c, &y_f, r, dt, 1, cmd, &upd);
      cause = finite ? TRI_OK : TRI_ERR_NUMERIC;
    }
    if (cause == TRI_ERR_MEASUREMENT || cause == TRI_ERR_REFERENCE) return tri_hold(c, cmd, cause);
    if (!(y->eta[1] < TRI_PITCH_LIMIT && y->eta[1] > -TRI_PITCH_LIMIT)) return tri_hold(c, cmd, TRI_ERR_ATTITUDE);
    /* a NaN lift is an overflow (TRI_ERR_NUMERIC below), not a demand for downward thrust */
    if (upd.lift <= TRI_C(0.0)) return tri_hold(c, cmd, TRI_ERR_THRUST);
    if (!finite) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
  }
  {
    /* the servo's travel, and from the second step its slew from the last command */
    const tri_real slew = c->params.delta_rate_max * dt;
    const tri_real *slew_cs = c->slew_cs;
    tri_real lo = -c->params.delta_max, hi = c->params.delta_max, thrust, servo_cs[2], slew_new[3], servo_est;
    if (c->started && c->delta_last - slew > lo) lo = c->delta_last - slew;
    if (c->started && c->delta_last + slew < hi) hi = c->delta_last + slew;
    if (tri_within_limits(&c->params, lo, hi, upd.tail_a, cmd->f, cmd->delta)) {
      cmd->saturation = 0;
      thrust = cmd->T;
      servo_cs[0] = upd.tail_a / cmd->f[2], servo_cs[1] = upd.side_force / cmd->f[2]; /* f3 >= tail_a > 0 */
    } else {
      /* The window's edges: +-delta_max's from init; a slew edge is the last command's direction
         turned by the slew, whose cos and sin are kept for the last dt (a loop's dt rarely changes). */
      tri_alloc s;
      tri_real edges[4], cc, ss, sc, cs;
      if (slew != slew_cs[0]) slew_new[0] = slew, slew_new[1] = TRI_COS(slew), slew_new[2] = TRI_SIN(slew), slew_cs = slew_new;
      cc = c->servo_cs[0] * slew_cs[1], ss = c->servo_cs[1] * slew_cs[2]; /* the turns' products, shared */
      sc = c->servo_cs[1] * slew_cs[1], cs = c->servo_cs[0] * slew_cs[2];
      if (lo == -c->params.delta_max) {
        edges[0] = c->alloc[TRI_ALLOC_COS_MAX], edges[1] = -c->alloc[TRI_ALLOC_SIN_MAX];
      } else {
        edges[0] = cc + ss, edges[1] = sc - cs;
      }
      if (hi == c->params.delta_max) {
        edges[2] = c->alloc[TRI_ALLOC_COS_MAX], edges[3] = c->alloc[TRI_ALLOC_SIN_MAX];
      } else {
        edges[2] = cc - ss, edges[3] = sc + cs;
      }
      tri_alloc_setup(&s, &c->params, c->A, c->alloc, lo, hi, edges);
      cmd->saturation = tri_saturate(&s, cmd->T, cmd->tau, cmd->f, &cmd->delta, &upd.side_force, &thrust, servo_cs);
      if (!tri_allocated(cmd, upd.side_force, thrust)) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
    }
    servo_est = cmd->delta;
    if (c->gains.servo_lag > TRI_C(0.0)) {
      servo_est = tri_servo_aware(c, dt, cmd, &upd.side_force, &thrust);
      if (!tri_allocated(cmd, upd.side_force, thrust)) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
    }
    /* no step fails from here on: *c changes */
    c->thrust_last = thrust;
    c->servo_cs[0] = servo_cs[0], c->servo_cs[1] = servo_cs[1];
    c->servo_est = servo_est;
    if (slew_cs == slew_new) for (i = 0; i < 3; ++i) c->slew_cs[i] = slew_new[i];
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
  for (i = 0; i < {{ n_estimate }}; ++i) c->est[i] = upd.est_next[i];
  c->y_f = y_f;
  c->delta_last = cmd->delta;
  c->side_force = upd.side_force;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
