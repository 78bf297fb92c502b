"""The servo-aware allocation against the servo-unaware one (`tririse servo`): the suite's 90 deg heading
turn (scenarios/suite/yaw_90deg.toml) flown with a tail servo that lags its command (first order, no faster
than the vehicle's delta_rate_max) by the default controller, with servo_lag = 0 (thrusts for the commanded
angle) and with servo_lag set (thrusts for the estimated angle, tri_controller_step): the servo's own time
constant, and wrong ones.  A benchmark, not a test: it measures, and its table is the README's.

Each row gives the peak true attitude error per axis [deg] and the peak height error [cm] from the turn's
start on, and the runs' statuses; a run that failed says so, and no figure is computed past its last
flown step (the Run holds only the steps flown).
"""
from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from tririse.core import paths
from tririse.sim import metrics, plots
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import load_scenario

CASE = "suite/yaw_90deg.toml"
#: (the servo's time constant, the controller's servo_lag) [s] flown: each lag unaware and aware of
#: itself, then a model of a servo that has no lag, and models half and twice the servo's.
RUNS = ((0.0, 0.0), (0.020, 0.0), (0.020, 0.020), (0.035, 0.0), (0.035, 0.035), (0.050, 0.0), (0.050, 0.050),
        (0.0, 0.050), (0.050, 0.025), (0.050, 0.100))
#: The figure's servo lag [s]: the largest, where the difference is plainest.
FIGURE_LAG_S = 0.050
#: Errors are measured from here on [s]: the turn starts at 2 s (yaw_90deg.toml).
FROM_S = 2.0
#: The figure's end [s]: the turn's transient is over by then.
FIGURE_UNTIL_S = 6.0


def _variant(base, lag: float, model: float):
    """The case with a servo of time constant lag [s] at the vehicle's slew rate, and the controller's
    servo_lag = model [s]."""
    extensions = dict(base.extensions)
    extensions["servo_lag"] = np.array([model])
    effects = replace(base.effects, servo_tau=lag, servo_rate=base.plant.delta_rate_max if lag > 0 else 0.0)
    return replace(base, effects=effects, extensions=extensions)


def _label(lag: float, model: float) -> str:
    servo = "ideal servo" if lag == 0 else f"{1e3 * lag:.0f} ms servo"
    return servo + (", unaware" if model == 0 else
                    (", aware" if model == lag else f", modelled as {1e3 * model:.0f} ms"))


def _figures_of(s, run) -> dict:
    """Peak |error| from FROM_S on, over the steps flown: roll, pitch, yaw [deg], height [cm]."""
    window = run.t >= FROM_S  # run holds only the steps flown
    e = np.degrees(np.abs(metrics.true_attitude_error(run)[window]))
    z = 100.0 * np.abs(metrics.position_error(run)[window, 2])
    peak = lambda a: float(a.max()) if a.size else None  # noqa: E731
    m = metrics.compute(s, run)
    return {"roll_peak_deg": peak(e[:, 0]), "pitch_peak_deg": peak(e[:, 1]), "yaw_peak_deg": peak(e[:, 2]),
            "height_peak_cm": peak(z), "completed": m["completed"], "failed_steps": m["failed_steps"],
            "saturated_fraction": m["saturated_fraction"]}


def run(harness: Harness, say: Callable[[str], None]) -> tuple[dict, dict]:
    """Fly every (servo lag, model) of RUNS: ({"rows": [...]}, the runs of the figure: the ideal servo, and
    FIGURE_LAG_S unaware and aware)."""
    base = load_scenario(paths.SCENARIOS / CASE)
    rows, traces = [], {}
    for lag, model in RUNS:
        s = _variant(base, lag, model)
        flight = harness.run(s)
        m = _figures_of(s, flight)
        if (lag, model) in ((0.0, 0.0), (FIGURE_LAG_S, 0.0), (FIGURE_LAG_S, FIGURE_LAG_S)):
            traces[_label(lag, model)] = flight
        say(f"  {_label(lag, model):<32} roll {m['roll_peak_deg']:.3f}, pitch {m['pitch_peak_deg']:.3f}, "
            f"yaw {m['yaw_peak_deg']:.3f} deg" + ("" if m["completed"] else "; STOPPED"))
        rows.append({"servo_lag_s": lag, "model_lag_s": model, **m})
    return {"case": CASE, "from_s": FROM_S, "servo_rate_deg_s": float(np.degrees(base.plant.delta_rate_max)),
            "rows": rows}, traces


def _cell(x, spec=".3f") -> str:
    return "n/a" if x is None else format(x, spec)


def table(result: dict) -> str:
    """Markdown: one row per (servo lag, the controller's model of it)."""
    lines = ["| servo lag [ms] | controller's servo_lag [ms] | roll peak [°] | pitch peak [°] | yaw peak [°] | "
             "height peak [cm] | saturated [%] | flown |", "|---|---|---|---|---|---|---|---|"]
    for m in result["rows"]:
        refused = sum(m["failed_steps"].values())
        flown = ("all" if m["completed"] else "**stopped**") + (f", {refused} refused" if refused else "")
        model = "0 (unaware)" if m["model_lag_s"] == 0 else f"{1e3 * m['model_lag_s']:.0f}" + (
            " (aware)" if m["model_lag_s"] == m["servo_lag_s"] else "")
        lines.append(f"| {1e3 * m['servo_lag_s']:.0f} | {model} | {_cell(m['roll_peak_deg'])} | "
                     f"{_cell(m['pitch_peak_deg'])} | {_cell(m['yaw_peak_deg'])} | "
                     f"{_cell(m['height_peak_cm'], '.2f')} | "
                     f"{_cell(m['saturated_fraction'] and 100 * m['saturated_fraction'], '.2f')} | {flown} |")
    return "\n".join(lines) + "\n"


def outputs(result: dict, traces: dict) -> dict[str, str | bytes]:
    """servo.json, servo.md and the figure servo.png (codegen.writer writes them)."""
    return {"servo.json": json.dumps(result, indent=1) + "\n",
            "servo.md": "# The servo-aware allocation\n\n" + table(result),
            "servo.png": plots.servo_comparison(traces, (FROM_S, FIGURE_UNTIL_S),
                                                f"90 deg heading turn, true attitude error "
                                                f"({1e3 * FIGURE_LAG_S:.0f} ms servo at "
                                                f"{result['servo_rate_deg_s']:.0f} deg/s)")}
