"""The priority-optimal allocation, by brute force over the servo angle: the reference that
tri_controller_step's saturating allocation is checked against (issue 15).  Vectorised over
demands, and independent of derive/ and the generated C.

The priority is the one documented in docs/conventions.md: roll and pitch torque first, scaled
together by the largest factor lambda in [0, 1] that fits; then the collective thrust, as close to
the demand as the first level allows; then the yaw torque, as close as the first two allow.  The
variables are (f1, f2, f3, delta) with each f_i in [f_min, f_max] and delta in the servo's window
[lo, hi] (its travel cut by the slew from the last command).

At a fixed delta the problem is linear in f: with F = B(delta)^-1 for the rows (T, tau_phi,
tau_theta) of the wrench, f = t F e1 + lambda F (0, tau_phi, tau_theta), and each level is a 1-D
interval computation (``at_servo``; the yaw then follows).  Over delta it is not.  ``optimal``
evaluates the levels on a grid of the window and, level by level, refines the best cell by
golden-section search among the angles where the earlier levels keep their optimum (to TOL).

What a level's value can be checked to.  Where the earlier levels hold on a plateau of angles wider
than a grid cell, the level's optimum is a maximum over that plateau and is found to ~1e-12.  Where
they pin the angle (a unique optimum), the level's value is whatever it is at that angle, and the
angle is known only to the interval on which the earlier levels are within TOL of their optimum:
about 1e-12 / slope at a kink, but sqrt(TOL / curvature) ~ 1e-6 rad at a smooth maximum, which no
method that only evaluates the levels can narrow.  ``Optimum.low`` / ``high`` give, per level, the
range a correct allocation's value must lie in: [best, best] on a plateau, the level's range over
that interval once the angle is pinned.  A level pins the angle where at most one grid point keeps it,
or where those that do form one run, most of them TOL / 16 or more below it: a smooth maximum (or a
gentle slope), whose interval spans many cells of a narrow window (a slow servo's slew window); on a
plateau they are at it to rounding.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import model

#: Golden-section steps: the bracket shrinks by 0.618^70 ~ 2e-15 of two grid cells.
REFINE_STEPS = 70
#: Bisection steps for the ends of the interval an optimum pins the angle to.
EDGE_STEPS = 60
#: How far below its optimum an earlier level may be where a later one is optimised, relative to the
#: level's scale (``tolerances``).
TOL = 1e-12
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class Optimum:
    """The priority-optimal allocation of N demands: per demand the levels' optimum ``best`` (N, 3)
    = (lambda, -|T - T_d|, -|yaw - yaw_d|), the range [low, high] (N, 3) a correct allocation's
    levels must lie in, the angle delta (N,) [rad] and thrusts f (N, 3) [N] that reach ``best``,
    and whether the exact inverse fits (``exact``)."""

    best: np.ndarray
    low: np.ndarray
    high: np.ndarray
    delta: np.ndarray
    f: np.ndarray
    exact: np.ndarray


def at_servo(p, W, D) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The priority-optimal allocation at fixed servo angles: demands W (N, 4), angles D (N, n) ->
    lambda, T, yaw (N, n) and f (N, n, 3); lambda is nan where even lambda = 0 does not fit."""
    f_min, f_max = model.limits(p)[:2]
    A = model.allocation_matrix(p)
    W = np.asarray(W, float)
    D = np.asarray(D, float)
    B = np.empty(D.shape + (4, 3))
    B[..., 0], B[..., 1] = A[:, 0], A[:, 1]
    B[..., 2] = np.cos(D)[..., None] * A[:, 2] + np.sin(D)[..., None] * A[:, 3]
    F = np.linalg.inv(B[..., 0:3, :])  # f = F (T, tau_phi, tau_theta)
    direction = F[..., 0]
    rp = F[..., 1] * W[:, None, 1:2] + F[..., 2] * W[:, None, 2:3]
    # f_i = t d_i + lambda r_i in [f_min, f_max]: for each i an interval of t, affine in lambda;
    # lambda fits when max_i lo_i <= min_j hi_j
    positive = direction > 0
    lo_c = np.where(positive, f_min, f_max) / direction
    hi_c = np.where(positive, f_max, f_min) / direction
    slope = rp / direction
    lam = np.ones(D.shape)
    feasible = np.ones(D.shape, bool)
    for i in range(3):
        for j in range(3):
            a, b = slope[..., j] - slope[..., i], hi_c[..., j] - lo_c[..., i]
            feasible &= b >= -1e-15 * (abs(hi_c[..., j]) + abs(lo_c[..., i]))
            lam = np.where(a > 0, np.minimum(lam, b / np.where(a > 0, a, 1.0)), lam)
    lam = np.where(feasible, np.clip(lam, 0.0, 1.0), np.nan)
    t_lo = np.max(lo_c - lam[..., None] * slope, axis=-1)
    t_hi = np.min(hi_c - lam[..., None] * slope, axis=-1)
    t = np.clip(W[:, None, 0], t_lo, np.maximum(t_lo, t_hi))
    f = np.clip(direction * t[..., None] + lam[..., None] * rp, f_min, f_max)
    yaw = np.einsum("...k,...k->...", B[..., 3, :], f)
    return lam, t, yaw, f


