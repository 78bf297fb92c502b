"""Attitude loop: Eqs. (15), (18) and (30)-(39) of Hao et al.

The RISE law (39) prescribes u_dot, which contains r = s_dot + beta s and so the unmeasured
angular acceleration.  Integrating (39) from 0 to t removes it:

    u(t) = -(k_s + 1) (s(t) - s(0)) - nu(t),   nu_dot = (k_s + 1) beta s + h sign(s),  nu(0) = 0,

which needs only s = e_dot + alpha e, i.e. attitude and body rate.  The controller keeps one
state per axis, w = (k_s + 1) s(0) - nu, so that

    u = -(k_s + 1) s + w,   w_dot = -(k_s + 1) beta s - h sign(s),   w(0) = (k_s + 1) s(0),

advanced by forward Euler (w_{k+1} = w_k + dt w_dot_k: u_k depends on earlier samples only through
w_k); w(0) makes u(0) = 0, a bumpless start.  Products are elementwise: alpha, beta, k_s and h are
diagonal (one gain per Euler angle).

The PD baseline the README compares against is the same law with its integral removed,
u = -(k_s + 1) s = -(k_s + 1)(e_dot + alpha e): w = 0 held.

The torque map is (15) written through Omega: tau = J (Psi u + Psi_dot eta_dot) + Omega x J Omega,
which equals the printed J Psi u + Phi^T C eta_dot (``check_torque_map_equals_eq15``) and costs a
third of it.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as sym
from .dynamics import coriolis_matrix
from .rotations import Phi, Psi, Psi_dot
from .trig import matrix_is_identically_zero


def _elementwise(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    return a.multiply_elementwise(b)


@cache
def measured_euler_rates() -> sp.Matrix:
    """Eq. (8): eta_dot = Phi(eta) Omega [rad/s] from the measured body rate Omega [rad/s]."""
    return Phi() * sym.omega_body


def wrap_angle(a: sp.Expr) -> sp.Expr:
    """Eq. (18), its yaw wrap: a - 2 pi floor((a + pi) / (2 pi)) [rad]: a wrapped to [-pi, pi), one floor and
    no trigonometry."""
    return a - 2 * sp.pi * sp.floor((a + sp.pi) / (2 * sp.pi))


@cache
def attitude_error() -> sp.Matrix:
    """Eq. (18): e_eta = eta - eta_d [rad], with the yaw error wrapped to [-pi, pi) so that a yaw
    estimate reported in (-pi, pi] does not jump by 2 pi across the branch cut."""
    return sp.Matrix([sym.phi - sym.phi_d, sym.theta - sym.theta_d, wrap_angle(sym.psi - sym.psi_d)])


@cache
def filtered_error() -> sp.Matrix:
    """Eq. (30): s_eta = e_eta_dot + alpha_eta e_eta [rad/s], e_eta_dot = Phi(eta) Omega - eta_d_dot."""
    return measured_euler_rates() - sym.eta_d_dot + _elementwise(sym.alpha_eta, attitude_error())


@cache
def rise_law() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq. (39), integrated: u = -(k_s + 1) s + w [rad/s^2] and w_dot = -(k_s + 1) beta s -
    h sign(s) [rad/s^3], w the integrator state [rad/s^2]."""
    gain = sym.k_s + sp.ones(3, 1)
    u = -_elementwise(gain, sym.s_eta) + sym.w_rise
    w_dot = -(_elementwise(_elementwise(gain, sym.beta_eta), sym.s_eta)
              + _elementwise(sym.h_eta, sym.s_eta.applyfunc(sp.sign)))
    return u, w_dot


@cache
def rise_state_now() -> sp.Matrix:
    """Eq. (39), integrated: the state this step uses, w + rise_start (k_s + 1) s [rad/s^2]: w on later steps
    (rise_start = 0), and on the first step (rise_start = 1, w = 0) the initial value (k_s + 1) s, which gives
    u(0) = 0.
    Exact in floating point: w + 0 x = w and 0 + x = x; a product, where a branch would cost a
    compare and two selects per axis."""
    gain = sym.k_s + sp.ones(3, 1)
    return sp.Matrix([wi + sym.rise_start * g * si for g, si, wi in zip(gain, sym.s_eta, sym.w_rise, strict=True)])


@cache
def rise_state_update() -> sp.Matrix:
    """Eq. (39), integrated: forward Euler of w over dt [s]: w_now + dt w_dot (w_dot does not depend on w)."""
    _, w_dot = rise_law()
    return rise_state_now() + sym.dt * w_dot


@cache
def torque_map() -> sp.Matrix:
    """Eq. (15): tau = J (Psi u + Psi_dot eta_dot) + Omega x J Omega [N m], the body torque that
    makes Eq. (11) read eta_ddot = u + T_d with tau_d = J Psi T_d; eta_dot = Phi Omega."""
    omega = sym.omega_body
    psi_dot_eta_dot = (Psi_dot() * sym.eta_dot).subs(dict(zip(sym.eta_dot, measured_euler_rates(), strict=True)))
    return sym.J * (Psi() * sym.u_ctrl + psi_dot_eta_dot) + omega.cross(sym.J * omega)


def check_torque_map_equals_eq15() -> bool:
    """Psi^T (J Psi_dot eta_dot + Omega x J Omega) = C eta_dot with Omega = Psi eta_dot, so the map
    above equals the printed J Psi u + Phi^T C eta_dot (Psi^T is invertible for |theta| < pi/2)."""
    P = Psi()
    omega = P * sym.eta_dot
    ours = sym.J * Psi_dot() * sym.eta_dot + omega.cross(sym.J * omega)
    return matrix_is_identically_zero(P.T * ours - coriolis_matrix() * sym.eta_dot, sym.eta)


def check_integral_form_is_eq39() -> bool:
    """d/dt of the integrated law is Eq. (39): u_dot = -(k_s + 1) r - h sign(s), r = s_dot + beta s
    (Eq. 31), for an arbitrary signal s(t) and the state w of ``rise_law`` (roll channel); and the
    initial w gives u(0) = 0."""
    t = sp.Symbol("t", real=True)
    u, w_dot = (x[0] for x in rise_law())
    k, b, h = sym.k_s[0], sym.beta_eta[0], sym.h_eta[0]
    sig, w = sp.Function("s")(t), sp.Function("w")(t)
    u_t = u.subs({sym.s_eta[0]: sig, sym.w_rise[0]: w})
    u_dot = u_t.diff(t).subs(w.diff(t), w_dot.subs(sym.s_eta[0], sig))
    r = sig.diff(t) + b * sig
    starts_at_zero = sp.simplify(u.subs(sym.w_rise[0], (k + 1) * sym.s_eta[0])) == 0
    return starts_at_zero and sp.simplify(u_dot - (-(k + 1) * r - h * sp.sign(sig))) == 0
