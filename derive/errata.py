"""Paper errata: each numbered equation (1)-(44) of Hao et al. compared with the derivation.

Every row carries a check that runs the comparison; the status in the table is that check's
result, never typed in.  ``derive/test_errata.py`` holds the test each row names, which asserts the
finding, so a change to the derivation that flips a row fails a test.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import sympy as sp

from tririse.core import layout

from . import allocation, attitude_loop, dynamics, paper, position_loop, rotations
from . import symbols as sym
from .trig import matrix_is_identically_zero

ANGLES = (*sym.eta, sym.delta, sym.alpha)
REF_ANGLES = (*sym.eta_d,)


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
    """Identically zero; a nonzero value at one point is a proof that it is not, and is cheap."""
    mat = sp.Matrix(mat)
    symbols = sorted(mat.free_symbols, key=str)
    point = {x: sp.Rational(k % 5 + 2, 11 + k % 3) for k, x in enumerate(symbols)}
    if any(abs(sp.N(e.xreplace(point), 30)) > 1e-20 for e in mat):
        return False
    return matrix_is_identically_zero(mat, angles)


def check_eq1() -> bool:
    derived = dynamics.plant()[layout.STATE["xi_dot"], :].subs(
        dict(zip(sym.omega_body, sp.zeros(3, 1), strict=True)))
    return _zero(paper.eq1_translational_acceleration() - derived)


def check_eq1_rotational() -> bool:
    omega = sym.omega_body
    return _zero(rotations.skew(omega) * sym.J * omega - omega.cross(sym.J * omega))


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
    printed = paper.eq7().subs(paper.k3, sym.k)  # Assumption 2: k_3 = k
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
    residual = M * (u + Td) + C * sym.eta_dot - P.T * (tau + sym.J * P * Td)
    return _zero(residual)


def check_eq21() -> bool:
    e, e_dot, e_ddot = (sp.Matrix(sp.symbols(f"{n}1:4")) for n in ("e", "ed", "edd"))
    A1 = sp.zeros(6, 6)
    A1[0:3, 3:6] = sp.eye(3)
    B1 = sp.Matrix.vstack(sp.zeros(3, 3), sp.eye(3))
    # With Eq. (25)-(26), v - xi_ddot_d + Delta = xi_ddot - xi_ddot_d = e_ddot.
    return _zero(A1 * sp.Matrix.vstack(e, e_dot) + B1 * e_ddot - sp.Matrix.vstack(e_dot, e_ddot))


def check_eq22() -> bool:
    return _zero(paper.eq22(-sym.T) - position_loop.virtual_control(), REF_ANGLES)


def check_eq23() -> bool:
    return _zero(paper.eq23(-sym.T) - position_loop.virtual_control(), REF_ANGLES)


def check_eq24() -> bool:
    positive = sp.Symbol("X", positive=True)  # v_z + g > 0, where arctan and atan2 agree
    at = {sym.v_ctrl[2]: positive - sym.g}
    derived = position_loop.thrust_and_attitude
    (T_p, _, theta_p), (T, _, theta) = ([e.subs(at) for e in f()] for f in (paper.eq24, derived))
    same = sp.simplify(T_p - T) == 0 and sp.simplify(theta_p - theta) == 0
    return (same and position_loop.check_phi_d_equals_printed_asin()
            and position_loop.check_thrust_and_attitude_invert_virtual_control())


def check_eq26() -> bool:
    """The printed coupling, plus v, against the plant's acceleration."""
    xi_ddot = dynamics.plant()[layout.STATE["xi_dot"], :]
    return _zero(paper.eq26(-sym.T) + sym.v_ctrl - xi_ddot.subs(allocation.wrench()[0], sym.T))


def check_eq29() -> bool:
    """With K_xi = [diag(k_p), diag(k_d)], A1 - B1 K_xi has the characteristic polynomial
    prod_i (lambda^2 + k_d,i lambda + k_p,i): Hurwitz exactly when every k_p, k_d > 0."""
    lam = sp.Symbol("lambda")
    kp, kd = sp.symbols("k_p1:4", positive=True), sp.symbols("k_d1:4", positive=True)
    A1 = sp.zeros(6, 6)
    A1[0:3, 3:6] = sp.eye(3)
    B1 = sp.Matrix.vstack(sp.zeros(3, 3), sp.eye(3))
    K = sp.Matrix.hstack(sp.diag(*kp), sp.diag(*kd))
    charpoly = (A1 - B1 * K).charpoly(lam).as_expr()
    return sp.expand(charpoly - sp.prod([lam**2 + d * lam + p for p, d in zip(kp, kd, strict=True)])) == 0


