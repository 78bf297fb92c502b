"""The embedded target (``tririse embedded``): generated/ in single precision, cross-compiled for the
Cortex-M4F, sized, stack-measured, checked by cppcheck, and run processor-in-the-loop on QEMU's
mps2-an386 against the double reference, with the cost of every public function's calls; and the float
controller in the closed loop.  The builds are in embedded_build, the PIL inputs in embedded_cases,
what is read from the builds and runs in embedded_measure; this module makes the report."""
from __future__ import annotations

import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.sim.scenario import Scenario

# CROSS_FLAGS, TOLERANCE and measured_functions are unused here (noqa: F401): the report of `tririse embedded`
# (cli) quotes them from this module
from tririse.verify.checks.embedded_build import (
    CROSS_FLAGS,  # noqa: F401
    build_host,
    build_plugin,
    build_target,
    cross_compile,
)
from tririse.verify.checks.embedded_cases import CONTROLLERS, make_cases
from tririse.verify.checks.embedded_measure import (
    REFILL_CYCLES,
    TOLERANCE,  # noqa: F401
    Call,
    PilResult,
    cppcheck,
    double_helpers,
    measured_functions,  # noqa: F401
    parse,
    parse_cost,
    run_host,
    run_qemu,
    section_sizes,
    static_stack,
    undefined_symbols,
)

#: The clock the table's times are for (an STM32F4's 168 MHz).
CLOCK_MHZ = 168.0


def _row(function: str, calls: list[Call], cases: str) -> dict:
    insns = np.array([c.instructions for c in calls])
    cycles = np.array([c.cycles for c in calls])
    worst = calls[int(np.argmax(cycles))]
    return {"function": function, "cases": cases, "calls": len(calls),
            "instructions_typical": int(np.median(insns)), "instructions_worst": int(insns.max()),
            "cycles_typical": int(np.median(cycles)), "cycles_worst": int(cycles.max()),
            "us_worst_at_168MHz": float(cycles.max() / CLOCK_MHZ), "worst_status": worst.status,
            "worst_saturation": worst.saturation}


def cost_table(calls: list[Call], step_law=()) -> list[dict]:
    """One row per public function (typical = median over its calls, worst = the maximum), and the
    controller step split into unsaturated, saturated and refused steps, and the steps with the
    servo-aware allocation on (``step_law``: cost_inputs' controller of each sampled step case)."""
    from tririse.airframes.tricopter.tables import STATUS_CODES

    by: dict[str, list[Call]] = {}
    for c in calls:
        by.setdefault(c.function, []).append(c)
    rows = [_row(name, group, "sampled inputs") for name, group in by.items()]
    step = by.get("tri_controller_step", [])
    names = {code.value: code.name for code in STATUS_CODES}
    aware = lambda c: c.case < len(step_law) and step_law[c.case] == CONTROLLERS.index("servo_lag")  # noqa: E731
    for label, keep in (("unsaturated", lambda c: c.status == 0 and c.saturation == 0 and not aware(c)),
                        ("saturated", lambda c: c.status == 0 and c.saturation != 0 and not aware(c)),
                        ("refused", lambda c: c.status != 0),
                        ("servo_lag 30 ms", aware)):
        group = [c for c in step if keep(c)]
        if group:
            row = _row("tri_controller_step", group, label)
            if label == "refused":
                row["statuses"] = sorted({names[c.status] for c in group})
            rows.append(row)
    return rows


def markdown_rows(cost: list[dict]) -> list[str]:
    """The README's cost table, a line per row of ``cost_table`` (the figures are deterministic: the plugin counts
    instructions and the model prices them, so a test compares the README with a fresh run)."""
    label = {"sampled inputs": "all sampled", "refused": "refused (every status)"}
    def cells(r: dict) -> list[str]:
        return [f"`{r['function']}`", label.get(r["cases"], r["cases"]), f"{r['calls']:,}",
                f"{r['instructions_typical']:,}", f"{r['instructions_worst']:,}", f"{r['cycles_typical']:,}",
                f"{r['cycles_worst']:,}", f"{r['us_worst_at_168MHz']:.1f}"]

    return ["| " + " | ".join(cells(r)) + " |" for r in cost]


@dataclass(frozen=True)
class EmbeddedReport:
    """What ``run`` found: the object's symbols and sizes, both PIL runs, the static stack, and the
    float controller's closed loop (sim.metrics) with the paper's claims it misses."""

    undefined: set[str]
    double_helpers: set[str]
    sizes: dict[str, int]
    target: PilResult
    host: PilResult
    stack: dict[str, dict]
    closed_loop: dict
    failures: list[str]
    cost: list[dict]  # cost_table of the target run

    def summary(self) -> dict:
        """What a JSON report holds: sizes, stacks, the PIL errors, the cost table, the closed loop's failures."""
        return {"sizes": self.sizes, "double_helpers": sorted(self.double_helpers),
                "pil_worst_error": self.target.worst, "host_float_worst_error": self.host.worst,
                "stack_measured": self.target.stack, "stack_static": self.stack, "cost": self.cost,
                "timing_model": {"clock_MHz": CLOCK_MHZ, "wait_states": 0, "taken_branch_refill_cycles": REFILL_CYCLES,
                                 "source": "verify/pil/m4_timing.c"},
                "closed_loop_failures": self.failures, "ok": self.ok}

    @property
    def ok(self) -> bool:
        return not self.double_helpers and self.target.ok and self.host.ok and not self.failures


def run(generated_dir: Path, vehicle: Vehicle, scenario: Scenario,
        progress: Callable[[str], None] = lambda msg: None) -> EmbeddedReport:
    """Every embedded check (``tririse embedded``): the cross build and its symbols, size and stack,
    cppcheck, PIL on QEMU and on the host, and the float controller in the paper's closed loop."""
    from tririse.sim import metrics
    from tririse.sim.closed_loop import Harness

    with tempfile.TemporaryDirectory(prefix="tririse-arm-") as tmp:
        tmp = Path(tmp)
        obj = cross_compile(generated_dir, tmp / "lib")
        cppcheck(generated_dir)
        cases = make_cases(vehicle, scenario, Harness(generated_dir).run(scenario))
        progress(f"processor in the loop on qemu-system-arm -M mps2-an386 ({cases.y.shape[0]} controller steps, "
                 f"{len(cases.model['p'])} cases per model function), instructions counted by the plugin "
                 f"verify/pil/insn_count.c ({len(cases.cost['step_y']) + len(cases.cost['flight_y'])} step inputs) ...")
        output = run_qemu(build_target(generated_dir, tmp / "pil", cases), plugin=build_plugin(tmp / "plugin"))
        target = parse(output.partition("plugin\n")[0], cases)
        cost = cost_table(parse_cost(output), cases.cost["step_law"])
        host = parse(run_host(build_host(generated_dir, tmp / "host", cases)), cases)
        undefined, helpers, sizes, stack = undefined_symbols(obj), double_helpers(obj), section_sizes(obj), \
            static_stack(obj)
    progress(f"float controller, double plant, closed loop of {scenario.name} ...")
    m = metrics.compute(scenario, Harness(generated_dir, controller="float").run(scenario))
    return EmbeddedReport(undefined, helpers, sizes, target, host, stack, m, metrics.passes_paper_claims(m), cost)
