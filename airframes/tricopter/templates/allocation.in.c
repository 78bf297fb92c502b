{# The tricopter's saturating allocation (tri_within_limits .. tri_saturate), included by
   codegen/templates/tricopter.in.c; it reads A by the names of airframes/tricopter/allocation_entries.py.
   verify/oracle/saturation.py is its specification (docs/conventions.md, "Which implementation is the
   specification"). #}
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

/* tri_controller.alloc, tri_allocation_constants of the parameters: what the saturating allocation needs of them
 * alone (airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS, derive.allocation.saturation_constants). */
enum {
{% for c in allocation_constants %}
  TRI_ALLOC_{{ c.name }} = {{ c.offset }}, /* [{{ c.unit }}] {{ c.doc }} */
{% endfor %}
  TRI_N_ALLOC = {{ n_allocation_constants }}
};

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
