"""The brute-force priority-optimal allocation itself: what it finds for the issue's example, exact
where the exact inverse fits, the fixed-angle allocation for a window of one angle, and ranges
that hold its own allocation."""
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.allocation_entries import PITCH_A, PITCH_B, PITCH_U
from tririse.toolchain.library import Library, params_struct
from tririse.verify.oracle import allocation as al
from tririse.verify.oracle import model


@pytest.fixture(scope="module")
def p(paper_vehicle):
    return np.array(paper_vehicle.vector())


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_it_keeps_the_thrust_that_clamping_the_servo_gives_up(p, lib):
    """Issue 15's demand: the clamped servo angle (30 deg) loses 1.06 N of thrust; 23.2 deg meets T,
    tau_phi and tau_theta exactly and gives up only yaw (0.359 of 0.697 N m).  tri_allocate finds it."""
    w = np.array([9.5725, 0.0, 0.4802, 0.6972])
    delta_max = model.limits(p)[2]
    best = al.optimal(p, w, -delta_max, delta_max)
    assert best.best[0, 0] == 1.0 and best.best[0, 1] == pytest.approx(0.0, abs=1e-9)
    assert math.degrees(best.delta[0]) == pytest.approx(23.2187, abs=1e-3)
    assert np.allclose(best.f[0], [2.948, 2.948, 4.0], atol=1e-3)
    assert np.allclose(al.achieved(p, best.f[0], best.delta[0])[:3], w[:3], atol=1e-9)
    _, f, d, flags = lib.allocate(params_struct(p), w, -delta_max, delta_max)
    assert np.allclose(al.achieved(p, f, d)[:3], w[:3], atol=1e-12)
    assert al.achieved(p, f, d)[3] == pytest.approx(0.3587, abs=1e-4)
    assert math.degrees(d) == pytest.approx(23.2187, abs=1e-3)
    assert flags == lib.saturation["SAT_YAW"] | lib.saturation["SAT_MOTOR"]


def test_a_demand_that_fits_is_allocated_exactly(p):
    w = model.wrench(p, np.array([1.8, 1.5, 1.7]), 0.1)
    best = al.optimal(p, w, -0.5, 0.5)
    assert best.exact[0] and np.allclose(best.best, [[1.0, 0.0, 0.0]])
    assert best.delta[0] == pytest.approx(0.1, abs=1e-12) and np.allclose(best.f[0], [1.8, 1.5, 1.7])


def test_a_window_of_one_angle_leaves_only_the_thrusts_to_choose(p, lib):
    """With delta fixed the levels are intervals in f: oracle and tri_allocate agree to 1e-9."""
    rng = np.random.default_rng(5)
    W = np.column_stack([rng.uniform(0, 14, 40), rng.uniform(-0.4, 0.4, 40), rng.uniform(-0.6, 0.6, 40),
                         rng.uniform(-0.8, 0.8, 40)])
    best = al.optimal(p, W, 0.2, 0.2)
    for w, f_o in zip(W, best.f, strict=True):
        _, f, d, _ = lib.allocate(params_struct(p), w, 0.2, 0.2)
        assert d == 0.2 and np.allclose(f_o, f, atol=1e-9)


def test_its_own_allocation_reaches_its_optimum_within_its_ranges(p):
    rng = np.random.default_rng(2)
    W = np.column_stack([rng.uniform(0, 14, 200), rng.uniform(-0.4, 0.4, 200), rng.uniform(-0.6, 0.6, 200),
                         rng.uniform(-0.8, 0.8, 200)])
    delta_max = model.limits(p)[2]
    best = al.optimal(p, W, -delta_max, delta_max)
    reached = al.levels_of(p, W, best.f, best.delta)
    assert np.all(best.low <= best.high)
    assert np.all(reached >= best.low - 1e-9) and np.all(reached <= best.high + 1e-9)
    assert np.all(np.abs(reached - best.best) <= 1e-9)


@settings(max_examples=40, deadline=None)
@given(half=st.floats(1e-6, 1e-3), excess=st.floats(0.1, 2.0),
       tau=st.tuples(st.floats(-0.05, 0.05), st.floats(0.45, 0.9), st.floats(-0.5, 0.5)))
def test_a_smooth_thrust_maximum_in_a_narrow_window_pins_the_angle_for_the_yaw(p, half, excess, tau):
    """A slew window centred on the thrust's gradient, as after a step at the outer circle's most thrust,
    and a thrust above the most: the thrust is most at that one angle (f3 = f_max), so the yaw is the
    yaw there.  The thrust is within TOL of its most over sqrt(TOL / curvature) ~ 3e-7 rad, many grid
    cells of a narrow window; the yaw range must hold the yaw at the maximum (it was the yaw's best over
    that interval, 2e-7 N m off: slow_servo.toml)."""
    A = model.allocation_matrix(p)
    most = float(np.arctan2(A[PITCH_B.at], A[PITCH_A.at] - A[PITCH_U.at]))
    f_max = model.limits(p)[1]
    w = np.array([3.0 * f_max + excess, *tau])
    lam, T, yaw, f = al.at_servo(p, w[None, :], np.array([[most]]))
    assume(lam[0, 0] == 1.0 and f[0, 0, 2] == f_max and np.all(f[0, 0, :2] < f_max))
    best = al.optimal(p, w, most - half, most + half)
    at_most = np.array([1.0, -abs(T[0, 0] - w[0]), -abs(yaw[0, 0] - w[3])])
    assert np.all(best.low[0] - 1e-12 <= at_most) and np.all(at_most <= best.high[0] + 1e-12), \
        (best.low, at_most, best.high)
