"""The generated tri_controller_init / tri_controller_step: contract, error statuses, the two laws,
and step-by-step agreement with the numpy reference (verify/oracle/controller.py)."""
import ctypes

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.tables import GAIN_FIELDS, LAW, PARAM_FIELDS, SWITCH_GAINS, params_valid
from tririse.core.layout import layout_slices
from tririse.toolchain.library import Library, TriCommand, TriGains, from_struct, params_struct, to_struct
from tririse.verify.checks import equivalence
from tririse.verify.oracle import controller as cr
from tririse.verify.oracle import saturation


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def _hover(s):
    y = s.x0.copy()
    r = s.reference_samples()[0]
    return y, r


def _init(lib, s, law=cr.RISE, gains=None):
    status, c = lib.controller_init(params_struct(s.controller.vector()),
                                    to_struct(TriGains, s.gains_vector() if gains is None else gains), law)
    assert status == 0
    return c


def test_steps_agree_with_the_reference_on_random_inputs(lib, paper_vehicle):
    (result,) = [r for r in equivalence.run(lib, paper_vehicle, n=3000, seed=11)
                 if r.function == "tri_controller_step"]
    assert result.ok, result


def test_a_long_sequence_of_steps_agrees_with_the_reference(lib, paper):
    """2000 steps on one controller with random measurements: the RISE state stays in step."""
    rng = np.random.default_rng(5)
    c, py = _init(lib, paper), cr.Controller(np.array(paper.controller.vector()), paper.gains_vector())
    y0, r = _hover(paper)
    worst = 0.0
    for _ in range(2000):
        y = y0 + rng.normal(0, 0.05, 12)
        cmd = lib.controller_step(c, y, r, 1e-3)
        got, want = from_struct(cmd), py.step(y, r, 1e-3)
        assert (cmd.status, cmd.saturation) == (want["status"], want["saturation"])
        worst = max(worst, max(equivalence.relative_error(got[k], want[k]) for k in got))
    assert worst < 1e-12, worst
    # The C keeps w = (k_s + 1) s0 - nu, the reference s0 and nu.
    assert np.allclose(np.array(c.w[:]), (paper.k_s + 1) * py.s0 - py.nu, rtol=1e-12, atol=1e-15)


def test_update_is_the_unsaturated_step_and_reports_results_that_are_not_finite(lib, paper):
    """tri_controller_update on the controller's state gives the step's command and next RISE
    state; a NaN or an overflowing measurement makes it return TRI_ERR_NUMERIC."""
    y, r = _hover(paper)
    c = _init(lib, paper, cr.RISE)
    status, cmd, upd = lib.controller_update(c, y, r, 1e-3, rise_start=1.0)
    step = lib.controller_step(c, y, r, 1e-3)
    assert status == 0 and step.status == 0 and step.saturation == 0
    got, want = from_struct(cmd), from_struct(step)
    assert all(np.array_equal(got[k], want[k]) for k in want), (got, want)
    assert list(upd.w_next) == list(c.w) and upd.lift > 0
    assert list(upd.w_now) == list((paper.k_s + 1) * np.array(step.s[:]))
    numeric = lib.status["ERR_NUMERIC"]
    c = _init(lib, paper, cr.PAPER)  # the envelope would scale an overflowing horizontal demand to a finite one
    for field, value in ((8, np.nan), (7, np.inf), (0, 1e300)):
        bad = y.copy()
        bad[field] = value
        assert lib.controller_update(c, bad, r, 1e-3, rise_start=0.0)[0] == numeric, (field, value)


