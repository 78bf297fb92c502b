"""The controller's exported function, Eqs. (15), (18), (24), (29)-(39): what ``codegen`` turns into
C beside the model layer.

One function computes a whole step, so that CasADi's CSE shares the trigonometry of eta and psi_d
and the rotation matrices between the outer loop, the attitude error, the torque map and the
allocation.  tri_controller_step (codegen/templates/tricopter.in.c) calls it with the controller's
state and stores the updated state it returns.
"""
from __future__ import annotations

import sympy as sp

from tririse.airframes.tricopter import tables
from tririse.core import layout

from . import allocation, attitude_loop, envelope, observer, ports, position_loop
from . import symbols as sym
from .model import FunctionSpec


def gains() -> ports.Port:
    """``const tri_gains *gains``, by field of airframes.tricopter.tables.GAIN_FIELDS (read when the functions
    are built)."""
    return ports.struct_input("gains", "tri_gains", tables.GAIN_FIELDS, "controller gains", sym.GAIN_SYMBOLS,
                              unused=sym.GAINS_UNUSED)


def controller_functions() -> tuple[FunctionSpec, ...]:
    """Eqs. (3), (15), (18), (24), (29)-(39): the controller's generated functions, in the header's order: the
    allocation's matrices and constants and the envelope's limits, which tri_controller_init computes once, then
    the step."""
    return (*_allocation_matrices(), _envelope_limits(), _controller_update())


def _allocation_matrices() -> tuple[FunctionSpec, FunctionSpec, FunctionSpec]:
    """Eq. (3), linear part: A^-1 and A, each a row-major 4x4 of the parameters, and the saturating allocation's
    constants of A."""
    constants_stage, constants = allocation.saturation_constants(sym.A_matrix)
    return (
        FunctionSpec(
            "allocation_inverse", "Eq. (3) inverted, linear part",
            "the matrix A^-1 with (f1, f2, f3 cos(delta), f3 sin(delta)) = A^-1 (T, tau); "
            "tri_controller_init computes it once",
            (), (ports.array("A_inv", "1, 1/m", "row-major 4x4", allocation.inverse_matrix()),)),
        FunctionSpec(
            "allocation_matrix", "Eq. (3), linear part",
            "the matrix A with (T, tau) = A (f1, f2, f3 cos(delta), f3 sin(delta)); tri_controller_init computes it "
            "once for the saturating allocation",
            (), (ports.array("A", "1, m", "row-major 4x4", allocation.allocation_matrix()),)),
        FunctionSpec(
            "allocation_constants", "Eq. (3) in the variables (u, v, a3, b3) of the saturating allocation",
            "what the saturating allocation needs of the parameters alone (tri_controller.alloc, TRI_ALLOC_*); "
            "tri_controller_init computes it once",
            (ports.array("A", "1, m", "tri_allocation_matrix of the parameters", sym.A_matrix),),
            (ports.layout_array("consts", tables.ALLOCATION_CONSTANT_FIELDS,
                                "the constants, by airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS",
                                constants),),
            bindings=(constants_stage,), internal=True),
    )


def _envelope_limits() -> FunctionSpec:
    """Not in the paper (derive/envelope.py): the vertical acceleration range [m/s^2] and tan(tilt_max) of the
    gains."""
    limits = "(c_lo, c_top, tan(tilt_max))"
    return FunctionSpec(
        "envelope_limits", "Not in the paper: the thrust and tilt envelope (derive/envelope.py)",
        "the vertical acceleration range and tan(tilt_max) of the thrust and tilt envelope; "
        "tri_controller_init computes them once",
        (gains(),), (ports.array("limits", "m/s^2, m/s^2, -", limits, envelope.limits()),))


def _controller_update() -> FunctionSpec:
    """Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted: one controller step before saturation."""
    f1, f2, a3, b3 = allocation.linear_inverse_with(sym.A_inv)
    return FunctionSpec(
        "controller_update", "Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted",
        "one controller step before saturation: disturbance observer, outer loop, envelope, reference attitude "
        "and rates, filtered error, RISE law, feedback-linearising torque, exact inverse allocation, and the next "
        "RISE and observer states",
        _update_inputs(), _update_outputs(f1, f2), bindings=_update_bindings(a3, b3), checked=True)


