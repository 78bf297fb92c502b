"""Bad input, table-driven: every field of the measurement, reference, parameters and gains
set to NaN, +Inf, -Inf and a huge value, in double and in float.  NaN and Inf get the field
group's own status; a huge value may be refused or run; either way the command is finite and
within the actuator limits and the controller state stays finite."""
import math

import numpy as np
import pytest

from tririse.airframes.tricopter.tables import GAIN_FIELDS, PARAM_FIELDS, REFERENCE_FIELDS
from tririse.core.layout import STATE_FIELDS, layout_size, layout_slices
from tririse.sim.closed_loop import COMMAND
from tririse.sim.closed_loop import FlatController as Target
from tririse.toolchain.library import Library, TriGains, params_struct, to_struct
from tririse.verify.oracle import model as oracle

HUGE = {"double": 1e300, "float": 3e38}
KINDS = ("nan", "+inf", "-inf", "huge")
GROUPS = {"measurement": STATE_FIELDS, "reference": REFERENCE_FIELDS, "params": PARAM_FIELDS, "gains": GAIN_FIELDS}
STATUS_OF = {"measurement": "ERR_MEASUREMENT", "reference": "ERR_REFERENCE", "params": "ERR_PARAMS",
             "gains": "ERR_GAINS"}


def _entries(fields):
    return [f"{f.name}[{i}]" if f.size > 1 else f.name for f in fields for i in range(f.size)]


CASES = [(group, index, name, kind) for group, fields in GROUPS.items()
         for index, name in enumerate(_entries(fields)) for kind in KINDS]


@pytest.fixture(scope="module", params=["double", "float"])
def target(request, generated_dir):
    return request.param, Target(generated_dir, request.param)


def _value(kind, precision):
    return {"nan": math.nan, "+inf": math.inf, "-inf": -math.inf, "huge": HUGE[precision]}[kind]


def _check_command(p, out, precision, armed=True):
    """f and delta finite and within the limits (f = 0 and delta = 0 for a disarmed controller)."""
    f, delta = out[COMMAND["f"]], out[COMMAND["delta"]][0]
    assert np.all(np.isfinite(out)), out
    if not armed:
        assert np.all(f == 0) and delta == 0
        return
    f_min, f_max, delta_max, _ = oracle.limits(p)
    slack = 1e-6 if precision == "float" else 0.0
    assert np.all(f >= f_min - slack) and np.all(f <= f_max * (1 + slack)), f
    assert abs(delta) <= delta_max * (1 + slack), delta


@pytest.mark.parametrize("group, index, name, kind", CASES, ids=[f"{g}.{n}={k}" for g, _, n, k in CASES])
def test_bad_value(target, paper, group, index, name, kind):
    precision, t = target
    params, gains = np.array(paper.controller.vector()), paper.gains_vector()
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    value = _value(kind, precision)
    vectors = {"measurement": y, "reference": r, "params": params, "gains": gains}
    if group in ("params", "gains"):
        vectors[group][index] = value
    status = t.init(params, gains)
    if group in ("params", "gains") and kind != "huge":
        assert status == t.status[STATUS_OF[group]]
    armed = status == 0
    step_status, out = t.step(paper.x0, paper.reference_samples()[0], 1e-3)  # a good step first
    if group in ("measurement", "reference"):
        vectors[group][index] = value
    for _ in range(3):
        step_status, out = t.step(y, r, 1e-3)
        if kind != "huge":
            assert step_status == t.status[STATUS_OF[group]], (step_status, name)
        else:
            assert step_status in t.status.values()
        _check_command(params if armed else np.array(paper.controller.vector()), out, precision, armed)
    # the controller still works, and its state stayed finite, once the input is good again
    if armed:
        step_status, out = t.step(paper.x0, paper.reference_samples()[0], 1e-3)
        if group in ("measurement", "reference"):
            assert step_status == 0 and np.all(np.isfinite(out))


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def _state_is_finite(c):
    values = [*c.w, c.side_force, *c.f_last, c.delta_last]
    return all(math.isfinite(v) for v in values)


@pytest.mark.parametrize("group, index, name, kind",
                         [c for c in CASES if c[0] in ("measurement", "reference")],
                         ids=[f"{g}.{n}={k}" for g, _, n, k in CASES if g in ("measurement", "reference")])
def test_bad_value_leaves_the_state_finite_and_unchanged(lib, paper, group, index, name, kind):
    status, c = lib.controller_init(params_struct(paper.controller.vector()),
                                    to_struct(TriGains, paper.gains_vector()), 0)
    assert status == 0
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    lib.controller_step(c, y, r, 1e-3)
    before = bytes(c)
    (y if group == "measurement" else r)[index] = _value(kind, "double")
    cmd = lib.controller_step(c, y, r, 1e-3)
    assert _state_is_finite(c)
    if kind != "huge":
        assert bytes(c) == before and cmd.status == lib.status[STATUS_OF[group]]


