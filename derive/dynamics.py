"""Rigid-body dynamics: Eqs. (1) and (11)-(14) of Hao et al., and the full
6-DOF plant.

M(eta) and C(eta, eta_dot) come from substituting Omega = Psi(eta) eta_dot, Eq. (8), into the
Euler equation, Eq. (1); ``euler_lagrange_terms`` derives them again, independently, from the
kinetic energy 1/2 Omega^T J Omega, and the checks below compare the two.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as sym
from .allocation import force_torque_body
from .rotations import Phi, Psi, Psi_dot, R_inertial_body, skew, time_derivative
from .trig import matrix_is_identically_zero

E3 = sp.Matrix([0, 0, 1])


@cache
def mass_matrix() -> sp.Matrix:
    """Eq. (12): M(eta) = Psi^T J Psi [kg m^2], the coefficient of eta_ddot in Eq. (11)."""
    return euler_equation_in_eta().jacobian(sym.eta_ddot).applyfunc(sp.expand)


@cache
def coriolis_matrix() -> sp.Matrix:
    """Eq. (13), derived: C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi [kg m^2/s].

    The paper prints Psi where Psi^T belongs (see derive.errata).
    """
    P = Psi()
    return (P.T * sym.J * Psi_dot() + P.T * skew(P * sym.eta_dot) * sym.J * P).applyfunc(sp.expand)


@cache
def euler_equation_in_eta() -> sp.Matrix:
    """Eqs. (1), (8): Psi^T (J Omega_dot + Omega x J Omega) with Omega = Psi eta_dot, Eq. (8) into Eq. (1).

    It equals Psi^T (tau + tau_d), the right-hand side of Eq. (11).
    """
    P = Psi()
    omega = P * sym.eta_dot
    omega_dot = Psi_dot() * sym.eta_dot + P * sym.eta_ddot
    return (P.T * (sym.J * omega_dot + omega.cross(sym.J * omega))).applyfunc(sp.expand)


@cache
def euler_lagrange_terms() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq. (11), derived independently: from the kinetic energy K = 1/2 Omega^T J Omega.

    Returns (M_EL, c_EL) with d/dt dK/d(eta_dot) - dK/d(eta) = M_EL eta_ddot + c_EL; the
    generalised force of a body torque tau is Psi^T tau (virtual work tau . Psi d(eta)).
    """
    omega = Psi() * sym.eta_dot
    K = (omega.T * sym.J * omega)[0] / 2
    p = sp.Matrix([sp.diff(K, qd) for qd in sym.eta_dot])
    M_el = p.jacobian(sym.eta_dot)
    c_el = p.jacobian(sym.eta) * sym.eta_dot - sp.Matrix([sp.diff(K, q) for q in sym.eta])
    return M_el.applyfunc(sp.expand), c_el.applyfunc(sp.expand)


def check_newton_euler_form() -> bool:
    """M eta_ddot + C eta_dot reproduces Psi^T (J Omega_dot + Omega x J Omega) exactly."""
    residual = mass_matrix() * sym.eta_ddot + coriolis_matrix() * sym.eta_dot - euler_equation_in_eta()
    return matrix_is_identically_zero(residual, sym.eta)


def check_euler_lagrange() -> bool:
    """M = M_EL and C eta_dot = c_EL: both derivations agree."""
    M_el, c_el = euler_lagrange_terms()
    return (matrix_is_identically_zero(mass_matrix() - M_el, sym.eta)
            and matrix_is_identically_zero(coriolis_matrix() * sym.eta_dot - c_el, sym.eta))


def check_passivity() -> bool:
    """eta_dot^T (M_dot - 2 C) eta_dot = 0 (the quadratic form, not the matrix, is skew)."""
    M_dot = time_derivative(mass_matrix(), sym.eta, sym.eta_dot)
    form = (sym.eta_dot.T * (M_dot - 2 * coriolis_matrix()) * sym.eta_dot)[0]
    return matrix_is_identically_zero(sp.Matrix([form]), sym.eta)


def rigid_body(force_body: sp.Matrix, torque_body: sp.Matrix) -> sp.Matrix:
    """Eqs. (1), (8): x_dot of the rigid body under a body force F_B [N] and torque tau_B [N m]:
    m xi_ddot = R F_B - m g e3, J Omega_dot = -Omega x J Omega + tau_B, eta_dot = Phi(eta) Omega.
    Units: [m/s, m/s^2, rad/s, rad/s^2]."""
    omega = sym.omega_body
    xi_ddot = R_inertial_body() * force_body / sym.m - sym.g * E3
    eta_dot = Phi() * omega
    omega_dot = sym.J.inv() * (-omega.cross(sym.J * omega) + torque_body)
    return sp.Matrix.vstack(sym.xi_dot, xi_ddot, eta_dot, omega_dot)


@cache
def plant() -> sp.Matrix:
    """Eqs. (1), (3), (8): the full 6-DOF plant x_dot = f(x, f, delta, tau_d), x = [xi, xi_dot, eta, Omega]: the rigid
    body under the rotor force vector F_B (including the tail's side force -f_3 sin(delta) y_B)
    and the rotor torque plus the disturbance tau_d."""
    force_body, torque_body = force_torque_body()
    return rigid_body(force_body, torque_body + sym.tau_d)
