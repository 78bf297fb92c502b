"""Rotor and servo allocation: Eqs. (3)-(7) of Hao et al., from the rotor
geometry, and the exact closed-form inverse that the paper does not give.

The geometry (rotor positions, spins, the servo's axis) is the airframe's: airframes/tricopter/geometry.py
(docs/conventions.md).  Every rotor's reaction torque on the body is mu_i = k f_i along -sigma_i n_i.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from tririse.airframes.tricopter.allocation_entries import (
    ENTRIES,
    PITCH_A,
    PITCH_B,
    PITCH_U,
    REDUCED_ROWS,
    ROWS,
    VARIABLES,
    YAW_A,
    YAW_B,
    YAW_U,
    Entry,
)
from tririse.airframes.tricopter.geometry import ROTORS

from . import symbols as sym
from .rotations import elementary_rotation

#: Spin direction of each propeller along its thrust axis (+1: anticlockwise seen from above).
SPIN = tuple(r.spin for r in ROTORS)

#: Horizontal (a) and lateral (b) components of the tail rotor's thrust: f_3 cos(delta), f_3 sin(delta).
tail_a, tail_b = sp.symbols("a_3 b_3", real=True)


def rotor_positions() -> list[sp.Matrix]:
    """Eq. (3), its geometry: positions r_i [m] of the three rotors in {B} (airframes.tricopter.geometry)."""
    return [sp.Matrix([sym.of_params(x) for x in r.position]) for r in ROTORS]


def rotor_axes(delta: sp.Expr) -> list[sp.Matrix]:
    """Eq. (3), its geometry: unit thrust axes n_i in {B}; the servo's rotor's is e_3 turned by the servo angle
    ``delta`` [rad] about its axis (airframes.tricopter.geometry)."""
    e3 = sp.Matrix([0, 0, 1])
    return [e3 if r.servo_axis is None else elementary_rotation(r.servo_axis, delta) * e3 for r in ROTORS]


def _wrench_from_rotor_forces(forces: list[sp.Matrix]) -> tuple[sp.Matrix, sp.Matrix]:
    """Total force [N] and torque [N m] in {B} of rotor force vectors ``forces`` (one per rotor).

    The reaction torque of rotor i is k |f_i| along -sigma_i n_i, i.e. -sigma_i k times its
    force vector, which keeps the result linear in the force vectors.
    """
    force = sp.zeros(3, 1)
    torque = sp.zeros(3, 1)
    for r, F, sigma in zip(rotor_positions(), forces, SPIN, strict=True):
        force += F
        torque += r.cross(F) - sigma * sym.k * F
    return force, torque


@cache
def force_torque_body() -> tuple[sp.Matrix, sp.Matrix]:
    """Eq. (3) as vectors: total rotor force F_B [N] and torque tau [N m] in {B} for thrusts f_i [N] and servo
    angle delta [rad].  F_B = (0, -f_3 sin(delta), T), including the tail's side force."""
    forces = [fi * n for fi, n in zip(sym.f_rotor, rotor_axes(sym.delta), strict=True)]
    force, torque = _wrench_from_rotor_forces(forces)
    return force.applyfunc(sp.expand), torque.applyfunc(sp.expand)


@cache
def wrench() -> sp.Matrix:
    """Eq. (3) with Assumptions 1-2: w = [T, tau_phi, tau_theta, tau_psi] of (f_1, f_2, f_3, delta).

    T [N] is the thrust along +z_B (the paper's F = -T); tau [N m] is the body torque.
    """
    force, torque = force_torque_body()
    return sp.Matrix([force[2], *torque])


@cache
def wrench_simplified() -> sp.Matrix:
    """Eq. (7): the paper's simplified wrench, Eq. (3) with sin(delta) = 0 (Assumption 3).

    It depends on f_3 and delta only through f_3 cos(delta), so it has rank 3 and no inverse:
    the yaw torque f_3 sin(delta) l_3 of the tilted tail is what it loses.
    """
    return wrench().subs(sp.sin(sym.delta), 0)


@cache
def _tail_linear_wrench() -> sp.Matrix:
    """The wrench as a linear function of (f_1, f_2, a_3, b_3), the tail thrust split into its
    z_B component a_3 = f_3 cos(delta) and its -y_B component b_3 = f_3 sin(delta)."""
    n1, n2, _ = rotor_axes(sym.delta)
    forces = [sym.f_rotor[0] * n1, sym.f_rotor[1] * n2, sp.Matrix([0, -tail_b, tail_a])]
    force, torque = _wrench_from_rotor_forces(forces)
    return sp.Matrix([force[2], *torque]).applyfunc(sp.expand)


@cache
def linear_inverse() -> sp.Matrix:
    """Eq. (3) inverted, linear part: (f_1, f_2, a_3, b_3) [N] of the wrench (T, tau): the solution of
    w = A (f_1, f_2, a_3, b_3), a_3 = f_3 cos(delta), b_3 = f_3 sin(delta) (the tail's side force along -y_B)."""
    return allocation_matrix().LUsolve(sp.Matrix([sym.T, *sym.tau])).applyfunc(sp.factor)


