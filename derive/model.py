"""The model layer's exported functions: what ``codegen`` turns into C.

Each spec names the C function (without the ``tri_`` prefix), the equation it implements, its
inputs after the parameter struct and its outputs.  Matrices are flattened row-major.
Every generated function takes the run-time parameter vector (derive.symbols.PARAMS) first.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from tririse.core import layout
from . import allocation, dynamics, rotations
from . import symbols as sym


@dataclass(frozen=True)
class Arg:
    name: str
    size: int
    unit: str
    doc: str
    scalar: bool = False  # passed by value (input) or through a pointer (output) in C
    struct: str = ""  # C struct type of a pointer input whose members are the fields below
    fields: tuple[layout.Field, ...] = ()


def struct_arg(name: str, ctype: str, fields: tuple[layout.Field, ...], doc: str) -> Arg:
    """A struct argument: an input passed as ``const <ctype> *name`` and read member by member in
    layout order, or an output passed as ``<ctype> *name`` whose tri_real members are written."""
    return Arg(name, layout.layout_size(fields), "SI", doc, struct=ctype, fields=fields)


@dataclass(frozen=True)
class FunctionSpec:
    name: str
    eq: str
    doc: str
    inputs: tuple[Arg, ...]
    outputs: tuple[Arg, ...]
    input_symbols: tuple[sp.Matrix, ...]
    output_exprs: tuple[sp.Matrix, ...]
    #: (symbols, expressions) bound in order before the outputs are built: the outputs and later
    #: bindings may use the symbols, so shared stages stay shared in the SX graph.
    bindings: tuple[tuple[sp.Matrix, sp.Matrix], ...] = ()
    #: The C function returns TRI_ERR_NUMERIC when an output is not finite.
    checked: bool = False


def flat(mat: sp.Matrix) -> sp.Matrix:
    """Row-major flattening to a column (C arrays of matrices are row-major)."""
    return sp.Matrix(list(mat))


def model_functions() -> tuple[FunctionSpec, ...]:
    eta = Arg("eta", 3, "rad", "Euler angles (phi, theta, psi)")
    f = Arg("f", 3, "N", "rotor thrusts f1, f2, f3")
    delta = Arg("delta", 1, "rad", "tail servo angle", scalar=True)
    inverse_f, inverse_delta = allocation.wrench_inverse()
    return (
        FunctionSpec("rotation", "Eq. (1)", "R_inertial_body(eta): maps body vectors to {I}",
                     (eta,), (Arg("R", 9, "-", "rotation matrix {B} -> {I}, row-major"),),
                     (sym.eta,), (flat(rotations.R_inertial_body()),)),
        FunctionSpec("mass_matrix", "Eq. (12)", "M(eta) = Psi^T J Psi",
                     (eta,), (Arg("M", 9, "kg m^2", "row-major"),),
                     (sym.eta,), (flat(dynamics.mass_matrix()),)),
        FunctionSpec("coriolis", "Eq. (13)", "C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi",
                     (eta, Arg("eta_dot", 3, "rad/s", "Euler angle rates")),
                     (Arg("C", 9, "kg m^2/s", "row-major"),),
                     (sym.eta, sym.eta_dot), (flat(dynamics.coriolis_matrix()),)),
        FunctionSpec("wrench", "Eq. (3)", "rotor thrusts and servo angle -> w = [T, tau_phi, tau_theta, tau_psi]",
                     (f, delta), (Arg("wrench", 4, "N, N m", "thrust along +z_B and body torque"),),
                     (sym.f_rotor, sp.Matrix([sym.delta])), (allocation.wrench(),)),
        FunctionSpec("wrench_inverse", "Eq. (3), inverted exactly",
                     "w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle",
                     (Arg("wrench", 4, "N, N m", "thrust along +z_B and body torque"),),
                     (f, Arg("delta", 1, "rad", "tail servo angle", scalar=True)),
                     (sp.Matrix([sym.T, *sym.tau]),), (inverse_f, sp.Matrix([inverse_delta])), checked=True),
        FunctionSpec("dynamics", "Eqs. (1), (3), (8)", "6-DOF plant x_dot = f(x, f, delta, tau_d)",
                     (Arg("x", layout.N_STATE, "SI", "state [xi, xi_dot, eta, omega_body]"), f, delta,
                      Arg("tau_d", 3, "N m", "disturbance torque in {B}")),
                     (Arg("xdot", layout.N_STATE, "SI", "state derivative"),),
                     (sym.x_state, sym.f_rotor, sp.Matrix([sym.delta]), sym.tau_d), (dynamics.plant(),)),
        FunctionSpec("rotor_forces", "Eq. (3), as vectors",
                     "rotor thrusts and servo angle -> body force F_B (with the tail's side force) and torque",
                     (f, delta), (Arg("F_B", 3, "N", "rotor force in {B}"), Arg("tau_B", 3, "N m", "rotor torque in {B}")),
                     (sym.f_rotor, sp.Matrix([sym.delta])), allocation.force_torque_body()),
        FunctionSpec("rigid_body", "Eqs. (1), (8)", "rigid body x_dot = f(x, F_B, tau_B) under a body wrench",
                     (Arg("x", layout.N_STATE, "SI", "state [xi, xi_dot, eta, omega_body]"),
                      Arg("F_B", 3, "N", "body force in {B}"), Arg("tau_B", 3, "N m", "body torque in {B}")),
                     (Arg("xdot", layout.N_STATE, "SI", "state derivative"),),
                     (sym.x_state, sym.force_body, sym.torque_body), (dynamics.rigid_body(sym.force_body, sym.torque_body),)),
    )