def _levels(p, W, D) -> np.ndarray:
    """The three levels' values (N, n, 3) at angles D (N, n): lambda (-inf where nothing fits),
    -|T - T_d|, -|yaw - yaw_d|."""
    lam, T, yaw, _ = at_servo(p, W, D)
    return np.stack([np.where(np.isnan(lam), -np.inf, lam), -np.abs(T - W[:, None, 0]),
                     -np.abs(yaw - W[:, None, 3])], axis=-1)


def tolerances(p) -> np.ndarray:
    """TOL per level (3,): times 1 for lambda, f_max [N] for the thrust and f_max (l + l3) [N m] for the yaw,
    the sizes the levels' rounding is relative to, so that a vehicle of 1e-8 N and one of 1e14 N are resolved
    alike (an absolute 1e-12 lumps every angle together in the one and splits angles that tie to rounding in
    the other: the C's yaw was better than this oracle's optimum for a 1e14 N vehicle)."""
    f_max = model.limits(p)[1]
    l, l3 = model.unpack(p)[3:5]
    return TOL * np.array([1.0, f_max, f_max * (l + l3)])


def _score(p, W, d, level: int, floors: np.ndarray) -> np.ndarray:
    """Level ``level``'s value at angles d (N,), -inf where an earlier level is below its floor - its tolerance."""
    v = _levels(p, W, d[:, None])[:, 0, :]
    bad = np.any(v[:, :level] < floors[:, :level] - tolerances(p)[:level], axis=1)
    return np.where(bad, -np.inf, v[:, level])


def _golden(p, W, a, b, level, floors):
    """Golden-section search of each demand's level on [a, b] (N,), where the earlier levels hold."""
    x1, x2 = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    k1, k2 = _score(p, W, x1, level, floors), _score(p, W, x2, level, floors)
    for _ in range(REFINE_STEPS):
        left = k1 >= k2  # the maximum is in [a, x2]: x2 <- x1 and a new x1; else in [x1, b]
        b, a = np.where(left, x2, b), np.where(left, a, x1)
        x1, x2 = np.where(left, b - _GOLDEN * (b - a), x2), np.where(left, x1, a + _GOLDEN * (b - a))
        k_new = _score(p, W, np.where(left, x1, x2), level, floors)
        k1, k2 = np.where(left, k_new, k2), np.where(left, k1, k_new)
    return np.where(k1 >= k2, x1, x2)


