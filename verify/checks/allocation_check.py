"""tri_allocate against the brute-force priority-optimal allocation (verify/oracle/allocation.py), on
random demands that the exact inverse cannot meet.

Sampling (``demands``): vehicles in turn the file's, the file's with f_min = 0.1 f_max (the tail's
thrust set is then a sector of an annulus, not convex), and random ones (equivalence.Sampler,
+-50 % per parameter) with f_min up to 0.2 f_max; demands T in [0, 3.5 f_max], tau within
(0.4, 0.6, 0.8) f_max (l + l3) / 2 N m per axis, kept only if the exact
inverse leaves a limit; servo windows 35 % the full travel, 25 % a slew window of rate dt
(dt in [1, 5] ms) around a random last angle, 10 % one around the pitch lever's maximum (the controller's
after a step at the most pitch torque: then the lever is least at both edges alike, and with f_min > 0
the two points differ in thrust and yaw), 10 % one around the thrust's gradient (after a step at the
outer circle's most thrust: then the two edges' corners tie in thrust, and the yaw must choose), 20 % one
random angle (the servo-aware allocation's).

In float (``FloatAllocate``, TRI_SINGLE_PRECISION) the same checks run at FLOAT_TOLERANCE: the
command is computed from float inputs, so it matches the double optimum to float's rounding.

What is checked, per demand (``Result``):
- the command is within every limit, exactly: f in [f_min, f_max], delta in the window;
- tri_allocate accepts it (status 0): a refusal of a finite demand is counted (``Result.refused``, with
  the demands), not raised;
- each level of the priority (the roll-pitch torque lambda |(tau_phi, tau_theta)| it keeps,
  -|T - T_d|, -|yaw - yaw_d|) within TOLERANCE times the scale of the range the oracle allows: its optimum
  where the earlier levels leave a plateau of servo angles, the level's range over the angles they pin
  it to otherwise;
- the flags: TRI_SAT_ROLL_PITCH, _THRUST, _YAW set exactly when the level is given up by more
  than TOLERANCE times the scale, and clear when it is met to MET times it; TRI_SAT_MOTOR exactly when a
  thrust is at f_min or f_max, TRI_SAT_SERVO exactly when delta is at an end of the window.

The scale (``scale``) is max(|w|_inf, f_max, f_max (l + l3)) [N, N m]: the command's thrusts are
computed to a few eps of the forces in play, which are up to f_max whatever the demand, and every level
is a sum of them (times a lever up to l + l3), so its rounding is relative to that, not to 1 N: a
vehicle of f_max = 1e-8 N (whose levels are all < 1e-12) and one of 1e14 N are judged alike.  The demand
enters for demands beyond the vehicle's reach (T up to 3.5 f_max).  A level cannot be checked more
finely than the oracle resolves it, TOL relative to each level's scale (verify/oracle/allocation.py tolerances):
the levels' allowance is at least that (the flags', computed from the command alone, is not).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tririse.airframes.tricopter.allocation_entries import PITCH_A, PITCH_B, PITCH_U
from tririse.airframes.tricopter.tables import PARAM_FIELDS, SATURATION, params_valid
from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.core.layout import layout_slices
from tririse.toolchain.library import Library, params_struct
from tririse.verify.oracle import allocation as oracle
from tririse.verify.oracle import model

from .equivalence import Sampler

#: Agreement per level with the oracle, times the scale (``scale``), per precision.
TOLERANCE = {"double": 1e-9, "float": 2e-4}
#: Below this (times the scale) a level counts as met for the flag check; between it and TOLERANCE
#: a flag may go either way (the allocation's own rounding allowance is 64 eps f_max).
MET = 1e-12
_AT = layout_slices(PARAM_FIELDS)
_LEVEL_BITS = ("SAT_ROLL_PITCH", "SAT_THRUST", "SAT_YAW")


@dataclass(frozen=True)
class Result:
    demands: int
    refused: tuple  # the demands (w, lo, hi) that tri_allocate refused (a nonzero status): none is valid
    infeasible: int  # commands outside a limit
    level_misses: tuple[int, int, int]  # per level, demands outside the oracle's range
    flag_misses: int  # demands with a flag that does not say what was given up or which limit holds
    worst: tuple[float, float, float]  # per level, the largest distance outside the range (scaled)
    pinned_yaw: int  # demands where the earlier levels pin the angle and the yaw's range is wider than TOLERANCE

    @property
    def ok(self) -> bool:
        return not (self.refused or self.infeasible or any(self.level_misses) or self.flag_misses)


def scale(p, W) -> np.ndarray:
    """The size (N,) a level's error is measured against [N, N m]: max(|w|_inf, f_max, f_max (l + l3))."""
    f_max = model.limits(p)[1]
    l, l3 = model.unpack(p)[3:5]
    return np.maximum(np.max(np.abs(np.atleast_2d(W)), axis=1), f_max * max(1.0, l + l3))


