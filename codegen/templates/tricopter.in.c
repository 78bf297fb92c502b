{{ banner }}
#include "tricopter.h"

#include <float.h>
#include <math.h>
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
#define TRI_ALLOC_TOL (TRI_C({{ allocation_rounding }}) * TRI_EPS) /* core.layout.ALLOCATION_ROUNDING */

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
  (void)tri_allocation_matrix_body(p, c->A);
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

/* The saturating allocation works on Eq. (3) in (u, v, a, b) = (f1 + f2, f1 - f2, f3 cos(delta),
 * f3 sin(delta)) (derive.allocation.reduced_rows): tau_phi = A[4] v, T = u + a,
 * tau_theta = A[8] u + A[10] a + A[11] b, tau_psi = A[12] u + A[14] a + A[15] b.  The tail's thrust
 * (a, b) lies in the sector annulus S: f3 in [f_min, f_max], delta in the window [lo, hi]. */
typedef struct {
  const tri_real *A;                  /* tri_allocation_matrix of the parameters */
  tri_real f_min, f_max, tol;         /* [N]; tol: what rounding may leave off a limit */
  tri_real c_lo, s_lo, c_hi, s_hi;    /* the window's edges, (cos, sin) */
  tri_real u_lo, u_hi, c;             /* with the roll-pitch factor: u's range, the pitch demand */
} tri_alloc;

/* Whether (a, b) lies between the window's edges (a convex cone: the window is narrower than pi). */
static int tri_in_window(const tri_alloc *s, tri_real a, tri_real b) {
  return s->c_lo * b - s->s_lo * a >= -s->tol && a * s->s_hi - b * s->c_hi >= -s->tol;
}

/* Narrows [*lo, *hi] to the b with c0 + c1 b >= 0 (to empty, *hi = -inf, if there are none). */
static void tri_cut(tri_real c0, tri_real c1, tri_real *lo, tri_real *hi) {
  if (c1 > TRI_C(0.0)) {
    if (-c0 / c1 > *lo) *lo = -c0 / c1;
  } else if (c1 < TRI_C(0.0)) {
    if (-c0 / c1 < *hi) *hi = -c0 / c1;
  } else if (c0 < TRI_C(0.0)) {
    *hi = -TRI_INF;
  }
}

/* The roots r0 <= r1 of (a0 + a1 b)^2 + b^2 = R^2 in b; 0 if the line misses the circle. */
static int tri_circle(tri_real a0, tri_real a1, tri_real R, tri_real tol, tri_real *r0, tri_real *r1) {
  const tri_real n = a1 * a1 + TRI_C(1.0), disc = R * R * n - a0 * a0;
  tri_real h;
  if (disc < -TRI_C(2.0) * R * tol * TRI_SQRT(n)) return 0;
  h = disc > TRI_C(0.0) ? TRI_SQRT(disc) : TRI_C(0.0);
  *r0 = (-a0 * a1 - h) / n;
  *r1 = (-a0 * a1 + h) / n;
  return 1;
}

/* Levels 2 and 3 on one thrust t: the feasible points with T = t are (a0 + a1 b, b), u = u0 + u1 b,
 * from the rows T and tau_theta, for b in up to two intervals iv[0..1], iv[2..3] (the inner circle
 * f3 = f_min cuts one in two).  Writes line = (a0, a1, u0, u1); returns the number of intervals. */
static int tri_thrust_line(const tri_alloc *s, tri_real t, tri_real line[4], tri_real iv[4]) {
  const tri_real *A = s->A, det = A[10] - A[8]; /* T = u + a, so the rows' determinant is A[10] - A[8] > 0 */
  const tri_real a0 = (s->c - A[8] * t) / det, a1 = -A[11] / det, u0 = t - a0, u1 = -a1;
  tri_real lo, hi, r0, r1;
  line[0] = a0, line[1] = a1, line[2] = u0, line[3] = u1;
  if (!tri_circle(a0, a1, s->f_max, s->tol, &lo, &hi)) return 0;
  tri_cut(u0 - s->u_lo + s->tol, u1, &lo, &hi);
  tri_cut(s->u_hi - u0 + s->tol, -u1, &lo, &hi);
  tri_cut(-s->s_lo * a0 + s->tol, s->c_lo - s->s_lo * a1, &lo, &hi);
  tri_cut(s->s_hi * a0 + s->tol, s->s_hi * a1 - s->c_hi, &lo, &hi);
  if (lo > hi) return 0;
  iv[0] = lo, iv[1] = hi;
  if (s->f_min > TRI_C(0.0) && tri_circle(a0, a1, s->f_min - s->tol, TRI_C(0.0), &r0, &r1) && r1 > r0 &&
      r1 > lo && r0 < hi) {
    if (r0 <= lo) return r1 <= hi ? (iv[0] = r1, 1) : 0;
    iv[1] = r0;
    if (r1 >= hi) return 1;
    iv[2] = r1, iv[3] = hi;
    return 2;
  }
  return 1;
}

