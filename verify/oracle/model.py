"""Python reference of the model layer in plain numpy, independent of the sympy/CasADi path.

The formulas are written again by hand and, where possible, computed another way than derive/
does: Psi from composing the three elementary angular velocities (derive/ uses R^T dR/dt),
Psi_dot column by column from dRx/dphi = Rx S(e1), the inverse allocation by solving the 4x4
linear system numerically (derive/ has a closed form), Phi by a linear solve.
Parameters are the flat vector of airframes.tricopter.tables.PARAM_FIELDS, read by name (``param``).
"""
from __future__ import annotations

import numpy as np

from tririse.airframes.tricopter.tables import PARAM_FIELDS
from tririse.core.layout import STATE, layout_slices

E1, E2, E3 = np.eye(3)
SPIN = np.array([1.0, 1.0, -1.0])  # propeller spin along each thrust axis (+1: anticlockwise from above)


_PARAM = layout_slices(PARAM_FIELDS)


def param(p, name: str):
    """The field ``name`` of the flat parameter vector: a float, or an array for J."""
    value = np.asarray(p, float)[_PARAM[name]]
    return value if value.size > 1 else float(value[0])


def unpack(p):
    """m [kg], g [m/s^2], J = diag(Jxx, Jyy, Jzz) [kg m^2], l [m], l3 [m], alpha [rad], k [m]."""
    return (param(p, "m"), param(p, "g"), np.diag(param(p, "J")), param(p, "l"), param(p, "l3"), param(p, "alpha"),
            param(p, "k"))


def limits(p):
    """f_min [N], f_max [N], delta_max [rad], delta_rate_max [rad/s]."""
    return tuple(param(p, n) for n in ("f_min", "f_max", "delta_max", "delta_rate_max"))


def skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation(eta):
    phi, theta, psi = eta
    return rot_z(psi) @ rot_y(theta) @ rot_x(phi)


def psi_matrix(eta):
    """Omega = phi_dot e1 + theta_dot Rx^T e2 + psi_dot Rx^T Ry^T e3."""
    phi, theta, _ = eta
    Rxt, Ryt = rot_x(phi).T, rot_y(theta).T
    return np.column_stack([E1, Rxt @ E2, Rxt @ Ryt @ E3])


def psi_dot_matrix(eta, eta_dot):
    phi, theta, _ = eta
    phi_dot, theta_dot, _ = eta_dot
    Rxt, Ryt = rot_x(phi).T, rot_y(theta).T
    dRxt = -skew(E1) @ Rxt  # d(Rx^T)/dphi, since dRx/dphi = Rx S(e1)
    dRyt = -skew(E2) @ Ryt
    col2 = phi_dot * dRxt @ E2
    col3 = phi_dot * dRxt @ Ryt @ E3 + theta_dot * Rxt @ dRyt @ E3
    return np.column_stack([np.zeros(3), col2, col3])


def mass_matrix(p, eta):
    _, _, J, *_ = unpack(p)
    P = psi_matrix(eta)
    return P.T @ J @ P


def coriolis(p, eta, eta_dot):
    _, _, J, *_ = unpack(p)
    P, Pd = psi_matrix(eta), psi_dot_matrix(eta, eta_dot)
    return P.T @ J @ Pd + P.T @ skew(P @ eta_dot) @ J @ P


def rotor_geometry(p, delta):
    """Positions and thrust axes of the three rotors in {B}."""
    _, _, _, l, l3, alpha, _ = unpack(p)
    r = np.array([[l * np.sin(alpha), l * np.cos(alpha), 0.0],
                  [l * np.sin(alpha), -l * np.cos(alpha), 0.0],
                  [-l3, 0.0, 0.0]])
    n = np.array([E3, E3, rot_x(delta) @ E3])
    return r, n


def force_torque(p, f, delta):
    k = param(p, "k")
    r, n = rotor_geometry(p, delta)
    forces = f[:, None] * n
    torque = np.cross(r, forces).sum(axis=0) - k * (SPIN[:, None] * forces).sum(axis=0)
    return forces.sum(axis=0), torque


def wrench(p, f, delta):
    force, torque = force_torque(p, np.asarray(f, float), delta)
    return np.array([force[2], *torque])


def allocation_matrix(p):
    """A with w = (T, tau) = A (f1, f2, f3 cos delta, f3 sin delta), from the geometry: columns are
    the wrenches of a unit thrust of rotor 1 and 2 along e3, and of the tail force (0, 0, 1) and (0, -1, 0)."""
    k = param(p, "k")
    r, _ = rotor_geometry(p, 0.0)
    cols = []
    for idx, vec, spin in ((0, E3, SPIN[0]), (1, E3, SPIN[1]), (2, E3, SPIN[2]), (2, -E2, SPIN[2])):
        torque = np.cross(r[idx], vec) - k * spin * vec
        cols.append([vec[2], *torque])
    return np.array(cols).T


def allocation_solve(p, w):
    """(f1, f2, f3 cos delta, f3 sin delta) from w = (T, tau), by a numerical solve of ``allocation_matrix``."""
    return np.linalg.solve(allocation_matrix(p), np.asarray(w, float))


def wrench_inverse(p, w):
    """The exact inverse: f3 = |(a, b)|, delta = atan2(b, a)."""
    f1, f2, a, b = allocation_solve(p, w)
    return np.array([f1, f2, np.hypot(a, b)]), np.arctan2(b, a)


def rigid_body(p, x, force, torque):
    """x_dot under a body force [N] and torque [N m] in {B}."""
    m, g, J, *_ = unpack(p)
    x = np.asarray(x, float)
    xi_dot, eta, omega = x[STATE["xi_dot"]], x[STATE["eta"]], x[STATE["omega_body"]]
    xi_ddot = rotation(eta) @ np.asarray(force, float) / m - g * E3
    eta_dot = np.linalg.solve(psi_matrix(eta), omega)
    omega_dot = np.linalg.solve(J, -np.cross(omega, J @ omega) + np.asarray(torque, float))
    return np.concatenate([xi_dot, xi_ddot, eta_dot, omega_dot])


def dynamics(p, x, f, delta, tau_d):
    force, torque = force_torque(p, np.asarray(f, float), delta)
    return rigid_body(p, x, force, torque + np.asarray(tau_d, float))
