"""The tricopter's tables, defined once: its parameter, reference, gain, command and update layouts, the
gains' defaults, the controller's codes and limits, and the ranges and relations tri_controller_init checks.
Plain data (no sympy), so that loaders and bindings need no derivation; the machinery (Field, Code, Range,
Relation, the state layout) is core.layout's.

The parameter layout is the order of the run-time parameter vector that every generated function takes,
and the field order of the C struct ``tri_params``.  codegen renders the header from these tables;
verify's ctypes mirrors and the numpy oracle read them.
"""
from __future__ import annotations

import math

from tririse.core.expr import Expr, Fields, Var, all_of, any_of, cos, eq, evaluate, isfinite, sin
from tririse.core.layout import (
    POSITIVE,
    STATE_FIELDS,
    Code,
    Field,
    Range,
    Relation,
    layout_size,
    layout_slices,
    relation_holds,
)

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
    Field("K_xi", 18, "1/s^2 | 1/s", "outer-loop gain K_xi of Eq. (29), 3x6 row-major, acting on [e_xi, e_xi_dot]",
          shape=(3, 6)),
    Field("alpha_eta", 3, "1/s", "alpha_eta of Eq. (30), one per Euler angle"),
    Field("beta_eta", 3, "1/s", "beta_eta of Eq. (31)"),
    Field("k_s", 3, "1/s", "the paper's g_eta of Eq. (39), renamed because g is gravity"),
    Field("h_eta", 3, "rad/s^3", "h_eta of Eq. (39), the gain of the integral of sign(s)"),
    # Beyond the paper (derive.envelope, derive.observer, the measurement filter and the motor lead of
    # tri_controller_step); TRI_LAW_PAPER switches them off (PAPER_OFF).
    Field("envelope", 1, "-", "1: the demand of Eq. (29) is projected onto the thrust and tilt envelope before "
          "Eq. (24); 0: Eq. (24) on the raw demand, as in the paper"),
    Field("tilt_max", 1, "rad", "largest tilt of the commanded thrust axis from the vertical, in (0, pi/2)"),
    Field("thrust_range", 2, "-", "collective thrust (T_min, T_max) as fractions of 3 f_max: vertical acceleration "
          "stays within [T_min / m, T_max cos(tilt_max) / m], so full tilt is always within T_max"),
    Field("observer", 1, "rad/s", "bandwidth omega_o of the model-based estimate of position, velocity, disturbance "
          "and the tail's side force (derive.observer: a triple pole at -omega_o), which the outer loop uses in place "
          "of the measured xi, xi_dot; 0 switches it off (Eq. 29 on the measurement, as printed)"),
    Field("innovation_limit", 2, "m | m/s", "the observer's position and velocity innovations xi - p, xi_dot - z are "
          "clamped to +- these before its low-pass, so that one wild sample (a motion-capture glitch) moves the "
          "estimate by at most the low-pass's step times the limit"),
    Field("filter_hz", len(STATE_FIELDS), "Hz", "cutoff of the first-order low-pass on each measurement field "
          "(xi, xi_dot, eta, omega_body) before the step uses it; 0 passes that field through"),
    Field("motor_lead", 2, "s", "(tau_m, tau_f): each motor command is led by (tau_m s + 1) / (tau_f s + 1), so a "
          "first-order motor of time constant tau_m responds as one of tau_f; tau_m = 0 switches it off"),
    Field("servo_lag", 1, "s", "time constant of the tail servo, modelled as a first-order lag behind its command "
          "no faster than delta_rate_max: the thrusts are allocated for its estimated angle; 0 takes the servo as "
          "instantaneous"),
    Field("tail_side_force", 1, "-", "1: the outer loop inverts the tail's side force b3 = f3 sin(delta) of the "
          "previous command (the reference roll turns by asin(b3 / |F|), an angle the envelope reserves within "
          "tilt_max); 0: Eq. (24) as printed, the side force left to the position loop"),
)
#: The gains that switch an extension on (1) or off (0): scenario files give them as true or false.
SWITCH_GAINS = ("envelope", "tail_side_force")
#: The gains of the paper's controller (Eqs. 29-39); every other field is an extension beyond it.
PAPER_GAINS = ("K_xi", "alpha_eta", "beta_eta", "k_s", "h_eta")
#: What tri_gains_default() fills in: the paper's gains (scenarios/paper.toml: position poles at
#: -2 rad/s, alpha_eta 5, beta_eta 2, k_s 19, h_eta from Eq. (44) for its disturbance) and the extensions on.
GAIN_DEFAULTS: dict[str, tuple[float, ...]] = {
    "K_xi": (4.0, 0.0, 0.0, 4.0, 0.0, 0.0,
             0.0, 4.0, 0.0, 0.0, 4.0, 0.0,
             0.0, 0.0, 4.0, 0.0, 0.0, 4.0),
    "alpha_eta": (5.0, 5.0, 5.0),
    "beta_eta": (2.0, 2.0, 2.0),
    "k_s": (19.0, 19.0, 19.0),
    "h_eta": (25.0, 3.5, 2.5),
    "envelope": (1.0,),
    "tilt_max": (math.radians(40.0),),  # PX4's MPC_TILTMAX_AIR is 45 deg, ArduPilot's ANGLE_MAX 30 deg
    # PX4 MPC_THR_MIN 0.12, MPC_THR_MAX 1; 10 % kept for torque at the top, and at the bottom 15 %, because
    # at 10 % the motor lead drives a motor to 0 N while a 5 m climb decelerates (5.1 deg against 3.1 deg)
    "thrust_range": (0.15, 0.9),
    "observer": (4.0,),  # twice the outer loop's poles: a 2 N gust peaks at 2.7 deg (6 deg at 2 rad/s)
    # far above what flight gives them (a 2 N gust: 0.5 m/s; noise: cm, cm/s), far below a glitch
    "innovation_limit": (1.0, 2.0),
    # position and velocity unfiltered: the observer low-passes its innovations at 3 omega_o, and a filter before it
    # would lag the estimate (docs/scenarios.md); attitude at 30 Hz and rates at 15 Hz (PX4 filters its gyro at
    # 30-40 Hz) keep the command rates of typical noise within 10 N/s and 100 deg/s
    "filter_hz": (0.0, 0.0, 30.0, 15.0),
    # a 30 ms motor (a 10-inch propeller's) made to answer in 5 ms; harmless on faster motors
    "motor_lead": (0.03, 0.005),
    # off: the controller cannot know the servo's time constant (docs/scenarios.md, tririse servo)
    "servo_lag": (0.0,),
    # on: at hover the paper's vehicle rolls 2 deg against its tail's side force (0.35 m/s^2)
    "tail_side_force": (1.0,),
}
#: The number of entries of each gain field, by name.
GAIN_SIZES = {f.name: f.size for f in GAIN_FIELDS}
#: The gain entries TRI_LAW_PAPER sets to 0 at init (field, entry), which switches every extension
#: off and leaves the paper's controller exactly.
PAPER_OFF: tuple[tuple[str, int], ...] = (("envelope", 0), ("observer", 0),
                                          *(("filter_hz", i) for i in range(len(STATE_FIELDS))),
                                          ("motor_lead", 0), ("servo_lag", 0), ("tail_side_force", 0))
