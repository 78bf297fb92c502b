"""The model layer's exported functions: what ``codegen`` turns into C.

Each spec names the C function (without the ``tri_`` prefix), the equation it implements, its
input ports after the parameter struct and its output ports (derive.ports: each with the symbols or
expressions of its fields).  Matrices are flattened row-major.  Every generated function takes the
run-time parameters (PARAMS, struct tri_params) first.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from tririse.airframes.tricopter import tables
from tririse.core import layout

from . import allocation, dynamics, ports, rotations
from . import symbols as sym

#: ``const tri_params *p``, the first argument of every generated function: the run-time parameters.
PARAMS = ports.struct_input("p", "tri_params", tables.PARAM_FIELDS, "vehicle parameters", sym.PARAM_SYMBOLS)


class SpecError(ValueError):
    """A FunctionSpec whose ports do not bind its symbols one to one; the message names the symbol."""


@dataclass(frozen=True)
class FunctionSpec:
    """One generated function.  Declaring it checks that each input symbol is bound to one field and that
    every symbol its bindings and outputs use is bound (SpecError names the symbol)."""

    name: str
    eq: str
    doc: str
    inputs: tuple[ports.Port, ...]  # after PARAMS
    outputs: tuple[ports.Port, ...]
    #: (symbols, expressions) bound in order before the outputs are built: the outputs and later
    #: bindings may use the symbols, so shared stages stay shared in the SX graph.
    bindings: tuple[tuple[sp.Matrix, sp.Matrix], ...] = ()
    #: The C function returns TRI_ERR_NUMERIC when an output is not finite.
    checked: bool = False
    #: Only the static tri_<name>_body of tricopter.c, for its own callers: not declared in the header (its
    #: output is laid out by an enum of tricopter.c).
    internal: bool = False

    def __post_init__(self):
        owner = _owners(self)
        unused = {s: where for s, where in owner.items() if where in _unused_fields(self)}
        read = set().union(*(e.free_symbols for port in self.outputs for e in port.entries),
                           *(e.free_symbols for _, values in self.bindings for e in values)) & set(unused)
        if read:
            raise SpecError(f"tri_{self.name}: reads {sorted({unused[s] for s in read})[0]}, which is declared unused")
        known = set(owner) - set(unused)
        for symbols, values in self.bindings:
            _bound_to_fields(self, values, known, " (nor by an earlier binding)")
            known |= set(symbols)
        _bound_to_fields(self, [e for port in self.outputs for e in port.entries], known)

    @property
    def input_symbols(self) -> tuple[sp.Matrix, ...]:
        """The symbols of each input port after PARAMS, flat in its layout order."""
        return tuple(p.entries for p in self.inputs)

    @property
    def output_exprs(self) -> tuple[sp.Matrix, ...]:
        """The expressions of each output port, flat in its layout order."""
        return tuple(p.entries for p in self.outputs)


def _owners(spec: FunctionSpec) -> dict[sp.Symbol, str]:
    """The field (port.field) each input symbol of ``spec`` is bound to, each symbol to one field."""
    owner: dict[sp.Symbol, str] = {}
    for port in (PARAMS, *spec.inputs):
        at = layout.layout_slices(port.fields)
        for field in port.fields:
            where = f"{port.name}.{field.name}"
            for s in port.entries[at[field.name].start:at[field.name].stop]:
                if not isinstance(s, sp.Symbol):
                    raise SpecError(f"tri_{spec.name}: input field {where} is bound to {s}, not to a symbol")
                if s in owner:
                    raise SpecError(f"tri_{spec.name}: symbol {s} is bound to {owner[s]} and to {where}")
                owner[s] = where
    return owner


def _unused_fields(spec: FunctionSpec) -> set[str]:
    """The input fields (port.field) ``spec`` declares unused: their placeholder symbols must not be read."""
    return {f"{port.name}.{name}" for port in spec.inputs for name in port.unused}


def _bound_to_fields(spec: FunctionSpec, exprs, known: set, note: str = "") -> None:
    """Raise, naming them, if ``exprs`` use symbols outside ``known``."""
    free = set().union(*(e.free_symbols for e in exprs)) - known
    if free:
        raise SpecError(f"tri_{spec.name}: symbols {sorted(map(str, free))} are bound to no field of its inputs{note}")


def model_functions() -> tuple[FunctionSpec, ...]:
    eta = ports.array("eta", "rad", "Euler angles (phi, theta, psi)", sym.eta)
    f = ports.array("f", "N", "rotor thrusts f1, f2, f3", sym.f_rotor)
    delta = ports.scalar("delta", "rad", "tail servo angle", sym.delta)
    state = ports.array("x", "SI", "state [xi, xi_dot, eta, omega_body]", sym.x_state)

    wrench = "thrust along +z_B and body torque"
    inverse_f, inverse_delta = allocation.wrench_inverse()
    force_body, torque_body = allocation.force_torque_body()
    return (
        FunctionSpec("rotation", "Eq. (1)", "R_inertial_body(eta): maps body vectors to {I}",
                     (eta,),
                     (ports.array("R", "-", "rotation matrix {B} -> {I}, row-major", rotations.R_inertial_body()),)),
        FunctionSpec("mass_matrix", "Eq. (12)", "M(eta) = Psi^T J Psi",
                     (eta,), (ports.array("M", "kg m^2", "row-major", dynamics.mass_matrix()),)),
        FunctionSpec("coriolis", "Eq. (13)", "C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi",
                     (eta, ports.array("eta_dot", "rad/s", "Euler angle rates", sym.eta_dot)),
                     (ports.array("C", "kg m^2/s", "row-major", dynamics.coriolis_matrix()),)),
        FunctionSpec("wrench", "Eq. (3)", "rotor thrusts and servo angle -> w = [T, tau_phi, tau_theta, tau_psi]",
                     (f, delta), (ports.array("wrench", "N, N m", wrench, allocation.wrench()),)),
        FunctionSpec("wrench_inverse", "Eq. (3), inverted exactly",
                     "w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle",
                     (ports.array("wrench", "N, N m", wrench, sp.Matrix([sym.T, *sym.tau])),),
                     (ports.array("f", "N", "rotor thrusts f1, f2, f3", inverse_f),
                      ports.scalar("delta", "rad", "tail servo angle", inverse_delta)), checked=True),
        FunctionSpec("dynamics", "Eqs. (1), (3), (8)", "6-DOF plant x_dot = f(x, f, delta, tau_d)",
                     (state, f, delta, ports.array("tau_d", "N m", "disturbance torque in {B}", sym.tau_d)),
                     (ports.array("xdot", "SI", "state derivative", dynamics.plant()),)),
        FunctionSpec("rotor_forces", "Eq. (3), as vectors",
                     "rotor thrusts and servo angle -> body force F_B (with the tail's side force) and torque",
                     (f, delta), (ports.array("F_B", "N", "rotor force in {B}", force_body),
                                      ports.array("tau_B", "N m", "rotor torque in {B}", torque_body))),
        FunctionSpec("rigid_body", "Eqs. (1), (8)", "rigid body x_dot = f(x, F_B, tau_B) under a body wrench",
                     (state, ports.array("F_B", "N", "body force in {B}", sym.force_body),
                      ports.array("tau_B", "N m", "body torque in {B}", sym.torque_body)),
                     (ports.array("xdot", "SI", "state derivative",
                                  dynamics.rigid_body(sym.force_body, sym.torque_body)),)),
    )
