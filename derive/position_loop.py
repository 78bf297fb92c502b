"""Position loop: Eqs. (22)-(24) of Hao et al. (../shared/paper).

The virtual control v is the translational acceleration that thrust T along +z_B produces at the
reference attitude eta_d, Eq. (22); Eq. (24) inverts it for (T, phi_d, theta_d) given psi_d.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as s
from .dynamics import E3
from .rotations import R_inertial_body
from .trig import is_identically_zero


def R_at(angles: sp.Matrix) -> sp.Matrix:
    """R(eta) evaluated at other angles, e.g. the reference attitude eta_d."""
    return R_inertial_body().subs(dict(zip(s.eta, angles)), simultaneous=True)


@cache
def virtual_control() -> sp.Matrix:
    """Eq. (22), derived: v = (T/m) R(eta_d) e3 - g e3 [m/s^2], with T > 0 the thrust [N].

    The paper prints + g e3 (gravity along +z_I although z_I points up); see derive.errata.
    """
    return R_at(s.eta_d) * E3 * s.T / s.m - s.g * E3


@cache
def thrust_and_attitude() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eq. (24): T [N], phi_d, theta_d [rad] from v [m/s^2] and psi_d [rad].

    T = m |v + g e3|;  phi_d = asin(m/T (v_x sin psi_d - v_y cos psi_d));
    theta_d = atan2(v_x cos psi_d + v_y sin psi_d, v_z + g), which is the printed arctan
    whenever v_z + g > 0 and stays defined when it is not.
    """
    vx, vy, vz = s.v_ctrl
    T = s.m * sp.sqrt(vx**2 + vy**2 + (vz + s.g) ** 2)
    phi_d = sp.asin(s.m / T * (vx * sp.sin(s.psi_d) - vy * sp.cos(s.psi_d)))
    theta_d = sp.atan2(vx * sp.cos(s.psi_d) + vy * sp.sin(s.psi_d), vz + s.g)
    return T, phi_d, theta_d


def check_thrust_and_attitude_invert_virtual_control() -> bool:
    """Eq. (24) inverts Eq. (22): with v from (22), the arguments of sqrt, asin and atan2 reduce
    to (T/m)^2, sin(phi_d) and (cos(phi_d) sin(theta_d), cos(phi_d) cos(theta_d)) T/m, so on the
    principal branches (T > 0, |phi_d| < pi/2, |theta_d| < pi/2) (24) returns (T, phi_d, theta_d).
    """
    vx, vy, vz = virtual_control()
    angles = (s.phi_d, s.theta_d, s.psi_d)
    T_m = s.T / s.m
    checks = [
        vx**2 + vy**2 + (vz + s.g) ** 2 - T_m**2,
        (vx * sp.sin(s.psi_d) - vy * sp.cos(s.psi_d)) / T_m - sp.sin(s.phi_d),
        (vx * sp.cos(s.psi_d) + vy * sp.sin(s.psi_d)) / T_m - sp.cos(s.phi_d) * sp.sin(s.theta_d),
        (vz + s.g) / T_m - sp.cos(s.phi_d) * sp.cos(s.theta_d),
    ]
    return all(is_identically_zero(c, angles) for c in checks)