#: What tri_controller_step returns besides its status (struct tri_command).  f and delta lead:
#: sim/sim_harness.c reads the command (f, delta) from the first four entries.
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
    Field("d_hat", 3, "m/s^2", "the observer's estimate of the unmodelled acceleration in {I} (0 when it is off)"),
)
#: The observer's states beyond (z, d) (tri_controller.est, derive.observer), by offset.
ESTIMATE_FIELDS: tuple[Field, ...] = (
    Field("p", 3, "m", "position estimate"),
    Field("eps_v", 3, "m/s", "velocity innovation xi_dot - z, low-passed at 3 omega_o"),
    Field("eps_p", 3, "m", "position innovation xi - p, low-passed at 3 omega_o"),
    Field("side", 1, "N", "the tail's side force b3 followed at omega_o"),
)
#: What tri_controller_update returns besides the command (struct tri_update): what
#: tri_controller_step needs to saturate, check and advance the step.
UPDATE_FIELDS: tuple[Field, ...] = (
    Field("tail_a", 1, "N", "a3 = f3 cos(delta), the tail thrust along +z_B; delta is valid if a3 > 0"),
    Field("side_force", 1, "N", "b3 = f3 sin(delta), the tail's lateral thrust along -y_B, of this command"),
    Field("w_now", 3, "rad/s^2", "RISE integrator state of this step (the initial one on the first step)"),
    Field("w_next", 3, "rad/s^2", "RISE integrator state for the next step, w_now + dt w_dot"),
    Field("lift", 1, "m/s^2", "v_z + g after the envelope, the vertical acceleration the thrust must supply; "
          "(24) holds for lift > 0"),
    Field("z_next", 3, "m/s", "observer velocity estimate for the next step, before its thrust is known"),
    Field("d_next", 3, "m/s^2", "observer disturbance estimate for the next step"),
    Field("est_next", layout_size(ESTIMATE_FIELDS), "m | m/s | N",
          "the observer's other states for the next step, laid out as ESTIMATE_FIELDS"),
)

