"""A scenario's disturbances ([[disturbance.sine]], [[disturbance.step]], [[disturbance.force]],
[disturbance.turbulence]): the torques tau_d in {B} and forces F_I in {I}, as sim_harness.c evaluates them, and
their loaders."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tririse.core.inputs import short

from .fields import ScenarioError, choice, count, number, vector

AXES = {"roll": 0, "pitch": 1, "yaw": 2}  # components of the body torque tau_d (x_B, y_B, z_B)
FORCE_AXES = {"x": 0, "y": 1, "z": 2}  # components of the force disturbance in {I}
#: Shapes of a force disturbance, as sim_harness.c codes them: a step from at_s; a 1 - cos gust of
#: duration_s from at_s; a sine from at_s.
FORCE_KINDS = {"step": 0, "gust": 1, "sine": 2}
#: The C harness's own limits, read from sim_harness.c (it holds the sines' phasors in arrays of
#: MAX_SINES): the loader refuses a scenario the harness could not fly.
HARNESS = Path(__file__).with_name("sim_harness.c")
_MAX_SINES = re.search(r"^#define MAX_SINES (\d+)$", HARNESS.read_text(encoding="utf-8"), re.M)
if _MAX_SINES is None:
    raise RuntimeError("sim_harness.c no longer defines MAX_SINES")
MAX_SINES = int(_MAX_SINES.group(1))
#: At most this many entries of each [[disturbance.*]] array: the harness's sines, and the same for
#: steps and forces, which it evaluates at every RK4 stage, so that a run's cost stays bounded.
MAX_DISTURBANCES = MAX_SINES


@dataclass(frozen=True)
class Sine:
    axis: int
    amplitude: float  # [N m]
    frequency: float  # [Hz]
    phase: float  # [rad]


@dataclass(frozen=True)
class Step:
    axis: int
    amplitude: float  # [N m]
    at: float  # [s]


@dataclass(frozen=True)
class Force:
    axis: int  # FORCE_AXES
    kind: int  # FORCE_KINDS
    amplitude: float  # [N]
    at: float  # [s]
    duration: float = 0.0  # [s] of a gust
    frequency: float = 0.0  # [Hz] of a sine
    phase: float = 0.0  # [rad] of a sine

    def row(self) -> list[float]:
        """The row of sim_harness.c: axis, amplitude, kind, start, duration, frequency, phase."""
        return [self.axis, self.amplitude, self.kind, self.at, self.duration, self.frequency, self.phase]


def force(forces, t: np.ndarray) -> np.ndarray:
    """F_I(t) [N] in {I}: the sum of the force disturbances, as sim_harness.c evaluates it."""
    out = np.zeros((np.size(t), 3))
    for d in forces:
        since = np.asarray(t, float) - d.at
        on = since >= 0
        if d.kind == FORCE_KINDS["step"]:
            value = np.where(on, d.amplitude, 0.0)
        elif d.kind == FORCE_KINDS["gust"]:
            value = np.where(on & (since < d.duration),
                             d.amplitude * 0.5 * (1.0 - np.cos(2.0 * 3.141592653589793 * since / d.duration)), 0.0)
        else:
            value = np.where(on, d.amplitude * np.sin(2.0 * 3.141592653589793 * d.frequency * since + d.phase), 0.0)
        out[:, d.axis] += value
    return out


@dataclass(frozen=True)
class Turbulence:
    """A band-limited random force in {I}: white noise through two first-order lags at ``cutoff_hz``, scaled to
    the stationary RMS ``rms`` [N] per axis, drawn from numpy's PCG64 with ``seed`` and started stationary."""

    rms: tuple[float, float, float]  # [N] in x, y, z of {I}
    cutoff_hz: float
    seed: int = 0

    def samples(self, n: int, h: float) -> np.ndarray:
        """(n, 3): the force [N] at times 0, h, ..., (n - 1) h (sim_harness.c's RK4 stage times, h = half a plant
        step).  Each lag is exact over h, a = exp(-2 pi cutoff h); the first's output is a unit-variance AR(1)
        process and the second's has the variance (1 - a)^2 (1 + a^2) / (1 - a^2)^2, which the scale removes.
        Ten time constants before t = 0 are flown and dropped, so the process is stationary from the start."""
        a = math.exp(-2.0 * math.pi * self.cutoff_hz * h)
        warm = int(math.ceil(10.0 / (2.0 * math.pi * self.cutoff_hz * h)))
        white = np.random.default_rng(self.seed).standard_normal((warm + n, 3))
        first, second = np.zeros(3), np.zeros(3)
        out = np.empty((warm + n, 3))
        gain = math.sqrt(1.0 - a * a)
        for k in range(warm + n):
            first = a * first + gain * white[k]
            second = a * second + (1.0 - a) * first
            out[k] = second
        scale = (1.0 - a * a) / ((1.0 - a) * math.sqrt(1.0 + a * a))
        return out[warm:] * scale * np.asarray(self.rms, float)


