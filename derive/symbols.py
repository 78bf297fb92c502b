"""Symbols and layouts shared by every derivation, defined once.

Conventions (docs/conventions.md): inertial frame {I} with z up, body frame {B} with x forward
and z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps {B} to {I}.
SI units throughout, angles in radians.

The parameter layout below is the order of the run-time parameter vector that every generated
function takes, and the field order of the C struct ``tri_params``.  The state layout is the
order of the 12-state vector x = [xi, xi_dot, eta, Omega] of the plant.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp


@dataclass(frozen=True)
class Field:
    """One field of a layout: a C-struct member or a slice of a state vector."""

    name: str
    size: int
    unit: str
    doc: str


# Vehicle parameters: the order of the run-time parameter vector and of struct tri_params.
PARAM_FIELDS: tuple[Field, ...] = (
    Field("m", 1, "kg", "vehicle mass"),
    Field("g", 1, "m/s^2", "gravitational acceleration"),
    Field("J", 3, "kg m^2", "principal moments of inertia (Jxx, Jyy, Jzz) about the body axes"),
    Field("l", 1, "m", "distance of front motors 1 and 2 from the centre of mass"),
    Field("l3", 1, "m", "distance of the tail motor 3 from the centre of mass"),
    Field("alpha", 1, "rad", "angle between the line motor1-motor2 and the line motor1-origin"),
    Field("k", 1, "m", "anti-torque ratio mu_i / f_i of every rotor (Eq. 6)"),
    Field("f_min", 1, "N", "lowest thrust of each motor (tri_controller_step saturates to it)"),
    Field("f_max", 1, "N", "highest thrust of each motor"),
    Field("delta_max", 1, "rad", "servo travel: |delta| <= delta_max, in (0, pi/2)"),
    Field("delta_rate_max", 1, "rad/s", "servo slew rate: |delta_k - delta_(k-1)| <= delta_rate_max dt"),
)

# Plant state x = [xi, xi_dot, eta, Omega].
STATE_FIELDS: tuple[Field, ...] = (
    Field("xi", 3, "m", "position of the centre of mass in {I}"),
    Field("xi_dot", 3, "m/s", "velocity in {I}"),
    Field("eta", 3, "rad", "ZYX Euler angles (phi, theta, psi)"),
    Field("omega_body", 3, "rad/s", "angular velocity of {B} relative to {I}, in {B}"),
)


def layout_slices(fields: tuple[Field, ...]) -> dict[str, slice]:
    """Slice of each field in the flat vector of a layout."""
    out, start = {}, 0
    for f in fields:
        out[f.name] = slice(start, start + f.size)
        start += f.size
    return out


def layout_size(fields: tuple[Field, ...]) -> int:
    return sum(f.size for f in fields)


# Controller interface (Eqs. 17-39).  The measurement is the plant state (STATE_FIELDS).
REFERENCE_FIELDS: tuple[Field, ...] = (
    Field("xi_d", 3, "m", "reference position in {I}"),
    Field("xi_d_dot", 3, "m/s", "its first time derivative"),
    Field("xi_d_ddot", 3, "m/s^2", "its second time derivative (feedforward of Eq. 29)"),
    Field("xi_d_dddot", 3, "m/s^3", "its third time derivative (enters the reference attitude rates)"),
    Field("psi_d", 1, "rad", "reference yaw"),
    Field("psi_d_dot", 1, "rad/s", "reference yaw rate"),
)
GAIN_FIELDS: tuple[Field, ...] = (
    Field("K_xi", 18, "1/s^2 | 1/s", "outer-loop gain K_xi of Eq. (29), 3x6 row-major, acting on [e_xi, e_xi_dot]"),
    Field("alpha", 3, "1/s", "alpha_eta of Eq. (30), one per Euler angle"),
    Field("beta", 3, "1/s", "beta_eta of Eq. (31)"),
    Field("k_s", 3, "1/s", "the paper's g_eta of Eq. (39), renamed because g is gravity"),
    Field("h", 3, "rad/s^3", "h_eta of Eq. (39), the gain of the integral of sign(s)"),
)
#: What tri_controller_step returns besides its status (struct tri_command).  f and delta lead:
#: verify/sim_harness.c reads the command (f, delta) from the first four entries.
COMMAND_FIELDS: tuple[Field, ...] = (
    Field("f", 3, "N", "rotor thrusts f1, f2, f3"),
    Field("delta", 1, "rad", "tail servo angle"),
    Field("T", 1, "N", "thrust demand along +z_B, Eq. (24)"),
    Field("tau", 3, "N m", "body torque demand, Eq. (15)"),
    Field("eta_d", 3, "rad", "reference attitude (phi_d, theta_d from Eq. 24, psi_d)"),
    Field("eta_d_dot", 3, "rad/s", "reference attitude rates"),
    Field("e", 3, "rad", "attitude error eta - eta_d, yaw wrapped to (-pi, pi], Eq. (18)"),
    Field("s", 3, "rad/s", "filtered attitude error, Eq. (30)"),
    Field("u", 3, "rad/s^2", "eta_ddot demand of the inner loop, Eq. (39)"),
)
#: What tri_controller_update returns besides the command (struct tri_update): what
#: tri_controller_step needs to saturate, check and advance the step.
UPDATE_FIELDS: tuple[Field, ...] = (
    Field("tail_a", 1, "N", "a3 = f3 cos(delta), the tail thrust along +z_B; delta is valid if a3 > 0"),
    Field("side_force", 1, "N", "b3 = f3 sin(delta), the tail's lateral thrust along -y_B, of this command"),
    Field("w_now", 3, "rad/s^2", "RISE integrator state of this step (the initial one on the first step)"),
    Field("w_next", 3, "rad/s^2", "RISE integrator state for the next step, w_now + dt w_dot"),
    Field("lift", 1, "m/s^2", "v_z + g, the vertical acceleration the thrust must supply; (24) holds for lift > 0"),
)

STATE = layout_slices(STATE_FIELDS)
N_STATE = layout_size(STATE_FIELDS)
N_PARAM = layout_size(PARAM_FIELDS)

# --- Symbols -------------------------------------------------------------------------------
m, g = sp.symbols("m g", positive=True)
Jxx, Jyy, Jzz = sp.symbols("J_xx J_yy J_zz", positive=True)
l, l3, k = sp.symbols("l l_3 k", positive=True)
alpha = sp.Symbol("alpha", positive=True)
#: Actuator limits: read by the saturation of tri_controller_step, not by any derived expression.
f_min = sp.Symbol(r"f_\min", nonnegative=True)
f_max, delta_max, delta_rate_max = sp.symbols(r"f_\max \delta_\max \dot{\delta}_\max", positive=True)

#: Parameter symbols in the order of PARAM_FIELDS (J expands to its three entries).
PARAMS: tuple[sp.Symbol, ...] = (m, g, Jxx, Jyy, Jzz, l, l3, alpha, k, f_min, f_max, delta_max, delta_rate_max)
J = sp.diag(Jxx, Jyy, Jzz)

phi, theta, psi = sp.symbols("phi theta psi", real=True)
phi_dot, theta_dot, psi_dot = sp.symbols(r"\dot{\phi} \dot{\theta} \dot{\psi}", real=True)
phi_ddot, theta_ddot, psi_ddot = sp.symbols(r"\ddot{\phi} \ddot{\theta} \ddot{\psi}", real=True)
eta = sp.Matrix([phi, theta, psi])
eta_dot = sp.Matrix([phi_dot, theta_dot, psi_dot])
eta_ddot = sp.Matrix([phi_ddot, theta_ddot, psi_ddot])

omega_body = sp.Matrix(sp.symbols("omega_1:4", real=True))
xi = sp.Matrix(sp.symbols("x y z", real=True))
xi_dot = sp.Matrix(sp.symbols(r"\dot{x} \dot{y} \dot{z}", real=True))

#: Rotor thrusts f_i [N] and tail servo angle delta [rad].
f_rotor = sp.Matrix(sp.symbols("f_1:4", real=True))
delta = sp.Symbol("delta", real=True)
#: External disturbance torque in {B} [N m].
tau_d = sp.Matrix(sp.symbols(r"\tau_{d1} \tau_{d2} \tau_{d3}", real=True))
#: A body force and torque acting on the rigid body [N, N m].
force_body = sp.Matrix(sp.symbols("F_B1:4", real=True))
torque_body = sp.Matrix(sp.symbols("tau_B1:4", real=True))
#: Wrench demand: thrust magnitude T along +z_B [N] and body torque tau [N m].
T = sp.Symbol("T", real=True)
tau = sp.Matrix(sp.symbols(r"\tau_\phi \tau_\theta \tau_\psi", real=True))

#: The plant state vector, in the order of STATE_FIELDS.
x_state = sp.Matrix.vstack(xi, xi_dot, eta, omega_body)

#: Virtual control of the position loop, Eq. (22) [m/s^2], and the reference attitude.
v_ctrl = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
phi_d, theta_d, psi_d = sp.symbols(r"\phi_d \theta_d \psi_d", real=True)
eta_d = sp.Matrix([phi_d, theta_d, psi_d])

#: Position-loop reference, in the order of REFERENCE_FIELDS.
xi_d = sp.Matrix(sp.symbols("x_d y_d z_d", real=True))
xi_d_dot = sp.Matrix(sp.symbols(r"\dot{x}_d \dot{y}_d \dot{z}_d", real=True))
xi_d_ddot = sp.Matrix(sp.symbols(r"\ddot{x}_d \ddot{y}_d \ddot{z}_d", real=True))
xi_d_dddot = sp.Matrix(sp.symbols(r"\dddot{x}_d \dddot{y}_d \dddot{z}_d", real=True))
psi_d_dot = sp.Symbol(r"\dot{\psi}_d", real=True)
reference = sp.Matrix.vstack(xi_d, xi_d_dot, xi_d_ddot, xi_d_dddot, sp.Matrix([psi_d, psi_d_dot]))

#: Gains, in the order of GAIN_FIELDS.
K_xi = sp.Matrix(3, 6, sp.symbols("K_1:19", real=True))
alpha_eta = sp.Matrix(sp.symbols(r"\alpha_\phi \alpha_\theta \alpha_\psi", positive=True))
beta_eta = sp.Matrix(sp.symbols(r"\beta_\phi \beta_\theta \beta_\psi", positive=True))
k_s = sp.Matrix(sp.symbols(r"k_{s\phi} k_{s\theta} k_{s\psi}", positive=True))
h_eta = sp.Matrix(sp.symbols(r"h_\phi h_\theta h_\psi", positive=True))
gains = sp.Matrix.vstack(sp.Matrix(list(K_xi)), alpha_eta, beta_eta, k_s, h_eta)

#: Time derivative of the virtual control [m/s^3] and the reference attitude rates [rad/s].
v_ctrl_dot = sp.Matrix(sp.symbols(r"\dot{v}_x \dot{v}_y \dot{v}_z", real=True))
phi_d_dot, theta_d_dot = sp.symbols(r"\dot{\phi}_d \dot{\theta}_d", real=True)
eta_d_dot = sp.Matrix([phi_d_dot, theta_d_dot, psi_d_dot])
#: Filtered attitude error s_eta of Eq. (30), and the RISE integrator state w (derive.attitude_loop).
s_eta = sp.Matrix(sp.symbols("s_phi s_theta s_psi", real=True))
w_rise = sp.Matrix(sp.symbols("w_phi w_theta w_psi", real=True))
#: Controller period [s], and 1 on the first step of the RISE law (else 0).
dt, first_step = sp.symbols("dt first", real=True)
#: Inner-loop control u = eta_ddot demand of Eq. (16) [rad/s^2].
u_ctrl = sp.Matrix(sp.symbols("u_phi u_theta u_psi", real=True))
#: The inverse allocation matrix A^-1 (derive.allocation.inverse_matrix), row-major, at run time.
A_inv = sp.Matrix(4, 4, sp.symbols("Ainv_1:17", real=True))
#: The tail's side force f_3 sin(delta) [N] (along -y_B) of the previous command.
side_force = sp.Symbol(r"b_{3,\mathrm{prev}}", real=True)
