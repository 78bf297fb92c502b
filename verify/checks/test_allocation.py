"""tri_allocate is the priority-optimal allocation: against the brute-force oracle on 10,000 random
infeasible demands in double and 3,000 in float (verify/checks/allocation.py), also on issue 15's
degenerate geometry in float, and the check fails an allocation that is not optimal or flags less."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.layout import SATURATION
from tririse.verify.bindings.clib import FloatAllocate, Library
from tririse.verify.checks import allocation
from tririse.verify.oracle import model


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_tri_allocate_agrees_with_the_oracle_on_10000_infeasible_demands(lib, paper_vehicle):
    r = allocation.run(allocation.double_allocate(lib), paper_vehicle, n=10_000, seed=0)
    assert r.demands == 10_000 and r.ok, r
    assert r.pinned_yaw < 0.02 * r.demands  # the oracle's yaw range is loose only where a smooth optimum pins the angle


def test_in_float_it_agrees_with_the_double_optimum_to_float_rounding(generated_dir, paper_vehicle):
    r = allocation.run(FloatAllocate(generated_dir), paper_vehicle, n=3_000, seed=2, precision="float")
    assert r.ok, r


def test_in_float_the_flags_hold_on_the_degenerate_geometry_the_old_allocation_failed(generated_dir, paper_vehicle):
    """l = 5 um, alpha = 7e-6 rad: the old re-solve at a clamped servo angle moved the thrust by 0.096 N
    without TRI_SAT_THRUST in float.  Every unflagged level is now met to float's rounding."""
    degenerate = replace(paper_vehicle, l=5e-6, alpha=7e-6)
    r = allocation.run(FloatAllocate(generated_dir), degenerate, n=1_000, seed=3, precision="float")
    assert r.ok, r


class _Mutant:
    """tri_allocate with one change: thrusts 1e-7 low where the command is saturated, or one flag dropped."""

    def __init__(self, lib, kind):
        self.allocate, self.kind = allocation.double_allocate(lib), kind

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
    r = allocation.run(_Mutant(lib, kind), paper_vehicle, n=250, seed=1)
    assert not r.ok
    assert (sum(r.level_misses) if kind == "thrust" else r.flag_misses) > 0
