"""The sympy symbols shared by every derivation, defined once, in the orders of core.layout and
airframes.tricopter.tables.

Conventions (docs/conventions.md): inertial frame {I} with z up, body frame {B} with x forward
and z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps {B} to {I}.
SI units throughout, angles in radians.
"""
from __future__ import annotations

import sympy as sp

from tririse.airframes.tricopter.tables import PARAM_FIELDS
from tririse.core import expr as ex
from tririse.core.layout import STATE_FIELDS, by_field

# --- Symbols -------------------------------------------------------------------------------
m, g = sp.symbols("m g", positive=True)
Jxx, Jyy, Jzz = sp.symbols("J_xx J_yy J_zz", positive=True)
l, l3, k = sp.symbols("l l_3 k", positive=True)
alpha = sp.Symbol("alpha", positive=True)
#: Actuator limits: read by the saturation of tri_controller_step, not by any derived expression.
f_min = sp.Symbol(r"f_\min", nonnegative=True)
f_max, delta_max, delta_rate_max = sp.symbols(r"f_\max \delta_\max \dot{\delta}_\max", positive=True)

#: The parameter symbols by field of PARAM_FIELDS (struct tri_params).
PARAM_SYMBOLS = {"m": m, "g": g, "J": (Jxx, Jyy, Jzz), "l": l, "l3": l3, "alpha": alpha, "k": k, "f_min": f_min,
                 "f_max": f_max, "delta_max": delta_max, "delta_rate_max": delta_rate_max}
#: ... flattened in the order of PARAM_FIELDS (J expands to its three entries): the run-time parameter vector.
PARAMS: tuple[sp.Symbol, ...] = tuple(by_field(PARAM_FIELDS, PARAM_SYMBOLS, "tri_params p", "symbol"))
J = sp.diag(Jxx, Jyy, Jzz)


def of_params(e: ex.Expr | float) -> sp.Expr:
    """The sympy expression of ``e``, a core.expr expression of the parameter fields (an airframe's fact,
    such as airframes.tricopter.geometry's rotor positions), or a number; integral numbers stay exact."""
    if not isinstance(e, ex.Expr):
        return sp.Integer(int(e)) if float(e).is_integer() else sp.Float(e)
    if isinstance(e, ex.Const):
        return of_params(e.value)
    if isinstance(e, ex.Var):
        symbol = PARAM_SYMBOLS[e.name]
        return symbol if e.index is None else symbol[e.index]
    if isinstance(e, ex.Call) and e.fn in ("sin", "cos"):
        return getattr(sp, e.fn)(of_params(e.arg))
    if isinstance(e, ex.Binary):
        a, b = of_params(e.left), of_params(e.right)
        return {"+": a + b, "-": a - b, "*": a * b, "/": a / b}[e.op]
    raise TypeError(f"not an expression of the parameters: {e!r}")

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

#: The plant state by field of STATE_FIELDS (struct tri_measurement), and as the state vector in that order.
STATE_SYMBOLS = {"xi": xi, "xi_dot": xi_dot, "eta": eta, "omega_body": omega_body}
x_state = sp.Matrix(by_field(STATE_FIELDS, STATE_SYMBOLS, "state x", "symbol"))

#: Virtual control of the position loop, Eq. (22) [m/s^2], and the reference attitude.
v_ctrl = sp.Matrix(sp.symbols("v_x v_y v_z", real=True))
phi_d, theta_d, psi_d = sp.symbols(r"\phi_d \theta_d \psi_d", real=True)
eta_d = sp.Matrix([phi_d, theta_d, psi_d])

#: Position-loop reference, by field of REFERENCE_FIELDS (struct tri_reference).
xi_d = sp.Matrix(sp.symbols("x_d y_d z_d", real=True))
xi_d_dot = sp.Matrix(sp.symbols(r"\dot{x}_d \dot{y}_d \dot{z}_d", real=True))
xi_d_ddot = sp.Matrix(sp.symbols(r"\ddot{x}_d \ddot{y}_d \ddot{z}_d", real=True))
xi_d_dddot = sp.Matrix(sp.symbols(r"\dddot{x}_d \dddot{y}_d \dddot{z}_d", real=True))
psi_d_dot = sp.Symbol(r"\dot{\psi}_d", real=True)
REFERENCE_SYMBOLS = {"xi_d": xi_d, "xi_d_dot": xi_d_dot, "xi_d_ddot": xi_d_ddot, "xi_d_dddot": xi_d_dddot,
                     "psi_d": psi_d, "psi_d_dot": psi_d_dot}

#: Gains of the paper (fields of GAIN_FIELDS: K_xi, alpha_eta, beta_eta, k_s, h_eta).
K_xi = sp.Matrix(3, 6, sp.symbols("K_1:19", real=True))
alpha_eta = sp.Matrix(sp.symbols(r"\alpha_\phi \alpha_\theta \alpha_\psi", positive=True))
beta_eta = sp.Matrix(sp.symbols(r"\beta_\phi \beta_\theta \beta_\psi", positive=True))
k_s = sp.Matrix(sp.symbols(r"k_{s\phi} k_{s\theta} k_{s\psi}", positive=True))
h_eta = sp.Matrix(sp.symbols(r"h_\phi h_\theta h_\psi", positive=True))

