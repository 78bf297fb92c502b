import sympy as sp

from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.core import layout
from tririse.core.paths import DEFAULT_PARAMS
from tririse.derive import allocation
from tririse.derive import dynamics as d
from tririse.derive import rotations as r
from tririse.derive import symbols as sym
from tririse.derive.trig import matrix_is_identically_zero


def test_mass_matrix_is_psi_transpose_j_psi_and_symmetric():
    M = d.mass_matrix()
    assert matrix_is_identically_zero(M - r.Psi().T * sym.J * r.Psi(), sym.eta)
    assert M == M.T


def test_newton_euler_form_is_reproduced_by_m_and_c():
    assert d.check_newton_euler_form()


def test_euler_lagrange_derivation_agrees():
    assert d.check_euler_lagrange()


def test_quadratic_form_of_m_dot_minus_2c_vanishes():
    assert d.check_passivity()


def test_m_dot_minus_2c_is_not_skew_as_a_matrix():
    # Only the quadratic form vanishes for this C; say so rather than assume the stronger property.
    M_dot = r.time_derivative(d.mass_matrix(), sym.eta, sym.eta_dot)
    N = M_dot - 2 * d.coriolis_matrix()
    assert not matrix_is_identically_zero(N + N.T, sym.eta)


def test_hover_needs_servo_tilt_whose_side_force_the_level_attitude_leaves():
    # With the exact inverse of w = (m g, 0, 0, 0): no angular acceleration and no vertical
    # acceleration, but delta != 0 is needed to cancel the rotors' net reaction torque, and its
    # side force accelerates the level vehicle along -y_B.
    vehicle = load_vehicle(DEFAULT_PARAMS)
    paper = dict(zip(sym.PARAMS, vehicle.vector(), strict=True))
    f, delta = allocation.wrench_inverse()
    at_hover = {sym.T: sym.m * sym.g, **dict(zip(sym.tau, [0, 0, 0], strict=True))}
    f_h = [sp.N(e.subs(at_hover).subs(paper)) for e in f]
    delta_h = sp.N(delta.subs(at_hover).subs(paper))
    xdot = d.plant().subs({**dict(zip(sym.x_state, [0] * 12, strict=True)),
                           **dict(zip(sym.tau_d, [0, 0, 0], strict=True)),
                           **dict(zip(sym.f_rotor, f_h, strict=True)), sym.delta: delta_h}).subs(paper)
    assert abs(delta_h) > 0.01
    assert all(abs(xdot[i]) < 1e-12 for i in (5, 9, 10, 11))
    assert abs(xdot[4] + f_h[2] * sp.sin(delta_h) / vehicle.m) < 1e-12 and abs(xdot[4]) > 0.01


def test_plant_includes_tail_side_force():
    acc = d.plant()[layout.STATE["xi_dot"], :].subs({**dict(zip(sym.eta, [0, 0, 0], strict=True)),
                                                     sym.f_rotor[0]: 0, sym.f_rotor[1]: 0})
    assert sp.simplify(acc[1] + sym.f_rotor[2] * sp.sin(sym.delta) / sym.m) == 0
