"""The controller in plain numpy, independent of the sympy/CasADi path, for step-by-step and
closed-loop comparison with the generated tri_controller_step.

Written again by hand and computed another way where possible: the reference attitude rates
by differentiating (24) by hand (derive/ uses sympy's diff); the yaw error wrapped with the exact
IEEE remainder (derive/ uses floor); eta_dot and the torque map by linear solves,
tau = Psi^-T (M u + C eta_dot) (derive/ has J (Psi u + Psi_dot eta_dot) + Omega x J Omega);
the inverse allocation by a numerical 4x4 solve.  Vectors follow derive.symbols' layouts.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tririse.core.layout import ALLOCATION_ROUNDING, DT_MAX, GAIN_FIELDS, LAW, PAPER_OFF, PITCH_LIMIT_DEG, STATE_FIELDS, REFERENCE_FIELDS, SATURATION, STATE, STATUS, \
    layout_slices

from . import model

# The codes and limits of the generated header, read from the one table that renders it.
RISE, PD, PAPER = LAW["LAW_RISE"], LAW["LAW_PD"], LAW["LAW_PAPER"]
OK, ERR_DT, ERR_MEASUREMENT, ERR_REFERENCE, ERR_ATTITUDE, ERR_THRUST, ERR_NUMERIC = (
    STATUS[n] for n in ("OK", "ERR_DT", "ERR_MEASUREMENT", "ERR_REFERENCE", "ERR_ATTITUDE", "ERR_THRUST", "ERR_NUMERIC"))
EPS = float(np.finfo(float).eps)
SAT_MOTOR, SAT_SERVO, SAT_THRUST, SAT_ROLL_PITCH, SAT_YAW = (
    SATURATION[n] for n in ("SAT_MOTOR", "SAT_SERVO", "SAT_THRUST", "SAT_ROLL_PITCH", "SAT_YAW"))
PITCH_LIMIT = math.radians(PITCH_LIMIT_DEG)
_GAIN = layout_slices(GAIN_FIELDS)
_REF = layout_slices(REFERENCE_FIELDS)


def split_gains(gains) -> dict[str, np.ndarray]:
    gains = np.asarray(gains, float)
    out = {name: gains[sl] for name, sl in _GAIN.items()}
    out["K_xi"] = out["K_xi"].reshape(3, 6)
    return out


def envelope_limits(p, gains):
    """(c_lo, c_top [m/s^2], tan(tilt_max)) of the thrust and tilt envelope."""
    G = split_gains(gains)
    m, f_max = model.param(p, "m"), model.limits(p)[1]
    tilt = float(G["tilt_max"][0])
    T_min, T_max = 3 * f_max * G["thrust_range"]
    return T_min / m, T_max * math.cos(tilt) / m, math.tan(tilt)


def project(on, limits, abc, abc_dot):
    """The envelope: (a, b, c) [m/s^2] with rates onto c in [c_lo, c_top], then |(a, b)| <= c tan(tilt_max);
    the rates of the result by hand, through the direction (a, b) / |(a, b)| where it is scaled."""
    (a, b, c), (a_dot, b_dot, c_dot) = abc, abc_dot
    if not on:
        return abc, abc_dot
    c_lo, c_top, tan_tilt = limits
    if c < c_lo or c > c_top:
        c, c_dot = (c_lo if c < c_lo else c_top), 0.0
    n, allowed = math.hypot(a, b), c * tan_tilt
    if n > allowed:
        n_dot = (a * a_dot + b * b_dot) / n
        ua, ub = a / n, b / n
        ua_dot, ub_dot = (a_dot - ua * n_dot) / n, (b_dot - ub * n_dot) / n
        allowed_dot = c_dot * tan_tilt
        a, b, a_dot, b_dot = allowed * ua, allowed * ub, allowed_dot * ua + allowed * ua_dot, \
            allowed_dot * ub + allowed * ub_dot
    return (a, b, c), (a_dot, b_dot, c_dot)


def observer_step(gains, p, y, z, d, thrust_prev, side_force, fresh, dt):
    """The disturbance observer: the velocity estimate z_k [m/s] (xi_dot on the first step), the
    innovation eps, and the next (z, d) by forward Euler; l1 = 2 w, l2 = w^2."""
    w = float(split_gains(gains)["observer"][0])
    m, g = model.param(p, "m"), model.param(p, "g")
    y = np.asarray(y, float)
    xi_dot, eta = y[STATE["xi_dot"]], y[STATE["eta"]]
    applied = model.rotation(eta) @ np.array([0.0, -side_force, thrust_prev]) / m - g * model.E3
    z_k = xi_dot.copy() if fresh else z + dt * applied
    eps = xi_dot - z_k
    return eps, z_k + dt * (d + 2 * w * eps), d + dt * w * w * eps


def wrap_angle(a: float) -> float:
    """a [rad] wrapped to [-pi, pi] by the exact IEEE remainder (derive/ and the C wrap with a floor, to
    [-pi, pi)): the oracle's one yaw wrap, of the attitude error (18) and of the filter's yaw step."""
    return math.remainder(a, 2 * math.pi)


def measurement_filter(gains, y_f, y, started, dt):
    """The measurement the step uses: each field's first-order low-pass (filter_hz) by backward
    Euler from the last good step's y_f, yaw through its difference wrapped to [-pi, pi); a cutoff of
    0, or the first step, passes y through."""
    y, out = np.asarray(y, float), np.array(y, float)
    cutoff = split_gains(gains)["filter_hz"]
    start, two_pi_dt = 0, 6.283185307179586 * dt
    for j, f in enumerate(STATE_FIELDS):
        blend = cutoff[j] * two_pi_dt
        blend = blend / (1.0 + blend)
        for i in range(start, start + f.size):
            step = y[i] - y_f[i]
            if f.name == "eta" and i == start + 2:
                step = wrap_angle(step)
            out[i] = y_f[i] + blend * step if started and cutoff[j] != 0.0 else y[i]
        start += f.size
    return out


def motor_lead(p, lead, q, f, started, dt):
    """The lead (tau_m s + 1) / (tau_f s + 1) of each motor command, by backward Euler, clipped to
    [f_min, f_max]: (the commands, the next low-passed thrusts q)."""
    tau_m, tau_f = lead
    f_min, f_max = model.limits(p)[:2]
    b, gain = dt / (tau_f + dt), tau_m / tau_f
    q = q + b * (f - q) if started else np.array(f, float)
    return np.clip(q + gain * (f - q), f_min, f_max), q


def position_loop(p, gains, limits, y, r, side_force, d, eps):
    """Eqs. (29) with the observer's d [m/s^2] and innovation eps [m/s], the envelope of ``limits``
    (``envelope_limits``), (24) and the hand-differentiated (24): T [N], eta_d [rad], eta_d_dot
    [rad/s], and c_e [m/s^2], which (24) needs positive; side_force [N] is f3 sin(delta) of the
    previous command."""
    m, g = model.param(p, "m"), model.param(p, "g")
    G = split_gains(gains)
    K, w = G["K_xi"], float(G["observer"][0])
    y, r = np.asarray(y, float), np.asarray(r, float)
    xi, xi_dot, eta = y[STATE["xi"]], y[STATE["xi_dot"]], y[STATE["eta"]]
    xi_d, xi_d_dot = r[_REF["xi_d"]], r[_REF["xi_d_dot"]]
    xi_d_ddot, xi_d_dddot = r[_REF["xi_d_ddot"]], r[_REF["xi_d_dddot"]]
    psi_d, psi_d_dot = r[_REF["psi_d"]][0], r[_REF["psi_d_dot"]][0]
    v = -K @ np.concatenate([xi - xi_d, xi_dot - xi_d_dot]) + xi_d_ddot - d
    sp_, cp_ = math.sin(psi_d), math.cos(psi_d)
    on = G["envelope"][0] == 1.0
    raw = (v[0] * sp_ - v[1] * cp_, v[0] * cp_ + v[1] * sp_, v[2] + g)
    (a, b, c), _ = project(on, limits, raw, (0.0, 0.0, 0.0))
    T = m * math.sqrt(a * a + b * b + c * c)
    rho = math.hypot(b, c)
    phi_d, theta_d = math.atan(a / rho), math.atan(b / c)  # principal branches, for c > 0
    accel = model.rotation(eta) @ np.array([0.0, -side_force, T]) / m - g * model.E3 + d + 2 * w * eps
    v_dot = -K @ np.concatenate([xi_dot - xi_d_dot, accel - xi_d_ddot]) + xi_d_dddot - w * w * eps
    raw_dot = (v_dot[0] * sp_ - v_dot[1] * cp_ + psi_d_dot * raw[1],
               v_dot[0] * cp_ + v_dot[1] * sp_ - psi_d_dot * raw[0], v_dot[2])
    _, (a_dot, b_dot, c_dot) = project(on, limits, raw, raw_dot)
    rho_dot = (b * b_dot + c * c_dot) / rho
    phi_d_dot = (rho * a_dot - a * rho_dot) / (a * a + rho * rho)
    theta_d_dot = (c * b_dot - b * c_dot) / (b * b + c * c)
    return T, np.array([phi_d, theta_d, psi_d]), np.array([phi_d_dot, theta_d_dot, psi_d_dot]), c


def attitude_error(gains, y, eta_d, eta_d_dot):
    """Eqs. (18), (30): e [rad] (yaw wrapped to [-pi, pi]) and s [rad/s]."""
    eta, omega = np.asarray(y, float)[STATE["eta"]], np.asarray(y, float)[STATE["omega_body"]]
    e = eta - eta_d
    e[2] = wrap_angle(e[2])
    eta_dot = np.linalg.solve(model.psi_matrix(eta), omega)
    return e, eta_dot - eta_d_dot + split_gains(gains)["alpha_eta"] * e


def attitude_loop(p, gains, y, s, s0, nu, T):
    """Eqs. (39), (15), (3) inverted: u, tau, (f1, f2, a3, b3) of the exact inverse, nu_dot."""
    G = split_gains(gains)
    eta, omega = np.asarray(y, float)[STATE["eta"]], np.asarray(y, float)[STATE["omega_body"]]
    gain = G["k_s"] + 1.0
    u = -gain * (s - s0) - nu
    nu_dot = gain * G["beta_eta"] * s + G["h_eta"] * np.sign(s)
    P = model.psi_matrix(eta)
    eta_dot = np.linalg.solve(P, omega)
    tau = np.linalg.solve(P.T, model.mass_matrix(p, eta) @ u + model.coriolis(p, eta, eta_dot) @ eta_dot)
    return u, tau, model.allocation_solve(p, np.array([T, *tau])), nu_dot


def _line(A, lam_tau_theta, t, box, f_lim, window):
    """The b-intervals [(lo, hi)] of the tail thrusts (a0 + a1 b, b) with collective thrust t and the pitch
    demand of level 1, front sum u = t - a in box, |(a, b)| in f_lim, the angle in window (cos, sin
    pairs); and (a0, a1).  The same sets as tri_saturate's, computed in one pass over the constraints."""
    det = A[2, 2] - A[2, 0]
    a0, a1 = (lam_tau_theta - A[2, 0] * t) / det, -A[2, 3] / det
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
    # a0 < 0: t is below the thrust c / A20 at the apex of the window's cone, the least in it; the line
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
        return (c - A[2, 2] * a - A[2, 3] * b) / A[2, 0]

    n = A[2, 2:4]  # the strip's edges n . (a, b) = c - A20 u for u at either end of the box
    cands = []
    for u in box:
        G = c - A[2, 0] * u
        foot, across = G / (n @ n) * n, np.array([-n[1], n[0]]) / np.linalg.norm(n)
        for e, R in zip(edges, f_lim):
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
    grad = np.array([A[2, 0] - A[2, 2], -A[2, 3]])
    if np.linalg.norm(grad) > 0:
        for sign in (-1.0, 1.0):
            a, b = sign * f_max * grad / np.linalg.norm(grad)
            if in_window(a, b) and box[0] - tol <= u_of(a, b) <= box[1] + tol:
                cands.append((a, b, u_of(a, b)))
    if not cands:
        return 0.0, 0.0, 2.0 * f_min  # rounding only, as in C
    arr = np.array(cands)
    miss = np.abs(arr[:, 2] + arr[:, 0] - T)
    # two as close (a window symmetric about the thrust's gradient, as after a step at its most): a tie
    # that level 3 breaks, not the order of the list
    yaw_miss = np.abs(A[3, 0] * arr[:, 2] + A[3, 2] * arr[:, 0] + A[3, 3] * arr[:, 1] - yaw)
    return tuple(arr[int(np.argmin(np.where(miss <= miss.min() + tol, yaw_miss, np.inf)))])


