"""Figures of merit of a closed-loop run (metrics.json), defined in docs/scenarios.md."""
from __future__ import annotations

import numpy as np

from tririse.airframes.tricopter.tables import LAW_NAMES, SATURATION_BITS, STATUS_CODES
from tririse.core.angles import wrap_angle
from tririse.core.layout import STATE

from .closed_loop import Run
from .margins import margins
from .scenario import Scenario, condition_44_bound

ATTITUDE_BAND_DEG = 1.0  # the paper's +-1 deg (Sec. IV)
ATTITUDE_FROM_S = 5.0  # "converge ... within 5 seconds"
POSITION_FROM_S = 10.0


def position_error(run: Run) -> np.ndarray:
    """xi(t_k) - xi_d(t_k) [m], (n, 3)."""
    return run.x[:-1, STATE["xi"]] - run.reference[:, 0:3]


def true_attitude_error(run: Run) -> np.ndarray:
    """eta(t_k) - eta_d(t_k) [rad] of the plant's true attitude, yaw wrapped to [-pi, pi] as Eq. (18)
    wraps the controller's e, (n, 3): the same as e when the controller measures the state exactly."""
    e = run.x[:-1, STATE["eta"]] - run.field("eta_d")
    e[:, 2] = wrap_angle(e[:, 2])
    return e


def tilt(run: Run) -> np.ndarray:
    """The angle [rad] between z_B and z_I, acos(cos phi cos theta), of each state flown after a step."""
    eta = run.x[1:, STATE["eta"]]
    return np.arccos(np.clip(np.cos(eta[:, 0]) * np.cos(eta[:, 1]), -1.0, 1.0))


def settle_time(t: np.ndarray, error: np.ndarray, band: float) -> float | None:
    """First time from which |error| stays within band on every axis; None if it never does."""
    if t.size == 0:
        return None  # nothing was flown
    outside = np.flatnonzero(np.max(np.abs(error), axis=1) > band)
    if outside.size == 0:
        return 0.0
    last = outside[-1]
    return None if last + 1 >= t.size else float(t[last + 1])


def _rms(a: np.ndarray) -> float | None:
    return float(np.sqrt(np.mean(np.square(a)))) if a.size else None


def _max(a: np.ndarray) -> float | None:
    return float(np.max(np.abs(a))) if a.size else None


def _per_axis(fn, a: np.ndarray) -> dict[str, float | None]:
    return {axis: fn(a[:, i]) for i, axis in enumerate(("roll", "pitch", "yaw"))}


_STATUS_NAME = {c.value: f"TRI_{c.name}" for c in STATUS_CODES}


def _extreme(fn, a: np.ndarray) -> float | None:
    return float(fn(a)) if a.size else None


def _rate_rms(a: np.ndarray, dt: float) -> float | None:
    """RMS of the step-to-step rate of change of a command, over all its channels."""
    return _rms(np.diff(a, axis=0) / dt) if len(a) > 1 else None


