"""Position loop: Eqs. (22)-(24) and (29) of Hao et al., and the reference
attitude rates the inner loop needs.

The virtual control v is the translational acceleration that thrust T along +z_B produces at the
reference attitude eta_d, Eq. (22); Eq. (24) inverts it for (T, phi_d, theta_d) given psi_d; the
outer loop (29) chooses v = -K_xi E_xi + xi_ddot_d.

The paper leaves eta_d_dot unspecified.  Here it is the exact chain rule of (24):
eta_d_dot = d(24)/dv v_dot + d(24)/dpsi_d psi_d_dot, with v_dot = -K_xi E_xi_dot + xi_dddot_d
from differentiating (29).  With the observer on, (29) flies on its estimate (derive.observer), whose rates are
known, so eta_d_dot is the time derivative of the commanded eta_d.  With it off, E_xi_dot contains the
acceleration, which is not measured; it is replaced by the model's acceleration (T/m) R(eta) e3 - g e3 at the
measured attitude and the thrust this step commands and the tail's side force of the previous command.
Without that side force the estimate is biased by f_3 sin(delta) / m (0.35 m/s^2 at hover for the paper's
vehicle), which biases phi_d_dot and, since the inner loop drives s = e_dot + alpha e to zero, leaves a
steady roll error of bias / alpha (1.5 deg in scenarios/paper.toml); test_position_loop shows it.
The paper's (22)-(24) leave the side force out: its outer loop meets it as a disturbance (9.9 cm of hover error
under the paper's torque gusts).  Here (24) inverts it when the gain tail_side_force is 1 (``staged_attitude``):
the rotors' force, side force included, is the demand m (v + g e3); TRI_LAW_PAPER sets the gain to 0.
"""
from __future__ import annotations

from functools import cache
from typing import NamedTuple

import sympy as sp

from . import envelope, observer
from . import symbols as sym
from .dynamics import E3
from .rotations import R_inertial_body, time_derivative
from .trig import is_identically_zero


def R_at(angles: sp.Matrix) -> sp.Matrix:
    """Eq. (1): R(eta) evaluated at other angles, e.g. the reference attitude eta_d."""
    return R_inertial_body().subs(dict(zip(sym.eta, angles, strict=True)), simultaneous=True)


@cache
def virtual_control() -> sp.Matrix:
    """Eq. (22), derived: v = (T/m) R(eta_d) e3 - g e3 [m/s^2], with T > 0 the thrust [N].

    The paper prints + g e3 (gravity along +z_I although z_I points up); see derive.errata.
    """
    return R_at(sym.eta_d) * E3 * sym.T / sym.m - sym.g * E3


def _attitude_components() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(a, b, c) = (v_x sin psi_d - v_y cos psi_d, v_x cos psi_d + v_y sin psi_d, v_z + g): v + g e3
    in the frame yawed by psi_d, with a^2 + b^2 + c^2 = (T/m)^2."""
    vx, vy, vz = sym.v_ctrl
    return (vx * sp.sin(sym.psi_d) - vy * sp.cos(sym.psi_d),
            vx * sp.cos(sym.psi_d) + vy * sp.sin(sym.psi_d), vz + sym.g)


@cache
def thrust_and_attitude() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eq. (24) as printed, written out in v [m/s^2] and psi_d [rad]: T [N], phi_d, theta_d [rad] of
    ``staged_attitude`` (the form generation uses) with the extensions off (``paper``), for the checks and the
    derivation record.  With them on, ``staged_function`` evaluates the stages numerically: written out, the
    envelope's pieces nest into each other (10^5 operations)."""
    a = staged_attitude()
    return unstage(a.T, PAPER), unstage(a.phi_d, PAPER), unstage(a.theta_d, PAPER)


def flown_state() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix, sp.Matrix]:
    """Not in the paper: the position [m] and velocity [m/s] the outer loop flies on, and their rates [m/s],
    [m/s^2]: the observer's (p_k, z_k) with their rates (derive.observer) when it is on, else the measured
    (xi, xi_dot), whose velocity's rate is the model's acceleration (1) at this step's thrust."""
    on = observer.estimate_on()

    def pick(estimate, measured):
        return sp.Matrix([sp.Piecewise((e, on), (x, True)) for e, x in zip(estimate, measured, strict=True)])
    return (pick(observer.position_estimate(), sym.xi), pick(observer.velocity_estimate(), sym.xi_dot),
            pick(observer.position_rate(), sym.xi_dot), observer.velocity_rate())


