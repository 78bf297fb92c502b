"""The saturating allocation (tri_allocate, and inside tri_controller_step): the command stays
within the actuator limits, the priority is roll and pitch, then thrust, then yaw, the flags say
what was given up, the servo slew is limited, and the RISE integrator does not wind up."""
import math
from dataclasses import replace

import numpy as np
import pytest

from tririse.toolchain.library import Library, TriGains, params_struct, to_struct
from tririse.verify.oracle import controller as cr
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle import saturation


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


@pytest.fixture(scope="module")
def p(paper_vehicle):
    return np.array(paper_vehicle.vector())


def _limits(p):
    f_min, f_max, delta_max, _ = oracle.limits(p)
    return f_min, f_max, delta_max


def _within(p, f, delta, lo=None, hi=None):
    f_min, f_max, delta_max = _limits(p)
    lo = -delta_max if lo is None else lo
    hi = delta_max if hi is None else hi
    return bool(np.all(np.isfinite(f)) and np.all(f >= f_min) and np.all(f <= f_max) and lo <= delta <= hi)


def test_a_feasible_demand_is_met_exactly_without_flags(lib, p):
    w = [p[0] * p[1], 0.01, -0.02, 0.005]
    status, f, delta, flags = lib.allocate(params_struct(p), w, -1.0, 1.0)
    assert status == 0 and flags == 0
    assert np.allclose(oracle.wrench(p, f, delta), w, rtol=0, atol=1e-12)


def test_too_much_thrust_keeps_roll_and_pitch_and_moves_the_thrust(lib, p):
    w = [30.0, 0.05, -0.03, 0.0]  # 30 N needs far more than three 4 N motors
    status, f, delta, flags = lib.allocate(params_struct(p), w, -1.0, 1.0)
    sat = lib.saturation
    assert status == 0 and _within(p, f, delta)
    assert flags & sat["SAT_THRUST"] and flags & sat["SAT_MOTOR"] and not flags & sat["SAT_ROLL_PITCH"]
    achieved = oracle.wrench(p, f, delta)
    assert np.allclose(achieved[1:3], w[1:3], atol=1e-12) and achieved[0] < w[0]


def test_too_much_roll_scales_roll_and_pitch_together(lib, p):
    w = [p[0] * p[1], 2.0, 1.0, 0.0]  # 2 N m of roll is beyond the front motors' 4 N at 0.14 m
    status, f, delta, flags = lib.allocate(params_struct(p), w, -1.0, 1.0)
    assert status == 0 and _within(p, f, delta) and flags & lib.saturation["SAT_ROLL_PITCH"]
    achieved = oracle.wrench(p, f, delta)[1:3]
    scale = achieved / np.array(w[1:3])
    assert 0 < scale[0] < 1 and math.isclose(scale[0], scale[1], rel_tol=1e-9)


def test_a_yaw_demand_beyond_the_servo_gives_up_yaw_only(lib, p):
    w = [p[0] * p[1], 0.0, 0.0, 1.0]  # 1 N m of yaw needs far more than 30 deg of tail tilt
    status, f, delta, flags = lib.allocate(params_struct(p), w, -1.0, 1.0)
    sat = lib.saturation
    assert status == 0 and _within(p, f, delta) and delta == pytest.approx(_limits(p)[2], abs=0)
    assert flags & sat["SAT_SERVO"] and flags & sat["SAT_YAW"]
    assert not flags & (sat["SAT_THRUST"] | sat["SAT_ROLL_PITCH"])
    achieved = oracle.wrench(p, f, delta)
    assert np.allclose(achieved[:3], w[:3], atol=1e-12) and 0 < achieved[3] < w[3]


