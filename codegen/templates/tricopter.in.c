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
  c->servo_cs[0] = TRI_C(1.0), c->servo_cs[1] = TRI_C(0.0);
  c->servo_est = c->servo_end[0] = c->servo_end[1] = TRI_C(0.0);
  for (i = 0; i < 3; ++i) c->w[i] = c->z[i] = c->d[i] = c->q[i] = c->f_last[i] = c->slew_cs[i] = TRI_C(0.0);
  /* no slew kept yet: a slew delta_rate_max dt is never negative, so the first saturated step computes its cos
     and sin, also when a subnormal dt makes it 0 (which the cached 0 had matched, with cos and sin 0) */
  c->slew_cs[0] = TRI_C(-1.0);
{% for term in filter_terms %}
  {{ term.state }} = TRI_C(0.0);
{% endfor %}
  return status;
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
 * f3 sin(delta)) (derive.allocation.reduced_rows): tau_phi = ROLL_V v, T = u + a,
 * tau_theta = PITCH_U u + PITCH_A a + PITCH_B b, tau_psi = YAW_U u + YAW_A a + YAW_B b, where NAME
 * (in the comments) is the entry A[TRI_A_NAME] of tri_allocation_matrix.  The tail's thrust (a, b)
 * lies in the sector annulus S: f3 in [f_min, f_max], delta in the window [lo, hi]. */
/* The entries of A the allocation reads, named from the derivation (airframes.tricopter.allocation_entries, whose
 * structure derive.allocation.matrix_entries checks: generation fails where it does not hold). */
enum {
{% for e in allocation_entries %}
  TRI_A_{{ e.name }} = {{ e.index }}{{ "," if not loop.last }} /* {{ e.doc }} */
{% endfor %}
};
typedef struct {
  const tri_real *A, *consts;         /* tri_allocation_matrix and tri_allocation_constants of the parameters */
  tri_real f_min, f_max, tol;         /* [N]; tol: what rounding may leave off a limit */
  tri_real lo, hi, c_lo, s_lo, c_hi, s_hi; /* the window [rad] and its edges' (cos, sin) */
  tri_real u_lo, u_hi, c;             /* set by tri_saturate's level 1: u's range, the pitch demand */
} tri_alloc;

/* *s for the window [lo, hi] with edges (c_lo, s_lo), (c_hi, s_hi), the limits of *p. */
static void tri_alloc_setup(tri_alloc *s, const tri_params *p, const tri_real A[16], const tri_real *consts, tri_real lo,
                            tri_real hi, const tri_real edges[4]) {
  s->A = A, s->consts = consts, s->f_min = p->f_min, s->f_max = p->f_max, s->tol = TRI_ALLOC_TOL * p->f_max;
  s->lo = lo, s->hi = hi, s->c_lo = edges[0], s->s_lo = edges[1], s->c_hi = edges[2], s->s_hi = edges[3];
}

/* tri_controller.alloc: what the saturating allocation needs of the parameters alone. */
enum { {% for name in allocation_constants %}TRI_ALLOC_{{ name }}, {% endfor %}TRI_N_ALLOC };

/* The parameters' part of the saturating allocation, for tri_controller_init: cos and sin of
 * delta_max; the point f_max (PITCH_A, PITCH_B) / rho of the most pitch torque,
 * rho = |(PITCH_A, PITCH_B)|, and its angle; f_max times the unit gradient of the thrust over (a, b) at
 * fixed pitch, (PITCH_U - PITCH_A, -PITCH_B) / PITCH_U up to sign; the determinant PITCH_A - PITCH_U > 0
 * of the rows T and tau_theta in (u, a); a1, how a moves with b at fixed thrust and pitch;
 * yaw1 = l3 + 2 k^2 / (l3 + l sin(alpha)) > 0, how the yaw does. */