@cache
def outer_loop() -> sp.Matrix:
    """Eq. (29), with the observer: v = -K_xi E_xi + xi_ddot_d - d_hat [m/s^2], E_xi = [p - xi_d, z - xi_d_dot]
    (19) of the flown state (``flown_state``: the observer's estimate, or the measurement when it is off) and
    d_hat [m/s^2] of derive.observer (0 when it is off: the printed (29))."""
    position, velocity, _, _ = flown_state()
    E_xi = sp.Matrix.vstack(position - sym.xi_d, velocity - sym.xi_d_dot)
    return -sym.K_xi * E_xi + sym.xi_d_ddot - sym.d_obs


def acceleration_estimate() -> sp.Matrix:
    """Eq. (1), with the previous command's side force: z_dot = (1/m) R(eta) (0, -b_3, T) - g e3 + d_hat + l_z eps_v
    [m/s^2] at the measured attitude eta, for the thrust T [N] of this step, the side force b_3 [N] of the previous
    one, and the observer's d_hat and low-passed innovation (0 when it is off): the rate of the velocity the
    outer loop flies on (derive.observer.velocity_rate)."""
    return flown_state()[3]


@cache
def virtual_control_rate() -> sp.Matrix:
    """Eq. (29), differentiated: v_dot = -K_xi [p_dot - xi_d_dot, z_dot - xi_d_ddot] + xi_d_dddot - d_hat_dot
    [m/s^3], the rates of the flown state (``flown_state``; with the observer off the unmeasured xi_ddot replaced by
    the model's acceleration) and d_hat_dot = l_d eps_v of the observer."""
    _, _, position_rate, velocity_rate = flown_state()
    E_xi_dot = sp.Matrix.vstack(position_rate - sym.xi_d_dot, velocity_rate - sym.xi_d_ddot)
    return -sym.K_xi * E_xi_dot + sym.xi_d_dddot - observer.disturbance_rate()


#: Stage symbols of (24): (a, b, c) of ``_attitude_components``, rho = sqrt(b_e^2 + c_e^2) of the
#: projected components (derive.envelope), and their rates.
STAGE = sp.Matrix(sp.symbols("a_v b_v c_v rho_v", real=True))
STAGE_DOT = sp.Matrix(sp.symbols(r"\dot{a}_v \dot{b}_v \dot{c}_v \dot{\rho}_v", real=True))
#: Stage symbols of the side force's inversion: gamma [rad], cos(gamma), and the rate of gamma [rad/s].
SIDE = sp.Matrix(sp.symbols(r"\gamma_s c_\gamma", real=True))
SIDE_DOT = sp.Matrix([sp.Symbol(r"\dot{\gamma}_s", real=True)])


class AttitudeStages(NamedTuple):
    """Each stage of (24) as (symbols, expressions); the symbols of one stage are the variables of the
    next, so that CSE keeps them."""

    side_force: tuple[sp.Matrix, sp.Matrix]  # b3 the outer loop inverts, and its rate (derive.observer)
    components: tuple[sp.Matrix, sp.Matrix]  # (a, b, c) in (v, psi_d)
    components_rate: tuple[sp.Matrix, sp.Matrix]  # their time derivatives in (v_dot, psi_d_dot)
    envelope: envelope.Projection  # (a_e, b_e, c_e) and their rates
    rho: tuple[sp.Matrix, sp.Matrix]  # rho = sqrt(b_e^2 + c_e^2)
    rho_rate: tuple[sp.Matrix, sp.Matrix]  # its time derivative
    side: tuple[sp.Matrix, sp.Matrix]  # gamma, cos(gamma) of the side force (derive.envelope.side_force_sine)
    side_rate: tuple[sp.Matrix, sp.Matrix]  # the rate of gamma