def optimal(p, W, lo, hi, n: int = 2001) -> Optimum:
    """The priority-optimal allocation of demands W (N, 4) = (T, tau_phi, tau_theta, tau_psi)
    [N, N m] for servo angles in [lo, hi] (N,) [rad]."""
    W = np.atleast_2d(np.asarray(W, float))
    N = W.shape[0]
    lo, hi = np.broadcast_to(np.asarray(lo, float), (N,)), np.broadcast_to(np.asarray(hi, float), (N,))
    f_min, f_max = model.limits(p)[:2]
    solved = np.array([model.wrench_inverse(p, w) for w in W], dtype=object)
    f_exact = np.array([s[0] for s in solved])
    d_exact = np.array([s[1] for s in solved], float)
    exact = ((lo <= d_exact) & (d_exact <= hi) & np.all((f_exact >= f_min) & (f_exact <= f_max), axis=1)
             & (f_exact[:, 2] * np.cos(d_exact) > 0))
    grid = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, n)[None, :]
    cell = (hi - lo) / (n - 1)
    values = _levels(p, W, grid)
    keep = np.ones((N, n), bool)
    floors = np.full((N, 3), -np.inf)
    low, high = np.empty((N, 3)), np.empty((N, 3))
    delta = grid[:, 0].copy()
    pinned = np.zeros(N, bool)
    edges = np.stack([delta, delta], axis=1)
    for level in range(3):
        # free: the earlier levels hold on a plateau, so this level is maximised over it
        v = np.where(keep, values[:, :, level], -np.inf)
        best = np.argmax(v, axis=1)
        a = np.take_along_axis(grid, np.maximum(best - 1, 0)[:, None], 1)[:, 0]
        b = np.take_along_axis(grid, np.minimum(best + 1, n - 1)[:, None], 1)[:, 0]
        refined = _golden(p, W, a, b, level, floors)
        at_grid = np.take_along_axis(grid, best[:, None], 1)[:, 0]
        k_ref = _score(p, W, refined, level, floors)
        k_grid = v[np.arange(N), best]
        d_free = np.where(k_ref >= k_grid, refined, at_grid)
        floor_free = np.maximum(k_ref, k_grid)
        # pinned: the level's range over the interval the earlier levels leave
        probes = edges[:, :1] + (edges[:, 1:] - edges[:, :1]) * np.linspace(0.0, 1.0, 5)[None, :]
        probes = np.concatenate([probes, delta[:, None]], axis=1)
        pv = _levels(p, W, probes)[:, :, level]
        floors[:, level] = np.where(pinned, np.max(pv, axis=1), floor_free)
        low[:, level] = np.where(pinned, np.min(pv, axis=1), floors[:, level])
        high[:, level] = floors[:, level]
        delta = np.where(pinned, probes[np.arange(N), np.argmax(pv, axis=1)], d_free)
        keep &= values[:, :, level] >= floors[:, level:level + 1] - tolerances(p)[level]
        now_pinned = ~pinned & _pins(p, keep, values[:, :, level], floors[:, level], level)
        if np.any(now_pinned):
            edges, low[:, level] = _pinned_interval(p, W, (grid, keep, cell, lo, hi), delta, level, floors, now_pinned,
                                                    edges, low[:, level])
        pinned |= now_pinned
    lam, T, yaw, f = at_servo(p, W, delta[:, None])
    best_values = floors.copy()
    # the exact inverse: every level met
    ideal = np.array([1.0, 0.0, 0.0])
    best_values[exact], low[exact], high[exact] = ideal, ideal, ideal
    f = np.where(exact[:, None], f_exact, f[:, 0, :])
    delta = np.where(exact, d_exact, delta)
    return Optimum(best_values, low, high, delta, f, exact)


def _pins(p, keep, value, floor, level: int) -> np.ndarray:
    """Whether level ``level`` pins the angle (N,): at most one grid point holds it (``keep``), or the kept
    points form one run on a slope or a smooth maximum (most of them TOL / 16 or more below it) rather than
    a plateau (at it to rounding): in a narrow window the sqrt(TOL / curvature) around a smooth maximum
    spans many cells.  Several runs (two edges or corners that tie) stay free: the later level chooses
    among them.  ``value``: the level on the grid (N, n); ``floor``: its optimum (N,)."""
    count = np.count_nonzero(keep, axis=1)
    below = np.count_nonzero(keep & (value < floor[:, None] - tolerances(p)[level] / 16), axis=1)
    runs = keep[:, 0] + np.count_nonzero(np.diff(keep.astype(np.int8), axis=1) == 1, axis=1)
    return (count < 2) | ((runs == 1) & (2 * below >= count))


