"""The controller's exported function, Eqs. (15), (18), (24), (29)-(39): what ``codegen`` turns into
C beside the model layer.

One function computes a whole step, so that CasADi's CSE shares the trigonometry of eta and psi_d
and the rotation matrices between the outer loop, the attitude error, the torque map and the
allocation.  tri_controller_step (codegen/templates/tricopter.in.c) calls it with the controller's
state and stores the updated state it returns.
"""
from __future__ import annotations

import sympy as sp

from tririse.core import layout
from . import allocation, attitude_loop, envelope, observer, position_loop
from . import symbols as sym
from .model import Arg, FunctionSpec, struct_arg

GAINS = struct_arg("gains", "tri_gains", layout.GAIN_FIELDS, "controller gains")
MEASUREMENT = struct_arg("y", "tri_measurement", layout.STATE_FIELDS, "measured state (xi, xi_dot, eta, omega_body)")
REFERENCE = struct_arg("r", "tri_reference", layout.REFERENCE_FIELDS, "position and yaw reference with derivatives")
COMMAND = struct_arg("cmd", "tri_command", layout.COMMAND_FIELDS,
                     "the command before saturation: its tri_real members (status and saturation are not written); "
                     "delta = arctan(b3 / a3), the branch a3 > 0 of the tail rotor pushing up (tri_wrench_inverse keeps "
                     "atan2)")
UPDATE = struct_arg("next", "tri_update", layout.UPDATE_FIELDS, "what the step needs to saturate, check and advance")


def _vec(name: str, unit: str, doc: str, size: int = 3) -> Arg:
    return Arg(name, size, unit, doc)


def _scalar(name: str, unit: str, doc: str) -> Arg:
    return Arg(name, 1, unit, doc, scalar=True)


def _layout(fields, exprs: dict[str, sp.Matrix]) -> sp.Matrix:
    """The expressions of a struct output stacked in its layout order, one per field."""
    if set(exprs) != {f.name for f in fields}:
        raise ValueError(f"struct output: fields {sorted(exprs)} do not match the layout")
    for f in fields:
        if len(exprs[f.name]) != f.size:
            raise ValueError(f"struct output: field {f.name} has {len(exprs[f.name])} entries, not {f.size}")
    return sp.Matrix.vstack(*(sp.Matrix(list(exprs[f.name])) for f in fields))


