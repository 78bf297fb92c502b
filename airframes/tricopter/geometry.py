"""Eq. (3), its geometry: where the tricopter's rotors sit, which way each spins, and which one the servo
tilts, as expressions of the parameter fields (core.expr, no sympy).  derive.allocation builds the wrench
of Eq. (3) from these facts (docs/conventions.md); the numpy oracle writes them again on its own.

Front motors 1 (left) and 2 (right) sit at distance l from the centre of mass; the angle between the line
motor1-motor2 (parallel to y_B) and the line motor1-origin is alpha, so r_1,2 = (l sin(alpha),
+-l cos(alpha), 0).  The tail motor 3 sits at r_3 = (-l3, 0, 0) on a servo that tilts its thrust axis about
x_B by delta: n_3 = Rx(delta) e_3 = (0, -sin(delta), cos(delta)); the others thrust along e_3.  Every rotor's
reaction torque on the body is mu_i = k f_i along -sigma_i n_i, where sigma_i = +1 when the propeller spins
about +n_i (anticlockwise seen from above).  Eq. (3) holds for sigma = (+1, +1, -1).
"""
from __future__ import annotations

from dataclasses import dataclass

from tririse.core.expr import Expr, Fields, cos, sin

from .tables import PARAM_FIELDS


@dataclass(frozen=True)
class Rotor:
    """One rotor: its position r_i [m] in {B}, its spin sigma_i, and the body axis (0 = x_B) about which the
    servo turns its thrust axis away from e_3 by delta, or None for a fixed rotor."""

    name: str
    position: tuple[Expr | float, Expr | float, Expr | float]
    spin: int
    servo_axis: int | None = None


_p = Fields(PARAM_FIELDS)
#: The rotors in the order of the thrusts f_1, f_2, f_3.
ROTORS: tuple[Rotor, ...] = (
    Rotor("front left", (_p.l * sin(_p.alpha), _p.l * cos(_p.alpha), 0.0), spin=1),
    Rotor("front right", (_p.l * sin(_p.alpha), -1.0 * _p.l * cos(_p.alpha), 0.0), spin=1),
    Rotor("tail", (-1.0 * _p.l3, 0.0, 0.0), spin=-1, servo_axis=0),
)
