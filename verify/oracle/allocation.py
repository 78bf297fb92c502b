"""The priority-optimal allocation, by brute force over the servo angle: the reference that
tri_controller_step's saturating allocation is measured against (issue 15).

The priority is the one documented in docs/conventions.md: roll and pitch torque first, scaled
together by the largest factor lambda in [0, 1] that fits; then the collective thrust, as close to
the demand as the first level allows; then the yaw torque, as close as the first two allow.  The
variables are (f1, f2, f3, delta) with each f_i in [f_min, f_max] and delta in the servo's window
[lo, hi] (its travel cut by the slew from the last command).

At a fixed delta the problem is linear in f: with F = B(delta)^-1 for the rows (T, tau_phi,
tau_theta) of the wrench, f = t F e1 + lambda F (0, tau_phi, tau_theta), and each level is a 1-D
interval computation (``at_servo``; the yaw then follows).  Over delta it is not: ``optimal``
evaluates every level on a grid of the window and refines the best cell by golden-section search,
level by level.  In (f3 cos delta, f3 sin delta) the feasible set of the first level is convex when
f_min = 0, so lambda(delta) is quasi-concave and the search finds its maximum; the grid guards the
other cases.  Slow (numpy, about 1 ms a demand) and independent of derive/ and the generated C.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import model

#: Golden-section steps per level: the bracket shrinks by 0.618^60 ~ 3e-13 of a grid cell.
REFINE_STEPS = 60
_GOLDEN = (math.sqrt(5.0) - 1.0) / 2.0


@dataclass(frozen=True)
class Allocation:
    """One allocation and what it achieves: lambda (the roll-pitch factor), the thrust T [N] and the
    yaw torque tau_psi [N m] it delivers, the rotor thrusts f [N] and the servo angle delta [rad]."""

    lam: float
    T: float
    yaw: float
    f: np.ndarray
    delta: float


def _servo_columns(p, deltas: np.ndarray) -> np.ndarray:
    """B(delta) (n, 4, 3): the wrench (T, tau) of a unit thrust of each rotor, the tail's at delta."""
    A = model.allocation_matrix(p)
    deltas = np.atleast_1d(np.asarray(deltas, float))
    B = np.empty((deltas.size, 4, 3))
    B[:, :, 0], B[:, :, 1] = A[:, 0], A[:, 1]
    B[:, :, 2] = np.cos(deltas)[:, None] * A[:, 2] + np.sin(deltas)[:, None] * A[:, 3]
    return B


