from dataclasses import replace

import numpy as np
import pytest
import sympy as sp

from tririse.airframes.tricopter import allocation_entries as entries
from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.core.paths import DEFAULT_PARAMS
from tririse.derive import allocation as a
from tririse.derive import symbols as sym

PAPER = dict(zip(sym.PARAMS, load_vehicle(DEFAULT_PARAMS).vector(), strict=True))


def test_wrench_of_exact_inverse_is_identity_symbolically():
    f, delta = a.wrench_inverse()
    back = a.wrench().subs({**dict(zip(sym.f_rotor, f, strict=True)), sym.delta: delta}, simultaneous=True)
    # cos(atan2(b, a)) sqrt(a^2 + b^2) = a and sin(...) sqrt(...) = b hold for all (a, b).
    back = back.applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))
    assert (back - sp.Matrix([sym.T, *sym.tau])).applyfunc(sp.simplify) == sp.zeros(4, 1)


def test_exact_inverse_recovers_thrusts_and_servo_angle():
    f_sym, d_sym = a.wrench_inverse()
    fwd = sp.lambdify([*sym.f_rotor, sym.delta], a.wrench().subs(PAPER))
    inv = sp.lambdify([sym.T, *sym.tau], [*f_sym.subs(PAPER), d_sym.subs(PAPER)])
    rng = np.random.default_rng(1)
    for _ in range(200):
        f, delta = rng.uniform(0.1, 5, 3), rng.uniform(-np.pi / 4, np.pi / 4)
        out = np.array(inv(*np.ravel(fwd(*f, delta))), float)
        assert np.allclose(out, [*f, delta], rtol=1e-12, atol=1e-12)


def test_allocation_system_is_never_singular():
    det = sp.factor(a.allocation_matrix().det())
    assert det == -2 * sym.l * sp.cos(sym.alpha) * (2 * sym.k**2 + sym.l * sym.l3 * sp.sin(sym.alpha) + sym.l3**2)


def test_simplified_wrench_has_rank_three_where_exact_has_four():
    args = [*sym.f_rotor, sym.delta]
    at = {**PAPER, sym.f_rotor[0]: 2, sym.f_rotor[1]: 2, sym.f_rotor[2]: 1.5, sym.delta: 0.1}
    assert a.wrench().jacobian(args).subs(at).rank() == 4
    assert a.wrench_simplified().jacobian(args).rank() == 3


def test_simplified_wrench_misses_the_yaw_torque_of_the_tilted_tail():
    # At delta = 20 deg (the paper's reported servo range), what Eq. (7) drops is f3 l3 sin(delta).
    at = {**PAPER, sym.f_rotor[0]: 2, sym.f_rotor[1]: 2, sym.f_rotor[2]: 1.5, sym.delta: sp.rad(20)}
    lost = (a.wrench() - a.wrench_simplified()).subs(at)
    assert abs(float(lost[3]) - 1.5 * float(PAPER[sym.l3]) * np.sin(np.radians(20))) < 1e-12
    assert abs(float(lost[2]) + float(PAPER[sym.k]) * 1.5 * np.sin(np.radians(20))) < 1e-12


def test_roll_fixes_the_front_difference_and_the_other_rows_act_on_the_sum_and_the_tail():
    assert a.matrix_entries() == entries.ENTRIES
    back = a.reduced_rows().subs({a.sum_front: sym.f_rotor[0] + sym.f_rotor[1],
                                  a.diff_front: sym.f_rotor[0] - sym.f_rotor[1]})
    assert (back - a._tail_linear_wrench()).applyfunc(sp.expand) == sp.zeros(4, 1)


