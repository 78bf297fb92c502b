"""The controller in plain numpy, independent of the sympy/CasADi path, for step-by-step and
closed-loop comparison with the generated tri_controller_step.

Written again by hand and computed another way where possible: the reference attitude rates
by differentiating (24) by hand (derive/ uses sympy's diff); the yaw error wrapped with the exact
IEEE remainder (derive/ uses floor); eta_dot and the torque map by linear solves,
tau = Psi^-T (M u + C eta_dot) (derive/ has J (Psi u + Psi_dot eta_dot) + Omega x J Omega);
the inverse allocation by a numerical 4x4 solve.  Vectors follow derive.symbols' layouts.

This oracle is the specification of the template's hand-written C (codegen/templates/tricopter.in.c and
the fragments it includes from airframes/tricopter/templates/: the measurement filter, the motor lead, the
servo-aware step, the step logic here, the saturating allocation in saturation.py, itself judged against
allocation.py's brute-force optimum); the C is the
implementation tested against it, field by field and bit by bit (docs/conventions.md, "Which
implementation is the specification").
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from tririse.airframes.tricopter.tables import (
    DT_MAX,
    ESTIMATE_FIELDS,
    GAIN_FIELDS,
    LAW,
    PAPER_OFF,
    PITCH_LIMIT_DEG,
    REFERENCE_FIELDS,
    STATUS,
)
from tririse.core.angles import wrap_angle
from tririse.core.layout import STATE, STATE_FIELDS, layout_size, layout_slices

from . import model
from .saturation import SAT_MOTOR, SAT_ROLL_PITCH, SAT_THRUST, SAT_YAW, allocate_in_window, saturate, servo_estimate

# The codes and limits of the generated header, read from the one table that renders it.
RISE, PD, PAPER = LAW["LAW_RISE"], LAW["LAW_PD"], LAW["LAW_PAPER"]
OK, ERR_DT, ERR_MEASUREMENT, ERR_REFERENCE, ERR_ATTITUDE, ERR_THRUST, ERR_NUMERIC = (
    STATUS[n] for n in ("OK", "ERR_DT", "ERR_MEASUREMENT", "ERR_REFERENCE", "ERR_ATTITUDE", "ERR_THRUST",
                        "ERR_NUMERIC"))
PITCH_LIMIT = math.radians(PITCH_LIMIT_DEG)
_GAIN = layout_slices(GAIN_FIELDS)
_REF = layout_slices(REFERENCE_FIELDS)
_EST = layout_slices(ESTIMATE_FIELDS)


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


def side_sine_limit(tan_tilt):
    """The largest |sin| of the side-force angle gamma: 1/2, or sin(tilt_max) if smaller."""
    return min(0.5, tan_tilt / math.sqrt(1.0 + tan_tilt * tan_tilt))


def tilt_budget(tan_tilt, reserve, c, c_dot=0.0, reserve_dot=0.0):
    """tan(tilt_max - gamma_b) and its rate: gamma_b = asin(min(reserve / c, limit)), with reserve = |b3| / m
    [m/s^2] of the side force (0 when it is not modelled) and c [m/s^2], so that the thrust axis, gamma_b from the
    force, tilts at most tilt_max, and c_dot [m/s^3], reserve_dot [m/s^3] their rates."""
    limit = side_sine_limit(tan_tilt)
    q, q_dot = reserve / c, reserve_dot / c - reserve * c_dot / (c * c)
    if q > limit:
        q, q_dot = limit, 0.0
    cos_b = math.sqrt(1.0 - q * q)
    g, g_dot = q / cos_b, q_dot / cos_b**3
    if g >= tan_tilt:
        return 0.0, 0.0
    den = 1.0 + tan_tilt * g
    return (tan_tilt - g) / den, -(1.0 + tan_tilt * tan_tilt) / (den * den) * g_dot


def project(on, limits, abc, abc_dot, reserve=0.0, reserve_dot=0.0):
    """The envelope: (a, b, c) [m/s^2] with rates onto c in [c_lo, c_top], then |(a, b)| <= c tan(tilt_max -
    gamma_b) (``tilt_budget`` of the side force's ``reserve`` and its rate); the rates of the result by hand,
    through the direction (a, b) / |(a, b)| where it is scaled."""
    (a, b, c), (a_dot, b_dot, c_dot) = abc, abc_dot
    if not on:
        return abc, abc_dot
    c_lo, c_top, tan_tilt = limits
    if c < c_lo or c > c_top:
        c, c_dot = (c_lo if c < c_lo else c_top), 0.0
    budget, budget_dot = tilt_budget(tan_tilt, reserve, c, c_dot, reserve_dot)
    n, allowed = math.hypot(a, b), c * budget
    if n > allowed and n > 0:
        n_dot = (a * a_dot + b * b_dot) / n
        ua, ub = a / n, b / n
        ua_dot, ub_dot = (a_dot - ua * n_dot) / n, (b_dot - ub * n_dot) / n
        allowed_dot = c_dot * budget + c * budget_dot
        a, b, a_dot, b_dot = allowed * ua, allowed * ub, allowed_dot * ua + allowed * ua_dot, \
            allowed_dot * ub + allowed * ub_dot
    return (a, b, c), (a_dot, b_dot, c_dot)


@dataclass(frozen=True)
class Estimate:
    """The observer at one step: what the outer loop flies on (position, velocity [m/s] and their rates), the
    side force it inverts [N] and its rate, and the states of the next step."""

    position: np.ndarray
    velocity: np.ndarray
    position_rate: np.ndarray
    innovation: np.ndarray  # the low-passed velocity innovation eps_v [m/s] of this step
    side_force: float
    side_force_rate: float
    z_next: np.ndarray
    d_next: np.ndarray
    est_next: np.ndarray  # airframes.tricopter.tables.ESTIMATE_FIELDS: p, eps_v, eps_p, side


def observer_step(gains, p, y, z, d, est, thrust_prev, side_force, fresh, dt) -> Estimate:
    """The observer (derive.observer): z_k [m/s] (xi_dot on the first step) and p_k [m] (xi on the first step), the
    low-passed innovations by backward Euler at 3 w, the rest by forward Euler; l_z = w, l_d = w^2 / 3, l_p = w.
    With w = 0 the outer loop flies on the measurement and the previous command's side force."""
    w = float(split_gains(gains)["observer"][0])
    m, g = model.param(p, "m"), model.param(p, "g")
    y = np.asarray(y, float)
    xi, xi_dot, eta = y[STATE["xi"]], y[STATE["xi_dot"]], y[STATE["eta"]]
    p_s, eps_v, eps_p, b = (est[_EST[n]] for n in ("p", "eps_v", "eps_p", "side"))
    b = float(b[0])
    applied = model.rotation(eta) @ np.array([0.0, -side_force, thrust_prev]) / m - g * model.E3
    z_k = xi_dot.copy() if fresh else z + dt * applied
    p_k = xi.copy() if fresh else np.array(p_s, float)
    p_rate = z_k + w * eps_p
    blend = 3 * w * dt / (1 + 3 * w * dt)
    b_rate = w * (side_force - b)
    g_p, g_v = split_gains(gains)["innovation_limit"]  # each innovation clamped before the low-pass
    est_next = np.zeros(layout_size(ESTIMATE_FIELDS))
    for name, value in (("p", p_k + dt * p_rate), ("eps_v", eps_v + blend * (np.clip(xi_dot - z_k, -g_v, g_v) - eps_v)),
                        ("eps_p", eps_p + blend * (np.clip(xi - p_k, -g_p, g_p) - eps_p)), ("side", b + dt * b_rate)):
        est_next[_EST[name]] = value
    on = w > 0
    return Estimate(p_k if on else xi, z_k if on else xi_dot, p_rate if on else xi_dot, np.array(eps_v, float),
                    b if on else side_force, b_rate, z_k + dt * (d + w * eps_v), d + dt * (w * w / 3) * eps_v,
                    est_next)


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


def position_loop(p, gains, limits, y, r, side_force, d, est: Estimate):
    """Eqs. (29) on the observer's estimate ``est`` (``observer_step``) and d [m/s^2], the envelope of ``limits``
    (``envelope_limits``), (24) and the hand-differentiated (24): T [N], eta_d [rad], eta_d_dot [rad/s], and c_e
    [m/s^2], which (24) needs positive; side_force [N] is f3 sin(delta) of the previous command."""
    m, g = model.param(p, "m"), model.param(p, "g")
    G = split_gains(gains)
    K, w = G["K_xi"], float(G["observer"][0])
    y, r = np.asarray(y, float), np.asarray(r, float)
    eta = y[STATE["eta"]]
    xi_d, xi_d_dot = r[_REF["xi_d"]], r[_REF["xi_d_dot"]]
    xi_d_ddot, xi_d_dddot = r[_REF["xi_d_ddot"]], r[_REF["xi_d_dddot"]]
    psi_d, psi_d_dot = r[_REF["psi_d"]][0], r[_REF["psi_d_dot"]][0]
    v = -K @ np.concatenate([est.position - xi_d, est.velocity - xi_d_dot]) + xi_d_ddot - d
    sp_, cp_ = math.sin(psi_d), math.cos(psi_d)
    on = G["envelope"][0] == 1.0
    side_on = G["tail_side_force"][0] == 1.0  # the tail's side force inverted, or left out
    b3, b3_dot = (est.side_force, est.side_force_rate) if side_on else (0.0, 0.0)
    raw = (v[0] * sp_ - v[1] * cp_, v[0] * cp_ + v[1] * sp_, v[2] + g)
    (a, b, c), _ = project(on, limits, raw, (0.0, 0.0, 0.0), abs(b3) / m)
    force = m * math.sqrt(a * a + b * b + c * c)
    # the body force (0, -b3, T) is R_x(gamma) (0, 0, |F|): the roll turns by gamma and T is |F| cos(gamma)
    sine, limit = b3 / force, side_sine_limit(limits[2])
    clamped = abs(sine) > limit
    sine = math.copysign(limit, sine) if clamped else sine
    T = force * math.sqrt(1.0 - sine * sine)
    rho = math.hypot(b, c)
    gamma = math.asin(sine)
    phi_d, theta_d = math.atan(a / rho) - gamma, math.atan(b / c)  # principal branches, for c > 0
    accel = model.rotation(eta) @ np.array([0.0, -side_force, T]) / m - g * model.E3 + d + w * est.innovation
    v_dot = -K @ np.concatenate([est.position_rate - xi_d_dot, accel - xi_d_ddot]) + xi_d_dddot \
        - (w * w / 3) * est.innovation
    raw_dot = (v_dot[0] * sp_ - v_dot[1] * cp_ + psi_d_dot * raw[1],
               v_dot[0] * cp_ + v_dot[1] * sp_ - psi_d_dot * raw[0], v_dot[2])
    _, (a_dot, b_dot, c_dot) = project(on, limits, raw, raw_dot, abs(b3) / m, float(np.sign(b3)) * b3_dot / m)
    rho_dot = (b * b_dot + c * c_dot) / rho
    force_dot = m * m * (a * a_dot + b * b_dot + c * c_dot) / force
    gamma_dot = 0.0 if clamped else (b3_dot - sine * force_dot) / force / math.sqrt(1.0 - sine * sine)
    phi_d_dot = (rho * a_dot - a * rho_dot) / (a * a + rho * rho) - gamma_dot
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


def _window_edges(servo_cs, lo: float, hi: float, delta_max: float, slew: float):
    """The servo window's edges (cos, sin) as tri_controller_step makes them: +-delta_max's where the
    window reaches them, else the last command's direction ``servo_cs`` turned by the ``slew`` [rad]."""
    (cl, sl), cs, ss = servo_cs, math.cos(slew), math.sin(slew)
    return ((math.cos(delta_max), -math.sin(delta_max)) if lo == -delta_max
            else (cl * cs + sl * ss, sl * cs - cl * ss),
            (math.cos(delta_max), math.sin(delta_max)) if hi == delta_max
            else (cl * cs - sl * ss, sl * cs + cl * ss))


@dataclass
class Controller:
    """tri_controller: parameters, gains, law, the RISE state s0, nu, and the last good command."""

    p: np.ndarray
    gains: np.ndarray
    law: int = RISE
    started: bool = False
    z: np.ndarray = field(default_factory=lambda: np.zeros(3))
    d: np.ndarray = field(default_factory=lambda: np.zeros(3))
    est: np.ndarray = field(default_factory=lambda: np.zeros(layout_size(ESTIMATE_FIELDS)))  # Estimate.est_next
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

    def _law_step(self, y, r, dt: float, z, d, est_state, fresh: bool):
        """The update before saturation (tri_controller_update) from the observer state (z, d, est_state), fresh
        on its first step: (its results, whether they are all finite, lift)."""
        with np.errstate(all="ignore"):
            est = observer_step(self.gains, self.p, y, z, d, est_state, self.thrust_last, self.side_force, fresh, dt)
            T, eta_d, eta_d_dot, lift = position_loop(self.p, self.gains, self.limits, y, r, self.side_force, d, est)
            e, s = attitude_error(self.gains, y, eta_d, eta_d_dot)
            s0 = s.copy() if self.law != PD and not self.started else self.s0
            u, tau, alloc, nu_dot = attitude_loop(self.p, self.gains, y, s, s0, self.nu, T)
        checked = (T, eta_d_dot, s, u, tau, alloc, nu_dot, est.z_next, est.d_next, est.est_next)
        finite = all(np.all(np.isfinite(v)) for v in checked)
        return (T, eta_d, eta_d_dot, e, s, s0, u, tau, alloc, nu_dot, est, np.asarray(d, float)), finite, lift

    def step(self, y, r, dt: float) -> dict[str, np.ndarray | float]:
        """tri_controller_step: the command fields (derive.symbols.COMMAND_FIELDS) by name, and
        its status and saturation bits."""
        y, r = np.asarray(y, float), np.asarray(r, float)
        status = self._input_status(y, r, dt)
        if status != OK:
            return self._hold(status)
        started = self.started
        y = measurement_filter(self.gains, self.y_f, y, started, dt)
        law, finite, lift = self._law_step(y, r, dt, self.z, self.d, self.est, not started)
        if not finite and started:  # an estimate that overflowed restarts from this measurement, as in C
            zero = np.zeros_like(self.est)
            law, finite, lift = self._law_step(y, r, dt, zero[:3], zero[:3], zero, True)
        if lift <= 0:  # a NaN lift is an overflow: ERR_NUMERIC below, as in C
            return self._hold(ERR_THRUST)
        if not finite:
            return self._hold(ERR_NUMERIC)
        T, eta_d, eta_d_dot, e, s, s0, u, tau, alloc, nu_dot, est, d_used = law
        z_next, d_next = est.z_next, est.d_next
        _, _, delta_max, rate = model.limits(self.p)
        lo, hi = -delta_max, delta_max
        if self.started:
            lo, hi = max(lo, self.delta_last - rate * dt), min(hi, self.delta_last + rate * dt)
        edges = _window_edges(self.servo_cs, lo=lo, hi=hi, delta_max=delta_max, slew=rate * dt)
        with np.errstate(all="ignore"):
            f, delta, side_force, thrust, flags, servo_cs = saturate(self.p, T, tau, alloc, (lo, hi), edges)
            servo_est, tau_servo = delta, split_gains(self.gains)["servo_lag"][0]
            if tau_servo > 0:  # the thrusts for where the servo is estimated to be over this step
                mean, servo_est = servo_estimate(self.p, tau_servo, self.servo_est if started else delta, delta, dt)
                if mean != delta:
                    held = (math.cos(mean), math.sin(mean))
                    f, _, side_force, thrust, at_mean, _ = allocate_in_window(self.p, T, tau, (mean, mean),
                                                                              (held, held))
                    flags |= at_mean & (SAT_ROLL_PITCH | SAT_THRUST | SAT_MOTOR)
        if not np.all(np.isfinite([*f, delta, side_force, thrust])):  # an overflow, as in C
            return self._hold(ERR_NUMERIC)
        if self.law != PD:
            self.s0 = s0
            # anti-windup: hold nu (so w) on the axes whose torque the allocation gave up
            held = np.array([flags & SAT_ROLL_PITCH, flags & SAT_ROLL_PITCH, flags & SAT_YAW]) != 0
            self.nu = np.where(held, self.nu, self.nu + dt * nu_dot)
        self.started = True
        d_hat, self.z, self.d, self.est = d_used, z_next, d_next, est.est_next
        self.thrust_last = float(thrust)
        lead = split_gains(self.gains)["motor_lead"]
        if lead[0] > 0:
            f, self.q = motor_lead(self.p, lead, self.q, f, started, dt)
        self.y_f = y
        self.side_force, self.f_last, self.delta_last = float(side_force), f, float(delta)
        self.servo_cs, self.servo_est = tuple(float(x) for x in servo_cs), float(servo_est)
        return {"f": f, "delta": delta, "T": T, "tau": tau, "eta_d": eta_d, "eta_d_dot": eta_d_dot,
                "e": e, "s": s, "u": u, "d_hat": d_hat, "status": OK, "saturation": flags}
