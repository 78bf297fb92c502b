"""Attitude loop: the torque map (15), the RISE law (39) in integral form, the yaw error wrap."""
import math

import sympy as sp

from tririse.derive import attitude_loop as al
from tririse.derive import symbols as sym


def test_torque_map_equals_the_printed_eq15():
    assert al.check_torque_map_equals_eq15()


def test_integral_form_differentiates_to_eq39():
    assert al.check_integral_form_is_eq39()


def test_rise_law_starts_at_zero_and_integrates_sign_of_s():
    u, w_dot = al.rise_law()
    first = dict(zip(sym.w_rise, al.rise_state_now().subs({sym.rise_start: 1, **dict.fromkeys(sym.w_rise, 0)}),
                     strict=True))
    assert u.subs(first) == sp.zeros(3, 1)  # bumpless: u(0) = 0
    assert al.rise_state_now().subs(sym.rise_start, 0) == sym.w_rise  # later steps keep their state
    assert w_dot.diff(sym.h_eta[0]) == sp.Matrix([-sp.sign(sym.s_eta[0]), 0, 0])
    assert al.rise_state_update().diff(sym.dt).subs(sym.rise_start, 0) == w_dot


def test_yaw_error_is_wrapped_across_the_branch_cut():
    e = al.attitude_error()[2]
    for psi, psi_d, wrapped in ((math.pi - 0.1, -math.pi + 0.1, -0.2), (-3.0, 3.0, 2 * math.pi - 6.0),
                                (0.3, 0.1, 0.2), (7.0, 0.0, 7.0 - 2 * math.pi)):
        assert abs(float(e.subs({sym.psi: psi, sym.psi_d: psi_d})) - wrapped) < 1e-12
    assert al.attitude_error()[0] == sym.phi - sym.phi_d


def test_filtered_error_uses_the_measured_body_rate():
    ds = al.filtered_error().jacobian(sym.omega_body)
    assert ds.subs({sym.phi: 0, sym.theta: 0}) == sp.eye(3)  # level: eta_dot = Omega
