"""tri_allocate is the priority-optimal allocation: against the brute-force oracle on 10,000 random
infeasible demands in double and 3,000 in float (verify/checks/allocation_check.py), also on issue 15's
degenerate geometry in float, and the check fails an allocation that is not optimal or flags less; where
the earlier levels leave two points (equal levers, equal thrusts), the later level chooses, in the C and
in the numpy twin."""
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, assume, given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.allocation_entries import PITCH_A, PITCH_B, PITCH_U
from tririse.airframes.tricopter.tables import PARAM_FIELDS, SATURATION, params_valid
from tririse.core.layout import layout_slices
from tririse.toolchain.library import FloatAllocate, Library
from tririse.verify.checks import allocation_check
from tririse.verify.oracle import model, saturation


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_tri_allocate_agrees_with_the_oracle_on_10000_infeasible_demands(lib, paper_vehicle):
    r = allocation_check.run(allocation_check.double_allocate(lib), paper_vehicle, n=10_000, seed=0)
    assert r.demands == 10_000 and r.ok, r
    assert r.pinned_yaw < 0.02 * r.demands  # the oracle's yaw range is loose only where a smooth optimum pins the angle


def test_in_float_it_agrees_with_the_double_optimum_to_float_rounding(generated_dir, paper_vehicle):
    r = allocation_check.run(FloatAllocate(generated_dir), paper_vehicle, n=3_000, seed=2, precision="float")
    assert r.ok, r


def test_in_float_the_flags_hold_on_the_degenerate_geometry_the_old_allocation_failed(generated_dir, paper_vehicle):
    """l = 5 um, alpha = 7e-6 rad: the old re-solve at a clamped servo angle moved the thrust by 0.096 N
    without TRI_SAT_THRUST in float.  Every unflagged level is now met to float's rounding."""
    degenerate = replace(paper_vehicle, l=5e-6, alpha=7e-6)
    r = allocation_check.run(FloatAllocate(generated_dir), degenerate, n=1_000, seed=3, precision="float")
    assert r.ok, r


class _Mutant:
    """tri_allocate with one change: thrusts 1e-7 low where the command is saturated, or one flag dropped."""

    def __init__(self, lib, kind):
        self.allocate, self.kind = allocation_check.double_allocate(lib), kind

    def __call__(self, p, w, lo, hi):
        status, f, d, flags = self.allocate(p, w, lo, hi)
        f_min, f_max = model.limits(p)[:2]
        if self.kind == "thrust" and flags:
            f = np.where((f > f_min) & (f < f_max), f * (1 - 1e-7), f)
        if self.kind == "flag":
            flags &= ~SATURATION["SAT_YAW"]
        return status, f, d, flags


@pytest.mark.parametrize("kind", ["thrust", "flag"])
def test_the_check_fails_an_allocation_that_gives_up_more_or_flags_less(lib, paper_vehicle, kind):
    r = allocation_check.run(_Mutant(lib, kind), paper_vehicle, n=250, seed=1)
    assert not r.ok
    assert (sum(r.level_misses) if kind == "thrust" else r.flag_misses) > 0


_AT = {name: sl.start for name, sl in layout_slices(PARAM_FIELDS).items()}


def _vehicle(paper_vehicle, f_min, f_max, delta_max):
    """The paper's vehicle with f_max scaled by ``f_max``, f_min the fraction ``f_min`` of it and delta_max [deg]."""
    p = np.array(paper_vehicle.vector())
    p[_AT["f_max"]] *= f_max
    p[_AT["f_min"]] = f_min * p[_AT["f_max"]]
    p[_AT["delta_max"]] = np.radians(delta_max)
    assume(params_valid(p))
    return p


def _demand(p, demand):
    """A wrench (T, tau) from fractions of the most thrust and of the torques its lever arms give."""
    l, l3 = model.unpack(p)[3:5]
    f_top = p[_AT["f_max"]]
    return np.array(demand) * [f_top, 0.4 * f_top * (l + l3) / 2, 0.6 * f_top * (l + l3) / 2,
                               0.8 * f_top * (l + l3) / 2]


@settings(max_examples=60, deadline=None, derandomize=True, phases=[Phase.generate],
          suppress_health_check=[HealthCheck.filter_too_much])
@given(f_min=st.floats(0.02, 0.5), f_max=st.floats(0.5, 3.0), delta_max=st.floats(10.0, 60.0),
       slew=st.floats(1e-3, 0.2), demand=st.tuples(st.floats(0.0, 3.5), st.floats(-0.3, 0.3), st.floats(-1.0, -0.5),
                                                   st.floats(-0.8, 0.8)))