def test_random_demands_respect_the_limits_and_the_priority(lib, p):
    """Whatever the demand: f and delta within the limits; whatever is not flagged is achieved."""
    rng = np.random.default_rng(3)
    sat = lib.saturation
    for _ in range(3000):
        w = np.array([rng.uniform(0, 15), *rng.normal(0, [0.5, 0.5, 0.3])])
        lo = rng.uniform(-0.5, 0.3)
        hi = lo + rng.uniform(0, 0.2)
        status, f, delta, flags = lib.allocate(params_struct(p), w, lo, hi)
        servo = (max(lo, -_limits(p)[2]), min(hi, _limits(p)[2]))  # the range cut to +-delta_max
        assert status == 0 and _within(p, f, delta, *servo)
        achieved = oracle.wrench(p, f, delta)
        if not flags & sat["SAT_ROLL_PITCH"]:
            assert np.allclose(achieved[1:3], w[1:3], atol=1e-9), (w, flags)
        if not flags & (sat["SAT_ROLL_PITCH"] | sat["SAT_THRUST"]):
            assert abs(achieved[0] - w[0]) < 1e-9, (w, flags)
        if not flags & (sat["SAT_ROLL_PITCH"] | sat["SAT_THRUST"] | sat["SAT_YAW"]):
            assert np.allclose(achieved, w, atol=1e-9)
        want = saturation.saturate(p, w[0], w[1:], oracle.allocation_solve(p, w), servo)
        assert want[4] == flags and np.allclose(want[0], f, atol=1e-12) and abs(want[1] - delta) < 1e-12


def test_allocate_refuses_bad_input(lib, p):
    st = lib.status
    assert lib.allocate(params_struct(p), [np.nan, 0, 0, 0], -1, 1)[0] == st["ERR_ARG"]
    assert lib.allocate(params_struct(p), [5, 0, 0, 0], 0.2, 0.1)[0] == st["ERR_ARG"]
    bad = p.copy()
    bad[10] = -1.0  # f_max
    assert lib.allocate(params_struct(bad), [5, 0, 0, 0], -1, 1)[0] == st["ERR_PARAMS"]


def _controller(lib, paper, law=cr.RISE):
    status, c = lib.controller_init(params_struct(paper.controller.vector()),
                                    to_struct(TriGains, paper.gains_vector()), law)
    assert status == 0
    return c


def test_the_servo_slews_at_most_its_rate(lib, paper):
    """A yaw reference that flips by 180 deg every 50 ms: the servo is rate-limited from the second step."""
    c = _controller(lib, paper)
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    rate = paper.controller.delta_rate_max
    dt, last, limited = 1e-3, None, 0
    for k in range(400):
        r[12] = 0.0 if (k // 50) % 2 == 0 else math.pi - 1e-3
        cmd = lib.controller_step(c, y, r, dt)
        assert cmd.status == 0 and _within(np.array(paper.controller.vector()), np.array(cmd.f[:]), cmd.delta)
        if last is not None:
            assert abs(cmd.delta - last) <= rate * dt * (1 + 1e-12)
            limited += bool(cmd.saturation & lib.saturation["SAT_SERVO"])
        last = cmd.delta
    assert limited > 0


def test_the_rise_integrator_is_held_while_its_axis_is_saturated(lib, paper):
    """After a bumpless start, a sudden large roll error saturates roll-pitch: w_phi and w_theta stop
    integrating while w_psi goes on; once the error is gone they integrate again.  The measurement
    filter is off, so that the jump reaches the loop at once."""
    c = _controller(lib, replace(paper, extensions={**paper.extensions, "filter_hz": np.zeros(4)}))
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    assert lib.controller_step(c, y, r, 1e-3).saturation == 0
    y[6], y[9] = 1.0, 8.0  # 57 deg and 8 rad/s of roll: more torque than the front motors give
    for _ in range(20):
        w_before = np.array(c.w[:])
        cmd = lib.controller_step(c, y, r, 1e-3)
        assert cmd.status == 0 and cmd.saturation & lib.saturation["SAT_ROLL_PITCH"]
        assert np.array_equal(np.array(c.w[:2]), w_before[:2])
        assert (c.w[2] == w_before[2]) == bool(cmd.saturation & lib.saturation["SAT_YAW"])
    y = paper.x0.copy()
    w_before = np.array(c.w[:])
    cmd = lib.controller_step(c, y, r, 1e-3)
    assert not cmd.saturation & lib.saturation["SAT_ROLL_PITCH"] and np.all(np.array(c.w[:2]) != w_before[:2])
