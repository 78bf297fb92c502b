"""The model-based estimate the outer loop flies on: position, velocity, the unmodelled acceleration and the
tail's side force, beyond Hao et al.

Eq. (1) with a force disturbance or a wrong mass reads xi_ddot = a(T, eta) + d, where a is the model
acceleration (1/m) R(eta) (0, -b_3, T) - g e3 of the command and d what the model misses (wind
force / m, thrust scaled by a mass error, ...).  Without d the outer loop (29) settles with a
position offset K_p^-1 d, and the acceleration estimate of d(24)/dt is biased by d, which RISE
turns into a steady attitude error (e = bias / alpha).  The observer

    z_dot = a + d_hat + l_z eps_v,   d_hat_dot = l_d eps_v,   eps_v_dot = w_f (clamp(xi_dot - z) - eps_v),
    p_dot = z + l_p eps_p,                                     eps_p_dot = w_f (clamp(xi - p) - eps_p),
    b_dot = omega_o (b3 - b),

with l_z = omega_o, l_d = omega_o^2 / 3, w_f = 3 omega_o and l_p = omega_o, has for constant d the error dynamics
(s + omega_o)^3 in velocity and disturbance and s^2 + 3 omega_o s + 3 omega_o^2 in position
(``check_error_dynamics``).  It integrates the model mismatch of the command actually flown, not the tracking
error, so it does not wind up when the envelope or the motors saturate.  Each innovation is clamped to
+-innovation_limit before the low-pass, far above what flight gives it and far below a glitch: one wild sample of
1e15 m/s moves the estimate as one of 2 m/s would, where unclamped it threw the vehicle 577 m away.

The outer loop (29) uses (p, z, d_hat) in place of the measured (xi, xi_dot): each is a state whose rate is known
here, and the measurement enters only the innovations' rates, which no rate of the commanded attitude needs.  So
eta_d_dot (derive.position_loop) is the exact time derivative of the eta_d that is commanded, with the estimate's
rates in the chain rule, and measurement noise reaches eta_d_dot only through the innovations' low-pass: a filter
on xi, xi_dot before the step would lag the estimate, and one after it would be missing from the chain rule.  The
side force the outer loop inverts is b, followed at omega_o: b3 of the allocation moves with every torque, its
rate is not known within the step, and the outer loop has no use for it faster than omega_o.

Discretised by forward Euler (the innovations' low-pass by backward Euler, stable at any dt).  The command flown
over [t_k, t_k+1] is known only after the allocation, so the velocity estimate is stored without it (z_next) and
the next step adds dt a(T_prev, b3_prev) at its measured attitude; the first step starts at z = xi_dot, p = xi.
"""
from __future__ import annotations

from functools import cache
from typing import NamedTuple

import sympy as sp

from . import symbols as sym
from .dynamics import E3
from .rotations import R_inertial_body


class ObserverGains(NamedTuple):
    """Not in the paper: the observer's gains in omega_o [rad/s]."""

    l_z: sp.Expr  # [1/s] velocity innovation into z
    l_d: sp.Expr  # [1/s^2] velocity innovation into d_hat
    w_f: sp.Expr  # [rad/s] the innovations' low-pass
    l_p: sp.Expr  # [1/s] position innovation into p


def observer_gains() -> ObserverGains:
    """Not in the paper: (l_z, l_d, w_f, l_p) = (omega_o, omega_o^2 / 3, 3 omega_o, omega_o): the velocity and
    disturbance errors' poles all at -omega_o [rad/s]."""
    w = sym.observer_bandwidth
    return ObserverGains(w, w**2 / 3, 3 * w, w)


def estimate_on() -> sp.Basic:
    """Not in the paper: the outer loop flies on the estimate when the observer is on (omega_o > 0)."""
    return sym.observer_bandwidth > 0


def applied_acceleration(thrust: sp.Expr = sym.thrust_prev) -> sp.Matrix:
    """Eq. (1): (1/m) R(eta) (0, -b3_prev, thrust) - g e3 [m/s^2] at the measured attitude eta, for a collective
    ``thrust`` [N] (the previous command's by default) with b3_prev [N] the previous command's tail side force."""
    return R_inertial_body() * sp.Matrix([0, -sym.side_force, thrust]) / sym.m - sym.g * E3


def _started(stored: sp.Matrix, first: sp.Matrix) -> sp.Matrix:
    """``stored`` from the second step on, ``first`` on the first (observer_start = 1): (1 - observer_start) x +
    observer_start y is x or y exactly for observer_start in {0, 1}."""
    return (1 - sym.observer_start) * stored + sym.observer_start * first


