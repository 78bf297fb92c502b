"""`tririse simulate` and `tririse compare`: run a scenario with the generated C in the loop and
render its outputs (metrics.json, timeseries.csv, figures) as {file name: text or bytes};
codegen.writer writes them."""
from __future__ import annotations

import json
from collections.abc import Callable

import numpy as np

from tririse.core.layout import STATE

from . import metrics, plots
from .closed_loop import Harness, Run
from .scenario import LAWS, Scenario

_LAW_NAME = {v: k for k, v in LAWS.items()}


def timeseries_csv(s: Scenario, run: Run) -> str:
    """The run at log_rate_hz: time, position and reference, attitude and reference [deg], errors,
    commands and disturbance."""
    every = max(1, int(round(s.controller_rate / s.log_rate)))
    idx = np.arange(0, run.t.size, every)
    cols = {"t_s": run.t}
    for i, a in enumerate("xyz"):
        cols[f"{a}_m"] = run.x[:-1, STATE["xi"]][:, i]
        cols[f"{a}_d_m"] = run.reference[:, i]
    eta, eta_d, e = np.degrees(run.x[:-1, STATE["eta"]]), np.degrees(run.field("eta_d")), np.degrees(run.field("e"))
    for i, a in enumerate(("phi", "theta", "psi")):
        cols[f"{a}_deg"], cols[f"{a}_d_deg"], cols[f"e_{a}_deg"] = eta[:, i], eta_d[:, i], e[:, i]
    f = run.field("f")
    for i in range(3):
        cols[f"f{i + 1}_N"] = f[:, i]
    cols["delta_deg"] = np.degrees(run.field("delta")[:, 0])
    cols["T_N"] = run.field("T")[:, 0]
    for i, a in enumerate(("phi", "theta", "psi")):
        cols[f"tau_{a}_Nm"] = run.field("tau")[:, i]
    for i, a in enumerate(("x", "y", "z")):
        cols[f"tau_d_{a}_Nm"] = run.tau_d[:, i]
    lines = [",".join(cols)]
    table = np.column_stack([c[idx] for c in cols.values()])
    lines += [",".join(f"{v:.9g}" for v in row) for row in table]
    return "\n".join(lines) + "\n"


def run_outputs(s: Scenario, run: Run, m: dict) -> dict[str, str | bytes]:
    label = f"{s.name} ({_LAW_NAME[s.law].upper()})"
    return {
        "metrics.json": json.dumps(m, indent=2) + "\n",
        "timeseries.csv": timeseries_csv(s, run),
        "attitude_errors.png": plots.attitude_errors(run, f"Attitude errors, {label}"),
        "position_errors.png": plots.position_errors(run, f"Position errors, {label}"),
        "control_inputs.png": plots.control_inputs(run, f"Rotor thrusts and servo angle, {label}"),
        "trajectory_3d.png": plots.trajectory_3d(run, f"Trajectory, {label}"),
    }


def simulate(s: Scenario, harness: Harness, say: Callable[[str], None]) -> tuple[dict, dict[str, str | bytes]]:
    say(f"  closed loop: {s.duration:g} s at {s.controller_rate:g} Hz, RK4 x{s.plant_substeps}, "
        f"{_LAW_NAME[s.law].upper()} ...")
    run = harness.run(s)
    m = metrics.compute(s, run)
    say("  metrics and figures ...")
    return m, run_outputs(s, run, m)


def _degrees(x: float | None) -> str:
    """A table cell: the angle, or n/a for a figure the run did not fly (shorter than 5 s)."""
    return "n/a" if x is None else f"{x:.4f}°"


def comparison_table(by_law: dict[str, dict]) -> str:
    """Markdown: RMS and maximum attitude error per axis after 5 s, one row per law (n/a where the
    run did not fly past 5 s)."""
    lines = ["| law | RMS roll | RMS pitch | RMS yaw | max roll | max pitch | max yaw | max any |",
             "|---|---|---|---|---|---|---|---|"]
    for law, m in by_law.items():
        rms, mx = m["attitude_error_rms_deg_after_5s_per_axis"], m["attitude_error_max_deg_after_5s_per_axis"]
        cells = [_degrees(per_axis[a]) for per_axis in (rms, mx) for a in ("roll", "pitch", "yaw")]
        lines.append(f"| {law.upper()} | "
                     + " | ".join([*cells, _degrees(m["attitude_error_max_deg_after_5s"])]) + " |")
    return "\n".join(lines) + "\n"


def compare(s: Scenario, harness: Harness, say: Callable[[str], None]) -> tuple[dict, dict[str, str | bytes]]:
    """The scenario with each law (RISE with the extensions of its gains, PD with them, the paper's
    controller exactly), same everything else."""
    files, by_law, runs = {}, {}, {}
    for name, law in LAWS.items():
        variant = s.with_law(law)
        say(f"  {name.upper()}: closed loop ...")
        run = harness.run(variant)
        by_law[name] = metrics.compute(variant, run)
        runs[name.upper()] = run
        files.update({f"{name}/{k}": v for k, v in run_outputs(variant, run, by_law[name]).items()})
    table = comparison_table(by_law)
    files["comparison.md"] = (f"# {s.name}: RISE, PD and the paper's law\n\nAttitude error after "
                              f"{metrics.ATTITUDE_FROM_S:g} s, same disturbance and gains; RISE and PD with the "
                              f"extensions of the gains (envelope, observer, measurement filter, motor lead, side "
                              f"force), PAPER without.\n\n{table}")
    files["attitude_by_law.png"] = plots.comparison(runs, f"Attitude errors, {s.name}: RISE, PD and the paper's law")
    return by_law, files