@cache
def wrench_inverse() -> tuple[sp.Matrix, sp.Expr]:
    """Eq. (3) inverted exactly: (T, tau) -> (f_1, f_2, f_3, delta), without Assumption 3.

    The wrench is linear in (f_1, f_2, a_3, b_3); solving that 4x4 system and taking
    f_3 = sqrt(a_3^2 + b_3^2), delta = atan2(b_3, a_3) inverts it exactly.  The system's
    determinant is -2 l cos(alpha) (l3 (l sin(alpha) + l3) + 2 k^2), never zero for
    alpha in (0, pi/2): it is always solvable.  a_3 and b_3 share the positive denominator
    D = 2 k^2 + l l3 sin(alpha) + l3^2, which cancels in atan2 and leaves the square root.
    """
    f1, f2, a3, b3 = linear_inverse()
    (num_a, den_a), (num_b, den_b) = sp.fraction(a3), sp.fraction(b3)
    if sp.expand(den_a - den_b) != 0:
        raise RuntimeError("derivation: the tail thrust components no longer share a denominator")
    f3 = sp.sqrt(sp.expand(num_a) ** 2 + sp.expand(num_b) ** 2) / den_a
    return sp.Matrix([f1, f2, f3]), sp.atan2(sp.expand(num_b), sp.expand(num_a))


@cache
def inverse_matrix() -> sp.Matrix:
    """Eq. (3) inverted, linear part: A^-1 [1/m, 1/N...]: (f_1, f_2, a_3, b_3) = A^-1 (T, tau).  It depends on
    the parameters only, so the controller computes it once (tri_controller_init); two entries are structurally
    zero."""
    return allocation_matrix().inv().applyfunc(sp.factor)


def linear_inverse_with(A_inv: sp.Matrix) -> sp.Matrix:
    """Eq. (3) inverted, linear part: (f_1, f_2, a_3, b_3) = A_inv (T, tau) for a run-time matrix A_inv, keeping
    the structural zeros of ``inverse_matrix``."""
    zeros = inverse_matrix()
    structured = sp.Matrix(4, 4, lambda i, j: 0 if zeros[i, j] == 0 else A_inv[i, j])
    return structured * sp.Matrix([sym.T, *sym.tau])


#: The front motors' collective and differential thrust, u = f_1 + f_2 and v = f_1 - f_2 [N].
sum_front, diff_front = sp.symbols("u v", real=True)


@cache
def reduced_rows() -> sp.Matrix:
    """Eq. (3) in the variables of the saturating allocation (u, v, a_3, b_3) [N]: the wrench rows
    with f_1 = (u + v) / 2, f_2 = (u - v) / 2.  By the mirror symmetry of the front motors,
    tau_phi depends on v alone and T, tau_theta, tau_psi on (u, a_3, b_3) alone, and T not on b_3
    (the side force is horizontal): ``matrix_entries``.  tri_controller_step's allocation
    is built on this: roll fixes v, and the other three rows act on u and the tail's thrust."""
    at = {sym.f_rotor[0]: (sum_front + diff_front) / 2, sym.f_rotor[1]: (sum_front - diff_front) / 2}
    return _tail_linear_wrench().subs(at, simultaneous=True).applyfunc(sp.expand)


def matrix_entries() -> tuple[Entry, ...]:
    """Not in the paper: the entries of ``allocation_matrix`` that tri_controller_step's allocation reads
    (airframes.tricopter.allocation_entries), once the structure of ``reduced_rows`` it relies on is checked: each row
    is the sum of its declared coefficients (airframes.tricopter.allocation_entries.REDUCED_ROWS: 0, 1 or an entry of
    A) times (u, v, a_3, b_3), and each entry has its declared sign for alpha in (0, pi/2).  Raises RuntimeError
    naming the row, the variable and the entry where the derivation says otherwise."""
    A = allocation_matrix()
    variables = dict(zip(VARIABLES, (sum_front, diff_front, tail_a, tail_b), strict=True))
    # alpha in (0, pi/2) (airframes.tricopter.tables' rule): its sine and cosine are positive
    trig = {sp.sin(sym.alpha): sp.Symbol("sin_alpha", positive=True),
            sp.cos(sym.alpha): sp.Symbol("cos_alpha", positive=True)}
    for row_name, row in zip(ROWS, reduced_rows(), strict=True):
        declared = REDUCED_ROWS[row_name]
        for var_name, coefficient in declared.items():
            got = sp.expand(sp.diff(row, variables[var_name]))
            entry = f" (TRI_A_{coefficient.name}, A[{coefficient.index}])" if isinstance(coefficient, Entry) else ""
            want = A[coefficient.at] if isinstance(coefficient, Entry) else coefficient
            if isinstance(coefficient, Entry) and got == 0:
                raise RuntimeError(f"derivation: {row_name}'s coefficient of {var_name}{entry} is structurally 0")
            if sp.expand(got - want) != 0:
                raise RuntimeError(f"derivation: {row_name}'s coefficient of {var_name}{entry} is {got}, not {want}")
            sign = coefficient.sign if isinstance(coefficient, Entry) else 0
            if sign and not (sign * got.subs(trig)).is_positive:
                raise RuntimeError(f"derivation: {row_name}'s coefficient of {var_name}{entry}, {got}, "
                                   f"is not {'positive' if sign > 0 else 'negative'}")
        rest = row - sum(sp.diff(row, variables[v]) * x for v, x in variables.items())
        if sp.expand(rest) != 0:
            raise RuntimeError(f"derivation: {row_name} is not linear in {', '.join(VARIABLES)}: {rest} is left")
    return ENTRIES


