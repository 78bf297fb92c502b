"""Attitude loop: the torque map (15), the RISE law (39) in integral form, the yaw error wrap."""
import math

import sympy as sp

from tririse.derive import attitude_loop as al
from tririse.derive import symbols as s


def test_torque_map_equals_the_printed_eq15():
    assert al.check_torque_map_equals_eq15()


def test_integral_form_differentiates_to_eq39():
    assert al.check_integral_form_is_eq39()


def test_rise_law_starts_at_zero_and_integrates_sign_of_s():
    u, nu_dot = al.rise_law()
    start = {**dict(zip(s.s_eta0, s.s_eta)), **dict(zip(s.nu, [0, 0, 0]))}
    assert u.subs(start) == sp.zeros(3, 1)  # bumpless: u(0) = 0
    assert nu_dot.diff(s.h_eta[0]) == sp.Matrix([sp.sign(s.s_eta[0]), 0, 0])


def test_yaw_error_is_wrapped_across_the_branch_cut():
    e = al.attitude_error()[2]
    value = float(e.subs({s.psi: math.pi - 0.1, s.psi_d: -math.pi + 0.1}))
    assert abs(value - (-0.2)) < 1e-12
    assert al.attitude_error()[0] == s.phi - s.phi_d


def test_filtered_error_uses_the_measured_body_rate():
    ds = al.filtered_error().jacobian(s.omega_body)
    assert ds.subs({s.phi: 0, s.theta: 0}) == sp.eye(3)  # level: eta_dot = Omega