static void tri_allocation_constants(const tri_params *p, const tri_real A[16], tri_real consts[TRI_N_ALLOC]) {
  const tri_real rho = TRI_SQRT(A[TRI_A_PITCH_A] * A[TRI_A_PITCH_A] + A[TRI_A_PITCH_B] * A[TRI_A_PITCH_B]),
                 ga = A[TRI_A_PITCH_U] - A[TRI_A_PITCH_A], gb = -A[TRI_A_PITCH_B];
  const tri_real gn = TRI_SQRT(ga * ga + gb * gb);
  consts[TRI_ALLOC_COS_MAX] = TRI_COS(p->delta_max);
  consts[TRI_ALLOC_SIN_MAX] = TRI_SIN(p->delta_max);
  consts[TRI_ALLOC_RHO] = rho;
  consts[TRI_ALLOC_MOST_DELTA] = TRI_ATAN2(A[TRI_A_PITCH_B], A[TRI_A_PITCH_A]);
  consts[TRI_ALLOC_MOST_A] = p->f_max * A[TRI_A_PITCH_A] / rho;
  consts[TRI_ALLOC_MOST_B] = p->f_max * A[TRI_A_PITCH_B] / rho;
  consts[TRI_ALLOC_GRAD_A] = p->f_max * ga / gn;
  consts[TRI_ALLOC_GRAD_B] = p->f_max * gb / gn;
  consts[TRI_ALLOC_DET] = A[TRI_A_PITCH_A] - A[TRI_A_PITCH_U];
  consts[TRI_ALLOC_A1] = -A[TRI_A_PITCH_B] / consts[TRI_ALLOC_DET];
  consts[TRI_ALLOC_YAW1] = (A[TRI_A_YAW_A] - A[TRI_A_YAW_U]) * consts[TRI_ALLOC_A1] + A[TRI_A_YAW_B];
}

/* Whether (a, b) lies between the window's edges (a convex cone: the window is narrower than pi), and
 * ahead (a >= 0: |delta| < pi/2), which a window of one angle, whose edges bound a line, needs. */
