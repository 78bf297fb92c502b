"""The controller's exported functions, Eqs. (15), (18), (24), (29)-(39): what ``codegen`` turns
into C beside the model layer.

tri_controller_step (codegen/templates/tricopter.in.c) calls them in this order each step:
``position_loop`` (outer loop and reference attitude), ``attitude_error`` (s of Eq. 30; on the first
step it also gives s0), ``attitude_loop`` (RISE law, torque map, exact inverse allocation), then
advances the RISE integrator nu by forward Euler.  The stages are separate functions because s0
must be taken between the second and the third.
"""
from __future__ import annotations

import sympy as sp

from . import allocation, attitude_loop, position_loop
from . import symbols as s
from .model import Arg, FunctionSpec, struct_arg

GAINS = struct_arg("gains", "tri_gains", s.GAIN_FIELDS, "controller gains")
MEASUREMENT = struct_arg("y", "tri_measurement", s.STATE_FIELDS, "measured state (xi, xi_dot, eta, omega_body)")
REFERENCE = struct_arg("r", "tri_reference", s.REFERENCE_FIELDS, "position and yaw reference with derivatives")


def _vec(name: str, unit: str, doc: str, size: int = 3) -> Arg:
    return Arg(name, size, unit, doc)


def controller_functions() -> tuple[FunctionSpec, ...]:
    T, phi_d, theta_d = position_loop.thrust_and_attitude()
    u, nu_dot = attitude_loop.rise_law()
    inverse_f, inverse_delta = allocation.wrench_inverse()
    thrust = Arg("T", 1, "N", "thrust demand along +z_B", scalar=True)
    side = Arg("side_force", 1, "N", "the tail's side force f3 sin(delta) along -y_B", scalar=True)
    eta_d = _vec("eta_d", "rad", "reference attitude (phi_d, theta_d, psi_d)")
    eta_d_dot = _vec("eta_d_dot", "rad/s", "reference attitude rates")
    s_eta = _vec("s", "rad/s", "filtered attitude error s_eta, Eq. (30)")
    return (
        FunctionSpec(
            "position_loop", "Eqs. (29), (24) and d(24)/dt",
            "outer loop: thrust demand and reference attitude with its rates; side_force is the "
            "previous step's (0 at the first)",
            (GAINS, MEASUREMENT, REFERENCE, side), (thrust, eta_d, eta_d_dot),
            (s.gains, s.x_state, s.reference, sp.Matrix([s.side_force])),
            (sp.Matrix([s.T]), s.eta_d, position_loop.reference_attitude_rates()),
            bindings=((s.v_ctrl, position_loop.outer_loop()),
                      (sp.Matrix([s.T, s.phi_d, s.theta_d]), sp.Matrix([T, phi_d, theta_d])),
                      (s.v_ctrl_dot, position_loop.virtual_control_rate()))),
        FunctionSpec(
            "attitude_error", "Eqs. (18), (30)", "attitude error (yaw wrapped to (-pi, pi]) and s_eta",
            (GAINS, MEASUREMENT, eta_d, eta_d_dot),
            (_vec("e", "rad", "attitude error e_eta = eta - eta_d"), s_eta),
            (s.gains, s.x_state, s.eta_d, s.eta_d_dot),
            (attitude_loop.attitude_error(), attitude_loop.filtered_error())),
        FunctionSpec(
            "attitude_loop", "Eqs. (39), (15), (3) inverted",
            "RISE law, feedback-linearising torque and exact inverse allocation",
            (GAINS, MEASUREMENT, s_eta, _vec("s0", "rad/s", "s_eta at the first step (0 for the PD law)"),
             _vec("nu", "rad/s^2", "RISE integrator state (0 for the PD law)"), thrust),
            (_vec("u", "rad/s^2", "eta_ddot demand u of Eq. (16)"),
             _vec("tau", "N m", "body torque demand"), _vec("f", "N", "rotor thrusts f1, f2, f3"),
             Arg("delta", 1, "rad", "tail servo angle", scalar=True),
             _vec("nu_dot", "rad/s^3", "derivative of the RISE integrator state"), side),
            (s.gains, s.x_state, s.s_eta, s.s_eta0, s.nu, sp.Matrix([s.T])),
            (s.u_ctrl, s.tau, inverse_f, sp.Matrix([inverse_delta]), nu_dot,
             sp.Matrix([allocation.linear_inverse()[3]])),
            bindings=((s.u_ctrl, u), (s.tau, attitude_loop.torque_map()))),
    )