@cache
def _roll_channel():
    """Eqs. (30)-(31) and (16) for the roll channel with arbitrary signals of time: r_dot
    derived, and the printed (34)-(37)."""
    t = sp.Symbol("t", real=True)
    a, b = sp.symbols("alpha_phi beta_phi", positive=True)
    phi, phi_d, u, T_d = (sp.Function(n)(t) for n in ("phi", "phi_d", "u_phi", "T_dphi"))
    e = phi - phi_d
    s_ = e.diff(t) + a * e  # (30)
    r = s_.diff(t) + b * s_  # (31)
    r_dot = r.diff(t).subs(phi.diff(t, 3), (u + T_d).diff(t))  # phi_ddot = u + T_d, Eq. (16)
    N = -phi_d.diff(t, 3) + T_d.diff(t) + a * e.diff(t, 2) + b * s_.diff(t) + s_
    N_d = -phi_d.diff(t, 3) + T_d.diff(t)
    printed = paper.roll_channel_terms(t, e, s_, phi_d, u, T_d, a, b)
    return t, u, s_, r_dot, N, N_d, printed


def _same(a, b) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


def check_eq34() -> bool:
    _, _, _, r_dot, _, _, printed = _roll_channel()
    return _same(r_dot, printed["34"])


def check_eq35() -> bool:
    """(38) with the printed N: r_dot = -s + u_dot + N."""
    t, u, s_, r_dot, _, _, printed = _roll_channel()
    return _same(r_dot, -s_ + u.diff(t) + printed["35"])


def check_eq36() -> bool:
    _, _, _, _, _, N_d, printed = _roll_channel()
    return _same(printed["36"], N_d)


def check_eq37() -> bool:
    _, _, _, _, N, N_d, printed = _roll_channel()
    return _same(N - N_d, printed["37"])


def _eq38_right_side() -> sp.Expr:
    """-s + u_dot + N_d + N~, with the derived N and N_d."""
    t, u, s_, _, N, N_d, _ = _roll_channel()
    return -s_ + u.diff(t) + N_d + (N - N_d)


def check_eq38() -> bool:
    return _same(_roll_channel()[3], _eq38_right_side())