#: enum tri_status: every function returns one of these.
STATUS_CODES: tuple[Code, ...] = (
    Code("OK", 0, "success"),
    Code("ERR_NULL", 1, "a pointer argument was NULL; nothing was written"),
    Code("ERR_ARG", 2, "tri_controller_init: the law is not an enum tri_law"),
    Code("ERR_PARAMS", 3, "a tri_params field is NaN, +-Inf or out of range (see tri_controller_init)"),
    Code("ERR_GAINS", 4, "a tri_gains field is NaN, +-Inf or out of range"),
    Code("ERR_DT", 5, "dt is not in (0, TRI_DT_MAX], or is NaN"),
    Code("ERR_MEASUREMENT", 6, "a tri_measurement field is NaN or +-Inf"),
    Code("ERR_REFERENCE", 7, "a tri_reference field is NaN or +-Inf"),
    Code("ERR_ATTITUDE", 8, "|pitch| >= TRI_PITCH_LIMIT: Phi(eta) of Eq. (8) is (near) singular"),
    Code("ERR_THRUST", 9, "envelope off: the position loop demands g + v_z <= 0, zero or downward thrust"),
    Code("ERR_NUMERIC", 10, "a finite input overflowed inside the step (a result is not finite); from "
                            "tri_controller_init: this build does not honour NaN (finite maths assumed)"),
)
#: enum tri_saturation: bits of tri_command.saturation.
SATURATION_BITS: tuple[Code, ...] = (
    Code("SAT_MOTOR", 1, "a motor thrust is at f_min or f_max (so thrust or roll-pitch gave way)"),
    Code("SAT_SERVO", 2, "the servo is at +-delta_max or at its slew-rate limit"),
    Code("SAT_THRUST", 4, "the collective thrust differs from the demand T"),
    Code("SAT_ROLL_PITCH", 8, "the roll and pitch torques are scaled down (RISE roll, pitch integrators held)"),
    Code("SAT_YAW", 16, "the yaw torque differs from the demand (RISE yaw integrator held)"),
)
#: enum tri_law: the inner-loop law of tri_controller_init.
LAW_CODES: tuple[Code, ...] = (
    Code("LAW_RISE", 0, "Eq. (39) in integral form: u = -(k_s+1) s + w, w' = -(k_s+1) beta_eta s - h_eta sign(s)"),
    Code("LAW_PD", 1, "baseline without the integral: u = -(k_s+1) s"),
    Code("LAW_PAPER", 2,
         "the paper's controller exactly: LAW_RISE with the envelope, observer, filter and motor lead off"),
)
STATUS = {c.name: c.value for c in STATUS_CODES}
#: The laws by the names scenarios and the CLI use: rise, pd, paper.
LAW_NAMES = {c.name.removeprefix("LAW_").lower(): c.value for c in LAW_CODES}
SATURATION = {c.name: c.value for c in SATURATION_BITS}
LAW = {c.name: c.value for c in LAW_CODES}

#: What rounding may leave off a limit in the saturating allocation, in units of tri_real's epsilon
#: times f_max [N] (for thrusts, and for the tail thrust's distance from the window's edges): a point
#: that far outside still counts as on the limit, and a level that close to its demand as met (the
#: TRI_SAT_* bits).
ALLOCATION_ROUNDING = 64.0
#: tri_controller.alloc: what the saturating allocation needs of the parameters alone, computed once by
#: tri_controller_init (tri_allocation_constants, derive.allocation.saturation_constants; TRI_ALLOC_<NAME> in
#: tricopter.c).  (a, b) = (f3 cos(delta), f3 sin(delta)) is the tail's thrust, PITCH_A .. YAW_B the entries of A
#: (airframes.tricopter.allocation_entries).
ALLOCATION_CONSTANT_FIELDS: tuple[Field, ...] = (
    Field("cos_max", 1, "-", "cos(delta_max)"),
    Field("sin_max", 1, "-", "sin(delta_max)"),
    Field("rho", 1, "m", "|(PITCH_A, PITCH_B)|, the largest pitch torque of a unit tail thrust"),
    Field("most_delta", 1, "rad", "the servo angle of that largest pitch lever, atan2(PITCH_B, PITCH_A)"),
    Field("most_a", 1, "N", "a of the tail thrust f_max along that angle, f_max PITCH_A / rho"),
    Field("most_b", 1, "N", "b of it, f_max PITCH_B / rho"),
    Field("grad_a", 1, "N", "a of f_max times the unit gradient of the thrust over (a, b) at fixed pitch torque, "
          "f_max (PITCH_U - PITCH_A) / |(PITCH_U - PITCH_A, -PITCH_B)|"),
    Field("grad_b", 1, "N", "b of it, -f_max PITCH_B / |(PITCH_U - PITCH_A, -PITCH_B)|"),
    Field("det", 1, "m", "PITCH_A - PITCH_U > 0, the determinant of the rows T and tau_theta in (u, a)"),
    Field("a1", 1, "-", "-PITCH_B / det: how a moves with b at fixed thrust and pitch torque"),
    Field("yaw1", 1, "m", "(YAW_A - YAW_U) a1 + YAW_B > 0: how the yaw torque moves with b there"),
)