def test_a_vertical_demand_that_overflows_is_numeric_not_a_refused_thrust(lib, paper):
    """With the envelope on no demand is refused for its thrust: a height error and a climb rate that
    overflow with opposite signs make the vertical demand NaN, which is TRI_ERR_NUMERIC (found by the
    fuzzer, which had seen TRI_ERR_THRUST); a finite overflow of the same kind is clamped and flies."""
    y, r = _hover(paper)
    gains = lib.gains_default()
    assert gains.envelope == 1.0
    status, c = lib.controller_init(params_struct(paper.controller.vector()), gains, cr.RISE)
    assert status == 0
    bad = y.copy()
    bad[2], bad[5] = 1e308, -1e308
    assert lib.controller_step(c, bad, r, 1e-3).status == lib.status["ERR_NUMERIC"]
    py = cr.Controller(np.array(paper.controller.vector()), np.concatenate(list(from_struct(gains).values())))
    assert py.step(bad, r, 1e-3)["status"] == lib.status["ERR_NUMERIC"]
    bad[5] = 0.0
    assert lib.controller_step(c, bad, r, 1e-3).status == 0


def test_rise_starts_bumpless_and_pd_keeps_no_state(lib, paper):
    y, r = _hover(paper)
    c = _init(lib, paper, cr.RISE)
    first = lib.controller_step(c, y, r, 1e-3)
    assert list(first.u) == [0.0, 0.0, 0.0]
    assert np.allclose(c.w[:], (paper.k_s + 1) * np.array(first.s[:]) - 1e-3 * (
        (paper.k_s + 1) * paper.beta_eta * np.array(first.s[:]) + paper.h_eta * np.sign(first.s[:])), rtol=1e-14)
    c = _init(lib, paper, cr.PD)
    for _ in range(5):
        cmd = lib.controller_step(c, y, r, 1e-3)
    assert list(c.w) == [0.0] * 3
    assert np.allclose(cmd.u[:], -(paper.k_s + 1) * np.array(cmd.s[:]), rtol=1e-15)


@pytest.mark.parametrize("field, index, value", [("alpha_eta", 0, 0.0), ("beta_eta", 2, -1.0), ("k_s", 1, float("nan")),
                                                ("h_eta", 0, -1e-9), ("K_xi", 7, float("inf"))])
def test_init_rejects_bad_gains_and_disarms_the_controller(lib, paper, field, index, value):
    gains = to_struct(TriGains, paper.gains_vector())
    getattr(gains, field)[index] = value
    c = _init(lib, paper)
    status = lib.lib.tri_controller_init(ctypes.byref(c), ctypes.byref(params_struct(paper.controller.vector())),
                                         ctypes.byref(gains), 0)
    assert status == lib.status["ERR_GAINS"] == c.status
    y, r = _hover(paper)
    cmd = lib.controller_step(c, y, r, 1e-3)
    assert cmd.status == status and list(cmd.f) == [0.0] * 3 and cmd.delta == 0.0


@pytest.mark.parametrize("field", SWITCH_GAINS)
def test_a_switch_is_exactly_0_or_1_and_minus_0_flies_as_0(lib, paper, field):
    """A switch gain other than 0 or 1 (half, one ulp off, NaN) is refused; -0 equals 0 in IEEE 754, so it is
    accepted and flies bit for bit as 0 (an outside attack found it accepted)."""
    def command(value):
        gains = to_struct(TriGains, paper.gains_vector())
        setattr(gains, field, value)
        c = _init(lib, paper)
        status = lib.lib.tri_controller_init(ctypes.byref(c), ctypes.byref(params_struct(paper.controller.vector())),
                                             ctypes.byref(gains), 0)
        y, r = _hover(paper)
        return status, [from_struct(lib.controller_step(c, y, r, 1e-3)) for _ in range(3)]
    for value in (0.5, np.nextafter(1.0, 2.0), np.nextafter(0.0, 1.0), float("nan"), -1.0):
        assert command(value)[0] == lib.status["ERR_GAINS"], value
    (status, minus), (_, zero) = command(-0.0), command(0.0)
    assert status == lib.status["OK"]
    assert all(np.array_equal(np.asarray(a[k]), np.asarray(b[k])) for a, b in zip(minus, zero, strict=True) for k in a)


@pytest.mark.parametrize("field, value", [("alpha", np.pi / 2), ("J", 0.0), ("f_max", 0.0), ("f_min", -0.1),
                                          ("delta_max", 1.5607), ("delta_rate_max", 0.0)])