def test_at_the_least_pitch_torque_thrust_then_yaw_choose_between_edges_of_equal_lever(
        lib, paper_vehicle, f_min, f_max, delta_max, slew, demand):
    """A window centred on the pitch lever's maximum (the slew window after a step at the most pitch torque)
    has the least lever at both edges; with f_min > 0 the two tail thrusts differ in thrust and yaw, and the
    optimum is the one nearer the demanded thrust.  The old tri_saturate took the edge rounding made
    smaller: 3.9e-3 N of thrust and 1.0e-2 N m of yaw off the brute-force optimum."""
    p = _vehicle(paper_vehicle, f_min, f_max, delta_max)
    A = model.allocation_matrix(p)
    most_pitch = float(np.arctan2(A[PITCH_B.at], A[PITCH_A.at]))
    lo, hi = max(-p[_AT["delta_max"]], most_pitch - slew), min(p[_AT["delta_max"]], most_pitch + slew)
    w = _demand(p, demand)
    r = allocation_check.judge(allocation_check.double_allocate(lib), p, [w], [lo], [hi])
    assert r.ok, r


def _twin(p, w, lo, hi):
    """The numpy twin's saturating allocation (verify/oracle/saturation.py::saturate), as tri_allocate returns."""
    f, d, _, _, flags, _ = saturation.saturate(p, w[0], w[1:], model.allocation_solve(p, w), (lo, hi))
    return 0, f, d, flags


@settings(max_examples=40, deadline=None, derandomize=True, phases=[Phase.generate],
          suppress_health_check=[HealthCheck.filter_too_much])
@given(f_min=st.floats(0.05, 0.5), f_max=st.floats(0.5, 3.0), delta_max=st.floats(10.0, 60.0),
       slew=st.floats(1e-3, 0.2), demand=st.tuples(st.floats(0.0, 0.5), st.floats(-0.3, 0.3), st.floats(-0.5, 0.5),
                                                   st.floats(-0.8, 0.8)))
def test_where_two_corners_tie_in_thrust_the_yaw_chooses(lib, paper_vehicle, f_min, f_max, delta_max, slew, demand):
    """A window centred on the thrust's gradient (the slew window after a step at the outer circle's most
    thrust) is symmetric about it: with f_min > 0 the inner circle's corners at its two edges have the same
    thrust, the least in it, and differ in yaw.  Below that thrust the optimum is the corner of the nearer
    yaw; the C and the numpy twin both took the first of the two in their own order (0.032 N m of yaw off
    the brute-force optimum in the twin, for seed 11's sample 842 of the step's equivalence test)."""
    p = _vehicle(paper_vehicle, f_min, f_max, delta_max)
    A = model.allocation_matrix(p)
    most_thrust = float(np.arctan2(A[PITCH_B.at], A[PITCH_A.at] - A[PITCH_U.at]))
    assume(abs(most_thrust) + slew <= p[_AT["delta_max"]])  # the window whole, so symmetric
    w = _demand(p, demand)
    lo, hi = most_thrust - slew, most_thrust + slew
    for allocate in (allocation_check.double_allocate(lib), _twin):
        r = allocation_check.judge(allocate, p, [w], [lo], [hi])
        assert r.ok, (allocate, r)


@settings(max_examples=8, deadline=None, derandomize=True, phases=[Phase.generate])
@given(delta_max=st.floats(1.0, 6.0), k=st.floats(0.01, 0.03))
def test_every_sampled_window_is_a_servo_window_also_where_the_lever_peaks_beyond_the_travel(
        paper_vehicle, delta_max, k):
    """The windows around the pitch lever's maximum, -atan(k / l3) (-3.7 deg for the paper's vehicle), and
    around the thrust's gradient stand for the controller's slew window after a step there, whose last
    angle is within the travel.  With delta_max 5 deg (fmin09.toml) those angles lie beyond it, and the
    window max(-delta_max, last - slew) .. min(delta_max, last + slew) came out empty (lo > hi), which
    tri_allocate rightly refuses (TRI_ERR_ARG): 17 of verify's 2000 demands."""
    vehicle = replace(paper_vehicle, delta_max=np.radians(delta_max), k=k)
    assume(params_valid(np.array(vehicle.vector())))
    for p, _, lo, hi in allocation_check.demands(vehicle, n=750, seed=0):
        assert -p[_AT["delta_max"]] <= lo <= hi <= p[_AT["delta_max"]], (lo, hi, p)
