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


STATE = layout_slices(STATE_FIELDS)
N_STATE = layout_size(STATE_FIELDS)
N_PARAM = layout_size(PARAM_FIELDS)

# --- Symbols -------------------------------------------------------------------------------
m, g = sp.symbols("m g", positive=True)
Jxx, Jyy, Jzz = sp.symbols("J_xx J_yy J_zz", positive=True)
l, l3, k = sp.symbols("l l_3 k", positive=True)
alpha = sp.Symbol("alpha", positive=True)

#: Parameter symbols in the order of PARAM_FIELDS (J expands to its three entries).
PARAMS: tuple[sp.Symbol, ...] = (m, g, Jxx, Jyy, Jzz, l, l3, alpha, k)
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
#: Wrench demand: thrust magnitude T along +z_B [N] and body torque tau [N m].
T = sp.Symbol("T", real=True)
tau = sp.Matrix(sp.symbols(r"\tau_\phi \tau_\theta \tau_\psi", real=True))

#: The plant state vector, in the order of STATE_FIELDS.
x_state = sp.Matrix.vstack(xi, xi_dot, eta, omega_body)

#: Virtual control of the position loop, Eq. (22) [m/s^2], and the reference attitude.
v_ctrl = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
phi_d, theta_d, psi_d = sp.symbols(r"\phi_d \theta_d \psi_d", real=True)
eta_d = sp.Matrix([phi_d, theta_d, psi_d])
