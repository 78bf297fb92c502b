"""One test per finding of the errata table (derive/errata.py); each row names its test here."""
import sys

import numpy as np
import sympy as sp

from tririse.core import layout
from tririse.derive import allocation, dynamics, errata, paper, position_loop, rotations
from tririse.derive import symbols as sym
from tririse.derive.trig import matrix_is_identically_zero


def test_table_covers_equations_1_to_44_and_names_existing_tests():
    rows = errata.rows()
    assert [r.eq for r in rows] == [str(i) for i in range(1, 45)]
    here = sys.modules[__name__]
    for r in rows:
        assert callable(getattr(here, r.test, None)), f"Eq. ({r.eq}) names missing test {r.test}"


def test_eq1_printed_translation_has_gravity_upwards_and_no_side_force():
    assert errata.check_eq1_rotational()
    assert not errata.check_eq1()
    # At rest with no thrust the printed equation accelerates the vehicle upwards at g.
    idle = {**dict(zip(sym.f_rotor, [0, 0, 0], strict=True)), **dict(zip(sym.eta, [0, 0, 0], strict=True))}
    assert paper.eq1_translational_acceleration().subs(idle) == sp.Matrix([0, 0, sym.g])
    # Apart from gravity, the difference is exactly the tail's side force R (0, -f3 sin(delta), 0)/m.
    side = rotations.R_inertial_body() * sp.Matrix([0, -sym.f_rotor[2] * sp.sin(sym.delta), 0]) / sym.m
    derived = dynamics.plant()[layout.STATE["xi_dot"], :]
    diff = paper.eq1_translational_acceleration() - derived - 2 * sym.g * dynamics.E3 + side
    assert matrix_is_identically_zero(diff, errata.ANGLES)


def test_eq2_is_the_cross_product_matrix():
    assert errata.check_eq2()


def test_eq3_geometry_reproduces_printed_wrench():
    assert errata.check_eq3()
    # With the spins the text states read from above, the yaw reaction torques flip sign.
    flipped = [-x for x in allocation.SPIN]
    forces = [fi * n for fi, n in zip(sym.f_rotor, allocation.rotor_axes(sym.delta), strict=True)]
    torque = sp.zeros(3, 1)
    for r, F, sigma in zip(allocation.rotor_positions(), forces, flipped, strict=True):
        torque += r.cross(F) - sigma * sym.k * F
    assert sp.expand(torque[2] - allocation.wrench()[3]) != 0


def test_eq6_follows_from_eq4_and_eq5():
    assert errata.check_eq6()


def test_eq7_loses_yaw_authority():
    assert errata.check_eq7()
    assert not matrix_is_identically_zero(paper.eq7() - paper.eq7().subs(paper.k3, sym.k), ())
    assert allocation.wrench_simplified().jacobian([*sym.f_rotor, sym.delta]).rank() == 3


def test_eq8_phi_inverts_psi():
    assert errata.check_eq8()


def test_eq9_and_eq10_match_derived_kinematics():
    assert errata.check_eq9() and errata.check_eq10()


def test_eq11_newton_euler_equals_euler_lagrange():
    assert errata.check_eq11()


def test_eq12_mass_matrix():
    assert errata.check_eq12()


def test_eq13_printed_without_transposes_is_not_the_coriolis_matrix():
    assert not errata.check_eq13()
    printed = paper.eq13(rotations.Psi(), rotations.Psi_dot())
    _, c_el = dynamics.euler_lagrange_terms()
    assert not matrix_is_identically_zero(printed * sym.eta_dot - c_el, sym.eta)
    # At a concrete attitude the two differ numerically, e.g. phi = 0.3, theta = 0.2.
    at = {sym.phi: 0.3, sym.theta: 0.2, sym.psi: 0, **dict(zip(sym.eta_dot, [1, 0.5, 0.2], strict=True)),
          sym.Jxx: 2e-3, sym.Jyy: 8.3e-3, sym.Jzz: 8.2e-3}
    gap = (printed - dynamics.coriolis_matrix()).subs(at)
    assert max(abs(float(x)) for x in gap) > 1e-4


def test_eq15_linearises_attitude_dynamics():
    assert errata.check_eq15()


