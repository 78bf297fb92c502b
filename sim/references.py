"""A scenario's reference ([reference]): its kinds and their fields, its bounds, and the signal it
defines, xi_d with its first three derivatives, psi_d and psi_d_dot, all analytic."""
from __future__ import annotations

import math

import numpy as np

from tririse.airframes.tricopter.tables import REFERENCE_FIELDS
from tririse.core.inputs import short
from tririse.core.layout import layout_size

from .fields import ScenarioError, number, vector

REFERENCE_KINDS = ("circle", "hover", "step", "lemniscate", "waypoints")
N_REF = layout_size(REFERENCE_FIELDS)
#: The reference's bounds, per component of xi_d and its derivatives: far beyond any tricopter (so
#: that no flyable path is refused), and finite in float; a path past them is a typo.
REFERENCE_LIMITS = {"position": (1e5, "m"), "velocity": (1e3, "m/s"), "acceleration": (1e4, "m/s^2"),
                    "jerk": (1e6, "m/s^3")}
#: The fields of each reference kind (besides kind and psi_deg).
REFERENCE_SCHEMA = {"circle": ("radius_m", "angular_rate_rad_s", "center_m", "altitude_m"),
                    "hover": ("position_m",), "step": ("position_m", "step_m", "at_s"),
                    "lemniscate": ("amplitude_m", "speed_m_s", "center_m", "altitude_m"),
                    "waypoints": ("waypoints_m", "yaw_deg", "segment_s", "hold_s", "start_s")}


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


def load_reference(where: str, table: dict) -> dict:
    kind = table.get("kind")
    if not isinstance(kind, str) or kind not in REFERENCE_KINDS:
        raise ScenarioError(f"{where}: field 'kind' must be one of {', '.join(REFERENCE_KINDS)}, got {short(kind)}")
    allowed = ("kind", "psi_deg", *REFERENCE_SCHEMA[kind])
    unknown = sorted(set(table) - set(allowed))
    if unknown:
        raise ScenarioError(f"{where}: unknown field '{unknown[0]}' for kind '{kind}' (expected {', '.join(allowed)})")
    out = {"kind": kind, "psi_deg": number(where, "psi_deg", table.get("psi_deg", 0.0))}
    if kind in ("circle", "lemniscate"):
        out["center_m"] = vector(where, table, "center_m", 2, default=(0.0, 0.0))
        out["altitude_m"] = number(where, "altitude_m", table.get("altitude_m"))
    if kind == "circle":
        out["radius_m"] = number(where, "radius_m", table.get("radius_m"), positive=True)
        out["angular_rate_rad_s"] = number(where, "angular_rate_rad_s", table.get("angular_rate_rad_s"))
    elif kind == "lemniscate":
        out["amplitude_m"] = number(where, "amplitude_m", table.get("amplitude_m"), positive=True)
        out["speed_m_s"] = number(where, "speed_m_s", table.get("speed_m_s"), positive=True)
    elif kind in ("hover", "step"):
        out["position_m"] = vector(where, table, "position_m", 3)
    if kind == "step":
        out["step_m"] = vector(where, table, "step_m", 3)
        out["at_s"] = number(where, "at_s", table.get("at_s"), nonneg=True)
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
    for bound, (name, (limit, unit)) in zip(reference_bounds(spec), REFERENCE_LIMITS.items(), strict=True):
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
    return {"waypoints_m": np.array([vector(where, {f"waypoints_m[{i}]": q}, f"waypoints_m[{i}]", 3)
                                     for i, q in enumerate(points)]),
            "yaw_deg": vector(where, table, "yaw_deg", n, default=(psi_deg,) * n),
            "segment_s": (vector(where, table, "segment_s", n - 1, positive=True) if isinstance(segments, list)
                          else np.full(n - 1, number(where, "segment_s", segments, positive=True))),
            "hold_s": number(where, "hold_s", table.get("hold_s", 0.0), nonneg=True),
            "start_s": number(where, "start_s", table.get("start_s", 0.0), nonneg=True)}