def compute(s: Scenario, run: Run) -> dict:
    """metrics.json: attitude errors in deg, positions in m, thrusts in N, the servo in deg, each
    computed over the steps that were flown and nothing else (``run`` holds only those); whether the
    run completed, and how many of its steps failed, by status.  ``attitude_error_*`` is the error
    the controller computes from what it measures; ``true_attitude_error_*`` the plant's."""
    t = run.t
    e_deg, true_deg = np.degrees(run.field("e")), np.degrees(true_attitude_error(run))
    late = t >= ATTITUDE_FROM_S
    e_pos = np.linalg.norm(position_error(run), axis=1)
    f, delta = run.field("f"), run.field("delta")[:, 0]
    finite = bool(np.all(np.isfinite(run.x)) and np.all(np.isfinite(run.command)))
    axes = ("roll", "pitch", "yaw")
    codes, counts = np.unique(run.statuses[run.statuses != 0], return_counts=True)
    sat = run.saturation if run.saturation is not None else np.zeros(t.size, int)
    flown = s.flown_extensions()
    envelope = flown["envelope"][0] > 0
    return {
        "scenario": s.name,
        "law": next(name for name, code in LAW_NAMES.items() if code == s.law),
        "status": run.status,
        "completed": run.completed,
        "steps_flown": int(t.size),
        "steps_planned": run.planned,
        "stopped_at_s": None if run.completed else float(t.size * s.dt),
        "failed_steps": {_STATUS_NAME[int(c)]: int(n) for c, n in zip(codes, counts, strict=True)},
        "init_status": _STATUS_NAME[run.init_status],
        "all_finite": finite,
        "attitude_error_max_deg_after_5s": _max(e_deg[late]),
        "attitude_error_rms_deg_after_5s": _rms(e_deg[late]),
        "attitude_error_max_deg_after_5s_per_axis": _per_axis(_max, e_deg[late]),
        "attitude_error_rms_deg_after_5s_per_axis": _per_axis(_rms, e_deg[late]),
        "attitude_settle_time_s": settle_time(t, e_deg, ATTITUDE_BAND_DEG),
        "true_attitude_error_max_deg": _max(true_deg),
        "true_attitude_error_max_deg_after_5s": _max(true_deg[late]),
        "true_attitude_error_rms_deg_after_5s": _rms(true_deg[late]),
        "tilt_max_deg": _extreme(lambda a: np.degrees(np.max(a)), tilt(run)),
        "tilt_limit_deg": float(np.degrees(flown["tilt_max"][0])) if envelope else None,
        "position_error_rms_m": _rms(e_pos),
        "position_error_max_after_10s_m": _max(e_pos[t >= POSITION_FROM_S]),
        "servo_delta_max_deg": _extreme(lambda a: np.degrees(np.max(np.abs(a))), delta),
        "servo_angle_max_deg": _extreme(lambda a: np.degrees(np.max(np.abs(a))), run.servo)
        if run.servo is not None else None,
        "servo_limit_deg": float(np.degrees(s.controller.delta_max)),
        "motor_thrust_min_N": _extreme(np.min, f),
        "motor_thrust_max_N": _extreme(np.max, f),
        "motor_thrust_limits_N": [s.controller.f_min, s.controller.f_max],
        "motor_command_rate_rms_N_s": _rate_rms(f, s.dt),
        "servo_command_rate_rms_deg_s": _rate_rms(np.degrees(delta), s.dt),
        "saturated_fraction": float(np.mean(sat != 0)) if t.size else None,
        "saturated_fraction_by_bit": {f"TRI_{c.name}": float(np.mean(sat & c.value != 0)) if t.size else None
                                      for c in SATURATION_BITS},
        "linear_margins": margins(s),
        "condition_44_bound_rad_s3": dict(zip(axes, condition_44_bound(s).tolist(), strict=True)),
        "h_rad_s3": dict(zip(axes, s.h_eta.tolist(), strict=True)),
    }


def flight_limits(m: dict) -> list[str]:
    """What a flight must keep whatever the law, as failures (empty when all hold): every planned
    step flown and none refused, everything finite, the tilt within the envelope's tilt_max (when
    it is on), the servo within +-delta_max and the motor thrusts within [f_min, f_max]."""
    failures = []
    if not m["completed"]:
        failures.append(f"the run stopped at t = {m['stopped_at_s']:g} s ({m['steps_flown']} of {m['steps_planned']} "
                        f"steps flown; init: {m['init_status']})")
    if m["failed_steps"]:
        failures.append("failed steps: " + ", ".join(f"{n} x {code}" for code, n in m["failed_steps"].items()))
    if not m["all_finite"]:
        failures.append("non-finite values")
    slack = 1e-9  # [deg], [N]: a limit met exactly is within it
    if m["tilt_limit_deg"] is not None and m["tilt_max_deg"] is not None \
            and m["tilt_max_deg"] > m["tilt_limit_deg"] + slack:
        failures.append(f"tilt {m['tilt_max_deg']:.2f} deg > tilt_max {m['tilt_limit_deg']:g} deg")
    for key in ("servo_delta_max_deg", "servo_angle_max_deg"):
        if m[key] is not None and m[key] > m["servo_limit_deg"] + slack:
            failures.append(f"servo angle {m[key]:.2f} deg outside +-{m['servo_limit_deg']:g} deg")
    lo, hi = m["motor_thrust_limits_N"]
    if m["motor_thrust_min_N"] is not None \
            and not lo - slack <= m["motor_thrust_min_N"] <= m["motor_thrust_max_N"] <= hi + slack:
        failures.append(f"motor thrusts {m['motor_thrust_min_N']:.3f} .. {m['motor_thrust_max_N']:.3f} N outside "
                        f"[{lo:g}, {hi:g}] N")
    return failures


def passes_paper_claims(m: dict) -> list[str]:
    """What Sec. IV reports, as failures (empty when all hold): the flight limits, and the true
    attitude error within +-1 deg from 5 s, |delta| <= 20 deg and every motor thrust positive."""
    failures = flight_limits(m)
    if m["true_attitude_error_max_deg_after_5s"] is None:
        failures.append("the run is shorter than 5 s")
    elif m["true_attitude_error_max_deg_after_5s"] > ATTITUDE_BAND_DEG:
        failures.append(f"attitude error {m['true_attitude_error_max_deg_after_5s']:.3f} deg > 1 deg after 5 s")
    if m["servo_delta_max_deg"] is not None and m["servo_delta_max_deg"] > 20.0:
        failures.append(f"servo angle {m['servo_delta_max_deg']:.2f} deg outside +-20 deg")
    if m["motor_thrust_min_N"] is not None and m["motor_thrust_min_N"] <= 0.0:
        failures.append(f"motor thrust {m['motor_thrust_min_N']:.3f} N not positive")
    return failures
