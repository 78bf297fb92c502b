"""Disturbance observer: the unmodelled translational acceleration, beyond Hao et al.

Eq. (1) with a force disturbance or a wrong mass reads xi_ddot = a(T, eta) + d, where a is the model
acceleration (1/m) R(eta) (0, -b_3, T) - g e3 of the command and d what the model misses (wind
force / m, thrust scaled by a mass error, ...).  Without d the outer loop (29) settles with a
position offset K_p^-1 d, and the acceleration estimate of d(24)/dt is biased by d, which RISE
turns into a steady attitude error (e = bias / alpha).  The observer

    z_dot = a + d_hat + l1 (xi_dot - z),    d_hat_dot = l2 (xi_dot - z),    l1 = 2 omega_o, l2 = omega_o^2,

has error dynamics s^2 + l1 s + l2 = (s + omega_o)^2 for constant d.  It integrates the model
mismatch of the command actually flown, not the tracking error, so it does not wind up when the
envelope or the motors saturate: unlike integral action on e_xi it needs no anti-windup logic.
(29) subtracts d_hat, the acceleration estimate adds it, and d(29)/dt gets d_hat_dot = l2 eps,
which is measured: eta_d_dot stays the exact derivative of the commanded attitude under the
observer's dynamics.

Discretised by forward Euler.  The command flown over [t_k, t_k+1] is known only after the
allocation, so the velocity estimate is stored without it (z_next) and the next step adds
dt a(T_prev, b3_prev) at its measured attitude; the first step starts at z = xi_dot.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as sym
from .dynamics import E3
from .rotations import R_inertial_body


def observer_gains() -> tuple[sp.Expr, sp.Expr]:
    """Not in the paper: (l1 [1/s], l2 [1/s^2]) = (2 omega_o, omega_o^2): both poles of the error at
    -omega_o [rad/s]."""
    return 2 * sym.observer_bandwidth, sym.observer_bandwidth**2


@cache
def applied_acceleration() -> sp.Matrix:
    """Eq. (1) of the previous command: (1/m) R(eta) (0, -b3_prev, T_prev) - g e3 [m/s^2] at the measured
    attitude eta, T_prev [N] its collective thrust and b3_prev [N] its tail side force."""
    return R_inertial_body() * sp.Matrix([0, -sym.side_force, sym.thrust_prev]) / sym.m - sym.g * E3


@cache
def velocity_estimate() -> sp.Matrix:
    """Not in the paper: z_k [m/s]: the stored estimate plus dt a_prev, or xi_dot on the first step
    (observer_start = 1).  (1 - observer_start) x + observer_start y is x or y exactly for observer_start in {0, 1}."""
    predicted = sym.z_obs + sym.dt * applied_acceleration()
    return (1 - sym.observer_start) * predicted + sym.observer_start * sym.xi_dot


@cache
def innovation() -> sp.Matrix:
    """Not in the paper: eps = xi_dot - z_k [m/s]: what the measured velocity adds to the model's."""
    return sym.xi_dot - velocity_estimate()


@cache
def disturbance_rate() -> sp.Matrix:
    """Not in the paper: d_hat_dot = l2 eps [m/s^3]."""
    _, l2 = observer_gains()
    return l2 * innovation()


@cache
def observer_update() -> tuple[sp.Matrix, sp.Matrix]:
    """Not in the paper: Forward Euler over dt [s]: (z_next [m/s], the stored estimate of the next step without its
    command's acceleration, and d_next = d_hat + dt l2 eps [m/s^2])."""
    l1, _ = observer_gains()
    eps = innovation()
    return velocity_estimate() + sym.dt * (sym.d_obs + l1 * eps), sym.d_obs + sym.dt * disturbance_rate()


def check_error_dynamics_are_a_double_pole() -> bool:
    """For xi_ddot = a + d with d constant, (eps, d_tilde = d - d_hat) obey eps_dot = d_tilde - l1 eps,
    d_tilde_dot = -l2 eps: characteristic polynomial (s + omega_o)^2."""
    l1, l2 = observer_gains()
    A = sp.Matrix([[-l1, 1], [-l2, 0]])
    s = sp.Symbol("s")
    return sp.expand((s * sp.eye(2) - A).det() - (s + sym.observer_bandwidth) ** 2) == 0