def _pinned_interval(p, W, gridded, delta, level, floors, now_pinned, edges, low):
    """For the demands ``now_pinned`` pins: the interval (N, 2) around delta where the levels so far hold
    (the others keep ``edges``), and the level's low end lowered to its least over it (the others keep
    ``low``): what an allocation at the interval's ends would show.  gridded = (grid, keep, cell, lo, hi)."""
    grid, keep, cell, lo, hi = gridded
    out_lo, out_hi = _run_ends(grid, keep, delta, cell, lo, hi)
    new_edges = np.stack([_edge(p, W, delta, out_lo, level, floors),
                          _edge(p, W, delta, out_hi, level, floors)], axis=1)
    edges = np.where(now_pinned[:, None], new_edges, edges)
    probes = edges[:, :1] + (edges[:, 1:] - edges[:, :1]) * np.linspace(0.0, 1.0, 5)[None, :]
    pv = _levels(p, W, probes)[:, :, level]
    return edges, np.where(now_pinned, np.minimum(low, np.min(pv, axis=1)), low)


def _run_ends(grid, keep, delta, cell, lo, hi):
    """Per demand, the angles just outside the run of kept grid points around delta (N,), within
    [lo, hi]: the bracket _edge bisects (delta -+ cell where delta's own point is not kept)."""
    N, n = grid.shape
    out_lo, out_hi = np.maximum(delta - cell, lo), np.minimum(delta + cell, hi)
    at = np.clip(np.rint((delta - grid[:, 0]) / np.where(cell > 0, cell, 1.0)), 0, n - 1).astype(int)
    for r in np.flatnonzero(keep[np.arange(N), at]):
        i = j = at[r]
        while i > 0 and keep[r, i - 1]:
            i -= 1
        while j < n - 1 and keep[r, j + 1]:
            j += 1
        out_lo[r], out_hi[r] = max(grid[r, i] - cell[r], lo[r]), min(grid[r, j] + cell[r], hi[r])
    return out_lo, out_hi


def _edge(p, W, inside, outside, level, floors):
    """The end between ``inside`` (where levels 0..level hold) and ``outside``: the last angle where
    they still hold, by bisection; ``outside`` itself if they hold there."""
    def holds(d):
        v = _levels(p, W, d[:, None])[:, 0, :level + 1]
        return np.all(v >= floors[:, :level + 1] - tolerances(p)[:level + 1], axis=1)

    ok_out = holds(outside)
    a, b = inside.copy(), outside.copy()
    for _ in range(EDGE_STEPS):
        m = 0.5 * (a + b)
        h = holds(m)
        a, b = np.where(h, m, a), np.where(h, b, m)
    return np.where(ok_out, outside, a)


def levels_of(p, W, f, delta) -> np.ndarray:
    """The levels (N, 3) that allocations (f, delta) reach for demands W: lambda as the projection
    of the delivered roll-pitch torque on the demanded one, -|T - T_d|, -|yaw - yaw_d|."""
    W = np.atleast_2d(np.asarray(W, float))
    got = np.array([achieved(p, fi, di) for fi, di in zip(np.atleast_2d(f), np.atleast_1d(delta), strict=True)])
    rho2 = W[:, 1] ** 2 + W[:, 2] ** 2
    lam = np.where(rho2 > 0, (got[:, 1] * W[:, 1] + got[:, 2] * W[:, 2]) / np.where(rho2 > 0, rho2, 1.0), 1.0)
    return np.stack([lam, -np.abs(got[:, 0] - W[:, 0]), -np.abs(got[:, 3] - W[:, 3])], axis=1)


def achieved(p, f, delta) -> tuple[float, float, float, float]:
    """What an allocation (f, delta) delivers: (T, tau_phi, tau_theta, tau_psi) [N, N m]."""
    return tuple(float(x) for x in model.wrench(p, f, delta))
