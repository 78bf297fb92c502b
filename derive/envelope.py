"""Thrust and tilt envelope of the outer loop, beyond Hao et al.

Eq. (24) turns the demand v of Eq. (29) into (T, phi_d, theta_d) for any v with v_z + g > 0, however
large: the paper's vehicle has no thrust or tilt limit, and at v_z + g <= 0 (a descent faster than free
fall, a large step down) (24) has no solution.  The envelope projects the demand, in the frame yawed
by psi_d where (a, b, c) = (v + g e3) rotated (derive.position_loop), onto what the vehicle can do:

    c_e = clamp(c, c_lo, c_top)                    vertical first (altitude before horizontal),
    (a_e, b_e) = sigma (a, b),  sigma = min(1, c_e tan(tilt_max) / sqrt(a^2 + b^2))   then horizontal,

with c_lo = T_min / m and c_top = T_max cos(tilt_max) / m, so that the tilt never exceeds tilt_max and
the thrust m |(a_e, b_e, c_e)| <= m c_top / cos(tilt_max) = T_max at every tilt: full tilt authority
is kept at every vertical demand (the role of PX4's horizontal thrust margin).  A demand below
c_lo flies at the lowest thrust, level if nothing horizontal is asked; attitude control never stops.

The tail's side force b3 = f3 sin(delta) (along -y_B) turns the rotors' force away from z_B by gamma,
sin(gamma) = b3 / |F| (derive.position_loop inverts it, gain tail_side_force).  The envelope bounds the force's
tilt by tilt_max - gamma_b, gamma_b = asin(|b3| / (m c_e)) >= |gamma| (|F| >= m c_e), so that z_B, which lies at
gamma from the force, tilts at most tilt_max: tan(tilt_max - gamma_b) = (t - g) / (1 + t g), t = tan(tilt_max),
g = tan(gamma_b), without trigonometry.  sin(gamma) is clamped to min(1/2, sin(tilt_max)): gamma never exceeds 30
deg nor tilt_max, so the reserve never exceeds the tilt.

Every rate is sympy's chain rule of these piecewise expressions: eta_d_dot is the exact time
derivative of the commanded attitude wherever the projection is differentiable (off the switching
surfaces c = c_lo, c = c_top, |(a, b)| = c_e tan(tilt_max)).  With the envelope off (gain 0) each
piece selects its argument, so a_e = 1 a exactly and the paper's law is computed bit for bit.
"""
from __future__ import annotations

from functools import cache
from typing import NamedTuple

import sympy as sp

from . import symbols as sym
from .rotations import time_derivative

#: Stage symbols: the projected components and their rates.
PROJECTED = sp.Matrix(sp.symbols("a_e b_e c_e", real=True))
PROJECTED_DOT = sp.Matrix(sp.symbols(r"\dot{a}_e \dot{b}_e \dot{c}_e", real=True))
#: Stage symbols: the side force b3 [N] the outer loop inverts (derive.observer.side_force_estimate) and its rate.
SIDE_FORCE = sp.Matrix([sp.Symbol(r"b_{3,\gamma}", real=True), sp.Symbol(r"\dot{b}_{3,\gamma}", real=True)])
#: Stage symbol: the largest |sin(gamma)| of ``side_sine_limit``.
SIDE_LIMIT = sp.Matrix([sp.Symbol(r"s_\gamma", positive=True)])
#: Stage symbols: tan(tilt_max - gamma_b) of ``reserved_tan`` at c_e, and its rate.
BUDGET, BUDGET_DOT = sp.Matrix([sp.Symbol(r"t_e", real=True)]), sp.Matrix([sp.Symbol(r"\dot{t}_e", real=True)])


def _on() -> sp.Basic:
    return sym.envelope_on > sp.Rational(1, 2)


def limits() -> sp.Matrix:
    """Not in the paper: (c_lo [m/s^2], c_top [m/s^2], tan(tilt_max)): c_lo = T_min / m, c_top = T_max cos(tilt_max) / m
    with (T_min, T_max) = thrust_range 3 f_max [N]; tri_controller_init computes them once."""
    T_min, T_max = (3 * sym.f_max * x for x in sym.thrust_range)
    return sp.Matrix([T_min / sym.m, T_max * sp.cos(sym.tilt_max) / sym.m, sp.tan(sym.tilt_max)])


def vertical(c: sp.Expr) -> sp.Expr:
    """Not in the paper: c_e = clamp(c, c_lo, c_top) [m/s^2] when the envelope is on, else c."""
    c_lo, c_top, _ = sym.envelope_limits
    return sp.Piecewise((c_lo, sp.And(_on(), c < c_lo)), (c_top, sp.And(_on(), c > c_top)), (c, True))