def saturate(p, T, tau, alloc, delta_range, edges=None):
    """The saturating allocation of tri_controller_step: lexicographically optimal over (f1, f2, f3,
    delta) in the motor box and the servo window, roll-pitch first, then thrust, then yaw.
    alloc = (f1, f2, a3, b3) of the exact inverse, delta_range = (lo, hi) of the servo this step,
    edges its edges' ((cos, sin) of lo, (cos, sin) of hi), by default of lo and hi.  Returns f, delta,
    the side force f3 sin(delta), the thrust f1 + f2 + f3 cos(delta), the TRI_SAT_* bits, and
    (cos, sin) of delta.

    In (u, v, a, b) = (f1 + f2, f1 - f2, f3 cos, f3 sin) roll fixes v, and the allocation is a 2-D
    problem in the tail's thrust (a, b) (docs/conventions.md).  Written again from that description
    in numpy; its rounding conventions (ALLOCATION_ROUNDING) are tri_saturate's, so that the flags agree.
    It does not take tri_corner's shortcut: when the line misses, it searches all 18 candidates, among
    them the corner the C finds from its bounds, so that agreeing checks the shortcut."""
    f_min, f_max, _, _ = model.limits(p)
    f1, f2, a3, b3 = alloc
    f, delta = np.array([f1, f2, math.hypot(a3, b3)]), math.atan(b3 / a3) if a3 > 0 else math.nan
    lo, hi = delta_range
    if a3 > 0 and lo <= delta <= hi and np.all((f >= f_min) & (f <= f_max)):
        return f, delta, b3, T, 0, (a3 / f[2], b3 / f[2])
    return allocate_in_window(p, T, tau, delta_range, edges)