@cache
def attitude_stages() -> AttitudeStages:
    """Eq. (24), staged: the stages of ``staged_attitude``, in evaluation order.  Every derivative is sympy's
    chain rule."""
    abc = sp.Matrix(_attitude_components())
    inputs, rates = [*sym.v_ctrl, sym.psi_d], [*sym.v_ctrl_dot, sym.psi_d_dot]
    a_e, b_e, c_e = envelope.PROJECTED
    rho_expr = sp.sqrt(b_e**2 + c_e**2)
    sine = envelope.side_force_sine(sym.m * sp.sqrt(a_e**2 + STAGE[3] ** 2))
    cos_gamma = sp.sqrt(1 - sine**2)
    gamma = sp.atan(sine / cos_gamma)  # asin(sine), with the arctangent the step already links (|sine| <= 1/2)
    return AttitudeStages(
        (envelope.SIDE_FORCE, sp.Matrix(observer.side_force_estimate())),
        (STAGE[0:3, 0], abc), (STAGE_DOT[0:3, 0], time_derivative(abc, inputs, rates)),
        envelope.projection(*STAGE[0:3], *STAGE_DOT[0:3]),
        (STAGE[3:4, 0], sp.Matrix([rho_expr])),
        (STAGE_DOT[3:4, 0], sp.Matrix([time_derivative(rho_expr, envelope.PROJECTED[1:3, 0],
                                                        envelope.PROJECTED_DOT[1:3, 0])])),
        (SIDE, sp.Matrix([gamma, cos_gamma])),
        # the rate of asin(sine), the same function as gamma, whose derivative is the shorter q_dot / cos(gamma)
        (SIDE_DOT, sp.Matrix([time_derivative(sp.asin(sine), (a_e, STAGE[3], envelope.SIDE_FORCE[0]),
                                              (envelope.PROJECTED_DOT[0], STAGE_DOT[3], envelope.SIDE_FORCE[1]))])))


class Attitude(NamedTuple):
    T: sp.Expr  # [N]
    phi_d: sp.Expr  # [rad]
    theta_d: sp.Expr  # [rad]
    eta_d_dot: sp.Matrix  # [rad/s]


def staged_attitude() -> Attitude:
    """Eq. (24) and its time derivative, as generated: T [N], phi_d, theta_d [rad] and eta_d_dot
    [rad/s] over the stage symbols of ``attitude_stages`` (v [m/s^2], psi_d [rad] and their rates).

    |F| = m |v + g e3| = m sqrt(a^2 + rho^2);  phi_d = arctan(a / rho) - gamma;  theta_d = arctan(b / c);
    T = |F| cos(gamma), with (a, b, c) from ``_attitude_components`` after the envelope (derive.envelope: a_e, b_e,
    c_e), and the rates by the chain rule through the stages.  gamma = asin(b3 / |F|) (derive.envelope.side_force_sine)
    inverts the tail's side force b3 of the previous command: the rotors' force R(eta_d) (0, -b3, T) is then m (v + g
    e3), since R(psi, theta, phi - gamma) R_x(gamma) = R(psi, theta, phi) and R_x(gamma) (0, 0, |F|) = (0, -b3, T).
    b3 is the observer's estimate of the side force with its rate (derive.observer.side_force_estimate; with the
    observer off the previous command's, held, rate 0).  With tail_side_force 0, gamma = 0 and
    T = |F|: the printed (24).
    phi_d equals the printed asin(m a / T) (same sine, cosine > 0) but cannot leave asin's domain by
    rounding; theta_d is the printed arctan.  Both are the principal branches, valid while the thrust
    demand points up, c = v_z + g > 0; arctan costs less than atan2 (59 against 149 instructions in
    glibc)."""
    a, b, c = envelope.PROJECTED
    rho, (gamma, cos_gamma) = STAGE[3], SIDE
    phi_24, theta_d = sp.atan(a / rho), sp.atan(b / c)
    a_dot, b_dot, c_dot = envelope.PROJECTED_DOT
    # gamma is a stage of its own: with the side force off (0) the printed terms are computed bit for bit
    rates = [time_derivative(phi_24, (a, rho), (a_dot, STAGE_DOT[3])) - SIDE_DOT[0],
             time_derivative(theta_d, (b, c), (b_dot, c_dot))]
    return Attitude(sym.m * sp.sqrt(a**2 + rho**2) * cos_gamma, phi_24 - gamma, theta_d,
                    sp.Matrix([*rates, sym.psi_d_dot]))


