"""Attitude loop: Eqs. (15), (18) and (30)-(39) of Hao et al. (../shared/paper).

The RISE law (39) prescribes u_dot, which contains r = s_dot + beta s and so the unmeasured
angular acceleration.  Integrating (39) from 0 to t removes it:

    u(t) = -(k_s + 1) (s(t) - s(0)) - nu(t),   nu_dot = (k_s + 1) beta s + h sign(s),  nu(0) = 0,

which needs only s = e_dot + alpha e, i.e. attitude and body rate.  The controller keeps nu as
an explicit integrator state (forward Euler: nu_{k+1} = nu_k + dt nu_dot_k, so u_k depends on
samples before k only through nu_k) and u(0) = 0 makes the start bumpless.  Products are
elementwise: alpha, beta, k_s and h are diagonal (one gain per Euler angle).

The PD baseline the README compares against is the same law with its integral removed,
u = -(k_s + 1) s = -(k_s + 1)(e_dot + alpha e): s0 = 0 and nu = 0 held.

The torque map is (15) written through Omega: tau = J (Psi u + Psi_dot eta_dot) + Omega x J Omega,
which equals the printed J Psi u + Phi^T C eta_dot (``check_torque_map_equals_eq15``) and costs a
third of it.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as s
from .dynamics import coriolis_matrix
from .rotations import Phi, Psi, Psi_dot
from .trig import matrix_is_identically_zero


def _elementwise(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    return a.multiply_elementwise(b)


@cache
def measured_euler_rates() -> sp.Matrix:
    """Eq. (8): eta_dot = Phi(eta) Omega [rad/s] from the measured body rate Omega [rad/s]."""
    return Phi() * s.omega_body


@cache
def attitude_error() -> sp.Matrix:
    """Eq. (18): e_eta = eta - eta_d [rad], with the yaw error wrapped to (-pi, pi] so that a yaw
    estimate reported in (-pi, pi] does not jump by 2 pi across the branch cut."""
    e_yaw = s.psi - s.psi_d
    return sp.Matrix([s.phi - s.phi_d, s.theta - s.theta_d, sp.atan2(sp.sin(e_yaw), sp.cos(e_yaw))])


@cache
def filtered_error() -> sp.Matrix:
    """Eq. (30): s_eta = e_eta_dot + alpha_eta e_eta [rad/s], e_eta_dot = Phi(eta) Omega - eta_d_dot."""
    return measured_euler_rates() - s.eta_d_dot + _elementwise(s.alpha_eta, attitude_error())


@cache
def rise_law() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq. (39), integrated: u = -(k_s + 1)(s - s0) - nu [rad/s^2] and nu_dot = (k_s + 1) beta s +
    h sign(s) [rad/s^3], with s0 = s(0) [rad/s] and nu the integrator state [rad/s^2]."""
    gain = s.k_s + sp.ones(3, 1)
    u = -_elementwise(gain, s.s_eta - s.s_eta0) - s.nu
    nu_dot = (_elementwise(_elementwise(gain, s.beta_eta), s.s_eta)
              + _elementwise(s.h_eta, s.s_eta.applyfunc(sp.sign)))
    return u, nu_dot


@cache
def torque_map() -> sp.Matrix:
    """Eq. (15): tau = J (Psi u + Psi_dot eta_dot) + Omega x J Omega [N m], the body torque that
    makes Eq. (11) read eta_ddot = u + T_d with tau_d = J Psi T_d; eta_dot = Phi Omega."""
    omega = s.omega_body
    psi_dot_eta_dot = (Psi_dot() * s.eta_dot).subs(dict(zip(s.eta_dot, measured_euler_rates())))
    return s.J * (Psi() * s.u_ctrl + psi_dot_eta_dot) + omega.cross(s.J * omega)


def check_torque_map_equals_eq15() -> bool:
    """Psi^T (J Psi_dot eta_dot + Omega x J Omega) = C eta_dot with Omega = Psi eta_dot, so the map
    above equals the printed J Psi u + Phi^T C eta_dot (Psi^T is invertible for |theta| < pi/2)."""
    P = Psi()
    omega = P * s.eta_dot
    ours = s.J * Psi_dot() * s.eta_dot + omega.cross(s.J * omega)
    return matrix_is_identically_zero(P.T * ours - coriolis_matrix() * s.eta_dot, s.eta)


def check_integral_form_is_eq39() -> bool:
    """d/dt of the integrated law is Eq. (39): u_dot = -(k_s + 1) r - h sign(s), r = s_dot + beta s
    (Eq. 31), for arbitrary signals s(t) and the integrator nu_dot above (one channel)."""
    t = sp.Symbol("t", real=True)
    k, b, h, s0 = sp.symbols("k b h s0", positive=True)
    sig, nu = sp.Function("s")(t), sp.Function("nu")(t)
    u = -(k + 1) * (sig - s0) - nu
    nu_dot = (k + 1) * b * sig + h * sp.sign(sig)
    r = sig.diff(t) + b * sig
    u_dot = u.diff(t).subs(nu.diff(t), nu_dot)
    return sp.simplify(u_dot - (-(k + 1) * r - h * sp.sign(sig))) == 0
