"""Rotational kinematics: Eqs. (2) and (8)-(10) of Hao et al., "Modeling and Nonlinear Robust
Tracking Control of a Three-Rotor UAV Based on RISE Method".

Everything is obtained by composing elementary rotations and differentiating; nothing here is
typed in from the paper.  ``derive.errata`` compares the results with the printed equations.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from . import symbols as sym
from .trig import matrix_is_identically_zero, trig_reduce


def skew(a: sp.Matrix) -> sp.Matrix:
    """Eq. (2): S(a), the matrix with S(a) b = a x b for every b."""
    return sp.Matrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def vee(S: sp.Matrix) -> sp.Matrix:
    """Not in the paper: inverse of ``skew``: the vector a of a skew-symmetric S = S(a)."""
    return sp.Matrix([S[2, 1], S[0, 2], S[1, 0]])


def elementary_rotation(axis: int, angle: sp.Expr) -> sp.Matrix:
    """Eq. (1), one factor of R: active rotation by ``angle`` [rad] about body axis ``axis`` (0 = x, 1 = y, 2 = z)."""
    c, sn = sp.cos(angle), sp.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R = sp.eye(3)
    R[i, i], R[i, j], R[j, i], R[j, j] = c, -sn, sn, c
    return R


def time_derivative(expr, q: sp.Matrix, q_dot: sp.Matrix):
    """Not in the paper: d/dt of an expression (or matrix) in q(t): sum_i d(expr)/dq_i * q_dot_i."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(lambda e: time_derivative(e, q, q_dot))
    return sum((sp.diff(expr, qi) * qdi for qi, qdi in zip(q, q_dot, strict=True)), sp.Integer(0))


@cache
def R_inertial_body() -> sp.Matrix:
    """Eq. (1): rotation matrix from {B} to {I}: R(eta) = Rz(psi) Ry(theta) Rx(phi) (ZYX Euler angles)."""
    return (elementary_rotation(2, sym.psi) * elementary_rotation(1, sym.theta)
            * elementary_rotation(0, sym.phi))


@cache
def body_rate_skew() -> sp.Matrix:
    """Eq. (8), its premise: R^T dR/dt, which equals S(Omega) for the body angular velocity Omega [rad/s] in {B}.

    As multiplied out: Psi reduces the three entries it reads, and the skew test decides W + W^T = 0 as is."""
    R = R_inertial_body()
    return R.T * time_derivative(R, sym.eta, sym.eta_dot)


@cache
def Psi() -> sp.Matrix:
    """Eq. (10): Psi(eta), with Omega = Psi(eta) eta_dot.

    Obtained from S(Omega) = R^T dR/dt: Omega is linear in eta_dot, so Psi is its Jacobian.
    """
    omega = vee(body_rate_skew())
    return omega.jacobian(sym.eta_dot).applyfunc(lambda e: trig_reduce(e, sym.eta))


@cache
def Phi() -> sp.Matrix:
    """Eqs. (8)-(9): Phi(eta) = Psi(eta)^-1, with eta_dot = Phi(eta) Omega; singular at
    theta = +-pi/2."""
    return Psi().inv().applyfunc(lambda e: trig_reduce(e, sym.eta))


@cache
def Psi_dot() -> sp.Matrix:
    """Eq. (13), its factor: d/dt Psi(eta(t)), needed by Eq. (13)."""
    return time_derivative(Psi(), sym.eta, sym.eta_dot)


def check_rotation_is_orthonormal() -> bool:
    R = R_inertial_body()
    return matrix_is_identically_zero(R.T * R - sp.eye(3), sym.eta)


def check_body_rate_is_skew() -> bool:
    W = body_rate_skew()
    return matrix_is_identically_zero(W + W.T, sym.eta)