#: Longest controller period tri_controller_step accepts [s] (TRI_DT_MAX); a longer one means a
#: stalled loop.
DT_MAX = 0.1
#: |theta| [deg] from which tri_controller_step refuses the measurement (TRI_PITCH_LIMIT): Phi(eta)
#: of Eq. (8) has 1/cos(theta), singular at 90 deg (1/cos = 11.5 here).
PITCH_LIMIT_DEG = 85.0

#: The range of the full thrust's acceleration 3 f_max / m [m/s^2] (a relation of PARAM_RELATIONS).
ACCELERATION_MIN, ACCELERATION_MAX = 1e-12, 1e15
#: Valid range of each parameter field; a field not named here must be positive.
PARAM_RANGES: dict[str, Range] = {
    "alpha": Range(upper=math.pi / 2),
    "delta_max": Range(upper=math.pi / 2),
    "f_min": Range(closed=True),
    "f_max": Range(closed=True),  # positive through the relation f_max > f_min, which names the cause
}
_p = Fields(PARAM_FIELDS)
PARAM_RELATIONS: tuple[Relation, ...] = (
    Relation("J", all_of(_p.J[0] <= _p.J[1] + _p.J[2], _p.J[1] <= _p.J[0] + _p.J[2], _p.J[2] <= _p.J[0] + _p.J[1]),
             "violates the triangle inequality of a rigid body"),
    Relation("f_max", _p.f_max > _p.f_min, "must exceed f_min"),
    # the envelope forms accelerations between thrust_range[0] (>= 0.001) and 1 times 3 f_max / m and squares them:
    # within these bounds the squares stay normal floats (float, 3 f_max / m = 6e-20 m/s^2: a 3e-6 rad tilt error)
    Relation("f_max", all_of(3.0 * _p.f_max / _p.m >= ACCELERATION_MIN, 3.0 * _p.f_max / _p.m <= ACCELERATION_MAX),
             f"must give the vehicle an acceleration 3 f_max / m within [{ACCELERATION_MIN:g}, {ACCELERATION_MAX:g}] "
             "m/s^2"),
    Relation("delta_max", _p.k * sin(_p.delta_max) < _p.l3 * cos(_p.delta_max),
             "k tan(delta_max) must stay below l3, or the tilted tail rotor no longer lifts "
             "(derive.allocation.pitch_lever)"),
    # f_min / f_max in [0, 1) keeps every product within two parameters' magnitude (no float overflow)
    Relation("f_min", all_of(_p.f_min / _p.f_max * 2.0 * _p.l * sin(_p.alpha)
                             <= _p.l3 * cos(_p.delta_max) - _p.k * sin(_p.delta_max),
                             _p.f_min / _p.f_max * (_p.l3 + _p.k) <= 2.0 * _p.l * sin(_p.alpha)),
             "is so close to f_max that no thrusts balance the pitch torque at some servo angle "
             "(the saturating allocation needs lambda = 0 to fit)"),
)


_g = Fields(GAIN_FIELDS)
#: The gains bounded entry by entry, [lo, hi] in the field's unit: each is a relation of GAIN_RELATIONS, and the
#: range from which verify's equivalence sampler draws a gain it has no rule of its own for.
GAIN_BOUNDS: dict[str, tuple[float, float]] = {
    # the estimate couples into the attitude loop above about 208 rad/s (hover at 1 kHz: a limit cycle, and from
    # 450 rad/s refused steps; an outside attack measured it): 100 rad/s leaves a factor of 2
    "observer": (0.0, 100.0),
    "innovation_limit": (0.01, 100.0),
    # backward Euler is stable at any cutoff; 10 kHz bounds them to what a sample rate can mean
    "filter_hz": (0.0, 10000.0),
    "servo_lag": (0.0, 1.0),
}