/* A point (a, b) of S with front sum u, as a candidate of level 2: kept in best = (|thrust - T|,
 * a, b, u) if its thrust u + a is closer to T than best's. */
static void tri_candidate(tri_real T, tri_real a, tri_real b, tri_real u, tri_real best[4]) {
  const tri_real gap = TRI_FABS(u + a - T);
  if (gap < best[0]) best[0] = gap, best[1] = a, best[2] = b, best[3] = u;
}

/* Level 2 when no point has T: the thrust closest to T over K = {(a, b) in S: u in [u_lo, u_hi]},
 * u = (c - A[10] a - A[11] b) / A[8], a strip in (a, b).  Over each connected part of K the thrust
 * is extreme at a corner (strip edge x window edge, strip edge x circle, circle x window edge) or
 * where the outer circle touches a level line of the thrust; the candidates are those in K.
 * best as in tri_candidate. */
static void tri_closest_thrust(const tri_alloc *s, tri_real T, tri_real best[4]) {
  const tri_real *A = s->A, rho2 = A[10] * A[10] + A[11] * A[11], rho = TRI_SQRT(rho2);
  const tri_real edge_c[2] = {s->c_lo, s->c_hi}, edge_s[2] = {s->s_lo, s->s_hi}, radius[2] = {s->f_min, s->f_max};
  /* the thrust u + a = (c - A[10] a - A[11] b) / A[8] + a has the gradient (A[8] - A[10], -A[11]) / A[8] */
  const tri_real ga = A[8] - A[10], gb = -A[11], gn = TRI_SQRT(ga * ga + gb * gb);
  int i, j, k;
  for (i = 0; i < 2; ++i) {
    const tri_real u = i ? s->u_hi : s->u_lo, G = s->c - A[8] * u; /* the strip edge A[10] a + A[11] b = G */
    for (j = 0; j < 2; ++j) { /* edge i with window edge j, and with circle j */
      const tri_real q = A[10] * edge_c[j] + A[11] * edge_s[j], r = G / q; /* q > 0: the pitch lever */
      const tri_real h2 = radius[j] * radius[j] - G * G / rho2;
      if (r >= s->f_min - s->tol && r <= s->f_max + s->tol) tri_candidate(T, r * edge_c[j], r * edge_s[j], u, best);
      if (h2 >= -TRI_C(2.0) * radius[j] * s->tol) {
        const tri_real h = h2 > TRI_C(0.0) ? TRI_SQRT(h2) / rho : TRI_C(0.0);
        for (k = -1; k <= 1; k += 2) {
          const tri_real a = G / rho2 * A[10] - k * h * A[11], b = G / rho2 * A[11] + k * h * A[10];
          if (tri_in_window(s, a, b)) tri_candidate(T, a, b, u, best);
        }
      }
    }
  }
  for (i = 0; i < 2; ++i) {
    for (j = 0; j < 2; ++j) {
      const tri_real a = radius[i] * edge_c[j], b = radius[i] * edge_s[j], u = (s->c - A[10] * a - A[11] * b) / A[8];
      if (u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(T, a, b, u, best);
    }
    if (gn > TRI_C(0.0)) { /* both ends of the outer circle's diameter along the thrust's gradient */
      const tri_real a = (i ? s->f_max : -s->f_max) * ga / gn, b = (i ? s->f_max : -s->f_max) * gb / gn;
      const tri_real u = (s->c - A[10] * a - A[11] * b) / A[8];
      if (tri_in_window(s, a, b) && u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(T, a, b, u, best);
    }
  }
}

/* The saturating allocation (documented at tri_controller_step) of the demand (T, tau) for servo
 * angles in [lo, hi]: lexicographically optimal over (f1, f2, f3, delta) within [f_min, f_max] and
 * [lo, hi], roll-pitch first (scaled by the largest lambda in [0, 1]), then thrust, then yaw.
 * Bounded work: level 1 in closed form, level 2 on one line or 18 candidates, level 3 on the line.
 * Out: the command, its side force f3 sin(delta) and thrust f1 + f2 + f3 cos(delta).  Returns the
 * TRI_SAT_* bits: exactly what was given up (beyond rounding, tol), and which limits hold. */
static int tri_saturate(const tri_params *p, const tri_real A[16], tri_real lo, tri_real hi, tri_real T,
                        const tri_real tau[3], tri_real f[3], tri_real *delta, tri_real *side_force, tri_real *thrust) {
  tri_alloc s;
  tri_real v1, yaw1, x, q_lo, q_hi, q_max, g_min, g_max, m0, M0, kappa, lambda = TRI_C(1.0), line[4], iv[4], u, a, b, v;
  tri_real best[4];
  int flags = 0, n = 0, i, pinned = 0; /* pinned: 1, 2 if the pitch torque is at its least, most */
  s.A = A, s.f_min = p->f_min, s.f_max = p->f_max, s.tol = TRI_ALLOC_TOL * p->f_max;
  s.c_lo = TRI_COS(lo), s.s_lo = TRI_SIN(lo), s.c_hi = TRI_COS(hi), s.s_hi = TRI_SIN(hi);
  /* Level 1: u in [2 f_min + x, 2 f_max - x] with x = lambda |v1|, and A[8] u + g = lambda tau_theta
     for some g = A[10] a + A[11] b over S, whose range is [f_min q_min, f_max q_max] with the pitch
     lever q over the window (positive, concave: its minimum at an edge). */
  v1 = tau[0] / A[4];
  /* how the yaw moves with b along a line of constant thrust (tri_thrust_line): l3 + 2 k^2 / (l3 + l sin(alpha)) > 0 */
  yaw1 = (A[14] - A[12]) * (-A[11] / (A[10] - A[8])) + A[15];
  q_lo = A[10] * s.c_lo + A[11] * s.s_lo;
  q_hi = A[10] * s.c_hi + A[11] * s.s_hi;
  q_max = tri_in_window(&s, A[10], A[11]) ? TRI_SQRT(A[10] * A[10] + A[11] * A[11]) : (q_lo > q_hi ? q_lo : q_hi);
  g_min = p->f_min * (q_lo < q_hi ? q_lo : q_hi);
  g_max = p->f_max * q_max;
  m0 = TRI_C(2.0) * A[8] * p->f_max; /* A[8] < 0: A[8] u over [2 f_min, 2 f_max] is [m0, M0] */
  M0 = TRI_C(2.0) * A[8] * p->f_min;
  kappa = -A[8] * TRI_FABS(v1);
  /* lambda (tau_theta - kappa) >= g_min + m0, lambda (tau_theta + kappa) <= g_max + M0,
     lambda |v1| <= f_max - f_min; each holds at lambda = 0 (tri_controller_init's rule on f_min) */
  if (TRI_FABS(v1) > p->f_max - p->f_min) lambda = (p->f_max - p->f_min) / TRI_FABS(v1);
  if (lambda * (tau[1] - kappa) < g_min + m0) lambda = (g_min + m0) / (tau[1] - kappa), pinned = 1;
  if (lambda * (tau[1] + kappa) > g_max + M0) lambda = (g_max + M0) / (tau[1] + kappa), pinned = 2;
  if (lambda < TRI_C(0.0)) lambda = TRI_C(0.0);
  if (lambda < TRI_C(1.0)) flags |= TRI_SAT_ROLL_PITCH;
  v = lambda * v1;
  x = TRI_FABS(v);
  s.u_lo = TRI_C(2.0) * p->f_min + x, s.u_hi = TRI_C(2.0) * p->f_max - x, s.c = lambda * tau[1];
  if (pinned) {
    /* The pitch torque at its least (g = g_min) or most (g_max): one tail thrust is left, f_min or
       f_max along the direction of the extreme lever, which fixes the thrust and the yaw.  Taken as
       that point, not as a tangency of the candidates below, where it is known only to sqrt(rounding). */
    const int low = pinned == 1, at_lo = low ? q_lo <= q_hi : q_lo >= q_hi;
    const tri_real R = low ? p->f_min : p->f_max;
    if (!low && tri_in_window(&s, A[10], A[11])) {
      const tri_real rho = TRI_SQRT(A[10] * A[10] + A[11] * A[11]);
      a = R * A[10] / rho, b = R * A[11] / rho;
    } else {
      a = R * (at_lo ? s.c_lo : s.c_hi), b = R * (at_lo ? s.s_lo : s.s_hi);
    }
    u = low ? s.u_hi : s.u_lo;
  } else if ((n = tri_thrust_line(&s, T, line, iv)) > 0) {
    /* Level 2: T itself, as its line meets the feasible set.  Level 3 then moves along that line,
       where the yaw, yaw0 + yaw1 b, is linear: the b closest to the demand's. */
    const tri_real yaw0 = A[12] * line[2] + A[14] * line[0];
    const tri_real want = (tau[2] - yaw0) / yaw1;
    tri_real gap = TRI_INF;
    b = want;
    for (i = 0; i < n; ++i) {
      const tri_real bi = want < iv[2 * i] ? iv[2 * i] : (want > iv[2 * i + 1] ? iv[2 * i + 1] : want);
      if (TRI_FABS(bi - want) < gap) gap = TRI_FABS(bi - want), b = bi;
    }
    if (gap > s.tol) flags |= TRI_SAT_YAW;
    a = line[0] + line[1] * b, u = line[2] + line[3] * b;
  } else {
    /* Else the closest candidate: a single point, as the thrust varies along every edge of the
       feasible set, so it fixes the yaw too. */
    best[0] = TRI_INF;
    best[1] = best[2] = TRI_C(0.0), best[3] = TRI_C(2.0) * p->f_min; /* kept if none: rounding only */
    tri_closest_thrust(&s, T, best);
    a = best[1], b = best[2], u = best[3];
  }
  if (n == 0) { /* a point chosen for its thrust: what it gives up */
    if (TRI_FABS(u + a - T) > s.tol) flags |= TRI_SAT_THRUST;
    if (TRI_FABS(A[12] * u + A[14] * a + A[15] * b - tau[2]) > s.tol * yaw1) flags |= TRI_SAT_YAW;
  }
  f[0] = TRI_C(0.5) * (u + v);
  f[1] = TRI_C(0.5) * (u - v);
  f[2] = TRI_SQRT(a * a + b * b);
  *delta = f[2] > TRI_C(0.0) ? TRI_ATAN2(b, a) : lo; /* with no tail thrust, any angle: the window's */
  for (i = 0; i < 3; ++i) {
    if (f[i] <= p->f_min + s.tol) f[i] = p->f_min, flags |= TRI_SAT_MOTOR;
    if (f[i] >= p->f_max - s.tol) f[i] = p->f_max, flags |= TRI_SAT_MOTOR;
  }
  /* on an edge of the window, to rounding */
  if (s.c_lo * b - s.s_lo * a <= s.tol) *delta = lo, flags |= TRI_SAT_SERVO;
  else if (a * s.s_hi - b * s.c_hi <= s.tol) *delta = hi, flags |= TRI_SAT_SERVO;
  *side_force = b;
  *thrust = u + a;
  return flags;
}

int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation) {
  tri_real side_force, thrust, A[16];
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
    (void)tri_allocation_matrix_body(p, A);
    *saturation = tri_saturate(p, A, delta_lo, delta_hi, wrench[0], wrench + 1, f, delta, &side_force, &thrust);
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
      tri_real thrust;
      cmd->saturation = tri_saturate(&c->params, c->A, lo, hi, cmd->T, cmd->tau, cmd->f, &cmd->delta,
                                     &upd.side_force, &thrust);
      /* a demand so large that the allocation overflows is never returned */
      if (!(TRI_C(0.0) * (cmd->f[0] + cmd->f[1] + cmd->f[2] + cmd->delta + upd.side_force + thrust) == TRI_C(0.0)))
        return tri_hold(c, cmd, TRI_ERR_NUMERIC);
      c->thrust_last = thrust;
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
