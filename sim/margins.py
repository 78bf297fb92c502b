"""Stability margins of the attitude loop, linearised: one Euler axis of the inner loop with the
measurement filter, the motor lead, first-order motors, the measurement delay and the sample hold.

Near hover the inner loop of Eqs. (30)-(39) is, per axis, e_ddot = u with u = -(k_s + 1)
(e_dot + (alpha + beta) e + alpha beta int e) - h int sign(s): the feedback linearisation of (15)
cancels M and C.  Its linear part, with the angle seen through its low-pass F_eta, the rate through
F_omega, the command through the lead and the motors, a delay of n samples and half a sample for the
hold, gives the open loop

    L(s) = (k_s + 1) [s F_omega(s) + ((alpha + beta) + alpha beta / s) F_eta(s)]
           (tau_m s + 1) / (tau_f s + 1) / (tau s + 1) exp(-s (n + 1/2) dt) / s^2.

The sign term is left out: it is what the linearisation cannot hold (the measurements in
docs/scenarios.md show its limit cycle with motor lag), so the margin is of the linear part only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tririse.airframes.tricopter.tables import LAW_NAMES

from .scenario import Scenario

AXES = ("roll", "pitch", "yaw")


@dataclass(frozen=True)
class Margin:
    crossover_rad_s: float  # where |L| = 1
    phase_margin_deg: float  # 180 deg + arg L there


def _low_pass(s: np.ndarray, cutoff_hz: float) -> np.ndarray:
    return np.ones_like(s) if cutoff_hz == 0 else 1.0 / (1.0 + s / (2 * math.pi * cutoff_hz))


def open_loop(sc: Scenario, axis: int, w: np.ndarray) -> np.ndarray:
    """L(j w) of the module docstring for one axis of ``sc``'s gains, motors and sensors."""
    s = 1j * w
    g = sc.flown_extensions()
    filters, (tau_m, tau_f) = g["filter_hz"], g["motor_lead"]
    lead = (tau_m * s + 1) / (tau_f * s + 1) if tau_m > 0 else 1.0
    k, a, b = sc.k_s[axis] + 1.0, sc.alpha_eta[axis], sc.beta_eta[axis]
    if sc.law == LAW_NAMES["pd"]:
        b = 0.0  # PD: u = -(k_s + 1) s, no integral
    tau = 0.5 * (sc.effects.motor_tau_up + sc.effects.motor_tau_down)
    delay = (sc.effects.delay + 0.5) * sc.dt
    controller = k * (s * _low_pass(s, filters[3]) + (a + b + a * b / s) * _low_pass(s, filters[2]))
    return controller * lead / (tau * s + 1) * np.exp(-s * delay) / s**2


def phase_margin(sc: Scenario, axis: int) -> Margin:
    """The first crossover of |L(j w)| = 1 on a log grid from 0.01 to 10^4 rad/s, refined by
    bisection, and the phase margin there."""
    w = np.logspace(-2, 4, 6001)
    mag = np.abs(open_loop(sc, axis, w))
    above = np.flatnonzero((mag[:-1] >= 1) & (mag[1:] < 1))
    if above.size == 0:
        return Margin(math.nan, math.nan)
    lo, hi = w[above[0]], w[above[0] + 1]
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if abs(open_loop(sc, axis, np.array([mid]))[0]) >= 1 else (lo, mid)
    L = open_loop(sc, axis, np.array([lo]))[0]
    return Margin(float(lo), float(math.degrees(math.pi + np.angle(L))))


def margins(sc: Scenario) -> dict[str, dict[str, float]]:
    """Crossover and phase margin per axis (metrics.json's ``linear_margins``)."""
    return {axis: vars(phase_margin(sc, i)) for i, axis in enumerate(AXES)}
