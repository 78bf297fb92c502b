"""tri_allocate is the priority-optimal allocation: against the brute-force oracle on 10,000 random
infeasible demands (verify/checks/allocation.py), and the check fails an allocation that is not."""
import numpy as np
import pytest

from tririse.core.layout import SATURATION
from tririse.verify.bindings.clib import Library
from tririse.verify.checks import allocation


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_tri_allocate_agrees_with_the_oracle_on_10000_infeasible_demands(lib, paper_vehicle):
    r = allocation.run(lib, paper_vehicle, n=10_000, seed=0)
    assert r.demands == 10_000 and r.ok, r
    assert r.pinned_yaw < 0.02 * r.demands  # the oracle's yaw range is loose only where a smooth optimum pins the angle


class _Mutant:
    """tri_allocate with one change: thrusts 1e-7 low where the command is saturated, or one flag dropped."""

    def __init__(self, lib, kind):
        self.lib, self.kind = lib, kind

    def allocate(self, p, w, lo, hi):
        status, f, d, flags = self.lib.allocate(p, w, lo, hi)
        if self.kind == "thrust" and flags:
            f = np.where((f > p.f_min) & (f < p.f_max), f * (1 - 1e-7), f)
        if self.kind == "flag":
            flags &= ~SATURATION["SAT_YAW"]
        return status, f, d, flags


@pytest.mark.parametrize("kind", ["thrust", "flag"])
def test_the_check_fails_an_allocation_that_gives_up_more_or_flags_less(lib, paper_vehicle, kind):
    r = allocation.run(_Mutant(lib, kind), paper_vehicle, n=250, seed=1)
    assert not r.ok
    assert (sum(r.level_misses) if kind == "thrust" else r.flag_misses) > 0
