"""The closed loop in numpy (oracle controller and oracle plant), with the arithmetic schedule of
sim.closed_loop's C harness, and the check that the two agree over a run."""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from tririse.core.layout import COMMAND_FIELDS, N_STATE
from tririse.sim.closed_loop import COMMAND, N_COMMAND, Harness, Run
from tririse.sim.scenario import Scenario, force
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import Controller

#: How closely the C loop and the numpy loop must agree over a whole run.
AGREEMENT = 1e-9


def run_python(s: Scenario, progress: Callable[[int, int], None] | None = None) -> Run:
    """The same closed loop in numpy: slow (about 1 ms per step), for comparison runs."""
    n, h = s.n_steps, s.dt / s.plant_substeps
    refs, tau_d = s.reference_samples(), s.disturbance_samples()
    p_plant = np.array(s.plant.vector())
    ctl = Controller(np.array(s.controller.vector()), s.gains_vector(), s.law)
    x, motor, lags = s.x0.copy(), None, [lag_over(tau, h) for tau in s.motor_tau]

    def rate(x, f_rotor, delta, tau, F):
        out = oracle.dynamics(p_plant, x, f_rotor, delta, tau)
        out[3:6] += F / oracle.param(p_plant, "m")
        return out

    x_log, command = np.zeros((n + 1, N_STATE)), np.zeros((n, N_COMMAND))
    x_log[0] = x
    statuses, flown = np.zeros(n, dtype=int), 0
    for k in range(n):
        cmd = ctl.step(x, refs[k], s.dt)  # a failed step holds the last good command, as in C
        statuses[k] = cmd["status"]
        for f in COMMAND_FIELDS:
            command[k, COMMAND[f.name]] = cmd[f.name]
        u, delta = np.array(cmd["f"], float), float(cmd["delta"])
        motor = u.copy() if motor is None else motor  # the motors start at the first command
        for j in range(s.plant_substeps):
            d = tau_d[2 * (k * s.plant_substeps + j):]
            t = (k * s.plant_substeps + j) * h
            F_I = force(s.forces, np.array([t, t + h / 2, t + 2 * (h / 2)]))
            f_rotor, motor = motor_lag(motor, u, lags)
            k1 = rate(x, f_rotor, delta, d[0], F_I[0])
            k2 = rate(x + h / 2 * k1, f_rotor, delta, d[1], F_I[1])
            k3 = rate(x + h / 2 * k2, f_rotor, delta, d[1], F_I[1])
            k4 = rate(x + h * k3, f_rotor, delta, d[2], F_I[2])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(x)):
            break  # the state left the reals: nothing after this is a flight
        x_log[k + 1] = x
        flown = k + 1
        if progress and (k + 1) % 1000 == 0:
            progress(k + 1, n)
    k = flown
    return Run(s.times()[:k], x_log[:k + 1], command[:k], refs[:k], tau_d[::2 * s.plant_substeps][:k], statuses[:k], n)


def lag_over(tau: float, h: float) -> tuple[float, float]:
    """A first-order lag of tau [s] over h [s]: the fraction of f - u left at the end, exp(-h/tau),
    and in the average over h, tau/h (1 - exp(-h/tau)); (0, 0) without a lag (tau = 0)."""
    if not tau > 0:
        return 0.0, 0.0
    end = math.exp(-h / tau)
    return end, tau / h * (1.0 - end)


def motor_lag(f, u, lags):
    """Each motor's lag from f towards the command u over one step (lags[0] rising, lags[1] falling,
    from ``lag_over``): (the thrust's exact average over the step, its value at the end)."""
    end, mean = (np.where(u > f, lags[0][i], lags[1][i]) for i in range(2))
    return u + (f - u) * mean, u + (f - u) * end


def agreement(generated: Path, s: Scenario, seconds: float) -> float:
    """max |C - numpy| over the states and commands of the first ``seconds`` of ``s``."""
    s = replace(s, duration=seconds)
    return Harness(generated).run(s).largest_difference(run_python(s))