def at_servo(p, w, deltas) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The priority-optimal allocation at each fixed servo angle: (lambda, T, yaw, f) arrays,
    lambda nan where even lambda = 0 does not fit."""
    f_min, f_max = model.limits(p)[:2]
    T_d, tau_phi, tau_theta, _ = np.asarray(w, float)
    B = _servo_columns(p, deltas)
    F = np.linalg.inv(B[:, 0:3, :])  # (n, 3, 3): f = F (T, tau_phi, tau_theta)
    direction = F[:, :, 0]
    rp = F[:, :, 1] * tau_phi + F[:, :, 2] * tau_theta
    # f_i = t d_i + lambda r_i in [f_min, f_max]: for each i an interval of t, [lo_i, hi_i] (d_i != 0),
    # affine in lambda; lambda fits when max_i lo_i <= min_j hi_j
    sign = np.sign(direction)
    lo_c = np.where(sign > 0, f_min, f_max) / direction  # lo_i = lo_c - lambda r_i / d_i
    hi_c = np.where(sign > 0, f_max, f_min) / direction
    slope = rp / direction
    lam = np.ones(direction.shape[0])
    # pair (i, j): lo_c_i - lambda s_i <= hi_c_j - lambda s_j  <=>  lambda (s_j - s_i) <= hi_c_j - lo_c_i
    feasible0 = np.ones_like(lam, bool)
    for i in range(3):
        for j in range(3):
            a, b = slope[:, j] - slope[:, i], hi_c[:, j] - lo_c[:, i]
            feasible0 &= b >= -1e-15 * (abs(hi_c[:, j]) + abs(lo_c[:, i]))
            lam = np.where(a > 0, np.minimum(lam, b / np.where(a > 0, a, 1.0)), lam)
    lam = np.where(feasible0, np.clip(lam, 0.0, 1.0), np.nan)
    t_lo = np.max(lo_c - lam[:, None] * slope, axis=1)
    t_hi = np.min(hi_c - lam[:, None] * slope, axis=1)
    t = np.clip(T_d, t_lo, np.maximum(t_lo, t_hi))
    f = np.clip(direction * t[:, None] + lam[:, None] * rp, f_min, f_max)
    yaw = np.einsum("nk,nk->n", B[:, 3, :], f)
    return lam, t, yaw, f


def _key(p, w, delta: float, level: int) -> float:
    """What level ``level`` maximises at one servo angle: lambda, -|T - T_d|, -|yaw - yaw_d|."""
    lam, T, yaw, _ = at_servo(p, w, [delta])
    return float([lam[0], -abs(T[0] - w[0]), -abs(yaw[0] - w[3])][level])


def _refine(p, w, a: float, b: float, level: int, floors: list[float], tol: float) -> float:
    """Golden-section search of level ``level`` on [a, b], where every earlier level keeps its
    optimum (floors[k] within tol); elsewhere the key counts as -inf."""

    def key(d):
        for k, floor in enumerate(floors):
            if _key(p, w, d, k) < floor - tol:
                return -math.inf
        return _key(p, w, d, level)

    x1, x2 = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
    k1, k2 = key(x1), key(x2)
    for _ in range(REFINE_STEPS):
        if k1 >= k2:
            b, x2, k2 = x2, x1, k1
            x1 = b - _GOLDEN * (b - a)
            k1 = key(x1)
        else:
            a, x1, k1 = x1, x2, k2
            x2 = a + _GOLDEN * (b - a)
            k2 = key(x2)
    return x1 if k1 >= k2 else x2


def optimal(p, w, lo: float, hi: float, n: int = 2001, tol: float = 1e-12) -> Allocation | None:
    """The priority-optimal allocation of the wrench w = (T, tau_phi, tau_theta, tau_psi) [N, N m]
    for servo angles in [lo, hi] [rad]: the exact inverse when it fits; else level by level, the
    best angle of a grid of n, refined in its cells with the earlier levels held at their optimum.
    A level whose optimum is not met exactly (lambda < 1, T != T_d) fixes the angle.  None when no
    angle fits even lambda = 0."""
    w = np.asarray(w, float)
    f_min, f_max = model.limits(p)[:2]
    f_exact, d_exact = model.wrench_inverse(p, w)
    if lo <= d_exact <= hi and np.all((f_exact >= f_min) & (f_exact <= f_max)) and f_exact[2] * math.cos(d_exact) > 0:
        return Allocation(1.0, float(w[0]), float(w[3]), f_exact, float(d_exact))
    grid = np.linspace(lo, hi, n) if hi > lo else np.array([lo])
    lam, T, yaw, _ = at_servo(p, w, grid)
    if np.all(np.isnan(lam)):
        return None
    values = [np.where(np.isnan(lam), -math.inf, lam), -np.abs(T - w[0]), -np.abs(yaw - w[3])]
    ideal = [1.0, 0.0, 0.0]  # each level's value when its demand is met
    keep, floors, delta = np.ones(grid.size, bool), [], float(grid[0])
    for level in range(3):
        if not np.any(keep):
            break  # the earlier levels' optimum is narrower than a grid cell: keep its angle
        best = int(np.flatnonzero(keep)[np.argmax(values[level][keep])])
        a, b = grid[max(best - 1, 0)], grid[min(best + 1, grid.size - 1)]
        delta = _refine(p, w, a, b, level, floors, tol) if b > a else float(grid[best])
        floors.append(max(_key(p, w, delta, level), float(values[level][best])))
        if floors[-1] < ideal[level] - tol:
            break  # this level gives way: its optimum fixes the angle
        keep &= values[level] >= floors[-1] - tol
    lam1, T1, yaw1, f1 = at_servo(p, w, [delta])
    return Allocation(float(lam1[0]), float(T1[0]), float(yaw1[0]), f1[0], float(delta))


def achieved(p, f, delta) -> tuple[float, float, float, float]:
    """What an allocation (f, delta) delivers against the demand's direction: (T, tau_phi,
    tau_theta, tau_psi) [N, N m]."""
    return tuple(float(x) for x in model.wrench(p, f, delta))