def load_turbulence(path: Path, data: dict) -> Turbulence | None:
    """[disturbance.turbulence]: rms_N (three numbers >= 0), cutoff_hz (> 0), seed (default 0); None when
    absent."""
    table = data.get("disturbance", {}).get("turbulence")
    if table is None:
        return None
    where = f"{path} [disturbance.turbulence]"
    if not isinstance(table, dict):
        raise ScenarioError(f"{where}: must be a table, got {short(table)}")
    unknown = sorted(set(table) - {"rms_N", "cutoff_hz", "seed"})
    if unknown:
        raise ScenarioError(f"{where}: unknown field '{unknown[0]}' (expected rms_N, cutoff_hz, seed)")
    rms = vector(where, table, "rms_N", 3, nonneg=True)
    cutoff = number(where, "cutoff_hz", table.get("cutoff_hz"), positive=True)
    return Turbulence(tuple(rms.tolist()), cutoff, count(where, "seed", table.get("seed", 0)))


def disturbance(sines, steps, t: np.ndarray) -> np.ndarray:
    """tau_d(t) [N m] in {B}: the sum of the sines and steps of each axis."""
    out = np.zeros((t.size, 3))
    for d in sines:
        out[:, d.axis] += d.amplitude * np.sin(2 * math.pi * d.frequency * t + d.phase)
    for d in steps:
        out[t >= d.at, d.axis] += d.amplitude
    return out


def _entries(path: Path, data: dict, kind: str) -> list[dict]:
    """The tables of [[disturbance.<kind>]]."""
    entries = data.get("disturbance", {}).get(kind, [])
    if not isinstance(entries, list) or not all(isinstance(e, dict) for e in entries):
        raise ScenarioError(f"{path} [disturbance]: '{kind}' must be an array of tables [[disturbance.{kind}]], "
                            f"got {short(entries)}")
    if len(entries) > MAX_DISTURBANCES:
        raise ScenarioError(f"{path} [disturbance]: {len(entries)} [[disturbance.{kind}]] entries; the simulator "
                            f"holds at most {MAX_DISTURBANCES} of each kind (MAX_SINES of sim/sim_harness.c)")
    return entries


def load_disturbances(path: Path, data: dict) -> tuple[tuple[Sine, ...], tuple[Step, ...]]:
    table = data.get("disturbance", {})
    if not isinstance(table, dict) or set(table) - {"sine", "step", "force", "turbulence"}:
        raise ScenarioError(f"{path} [disturbance]: only [[disturbance.sine]], [[disturbance.step]], "
                            "[[disturbance.force]] and [disturbance.turbulence] are allowed")
    sines, steps = [], []
    for kind, allowed in (("sine", ("axis", "amplitude_Nm", "frequency_hz", "phase_deg")),
                          ("step", ("axis", "amplitude_Nm", "at_s"))):
        for i, entry in enumerate(_entries(path, data, kind)):
            where = f"{path} [[disturbance.{kind}]] #{i + 1}"
            axis = choice(where, entry, "axis", AXES, allowed)
            amplitude = number(where, "amplitude_Nm", entry.get("amplitude_Nm"))
            if kind == "sine":
                sines.append(Sine(axis, amplitude,
                                  number(where, "frequency_hz", entry.get("frequency_hz"), nonneg=True),
                                  math.radians(number(where, "phase_deg", entry.get("phase_deg", 0.0)))))
            else:
                steps.append(Step(axis, amplitude, number(where, "at_s", entry.get("at_s"), nonneg=True)))
    return tuple(sines), tuple(steps)


def load_forces(path: Path, data: dict) -> tuple[Force, ...]:
    fields = {"step": (), "gust": ("duration_s",), "sine": ("frequency_hz", "phase_deg")}
    out = []
    for i, entry in enumerate(_entries(path, data, "force")):
        where = f"{path} [[disturbance.force]] #{i + 1}"
        kind = entry.get("kind")
        choice(where, entry, "kind", FORCE_KINDS)
        axis = choice(where, entry, "axis", FORCE_AXES, ("axis", "kind", "amplitude_N", "at_s", *fields[kind]),
                       f" for kind '{kind}'")
        extra = {}
        if kind == "gust":
            extra["duration"] = number(where, "duration_s", entry.get("duration_s"), positive=True)
        if kind == "sine":
            extra["frequency"] = number(where, "frequency_hz", entry.get("frequency_hz"), nonneg=True)
            extra["phase"] = math.radians(number(where, "phase_deg", entry.get("phase_deg", 0.0)))
        out.append(Force(axis, FORCE_KINDS[kind], number(where, "amplitude_N", entry.get("amplitude_N")),
                         number(where, "at_s", entry.get("at_s", 0.0), nonneg=True), **extra))
    return tuple(out)
