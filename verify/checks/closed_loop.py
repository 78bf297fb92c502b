"""The closed loop in numpy (oracle controller and oracle plant), with the arithmetic schedule of
sim.closed_loop's C harness, and the check that the two agree over a run."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from tririse.core.layout import COMMAND_FIELDS, N_STATE
from tririse.sim.closed_loop import COMMAND, N_COMMAND, Harness, Run
from tririse.sim.scenario import Scenario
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
    x = s.x0.copy()
    x_log, command = np.zeros((n + 1, N_STATE)), np.zeros((n, N_COMMAND))
    x_log[0] = x
    statuses, flown = np.zeros(n, dtype=int), 0
    for k in range(n):
        cmd = ctl.step(x, refs[k], s.dt)  # a failed step holds the last good command, as in C
        statuses[k] = cmd["status"]
        for f in COMMAND_FIELDS:
            command[k, COMMAND[f.name]] = cmd[f.name]
        f_rotor, delta = cmd["f"], float(cmd["delta"])
        for j in range(s.plant_substeps):
            d = tau_d[2 * (k * s.plant_substeps + j):]
            k1 = oracle.dynamics(p_plant, x, f_rotor, delta, d[0])
            k2 = oracle.dynamics(p_plant, x + h / 2 * k1, f_rotor, delta, d[1])
            k3 = oracle.dynamics(p_plant, x + h / 2 * k2, f_rotor, delta, d[1])
            k4 = oracle.dynamics(p_plant, x + h * k3, f_rotor, delta, d[2])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        if not np.all(np.isfinite(x)):
            break  # the state left the reals: nothing after this is a flight
        x_log[k + 1] = x
        flown = k + 1
        if progress and (k + 1) % 1000 == 0:
            progress(k + 1, n)
    k = flown
    return Run(s.times()[:k], x_log[:k + 1], command[:k], refs[:k], tau_d[::2 * s.plant_substeps][:k], statuses[:k], n)


def agreement(generated: Path, s: Scenario, seconds: float) -> float:
    """max |C - numpy| over the states and commands of the first ``seconds`` of ``s``."""
    s = replace(s, duration=seconds)
    return Harness(generated).run(s).largest_difference(run_python(s))
