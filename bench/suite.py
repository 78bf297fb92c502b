"""The scenario suite (`tririse suite`): every case of scenarios/suite/ and the paper's experiment,
flown with the default controller (RISE with every extension of tri_gains_default), the paper's law
exactly and PD, and judged against the bounds of docs/scenarios.md.  A benchmark, not a test: it
measures, and its table is the README's."""
from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import asdict, dataclass

import numpy as np

from tririse.core import paths
from tririse.sim import metrics, plots
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import LAWS, load_scenario

#: The laws flown, in the tables' order: the default controller first.
SUITE_LAWS = ("rise", "paper", "pd")
DEFAULT_LAW = "rise"


@dataclass(frozen=True)
class Case:
    """One scenario of the suite and the bounds the default controller must keep in it (None: not
    judged): true attitude error [deg] after 5 s and over the whole run, position error [m] after
    10 s and RMS over the run, RMS command rates [N/s], [deg/s].  Every case must also keep metrics.flight_limits."""

    file: str  # relative to the scenarios package
    late_deg: float | None = None
    peak_deg: float | None = None
    position_m: float | None = None
    position_rms_m: float | None = None
    motor_rate_N_s: float | None = None
    servo_rate_deg_s: float | None = None

    @property
    def name(self) -> str:
        return self.file.rsplit("/", 1)[-1].removesuffix(".toml")


SUITE: tuple[Case, ...] = (
    Case("paper.toml", late_deg=1.0),
    Case("suite/hover.toml", late_deg=1.0),
    Case("suite/figure_eight_1ms.toml", late_deg=1.0),
    Case("suite/figure_eight_3ms.toml", late_deg=1.0),
    Case("suite/figure_eight_tilt.toml", late_deg=1.0, position_m=0.25),
    Case("suite/step_5m.toml"),
    Case("suite/yaw_90deg.toml"),
    Case("suite/yaw_180deg.toml"),
    Case("suite/climb_5m.toml", peak_deg=5.0),
    Case("suite/descent_5m.toml", peak_deg=5.0),
    Case("suite/descent_free_fall.toml", position_m=0.25),
    Case("suite/wind_1N.toml", late_deg=1.0, position_m=0.25),
    Case("suite/gust_2N.toml", peak_deg=3.0),
    Case("suite/turbulence.toml", late_deg=1.5, position_rms_m=0.10),
    Case("suite/mass_plus_20.toml", late_deg=1.0, position_m=0.25),
    Case("suite/mass_minus_20.toml", late_deg=1.0, position_m=0.25),
    Case("suite/motor_lag_20ms.toml", late_deg=1.0),
    Case("suite/motor_lag_35ms.toml", late_deg=1.0),
    Case("suite/motor_lag_50ms.toml", late_deg=2.0),
    Case("suite/rate_250hz.toml", late_deg=1.0),
    Case("suite/noise_1khz.toml", late_deg=1.0),
    Case("suite/sensors_250hz.toml", late_deg=0.7),
    Case("suite/combined.toml", late_deg=1.0, motor_rate_N_s=10.0, servo_rate_deg_s=100.0),
)

#: (bound of Case, metrics.json key, what the table calls it)
_BOUNDS = (("late_deg", "true_attitude_error_max_deg_after_5s", "attitude after 5 s"),
           ("peak_deg", "true_attitude_error_max_deg", "attitude peak"),
           ("position_m", "position_error_max_after_10s_m", "position after 10 s"),
           ("position_rms_m", "position_error_rms_m", "position RMS"),
           ("motor_rate_N_s", "motor_command_rate_rms_N_s", "motor rate"),
           ("servo_rate_deg_s", "servo_command_rate_rms_deg_s", "servo rate"))


def judge(case: Case, m: dict) -> list[str]:
    """What the default controller missed in ``case``: the flight limits, then each bound exceeded."""
    misses = metrics.flight_limits(m)
    for bound, key, what in _BOUNDS:
        limit = getattr(case, bound)
        if limit is not None and (m[key] is None or m[key] > limit):
            misses.append(f"{what} {m[key]:.3g} > {limit:g}" if m[key] is not None else f"{what}: not flown")
    return misses