def _flat_stages() -> list[tuple[sp.Matrix, sp.Matrix]]:
    stages = attitude_stages()
    return [*stages[:3], *stages.envelope, *stages[4:]]


def unstage(expr, at: dict):
    """Eq. (24), written out: an expression over the stage symbols rewritten in (v, psi_d, v_dot, psi_d_dot), with
    the substitution ``at`` (e.g. ``PAPER``) made in every stage first, so that the pieces it decides collapse
    before the stages nest."""
    expr = expr.subs(at)
    for symbols, values in reversed(_flat_stages()):
        expr = expr.subs(dict(zip(symbols, values.subs(at), strict=True)))
    return expr


def staged_function(args, outputs):
    """Eq. (24) and its rates, evaluated numerically: a function of ``args`` (symbols, which must include every
    free symbol of the stages that ``outputs`` reach: v, psi_d and their rates, the gains and parameters read) that
    evaluates ``outputs``, expressions over the stage symbols of ``staged_attitude``, stage by stage as the generated
    code does."""
    known, steps = list(args), []
    for symbols, values in _flat_stages():
        steps.append(sp.lambdify(known, list(values), modules="math"))  # a branch is evaluated only if taken
        known += list(symbols)
    final = sp.lambdify(known, list(outputs), modules="math")

    def evaluate(*x):
        values = list(x)
        for step in steps:
            values += [float(v) for v in step(*values)]
        return final(*values)
    return evaluate


@cache
def reference_attitude_rates() -> sp.Matrix:
    """Eq. (24), differentiated, as printed (``paper``): eta_d_dot [rad/s]: the chain rule of Eq. (24) in (v, psi_d),
    d/dt (phi_d, theta_d) = d(phi_d, theta_d)/dv v_dot + d(phi_d, theta_d)/dpsi_d psi_d_dot, and psi_d_dot itself;
    the generated code evaluates the staged form of ``staged_attitude`` (``staged_function`` evaluates it with
    the extensions on)."""
    return unstage(staged_attitude().eta_d_dot, PAPER)


def check_thrust_and_attitude_invert_virtual_control() -> bool:
    """Eq. (24) inverts Eq. (22): with v from (22), (a, b, c) of ``_attitude_components`` reduce to
    (sin(phi_d), cos(phi_d) sin(theta_d), cos(phi_d) cos(theta_d)) T/m, so on the principal
    branches (T > 0, |phi_d| < pi/2, |theta_d| < pi/2) (24) returns (T, phi_d, theta_d).
    """
    at_eta_d = dict(zip(sym.v_ctrl, virtual_control(), strict=True))
    a, b, c = (x.subs(at_eta_d) for x in _attitude_components())
    angles = (sym.phi_d, sym.theta_d, sym.psi_d)
    T_m = sym.T / sym.m
    checks = [a**2 + b**2 + c**2 - T_m**2, a / T_m - sp.sin(sym.phi_d),
              b / T_m - sp.cos(sym.phi_d) * sp.sin(sym.theta_d), c / T_m - sp.cos(sym.phi_d) * sp.cos(sym.theta_d)]
    return all(is_identically_zero(x, angles) for x in checks)


def check_phi_d_equals_printed_asin() -> bool:
    """sin of the arctan form of phi_d is the printed asin argument m a / T; both forms lie in
    (-pi/2, pi/2), where the sine is one-to-one."""
    T, phi_d, _ = thrust_and_attitude()
    a, _, _ = _attitude_components()
    return sp.simplify(sp.sin(phi_d) - sym.m / T * a) == 0


#: The extensions off (envelope, observer and side force 0): the paper's Eqs. (24), (29).
PAPER = {sym.envelope_on: 0, sym.observer_bandwidth: 0, sym.side_force_on: 0, sym.d_obs[0]: 0, sym.d_obs[1]: 0,
         sym.d_obs[2]: 0}


def paper(expr):
    """Eqs. (24), (29) as printed: an expression of the position loop with the extensions off (``PAPER``); the
    envelope's pieces then select their arguments."""
    return expr.subs(PAPER)
