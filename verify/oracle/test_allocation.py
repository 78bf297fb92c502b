"""The brute-force priority-optimal allocation: feasible, never behind tri_allocate at any level of
the priority, exact where the exact inverse fits, and it finds what the issue's example shows."""
import math

import numpy as np
import pytest

from tririse.verify.bindings.clib import Library, params_struct
from tririse.verify.oracle import allocation as al
from tririse.verify.oracle import model


@pytest.fixture(scope="module")
def p(paper_vehicle):
    return np.array(paper_vehicle.vector())


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def _infeasible(p, rng, n):
    """n demands whose exact inverse leaves the motor box or the servo's travel."""
    f_min, f_max, delta_max, _ = model.limits(p)
    out = []
    while len(out) < n:
        w = np.array([rng.uniform(0, 14), rng.uniform(-0.4, 0.4), rng.uniform(-0.6, 0.6), rng.uniform(-0.8, 0.8)])
        f, d = model.wrench_inverse(p, w)
        if not (abs(d) <= delta_max and np.all((f >= f_min) & (f <= f_max))):
            out.append(w)
    return out


def test_it_keeps_thrust_that_the_clamped_servo_angle_gives_up(p, lib):
    """The issue's demand: clamping the servo to 30 deg loses 1.06 N of thrust; 23.2 deg meets T,
    tau_phi and tau_theta exactly and gives up only yaw."""
    w = np.array([9.5725, 0.0, 0.4802, 0.6972])
    delta_max = model.limits(p)[2]
    best = al.optimal(p, w, -delta_max, delta_max)
    assert best.lam == 1.0 and best.T == pytest.approx(w[0], abs=1e-9)
    assert math.degrees(best.delta) == pytest.approx(23.2187, abs=1e-3) and np.allclose(best.f, [2.948, 2.948, 4.0], atol=1e-3)
    assert np.allclose(al.achieved(p, best.f, best.delta)[:3], w[:3], atol=1e-9)
    _, f, d, _ = lib.allocate(params_struct(p), w, -delta_max, delta_max)
    assert al.achieved(p, f, d)[0] < w[0] - 1.0


def test_it_is_feasible_and_never_behind_tri_allocate(p, lib):
    """On 150 random infeasible demands: within every limit, and at each level of the priority at
    least as good as tri_allocate (to 1e-9), given the levels before are equal."""
    f_min, f_max, delta_max, _ = model.limits(p)
    ahead = 0
    for w in _infeasible(p, np.random.default_rng(3), 150):
        best = al.optimal(p, w, -delta_max, delta_max)
        assert np.all(best.f >= f_min - 1e-12) and np.all(best.f <= f_max + 1e-12) and abs(best.delta) <= delta_max
        T, tau_phi, tau_theta, yaw = al.achieved(p, best.f, best.delta)
        rho = np.hypot(w[1], w[2])
        assert np.allclose([tau_phi, tau_theta], best.lam * w[1:3], atol=1e-9 * max(1.0, rho))
        _, f, d, _ = lib.allocate(params_struct(p), w, -delta_max, delta_max)
        Tc, phi_c, theta_c, yaw_c = al.achieved(p, f, d)
        lam_c = (phi_c * w[1] + theta_c * w[2]) / rho**2 if rho > 0 else 1.0
        assert best.lam >= lam_c - 1e-9
        if abs(best.lam - lam_c) <= 1e-9:
            assert abs(T - w[0]) <= abs(Tc - w[0]) + 1e-9
            ahead += abs(T - w[0]) < abs(Tc - w[0]) - 1e-6
    assert ahead > 10  # the clamped servo angle is often not the best one


def test_a_demand_that_fits_is_allocated_exactly(p):
    w = model.wrench(p, np.array([1.8, 1.5, 1.7]), 0.1)
    best = al.optimal(p, w, -0.5, 0.5)
    assert best.lam == 1.0 and best.delta == pytest.approx(0.1, abs=1e-12) and np.allclose(best.f, [1.8, 1.5, 1.7])


def test_at_one_servo_angle_it_is_the_fixed_servo_allocation_of_tri_allocate(p, lib):
    """A window of one angle leaves no choice: the oracle and tri_allocate's re-solve at that angle agree."""
    for w in _infeasible(p, np.random.default_rng(5), 40):
        d = 0.2
        best = al.optimal(p, w, d, d)
        _, f, dc, _ = lib.allocate(params_struct(p), w, d, d)
        assert dc == d and np.allclose(best.f, f, atol=1e-9)