#: Time derivative of the virtual control [m/s^3] and the reference attitude rates [rad/s].
v_ctrl_dot = sp.Matrix(sp.symbols(r"\dot{v}_x \dot{v}_y \dot{v}_z", real=True))
phi_d_dot, theta_d_dot = sp.symbols(r"\dot{\phi}_d \dot{\theta}_d", real=True)
eta_d_dot = sp.Matrix([phi_d_dot, theta_d_dot, psi_d_dot])
#: Filtered attitude error s_eta of Eq. (30), and the RISE integrator state w (derive.attitude_loop).
s_eta = sp.Matrix(sp.symbols("s_phi s_theta s_psi", real=True))
w_rise = sp.Matrix(sp.symbols("w_phi w_theta w_psi", real=True))
#: Controller period [s], and 1 on the first step of the RISE law (else 0).
dt, rise_start = sp.symbols("dt rise_start", real=True)
#: Inner-loop control u = eta_ddot demand of Eq. (16) [rad/s^2].
u_ctrl = sp.Matrix(sp.symbols("u_phi u_theta u_psi", real=True))
#: The inverse allocation matrix A^-1 (derive.allocation.inverse_matrix), row-major, at run time.
A_inv = sp.Matrix(4, 4, sp.symbols("Ainv_1:17", real=True))
#: The allocation matrix A (derive.allocation.allocation_matrix), row-major, at run time.
A_matrix = sp.Matrix(4, 4, sp.symbols("A_1:17", real=True))
#: The tail's side force f_3 sin(delta) [N] (along -y_B) of the previous command.
side_force = sp.Symbol(r"b_{3,\mathrm{prev}}", real=True)

#: Extensions beyond the paper (derive.envelope, derive.observer): the gains envelope, tilt_max, observer.
envelope_on, tilt_max, observer_bandwidth = sp.symbols(r"e_\mathrm{env} \theta_\max \omega_o", nonnegative=True)
thrust_range = sp.Matrix(sp.symbols(r"\bar{T}_\min \bar{T}_\max", positive=True))
#: The observer's innovation limits [m], [m/s] (derive.observer).
innovation_limit = sp.Matrix(sp.symbols(r"g_p g_v", positive=True))
#: 1: the outer loop inverts the tail's side force (derive.position_loop, derive.envelope); 0: Eq. (24) as printed.
side_force_on = sp.Symbol(r"e_\mathrm{side}", nonnegative=True)
#: What tri_controller_init derives from them: the vertical acceleration range [c_lo, c_top] of the
#: envelope [m/s^2] and tan(tilt_max).
envelope_limits = sp.Matrix(sp.symbols(r"c_\mathrm{lo} c_\mathrm{top} \tan\theta_\max", positive=True))
#: Disturbance observer state: velocity estimate before this step's correction [m/s] and the
#: estimated unmodelled acceleration [m/s^2]; the previous command's collective thrust [N]; 1 on the
#: controller's first step (any law), else 0.
z_obs = sp.Matrix(sp.symbols("z_x z_y z_z", real=True))
d_obs = sp.Matrix(sp.symbols(r"\hat{d}_x \hat{d}_y \hat{d}_z", real=True))
thrust_prev = sp.Symbol(r"T_\mathrm{prev}", real=True)
observer_start = sp.Symbol("observer_start", real=True)
#: The observer's other states (airframes.tricopter.tables.ESTIMATE_FIELDS, tri_controller.est): position estimate
#: [m], low-passed velocity [m/s] and position [m] innovations, and the side force it follows [N].
p_est = sp.Matrix(sp.symbols(r"\hat{p}_x \hat{p}_y \hat{p}_z", real=True))
eps_v = sp.Matrix(sp.symbols(r"\epsilon_{vx} \epsilon_{vy} \epsilon_{vz}", real=True))
eps_p = sp.Matrix(sp.symbols(r"\epsilon_{px} \epsilon_{py} \epsilon_{pz}", real=True))
side_est = sp.Symbol(r"\bar{b}_3", real=True)
ESTIMATE_SYMBOLS = {"p": p_est, "eps_v": eps_v, "eps_p": eps_p, "side": side_est}

#: The gain symbols by field of GAIN_FIELDS (struct tri_gains); K_xi row-major.
GAIN_SYMBOLS = {"K_xi": K_xi, "alpha_eta": alpha_eta, "beta_eta": beta_eta, "k_s": k_s, "h_eta": h_eta,
                "envelope": envelope_on, "tilt_max": tilt_max, "thrust_range": thrust_range,
                "observer": observer_bandwidth, "innovation_limit": innovation_limit,
                "tail_side_force": side_force_on}
#: The gains no derived expression reads: the measurement filter, the motor lead and the servo lag live in
#: the hand-written tri_controller_step (codegen/templates/tricopter.in.c; the motor lead and the servo lag in
#: the fragment it includes, airframes/tricopter/templates/actuators.in.c).
GAINS_UNUSED = ("filter_hz", "motor_lead", "servo_lag")