def test_eq21_error_dynamics():
    assert errata.check_eq21()


def test_eq22_and_eq23_printed_gravity_sign():
    assert not errata.check_eq22() and not errata.check_eq23()
    gap = paper.eq22(-sym.T) - position_loop.virtual_control()
    assert gap.applyfunc(sp.simplify) == sp.Matrix([0, 0, 2 * sym.g])
    assert (paper.eq23(-sym.T) - paper.eq22(-sym.T)).applyfunc(sp.simplify) == sp.zeros(3, 1)


def test_eq24_printed_leaves_the_side_force_to_the_position_loop():
    """The printed (24) inverts the derived (22); with the tail's side force b3 it misses the demand by b3 / m,
    which the derived inversion (tail_side_force 1) does not: R(eta_d) (0, -b3, T) / m - g e3 = v."""
    assert errata.check_eq24()
    a = position_loop.staged_attitude()
    args = (*sym.v_ctrl, sym.psi_d, sym.g, sym.m, sym.side_force, sym.observer_bandwidth, sym.side_est,
            sym.side_force_on, sym.envelope_on, *sym.envelope_limits, *sym.v_ctrl_dot, sym.psi_d_dot)
    attitude = position_loop.staged_function(args, [a.T, a.phi_d, a.theta_d])
    rotation = sp.lambdify(sym.eta, rotations.R_inertial_body())
    v, psi_d, m, b3 = np.array([0.3, -0.2, 0.5]), 0.4, 0.5, 0.35
    missed = {}
    for on in (0, 1):
        T, phi_d, theta_d = attitude(*v, psi_d, 9.81, m, b3, 0.0, 0.0, on, 0, 1.0, 15.0, 0.84, 0, 0, 0, 0)
        force = rotation(phi_d, theta_d, psi_d) @ [0, -b3, T] / m
        missed[on] = np.linalg.norm(force - [0, 0, 9.81] - v)
    assert abs(missed[0] - b3 / m) < 1e-12 and missed[1] < 1e-14


def test_table_statuses_are_the_checks():
    table = {r["eq"]: r["status"] for r in errata.table()}
    differs = {"1", "13", "14", "16", "22", "23", "26", "35", "36"}
    definitions = {"4", "5", "17", "18", "19", "20", "25", "27", "28", "30", "31", "32", "33", "41", "42",
                   "43", "44"}
    for eq, status in table.items():
        expected = "differs" if eq in differs else "definition" if eq in definitions else "reproduced"
        assert status == expected, f"Eq. ({eq}): {status}"


def test_eq26_printed_coupling_has_gravity_sign_and_no_side_force():
    assert not errata.check_eq26()
    xi_ddot = dynamics.plant()[layout.STATE["xi_dot"], :].subs(allocation.wrench()[0], sym.T)
    side = rotations.R_inertial_body() * sp.Matrix([0, -sym.f_rotor[2] * sp.sin(sym.delta), 0]) / sym.m
    gap = paper.eq26(-sym.T) + sym.v_ctrl - xi_ddot - 2 * sym.g * dynamics.E3 + side
    assert matrix_is_identically_zero(gap, errata.ANGLES)


def test_eq29_outer_loop_is_hurwitz_for_positive_gains():
    assert errata.check_eq29()


def test_eq34_open_loop_error_rate():
    assert errata.check_eq34()


def test_eq35_and_eq36_print_phi_d_ddot_for_phi_d_dddot():
    assert not errata.check_eq35() and not errata.check_eq36()
    t, u, s_, r_dot, N, N_d, printed = errata._roll_channel()
    phi_d = sp.Function("phi_d")(t)
    # The printed N has phi_d'' where the derived one has phi_d''' and nothing else differs.
    assert sp.simplify(N - printed["35"] - (-phi_d.diff(t, 3) + phi_d.diff(t, 2))) == 0
    assert sp.simplify(r_dot - (-s_ + u.diff(t) + N)) == 0


def test_eq37_to_eq40_follow_with_the_derived_n():
    assert errata.check_eq37() and errata.check_eq38() and errata.check_eq40()


def test_eq39_integral_form_differentiates_to_eq39():
    from tririse.derive import attitude_loop

    assert attitude_loop.check_integral_form_is_eq39()