@pytest.mark.parametrize("dt", [0.0, -1e-3, math.nan, math.inf, -math.inf, 1e300, 0.2])
def test_bad_period(target, paper, dt):
    precision, t = target
    assert t.init(paper.controller.vector(), paper.gains_vector()) == 0
    status, out = t.step(paper.x0, paper.reference_samples()[0], dt)
    assert status == t.status["ERR_DT"]
    _check_command(np.array(paper.controller.vector()), out, precision)


@pytest.mark.parametrize("pitch_deg, expected", [(84.9, "OK"), (85.0, "ERR_ATTITUDE"), (-89.99, "ERR_ATTITUDE"),
                                                 (90.0, "ERR_ATTITUDE"), (-90.0, "ERR_ATTITUDE"),
                                                 (270.0, "ERR_ATTITUDE")])
def test_pitch_near_the_singularity(target, paper, pitch_deg, expected):
    precision, t = target
    assert t.init(paper.controller.vector(), paper.gains_vector()) == 0
    y = paper.x0.copy()
    y[7] = math.radians(pitch_deg)
    status, out = t.step(y, paper.reference_samples()[0], 1e-3)
    assert status == t.status[expected]
    _check_command(np.array(paper.controller.vector()), out, precision)


def test_a_demand_for_downward_thrust(target, paper):
    """g + v_z <= 0: the reference accelerates down faster than gravity.  The paper's law has no thrust
    for it (TRI_ERR_THRUST); with the envelope (the default) it is flown at the lowest thrust."""
    from tririse.airframes.tricopter.tables import LAW_NAMES

    precision, t = target
    r = paper.reference_samples()[0].copy()
    y = paper.x0.copy()
    y[0:3], y[3:6], r[3:6] = r[0:3], 0.0, 0.0
    r[8] = -paper.controller.g - 0.5
    for law, expected in (("paper", "ERR_THRUST"), ("rise", "OK")):
        assert t.init(paper.controller.vector(), paper.gains_vector(), LAW_NAMES[law]) == 0
        status, out = t.step(y, r, 1e-3)
        assert status == t.status[expected], law
        _check_command(np.array(paper.controller.vector()), out, precision)


def test_the_table_covers_every_field():
    assert len(CASES) == 4 * sum(layout_size(f) for f in GROUPS.values())
    assert {STATUS_OF[g] for g in GROUPS} <= {"ERR_MEASUREMENT", "ERR_REFERENCE", "ERR_PARAMS", "ERR_GAINS"}


def test_the_reference_controller_uses_the_header_codes(lib, generated_dir):
    import re

    from tririse.verify.oracle import controller as cr
    from tririse.verify.oracle import saturation as so
    st, sat = lib.status, lib.saturation
    header = (generated_dir / "tricopter.h").read_text()
    assert float(re.search(r"#define TRI_DT_MAX TRI_C\((\S+)\)", header).group(1)) == cr.DT_MAX
    assert float(re.search(r"#define TRI_PITCH_LIMIT TRI_C\((\S+)\)", header).group(1)) \
        == pytest.approx(cr.PITCH_LIMIT, abs=1e-15)
    assert (cr.OK, cr.ERR_DT, cr.ERR_MEASUREMENT, cr.ERR_REFERENCE, cr.ERR_ATTITUDE, cr.ERR_THRUST, cr.ERR_NUMERIC) == (
        st["OK"], st["ERR_DT"], st["ERR_MEASUREMENT"], st["ERR_REFERENCE"], st["ERR_ATTITUDE"], st["ERR_THRUST"],
        st["ERR_NUMERIC"])
    assert (so.SAT_MOTOR, so.SAT_SERVO, so.SAT_THRUST, so.SAT_ROLL_PITCH, so.SAT_YAW) == (
        sat["SAT_MOTOR"], sat["SAT_SERVO"], sat["SAT_THRUST"], sat["SAT_ROLL_PITCH"], sat["SAT_YAW"])


