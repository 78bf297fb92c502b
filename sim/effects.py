"""A scenario's departures of the plant from the paper's ideal vehicle ([actuators], [aerodynamics],
[sensors]' delay) and the measurement noise ([sensors]), with their loaders."""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tririse.core.inputs import short
from tririse.core.layout import N_STATE, STATE

from .fields import ScenarioError, count, number, optional_table, vector


@dataclass(frozen=True)
class Effects:
    """The plant's departures from the paper's ideal vehicle, each 0 for none: the members of
    struct sim_effects (sim_harness.c), by name."""

    motor_tau_up: float = 0.0  # [s] first-order motor lag, thrust rising
    motor_tau_down: float = 0.0  # [s] the same, falling
    servo_rate: float = 0.0  # [rad/s] servo slew-rate limit
    servo_tau: float = 0.0  # [s] servo first-order lag
    rotor_drag: float = 0.0  # [N s/m] F_B = -rotor_drag (v_x, v_y, 0) of the velocity in {B}
    delay: int = 0  # [samples] the controller measures the state this many steps ago


@dataclass(frozen=True)
class Noise:
    """Measurement noise added to the state the controller sees: a standard deviation per state
    channel (STATE_FIELDS order), white, or band-limited by a first-order low-pass of
    ``bandwidth_hz`` (same standard deviation), drawn from numpy's PCG64 with ``seed``."""

    sigma: tuple[float, ...] = (0.0,) * N_STATE
    bandwidth_hz: float = 0.0  # 0: white at the controller rate
    seed: int = 0

    def samples(self, n: int, dt: float) -> np.ndarray | None:
        """(n, 12) noise, one row per controller step; None when every sigma is 0."""
        sigma = np.asarray(self.sigma, float)
        if not np.any(sigma > 0):
            return None
        white = np.random.default_rng(self.seed).standard_normal((n, sigma.size))
        if self.bandwidth_hz > 0:
            # y_k = a y_{k-1} + sqrt(1 - a^2) w_k keeps the variance of w (y_0 = w_0: stationary)
            a = math.exp(-2.0 * math.pi * self.bandwidth_hz * dt)
            gain = math.sqrt(1.0 - a * a)
            for k in range(1, n):
                white[k] = a * white[k - 1] + gain * white[k]
        return white * sigma


#: [sensors] fields: the noise standard deviation of each state field (a number for its three
#: channels, or three numbers), the rate white noise is quoted at or its band limit, the seed, and
#: the delay.
NOISE_KEYS = {"position_m": "xi", "velocity_m_s": "xi_dot", "angle_rad": "eta", "gyro_rad_s": "omega_body"}
SENSOR_FIELDS = ("delay_samples", *NOISE_KEYS, "quoted_at_hz", "bandwidth_hz", "seed")


def load_effects(path: Path, data: dict, n_steps: int) -> Effects:
    """[actuators], [aerodynamics] and [sensors]' delay (below the run's n_steps): each effect 0 (off)
    where absent."""
    where, act = optional_table(path, data, "actuators", ("motor_time_constant_s", "motor_time_constant_down_s",
                                                            "servo_rate_deg_s", "servo_time_constant_s"))
    up = number(where, "motor_time_constant_s", act.get("motor_time_constant_s", 0.0), nonneg=True)
    out = {"motor_tau_up": up,
           "motor_tau_down": number(where, "motor_time_constant_down_s", act.get("motor_time_constant_down_s", up),
                                  nonneg=True),
           "servo_rate": math.radians(number(where, "servo_rate_deg_s", act.get("servo_rate_deg_s", 0.0), nonneg=True)),
           "servo_tau": number(where, "servo_time_constant_s", act.get("servo_time_constant_s", 0.0), nonneg=True)}
    where, aero = optional_table(path, data, "aerodynamics", ("rotor_drag_N_s_m",))
    out["rotor_drag"] = number(where, "rotor_drag_N_s_m", aero.get("rotor_drag_N_s_m", 0.0), nonneg=True)
    where, sensors = optional_table(path, data, "sensors", SENSOR_FIELDS)
    out["delay"] = count(where, "delay_samples", sensors.get("delay_samples", 0))
    if out["delay"] >= n_steps:
        raise ScenarioError(f"{where}: field 'delay_samples' = {short(out['delay'])} must be below the run's "
                            f"{n_steps} controller steps (the controller would never measure the flight)")
    return Effects(**out)


def load_noise(path: Path, data: dict, rate: float) -> Noise:
    """[sensors]' noise.  White noise quoted at quoted_at_hz (default: the controller rate) keeps its
    density at the controller rate: sigma sqrt(rate / quoted_at_hz) per sample, as a sensor sampled
    faster and averaged down would give.  Band-limited noise has the sigma given."""
    where, table = optional_table(path, data, "sensors", SENSOR_FIELDS)
    sigma = np.zeros(N_STATE)
    for key, field in NOISE_KEYS.items():
        value = table.get(key, 0.0)
        sigma[STATE[field]] = (vector(where, table, key, 3, nonneg=True) if isinstance(value, list)
                               else number(where, key, value, nonneg=True))
    band = number(where, "bandwidth_hz", table.get("bandwidth_hz", 0.0), nonneg=True)
    if band >= rate / 2:
        raise ScenarioError(f"{where}: field 'bandwidth_hz' ({band:g}) must be below half the controller rate "
                            f"({rate / 2:g} Hz); leave it out for white noise")
    if "quoted_at_hz" in table:
        if band > 0:
            raise ScenarioError(f"{where}: field 'quoted_at_hz' is for white noise; band-limited noise "
                                "(bandwidth_hz) has the standard deviations given")
        sigma *= math.sqrt(rate / number(where, "quoted_at_hz", table["quoted_at_hz"], positive=True))
    return Noise(tuple(sigma.tolist()), band, count(where, "seed", table.get("seed", 0)))
