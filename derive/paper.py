"""The paper's equations exactly as printed, transcribed for comparison only.

Nothing in the toolchain is derived from this module: ``derive.errata`` compares each printed
form with the derivation and reports where they differ.  Symbols follow the paper: F is its
"total thrust", which Eq. (3) defines as F = -f1 - f2 - f3 cos(delta) = -T.
"""
from __future__ import annotations

import sympy as sp

from . import symbols as sym
from .rotations import R_inertial_body, skew

E3 = sp.Matrix([0, 0, 1])
c, sn = sp.cos, sp.sin
phi, theta, psi = sym.eta
f1, f2, f3 = sym.f_rotor
k3 = sp.Symbol("k_3", positive=True)  # Eq. (7) prints k_3 although Assumption 2 sets k_i = k


def eq3() -> sp.Matrix:
    """Eq. (3) as printed, with Assumptions 1-2 (l1 = l2 = l) and Eq. (6) (mu_i = k f_i):
    [F, tau_phi, tau_theta, tau_psi]."""
    mu1, mu2, mu3 = (sym.k * f for f in sym.f_rotor)
    return sp.Matrix([
        -f1 - f2 - f3 * c(sym.delta),
        f1 * sym.l * c(sym.alpha) - f2 * sym.l * c(sym.alpha),
        -(f1 * sym.l + f2 * sym.l) * sn(sym.alpha) + f3 * c(sym.delta) * sym.l3 - mu3 * sn(sym.delta),
        -mu1 - mu2 + mu3 * c(sym.delta) + f3 * sn(sym.delta) * sym.l3,
    ])


def eq7() -> sp.Matrix:
    """Eq. (7) as printed, k_3 included."""
    return sp.Matrix([
        -f1 - f2 - f3 * c(sym.delta),
        (f1 - f2) * sym.l * c(sym.alpha),
        -(f1 + f2) * sym.l * sn(sym.alpha) + f3 * c(sym.delta) * sym.l3,
        -sym.k * (f1 + f2) + k3 * f3 * c(sym.delta),
    ])


def eq1_translational_acceleration() -> sp.Matrix:
    """Eq. (1), second line, solved for xi_ddot: (-F R e3 + m g e3) / m, with F from Eq. (3)."""
    F = eq3()[0]
    return (-F * R_inertial_body() * E3 + sym.m * sym.g * E3) / sym.m


def eq2(a: sp.Matrix) -> sp.Matrix:
    """Eq. (2) as printed."""
    return sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def eq9() -> sp.Matrix:
    """Eq. (9), Phi(eta), as printed."""
    return sp.Matrix([[1, sn(phi) * sp.tan(theta), c(phi) * sp.tan(theta)],
                      [0, c(phi), -sn(phi)],
                      [0, sn(phi) * sp.sec(theta), c(phi) * sp.sec(theta)]])


def eq10() -> sp.Matrix:
    """Eq. (10), Psi(eta), as printed (row 3 lacks a separator in print: -sin(phi), cos(theta)cos(phi))."""
    return sp.Matrix([[1, 0, -sn(theta)],
                      [0, c(phi), c(theta) * sn(phi)],
                      [0, -sn(phi), c(theta) * c(phi)]])


def eq12(P: sp.Matrix) -> sp.Matrix:
    """Eq. (12) as printed: M = Psi^T J Psi."""
    return P.T * sym.J * P


def eq13(P: sp.Matrix, P_dot: sp.Matrix) -> sp.Matrix:
    """Eq. (13) as printed: C = Psi J Psi_dot + Psi S(Psi eta_dot) J Psi (no transposes)."""
    return P * sym.J * P_dot + P * skew(P * sym.eta_dot) * sym.J * P


def eq15_torque(P: sp.Matrix, Phi: sp.Matrix, C: sp.Matrix, u: sp.Matrix) -> sp.Matrix:
    """Eq. (15), first line, as printed: tau = J Psi u + Phi^T C eta_dot."""
    return sym.J * P * u + Phi.T * C * sym.eta_dot


def eq22(F: sp.Expr) -> sp.Matrix:
    """Eq. (22) as printed: v = -(1/m) F R(eta_d) e3 + g e3."""
    R_d = R_inertial_body().subs(dict(zip(sym.eta, sym.eta_d, strict=True)), simultaneous=True)
    return -F / sym.m * R_d * E3 + sym.g * E3


def eq23(F: sp.Expr) -> sp.Matrix:
    """Eq. (23) as printed, componentwise."""
    pd, td, yd = sym.eta_d
    return sp.Matrix([
        -F / sym.m * (c(pd) * sn(td) * c(yd) + sn(pd) * sn(yd)),
        -F / sym.m * (c(pd) * sn(td) * sn(yd) - sn(pd) * c(yd)),
        -F / sym.m * c(td) * c(pd) + sym.g,
    ])


def eq24() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eq. (24) as printed (v1, v2, v3 read as v_x, v_y, v_z): F, phi_d, theta_d."""
    vx, vy, vz = sym.v_ctrl
    F = sym.m * sp.sqrt(vx**2 + vy**2 + (sym.g + vz) ** 2)
    return (F, sp.asin(sym.m / F * (vx * sn(sym.psi_d) - vy * c(sym.psi_d))),
            sp.atan(1 / (vz + sym.g) * (vx * c(sym.psi_d) + vy * sn(sym.psi_d))))


def eq26(F: sp.Expr) -> sp.Matrix:
    """Eq. (26) as printed: delta(eta_d, e_eta) = -(1/m) F R e3 + g e3 - v."""
    return -F / sym.m * R_inertial_body() * E3 + sym.g * E3 - sym.v_ctrl


def roll_channel_terms(t, e, s_, phi_d, u, T_d, a, b) -> dict[str, sp.Expr]:
    """Eqs. (34)-(38) as printed for the roll channel, for signals of time t: e = e_phi,
    s_ = s_phi, phi_d, u = u_phi, T_d = T_dphi; a = alpha_phi, b = beta_phi."""
    N = -phi_d.diff(t, 2) + T_d.diff(t) + a * e.diff(t, 2) + b * s_.diff(t) + s_  # (35)
    N_d = -phi_d.diff(t, 2) + T_d.diff(t)  # (36)
    return {
        "34": u.diff(t) + T_d.diff(t) - phi_d.diff(t, 3) + a * e.diff(t, 2) + b * s_.diff(t),
        "35": N, "36": N_d,
        "37": a * e.diff(t, 2) + b * s_.diff(t) + s_,
    }