def allocate_in_window(p, T, tau, delta_range, edges=None):
    """tri_saturate: the lexicographic optimum of saturate() over the window delta_range = (lo, hi),
    without first trying the exact inverse; returns as saturate() does."""
    f_min, f_max, _, _ = model.limits(p)
    lo, hi = delta_range
    A = model.allocation_matrix(p)
    tol = ALLOCATION_ROUNDING * EPS * f_max
    if edges is None:
        edges = ((math.cos(lo), math.sin(lo)), (math.cos(hi), math.sin(hi)))
    window = tuple(tuple(e) for e in edges)
    edges = np.array(window)
    most = lo <= math.atan2(A[2, 3], A[2, 2]) <= hi  # the pitch lever's maximum is in the window
    flags = 0
    # level 1: the largest lambda for which some u, and (a, b) in the sector annulus, meet roll and pitch
    v1 = tau[0] / A[1, 0]
    q = edges @ A[2, 2:4]  # the pitch lever at the window's edges
    q_max = math.hypot(A[2, 2], A[2, 3]) if most else q.max()
    g_min, g_max = f_min * q.min(), f_max * q_max
    m0, M0 = 2.0 * A[2, 0] * f_max, 2.0 * A[2, 0] * f_min
    kappa = -A[2, 0] * abs(v1)
    lam = 1.0
    if abs(v1) > f_max - f_min:
        lam = (f_max - f_min) / abs(v1)
    pitch = None  # "least" / "most" when the pitch torque is at its extreme: one tail thrust left
    if lam * (tau[1] - kappa) < g_min + m0:
        lam, pitch = (g_min + m0) / (tau[1] - kappa), "least"
    if lam * (tau[1] + kappa) > g_max + M0:
        lam, pitch = (g_max + M0) / (tau[1] + kappa), "most"
    lam = max(lam, 0.0)
    if lam < 1.0:
        flags |= SAT_ROLL_PITCH
    v = lam * v1
    box = (2.0 * f_min + abs(v), 2.0 * f_max - abs(v))
    c = lam * tau[1]
    det = A[2, 2] - A[2, 0]
    yaw1 = (A[3, 2] - A[3, 0]) * (-A[2, 3] / det) + A[3, 3]
    pieces = []
    if pitch == "most" and most:
        a, b = f_max * A[2, 2:4] / math.hypot(A[2, 2], A[2, 3])
        u = box[0]
    elif pitch:
        # the extreme lever at an edge of the window (the smaller one for the least torque); at both edges
        # where their levers are equal to rounding (a window centred on the lever's maximum), and then
        # levels 2 and 3 choose between the two points: the thrust nearer T (to tol), then the yaw nearer
        R, u = (f_min, box[1]) if pitch == "least" else (f_max, box[0])
        extreme = q.min() if pitch == "least" else q.max()
        points = [R * e for e, qe in zip(edges, q) if abs(qe - extreme) <= ALLOCATION_ROUNDING * EPS * math.hypot(*A[2, 2:4])]

        def thrust_gap(ab):
            return abs(u + ab[0] - T)

        nearest = min(thrust_gap(ab) for ab in points)
        a, b = min((ab for ab in points if thrust_gap(ab) <= nearest + tol),
                   key=lambda ab: abs(A[3, 0] * u + A[3, 2] * ab[0] + A[3, 3] * ab[1] - tau[2]))
    else:
        # level 2: T if its line meets the set; level 3 then moves along it, where the yaw is linear in b
        pieces, (a0, a1) = _line(A, c, T, box, (f_min, f_max), window)
        if pieces:
            yaw0 = A[3, 0] * (T - a0) + A[3, 2] * a0
            want = (tau[2] - yaw0) / yaw1
            options = [min(max(want, x), y) for x, y in pieces]
            b = min(options, key=lambda x: abs(x - want))
            if abs(b - want) > tol:
                flags |= SAT_YAW
            a = a0 + a1 * b
            u = T - a
        else:  # the closest of the corners and tangent points: one point, which fixes the yaw too
            a, b, u = _closest_thrust(A, T, tau[2], c, box, (f_min, f_max), window, tol)
    if not pieces:
        if abs(u + a - T) > tol:
            flags |= SAT_THRUST
        if abs(A[3, 0] * u + A[3, 2] * a + A[3, 3] * b - tau[2]) > tol * yaw1:
            flags |= SAT_YAW
    f = np.array([0.5 * (u + v), 0.5 * (u - v), math.hypot(a, b)])
    f3 = f[2]
    at_limit = (f <= f_min + tol) | (f >= f_max - tol)
    f = np.where(f <= f_min + tol, f_min, np.where(f >= f_max - tol, f_max, f))
    if np.any(at_limit):
        flags |= SAT_MOTOR
    on_lo, on_hi = edges[0, 0] * b - edges[0, 1] * a <= tol, a * edges[1, 1] - b * edges[1, 0] <= tol
    if on_lo or on_hi:  # on an edge of the window, to rounding
        delta, servo_cs = (lo, window[0]) if on_lo else (hi, window[1])
        flags |= SAT_SERVO
    else:  # kept within [lo, hi] exactly, as the edges were turned from the last direction
        delta, servo_cs = min(max(math.atan2(b, a), lo), hi), (a / f3, b / f3)
    return f, delta, b, u + a, flags, servo_cs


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


