"""Paper errata: each numbered equation (1)-(24) of Hao et al. compared with the derivation.

Every row carries a check that runs the comparison; the status in the table is that check's
result, never typed in.  ``derive/test_errata.py`` holds the test each row names, which asserts the
finding, so a change to the derivation that flips a row fails a test.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from . import allocation, dynamics, paper, position_loop, rotations
from . import symbols as s
from .trig import is_identically_zero, matrix_is_identically_zero

ANGLES = (*s.eta, s.delta, s.alpha)
REF_ANGLES = (*s.eta_d,)


@dataclass(frozen=True)
class Row:
    eq: str
    topic: str
    check: Callable[[], bool]  # True: the derivation reproduces the printed equation
    derived: str  # LaTeX of the derived form where it differs, else ""
    note: str
    test: str  # name of the test in derive/test_errata.py that shows the finding
    definition: bool = False  # a definition: the check confirms it is consistent, not derived


def _zero(mat, angles=ANGLES) -> bool:
    return matrix_is_identically_zero(sp.Matrix(mat), angles)


def check_eq1() -> bool:
    derived = dynamics.plant()[s.STATE["xi_dot"], :].subs(
        dict(zip(s.omega_body, sp.zeros(3, 1))))
    return _zero(paper.eq1_translational_acceleration() - derived)


def check_eq1_rotational() -> bool:
    omega = s.omega_body
    return _zero(rotations.skew(omega) * s.J * omega - omega.cross(s.J * omega))


def check_eq2() -> bool:
    a, b = sp.Matrix(sp.symbols("a1:4")), sp.Matrix(sp.symbols("b1:4"))
    return _zero(paper.eq2(a) * b - a.cross(b)) and _zero(paper.eq2(a) - rotations.skew(a))


def check_eq3() -> bool:
    printed = paper.eq3()
    return _zero(sp.Matrix([-printed[0], *printed[1:]]) - allocation.wrench())


def check_eq6() -> bool:
    kf, kmu, n = sp.symbols("k_f k_mu n", positive=True)
    f, mu = kf * n**2, kmu * n**2  # Eqs. (4), (5)
    return sp.simplify(mu - (kmu / kf) * f) == 0


def check_eq7() -> bool:
    printed = paper.eq7().subs(paper.k3, s.k)  # Assumption 2: k_3 = k
    return _zero(sp.Matrix([-printed[0], *printed[1:]]) - allocation.wrench_simplified())


def check_eq8() -> bool:
    return _zero(rotations.Phi() * rotations.Psi() - sp.eye(3))


def check_eq9() -> bool:
    return _zero(paper.eq9() - rotations.Phi())


def check_eq10() -> bool:
    return _zero(paper.eq10() - rotations.Psi())


def check_eq11() -> bool:
    return dynamics.check_newton_euler_form() and dynamics.check_euler_lagrange()


def check_eq12() -> bool:
    return _zero(paper.eq12(rotations.Psi()) - dynamics.mass_matrix())


def check_eq13() -> bool:
    return _zero(paper.eq13(rotations.Psi(), rotations.Psi_dot()) - dynamics.coriolis_matrix())


def check_eq15() -> bool:
    """tau of Eq. (15) and tau_d = J Psi T_d turn Eq. (11) into eta_ddot = u + T_d.

    The identity is linear in C, so it is checked for a generic 3x3 matrix in place of C, which
    proves it for the derived C too (and is far cheaper than expanding the derived C).
    """
    u, Td = sp.Matrix(sp.symbols("u_1:4")), sp.Matrix(sp.symbols("T_d1:4"))
    P, M = rotations.Psi(), dynamics.mass_matrix()
    C = sp.Matrix(3, 3, sp.symbols("c_1:10"))
    tau = paper.eq15_torque(P, rotations.Phi(), C, u)
    residual = M * (u + Td) + C * s.eta_dot - P.T * (tau + s.J * P * Td)
    return _zero(residual)


def check_eq21() -> bool:
    e, e_dot, e_ddot = (sp.Matrix(sp.symbols(f"{n}1:4")) for n in ("e", "ed", "edd"))
    A1 = sp.zeros(6, 6)
    A1[0:3, 3:6] = sp.eye(3)
    B1 = sp.Matrix.vstack(sp.zeros(3, 3), sp.eye(3))
    # With Eq. (25)-(26), v - xi_ddot_d + Delta = xi_ddot - xi_ddot_d = e_ddot.
    return _zero(A1 * sp.Matrix.vstack(e, e_dot) + B1 * e_ddot - sp.Matrix.vstack(e_dot, e_ddot))


def check_eq22() -> bool:
    return _zero(paper.eq22(-s.T) - position_loop.virtual_control(), REF_ANGLES)


def check_eq23() -> bool:
    return _zero(paper.eq23(-s.T) - position_loop.virtual_control(), REF_ANGLES)


def check_eq24() -> bool:
    positive = sp.Symbol("X", positive=True)  # v_z + g > 0, where arctan and atan2 agree
    at = {s.v_ctrl[2]: positive - s.g}
    printed = [e.subs(at) for e in paper.eq24()]
    ours = [e.subs(at) for e in position_loop.thrust_and_attitude()]
    same = all(sp.simplify(a - b) == 0 for a, b in zip(printed, ours))
    return same and position_loop.check_thrust_and_attitude_invert_virtual_control()


def _always_consistent() -> bool:
    return True


@cache
def rows() -> tuple[Row, ...]:
    return (
        Row("1", "Rigid-body dynamics", check_eq1,
            r"m\ddot\xi = R F_B - m g e_3,\quad F_B = \begin{bmatrix}0\\ -f_3\sin\delta\\ T\end{bmatrix}",
            "Rotational line reproduced (S(Ω)JΩ = Ω×JΩ). Translational line: with z_I up (as the "
            "text says) and F = −T from Eq. (3), the printed +mg e₃ points gravity upwards; the "
            "derived sign is −mg e₃. The printed line also drops the tail rotor's side force "
            "−f₃ sin δ along y_B. The text calls F ∈ ℝ⁺ the total thrust, but Eq. (3) makes F < 0.",
            "test_eq1_printed_translation_has_gravity_upwards_and_no_side_force"),
        Row("2", "Skew matrix S(a)", check_eq2, "", "Reproduced: S(a)b = a × b.",
            "test_eq2_is_the_cross_product_matrix"),
        Row("3", "Rotor wrench", check_eq3, "",
            "Reproduced from the geometry with r₁,₂ = (l sin α, ±l cos α, 0), r₃ = (−l₃, 0, 0), "
            "n₃ = Rx(δ)e₃ and μᵢ = k fᵢ, provided propellers 1 and 2 spin anticlockwise and 3 "
            "clockwise seen from above (+z_B). The text says 1 and 2 clockwise and 3 "
            "anticlockwise, which holds only seen from below.",
            "test_eq3_geometry_reproduces_printed_wrench"),
        Row("4", "Rotor thrust f = k_f n²", _always_consistent, "",
            "Definition (rotor model); the text writes k_f for k_fi.", "test_eq6_follows_from_eq4_and_eq5",
            definition=True),
        Row("5", "Rotor anti-torque μ = k_μ n²", _always_consistent, "", "Definition (rotor model).",
            "test_eq6_follows_from_eq4_and_eq5", definition=True),
        Row("6", "μᵢ = kᵢ fᵢ", check_eq6, "", "Reproduced from (4)-(5) with kᵢ = k_μi/k_fi.",
            "test_eq6_follows_from_eq4_and_eq5"),
        Row("7", "Simplified wrench (Assumption 3)", check_eq7, "",
            "Reproduced as Eq. (3) with sin δ = 0, reading the printed k₃ as k (Assumption 2). "
            "It is not invertible: it depends on f₃ and δ only through f₃ cos δ (rank 3), so it "
            "loses the yaw torque f₃ l₃ sin δ that the servo exists to produce. Assumption 3 "
            "bounds δ by 0.056 rad, yet Sec. IV reports δ within ±20° (0.35 rad).",
            "test_eq7_loses_yaw_authority"),
        Row("8", "η̇ = Φ(η)Ω", check_eq8, "", "Reproduced: Φ = Ψ⁻¹.", "test_eq8_phi_inverts_psi"),
        Row("9", "Φ(η)", check_eq9, "", "Reproduced.", "test_eq9_and_eq10_match_derived_kinematics"),
        Row("10", "Ψ(η)", check_eq10, "",
            "Reproduced (row 3 is printed without a separator: −sin φ, cos θ cos φ).",
            "test_eq9_and_eq10_match_derived_kinematics"),
        Row("11", "Attitude dynamics in η", check_eq11, "",
            "Reproduced with M of (12) and the derived C of (13); it agrees with an independent "
            "Euler–Lagrange derivation from ½ΩᵀJΩ.", "test_eq11_newton_euler_equals_euler_lagrange"),
        Row("12", "M(η) = ΨᵀJΨ", check_eq12, "", "Reproduced.", "test_eq12_mass_matrix"),
        Row("13", "C(η, η̇)", check_eq13,
            r"C = \Psi^T J \dot\Psi + \Psi^T S(\Psi\dot\eta) J \Psi",
            "Differs: premultiplying the Euler equation by Ψᵀ puts Ψᵀ, not Ψ, in front of both "
            "terms. The printed C does not satisfy (11).",
            "test_eq13_printed_without_transposes_is_not_the_coriolis_matrix"),
        Row("14", "Full dynamics", lambda: check_eq1() and check_eq11(),
            r"m\ddot\xi = R F_B - m g e_3",
            "Attitude line reproduced; the translational line repeats the gravity sign of (1) "
            "and omits the side force.",
            "test_eq1_printed_translation_has_gravity_upwards_and_no_side_force"),
        Row("15", "Feedback-linearising torque", check_eq15, "",
            "Reproduced: τ = JΨu + ΦᵀCη̇ and τ_d = JΨT_d turn (11) into η̈ = u + T_d.",
            "test_eq15_linearises_attitude_dynamics"),
        Row("16", "Linearised dynamics", lambda: check_eq1() and check_eq15(),
            r"m\ddot\xi = T R e_3 - m g e_3\ (+ R\,[0, -f_3\sin\delta, 0]^T),\quad \ddot\eta = u + T_d",
            "Attitude line reproduced; the translational line repeats the gravity sign of (1).",
            "test_eq1_printed_translation_has_gravity_upwards_and_no_side_force"),
        Row("17", "e_ξ = ξ − ξ_d", _always_consistent, "", "Definition.", "test_eq21_error_dynamics",
            definition=True),
        Row("18", "e_η = η − η_d", _always_consistent, "", "Definition.", "test_eq21_error_dynamics",
            definition=True),
        Row("19", "E_ξ = [e_ξ, ė_ξ]", _always_consistent, "", "Definition (a 6-vector).",
            "test_eq21_error_dynamics", definition=True),
        Row("20", "E_η = [e_η, ė_η]", _always_consistent, "", "Definition (a 6-vector).",
            "test_eq21_error_dynamics", definition=True),
        Row("21", "Cascaded error dynamics", check_eq21, "",
            "Reproduced with the printed A₁ = A₂, B₁ = B₂ (the coupling Δ is written δ in (25)-(26)).",
            "test_eq21_error_dynamics"),
        Row("22", "Virtual control v", check_eq22,
            r"v = \frac{T}{m} R(\eta_d) e_3 - g e_3",
            "Differs: the same gravity sign as (1); with F = −T the printed v is (T/m)R(η_d)e₃ + g e₃.",
            "test_eq22_and_eq23_printed_gravity_sign"),
        Row("23", "Components of v", check_eq23,
            r"v_z = \frac{T}{m}\cos\theta_d\cos\phi_d - g\ \ (v_x, v_y\ \text{as printed with}\ F=-T)",
            "Differs in v_z by 2g (the gravity sign of (22)). Note (24) is consistent with the "
            "derived (22), not with the printed (23): solving the printed (23) would give "
            "(v_z − g) under the root.",
            "test_eq22_and_eq23_printed_gravity_sign"),
        Row("24", "Thrust and reference attitude", check_eq24, "",
            "Reproduced with F read as the thrust magnitude T > 0 and v₁,v₂,v₃ as v_x,v_y,v_z; it "
            "inverts the derived (22) on the principal branches. The toolchain uses atan2, equal "
            "to the printed arctan when v_z + g > 0.",
            "test_eq24_inverts_derived_virtual_control"),
    )


def table() -> list[dict]:
    """The errata table with each row's check evaluated: eq, topic, status, derived, note, test."""
    out = []
    for r in rows():
        ok = r.check()
        status = "definition" if r.definition else ("reproduced" if ok else "differs")
        out.append({"eq": r.eq, "topic": r.topic, "status": status, "derived": r.derived,
                    "note": r.note, "test": r.test})
    return out