def side_sine_limit() -> sp.Expr:
    """Not in the paper: the largest |sin(gamma)| of the side-force angle, min(1/2, sin(tilt_max)) [-], with
    sin(tilt_max) = t / sqrt(1 + t^2) of t = tan(tilt_max)."""
    t = sym.envelope_limits[2]
    sine = t / sp.sqrt(1 + t**2)
    return sp.Piecewise((sp.Rational(1, 2), sine > sp.Rational(1, 2)), (sine, True))  # a select, not a call of fmin


def side_force_sine(force: sp.Expr) -> sp.Expr:
    """Not in the paper: sin(gamma) = e_side b3 / |F| [-] of the side force b3 [N] the outer loop inverts (the stage
    SIDE_FORCE) and the force magnitude |F| [N] the rotors must give, clamped to +-side_sine_limit() (the stage
    SIDE_LIMIT)."""
    q, limit = sym.side_force_on * SIDE_FORCE[0] / force, SIDE_LIMIT[0]
    return sp.Piecewise((limit, q > limit), (-limit, q < -limit), (q, True))


def reserved_tan(c_e: sp.Expr) -> sp.Expr:
    """Not in the paper: tan(tilt_max - gamma_b) [-], the force's largest tilt that leaves room for the side-force
    angle gamma_b = asin(min(e_side |b3| / (m c_e), side_sine_limit())) at the vertical acceleration c_e [m/s^2];
    tan(tilt_max) itself when the side force is 0 or not modelled."""
    t, limit = sym.envelope_limits[2], SIDE_LIMIT[0]
    q = sym.side_force_on * sp.Abs(SIDE_FORCE[0]) / (sym.m * c_e)
    g_b = sp.Piecewise((limit / sp.sqrt(1 - limit**2), q > limit), (q / sp.sqrt(1 - q**2), True))
    return (t - g_b) / (1 + t * g_b)


def horizontal_scale(a: sp.Expr, b: sp.Expr, c_e: sp.Expr, budget: sp.Expr) -> sp.Expr:
    """Not in the paper: sigma = c_e tan(tilt_max - gamma_b) / |(a, b)| where that is below 1 (envelope on), else 1
    [-], with ``budget`` = tan(tilt_max - gamma_b) (``reserved_tan``)."""
    allowed, n = c_e * budget, sp.sqrt(a**2 + b**2)
    # n > 0: the budget is >= 0 but for rounding, and -1e-17 / 0 would scale a zero demand by -Inf
    return sp.Piecewise((allowed / n, sp.And(_on(), n > allowed, n > 0)), (1, True))


class Projection(NamedTuple):
    """The stages of the projection as (symbols, expressions), in evaluation order; each stage's symbols are
    variables of the later ones, so CSE keeps them.  The values come before the rates: the thrust
    needs the values, and the rates need the acceleration estimate, which needs the thrust."""

    side_limit: tuple[sp.Matrix, sp.Matrix]  # the largest |sin(gamma)|
    vertical: tuple[sp.Matrix, sp.Matrix]  # c_e
    budget: tuple[sp.Matrix, sp.Matrix]  # tan(tilt_max - gamma_b)
    horizontal: tuple[sp.Matrix, sp.Matrix]  # a_e, b_e
    vertical_rate: tuple[sp.Matrix, sp.Matrix]  # c_e_dot
    budget_rate: tuple[sp.Matrix, sp.Matrix]  # its rate
    horizontal_rate: tuple[sp.Matrix, sp.Matrix]  # a_e_dot, b_e_dot


@cache
def projection(a, b, c, a_dot, b_dot, c_dot) -> Projection:
    """Not in the paper: the envelope applied to the components (a, b, c) [m/s^2] with rates
    (a_dot, b_dot, c_dot) [m/s^3]."""
    a_e, b_e, c_e = PROJECTED
    c_proj, budget = vertical(c), reserved_tan(c_e)
    sigma = horizontal_scale(a, b, c_e, BUDGET[0])
    variables, rates = (a, b, c_e, BUDGET[0]), (a_dot, b_dot, PROJECTED_DOT[2], BUDGET_DOT[0])
    return Projection((SIDE_LIMIT, sp.Matrix([side_sine_limit()])), (PROJECTED[2:3, 0], sp.Matrix([c_proj])),
                      (BUDGET, sp.Matrix([budget])),
                      (PROJECTED[0:2, 0], sp.Matrix([sigma * a, sigma * b])),
                      (PROJECTED_DOT[2:3, 0], sp.Matrix([time_derivative(c_proj, (c,), (c_dot,))])),
                      (BUDGET_DOT, sp.Matrix([time_derivative(budget, (c_e, SIDE_FORCE[0]),
                                                              (PROJECTED_DOT[2], SIDE_FORCE[1]))])),
                      (PROJECTED_DOT[0:2, 0], sp.Matrix([time_derivative(sigma * a, variables, rates),
                                                          time_derivative(sigma * b, variables, rates)])))