def controller_functions() -> tuple[FunctionSpec, ...]:
    attitude, stages = position_loop.staged_attitude(), position_loop.attitude_stages()
    u, _ = attitude_loop.rise_law()
    f1, f2, a3, b3 = allocation.linear_inverse_with(sym.A_inv)
    side = "the tail's lateral thrust b3 = f3 sin(delta) along -y_B"
    return (
        FunctionSpec(
            "allocation_inverse", "Eq. (3) inverted, linear part",
            "the matrix A^-1 with (f1, f2, f3 cos(delta), f3 sin(delta)) = A^-1 (T, tau); "
            "tri_controller_init computes it once",
            (), (Arg("A_inv", 16, "1, 1/m", "row-major 4x4"),), (),
            (sp.Matrix(list(allocation.inverse_matrix())),)),
        FunctionSpec(
            "allocation_matrix", "Eq. (3), linear part",
            "the matrix A with (T, tau) = A (f1, f2, f3 cos(delta), f3 sin(delta)); tri_controller_init computes it "
            "once for the saturating allocation",
            (), (Arg("A", 16, "1, m", "row-major 4x4"),), (),
            (sp.Matrix(list(allocation.allocation_matrix())),)),
        FunctionSpec(
            "envelope_limits", "Not in the paper: the thrust and tilt envelope (derive/envelope.py)",
            "the vertical acceleration range and tan(tilt_max) of the thrust and tilt envelope; "
            "tri_controller_init computes them once",
            (GAINS,), (Arg("limits", 3, "m/s^2, m/s^2, -", "(c_lo, c_top, tan(tilt_max))"),),
            (sym.gains,), (envelope.limits(),)),
        FunctionSpec(
            "controller_update", "Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted",
            "one controller step before saturation: disturbance observer, outer loop, envelope, reference attitude "
            "and rates, filtered error, RISE law, feedback-linearising torque, exact inverse allocation, and the next "
            "RISE and observer states",
            (GAINS, MEASUREMENT, REFERENCE, Arg("A_inv", 16, "1, 1/m", "tri_allocation_inverse of the parameters"),
             Arg("limits", 3, "m/s^2, m/s^2, -", "tri_envelope_limits of the gains"),
             _scalar("side_force", "N", f"{side}, of the previous step (0 at the first)"),
             _scalar("thrust_prev", "N", "collective thrust f1 + f2 + f3 cos(delta) of the previous command"),
             _vec("w", "rad/s^2", "RISE integrator state (0 for the PD law)"),
             _vec("z", "m/s", "observer velocity estimate (z_next of the previous step; 0 at the first)"),
             _vec("d", "m/s^2", "observer disturbance estimate (d_next of the previous step; 0 at the first)"),
             _scalar("first", "-", "1 on the first step of the RISE law, with w = 0, which sets w to (k_s + 1) s; "
                     "else 0"),
             _scalar("fresh", "-", "1 on the first step of any law, which starts the observer at z = xi_dot; else 0"),
             _scalar("dt", "s", "step period")),
            (COMMAND, UPDATE),
            (sym.gains, sym.x_state, sym.reference, sp.Matrix(list(sym.A_inv)), sym.envelope_limits,
             sp.Matrix([sym.side_force]), sp.Matrix([sym.thrust_prev]), sym.w_rise, sym.z_obs, sym.d_obs,
             sp.Matrix([sym.first_step]), sp.Matrix([sym.fresh]), sp.Matrix([sym.dt])),
            (_layout(layout.COMMAND_FIELDS, {
                "f": sp.Matrix([f1, f2, sp.sqrt(allocation.tail_a**2 + allocation.tail_b**2)]),
                "delta": sp.Matrix([sp.atan(allocation.tail_b / allocation.tail_a)]),
                "T": sp.Matrix([sym.T]), "tau": sym.tau, "eta_d": sym.eta_d, "eta_d_dot": sym.eta_d_dot,
                "e": attitude_loop.attitude_error(), "s": sym.s_eta, "u": sym.u_ctrl, "d_hat": sym.d_obs}),
             _layout(layout.UPDATE_FIELDS, {
                 "tail_a": sp.Matrix([allocation.tail_a]), "side_force": sp.Matrix([allocation.tail_b]),
                 "w_now": attitude_loop.rise_state_now(), "w_next": attitude_loop.rise_state_update(),
                 "lift": envelope.PROJECTED[2:3, 0],
                 "z_next": observer.observer_update()[0], "d_next": observer.observer_update()[1]})),
            bindings=((sym.v_ctrl, position_loop.outer_loop()),
                      stages.components, stages.envelope.vertical, stages.envelope.horizontal, stages.rho,
                      (sp.Matrix([sym.T, sym.phi_d, sym.theta_d]), sp.Matrix([attitude.T, attitude.phi_d, attitude.theta_d])),
                      (sym.v_ctrl_dot, position_loop.virtual_control_rate()),
                      stages.components_rate, stages.envelope.vertical_rate, stages.envelope.horizontal_rate,
                      stages.rho_rate,
                      (sym.eta_d_dot[0:2, 0], attitude.eta_d_dot[0:2, 0]),
                      (sym.s_eta, attitude_loop.filtered_error()),
                      (sym.u_ctrl, u.subs(dict(zip(sym.w_rise, attitude_loop.rise_state_now())))),
                      (sym.tau, attitude_loop.torque_map()),
                      (sp.Matrix([allocation.tail_a, allocation.tail_b]), sp.Matrix([a3, b3]))),
            checked=True),
    )
