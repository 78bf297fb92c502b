"""The closed loop in numpy (oracle controller and oracle plant), with the arithmetic schedule of
sim.closed_loop's C harness, and the check that the two agree over a run."""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import COMMAND_FIELDS
from tririse.core.layout import N_STATE, STATE
from tririse.sim.closed_loop import COMMAND, N_COMMAND, Harness, Run
from tririse.sim.disturbances import force
from tririse.sim.scenario import Scenario
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import Controller

#: How closely the C loop and the numpy loop must agree over a whole run (Run.largest_difference: relative to
#: 1 + |value|).
AGREEMENT = 1e-9
#: The members of sim.effects.Effects that run_python models (a test fails while a member of Effects is not here).
MODELLED_EFFECTS = ("motor_tau_up", "motor_tau_down", "servo_rate", "servo_tau", "rotor_drag", "delay")


def run_python(s: Scenario, progress: Callable[[int, int], None] | None = None) -> Run:
    """The same closed loop in numpy: slow (about 1 ms per step), for comparison runs."""
    n, h, fx = s.n_steps, s.dt / s.plant_substeps, s.effects
    refs, tau_d, noise = s.reference_samples(), s.disturbance_samples(), s.noise.samples(s.n_steps, s.dt)
    turbulence = s.turbulence_samples()
    p_plant = np.array(s.plant.vector())
    ctl = Controller(np.array(s.controller.vector()), s.gains_vector(), s.law)
    x, motor, servo = s.x0.copy(), None, None
    lags = [lag_over(tau, h) for tau in (fx.motor_tau_up, fx.motor_tau_down)]
    servo_end, servo_model = lag_over(fx.servo_tau, h)[0], fx.servo_tau > 0 or fx.servo_rate > 0

    def rate(x, f_rotor, delta, tau, F):
        out = oracle.dynamics(p_plant, x, f_rotor, delta, tau)
        out[3:6] += (F + rotor_drag(x, fx.rotor_drag)) / oracle.param(p_plant, "m")
        return out

    x_log, command = np.zeros((n + 1, N_STATE)), np.zeros((n, N_COMMAND))
    x_log[0] = x
    statuses, saturation, servo_log, flown = np.zeros(n, dtype=int), np.zeros(n, dtype=int), np.zeros(n), 0
    for k in range(n):
        y = x_log[max(k - fx.delay, 0)] + (0.0 if noise is None else noise[k])
        cmd = ctl.step(y, refs[k], s.dt)  # a failed step holds the last good command, as in C
        statuses[k], saturation[k] = cmd["status"], cmd["saturation"]
        for f in COMMAND_FIELDS:
            command[k, COMMAND[f.name]] = cmd[f.name]
        u, u_delta = np.array(cmd["f"], float), float(cmd["delta"])
        if motor is None:  # the motors and the servo start at the first command
            motor, servo = u.copy(), u_delta
        for j in range(s.plant_substeps):
            d = tau_d[2 * (k * s.plant_substeps + j):]
            t = (k * s.plant_substeps + j) * h
            F_I = force(s.forces, np.array([t, t + h / 2, t + 2 * (h / 2)]))
            if turbulence is not None:
                F_I = F_I + turbulence[2 * (k * s.plant_substeps + j):][:3]
            f_rotor, motor = motor_lag(motor, u, lags)
            delta = u_delta
            if servo_model:
                end = servo_move(servo, u_delta, servo_end, fx.servo_rate, h)
                delta, servo = 0.5 * (servo + end), end
            k1 = rate(x, f_rotor, delta, d[0], F_I[0])
            k2 = rate(x + h / 2 * k1, f_rotor, delta, d[1], F_I[1])
            k3 = rate(x + h / 2 * k2, f_rotor, delta, d[1], F_I[1])
            k4 = rate(x + h * k3, f_rotor, delta, d[2], F_I[2])
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        servo_log[k] = servo if servo_model else u_delta
        if not np.all(np.isfinite(x)):
            break  # the state left the reals: nothing after this is a flight
        x_log[k + 1] = x
        flown = k + 1
        if progress and (k + 1) % 1000 == 0:
            progress(k + 1, n)
    k = flown
    return Run(s.times()[:k], x_log[:k + 1], command[:k], refs[:k], tau_d[::2 * s.plant_substeps][:k], statuses[:k], n,
               0, saturation[:k], servo_log[:k])


def servo_move(delta: float, u: float, end: float, rate: float, h: float) -> float:
    """The servo angle after h [s] from delta towards its command u: the lag's exact step (end from
    ``lag_over``), no larger than rate * h when there is a rate limit [rad/s]."""
    step = (u - delta) * (1.0 - end)
    if rate > 0 and abs(step) > rate * h:
        step = math.copysign(rate * h, step)
    return delta + step


def rotor_drag(x: np.ndarray, k: float) -> np.ndarray:
    """The rotor drag force [N] in {I}: R F_B with F_B = -k (v_x, v_y, 0) of the velocity in {B}."""
    if not k > 0:
        return np.zeros(3)
    R = oracle.rotation(x[STATE["eta"]])
    v_B = R.T @ x[STATE["xi_dot"]]
    return R @ (-k * np.array([v_B[0], v_B[1], 0.0]))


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