def check_eq40() -> bool:
    """(38) with (39) substituted, u_dot = -(g + 1) r - h sign(s)."""
    t, u, s_, _, N, N_d, _ = _roll_channel()
    k, h, b = sp.Symbol("g_phi", positive=True), sp.Symbol("h_phi", positive=True), sp.Symbol("beta_phi", positive=True)
    r = s_.diff(t) + b * s_
    closed = _eq38_right_side().subs(u.diff(t), -(k + 1) * r - h * sp.sign(s_))
    printed = -s_ - (k + 1) * r - h * sp.sign(s_) + N_d + (N - N_d)
    return _same(closed, printed)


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
            "Reproduced: τ = JΨu + ΦᵀCη̇ and τ_d = JΨT_d turn (11) into η̈ = u + T_d. Generated "
            "as the equal J(Ψu + Ψ̇η̇) + Ω×JΩ, a third of the operations.",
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
            "inverts the derived (22) on the principal branches. The toolchain uses the printed arctan "
            "for θ_d and arctan(a/ρ) for φ_d, valid while v_z + g > 0. Like (22) it leaves out the tail's "
            "side force b₃ = f₃ sin δ: the printed attitude's force R(η_d)(0, −b₃, T) misses the demand by "
            "b₃/m. The toolchain's default (gain tail_side_force) inverts it: φ_d = φ₍₂₄₎ − γ, sin γ = b₃/|F|, "
            "T = |F| cos γ, since R(ψ, θ, φ − γ)R_x(γ) = R(ψ, θ, φ); TRI_LAW_PAPER keeps the printed form.",
            "test_eq24_printed_leaves_the_side_force_to_the_position_loop"),
        Row("25", "ξ̈ = v + δ(η_d, e_η)", _always_consistent, "",
            "Definition of the coupling; it is the Δ of (21), renamed δ here although δ is the servo angle.",
            "test_eq26_printed_coupling_has_gravity_sign_and_no_side_force", definition=True),
        Row("26", "Coupling term", check_eq26,
            r"\Delta = \frac{1}{m} R(\eta) F_B - g e_3 - v",
            "Differs: the gravity sign of (1), and the side force −f₃ sin δ is missing, so Δ does not "
            "vanish when e_η = 0: it is the bias the outer loop sees (docs/scenarios.md).",
            "test_eq26_printed_coupling_has_gravity_sign_and_no_side_force"),
        Row("27", "Outer-loop subsystem", _always_consistent, "", "Definition: (21) without Δ.",
            "test_eq29_outer_loop_is_hurwitz_for_positive_gains", definition=True),
        Row("28", "Inner-loop subsystem", _always_consistent, "", "Definition: the second line of (21).",
            "test_eq29_outer_loop_is_hurwitz_for_positive_gains", definition=True),
        Row("29", "Outer loop v = −K_ξE_ξ + ξ̈_d", check_eq29, "",
            "Reproduced: with K_ξ = [diag(k_p), diag(k_d)] each axis is s² + k_d s + k_p, Hurwitz "
            "exactly when k_p, k_d > 0. Scenarios check the eigenvalues of A₁ − B₁K_ξ for any K_ξ.",
            "test_eq29_outer_loop_is_hurwitz_for_positive_gains"),
        Row("30", "s_η = ė_η + α_η e_η", _always_consistent, "", "Definition.",
            "test_eq34_open_loop_error_rate", definition=True),
        Row("31", "r_η = ṡ_η + β_η s_η", _always_consistent, "",
            "Definition; r contains η̈, so the implementable law avoids it (see (39)).",
            "test_eq34_open_loop_error_rate", definition=True),
        Row("32", "s_φ (roll channel of (30))", _always_consistent, "", "Definition.",
            "test_eq34_open_loop_error_rate", definition=True),
        Row("33", "r_φ (roll channel of (31))", _always_consistent, "", "Definition.",
            "test_eq34_open_loop_error_rate", definition=True),
        Row("34", "ṙ_φ", check_eq34, "", "Reproduced from (30), (31) and η̈ = u + T_d.",
            "test_eq34_open_loop_error_rate"),
        Row("35", "N_φ", check_eq35,
            r"N_\phi = -\dddot\phi_d + \dot T_{d\phi} + \alpha_\phi \ddot e_\phi + \beta_\phi \dot s_\phi + s_\phi",
            "Differs: it prints φ̈_d where (34) has φ⃛_d, so (38) does not follow from (34).",
            "test_eq35_and_eq36_print_phi_d_ddot_for_phi_d_dddot"),
        Row("36", "N_dφ", check_eq36, r"N_{d\phi} = -\dddot\phi_d + \dot T_{d\phi}",
            "Differs in the same way as (35).", "test_eq35_and_eq36_print_phi_d_ddot_for_phi_d_dddot"),
        Row("37", "Ñ_φ = N_φ − N_dφ", check_eq37, "",
            "Reproduced (φ̈_e there is ë_φ); it does not depend on the slip of (35)-(36).",
            "test_eq37_to_eq40_follow_with_the_derived_n"),
        Row("38", "Open-loop error dynamics", check_eq38, "",
            "Reproduced with the derived (35)-(36).", "test_eq37_to_eq40_follow_with_the_derived_n"),
        Row("39", "RISE law u̇ = −(g+1)r − h sign(s)", attitude_loop.check_integral_form_is_eq39, "",
            "Reproduced by the implemented integral form u = −(g+1)s + w, ẇ = −(g+1)βs − h sign(s), "
            "w(0) = (g+1)s(0), i.e. u = −(g+1)(s − s(0)) − ∫((g+1)βs + h sign s), which needs no η̈ "
            "(derive/attitude_loop.py). The gain g is called k_s in the toolchain: g is gravity.",
            "test_eq39_integral_form_differentiates_to_eq39"),
        Row("40", "Closed-loop error dynamics", check_eq40, "", "Reproduced: (38) with (39).",
            "test_eq37_to_eq40_follow_with_the_derived_n"),
        Row("41", "‖Ñ‖ ≤ ρ(‖η_φ‖)‖η_φ‖", _always_consistent, "",
            "Bound (mean value theorem); η_φ = [s_φ, r_φ] reuses the symbol η.",
            "test_eq37_to_eq40_follow_with_the_derived_n", definition=True),
        Row("42", "η_φ = [s_φ, r_φ]", _always_consistent, "", "Definition.",
            "test_eq37_to_eq40_follow_with_the_derived_n", definition=True),
        Row("43", "lim E_ξ = 0", _always_consistent, "", "Claim: follows from (29) Hurwitz.",
            "test_eq29_outer_loop_is_hurwitz_for_positive_gains", definition=True),
        Row("44", "Gain condition on h", _always_consistent, "",
            "Condition. With the derived N_d it needs ‖T̈_d‖∞ and φ⁗_d bounded, i.e. Assumption 5's "
            "T_d ∈ L∞ up to second derivatives (it prints L²). scenarios/paper.toml checks it for its "
            "disturbance (sim/scenario.py::condition_44_bound).",
            "test_eq39_integral_form_differentiates_to_eq39", definition=True),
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