def test_init_rejects_bad_parameters(lib, paper, field, value):
    """delta_max = 1.5607 rad (89.4 deg) is below pi/2 but k tan(delta_max) > l3: no positive thrust direction."""
    p = params_struct(paper.controller.vector())
    if field == "J":
        p.J[1] = value
    else:
        setattr(p, field, value)
    assert lib.controller_init(p, to_struct(TriGains, paper.gains_vector()), 0)[0] == lib.status["ERR_PARAMS"]


def test_init_rejects_an_unknown_law(lib, paper):
    p, g = params_struct(paper.controller.vector()), to_struct(TriGains, paper.gains_vector())
    assert lib.controller_init(p, g, 7)[0] == lib.status["ERR_ARG"]


@pytest.mark.parametrize("dt", [0.0, -1e-3, float("nan"), 0.1000001, float("inf")])
def test_step_rejects_a_bad_period_and_holds_the_last_command(lib, paper, dt):
    y, r = _hover(paper)
    c = _init(lib, paper)
    good = lib.controller_step(c, y, r, 1e-3)
    before = bytes(c)
    cmd = lib.controller_step(c, y, r, dt)
    assert cmd.status == lib.status["ERR_DT"] and bytes(c) == before
    assert list(cmd.f) == list(good.f) and cmd.delta == good.delta and list(cmd.tau) == [0.0] * 3


def test_null_pointers_are_refused(lib, paper):
    c = _init(lib, paper)
    cmd = TriCommand()
    assert lib.lib.tri_controller_step(ctypes.byref(c), None, None, 1e-3, ctypes.byref(cmd)) == 1
    assert lib.lib.tri_controller_init(None, None, None, 0) == 1


def test_hover_command_is_the_trim(lib, paper):
    """At rest on the reference the command is the hover trim of the exact inverse allocation."""
    from tririse.verify.oracle import model as reference

    y, r = _hover(paper)
    y[0:3] = r[0:3]
    y[3:12] = 0.0
    r[3:14] = 0.0
    cmd = lib.controller_step(_init(lib, paper), y, r, 1e-3)
    p = np.array(paper.controller.vector())
    f, delta = reference.wrench_inverse(p, [p[0] * p[1], 0, 0, 0])
    assert np.allclose(cmd.f[:], f, rtol=1e-12) and abs(cmd.delta - delta) < 1e-12 and abs(cmd.T - p[0] * p[1]) < 1e-12


def test_servo_aware_thrusts_meet_roll_pitch_and_thrust_where_the_servo_is_estimated(lib, paper):
    """With servo_lag, the thrusts are allocated for the servo's mean angle over the step (the lag's
    model, oracle.saturation.servo_estimate) while delta is still commanded for the demand: at that
    angle they give the demanded thrust, roll and pitch torque, which the commanded angle does not."""
    from tririse.verify.oracle import model

    lag, dt = 0.05, 1e-3
    gains = paper.gains_vector().copy()
    gains[layout_slices(GAIN_FIELDS)["servo_lag"]] = lag
    gains[layout_slices(GAIN_FIELDS)["motor_lead"].start] = 0.0  # the command is then the allocation's
    c, p = _init(lib, paper, cr.RISE, gains), np.array(paper.controller.vector())
    y, r = _hover(paper)
    first = lib.controller_step(c, y, r, dt)
    assert c.servo_est == first.delta  # the servo starts at the first command
    turned = r.copy()
    turned[12] += 0.5  # a heading step: the tail servo swings
    checked = 0
    for _ in range(20):
        est = c.servo_est
        cmd = lib.controller_step(c, y, turned, dt)
        mean, end = saturation.servo_estimate(p, lag, est, cmd.delta, dt)
        assert cmd.status == 0 and c.servo_est == end and mean != cmd.delta
        if cmd.saturation & (lib.saturation["SAT_THRUST"] | lib.saturation["SAT_ROLL_PITCH"]):
            continue
        demand = np.array([cmd.T, *cmd.tau[:]])
        at_mean, at_command = model.wrench(p, cmd.f[:], mean), model.wrench(p, cmd.f[:], cmd.delta)
        assert np.allclose(at_mean[:3], demand[:3], rtol=0, atol=1e-12), (at_mean, demand)
        assert np.max(np.abs(at_command[:3] - demand[:3])) > 1e-4
        checked += 1
    assert checked >= 10