@cache
def velocity_estimate() -> sp.Matrix:
    """Not in the paper: z_k [m/s]: the stored estimate plus dt a_prev, or xi_dot on the first step."""
    return _started(sym.z_obs + sym.dt * applied_acceleration(), sym.xi_dot)


@cache
def position_estimate() -> sp.Matrix:
    """Not in the paper: p_k [m]: the stored estimate, or xi on the first step."""
    return _started(sym.p_est, sym.xi)


@cache
def velocity_rate(thrust: sp.Expr = sym.T) -> sp.Matrix:
    """Not in the paper: z_dot = a(thrust) + d_hat + l_z eps_v [m/s^2] at the measured attitude, for this step's
    ``thrust`` [N] and the previous command's side force."""
    return applied_acceleration(thrust) + sym.d_obs + observer_gains().l_z * sym.eps_v


@cache
def position_rate() -> sp.Matrix:
    """Not in the paper: p_dot = z_k + l_p eps_p [m/s]."""
    return velocity_estimate() + observer_gains().l_p * sym.eps_p


@cache
def disturbance_rate() -> sp.Matrix:
    """Not in the paper: d_hat_dot = l_d eps_v [m/s^3]."""
    return observer_gains().l_d * sym.eps_v


@cache
def side_force_estimate() -> tuple[sp.Expr, sp.Expr]:
    """Not in the paper: the side force the outer loop inverts [N] and its rate [N/s]: b and omega_o (b3_prev - b)
    with the observer on, else the previous command's b3_prev, held (rate 0)."""
    b = sp.Piecewise((sym.side_est, estimate_on()), (sym.side_force, True))
    return b, sym.observer_bandwidth * (sym.side_force - sym.side_est)


def clamped(x: sp.Matrix, limit: sp.Expr) -> sp.Matrix:
    """Not in the paper: each entry of the innovation x within +-limit (a select, no call of fmin)."""
    return sp.Matrix([sp.Piecewise((limit, e > limit), (-limit, e < -limit), (e, True)) for e in x])


@cache
def observer_update() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """Not in the paper: the states of the next step, forward Euler over dt [s]: z_next [m/s] (without its
    command's acceleration), d_next [m/s^2], and est_next laid out as ESTIMATE_FIELDS (p, eps_v, eps_p by forward
    and backward Euler, b)."""
    gains = observer_gains()
    z_k, p_k = velocity_estimate(), position_estimate()
    blend = gains.w_f * sym.dt / (1 + gains.w_f * sym.dt)
    g_p, g_v = sym.innovation_limit
    eps_v = sym.eps_v + blend * (clamped(sym.xi_dot - z_k, g_v) - sym.eps_v)
    eps_p = sym.eps_p + blend * (clamped(sym.xi - p_k, g_p) - sym.eps_p)
    side = sym.side_est + sym.dt * side_force_estimate()[1]
    est = sp.Matrix.vstack(p_k + sym.dt * position_rate(), eps_v, eps_p, sp.Matrix([side]))
    return (z_k + sym.dt * (sym.d_obs + gains.l_z * sym.eps_v), sym.d_obs + sym.dt * disturbance_rate(), est)


def check_error_dynamics() -> bool:
    """For xi_ddot = a + d with d constant, the errors (e_v = xi_dot - z, eps_v, d_tilde = d - d_hat) obey
    e_v_dot = d_tilde - l_z eps_v, eps_v_dot = w_f (e_v - eps_v), d_tilde_dot = -l_d eps_v: (s + omega_o)^3; and with
    z exact, (e_p = xi - p, eps_p) obey e_p_dot = -l_p eps_p, eps_p_dot = w_f (e_p - eps_p): s^2 + 3 omega_o s +
    3 omega_o^2, both poles at -1.5 omega_o +- 0.87 omega_o j."""
    g, s, w = observer_gains(), sp.Symbol("s"), sym.observer_bandwidth
    velocity = sp.Matrix([[0, -g.l_z, 1], [g.w_f, -g.w_f, 0], [0, -g.l_d, 0]])
    position = sp.Matrix([[0, -g.l_p], [g.w_f, -g.w_f]])
    return (sp.expand((s * sp.eye(3) - velocity).det() - (s + w) ** 3) == 0
            and sp.expand((s * sp.eye(2) - position).det() - (s**2 + 3 * w * s + 3 * w**2)) == 0)