def _within(name: str) -> Relation:
    """The relation of GAIN_BOUNDS[name]: every entry of the field within [lo, hi]."""
    (lo, hi), size = GAIN_BOUNDS[name], GAIN_SIZES[name]
    unit, x = next(f.unit for f in GAIN_FIELDS if f.name == name), getattr(_g, name)
    if size == 1:
        return Relation(name, all_of(x >= lo, x <= hi), f"must lie in [{lo:g}, {hi:g}] {unit}")
    return Relation(name, all_of(*(all_of(x[i] >= lo, x[i] <= hi) for i in range(size))),
                    f"must each lie in [{lo:g}, {hi:g}] {unit}")


#: Conditions on the gains beyond the paper's (GAIN_RULES), checked in order after those.
GAIN_RELATIONS: tuple[Relation, ...] = (
    *(Relation(name, any_of(eq(getattr(_g, name), 0.0), eq(getattr(_g, name), 1.0)), "must be 0 (off) or 1 (on)")
      for name in SWITCH_GAINS),
    Relation("tilt_max", all_of(_g.tilt_max > 0.0, _g.tilt_max < math.pi / 2),
             "must lie strictly between 0 and pi/2 (90 deg)"),
    # T_min >= 0.001 keeps the lowest vertical acceleration T_min / m a normal number for every
    # vehicle (a subnormal T_min made it 0, and a level descent a refused thrust: the fuzzer)
    Relation("thrust_range", all_of(_g.thrust_range[0] >= 0.001, _g.thrust_range[1] <= 1.0,
                                    _g.thrust_range[0] < _g.thrust_range[1] * cos(_g.tilt_max)),
             "must satisfy 0.001 <= T_min < T_max cos(tilt_max) and T_max <= 1 (fractions of 3 f_max)"),
    _within("observer"),
    _within("innovation_limit"),
    _within("filter_hz"),
    # tau_f >= 0.1 ms bounds the lead's gain tau_m / tau_f to 10^4 (a subnormal tau_f made it Inf: the fuzzer)
    Relation("motor_lead", all_of(_g.motor_lead[0] >= 0.0, _g.motor_lead[0] <= 1.0, _g.motor_lead[1] >= 0.0001,
                                  _g.motor_lead[1] <= 1.0), "must be tau_m in [0, 1] s and tau_f in [0.0001, 1] s"),
    _within("servo_lag"),
)


def _gain_rule(name: str) -> Expr:
    x = Var(name)
    if name == "h_eta":
        return all_of(x >= 0.0, isfinite(x))
    if name == "K_xi" or any(r.field == name for r in GAIN_RELATIONS):
        return isfinite(x)
    return all_of(x > 0.0, isfinite(x))


#: The rule each entry of a field must satisfy, as a condition on Var(field) standing for the entry (every
#: entry of J, K_xi alike); tri_controller_init checks them in layout order, then the relations.  Gains:
#: the paper's K_xi finite, h_eta >= 0, alpha_eta, beta_eta, k_s > 0; the extensions' fields finite (then their
#: GAIN_RELATIONS).
PARAM_RULES: dict[str, Expr] = {f.name: PARAM_RANGES.get(f.name, POSITIVE).rule(Var(f.name)) for f in PARAM_FIELDS}
GAIN_RULES: dict[str, Expr] = {f.name: _gain_rule(f.name) for f in GAIN_FIELDS}


def param_in_range(name: str, x: float) -> bool:
    """Whether x is a valid value of parameter field ``name`` (False for NaN and +-Inf)."""
    return bool(evaluate(PARAM_RULES[name], {name: x}))


def gain_violation(values: dict) -> Relation | None:
    """The first of GAIN_RELATIONS that the gain fields ``values`` (by name) fail, else None."""
    return next((r for r in GAIN_RELATIONS if not relation_holds(r, values)), None)


def first_violation(values: dict) -> tuple[str, int, float] | Relation | None:
    """What tri_controller_init would refuse in the parameter fields ``values`` (by name, in the struct's
    units): (field, entry index, value) of the first entry out of its range, else the first relation that
    fails, else None."""
    for f in PARAM_FIELDS:
        entries = values[f.name] if f.size > 1 else (values[f.name],)
        for i, x in enumerate(entries):
            if not param_in_range(f.name, x):
                return f.name, i, x
    return next((r for r in PARAM_RELATIONS if not relation_holds(r, values)), None)


def params_valid(vector) -> bool:
    """Whether a flat parameter vector passes what tri_controller_init checks."""
    at = layout_slices(PARAM_FIELDS)
    values = {f.name: [float(x) for x in vector[at[f.name]]] if f.size > 1 else float(vector[at[f.name]][0])
              for f in PARAM_FIELDS}
    return first_violation(values) is None
