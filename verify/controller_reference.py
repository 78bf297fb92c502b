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

from tririse.derive.symbols import GAIN_FIELDS, REFERENCE_FIELDS, STATE, layout_slices

from . import reference as ref

RISE, PD = 0, 1  # enum tri_law
_GAIN = layout_slices(GAIN_FIELDS)
_REF = layout_slices(REFERENCE_FIELDS)


def split_gains(gains) -> dict[str, np.ndarray]:
    gains = np.asarray(gains, float)
    out = {name: gains[sl] for name, sl in _GAIN.items()}
    out["K_xi"] = out["K_xi"].reshape(3, 6)
    return out


def position_loop(p, gains, y, r, side_force):
    """Eqs. (29), (24) and the hand-differentiated (24): T [N], eta_d [rad], eta_d_dot [rad/s];
    side_force [N] is f3 sin(delta) of the previous command."""
    m, g = p[0], p[1]
    K = split_gains(gains)["K_xi"]
    y, r = np.asarray(y, float), np.asarray(r, float)
    xi, xi_dot, eta = y[STATE["xi"]], y[STATE["xi_dot"]], y[STATE["eta"]]
    xi_d, xi_d_dot = r[_REF["xi_d"]], r[_REF["xi_d_dot"]]
    xi_d_ddot, xi_d_dddot = r[_REF["xi_d_ddot"]], r[_REF["xi_d_dddot"]]
    psi_d, psi_d_dot = r[_REF["psi_d"]][0], r[_REF["psi_d_dot"]][0]
    v = -K @ np.concatenate([xi - xi_d, xi_dot - xi_d_dot]) + xi_d_ddot
    sp_, cp_ = math.sin(psi_d), math.cos(psi_d)
    a = v[0] * sp_ - v[1] * cp_
    b = v[0] * cp_ + v[1] * sp_
    c = v[2] + g
    T = m * float(np.linalg.norm(v + g * ref.E3))
    rho = math.hypot(b, c)
    phi_d, theta_d = math.atan(a / rho), math.atan(b / c)  # principal branches, for c = v_z + g > 0
    accel = ref.rotation(eta) @ np.array([0.0, -side_force, T]) / m - g * ref.E3
    v_dot = -K @ np.concatenate([xi_dot - xi_d_dot, accel - xi_d_ddot]) + xi_d_dddot
    a_dot = v_dot[0] * sp_ - v_dot[1] * cp_ + psi_d_dot * b
    b_dot = v_dot[0] * cp_ + v_dot[1] * sp_ - psi_d_dot * a
    c_dot = v_dot[2]
    rho_dot = (b * b_dot + c * c_dot) / rho
    phi_d_dot = (rho * a_dot - a * rho_dot) / (a * a + rho * rho)
    theta_d_dot = (c * b_dot - b * c_dot) / (b * b + c * c)
    return T, np.array([phi_d, theta_d, psi_d]), np.array([phi_d_dot, theta_d_dot, psi_d_dot])


def attitude_error(gains, y, eta_d, eta_d_dot):
    """Eqs. (18), (30): e [rad] (yaw wrapped to [-pi, pi]) and s [rad/s]."""
    eta, omega = np.asarray(y, float)[STATE["eta"]], np.asarray(y, float)[STATE["omega_body"]]
    e = eta - eta_d
    e[2] = math.remainder(e[2], 2 * math.pi)
    eta_dot = np.linalg.solve(ref.psi_matrix(eta), omega)
    return e, eta_dot - eta_d_dot + split_gains(gains)["alpha"] * e


def attitude_loop(p, gains, y, s, s0, nu, T):
    """Eqs. (39), (15), (3) inverted: u, tau, f, delta, nu_dot, and the tail's lateral thrust b3."""
    G = split_gains(gains)
    eta, omega = np.asarray(y, float)[STATE["eta"]], np.asarray(y, float)[STATE["omega_body"]]
    gain = G["k_s"] + 1.0
    u = -gain * (s - s0) - nu
    nu_dot = gain * G["beta"] * s + G["h"] * np.sign(s)
    P = ref.psi_matrix(eta)
    eta_dot = np.linalg.solve(P, omega)
    tau = np.linalg.solve(P.T, ref.mass_matrix(p, eta) @ u + ref.coriolis(p, eta, eta_dot) @ eta_dot)
    f1, f2, a3, b3 = ref.allocation_solve(p, np.array([T, *tau]))
    # delta on the branch the controller uses, a3 = f3 cos(delta) > 0 (the tail rotor pushes up)
    return u, tau, np.array([f1, f2, math.hypot(a3, b3)]), math.atan(b3 / a3), nu_dot, b3


@dataclass
class Controller:
    """tri_controller: parameters, gains, law, and the RISE state s0, nu."""

    p: np.ndarray
    gains: np.ndarray
    law: int = RISE
    started: bool = False
    s0: np.ndarray = field(default_factory=lambda: np.zeros(3))
    nu: np.ndarray = field(default_factory=lambda: np.zeros(3))
    side_force: float = 0.0

    def step(self, y, r, dt: float) -> dict[str, np.ndarray | float]:
        """tri_controller_step: the command fields (derive.symbols.COMMAND_FIELDS) by name."""
        T, eta_d, eta_d_dot = position_loop(self.p, self.gains, y, r, self.side_force)
        e, s = attitude_error(self.gains, y, eta_d, eta_d_dot)
        if not self.started:
            if self.law == RISE:
                self.s0 = s.copy()
            self.started = True
        u, tau, f, delta, nu_dot, b3 = attitude_loop(self.p, self.gains, y, s, self.s0, self.nu, T)
        if self.law == RISE:
            self.nu = self.nu + dt * nu_dot
        self.side_force = float(b3)  # f3 sin(delta) of the command while a3 = f3 cos(delta) > 0
        return {"f": f, "delta": delta, "T": T, "tau": tau, "eta_d": eta_d, "eta_d_dot": eta_d_dot,
                "e": e, "s": s, "u": u}