_AT = {name: sl.start for name, sl in layout_slices(PARAM_FIELDS).items()}


@settings(max_examples=40, deadline=None, derandomize=True, phases=[Phase.generate],
          suppress_health_check=[HealthCheck.filter_too_much])
@given(mass=st.floats(0.3, 3.0), f_min=st.floats(0.02, 0.5), f_max=st.floats(0.5, 3.0),
       delta_max=st.floats(10.0, 60.0), rate=st.floats(100.0, 1500.0), seed=st.integers(0, 2**32 - 1))
def test_step_agrees_for_vehicles_with_a_positive_least_thrust(lib, paper_vehicle, mass, f_min, f_max, delta_max,
                                                               rate, seed):
    """Vehicles of mass m (J with it), f_max, f_min > 0, delta_max and delta_rate_max of their own, 40 random
    three-step runs each: the C and the oracle agree.  The old tri_saturate, at the least pitch torque after a
    step at the most (its slew window centred on the lever's maximum), took the edge rounding made smaller,
    not the one nearer the thrust: delta 9.6e-2 rad off for issue 23's 1.2 kg vehicle."""
    p = np.array(paper_vehicle.vector())
    p[_AT["m"]] *= mass
    p[_AT["J"]:_AT["J"] + 3] *= mass
    p[_AT["f_max"]] *= f_max * mass
    p[_AT["f_min"]] = f_min * p[_AT["f_max"]]
    p[_AT["delta_max"]], p[_AT["delta_rate_max"]] = np.radians(delta_max), np.radians(rate)
    assume(params_valid(p))
    s = equivalence.Sampler(paper_vehicle, seed)
    worst = 0.0
    for _ in range(40):
        gains, law = s.gains(), int(s.rng.integers(0, len(LAW)))
        steps = [(s.measurement(), s.reference(), float(s.rng.uniform(1e-4, 1e-2))) for _ in range(3)]
        worst = max(worst, equivalence.controller_error(lib, p, gains, law, steps)[1])
    assert worst <= equivalence.TOLERANCE, worst


_PIECES = {"filter_hz": [20.0, 40.0, 10.0, 60.0], "motor_lead": [0.03, 0.01], "servo_lag": [0.04]}


@pytest.mark.parametrize("piece", [*_PIECES, "saturation"])
def test_each_hand_written_piece_of_the_step_agrees_with_the_oracle_on_its_own(lib, paper, piece):
    """The numpy oracle is the specification of the template's hand-written step (docs/conventions.md):
    with only one piece on (the measurement filter, the motor lead, the servo-aware allocation; or none of
    them, the saturating allocation alone), 300 steps of random measurements agree with it, every field,
    status and bit, and the piece changes the commands (so its path ran)."""
    slices = layout_slices(GAIN_FIELDS)
    off = paper.gains_vector().copy()
    for name in _PIECES:
        off[slices[name]] = 0.0
    off[slices["motor_lead"].start + 1] = 0.01  # tau_f > 0 is required even with the lead off
    on = off.copy()
    if piece in _PIECES:
        on[slices[piece]] = _PIECES[piece]
    s = equivalence.Sampler(paper.controller, 7)
    p = np.array(paper.controller.vector())
    steps = [(s.measurement(), s.reference(), 1e-3) for _ in range(300)]
    assert equivalence.controller_error(lib, p, on, cr.RISE, steps)[1] <= equivalence.TOLERANCE
    with_piece, without = cr.Controller(p, on), cr.Controller(p, off)
    outs = [(with_piece.step(y, r, dt), without.step(y, r, dt)) for y, r, dt in steps]
    saturated = sum(a["saturation"] != 0 for a, _ in outs)
    assert saturated > 100, saturated
    if piece in _PIECES:
        assert any(not np.array_equal(a["f"], b["f"]) for a, b in outs)
