"""The saturating allocation of tri_controller_step in numpy (tri_saturate, tri_servo_aware's model of
the servo): the twin that the C's allocation is compared with, bit for bit in its flags.

In (u, v, a, b) = (f1 + f2, f1 - f2, f3 cos, f3 sin) roll fixes v, and the allocation is a 2-D problem
in the tail's thrust (a, b) (docs/conventions.md).  Written again from that description in numpy; its
rounding conventions (ALLOCATION_ROUNDING) are tri_saturate's, so that the flags agree.  The entries of
A are read by the names airframes.tricopter.allocation_entries gives them (the C's TRI_A_*), from the
oracle's own A (model.allocation_matrix).  Both this twin and the C are judged against the brute-force optimum of
verify/oracle/allocation.py, the specification of what the allocation must achieve.
"""
from __future__ import annotations

import math

import numpy as np

from tririse.airframes.tricopter.allocation_entries import PITCH_A, PITCH_B, PITCH_U, ROLL_V, YAW_A, YAW_B, YAW_U
from tririse.airframes.tricopter.tables import ALLOCATION_ROUNDING, SATURATION

from . import model

EPS = float(np.finfo(float).eps)
SAT_MOTOR, SAT_SERVO, SAT_THRUST, SAT_ROLL_PITCH, SAT_YAW = (
    SATURATION[n] for n in ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_ROLL_PITCH", "SAT_YAW"))


def _lever(A) -> np.ndarray:
    """(PITCH_A, PITCH_B): the pitch torque of a unit tail thrust (a, b) = (1, 0) and (0, 1) [m]."""
    return np.array([A[PITCH_A.at], A[PITCH_B.at]])


def _rho(A) -> float:
    """|(PITCH_A, PITCH_B)| [m]: the pitch lever's maximum over the servo angles."""
    return math.hypot(*_lever(A))


def _most_pitch_angle(A) -> float:
    """The servo angle [rad] of the pitch lever's maximum."""
    return math.atan2(A[PITCH_B.at], A[PITCH_A.at])


def _most_pitch(A, f_max) -> np.ndarray:
    """The tail thrust (a, b) [N] of the most pitch torque: f_max along the lever's maximum."""
    return f_max * _lever(A) / _rho(A)


def _thrust_gradient(A) -> np.ndarray:
    """(PITCH_U - PITCH_A, -PITCH_B) [m]: the gradient of the thrust u + a over (a, b) along a level line of the
    pitch torque (u = (c - PITCH_A a - PITCH_B b) / PITCH_U), times PITCH_U < 0."""
    return np.array([A[PITCH_U.at] - A[PITCH_A.at], -A[PITCH_B.at]])


def _most_thrust(A, f_max) -> np.ndarray:
    """f_max times the unit ``_thrust_gradient`` [N]: the outer circle's points along it are this and its negative."""
    grad = _thrust_gradient(A)
    return f_max * grad / np.linalg.norm(grad)


def _det(A) -> float:
    """PITCH_A - PITCH_U [m]: the determinant of the rows T and tau_theta in (u, a) (positive)."""
    return A[PITCH_A.at] - A[PITCH_U.at]


def _a_per_b(A) -> float:
    """a1 [-]: how a moves with b along a line of fixed thrust and pitch torque."""
    return -A[PITCH_B.at] / _det(A)


def _yaw_per_b(A) -> float:
    """yaw1 [m]: how the yaw torque moves with b along a line of fixed thrust and pitch torque (positive)."""
    return (A[YAW_A.at] - A[YAW_U.at]) * _a_per_b(A) + A[YAW_B.at]


def allocation_constants(p) -> dict[str, float]:
    """What the saturating allocation needs of the parameters p alone (tri_controller.alloc), by the names of
    airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS: this twin's own pieces, on the oracle's A."""
    _, f_max, delta_max, _ = model.limits(p)
    A = model.allocation_matrix(p)
    (most_a, most_b), (grad_a, grad_b) = _most_pitch(A, f_max), _most_thrust(A, f_max)
    return {"cos_max": math.cos(delta_max), "sin_max": math.sin(delta_max), "rho": _rho(A),
            "most_delta": _most_pitch_angle(A), "most_a": most_a, "most_b": most_b, "grad_a": grad_a,
            "grad_b": grad_b, "det": _det(A), "a1": _a_per_b(A), "yaw1": _yaw_per_b(A)}


def _yaw(A, u, a, b):
    """The yaw torque [N m] of front sum u and tail thrust (a, b)."""
    return A[YAW_U.at] * u + A[YAW_A.at] * a + A[YAW_B.at] * b


def _line(A, lam_tau_theta, t, box, f_lim, window):
    """The b-intervals [(lo, hi)] of the tail thrusts (a0 + a1 b, b) with collective thrust t and the pitch
    demand of level 1, front sum u = t - a in box, |(a, b)| in f_lim, the angle in window (cos, sin
    pairs); and (a0, a1).  The same sets as tri_saturate's, computed in one pass over the constraints."""
    a0, a1 = (lam_tau_theta - A[PITCH_U.at] * t) / _det(A), _a_per_b(A)
    tol = ALLOCATION_ROUNDING * EPS * f_lim[1]
    (c_lo, s_lo), (c_hi, s_hi) = window

    def roots(R):
        n = a1 * a1 + 1.0
        disc = R * R * n - a0 * a0
        if disc < -2.0 * R * tol * n:
            return None
        h = math.sqrt(max(disc, 0.0))
        return (-a0 * a1 - h) / n, (-a0 * a1 + h) / n

    outer = roots(f_lim[1])
    # a0 < 0: t is below the thrust c / PITCH_U at the apex of the window's cone, the least in it; the line
    # meets the window's edges only behind the apex (for a window of one angle, a reversed tail thrust)
    if outer is None or a0 < 0:
        return [], (a0, a1)
    exact, relaxed = list(outer), list(outer)
    # c0 + c1 b >= 0 for u >= u_lo, u <= u_hi, and the two edges of the window; relaxed by tol
    for c0, c1 in ((t - a0 - box[0], -a1), (box[1] - t + a0, a1),
                   (-s_lo * a0, c_lo - s_lo * a1), (s_hi * a0, s_hi * a1 - c_hi)):
        for bounds, slack in ((exact, 0.0), (relaxed, tol)):
            if c1 > 0:
                bounds[0] = max(bounds[0], -(c0 + slack) / c1)
            elif c1 < 0:
                bounds[1] = min(bounds[1], -(c0 + slack) / c1)
            elif c0 + slack < 0:
                bounds[1] = -math.inf
    if exact[0] <= exact[1]:
        lo, hi = exact
    elif relaxed[0] <= relaxed[1]:  # rounding emptied it: the point the limits meet at
        lo = hi = 0.5 * (relaxed[0] + relaxed[1])
    else:
        return [], (a0, a1)
    inner = roots(f_lim[0]) if f_lim[0] > 0 else None
    if inner is None or not (inner[1] > inner[0] and inner[1] > lo and inner[0] < hi):
        return [(lo, hi)], (a0, a1)
    r0, r1 = inner  # the inner circle removes (r0, r1)
    if r0 <= lo:
        return ([(r1, hi)] if r1 <= hi else []), (a0, a1)
    return [(lo, r0)] + ([(r1, hi)] if r1 < hi else []), (a0, a1)


def _in_window(edges, a, b, tol):
    """Whether (a, b) lies between the window's edges (rows (cos, sin) of lo and hi), to tol [N], and
    ahead, a >= 0 (|delta| < pi/2): the edges of a window of one angle bound a whole line."""
    return edges[0, 0] * b - edges[0, 1] * a >= -tol and a * edges[1, 1] - b * edges[1, 0] >= -tol and a >= -tol


def _closest_thrust(A, T, yaw, c, box, f_lim, window, tol):
    """Level 2 when no point has thrust T: the point (a, b, u) of the feasible set whose thrust u + a is
    closest to T, among its corners and the outer circle's points along the thrust's gradient; of those
    as close to tol, level 3's: the one whose yaw is closest to the demand's, yaw [N m]."""
    f_min, f_max = f_lim
    edges = np.array(window)

    def in_window(a, b):
        return _in_window(edges, a, b, tol)

    def u_of(a, b):
        return (c - A[PITCH_A.at] * a - A[PITCH_B.at] * b) / A[PITCH_U.at]

    n = _lever(A)  # the strip's edges n . (a, b) = c - PITCH_U u for u at either end of the box
    cands = []
    for u in box:
        G = c - A[PITCH_U.at] * u
        foot, across = G / (n @ n) * n, np.array([-n[1], n[0]]) / np.linalg.norm(n)
        for e, R in zip(edges, f_lim, strict=True):
            r = G / (n @ e)
            if f_min - tol <= r <= f_max + tol:
                cands.append((*(r * e), u))
            h2 = R * R - G * G / (n @ n)
            if h2 >= -2.0 * R * tol:
                for k in (-1.0, 1.0):
                    a, b = foot + k * math.sqrt(max(h2, 0.0)) * across
                    if in_window(a, b):
                        cands.append((a, b, u))
    for R in f_lim:
        for e in edges:
            a, b = R * e
            if box[0] - tol <= u_of(a, b) <= box[1] + tol:
                cands.append((a, b, u_of(a, b)))
    if np.linalg.norm(_thrust_gradient(A)) > 0:
        for sign in (-1.0, 1.0):
            a, b = sign * _most_thrust(A, f_max)
            if in_window(a, b) and box[0] - tol <= u_of(a, b) <= box[1] + tol:
                cands.append((a, b, u_of(a, b)))
    if not cands:
        return 0.0, 0.0, 2.0 * f_min  # rounding only, as in C
    arr = np.array(cands)
    miss = np.abs(arr[:, 2] + arr[:, 0] - T)
    # two as close (a window symmetric about the thrust's gradient, as after a step at its most): a tie
    # that level 3 breaks, not the order of the list
    yaw_miss = np.abs(A[YAW_U.at] * arr[:, 2] + A[YAW_A.at] * arr[:, 0] + A[YAW_B.at] * arr[:, 1] - yaw)
    return tuple(arr[int(np.argmin(np.where(miss <= miss.min() + tol, yaw_miss, np.inf)))])


def saturate(p, T, tau, alloc, delta_range, edges=None):
    """The saturating allocation of tri_controller_step: lexicographically optimal over (f1, f2, f3,
    delta) in the motor box and the servo window, roll-pitch first, then thrust, then yaw.
    alloc = (f1, f2, a3, b3) of the exact inverse, delta_range = (lo, hi) of the servo this step,
    edges its edges' ((cos, sin) of lo, (cos, sin) of hi), by default of lo and hi.  Returns f, delta,
    the side force f3 sin(delta), the thrust f1 + f2 + f3 cos(delta), the TRI_SAT_* bits, and
    (cos, sin) of delta.

    It does not take tri_corner's shortcut: when the line misses, it searches all 18 candidates, among
    them the corner the C finds from its bounds, so that agreeing checks the shortcut."""
    f_min, f_max, _, _ = model.limits(p)
    f1, f2, a3, b3 = alloc
    f, delta = np.array([f1, f2, math.hypot(a3, b3)]), math.atan(b3 / a3) if a3 > 0 else math.nan
    lo, hi = delta_range
    if a3 > 0 and lo <= delta <= hi and np.all((f >= f_min) & (f <= f_max)):
        return f, delta, b3, T, 0, (a3 / f[2], b3 / f[2])
    return allocate_in_window(p, T, tau, delta_range, edges)


def _level1(A, tau, f_lim, q, most):
    """Level 1: the largest lambda in [0, 1] for which some u, and (a, b) in the sector annulus, meet
    roll and pitch, with "least" / "most" when the pitch torque is then at its extreme (one tail thrust
    left), else None; q: the pitch lever at the window's edges, most: whether its maximum is inside."""
    f_min, f_max = f_lim
    v1 = tau[0] / A[ROLL_V.at]
    q_max = _rho(A) if most else q.max()
    g_min, g_max = f_min * q.min(), f_max * q_max
    m0, M0 = 2.0 * A[PITCH_U.at] * f_max, 2.0 * A[PITCH_U.at] * f_min
    kappa = -A[PITCH_U.at] * abs(v1)
    lam, pitch = 1.0, None
    if abs(v1) > f_max - f_min:
        lam = (f_max - f_min) / abs(v1)
    if lam * (tau[1] - kappa) < g_min + m0:
        lam, pitch = (g_min + m0) / (tau[1] - kappa), "least"
    if lam * (tau[1] + kappa) > g_max + M0:
        lam, pitch = (g_max + M0) / (tau[1] + kappa), "most"
    return max(lam, 0.0), pitch, v1


def _extreme_pitch(A, pitch, most, T, yaw, box, f_lim, edges, q, tol):
    """The tail thrust (a, b) and front sum u at the pitch torque's extreme: along the lever's maximum
    (most, inside the window), else at an edge of the window (the smaller lever for the least torque); at
    both edges where their levers are equal to rounding (a window centred on the lever's maximum), and
    then levels 2 and 3 choose between the two points: the thrust nearer T (to tol), then the yaw nearer."""
    if pitch == "most" and most:
        a, b = _most_pitch(A, f_lim[1])
        return a, b, box[0]
    R, u = (f_lim[0], box[1]) if pitch == "least" else (f_lim[1], box[0])
    extreme = q.min() if pitch == "least" else q.max()
    points = [R * e for e, qe in zip(edges, q, strict=True)
              if abs(qe - extreme) <= ALLOCATION_ROUNDING * EPS * _rho(A)]

    def thrust_gap(ab):
        return abs(u + ab[0] - T)

    nearest = min(thrust_gap(ab) for ab in points)
    a, b = min((ab for ab in points if thrust_gap(ab) <= nearest + tol), key=lambda ab: abs(_yaw(A, u, *ab) - yaw))
    return a, b, u


def _on_the_line(A, T, tau, c, box, f_lim, window, tol):
    """Level 2 when T's line meets the set, level 3 then moving along it, where the yaw is linear in b:
    (a, b, u, the TRI_SAT_YAW bit), or None if the line misses."""
    pieces, (a0, a1) = _line(A, c, T, box, f_lim, window)
    if not pieces:
        return None
    want = (tau[2] - (A[YAW_U.at] * (T - a0) + A[YAW_A.at] * a0)) / _yaw_per_b(A)
    options = [min(max(want, x), y) for x, y in pieces]
    b = min(options, key=lambda x: abs(x - want))
    a = a0 + a1 * b
    return a, b, T - a, SAT_YAW if abs(b - want) > tol else 0


def _command(a, b, u, v, f_lim, window, delta_range, tol):
    """The thrusts and servo angle of (u, v, a, b), snapped to the limits they are at to rounding: f,
    delta, (cos, sin) of delta and the TRI_SAT_MOTOR and TRI_SAT_SERVO bits."""
    f_min, f_max = f_lim
    edges, (lo, hi) = np.array(window), delta_range
    f = np.array([0.5 * (u + v), 0.5 * (u - v), math.hypot(a, b)])
    f3 = f[2]
    flags = SAT_MOTOR if np.any((f <= f_min + tol) | (f >= f_max - tol)) else 0
    f = np.where(f <= f_min + tol, f_min, np.where(f >= f_max - tol, f_max, f))
    on_lo, on_hi = edges[0, 0] * b - edges[0, 1] * a <= tol, a * edges[1, 1] - b * edges[1, 0] <= tol
    if on_lo or on_hi:  # on an edge of the window, to rounding
        delta, servo_cs = (lo, window[0]) if on_lo else (hi, window[1])
        return f, delta, servo_cs, flags | SAT_SERVO
    # kept within [lo, hi] exactly, as the edges were turned from the last direction
    return f, min(max(math.atan2(b, a), lo), hi), (a / f3, b / f3), flags


def allocate_in_window(p, T, tau, delta_range, edges=None):
    """tri_saturate: the lexicographic optimum of saturate() over the window delta_range = (lo, hi),
    without first trying the exact inverse; returns as saturate() does."""
    f_min, f_max, _, _ = model.limits(p)
    f_lim, (lo, hi) = (f_min, f_max), delta_range
    A = model.allocation_matrix(p)
    tol = ALLOCATION_ROUNDING * EPS * f_max
    if edges is None:
        edges = ((math.cos(lo), math.sin(lo)), (math.cos(hi), math.sin(hi)))
    window = tuple(tuple(e) for e in edges)
    edges = np.array(window)
    most = lo <= _most_pitch_angle(A) <= hi  # the pitch lever's maximum is in the window
    q = edges @ _lever(A)  # the pitch lever at the window's edges
    lam, pitch, v1 = _level1(A, tau, f_lim, q, most)
    flags = SAT_ROLL_PITCH if lam < 1.0 else 0
    v = lam * v1
    box, c = (2.0 * f_min + abs(v), 2.0 * f_max - abs(v)), lam * tau[1]
    line = None if pitch else _on_the_line(A, T, tau, c, box, f_lim, window, tol)
    if line:
        a, b, u, yaw_flag = line
        flags |= yaw_flag
    else:
        if pitch:
            a, b, u = _extreme_pitch(A, pitch, most, T, tau[2], box, f_lim, edges, q, tol)
        else:  # the closest of the corners and tangent points: one point, which fixes the yaw too
            a, b, u = _closest_thrust(A, T, tau[2], c, box, f_lim, window, tol)
        flags |= SAT_THRUST if abs(u + a - T) > tol else 0
        flags |= SAT_YAW if abs(_yaw(A, u, a, b) - tau[2]) > tol * _yaw_per_b(A) else 0
    f, delta, servo_cs, limit_flags = _command(a, b, u, v, f_lim, window, delta_range, tol)
    return f, delta, b, u + a, flags | limit_flags, servo_cs


def servo_estimate(p, tau_servo, d0, u, dt):
    """tri_servo_aware's model of the servo (servo_lag = tau_servo > 0 [s]): a first-order lag behind
    the command u [rad] from d0 [rad], no faster than delta_rate_max; (its mean angle over the step,
    its angle at the end) [rad]."""
    most, x = model.limits(p)[3] * dt, dt / tau_servo
    one_minus = -math.expm1(-x)  # 1 - exp(-x), exact for a tiny x (a subnormal dt), where that rounds to 0
    step = (u - d0) * one_minus
    if abs(step) > most:
        step = most if step > 0 else -most
        return d0 + 0.5 * step, d0 + step
    return u + (d0 - u) * (one_minus / x if x > 0 else 1.0), d0 + step