@dataclass
class Controller:
    """tri_controller: parameters, gains, law, the RISE state s0, nu, and the last good command."""

    p: np.ndarray
    gains: np.ndarray
    law: int = RISE
    started: bool = False
    z: np.ndarray = field(default_factory=lambda: np.zeros(3))
    d: np.ndarray = field(default_factory=lambda: np.zeros(3))
    thrust_last: float = 0.0
    y_f: np.ndarray = field(default_factory=lambda: np.zeros(12))  # the low-passed measurement
    q: np.ndarray = field(default_factory=lambda: np.zeros(3))  # the motor lead's low-passed thrusts
    limits: tuple = field(init=False, default=())  # envelope_limits, set once from p and gains
    s0: np.ndarray = field(default_factory=lambda: np.zeros(3))
    nu: np.ndarray = field(default_factory=lambda: np.zeros(3))
    side_force: float = 0.0
    f_last: np.ndarray | None = None
    delta_last: float = 0.0
    servo_cs: tuple = (1.0, 0.0)  # cos, sin of delta_last
    servo_est: float = 0.0  # the servo's estimated angle (servo_lag)

    def __post_init__(self):
        if self.f_last is None:
            self.f_last = np.full(3, model.limits(self.p)[0])
        if self.law == PAPER:  # the paper's law: the extensions off
            self.gains = np.array(self.gains, float)
            for name, i in PAPER_OFF:
                self.gains[_GAIN[name].start + i] = 0.0
        self.limits = envelope_limits(self.p, self.gains)  # once, as tri_controller_init

    def _input_status(self, y, r, dt) -> int:
        """The step's refusal for its inputs (the pitch limit on the raw measurement), else OK."""
        if not 0 < dt <= DT_MAX:
            return ERR_DT
        if not np.all(np.isfinite(y)):
            return ERR_MEASUREMENT
        if not np.all(np.isfinite(r)):
            return ERR_REFERENCE
        return OK if abs(y[STATE["eta"]][1]) < PITCH_LIMIT else ERR_ATTITUDE

    def _hold(self, status: int) -> dict:
        out = {f: np.zeros(3) for f in ("tau", "eta_d", "eta_d_dot", "e", "s", "u", "d_hat")}
        return out | {"f": self.f_last.copy(), "delta": self.delta_last, "T": 0.0, "status": status, "saturation": 0}

    def step(self, y, r, dt: float) -> dict[str, np.ndarray | float]:
        """tri_controller_step: the command fields (derive.symbols.COMMAND_FIELDS) by name, and
        its status and saturation bits."""
        y, r = np.asarray(y, float), np.asarray(r, float)
        status = self._input_status(y, r, dt)
        if status != OK:
            return self._hold(status)
        started = self.started
        y = measurement_filter(self.gains, self.y_f, y, started, dt)
        with np.errstate(all="ignore"):
            eps, z_next, d_next = observer_step(self.gains, self.p, y, self.z, self.d, self.thrust_last,
                                                self.side_force, not self.started, dt)
            T, eta_d, eta_d_dot, lift = position_loop(self.p, self.gains, self.limits, y, r, self.side_force, self.d, eps)
            if lift <= 0:  # a NaN lift is an overflow: ERR_NUMERIC below, as in C
                return self._hold(ERR_THRUST)
            e, s = attitude_error(self.gains, y, eta_d, eta_d_dot)
            s0 = s.copy() if self.law != PD and not self.started else self.s0
            u, tau, alloc, nu_dot = attitude_loop(self.p, self.gains, y, s, s0, self.nu, T)
        if not all(np.all(np.isfinite(v)) for v in (T, eta_d_dot, s, u, tau, alloc, nu_dot, z_next, d_next)):
            return self._hold(ERR_NUMERIC)
        _, _, delta_max, rate = model.limits(self.p)
        lo, hi = -delta_max, delta_max
        if self.started:
            lo, hi = max(lo, self.delta_last - rate * dt), min(hi, self.delta_last + rate * dt)
        # the window's edges as tri_controller_step makes them: +-delta_max's, or the last command's
        # direction turned by the slew
        (cl, sl), slew = self.servo_cs, rate * dt
        cs, ss = math.cos(slew), math.sin(slew)
        edges = ((math.cos(delta_max), -math.sin(delta_max)) if lo == -delta_max else (cl * cs + sl * ss, sl * cs - cl * ss),
                 (math.cos(delta_max), math.sin(delta_max)) if hi == delta_max else (cl * cs - sl * ss, sl * cs + cl * ss))
        with np.errstate(all="ignore"):
            f, delta, side_force, thrust, flags, servo_cs = saturate(self.p, T, tau, alloc, (lo, hi), edges)
            servo_est, tau_servo = delta, split_gains(self.gains)["servo_lag"][0]
            if tau_servo > 0:  # the thrusts for where the servo is estimated to be over this step
                mean, servo_est = servo_estimate(self.p, tau_servo, self.servo_est if self.started else delta, delta, dt)
                if mean != delta:
                    held = (math.cos(mean), math.sin(mean))
                    f, _, side_force, thrust, at_mean, _ = allocate_in_window(self.p, T, tau, (mean, mean), (held, held))
                    flags |= at_mean & (SAT_ROLL_PITCH | SAT_THRUST | SAT_MOTOR)
        if not np.all(np.isfinite([*f, delta, side_force, thrust])):  # an overflow, as in C
            return self._hold(ERR_NUMERIC)
        if self.law != PD:
            self.s0 = s0
            # anti-windup: hold nu (so w) on the axes whose torque the allocation gave up
            held = np.array([flags & SAT_ROLL_PITCH, flags & SAT_ROLL_PITCH, flags & SAT_YAW]) != 0
            self.nu = np.where(held, self.nu, self.nu + dt * nu_dot)
        self.started = True
        d_hat, self.z, self.d = self.d, z_next, d_next
        self.thrust_last = float(thrust)
        lead = split_gains(self.gains)["motor_lead"]
        if lead[0] > 0:
            f, self.q = motor_lead(self.p, lead, self.q, f, started, dt)
        self.y_f = y
        self.side_force, self.f_last, self.delta_last = float(side_force), f, float(delta)
        self.servo_cs, self.servo_est = tuple(float(x) for x in servo_cs), float(servo_est)
        return {"f": f, "delta": delta, "T": T, "tau": tau, "eta_d": eta_d, "eta_d_dot": eta_d_dot,
                "e": e, "s": s, "u": u, "d_hat": d_hat, "status": OK, "saturation": flags}