def _vehicle(kind: int, base: np.ndarray, sampler: Sampler, rng) -> np.ndarray:
    """The file's vehicle with f_min = 0 (kind 0) or 0.1 f_max (1), or a random one with f_min up to
    0.2 f_max (2); an f_min that tri_controller_init refuses (the rule on f_min: a tiny l sin(alpha)
    allows only a tiny f_min) is divided by 10 until it is accepted."""
    while True:
        p = base.copy() if kind < 2 else sampler.params()
        f_max = p[_AT["f_max"]][0]
        fraction = 0.0 if kind == 0 else (0.1 if kind == 1 else rng.uniform(0.0, 0.2))
        while fraction > 1e-12:
            p[_AT["f_min"]] = fraction * f_max
            if params_valid(p):
                return p
            fraction /= 10.0
        p[_AT["f_min"]] = 0.0
        if params_valid(p):
            return p


def demands(vehicle: Vehicle, n: int, seed: int):
    """n infeasible demands: a list of (p, w, lo, hi), in batches of one vehicle."""
    rng = np.random.default_rng(seed)
    sampler = Sampler(vehicle, seed)
    base = np.array(vehicle.vector())
    out, batch = [], 250
    while len(out) < n:
        kind = (len(out) // batch) % 3
        p = _vehicle(kind, base, sampler, rng)
        f_min, f_max, delta_max, rate = model.limits(p)
        l, l3 = model.unpack(p)[3:5]
        size = f_max * (l + l3) / 2.0  # a torque the motors can give
        A = model.allocation_matrix(p)
        most_pitch = float(np.arctan2(A[PITCH_B.at], A[PITCH_A.at]))  # the servo angle of the pitch lever's maximum
        # of the thrust's gradient at fixed pitch
        most_thrust = float(np.arctan2(A[PITCH_B.at], A[PITCH_A.at] - A[PITCH_U.at]))
        target = min(n, len(out) + batch)
        while len(out) < target:
            w = np.array([rng.uniform(0, 3.5 * f_max), *(rng.uniform(-1, 1, 3) * [0.4, 0.6, 0.8] * size)])
            kind_of_window = rng.uniform()
            if kind_of_window < 0.35:
                lo, hi = -delta_max, delta_max
            elif kind_of_window < 0.8:
                # the controller's last angle is within the travel (a lever's peak beyond it, at its end)
                last = float(np.clip(rng.uniform(-delta_max, delta_max) if kind_of_window < 0.6 else
                                     most_pitch if kind_of_window < 0.7 else most_thrust, -delta_max, delta_max))
                slew = rate * rng.uniform(1e-3, 5e-3)
                lo, hi = max(-delta_max, last - slew), min(delta_max, last + slew)
            else:  # the servo-aware allocation's: the servo's estimated angle held
                lo = hi = rng.uniform(-delta_max, delta_max)
            f, d = model.wrench_inverse(p, w)
            if lo <= d <= hi and np.all((f >= f_min) & (f <= f_max)) and f[2] * np.cos(d) > 0:
                continue
            out.append((p, w, lo, hi))
    return out


def double_allocate(lib: Library):
    """tri_allocate of a double Library on a flat parameter vector."""
    return lambda p, w, lo, hi: lib.allocate(params_struct(p), w, lo, hi)


def judge(allocate, p, W, lo, hi, precision: str = "double") -> Result:
    """``allocate`` (double_allocate, or toolchain.library.FloatAllocate) on the demands W (N, 4) of one vehicle p, with
    windows [lo, hi] (N,), against the oracle."""
    tolerance = TOLERANCE[precision]
    W = np.atleast_2d(np.asarray(W, float))
    lo, hi = np.atleast_1d(np.asarray(lo, float)), np.atleast_1d(np.asarray(hi, float))
    f_min, f_max, delta_max, _ = model.limits(p)
    # the limits as the C has them: in float, the parameters and the window rounded
    limit = np.float32 if precision == "float" else np.float64
    f_lim = (float(limit(f_min)), float(limit(f_max)))
    window = (np.maximum(limit(lo), -limit(delta_max)).astype(float),
              np.minimum(limit(hi), limit(delta_max)).astype(float))
    got = [allocate(p, w, a, b) for w, a, b in zip(W, lo, hi, strict=True)]
    accepted = np.array([g[0] == 0 for g in got], bool)
    refused = tuple((tuple(float(x) for x in W[i]), float(lo[i]), float(hi[i])) for i in np.flatnonzero(~accepted))
    if not np.any(accepted):
        return Result(len(W), refused, 0, (0, 0, 0), 0, (0.0, 0.0, 0.0), 0)
    got = [g for g, a in zip(got, accepted, strict=True) if a]
    W, lo, hi = W[accepted], lo[accepted], hi[accepted]
    window = (window[0][accepted], window[1][accepted])
    best = oracle.optimal(p, W, lo, hi)
    F, D = np.array([g[1] for g in got]), np.array([g[2] for g in got])
    flags = np.array([g[3] for g in got])
    infeasible = int(np.count_nonzero(~(np.all((F >= f_lim[0]) & (F <= f_lim[1]), axis=1)
                                        & (D >= window[0]) & (D <= window[1]))))
    # lambda as the roll-pitch torque it keeps [N m], so that every level is in N or N m
    rho = np.hypot(W[:, 1], W[:, 2])[:, None] * np.array([1.0, 0.0, 0.0]) + np.array([0.0, 1.0, 1.0])
    levels, low, high = oracle.levels_of(p, W, F, D) * rho, best.low * rho, best.high * rho
    size = scale(p, W)[:, None]
    allowance = np.maximum(size * tolerance, oracle.tolerances(p) * rho)
    out = np.maximum((low - levels) / allowance, (levels - high) / allowance)
    # the flags: a level given up by more than TOLERANCE is flagged, one met to MET is not
    gap = np.array([1.0, 0.0, 0.0]) * rho - levels  # >= 0: how far each level is from its demand
    flag_misses = 0
    for k, bit in enumerate(_LEVEL_BITS):
        on = (flags & SATURATION[bit]) != 0
        flag_misses += int(np.count_nonzero((gap[:, k] > tolerance * size[:, 0]) & ~on))
        flag_misses += int(np.count_nonzero((gap[:, k] <= MET * size[:, 0]) & on))
    at_limit = np.any((F == f_lim[0]) | (F == f_lim[1]), axis=1)
    flag_misses += int(np.count_nonzero(at_limit != ((flags & SATURATION["SAT_MOTOR"]) != 0)))
    at_edge = (D == window[0]) | (D == window[1])
    flag_misses += int(np.count_nonzero(at_edge != ((flags & SATURATION["SAT_SERVO"]) != 0)))
    return Result(len(accepted), refused, infeasible, tuple(int(m) for m in np.count_nonzero(out > 1.0, axis=0)),
                  flag_misses, tuple(float(w) for w in np.max(out, axis=0) * tolerance),
                  int(np.count_nonzero(high[:, 2] - low[:, 2] > allowance[:, 2])))


def run(allocate, vehicle: Vehicle, n: int = 10_000, seed: int = 0, precision: str = "double",
        progress=None) -> Result:
    """``allocate`` (double_allocate, or toolchain.library.FloatAllocate) on n infeasible demands against the oracle."""
    cases = demands(vehicle, n, seed)
    groups: dict[int, list] = {}
    for case in cases:
        groups.setdefault(id(case[0]), []).append(case)
    results, done = [], 0
    for group in groups.values():
        results.append(judge(allocate, group[0][0], [c[1] for c in group], [c[2] for c in group],
                             [c[3] for c in group], precision))
        done += len(group)
        if progress:
            progress(done, len(cases))
    return Result(len(cases), tuple(d for r in results for d in r.refused), sum(r.infeasible for r in results),
                  tuple(int(sum(r.level_misses[k] for r in results)) for k in range(3)),
                  sum(r.flag_misses for r in results),
                  tuple(float(max([0.0] + [r.worst[k] for r in results])) for k in range(3)),
                  sum(r.pinned_yaw for r in results))
