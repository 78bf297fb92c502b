"""The checks judge a vehicle at the ends of the parameter ranges by its own scales: tri_coriolis by the
size of the terms it sums, tri_allocate by f_max and f_max (l + l3); they still fail a planted error
there, and a refused demand is a counted failure, not an exception."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.toolchain.library import Library
from tririse.verify.checks import allocation_check, equivalence
from tririse.verify.oracle import model

DEG = np.pi / 180.0


@pytest.fixture(scope="module")
def lib(generated_dir):
    # the parameters are a run-time argument of the C, so the paper's generation serves every vehicle
    return Library(generated_dir)


@pytest.fixture(scope="module")
def extremes(paper_vehicle):
    """The outsider's vehicles: 1e12 kg with f_max 1e14 N, 1e-9 kg with f_max 1e-8 N, alpha = 1e-6 deg."""
    return {
        "huge": replace(paper_vehicle, m=1e12, J=(1e12, 1e12, 1e12), l=10.0, l3=15.0, f_min=0.0, f_max=1e14),
        "tiny": replace(paper_vehicle, m=1e-9, J=(1e-15, 1e-15, 1e-15), l=1e-5, l3=1e-5, k=1e-7, f_min=0.0,
                        f_max=1e-8),
        "alpha_tiny": replace(paper_vehicle, alpha=1e-6 * DEG, f_min=0.0),
    }


def test_coriolis_of_a_heavy_vehicle_is_judged_by_the_terms_it_sums(lib, extremes, mutated_generated):
    # J = 1e12: entries of C cancel to 1e-8 of their terms, so |c - ref| / (1 + |ref|) is 1e-8 in both
    # implementations alike; against the terms' magnitudes it is rounding
    s = equivalence.Sampler(extremes["huge"], 0)
    errors = [equivalence.coriolis_error(lib, s.params(), s.eta(), s.rates()) for _ in range(500)]
    raw, scaled = max(e[0] for e in errors), max(e[1] for e in errors)
    assert raw > 1e-12 and scaled < 1e-14, (raw, scaled)
    results = {r.function: r for r in equivalence.run(lib, extremes["huge"], n=300, seed=0)}
    assert all(r.ok for r in results.values()), results
    # ... while a relative error of 1e-7 in one coefficient still fails, heavy or not
    broken = Library(mutated_generated("tri_coriolis", r"a5 = p->J\[1\](;)", "*TRI_C(1.0000001);"))
    for vehicle in (extremes["huge"], extremes["tiny"]):
        results = {r.function: r for r in equivalence.run(broken, vehicle, n=50)}
        assert not results["tri_coriolis"].ok and results["tri_mass_matrix"].ok, vehicle


@pytest.mark.parametrize("name, seed", [("tiny", 0), ("alpha_tiny", 1), ("alpha_tiny", 2)])
def test_the_allocation_of_an_extreme_vehicle_passes(lib, extremes, name, seed):
    """tiny: every flag was wrong (gaps of 1e-15 N against a 'met' of 1e-12 N); alpha_tiny: levels 1.1e-9 ..
    1.9e-9 N m off, under 1e-9 of f_max (l + l3), where a rounding-level tie of the pitch levers chose the edge."""
    r = allocation_check.run(allocation_check.double_allocate(lib), extremes[name], n=250, seed=seed)
    assert r.ok, r


class _Planted:
    """tri_allocate with thrusts 1e-7 low where unsaturated, or TRI_SAT_THRUST dropped, or every demand refused."""

    def __init__(self, lib, kind):
        self.allocate, self.kind = allocation_check.double_allocate(lib), kind

    def __call__(self, p, w, lo, hi):
        status, f, d, flags = self.allocate(p, w, lo, hi)
        f_min, f_max = model.limits(p)[:2]
        if self.kind == "thrust":
            f = np.where((f > f_min) & (f < f_max), f * (1 - 1e-7), f)
        if self.kind == "flag":
            flags &= ~allocation_check.SATURATION["SAT_THRUST"]
        return (1 if self.kind == "refuse" else status), f, d, flags


@pytest.mark.parametrize("name, kind", [("alpha_tiny", "thrust"), ("tiny", "thrust"), ("tiny", "flag"),
                                        ("alpha_tiny", "flag")])
def test_the_scaled_check_still_fails_a_planted_error(lib, extremes, name, kind):
    # thrusts 1e-7 low on the tiny vehicle are 1e-15 N: seen only since the oracle's TOL is per level (times f_max)
    r = allocation_check.run(_Planted(lib, kind), extremes[name], n=250, seed=1)
    assert not r.ok
    assert (sum(r.level_misses) if kind == "thrust" else r.flag_misses) > 0, r


def test_a_refused_demand_is_a_counted_failure_with_the_demand(lib, paper_vehicle):
    cases = allocation_check.demands(paper_vehicle, 5, 0)
    p = cases[0][0]
    W, lo, hi = [c[1] for c in cases], [c[2] for c in cases], [c[3] for c in cases]
    r = allocation_check.judge(_Planted(lib, "refuse"), p, W, lo, hi)
    assert not r.ok and len(r.refused) == 5 and r.refused[0] == (tuple(W[0]), lo[0], hi[0])