def _update_inputs() -> tuple[ports.Port, ...]:
    """Eqs. (29)-(39), their inputs after the parameters: gains, measured state, reference, the init's matrices
    and limits, and the controller's state from the previous step."""
    side = "the tail's lateral thrust b3 = f3 sin(delta) along -y_B"
    return (
        gains(),
        ports.struct_input("y", "tri_measurement", layout.STATE_FIELDS,
                           "measured state (xi, xi_dot, eta, omega_body)", sym.STATE_SYMBOLS),
        ports.struct_input("r", "tri_reference", tables.REFERENCE_FIELDS,
                           "position and yaw reference with derivatives", sym.REFERENCE_SYMBOLS),
        ports.array("A_inv", "1, 1/m", "tri_allocation_inverse of the parameters", sym.A_inv),
        ports.array("limits", "m/s^2, m/s^2, -", "tri_envelope_limits of the gains", sym.envelope_limits),
        ports.scalar("side_force", "N", f"{side}, of the previous step (0 at the first)", sym.side_force),
        ports.scalar("thrust_prev", "N", "collective thrust f1 + f2 + f3 cos(delta) of the previous command",
                     sym.thrust_prev),
        ports.array("w", "rad/s^2", "RISE integrator state (0 for the PD law)", sym.w_rise),
        ports.array("z", "m/s", "observer velocity estimate (z_next of the previous step; 0 at the first)",
                    sym.z_obs),
        ports.array("d", "m/s^2", "observer disturbance estimate (d_next of the previous step; 0 at the first)",
                    sym.d_obs),
        ports.layout_input("est", tables.ESTIMATE_FIELDS,
                           "the observer's other states by airframes.tricopter.tables.ESTIMATE_FIELDS (est_next of "
                           "the previous step; 0 at the first)", sym.ESTIMATE_SYMBOLS),
        ports.scalar("rise_start", "-",
                     "1 on the first step of the RISE law, with w = 0, which sets w to (k_s + 1) s; else 0",
                     sym.rise_start),
        ports.scalar("observer_start", "-",
                     "1 on the first step of any law, which starts the observer at z = xi_dot; else 0",
                     sym.observer_start),
        ports.scalar("dt", "s", "step period", sym.dt))


def _update_outputs(f1: sp.Expr, f2: sp.Expr) -> tuple[ports.Port, ports.Port]:
    """Eqs. (3) inverted, (24), (18), (30), (39), (15) and the observer (not in the paper): the command before
    saturation, with the front thrusts f1, f2 [N] of the exact inverse allocation, and what the step needs to
    saturate, check and advance."""
    return (
        ports.struct_output(
            "cmd", "tri_command", tables.COMMAND_FIELDS,
            "the command before saturation: its tri_real members (status and saturation are not written); "
            "delta = arctan(b3 / a3), the branch a3 > 0 of the tail rotor pushing up (tri_wrench_inverse keeps "
            "atan2)", {
                "f": sp.Matrix([f1, f2, sp.sqrt(allocation.tail_a**2 + allocation.tail_b**2)]),
                "delta": sp.atan(allocation.tail_b / allocation.tail_a),
                "T": sym.T, "tau": sym.tau, "eta_d": sym.eta_d, "eta_d_dot": sym.eta_d_dot,
                "e": attitude_loop.attitude_error(), "s": sym.s_eta, "u": sym.u_ctrl, "d_hat": sym.d_obs}),
        ports.struct_output(
            "next", "tri_update", tables.UPDATE_FIELDS, "what the step needs to saturate, check and advance", {
                "tail_a": allocation.tail_a, "side_force": allocation.tail_b,
                "w_now": attitude_loop.rise_state_now(), "w_next": attitude_loop.rise_state_update(),
                "lift": envelope.PROJECTED[2:3, 0],
                "z_next": observer.observer_update()[0], "d_next": observer.observer_update()[1],
                "est_next": observer.observer_update()[2]}))


def _update_bindings(a3: sp.Expr, b3: sp.Expr) -> tuple[tuple[sp.Matrix, sp.Matrix], ...]:
    """Eqs. (29), (24) and d(24)/dt staged, (18), (39), (15), (3) inverted: the step's stages in evaluation
    order, ending with the tail's (a3, b3) [N] of the exact inverse allocation, so that CSE shares each stage."""
    attitude, stages = position_loop.staged_attitude(), position_loop.attitude_stages()
    u, _ = attitude_loop.rise_law()
    return ((sym.v_ctrl, position_loop.outer_loop()), stages.side_force,
            stages.components, stages.envelope.side_limit, stages.envelope.vertical, stages.envelope.budget,
            stages.envelope.horizontal, stages.rho, stages.side,
            (sp.Matrix([sym.T, sym.phi_d, sym.theta_d]), sp.Matrix([attitude.T, attitude.phi_d, attitude.theta_d])),
            (sym.v_ctrl_dot, position_loop.virtual_control_rate()),
            stages.components_rate, stages.envelope.vertical_rate, stages.envelope.budget_rate,
            stages.envelope.horizontal_rate,
            stages.rho_rate, stages.side_rate,
            (sym.eta_d_dot[0:2, 0], attitude.eta_d_dot[0:2, 0]),
            (sym.s_eta, attitude_loop.filtered_error()),
            (sym.u_ctrl, u.subs(dict(zip(sym.w_rise, attitude_loop.rise_state_now(), strict=True)))),
            (sym.tau, attitude_loop.torque_map()),
            (sp.Matrix([allocation.tail_a, allocation.tail_b]), sp.Matrix([a3, b3])))