def run(harness: Harness, say: Callable[[str], None]) -> dict:
    """Fly every case with every law: {"cases": [{case, bounds, by_law: {law: metrics}, misses}]}."""
    out = []
    for i, case in enumerate(SUITE):
        s = load_scenario(paths.SCENARIOS / case.file)
        by_law = {}
        for law in SUITE_LAWS:
            variant = s.with_law(LAWS[law])
            by_law[law] = metrics.compute(variant, harness.run(variant))
        misses = judge(case, by_law[DEFAULT_LAW])
        say(f"  [{i + 1:>2}/{len(SUITE)}] {case.name:<20} "
            + ("meets its bounds" if not misses else "MISSES: " + "; ".join(misses)))
        out.append({"case": case.name, "file": case.file, "bounds": {k: v for k, v in asdict(case).items()
                                                                       if k != "file" and v is not None},
                    "by_law": by_law, "misses": misses})
    return {"laws": list(SUITE_LAWS), "cases": out}


def _cell(x, spec=".3f") -> str:
    return "n/a" if x is None else format(x, spec)


def _bound(value, limit, spec=".3f") -> str:
    """The value, bold when it exceeds its bound; the bound in parentheses."""
    if limit is None:
        return _cell(value, spec)
    text = _cell(value, spec)
    return (f"**{text}**" if value is None or value > limit else text) + f" (≤ {limit:g})"


def table(result: dict) -> str:
    """Markdown: the default controller case by case against its bounds, then the three laws side by side."""
    lines = ["| case | attitude after 5 s [°] | attitude peak [°] | position after 10 s [m] | position RMS [m] | "
             "tilt max [°] | motor rate RMS [N/s] | servo rate RMS [°/s] | saturated [%] | phase margin roll [°] | "
             "bounds |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for row in result["cases"]:
        m, b = row["by_law"][DEFAULT_LAW], row["bounds"]
        lines.append(
            f"| {row['case']} | {_bound(m['true_attitude_error_max_deg_after_5s'], b.get('late_deg'))} | "
            f"{_bound(m['true_attitude_error_max_deg'], b.get('peak_deg'), '.2f')} | "
            f"{_bound(m['position_error_max_after_10s_m'], b.get('position_m'))} | "
            f"{_bound(m['position_error_rms_m'], b.get('position_rms_m'))} | {_cell(m['tilt_max_deg'], '.1f')} | "
            f"{_bound(m['motor_command_rate_rms_N_s'], b.get('motor_rate_N_s'), '.2f')} | "
            f"{_bound(m['servo_command_rate_rms_deg_s'], b.get('servo_rate_deg_s'), '.1f')} | "
            f"{_cell(m['saturated_fraction'] and 100 * m['saturated_fraction'], '.2f')} | "
            f"{_cell(m['linear_margins']['roll']['phase_margin_deg'], '.1f')} | "
            + ("met" if not row["misses"] else "**missed**: " + "; ".join(row["misses"])) + " |")
    lines += ["", "| case | "
              + " | ".join(f"{law.upper()} after 5 s / peak [°], refused steps" for law in result["laws"])
              + " |", "|---|" + "---|" * len(result["laws"])]
    for row in result["cases"]:
        cells = []
        for law in result["laws"]:
            m = row["by_law"][law]
            refused = sum(m["failed_steps"].values())
            state = "" if m["completed"] else ", stopped"
            cells.append(f"{_cell(m['true_attitude_error_max_deg_after_5s'], '.3g')} / "
                         f"{_cell(m['true_attitude_error_max_deg'], '.3g')}, {refused}{state}")
        lines.append(f"| {row['case']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def outputs(result: dict) -> dict[str, str | bytes]:
    """suite.json, suite.md and the figure suite.png (codegen.writer writes them)."""
    names = [row["case"] for row in result["cases"]]
    late = {law: np.array([row["by_law"][law]["true_attitude_error_max_deg_after_5s"] or np.nan
                           for row in result["cases"]]) for law in result["laws"]}
    peak = {law: np.array([row["by_law"][law]["true_attitude_error_max_deg"] or np.nan for row in result["cases"]])
            for law in result["laws"]}
    bounds = [row["bounds"].get("late_deg") for row in result["cases"]]
    return {"suite.json": json.dumps(result, indent=1) + "\n",
            "suite.md": "# The scenario suite\n\n" + table(result),
            "suite.png": plots.suite_bars(names, late, peak, bounds,
                                          "True attitude error per case: after 5 s (bars) and peak (markers)")}