def test_pitch_lever_is_positive_up_to_the_servo_angle_where_the_tail_stops_lifting():
    q = a.pitch_lever(sym.delta)
    assert sp.simplify(q - (sym.l3 * sp.cos(sym.delta) - sym.k * sp.sin(sym.delta))) == 0
    # positive up to atan(l3 / k) = 86.3 deg for the paper's vehicle, negative beyond; concave there
    limit = np.degrees(np.arctan(float(PAPER[sym.l3] / PAPER[sym.k])))
    qn = q.subs(PAPER)
    assert float(qn.subs(sym.delta, sp.rad(limit - 0.5))) > 0 > float(qn.subs(sym.delta, sp.rad(limit + 0.5)))
    assert sp.simplify(sp.diff(q, sym.delta, 2) + q) == 0  # q'' = -q < 0 where q > 0


def _planted(row: str, variable: str, coefficient):
    """airframes.tricopter.allocation_entries.REDUCED_ROWS with one coefficient declared otherwise."""
    table = {r: dict(c) for r, c in entries.REDUCED_ROWS.items()}
    table[row][variable] = coefficient
    return table


@pytest.mark.parametrize("row, variable, coefficient, message", [
    # an entry at the wrong column of A: tau_psi's b3 coefficient is l3, A's a3 column there is k
    ("tau_psi", "b3", replace(entries.YAW_B, column="a3"),
     r"tau_psi's coefficient of b3 \(TRI_A_YAW_B, A\[14\]\) is l_3, not k"),
    # a structural zero declared an entry
    ("T", "b3", replace(entries.YAW_B, name="THRUST_B", row="T"),
     r"T's coefficient of b3 \(TRI_A_THRUST_B, A\[3\]\) is structurally 0"),
    # an entry declared zero
    ("tau_theta", "u", 0, r"tau_theta's coefficient of u is -l\*sin\(alpha\), not 0"),
    # the wrong sign
    ("tau_theta", "u", replace(entries.PITCH_U, sign=1),
     r"tau_theta's coefficient of u \(TRI_A_PITCH_U, A\[8\]\).*is not positive"),
])
def test_a_declared_structure_the_derivation_does_not_have_fails_naming_the_entry(monkeypatch, row, variable,
                                                                                   coefficient, message):
    monkeypatch.setattr(a, "REDUCED_ROWS", _planted(row, variable, coefficient))
    with pytest.raises(RuntimeError, match=message):
        a.matrix_entries()


def test_a_geometry_without_the_mirror_symmetry_fails_naming_the_row(monkeypatch):
    """Motor 2 farther out than motor 1: roll no longer depends on v alone."""
    mirror = a.rotor_positions()
    monkeypatch.setattr(a, "rotor_positions", lambda: [mirror[0], 2 * mirror[1], mirror[2]])
    for cached in (a._tail_linear_wrench, a.reduced_rows):
        cached.cache_clear()
    try:
        with pytest.raises(RuntimeError, match=r"tau_phi's coefficient of u is -l\*cos\(alpha\)/2, not 0"):
            a.matrix_entries()
    finally:
        monkeypatch.undo()
        for cached in (a._tail_linear_wrench, a.reduced_rows):
            cached.cache_clear()


def test_the_saturation_constants_of_the_derived_matrix_are_the_closed_forms_they_document():
    (stage, value), constants = a.saturation_constants(a.allocation_matrix())
    closed = {name: sp.simplify(e.subs(dict(zip(stage, value, strict=True)))) for name, e in constants.items()}
    lift = sym.l3 + sym.l * sp.sin(sym.alpha)  # det: l3 + l sin(alpha), positive for alpha in (0, pi/2)
    assert sp.simplify(closed["det"] - lift) == 0
    assert sp.simplify(closed["yaw1"] - (sym.l3 + 2 * sym.k**2 / lift)) == 0
    assert sp.simplify(closed["rho"] - sp.sqrt(sym.l3**2 + sym.k**2)) == 0
    # the most pitch torque's point and the thrust's gradient are f_max from the centre, the latter along -(det, -k)
    for x, y in (("most_a", "most_b"), ("grad_a", "grad_b")):
        assert sp.simplify(closed[x]**2 + closed[y]**2 - sym.f_max**2) == 0
    assert sp.simplify(closed["grad_b"] / closed["grad_a"] + sym.k / lift) == 0
