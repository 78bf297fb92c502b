"""Generated C against the numpy reference on random inputs.

Sampling (per function, N draws): roll and pitch uniform in +-80 deg, yaw in +-180 deg, rates
(eta_dot, Omega) in +-5 rad/s, thrusts in [0, 5] N, delta in +-45 deg, position in +-10 m,
velocity in +-5 m/s, tau_d in +-0.5 N m, and every parameter uniform within +-50 % of the
file's (alpha capped at 89 deg so that it stays a valid geometry).
Error metric per sample: max over outputs of |c - ref| / (1 + |ref|); the check passes when
the worst over all samples is <= TOLERANCE.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tririse.config import Vehicle
from tririse.derive.symbols import PARAMS, alpha

from . import reference as ref
from .clib import Library, params_struct

TOLERANCE = 1e-12
DEG = np.pi / 180.0
_ALPHA = PARAMS.index(alpha)


@dataclass(frozen=True)
class Result:
    function: str
    samples: int
    worst_error: float
    worst_index: int

    @property
    def ok(self) -> bool:
        return self.worst_error <= TOLERANCE


def _rel_err(c, r) -> float:
    c, r = np.ravel(c), np.ravel(r)
    return float(np.max(np.abs(c - r) / (1.0 + np.abs(r))))


class Sampler:
    def __init__(self, vehicle: Vehicle, seed: int):
        self.rng = np.random.default_rng(seed)
        self.center = np.array(vehicle.vector())

    def params(self):
        p = self.center * self.rng.uniform(0.5, 1.5, self.center.size)
        p[_ALPHA] = min(p[_ALPHA], 89 * DEG)
        return p

    def eta(self):
        return np.array([*self.rng.uniform(-80 * DEG, 80 * DEG, 2), self.rng.uniform(-np.pi, np.pi)])

    def rates(self):
        return self.rng.uniform(-5, 5, 3)

    def thrusts(self):
        return self.rng.uniform(0, 5, 3)

    def delta(self):
        return float(self.rng.uniform(-45 * DEG, 45 * DEG))

    def state(self):
        return np.concatenate([self.rng.uniform(-10, 10, 3), self.rng.uniform(-5, 5, 3),
                               self.eta(), self.rates()])

    def tau_d(self):
        return self.rng.uniform(-0.5, 0.5, 3)


def _cases(lib: Library, s: Sampler) -> dict[str, Callable[[], float]]:
    def one(c_fn, r_fn, *draws):
        def run():
            p = s.params()
            args = [d() for d in draws]
            return _rel_err(c_fn(params_struct(p), *args), r_fn(p, *args))
        return run

    def inverse():
        p = s.params()
        f, delta = s.thrusts(), s.delta()
        w = ref.wrench(p, f, delta)
        c_f, c_delta = lib.wrench_inverse(params_struct(p), w)
        r_f, r_delta = ref.wrench_inverse(p, w)
        return max(_rel_err(c_f, r_f), _rel_err(c_delta, r_delta))

    return {
        "tri_rotation": one(lib.rotation, lambda p, e: ref.rotation(e), s.eta),
        "tri_mass_matrix": one(lib.mass_matrix, ref.mass_matrix, s.eta),
        "tri_coriolis": one(lib.coriolis, ref.coriolis, s.eta, s.rates),
        "tri_wrench": one(lib.wrench, ref.wrench, s.thrusts, s.delta),
        "tri_wrench_inverse": inverse,
        "tri_dynamics": one(lib.dynamics, ref.dynamics, s.state, s.thrusts, s.delta, s.tau_d),
    }


def run(lib: Library, vehicle: Vehicle, n: int = 10_000, seed: int = 0,
        progress: Callable[[str, int, int], None] | None = None) -> list[Result]:
    """Worst error of every generated function over ``n`` random samples each."""
    results = []
    cases = _cases(lib, Sampler(vehicle, seed))
    for i, (name, case) in enumerate(cases.items()):
        errors = np.empty(n)
        for j in range(n):
            errors[j] = case()
        if progress:
            progress(name, i + 1, len(cases))
        worst = int(np.argmax(errors))
        results.append(Result(name, n, float(errors[worst]), worst))
    return results
