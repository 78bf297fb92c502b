"""Closed-loop scenarios (TOML): loading, validation, and the signals they define.

Schema (docs/scenarios.md).  Tables: [simulation], [plant], [controller], [gains], [initial],
[reference], and optional [[disturbance.sine]] / [[disturbance.step]] arrays.  [plant] and
[controller] are vehicle tables (params/*.toml's [vehicle] schema); either may name a parameter
file with ``from`` (relative to the scenario) and override any of its fields, so a model mismatch
is one line.  Every error names the file, the table and the field.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from tririse.core.files import MAX_FROM_CHAIN
from tririse.core.params import ConfigError, Vehicle, read_toml, short, vehicle_from_table, vehicle_table
from tririse.core.layout import (GAIN_DEFAULTS, GAIN_FIELDS, LAW_NAMES, MAGNITUDE_MAX, MAGNITUDE_MIN, N_STATE, PAPER_OFF,
                                 REFERENCE_FIELDS, STATE, gain_violation, layout_size)

LAWS = LAW_NAMES
#: The [gains] fields of the extensions beyond the paper: (field of tri_gains, scenario key, factor
#: from the file's unit to the struct's).  Each defaults to tri_gains_default()'s; sizes are GAIN_FIELDS'.
EXTENSION_GAINS = (("envelope", "envelope", 1.0), ("tilt_max", "tilt_max_deg", math.pi / 180),
                   ("thrust_range", "thrust_range", 1.0), ("observer", "observer_rad_s", 1.0),
                   ("filter_hz", "filter_hz", 1.0), ("motor_lead", "motor_lead_s", 1.0),
                   ("servo_lag", "servo_lag_s", 1.0))
_GAIN_SIZE = {f.name: f.size for f in GAIN_FIELDS}
AXES = {"roll": 0, "pitch": 1, "yaw": 2}  # components of the body torque tau_d (x_B, y_B, z_B)
FORCE_AXES = {"x": 0, "y": 1, "z": 2}  # components of the force disturbance in {I}
#: Shapes of a force disturbance, as sim_harness.c codes them: a step from at_s; a 1 - cos gust of
#: duration_s from at_s; a sine from at_s.
FORCE_KINDS = {"step": 0, "gust": 1, "sine": 2}
REFERENCE_KINDS = ("circle", "hover", "step", "lemniscate", "waypoints")
N_REF = layout_size(REFERENCE_FIELDS)
#: A run's size is bounded, so that a typo cannot hang the simulator or exhaust memory: at most
#: MAX_STEPS controller steps (1,000 s at 1 kHz, about 0.5 GB of logged state and commands) and
#: MAX_RK4_STEPS plant steps in all.
MAX_STEPS = 1_000_000
MAX_RK4_STEPS = 10_000_000
#: [Hz] the controller rates simulated: below 1 Hz or above 100 kHz no tricopter is flown.
CONTROLLER_RATE_RANGE = (1.0, 100_000.0)
#: The reference's bounds, per component of xi_d and its derivatives: far beyond any tricopter (so
#: that no flyable path is refused), and finite in float; a path past them is a typo.
REFERENCE_LIMITS = {"position": (1e5, "m"), "velocity": (1e3, "m/s"), "acceleration": (1e4, "m/s^2"),
                    "jerk": (1e6, "m/s^3")}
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


class ScenarioError(ConfigError):
    """A scenario file that cannot be run; the message names the table and field."""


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
class Scenario:
    name: str
    duration: float  # [s]
    controller_rate: float  # [Hz]
    plant_substeps: int
    log_rate: float  # [Hz] of the CSV
    plant: Vehicle
    controller: Vehicle
    law: int
    K_xi: np.ndarray  # (3, 6)
    alpha: np.ndarray
    beta: np.ndarray
    k_s: np.ndarray
    h: np.ndarray
    extensions: dict  # tri_gains field -> np.ndarray, in the struct's units (EXTENSION_GAINS)
    x0: np.ndarray  # (12,) plant state
    reference: dict
    sines: tuple[Sine, ...]
    steps: tuple[Step, ...]
    forces: tuple[Force, ...] = ()
    effects: Effects = Effects()
    noise: Noise = Noise()

    @property
    def dt(self) -> float:
        return 1.0 / self.controller_rate

    @property
    def n_steps(self) -> int:
        return int(round(self.duration * self.controller_rate))

    def gains_vector(self) -> np.ndarray:
        """The gains in the order of derive.symbols.GAIN_FIELDS (struct tri_gains)."""
        parts = {"K_xi": self.K_xi.ravel(), "alpha": self.alpha, "beta": self.beta,
                 "k_s": self.k_s, "h": self.h, **self.extensions}
        return np.concatenate([parts[f.name] for f in GAIN_FIELDS])

    def with_law(self, law: int) -> "Scenario":
        return replace(self, law=law)

    def flown_extensions(self) -> dict:
        """The extensions' gains as tri_controller_init keeps them: with law "paper", the entries of
        core.layout.PAPER_OFF set to 0."""
        out = {k: np.array(v, float) for k, v in self.extensions.items()}
        if self.law == LAWS["paper"]:
            for name, i in PAPER_OFF:
                out[name][i] = 0.0
        return out

    def times(self) -> np.ndarray:
        """Controller sample times t_k = k dt [s], k = 0 .. n_steps - 1."""
        return np.arange(self.n_steps) * self.dt

    def reference_samples(self) -> np.ndarray:
        """(n_steps, N_REF): the reference at every controller step (REFERENCE_FIELDS order)."""
        return reference_signal(self.reference, self.times())

    def disturbance_samples(self) -> np.ndarray:
        """(2 n_steps n_sub + 1, 3): tau_d [N m] at every RK4 stage time (sim_harness.c)."""
        t = np.arange(2 * self.n_steps * self.plant_substeps + 1) * (self.dt / self.plant_substeps / 2)
        return disturbance(self.sines, self.steps, t)


def septic(tau: np.ndarray) -> list[np.ndarray]:
    """The septic smoothstep sigma(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 on [0, 1] and its
    first three derivatives: it goes from 0 to 1 with its first three derivatives zero at both ends,
    so a path of such segments between rests is C^3 (its jerk, which enters eta_d_dot, is continuous)."""
    t2, t3 = tau * tau, tau**3
    return [t2 * t2 * (35 - 84 * tau + 70 * t2 - 20 * t3), t3 * (140 - 420 * tau + 420 * t2 - 140 * t3),
            t2 * (420 - 1680 * tau + 2100 * t2 - 840 * t3), tau * (840 - 5040 * tau + 8400 * t2 - 4200 * t3)]


def waypoint_times(spec: dict) -> np.ndarray:
    """(segments, 2): the start and end [s] of each segment of a waypoints reference: the first at
    start_s, each next one hold_s after the previous ends."""
    starts, t = [], spec["start_s"]
    for duration in spec["segment_s"]:
        starts.append((t, t + duration))
        t += duration + spec["hold_s"]
    return np.array(starts).reshape(-1, 2)


def reference_signal(spec: dict, t: np.ndarray) -> np.ndarray:
    """xi_d and its first three derivatives, psi_d and psi_d_dot at times t [s], all analytic."""
    out = np.zeros((t.size, N_REF))
    kind = spec["kind"]
    out[:, 12] = math.radians(spec["psi_deg"])
    if kind == "circle":
        R, w = spec["radius_m"], spec["angular_rate_rad_s"]
        cx, cy = spec["center_m"]
        c, s = np.cos(w * t), np.sin(w * t)
        # d^n/dt^n (cos, sin)(w t) = w^n (cos, sin)(w t + n pi / 2)
        derivatives = [(c, s), (-s, c), (-c, -s), (s, -c)]
        for n, (dx, dy) in enumerate(derivatives):
            out[:, 3 * n] = R * w**n * dx + (cx if n == 0 else 0.0)
            out[:, 3 * n + 1] = R * w**n * dy + (cy if n == 0 else 0.0)
        out[:, 2] = spec["altitude_m"]
    elif kind == "lemniscate":
        # Gerono's figure-eight (x, y) = c + A (sin(w t), sin(2 w t) / 2): peak speed sqrt(2) A w,
        # at the crossing
        A = spec["amplitude_m"]
        w = spec["speed_m_s"] / (math.sqrt(2.0) * A)
        for axis, (amplitude, rate) in enumerate(((A, w), (A / 2, 2 * w))):
            for n in range(4):  # d^n/dt^n sin(w t) = w^n sin(w t + n pi / 2)
                out[:, 3 * n + axis] = amplitude * rate**n * np.sin(rate * t + n * math.pi / 2)
        out[:, 0:2] += spec["center_m"]
        out[:, 2] = spec["altitude_m"]
    elif kind == "hover":
        out[:, 0:3] = spec["position_m"]
    elif kind == "step":
        out[:, 0:3] = spec["position_m"]
        out[t >= spec["at_s"], 0:3] += spec["step_m"]
    else:  # waypoints: septic segments between rests, psi with the same profile
        points = np.column_stack([spec["waypoints_m"], np.radians(spec["yaw_deg"])])  # (x, y, z, psi)
        out[:, 0:3], out[:, 12] = points[0, :3], points[0, 3]
        for i, (t0, t1) in enumerate(waypoint_times(spec)):
            step, T = points[i + 1] - points[i], t1 - t0
            out[t >= t1, 0:3], out[t >= t1, 12] = points[i + 1, :3], points[i + 1, 3]
            inside = np.flatnonzero((t >= t0) & (t < t1))
            for n, sigma in enumerate(septic((t[inside] - t0) / T)):
                value = (points[i] if n == 0 else 0.0) + np.outer(sigma / T**n, step)
                out[inside, 3 * n:3 * n + 3] = value[:, :3]
                if n < 2:  # psi_d, psi_d_dot
                    out[inside, 12 + n] = value[:, 3]
    return out


def disturbance(sines, steps, t: np.ndarray) -> np.ndarray:
    """tau_d(t) [N m] in {B}: the sum of the sines and steps of each axis."""
    out = np.zeros((t.size, 3))
    for d in sines:
        out[:, d.axis] += d.amplitude * np.sin(2 * math.pi * d.frequency * t + d.phase)
    for d in steps:
        out[t >= d.at, d.axis] += d.amplitude
    return out


def place_position_poles(poles) -> np.ndarray:
    """K_xi = [diag(kp), diag(kd)] giving each axis of (27) with (29), e_ddot = -kd e_dot - kp e,
    the closed-loop poles (p1, p2): kp = p1 p2, kd = -(p1 + p2)."""
    poles = np.asarray(poles, float)
    return np.hstack([np.diag(poles[:, 0] * poles[:, 1]), np.diag(-(poles[:, 0] + poles[:, 1]))])


def outer_loop_eigenvalues(K_xi: np.ndarray) -> np.ndarray:
    """Eigenvalues of A_xi = A1 - B1 K_xi, Eq. (29): Hurwitz when all real parts are negative."""
    A1 = np.zeros((6, 6))
    A1[0:3, 3:6] = np.eye(3)
    B1 = np.vstack([np.zeros((3, 3)), np.eye(3)])
    return np.linalg.eigvals(A1 - B1 @ K_xi)


def condition_44_bound(s: Scenario) -> np.ndarray:
    """Right-hand side of Eq. (44) per axis for the disturbance alone, near level flight
    (Psi = I, so T_d = J^-1 tau_d): ||T_d_dot||_inf + ||T_d_ddot||_inf / beta, bounded by sums
    of amplitudes over the sines.  The reference term -eta_d''' of N_d is left out (docs/scenarios.md);
    steps are not differentiable, outside Assumption 5, and are not counted."""
    J = np.array(s.plant.J)
    rate, accel = np.zeros(3), np.zeros(3)
    for d in s.sines:
        w = 2 * math.pi * d.frequency
        rate[d.axis] += d.amplitude * w / J[d.axis]
        accel[d.axis] += d.amplitude * w * w / J[d.axis]
    return rate + accel / s.beta


def gain_warnings(s: Scenario) -> list[str]:
    """Eq. (44) checked for the scenario's disturbance: one line per axis whose h is not above the
    bound (a sufficient condition, so the run may still be fine; it is a warning, not an error)."""
    bound = condition_44_bound(s)
    return [f"[gains] h[{i}] = {s.h[i]:g} rad/s^3 does not exceed the {axis} bound {bound[i]:.3g} of Eq. (44) "
            "for this disturbance (sufficient condition, sim/scenario.py::condition_44_bound)"
            for i, axis in enumerate(AXES) if s.law != LAWS["pd"] and not s.h[i] > bound[i]]


# --- loading ---------------------------------------------------------------------------------

def _num(where, key, value, positive=False, nonneg=False) -> float:
    """A number of a scenario: finite, within +-MAGNITUDE_MAX (so that products of a few stay finite),
    and a positive one at least MAGNITUDE_MIN (so that dividing by it does too)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not abs(value) <= MAGNITUDE_MAX:
        # an int is never NaN (and math.isnan would overflow on one of 400 digits)
        if isinstance(value, int) and not isinstance(value, bool) or isinstance(value, float) and not math.isnan(value):
            raise ScenarioError(f"{where}: field '{key}' must lie within +-{MAGNITUDE_MAX:g}, got {short(value)}")
        raise ScenarioError(f"{where}: field '{key}' must be a finite number, got {short(value)}")
    if positive and value <= 0:
        raise ScenarioError(f"{where}: field '{key}' must be positive, got {value}")
    if positive and value < MAGNITUDE_MIN:
        raise ScenarioError(f"{where}: field '{key}' must be at least {MAGNITUDE_MIN:g}, got {value}")
    if nonneg and value < 0:
        raise ScenarioError(f"{where}: field '{key}' must not be negative, got {value}")
    return float(value)


def _vec(where, table, key, n, default=None, **kw) -> np.ndarray:
    if key not in table:
        if default is None:
            raise ScenarioError(f"{where}: missing field '{key}' (a list of {n} numbers)")
        return np.array(default, float)
    raw = table[key]
    if not isinstance(raw, list) or len(raw) != n:
        raise ScenarioError(f"{where}: field '{key}' must be a list of {n} numbers, got {short(raw)}")
    return np.array([_num(where, f"{key}[{i}]", x, **kw) for i, x in enumerate(raw)])


def _table(where, data, key, allowed) -> dict:
    table = data.get(key)
    if not isinstance(table, dict):
        raise ScenarioError(f"{where}: missing table [{key}]")
    unknown = sorted(set(table) - set(allowed)) if allowed is not None else []
    if unknown:
        raise ScenarioError(f"{where} [{key}]: unknown field '{unknown[0]}' (expected {', '.join(allowed)})")
    return table


def _vehicle(path: Path, data: dict, key: str) -> Vehicle:
    where = f"{path} [{key}]"
    table = data.get(key)
    if not isinstance(table, dict):
        raise ScenarioError(f"{path}: missing table [{key}]")
    table = dict(table)
    base = {}
    if "from" in table:
        name = table.pop("from")
        if not isinstance(name, str):
            raise ScenarioError(f"{where}: field 'from' must be the path of a parameter file, got {short(name)}")
        source = _resolved(where, path, name)
        try:
            base = vehicle_table(source, read_toml(source, ScenarioError), ScenarioError)
        except ScenarioError as exc:
            raise ScenarioError(f"{where}: field 'from': {exc}") from None
    return vehicle_from_table({**base, **table}, where=where)


#: The fields of each reference kind (besides kind and psi_deg).
REFERENCE_SCHEMA = {"circle": ("radius_m", "angular_rate_rad_s", "center_m", "altitude_m"),
                    "hover": ("position_m",), "step": ("position_m", "step_m", "at_s"),
                    "lemniscate": ("amplitude_m", "speed_m_s", "center_m", "altitude_m"),
                    "waypoints": ("waypoints_m", "yaw_deg", "segment_s", "hold_s", "start_s")}


def _reference(where: str, table: dict) -> dict:
    kind = table.get("kind")
    if not isinstance(kind, str) or kind not in REFERENCE_KINDS:
        raise ScenarioError(f"{where}: field 'kind' must be one of {', '.join(REFERENCE_KINDS)}, got {short(kind)}")
    allowed = ("kind", "psi_deg", *REFERENCE_SCHEMA[kind])
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ScenarioError(f"{where}: unknown field '{unknown[0]}' for kind '{kind}' (expected {', '.join(allowed)})")
    out = {"kind": kind, "psi_deg": _num(where, "psi_deg", table.get("psi_deg", 0.0))}
    if kind in ("circle", "lemniscate"):
        out["center_m"] = _vec(where, table, "center_m", 2, default=(0.0, 0.0))
        out["altitude_m"] = _num(where, "altitude_m", table.get("altitude_m"))
    if kind == "circle":
        out["radius_m"] = _num(where, "radius_m", table.get("radius_m"), positive=True)
        out["angular_rate_rad_s"] = _num(where, "angular_rate_rad_s", table.get("angular_rate_rad_s"))
    elif kind == "lemniscate":
        out["amplitude_m"] = _num(where, "amplitude_m", table.get("amplitude_m"), positive=True)
        out["speed_m_s"] = _num(where, "speed_m_s", table.get("speed_m_s"), positive=True)
    elif kind in ("hover", "step"):
        out["position_m"] = _vec(where, table, "position_m", 3)
    if kind == "step":
        out["step_m"] = _vec(where, table, "step_m", 3)
        out["at_s"] = _num(where, "at_s", table.get("at_s"), nonneg=True)
    if kind == "waypoints":
        out.update(_waypoints(where, table, out["psi_deg"]))
    _check_reference_bounds(where, out)
    return out


#: max |d^n sigma / d tau^n| on [0, 1] of the septic smoothstep, n = 0 .. 3.
_SEPTIC_PEAKS = [float(np.max(np.abs(d))) for d in septic(np.linspace(0.0, 1.0, 100_001))]


def reference_bounds(spec: dict) -> list[float]:
    """Upper bounds on |component| of xi_d and of its first three derivatives over all time, from the
    reference's parameters (analytic, so that no sample is needed)."""
    kind = spec["kind"]
    if kind == "circle":
        R, w = spec["radius_m"], abs(spec["angular_rate_rad_s"])
        return [max(float(np.max(np.abs(spec["center_m"]))) + R, abs(spec["altitude_m"])), R * w, R * w**2, R * w**3]
    if kind == "lemniscate":
        A = spec["amplitude_m"]
        w = spec["speed_m_s"] / (math.sqrt(2.0) * A)
        return [max(float(np.max(np.abs(spec["center_m"]))) + A, abs(spec["altitude_m"])),
                *(max(A * w**n, A / 2 * (2 * w)**n) for n in (1, 2, 3))]
    if kind == "hover":
        return [float(np.max(np.abs(spec["position_m"]))), 0.0, 0.0, 0.0]
    if kind == "step":
        return [float(max(np.max(np.abs(spec["position_m"])), np.max(np.abs(spec["position_m"] + spec["step_m"])))),
                0.0, 0.0, 0.0]
    points = spec["waypoints_m"]
    steps, T = np.max(np.abs(np.diff(points, axis=0)), axis=1), spec["segment_s"]
    return [float(np.max(np.abs(points))), *(float(np.max(_SEPTIC_PEAKS[n] * steps / T**n)) for n in (1, 2, 3))]


def _check_reference_bounds(where: str, spec: dict) -> None:
    for bound, (name, (limit, unit)) in zip(reference_bounds(spec), REFERENCE_LIMITS.items()):
        if not bound <= limit:
            raise ScenarioError(f"{where}: the reference's {name} reaches {bound:.3g} {unit}, beyond the {limit:g} "
                                f"{unit} tririse simulates (docs/scenarios.md#limits)")


def _waypoints(where: str, table: dict, psi_deg: float) -> dict:
    """A path through waypoints_m (yaw_deg at each, psi_deg by default): it rests at the first until
    start_s, then flies septic segments of segment_s (one for all, or one each), resting hold_s at
    each waypoint."""
    points = table.get("waypoints_m")
    if not isinstance(points, list) or len(points) < 2:
        raise ScenarioError(f"{where}: field 'waypoints_m' must be a list of at least 2 points [x, y, z], "
                            f"got {short(points)}")
    n = len(points)
    segments = table.get("segment_s")
    return {"waypoints_m": np.array([_vec(where, {f"waypoints_m[{i}]": q}, f"waypoints_m[{i}]", 3)
                                     for i, q in enumerate(points)]),
            "yaw_deg": _vec(where, table, "yaw_deg", n, default=(psi_deg,) * n),
            "segment_s": (_vec(where, table, "segment_s", n - 1, positive=True) if isinstance(segments, list)
                          else np.full(n - 1, _num(where, "segment_s", segments, positive=True))),
            "hold_s": _num(where, "hold_s", table.get("hold_s", 0.0), nonneg=True),
            "start_s": _num(where, "start_s", table.get("start_s", 0.0), nonneg=True)}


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


def _choice(where: str, entry: dict, key: str, options: dict, allowed=(), what: str = "") -> int:
    """entry[key] as its code in ``options``, after checking that entry has only the fields ``allowed``."""
    unknown = sorted(set(entry) - set(allowed)) if allowed else []
    if unknown:
        raise ScenarioError(f"{where}: unknown field '{unknown[0]}'{what} (expected {', '.join(allowed)})")
    value = entry.get(key)
    if not isinstance(value, str) or value not in options:
        raise ScenarioError(f"{where}: field '{key}' must be one of {', '.join(options)}, got {short(value)}")
    return options[value]


def _disturbances(path: Path, data: dict) -> tuple[tuple[Sine, ...], tuple[Step, ...]]:
    table = data.get("disturbance", {})
    if not isinstance(table, dict) or set(table) - {"sine", "step", "force"}:
        raise ScenarioError(f"{path} [disturbance]: only [[disturbance.sine]], [[disturbance.step]] and "
                            "[[disturbance.force]] are allowed")
    sines, steps = [], []
    for kind, allowed in (("sine", ("axis", "amplitude_Nm", "frequency_hz", "phase_deg")),
                          ("step", ("axis", "amplitude_Nm", "at_s"))):
        for i, entry in enumerate(_entries(path, data, kind)):
            where = f"{path} [[disturbance.{kind}]] #{i + 1}"
            axis = _choice(where, entry, "axis", AXES, allowed)
            amplitude = _num(where, "amplitude_Nm", entry.get("amplitude_Nm"))
            if kind == "sine":
                sines.append(Sine(axis, amplitude,
                                  _num(where, "frequency_hz", entry.get("frequency_hz"), nonneg=True),
                                  math.radians(_num(where, "phase_deg", entry.get("phase_deg", 0.0)))))
            else:
                steps.append(Step(axis, amplitude, _num(where, "at_s", entry.get("at_s"), nonneg=True)))
    return tuple(sines), tuple(steps)


def _extension_gains(where: str, gains: dict) -> dict:
    """The extensions' gains of a [gains] table, tri_gains_default()'s where absent, checked as
    tri_controller_init checks them (core.layout.GAIN_RELATIONS)."""
    out = {}
    for name, key, unit in EXTENSION_GAINS:
        n = _GAIN_SIZE[name]
        if name == "envelope":
            value = gains.get(key, bool(GAIN_DEFAULTS[name][0]))
            if not isinstance(value, bool):
                raise ScenarioError(f"{where}: field '{key}' must be true or false, got {short(value)}")
            out[name] = np.array([float(value)])
        elif n == 1:
            out[name] = np.array([_num(where, key, gains[key]) * unit if key in gains else GAIN_DEFAULTS[name][0]])
        else:
            out[name] = _vec(where, gains, key, n, default=GAIN_DEFAULTS[name]) * unit
    broken = gain_violation({k: list(v) if v.size > 1 else float(v[0]) for k, v in out.items()})
    if broken is not None:
        key = next(k for name, k, _ in EXTENSION_GAINS if name == broken.field)
        raise ScenarioError(f"{where}: field '{key}' {broken.why}")
    return out


def _forces(path: Path, data: dict) -> tuple[Force, ...]:
    fields = {"step": (), "gust": ("duration_s",), "sine": ("frequency_hz", "phase_deg")}
    out = []
    for i, entry in enumerate(_entries(path, data, "force")):
        where = f"{path} [[disturbance.force]] #{i + 1}"
        kind = entry.get("kind")
        _choice(where, entry, "kind", FORCE_KINDS)
        axis = _choice(where, entry, "axis", FORCE_AXES, ("axis", "kind", "amplitude_N", "at_s", *fields[kind]),
                       f" for kind '{kind}'")
        extra = {}
        if kind == "gust":
            extra["duration"] = _num(where, "duration_s", entry.get("duration_s"), positive=True)
        if kind == "sine":
            extra["frequency"] = _num(where, "frequency_hz", entry.get("frequency_hz"), nonneg=True)
            extra["phase"] = math.radians(_num(where, "phase_deg", entry.get("phase_deg", 0.0)))
        out.append(Force(axis, FORCE_KINDS[kind], _num(where, "amplitude_N", entry.get("amplitude_N")),
                         _num(where, "at_s", entry.get("at_s", 0.0), nonneg=True), **extra))
    return tuple(out)


def _optional_table(path: Path, data: dict, key: str, allowed) -> tuple[str, dict]:
    """(where, table) of an optional table; an absent one is empty."""
    return f"{path} [{key}]", (_table(str(path), data, key, allowed) if key in data else {})


def _effects(path: Path, data: dict, n_steps: int) -> Effects:
    """[actuators], [aerodynamics] and [sensors]' delay (below the run's n_steps): each effect 0 (off)
    where absent."""
    where, act = _optional_table(path, data, "actuators", ("motor_time_constant_s", "motor_time_constant_down_s",
                                                            "servo_rate_deg_s", "servo_time_constant_s"))
    up = _num(where, "motor_time_constant_s", act.get("motor_time_constant_s", 0.0), nonneg=True)
    out = {"motor_tau_up": up,
           "motor_tau_down": _num(where, "motor_time_constant_down_s", act.get("motor_time_constant_down_s", up),
                                  nonneg=True),
           "servo_rate": math.radians(_num(where, "servo_rate_deg_s", act.get("servo_rate_deg_s", 0.0), nonneg=True)),
           "servo_tau": _num(where, "servo_time_constant_s", act.get("servo_time_constant_s", 0.0), nonneg=True)}
    where, aero = _optional_table(path, data, "aerodynamics", ("rotor_drag_N_s_m",))
    out["rotor_drag"] = _num(where, "rotor_drag_N_s_m", aero.get("rotor_drag_N_s_m", 0.0), nonneg=True)
    where, sensors = _optional_table(path, data, "sensors", SENSOR_FIELDS)
    out["delay"] = _count(where, "delay_samples", sensors.get("delay_samples", 0))
    if out["delay"] >= n_steps:
        raise ScenarioError(f"{where}: field 'delay_samples' = {short(out['delay'])} must be below the run's "
                            f"{n_steps} controller steps (the controller would never measure the flight)")
    return Effects(**out)


def _count(where: str, key: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ScenarioError(f"{where}: field '{key}' must be a whole number >= 0, got {short(value)}")
    if value > MAGNITUDE_MAX:
        raise ScenarioError(f"{where}: field '{key}' must lie within +-{MAGNITUDE_MAX:g}, got {short(value)}")
    return value


#: [sensors] fields: the noise standard deviation of each state field (a number for its three
#: channels, or three numbers), the rate white noise is quoted at or its band limit, the seed, and
#: the delay.
NOISE_KEYS = {"position_m": "xi", "velocity_m_s": "xi_dot", "angle_rad": "eta", "gyro_rad_s": "omega_body"}
SENSOR_FIELDS = ("delay_samples", *NOISE_KEYS, "quoted_at_hz", "bandwidth_hz", "seed")


def _noise(path: Path, data: dict, rate: float) -> Noise:
    """[sensors]' noise.  White noise quoted at quoted_at_hz (default: the controller rate) keeps its
    density at the controller rate: sigma sqrt(rate / quoted_at_hz) per sample, as a sensor sampled
    faster and averaged down would give.  Band-limited noise has the sigma given."""
    where, table = _optional_table(path, data, "sensors", SENSOR_FIELDS)
    sigma = np.zeros(N_STATE)
    for key, field in NOISE_KEYS.items():
        value = table.get(key, 0.0)
        sigma[STATE[field]] = (_vec(where, table, key, 3, nonneg=True) if isinstance(value, list)
                               else _num(where, key, value, nonneg=True))
    band = _num(where, "bandwidth_hz", table.get("bandwidth_hz", 0.0), nonneg=True)
    if band >= rate / 2:
        raise ScenarioError(f"{where}: field 'bandwidth_hz' ({band:g}) must be below half the controller rate "
                            f"({rate / 2:g} Hz); leave it out for white noise")
    if "quoted_at_hz" in table:
        if band > 0:
            raise ScenarioError(f"{where}: field 'quoted_at_hz' is for white noise; band-limited noise "
                                "(bandwidth_hz) has the standard deviations given")
        sigma *= math.sqrt(rate / _num(where, "quoted_at_hz", table["quoted_at_hz"], positive=True))
    return Noise(tuple(sigma.tolist()), band, _count(where, "seed", table.get("seed", 0)))


#: Tables a scenario replaces whole when it inherits (the fields of a reference depend on its kind).
_REPLACED_TABLES = ("reference",)


class _ChainTooLong(ScenarioError):
    """A chain of ``from`` files longer than MAX_FROM_CHAIN: said once, for the first file."""


def _resolved(where: str, path: Path, name: str) -> Path:
    """The file ``name`` names, relative to the folder of ``path``."""
    try:
        return (path.parent / name).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # a symlink loop, a NUL byte
        raise ScenarioError(f"{where}: field 'from' = {short(name)} is not a usable path: {exc}") from None


def _inherit(path: Path, data: dict, seen: tuple[Path, ...] = ()) -> dict:
    """The scenario's tables on top of those of the scenario its top-level ``from`` names (relative
    to it, itself perhaps inheriting, at most MAX_FROM_CHAIN files in all): each table field by field,
    [reference] and each array of [[disturbance.*]] whole.  The base's vehicle ``from`` paths stay
    relative to the base."""
    if "from" not in data:
        return data
    name = data["from"]
    if not isinstance(name, str):
        raise ScenarioError(f"{path}: field 'from' must be the path of the scenario it builds on, got {short(name)}")
    base_path = _resolved(str(path), path, name)
    if base_path in seen or base_path == path.resolve():
        raise ScenarioError(f"{path}: field 'from' = {name!r} builds on itself through {base_path}")
    if len(seen) + 2 > MAX_FROM_CHAIN:
        raise _ChainTooLong(f"{seen[0] if seen else path}: field 'from': more than {MAX_FROM_CHAIN} scenario files "
                            f"build on each other (the {MAX_FROM_CHAIN}th is {path}), the most tririse follows")
    try:
        base = _inherit(base_path, read_toml(base_path, ScenarioError), (*seen, path.resolve()))
    except _ChainTooLong:
        raise
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: field 'from': {exc}") from None
    merged = {}
    for key, table in base.items():
        if key in ("plant", "controller") and isinstance(table, dict) and isinstance(table.get("from"), str):
            table = {**table, "from": str((base_path.parent / table["from"]).resolve())}
        merged[key] = table
    for key, value in data.items():
        if key == "from":
            continue
        if isinstance(value, dict) and isinstance(merged.get(key), dict) and key not in _REPLACED_TABLES:
            value = {**merged[key], **value}
        merged[key] = value
    return merged


def load_scenario(path: Path | str) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    data = _inherit(path, read_toml(path, ScenarioError))
    known = {"simulation", "plant", "controller", "gains", "initial", "reference", "disturbance", "actuators",
             "aerodynamics", "sensors"}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ScenarioError(f"{path}: unknown table [{unknown[0]}] (expected {', '.join(sorted(known))})")

    sim = _table(str(path), data, "simulation", ("duration_s", "controller_rate_hz", "plant_substeps", "log_rate_hz"))
    where = f"{path} [simulation]"
    duration = _num(where, "duration_s", sim.get("duration_s"), positive=True)
    rate = _num(where, "controller_rate_hz", sim.get("controller_rate_hz", 1000.0), positive=True)
    substeps = sim.get("plant_substeps", 2)
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise ScenarioError(f"{where}: field 'plant_substeps' must be a positive integer, got {short(substeps)}")
    lo, hi = CONTROLLER_RATE_RANGE
    if not lo <= rate <= hi:
        raise ScenarioError(f"{where}: field 'controller_rate_hz' = {rate:g} must lie in [{lo:g}, {hi:g}] Hz")
    log_rate = _num(where, "log_rate_hz", sim.get("log_rate_hz", 100.0), positive=True)
    if log_rate > rate:
        raise ScenarioError(f"{where}: field 'log_rate_hz' ({log_rate}) exceeds controller_rate_hz ({rate})")
    n_steps = round(duration * rate)  # finite: both are within the magnitudes _num allows
    if n_steps > MAX_STEPS:
        raise ScenarioError(f"{where}: fields 'duration_s' x 'controller_rate_hz' make {n_steps:.3g} controller steps; "
                            f"at most {MAX_STEPS:,} are simulated")
    if n_steps * substeps > MAX_RK4_STEPS:
        raise ScenarioError(f"{where}: field 'plant_substeps' = {short(substeps)} makes "
                            f"{float(min(n_steps * substeps, 10**300)):.3g} RK4 steps; "
                            f"at most {MAX_RK4_STEPS:,} are simulated")
    if n_steps < 1:
        raise ScenarioError(f"{where}: fields 'duration_s' x 'controller_rate_hz' make no controller step")

    gains = _table(str(path), data, "gains", ("law", "position_poles", "K_xi", "alpha", "beta", "k_s", "h",
                                              *(key for _, key, _ in EXTENSION_GAINS)))
    where = f"{path} [gains]"
    law = gains.get("law", "rise")
    if not isinstance(law, str) or law not in LAWS:
        raise ScenarioError(f"{where}: field 'law' must be one of {', '.join(LAWS)}, got {short(law)}")
    if ("K_xi" in gains) == ("position_poles" in gains):
        raise ScenarioError(f"{where}: give exactly one of 'K_xi' (3 rows of 6) or 'position_poles' (3 pairs)")
    if "K_xi" in gains:
        rows = gains["K_xi"]
        if not isinstance(rows, list) or len(rows) != 3:
            raise ScenarioError(f"{where}: field 'K_xi' must be 3 rows of 6 numbers")
        K_xi = np.array([_vec(where, {f"K_xi[{i}]": r}, f"K_xi[{i}]", 6) for i, r in enumerate(rows)])
    else:
        pairs = gains["position_poles"]
        if not isinstance(pairs, list) or len(pairs) != 3:
            raise ScenarioError(f"{where}: field 'position_poles' must be 3 pairs [p1, p2] (x, y, z axes)")
        K_xi = place_position_poles([_vec(where, {f"position_poles[{i}]": p}, f"position_poles[{i}]", 2)
                                     for i, p in enumerate(pairs)])
    eig = outer_loop_eigenvalues(K_xi)
    if not np.all(eig.real < 0):
        raise ScenarioError(f"{where}: A1 - B1 K_xi is not Hurwitz (Eq. 29): eigenvalues {np.round(eig, 4)}")

    extensions = _extension_gains(where, gains)

    init = _table(str(path), data, "initial", ("xi_m", "xi_dot_m_s", "eta_deg", "omega_body_deg_s"))
    where = f"{path} [initial]"
    x0 = np.concatenate([_vec(where, init, "xi_m", 3), _vec(where, init, "xi_dot_m_s", 3, default=(0, 0, 0)),
                         np.radians(_vec(where, init, "eta_deg", 3, default=(0, 0, 0))),
                         np.radians(_vec(where, init, "omega_body_deg_s", 3, default=(0, 0, 0)))])
    if abs(x0[7]) >= math.pi / 2 * 0.99:
        raise ScenarioError(f"{where}: field 'eta_deg[1]' (pitch) must be inside +-89 deg, where Phi(eta) exists")

    # the fields allowed depend on the kind: _reference checks them
    reference = _reference(f"{path} [reference]", _table(str(path), data, "reference", None))
    sines, steps = _disturbances(path, data)
    return Scenario(
        name=path.stem, duration=duration, controller_rate=rate, plant_substeps=substeps, log_rate=log_rate,
        plant=_vehicle(path, data, "plant"), controller=_vehicle(path, data, "controller"), law=LAWS[law],
        K_xi=K_xi, alpha=_vec(where := f"{path} [gains]", gains, "alpha", 3, positive=True),
        beta=_vec(where, gains, "beta", 3, positive=True), k_s=_vec(where, gains, "k_s", 3, positive=True),
        h=_vec(where, gains, "h", 3, nonneg=True), extensions=extensions, x0=x0, reference=reference, sines=sines,
        steps=steps, forces=_forces(path, data), effects=_effects(path, data, n_steps), noise=_noise(path, data, rate))