def test_a_degenerate_geometry_is_refused_at_init_and_never_reaches_the_command(lib, paper):
    """The fuzzer's finding: alpha = 5.5e-322 rad (subnormal), with a 211 kg vehicle and a reference 3.5e30 m
    away, made the re-solve at a clamped servo angle divide by l sin(alpha) = 0: f3 was NaN with status
    TRI_OK.  tri_controller_init now refuses such parameters (core.layout's magnitude bound, MAGNITUDE_MIN).  The
    allocation uses the matrices init computed, so the same parameters written into the plain-data
    controller after init do not reach it: every step's command is finite, and a step that fails
    leaves the controller as it was."""
    from tririse.core.layout import layout_slices

    at = layout_slices(PARAM_FIELDS)
    good = np.array(paper.controller.vector())
    p = good.copy()
    p[at["m"]], p[at["l3"]], p[at["alpha"]] = 211.02482599020004, 70.524509787559509, 5.5335352334219613e-322
    gains = paper.gains_vector()
    gains[layout_slices(GAIN_FIELDS)["beta_eta"].start + 1] = 107.41283696889877
    assert lib.controller_init(params_struct(p), to_struct(TriGains, gains), 0)[0] == lib.status["ERR_PARAMS"]
    q = good.copy()
    q[at["m"]], q[at["l3"]] = p[at["m"]], p[at["l3"]]
    # the paper's law: the envelope would scale the demand of a reference 3.5e30 m away down to a finite one
    status, c = lib.controller_init(params_struct(q), to_struct(TriGains, gains), 2)
    assert status == 0
    c.params.alpha = float(p[at["alpha"]][0])
    y = np.array([1.5, -0.5, 1.5, 0, 0, 0, 0.0873, -0.0873, 0.1745, 0, 0, 0])
    r = np.array([2, 3.5295369653413445e30, 2, 0, 0.0628, 0, -0.00197, 0, 0, 0, -6.2e-5, 0, 0, 0])
    saturated = 0
    for _ in range(3):
        before = bytes(c)
        cmd = lib.controller_step(c, y, r, 1e-3)
        assert cmd.status in (lib.status["OK"], lib.status["ERR_NUMERIC"])
        assert all(math.isfinite(v) for v in (*cmd.f, cmd.delta)) and _state_is_finite(c)
        if cmd.status == lib.status["ERR_NUMERIC"]:
            assert bytes(c) == before
        saturated += cmd.saturation != 0
    assert saturated  # the allocation was reached


TINY_PERIODS = {"double": (1e-320, 1e-300, 1e-200, 1e-30), "float": (1e-44, 1e-40, 1e-30, 1e-20)}


def test_a_tiny_period_with_servo_lag_flies_as_its_limit(target, paper):
    """dt -> 0 with the servo lag on: the servo's mean angle tends to where it is (1 - exp(-dt / tau) by
    expm1), so a subnormal dt gives the command of any tiny dt; before, 1e-320 gave f3 = 2.48 N against
    0.64 N at 1e-300.  Both ends of (0, TRI_DT_MAX] fly, 0 and beyond TRI_DT_MAX are refused."""
    from tririse.airframes.tricopter.tables import DT_MAX

    precision, t = target
    params, gains = np.array(paper.controller.vector()), paper.gains_vector()
    gains[layout_slices(GAIN_FIELDS)["servo_lag"].start] = 0.03
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    turn = r.copy()
    turn[12] = 0.5  # a yaw demand: the servo command moves away from its estimate
    commands = []
    for dt in TINY_PERIODS[precision]:
        assert t.init(params, gains) == 0
        assert t.step(y, r, 1e-3)[0] == 0
        status, out = t.step(y, turn, dt)
        assert status == 0, dt
        _check_command(params, out, precision)
        commands.append(out[:4])
    assert np.allclose(commands, commands[-1], rtol=1e-6, atol=1e-6), commands
    beyond = np.nextafter(DT_MAX, 1.0) if precision == "double" else DT_MAX * 1.001
    for dt, expected in ((DT_MAX, "OK"), (beyond, "ERR_DT")):
        assert t.init(params, gains) == 0
        assert t.step(y, r, 1e-3)[0] == 0
        status, out = t.step(y, turn, dt)
        assert status == t.status[expected], dt
        _check_command(params, out, precision)


TINIEST = {"double": (5e-324, 1e-300), "float": (1e-45, 1e-38)}


def test_a_subnormal_period_on_the_first_saturated_step_keeps_the_slew_window(target, paper):
    """A slow servo (delta_rate_max 0.1 rad/s) and a subnormal dt make the slew delta_rate_max dt exactly 0; the
    kept slew of a controller never saturated was 0 too, with cos and sin 0, so the window's edges came out
    (0, 0) and every motor went to 0 N (an outsider's find).  The first saturated step computes its slew."""
    precision, t = target
    params, gains = np.array(paper.controller.vector()), paper.gains_vector()
    params[layout_slices(PARAM_FIELDS)["delta_rate_max"].start] = 0.1
    for name in ("envelope", "observer", "motor_lead"):  # the lead off by its first entry, as tri_gains says
        gains[layout_slices(GAIN_FIELDS)[name].start] = 0.0
    y, r = np.zeros(12), np.zeros(len(paper.reference_samples()[0]))
    climb_y, climb_r = y.copy(), r.copy()
    climb_y[6], climb_y[9], climb_y[11], climb_r[2] = 0.8, 30.0, -30.0, 50.0
    commands = []
    for dt in TINIEST[precision]:
        assert t.init(params, gains) == 0
        for _ in range(20):
            t.step(y, r, 1e-3)
        status, out = t.step(climb_y, climb_r, dt)
        assert status == 0, dt
        _check_command(params, out, precision)
        commands.append(out[:4])
    assert np.array_equal(commands[0], commands[1]) and max(commands[0][:3]) > 1.0, commands