static int tri_in_window(const tri_alloc *s, tri_real a, tri_real b) {
  return s->c_lo * b - s->s_lo * a >= -s->tol && a * s->s_hi - b * s->c_hi >= -s->tol && a >= -s->tol;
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

/* The roots r0 <= r1 of (a0 + a1 b)^2 + b^2 = R^2 in b, n = a1^2 + 1; 0 if the line misses the circle. */
static int tri_circle(tri_real a0, tri_real a1, tri_real n, tri_real R, tri_real tol, tri_real *r0, tri_real *r1) {
  const tri_real disc = R * R * n - a0 * a0;
  tri_real h;
  if (disc < -TRI_C(2.0) * R * tol * n) return 0;
  h = disc > TRI_C(0.0) ? TRI_SQRT(disc) : TRI_C(0.0);
  *r0 = (-a0 * a1 - h) / n;
  *r1 = (-a0 * a1 + h) / n;
  return 1;
}

/* Levels 2 and 3 on the thrust T: the feasible points with thrust T are (a0 + a1 b, b), u = T - a,
 * from the rows T and tau_theta, a0 = (c - PITCH_U T) / (PITCH_A - PITCH_U), for b in up to two intervals
 * iv[0..1], iv[2..3] (the inner circle f3 = f_min cuts one in two).  Returns the number of intervals. */
static int tri_thrust_line(const tri_alloc *s, tri_real T, tri_real a0, tri_real iv[4]) {
  const tri_real a1 = s->consts[TRI_ALLOC_A1], n = a1 * a1 + TRI_C(1.0), u0 = T - a0;
  tri_real lo, hi, r0, r1, slack = TRI_C(0.0);
  int pass;
  if (!tri_circle(a0, a1, n, s->f_max, s->tol, &r0, &r1)) return 0;
  /* the exact interval; if rounding empties it, the one tol allows, as the point its limits meet at */
  for (pass = 0; pass < 2; ++pass, slack = s->tol) {
    lo = r0, hi = r1;
    tri_cut(u0 - s->u_lo + slack, -a1, &lo, &hi);
    tri_cut(s->u_hi - u0 + slack, a1, &lo, &hi);
    tri_cut(-s->s_lo * a0 + slack, s->c_lo - s->s_lo * a1, &lo, &hi);
    tri_cut(s->s_hi * a0 + slack, s->s_hi * a1 - s->c_hi, &lo, &hi);
    if (lo <= hi) break;
  }
  if (lo > hi) return 0;
  if (pass) lo = hi = TRI_C(0.5) * (lo + hi);
  iv[0] = lo, iv[1] = hi;
  if (s->f_min > TRI_C(0.0) && tri_circle(a0, a1, n, s->f_min, TRI_C(0.0), &r0, &r1) && r1 > r0 && r1 > lo &&
      r0 < hi) { /* the inner circle removes (r0, r1) */
    if (r0 <= lo) return r1 <= hi ? (iv[0] = r1, 1) : 0;
    iv[1] = r0;
    if (r1 >= hi) return 1;
    iv[2] = r1, iv[3] = hi;
    return 2;
  }
  return 1;
}

/* Level 2's choice among points (a, b) of S with front sum u, when no point has thrust T (level 2):
 * the point, its miss |thrust - T| and the next nearest miss of another point; and level 3's, where
 * two misses are equal to rounding (the window symmetric about the thrust's gradient, as the slew
 * window after a step at the outer circle's most thrust is): of the points with a miss up to next, the
 * one whose yaw is nearest the demand's (yaw_miss). */
typedef struct {
  tri_real T, yaw; /* the demand's thrust and yaw torque */
  tri_real miss, next, yaw_miss, a, b, u;
  int level; /* 2, or 3 on the second pass (tri_closest_thrust) */
} tri_pick;

/* |yaw torque - the demand's| at the point (a, b) with front sum u. */
static tri_real tri_yaw_miss(const tri_alloc *s, const tri_pick *pk, tri_real a, tri_real b, tri_real u) {
  return TRI_FABS(s->A[TRI_A_YAW_U] * u + s->A[TRI_A_YAW_A] * a + s->A[TRI_A_YAW_B] * b - pk->yaw);
}

/* Whether (a, b) is another point than pk's, beyond rounding. */
static int tri_other(const tri_alloc *s, const tri_pick *pk, tri_real a, tri_real b) {
  return TRI_FABS(a - pk->a) > s->tol || TRI_FABS(b - pk->b) > s->tol;
}

/* The point (a, b) of S with front sum u, as a candidate of pk's level; one test for most of them.
 * next counts other points only: a window of one angle (the servo-aware allocation's) makes two of
 * every edge's candidate, which is no tie and needs no second pass. */
static void tri_candidate(const tri_alloc *s, tri_real a, tri_real b, tri_real u, tri_pick *pk) {
  const tri_real gap = TRI_FABS(u + a - pk->T);
  if (!(gap <= pk->next)) return;
  if (pk->level == 2) {
    if (gap < pk->miss) {
      if (tri_other(s, pk, a, b)) pk->next = pk->miss;
      pk->miss = gap, pk->a = a, pk->b = b, pk->u = u;
    } else if (tri_other(s, pk, a, b)) {
      pk->next = gap;
    }
  } else {
    const tri_real yaw_gap = tri_yaw_miss(s, pk, a, b, u);
    if (yaw_gap < pk->yaw_miss) pk->yaw_miss = yaw_gap, pk->miss = gap, pk->a = a, pk->b = b, pk->u = u;
  }
}

/* The candidates of level 2 when no point has T, each passed to tri_candidate: the thrust closest to T
 * over K = {(a, b) in S: u in [u_lo, u_hi]}, u = (c - g) / PITCH_U with g = PITCH_A a + PITCH_B b, a strip in
 * (a, b).  Over each connected part of K the thrust is extreme at a corner (strip edge x window edge,
 * strip edge x circle, circle x window edge) or where the outer circle touches a level line of the
 * thrust; the candidates are those in K.  q[2]: the pitch lever g at the window's edges. */
TRI_NOINLINE static void tri_candidates(const tri_alloc *s, const tri_real q[2], tri_pick *pk) {
  const tri_real *A = s->A, rho = s->consts[TRI_ALLOC_RHO], na = s->consts[TRI_ALLOC_MOST_A] / s->f_max, nb = s->consts[TRI_ALLOC_MOST_B] / s->f_max;
  const tri_real edge_c[2] = {s->c_lo, s->c_hi}, edge_s[2] = {s->s_lo, s->s_hi}, radius[2] = {s->f_min, s->f_max};
  int i, j, k;
  for (i = 0; i < 2; ++i) {
    /* the strip edge: g / rho = G */
    const tri_real u = i ? s->u_hi : s->u_lo, g = s->c - A[TRI_A_PITCH_U] * u, G = g / rho;
    for (j = 0; j < 2; ++j) { /* edge i with window edge j, and with circle j */
      const tri_real r = g / q[j], h2 = radius[j] * radius[j] - G * G;
      if (r >= s->f_min - s->tol && r <= s->f_max + s->tol) tri_candidate(s, r * edge_c[j], r * edge_s[j], u, pk);
      if (h2 >= -TRI_C(2.0) * radius[j] * s->tol) {
        const tri_real h = h2 > TRI_C(0.0) ? TRI_SQRT(h2) : TRI_C(0.0);
        for (k = 0; k < 2; ++k) { /* both points, foot -+ h along the edge */
          const tri_real hk = k ? h : -h, a = G * na - hk * nb, b = G * nb + hk * na;
          if (tri_in_window(s, a, b)) tri_candidate(s, a, b, u, pk);
        }
      }
    }
  }
  for (i = 0; i < 2; ++i) {
    for (j = 0; j < 2; ++j) { /* circle i with window edge j */
      const tri_real u = (s->c - radius[i] * q[j]) / A[TRI_A_PITCH_U];
      if (u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(s, radius[i] * edge_c[j], radius[i] * edge_s[j], u, pk);
    }
    { /* both ends of the outer circle's diameter along the thrust's gradient */
      const tri_real a = (i ? TRI_C(1.0) : -TRI_C(1.0)) * s->consts[TRI_ALLOC_GRAD_A], b = (i ? TRI_C(1.0) : -TRI_C(1.0)) * s->consts[TRI_ALLOC_GRAD_B];
      const tri_real u = (s->c - A[TRI_A_PITCH_A] * a - A[TRI_A_PITCH_B] * b) / A[TRI_A_PITCH_U];
      if (tri_in_window(s, a, b) && u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(s, a, b, u, pk);
    }
  }
}

/* Level 2 by the candidates; where another's thrust is as near, to rounding, a second pass over them for
 * level 3 (rare: only that pass is the extra work). */
static void tri_closest_thrust(const tri_alloc *s, const tri_real q[2], tri_pick *pk) {
  tri_candidates(s, q, pk);
  if (pk->next < TRI_INF && pk->next <= pk->miss + s->tol) {
    pk->next = pk->miss + s->tol, pk->yaw_miss = TRI_INF, pk->level = 3;
    tri_candidates(s, q, pk);
  }
}

/* Whether tri_corner's corner of radius r and front sum u is in K: on the circle u in the box, on the
 * strip the radius in the annulus. */
static int tri_corner_in(const tri_alloc *s, int on_circle, tri_real r, tri_real u) {
  return on_circle ? u >= s->u_lo - s->tol && u <= s->u_hi + s->tol : r >= s->f_min - s->tol && r <= s->f_max + s->tol;
}

/* Level 2 for a T below (most = 0) or above (most = 1) every thrust of the feasible set K, when its
 * closest point is a corner that bounds find without the line or the other candidates; else 0.  In polar
 * form (a, b) = r (cos d, sin d) has g = r q(d), u = (c - r q) / PITCH_U and thrust c / PITCH_U + r mu(d),
 * mu = cos d - q / PITCH_U > 0 (PITCH_U < 0 < q): the thrust grows along every ray of the window.  The strip
 * g in [g_lo, g_hi] = c - PITCH_U [u_lo, u_hi] and the annulus leave a ray r in [max(f_min, g_lo / q),
 * min(f_max, g_hi / q)].  Where one bound is the nearer at every ray (q in [q_min, q_max] over the window),
 * the extreme over the rays' ends, a superset of K, is at an edge of the window: mu is a positive
 * sinusoid, so concave, and mu / q = 1 / (PITCH_A + PITCH_B tan d) - 1 / PITCH_U is monotone; only the outer
 * circle's most thrust can lie inside the window, along the thrust's gradient.  That point, computed as
 * tri_candidates' candidate of the same corner, is K's extreme when it lies in K.  Where the two edges'
 * thrusts are equal to rounding (a window symmetric about the gradient) both are, and level 3 chooses
 * between them, as tri_closest_thrust would.  Sets pk's point and miss. */
static int tri_corner(const tri_alloc *s, const tri_real q[2], tri_real q_min, tri_real q_max, int most,
                      tri_pick *pk) {
  /* sign: the thrust's side of T; the extreme's strip edge u_e and radius R */
  const tri_real *A = s->A, T = pk->T, sign = most ? TRI_C(1.0) : -TRI_C(1.0), u_e = most ? s->u_hi : s->u_lo;
  const tri_real g = s->c - A[TRI_A_PITCH_U] * u_e, R = most ? s->f_max : s->f_min;
  const tri_real edge_c[2] = {s->c_lo, s->c_hi}, edge_s[2] = {s->s_lo, s->s_hi};
  tri_real r[2], u[2], t[2], gap;
  int on_circle, j;
  /* the strip's edge is the nearer bound at every ray: g_hi <= f_max q_min (most), g_lo >= f_min q_max */
  if (sign * g <= sign * R * (most ? q_min : q_max)) {
    r[0] = g / q[0], r[1] = g / q[1], u[0] = u[1] = u_e;
    on_circle = 0;
  } else if (sign * g >= sign * R * (most ? q_max : q_min)) { /* the circle is */
    if (most) { /* the outer circle's most thrust, along the gradient, when it is in the window */
      const tri_real a = -s->consts[TRI_ALLOC_GRAD_A], b = -s->consts[TRI_ALLOC_GRAD_B],
                     ug = (s->c - A[TRI_A_PITCH_A] * a - A[TRI_A_PITCH_B] * b) / A[TRI_A_PITCH_U];
      if (tri_in_window(s, a, b)) {
        if (!(ug >= s->u_lo - s->tol && ug <= s->u_hi + s->tol && T > ug + a + s->tol)) return 0;
        pk->miss = T - ug - a, pk->a = a, pk->b = b, pk->u = ug;
        return 1;
      }
    }
    r[0] = r[1] = R, u[0] = (s->c - R * q[0]) / A[TRI_A_PITCH_U], u[1] = (s->c - R * q[1]) / A[TRI_A_PITCH_U];
    on_circle = 1;
  } else {
    return 0;
  }
  t[0] = u[0] + r[0] * s->c_lo, t[1] = u[1] + r[1] * s->c_hi;
  j = sign * (t[1] - t[0]) > TRI_C(0.0); /* the edge of the extreme thrust */
  /* both are, to rounding, and in K: level 3 chooses (a window of one angle has one corner, whose edges tie) */
  if (s->lo < s->hi && TRI_FABS(t[1] - t[0]) <= s->tol && tri_corner_in(s, on_circle, r[1 - j], u[1 - j]) &&
      tri_yaw_miss(s, pk, r[1 - j] * edge_c[1 - j], r[1 - j] * edge_s[1 - j], u[1 - j]) <
          tri_yaw_miss(s, pk, r[j] * edge_c[j], r[j] * edge_s[j], u[j]))
    j = 1 - j;
  if (!tri_corner_in(s, on_circle, r[j], u[j])) return 0;
  gap = sign * (T - t[j]);
  if (!(gap > s->tol)) return 0;
  pk->miss = gap, pk->a = r[j] * edge_c[j], pk->b = r[j] * edge_s[j], pk->u = u[j];
  return 1;
}

/* The saturating allocation (documented at tri_controller_step) of the demand (T, tau) over the
 * window and the motor box of *s: lexicographically optimal over (f1, f2, f3, delta), roll-pitch
 * first (scaled by the largest lambda in [0, 1]), then thrust, then yaw.  Bounded work: level 1 in
 * closed form, level 2 at a corner found by bounds, on one line, or at 18 candidates, level 3 on
 * the line or between points of level 2 that are equally good (to rounding).  Out: the command, its side force f3 sin(delta), thrust f1 + f2 + f3 cos(delta) and
 * (cos, sin) of delta.  Returns the TRI_SAT_* bits: exactly what was given up (beyond rounding, tol),
 * and which limits hold. */
static int tri_saturate(tri_alloc *s, tri_real T, const tri_real tau[3], tri_real f[3], tri_real *delta,
                        tri_real *side_force, tri_real *thrust, tri_real servo_cs[2]) {
  const tri_real *A = s->A, *consts = s->consts, yaw1 = consts[TRI_ALLOC_YAW1];
  tri_real v1, x, q[2], q_min, q_max, m0, M0, kappa, lambda = TRI_C(1.0), u, a, b, v, miss = TRI_C(0.0);
  int flags = 0, n = 0, i, most, pinned = 0; /* pinned: 1, 2 if the pitch torque is at its least, most */
  /* Level 1: u in [2 f_min + x, 2 f_max - x] with x = lambda |v1|, and PITCH_U u + g = lambda tau_theta
     for some g = PITCH_A a + PITCH_B b over S, whose range is [f_min q_min, f_max q_max] with the pitch
     lever q over the window in [q_min, q_max] (positive, concave: its minimum at an edge). */
  v1 = tau[0] / A[TRI_A_ROLL_V];
  q[0] = A[TRI_A_PITCH_A] * s->c_lo + A[TRI_A_PITCH_B] * s->s_lo;
  q[1] = A[TRI_A_PITCH_A] * s->c_hi + A[TRI_A_PITCH_B] * s->s_hi;
  q_min = q[0] < q[1] ? q[0] : q[1];
  most = s->lo <= consts[TRI_ALLOC_MOST_DELTA] && consts[TRI_ALLOC_MOST_DELTA] <= s->hi; /* the lever's maximum in the window */
  q_max = most ? consts[TRI_ALLOC_RHO] : (q[0] > q[1] ? q[0] : q[1]);
  m0 = TRI_C(2.0) * A[TRI_A_PITCH_U] * s->f_max; /* PITCH_U < 0: PITCH_U u over [2 f_min, 2 f_max] is [m0, M0] */
  M0 = TRI_C(2.0) * A[TRI_A_PITCH_U] * s->f_min;
  kappa = -A[TRI_A_PITCH_U] * TRI_FABS(v1);
  /* lambda (tau_theta - kappa) >= f_min q_min + m0, lambda (tau_theta + kappa) <= f_max q_max + M0,
     lambda |v1| <= f_max - f_min; each holds at lambda = 0 (tri_controller_init's rule on f_min) */
  if (TRI_FABS(v1) > s->f_max - s->f_min) lambda = (s->f_max - s->f_min) / TRI_FABS(v1);
  if (lambda * (tau[1] - kappa) < s->f_min * q_min + m0)
    lambda = (s->f_min * q_min + m0) / (tau[1] - kappa), pinned = 1;
  if (lambda * (tau[1] + kappa) > s->f_max * q_max + M0)
    lambda = (s->f_max * q_max + M0) / (tau[1] + kappa), pinned = 2;
  if (lambda < TRI_C(0.0)) lambda = TRI_C(0.0);
  if (lambda < TRI_C(1.0)) flags |= TRI_SAT_ROLL_PITCH;
  v = lambda * v1;
  x = TRI_FABS(v);
  s->u_lo = TRI_C(2.0) * s->f_min + x, s->u_hi = TRI_C(2.0) * s->f_max - x, s->c = lambda * tau[1];
  if (pinned) {
    /* The pitch torque at its least (f_min q_min) or most (f_max q_max): the tail thrust is f_min or f_max
       along the direction of the extreme lever, which fixes the thrust and the yaw.  Taken as that point,
       not as a tangency of the candidates below, where it is known only to sqrt(rounding).  Where both
       edges' levers are extreme (equal to rounding: a window centred on the lever's maximum, as the slew
       window after a step at the most pitch torque is), two points are left and levels 2 and 3 choose. */
    const int low = pinned == 1;
    const tri_real R = low ? s->f_min : s->f_max;
    u = low ? s->u_hi : s->u_lo;
    if (!low && most) {
      a = consts[TRI_ALLOC_MOST_A], b = consts[TRI_ALLOC_MOST_B];
    } else {
      int at_lo = low ? q[0] <= q[1] : q[0] >= q[1];
      if (TRI_FABS(q[0] - q[1]) <= TRI_ALLOC_TOL * consts[TRI_ALLOC_RHO]) {
        const tri_real t_lo = TRI_FABS(u + R * s->c_lo - T), t_hi = TRI_FABS(u + R * s->c_hi - T);
        const tri_real y_lo =
            TRI_FABS(A[TRI_A_YAW_U] * u + R * (A[TRI_A_YAW_A] * s->c_lo + A[TRI_A_YAW_B] * s->s_lo) - tau[2]);
        const tri_real y_hi =
            TRI_FABS(A[TRI_A_YAW_U] * u + R * (A[TRI_A_YAW_A] * s->c_hi + A[TRI_A_YAW_B] * s->s_hi) - tau[2]);
        at_lo = TRI_FABS(t_lo - t_hi) > s->tol ? t_lo < t_hi : y_lo <= y_hi;
      }
      a = R * (at_lo ? s->c_lo : s->c_hi), b = R * (at_lo ? s->s_lo : s->s_hi);
    }
    miss = TRI_FABS(u + a - T);
  } else {
    /* Level 2: T itself, if its line meets the feasible set; it does not if a0 < 0, as T is then below
       c / PITCH_U, the thrust at the apex of the window's cone and the least in it (tri_corner).  (The
       line would meet the window's edges behind the apex, which for a window of one angle are a line:
       a tail thrust reversed.) */
    const tri_real a0 = (s->c - A[TRI_A_PITCH_U] * T) / consts[TRI_ALLOC_DET];
    tri_real iv[4];
    if (a0 >= TRI_C(0.0)) n = tri_thrust_line(s, T, a0, iv);
    if (n > 0) {
      /* Level 3 then moves along that line, where the yaw is linear in b: the b closest to the demand's. */
      const tri_real want = (tau[2] - A[TRI_A_YAW_U] * (T - a0) - A[TRI_A_YAW_A] * a0) / yaw1;
      tri_real gap = TRI_INF;
      b = want;
      for (i = 0; i < n; ++i) {
        const tri_real bi = want < iv[2 * i] ? iv[2 * i] : (want > iv[2 * i + 1] ? iv[2 * i + 1] : want);
        if (TRI_FABS(bi - want) < gap) gap = TRI_FABS(bi - want), b = bi;
      }
      if (gap > s->tol) flags |= TRI_SAT_YAW;
      a = a0 + consts[TRI_ALLOC_A1] * b, u = T - a;
    } else {
      /* Else the closest point to T: as the thrust varies along every edge of the feasible set, a
         single one, which fixes the yaw too, but where two are equally close (tri_pick); a corner the
         bounds find, or the closest candidate. */
      /* (a, b, u) = (0, 0, 2 f_min) is kept if there is no candidate: rounding only */
      tri_pick pk = {T, tau[2], TRI_INF, TRI_INF, TRI_INF, TRI_C(0.0), TRI_C(0.0), TRI_C(2.0) * s->f_min, 2};
      if (!tri_corner(s, q, q_min, q_max, 0, &pk) && (a0 < TRI_C(0.0) || !tri_corner(s, q, q_min, q_max, 1, &pk)))
        tri_closest_thrust(s, q, &pk);
      miss = pk.miss, a = pk.a, b = pk.b, u = pk.u;
    }
  }
  if (n == 0) { /* a point chosen for its thrust: what it gives up (miss = |u + a - T|) */
    if (miss > s->tol) flags |= TRI_SAT_THRUST;
    if (TRI_FABS(A[TRI_A_YAW_U] * u + A[TRI_A_YAW_A] * a + A[TRI_A_YAW_B] * b - tau[2]) > s->tol * yaw1)
      flags |= TRI_SAT_YAW;
  }
  f[0] = TRI_C(0.5) * (u + v);
  f[1] = TRI_C(0.5) * (u - v);
  f[2] = TRI_SQRT(a * a + b * b);
  {
    const tri_real at_min = s->f_min + s->tol, at_max = s->f_max - s->tol;
    for (i = 0; i < 3; ++i) {
      if (f[i] <= at_min) f[i] = s->f_min, flags |= TRI_SAT_MOTOR;
      if (f[i] >= at_max) f[i] = s->f_max, flags |= TRI_SAT_MOTOR;
    }
  }
  /* on an edge of the window, to rounding (as with no tail thrust, where any angle serves), else atan2 */
  if (s->c_lo * b - s->s_lo * a <= s->tol) {
    *delta = s->lo, servo_cs[0] = s->c_lo, servo_cs[1] = s->s_lo, flags |= TRI_SAT_SERVO;
  } else if (a * s->s_hi - b * s->c_hi <= s->tol) {
    *delta = s->hi, servo_cs[0] = s->c_hi, servo_cs[1] = s->s_hi, flags |= TRI_SAT_SERVO;
  } else {
    const tri_real f3 = TRI_SQRT(a * a + b * b);
    *delta = TRI_ATAN2(b, a), servo_cs[0] = a / f3, servo_cs[1] = b / f3;
    /* the slew edges are turned from the last direction, not from delta_last: the angle is kept
       within [lo, hi] exactly whatever rounding the turns accumulate */
    if (*delta < s->lo) *delta = s->lo;
    if (*delta > s->hi) *delta = s->hi;
  }
  *side_force = b;
  *thrust = u + a;
  return flags;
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
  tri_allocation_constants(p, c->A, c->alloc);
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
    tri_allocation_constants(p, A, consts);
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
    const int finite =
        tri_controller_update_body(&c->params, &c->gains, &y_f, r, c->A_inv, c->limits, c->side_force, c->thrust_last,
                                   c->w, c->z, c->d, (c->law != TRI_LAW_PD && !c->started) ? TRI_C(1.0) : TRI_C(0.0),
                                   c->started ? TRI_C(0.0) : TRI_C(1.0), dt, cmd, &upd) == TRI_OK;
    const int cause = finite ? TRI_OK : tri_nonfinite_cause(y, r);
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
  c->y_f = y_f;
  c->delta_last = cmd->delta;
  c->side_force = upd.side_force;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