def pitch_lever(delta: sp.Expr) -> sp.Expr:
    """Not in the paper: q(delta) [m], the pitch torque of a unit tail thrust at servo angle delta,
    l3 cos(delta) - k sin(delta) (the tau_theta row at (a_3, b_3) = (cos, sin)).  It is positive while
    k tan(delta) < l3, which tri_controller_init requires of delta_max (86.3 deg for the paper's
    vehicle): then over the servo's window it is concave, its minimum at an end of the window."""
    return reduced_rows()[2].subs({sum_front: 0, tail_a: sp.cos(delta), tail_b: sp.sin(delta)})


#: a1 of ``saturation_constants``, bound as a stage: yaw1 scales the rounded a1, as the saturating allocation's
#: own a1, where sympy would fold the quotient into yaw1's product (and round yaw1 otherwise).
saturation_a1 = sp.Symbol(r"a_{1,\mathrm{alloc}}", real=True)


def saturation_constants(A: sp.Matrix) -> tuple[tuple[sp.Matrix, sp.Matrix], dict[str, sp.Expr]]:
    """Eq. (3) in the variables of ``reduced_rows``: what tri_controller_step's saturating allocation needs of the
    parameters alone (tri_controller.alloc, by the names of airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS),
    from the entries of the allocation matrix ``A`` (row-major 4x4, read by the names of
    airframes.tricopter.allocation_entries: ``allocation_matrix`` itself, or the run-time tri_allocation_matrix)
    and the limits f_max [N], delta_max [rad].  With tau_theta = PITCH_U u + PITCH_A a + PITCH_B b:

    - cos_max, sin_max [-]: cos(delta_max), sin(delta_max), the servo travel's edges;
    - rho [m] = |(PITCH_A, PITCH_B)|: the largest pitch torque of a unit tail thrust, at the servo angle
      most_delta [rad] = atan2(PITCH_B, PITCH_A), where the tail thrust f_max is (most_a, most_b) [N] =
      f_max (PITCH_A, PITCH_B) / rho;
    - (grad_a, grad_b) [N] = f_max (PITCH_U - PITCH_A, -PITCH_B) / |(PITCH_U - PITCH_A, -PITCH_B)|: f_max times
      the unit gradient of the thrust T = u + a over (a, b) at fixed pitch torque, up to sign;
    - det [m] = PITCH_A - PITCH_U: the determinant of the rows T and tau_theta in (u, a), l3 + l sin(alpha) > 0;
    - a1 [-] = -PITCH_B / det: how a moves with b at fixed thrust and pitch torque;
    - yaw1 [m] = (YAW_A - YAW_U) a1 + YAW_B: how the yaw torque moves with b there,
      l3 + 2 k^2 / (l3 + l sin(alpha)) > 0.

    Returns the stage (``saturation_a1``, a1), to be bound first (FunctionSpec.bindings), and the constants by name
    over it."""
    pitch_u, pitch_a, pitch_b = A[PITCH_U.at], A[PITCH_A.at], A[PITCH_B.at]
    rho = sp.sqrt(pitch_a**2 + pitch_b**2)
    grad_a, grad_b = pitch_u - pitch_a, -pitch_b
    grad = sp.sqrt(grad_a**2 + grad_b**2)
    det = pitch_a - pitch_u
    stage = (sp.Matrix([saturation_a1]), sp.Matrix([-pitch_b / det]))
    return stage, {
        "cos_max": sp.cos(sym.delta_max), "sin_max": sp.sin(sym.delta_max), "rho": rho,
        "most_delta": sp.atan2(pitch_b, pitch_a), "most_a": sym.f_max * pitch_a / rho,
        "most_b": sym.f_max * pitch_b / rho, "grad_a": sym.f_max * grad_a / grad, "grad_b": sym.f_max * grad_b / grad,
        "det": det, "a1": saturation_a1, "yaw1": (A[YAW_A.at] - A[YAW_U.at]) * saturation_a1 + A[YAW_B.at]}


def allocation_matrix() -> sp.Matrix:
    """Eq. (3): the 4x4 matrix A of w = A (f_1, f_2, a_3, b_3)."""
    return _tail_linear_wrench().jacobian([sym.f_rotor[0], sym.f_rotor[1], tail_a, tail_b])
