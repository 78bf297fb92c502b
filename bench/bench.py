"""`tririse bench`: the generated C against the alternatives a user would pick, measured side by
side in one run.  A benchmark, not a test: nothing here asserts a time.

For every function of derive.model / derive.controller:
- the generated C (gcc -O2), ns per call: median over REPEATS runs of a timed loop, after warm-up;
- sympy's own C generation of the same expressions: sympy.cse and its C99 printer, compiled into
  the same driver with the same flags (the controller's staged bindings are emitted stage by stage);
- the numpy reference (verify/oracle/), ns per call by timeit;
- SymForce's C++ (symforce from PyPI, sympy as its symbolic API, the same expressions) for the
  model functions, called through extern "C" wrappers, and its "Total ops";
- instructions per call of every C version under valgrind --tool=callgrind (inclusive, libm
  included), which does not depend on the machine's load;
- CasADi's operation counts.
"""
from __future__ import annotations

import importlib.util
import os
import re
import shutil
import statistics
import tempfile
import timeit
from collections.abc import Callable
from pathlib import Path

from tririse.airframes.tricopter.vehicle import Vehicle, load_vehicle
from tririse.codegen.c_printer import n_operations
from tririse.codegen.generate import all_functions, casadi_function
from tririse.core.inputs import InputError
from tririse.toolchain.tools import run_tool
from tririse.verify.oracle.controller import Controller

from .cases import ALLOCATE_CASES, STEP_CASES, allocate_rows, check_step_cases, function_inputs, step_inputs, step_rows
from .driver import CALLS, REPEATS, agreement, build, callgrind, time_c, time_numpy

#: Functions compared, with the numpy reference of each.
COMPARED = ("rotation", "mass_matrix", "coriolis", "wrench", "wrench_inverse", "dynamics", "controller_update")


def regeneration_seconds(params: Path, repeats: int = 2) -> dict[str, float]:
    """Wall time of `tririse generate` in a new process: cold (an empty cache and folder, so it
    derives and checks the paper), again with nothing changed (it reuses the cached generation), and
    for a new vehicle (m 1 % heavier: it derives, and reads the errata table from the cache)."""
    import sys
    import time

    from tririse.core.inputs import read_toml

    out = {}
    with tempfile.TemporaryDirectory(prefix="tririse-regen-") as tmp:
        target = Path(tmp) / "generated"
        env = {**os.environ, "TRIRISE_CACHE": str(Path(tmp) / "cache")}
        heavier = Path(tmp) / "heavier.toml"
        mass = read_toml(Path(params))["vehicle"]["m"]
        heavier.write_text(re.sub(r"^m = \S+", f"m = {1.01 * mass!r}", Path(params).read_text(), count=1,
                                  flags=re.MULTILINE))
        for label, file in (("cold", params), ("unchanged", params), ("new_vehicle", heavier)):
            t0 = time.perf_counter()
            run_tool([sys.executable, "-m", "tririse.cli", "generate", "--params", file, "--out", target], env=env)
            out[f"regenerate_{label}_s"] = time.perf_counter() - t0
    return out


def simulation_speed(generated_dir: Path, scenario_path: Path, repeats: int = 5) -> dict[str, float]:
    """Simulated seconds per wall-clock second of a scenario's closed loop with the C in the loop
    (median of repeats, the harness already compiled; signal generation included)."""
    import time

    from tririse.sim.closed_loop import Harness
    from tririse.sim.scenario import load_scenario

    s = load_scenario(scenario_path)
    harness = Harness(generated_dir)
    harness.run(s)  # warm-up
    walls = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        harness.run(s)
        walls.append(time.perf_counter() - t0)
    wall = statistics.median(walls)
    return {"scenario": s.name, "simulated_s": s.duration, "wall_s": wall, "real_time_factor": s.duration / wall}


def montecarlo_scaling(generated_dir: Path, scenario_path: Path, n: int = 1000, workers: int = 2) -> dict[str, float]:
    """A campaign of n runs of a scenario: serially in this process (its harness compiled first, not
    timed) against a local Dask cluster of ``workers`` processes (cluster start and the workers'
    compiles included), and the serial pass's time inside the C closed loop alone."""
    import time

    from tririse.sim import montecarlo
    from tririse.sim.scenario import load_scenario

    s = load_scenario(scenario_path)
    sources = {name: (Path(generated_dir) / name).read_text(encoding="utf-8") for name in montecarlo.SOURCES}
    harness = montecarlo._harness(sources)
    montecarlo.run_batch(sources, s, 0, range(2), montecarlo.Perturbation())  # warm-up
    c_before, t0 = harness.c_seconds, time.perf_counter()
    serial = montecarlo.run_batch(sources, s, 0, range(n), montecarlo.Perturbation())
    serial_s, c_s = time.perf_counter() - t0, harness.c_seconds - c_before
    t0 = time.perf_counter()
    parallel = montecarlo.campaign(generated_dir, s, n, seed=0, workers=workers)
    parallel_s = time.perf_counter() - t0
    if serial != parallel:
        raise RuntimeError("the campaign on the cluster and the serial pass disagree")
    return {"scenario": s.name, "runs": n, "workers": workers, "serial_s": serial_s, "cluster_s": parallel_s,
            "c_loop_s": c_s, "speedup": serial_s / parallel_s, "per_run_over_c_loop": serial_s / c_s}


def run(generated_dir: Path, vehicle: Vehicle, say: Callable[[str], None]) -> dict:
    """Every measurement of the benchmark, as a JSON-ready dict."""
    specs = [s for s in all_functions() if s.name in COMPARED]
    inputs = function_inputs(vehicle, specs)
    with tempfile.TemporaryDirectory(prefix="tririse-bench-") as tmp:
        tmp = Path(tmp)
        say("  building the driver: generated C and sympy's C99 printer over sympy.cse ...")
        step = step_inputs(Path(generated_dir).resolve())
        exe, sf_ops = build(Path(generated_dir).resolve(), tmp, specs, inputs, step)
        agree = agreement(exe)
        check_step_cases(exe)
        bad = {k: v for k, v in agree.items() if not v < 1e-9}
        if bad:
            raise RuntimeError(f"an alternative computes something else than the generated C: {bad}")
        say(f"  the alternatives agree with the generated C to {max(agree.values()):.1e}")
        say(f"  timing C: {REPEATS} repeats of {CALLS} calls, median ...")
        c_ns = time_c(exe)
        say("  counting instructions under callgrind ...")
        names = [f"{impl}_{s.name}" for s in specs for impl in ("c", "sympy", "symforce")]
        names += ["c_controller_restore"] + [f"c_{c.name}" for c in (*STEP_CASES, *ALLOCATE_CASES)]
        ir = callgrind(exe, tmp, names) if shutil.which("valgrind") else {n: None for n in names}
    say("  timing the numpy reference ...")
    np_ns = time_numpy(vehicle, inputs)
    rows = []
    for spec in specs:
        fn = casadi_function(spec)
        rows.append({
            "function": f"tri_{spec.name}",
            "generated_ns": c_ns[f"c_{spec.name}"], "sympy_c_ns": c_ns[f"sympy_{spec.name}"],
            "numpy_ns": np_ns[spec.name],
            "speedup_vs_sympy_c": c_ns[f"sympy_{spec.name}"] / c_ns[f"c_{spec.name}"],
            "speedup_vs_numpy": np_ns[spec.name] / c_ns[f"c_{spec.name}"],
            "generated_instructions_per_call": ir[f"c_{spec.name}"],
            "sympy_c_instructions_per_call": ir[f"sympy_{spec.name}"],
            "casadi_n_instructions": fn.n_instructions(),
            "casadi_operations": n_operations(fn),
            "symforce_ns": c_ns.get(f"symforce_{spec.name}"),
            "speedup_vs_symforce": (c_ns[f"symforce_{spec.name}"] / c_ns[f"c_{spec.name}"]
                                    if f"symforce_{spec.name}" in c_ns else None),
            "symforce_instructions_per_call": ir.get(f"symforce_{spec.name}"),
            "symforce_total_ops": sf_ops.get(spec.name),
        })
    ctl = Controller(step["p"], step["gains"])
    ctl.step(step["y"], step["r"], 1e-3)
    numpy_step = statistics.median(timeit.repeat(lambda: ctl.step(step["y"], step["r"], 1e-3), number=200,
                                                 repeat=7)) / 200 * 1e9
    rows += step_rows(c_ns, ir, numpy_step) + allocate_rows(c_ns, ir)
    return {"functions": rows, "agreement_with_generated": agree}


#: The modules of the '[bench]' extra: SymForce, and Dask for the Monte Carlo timing.
EXTRAS = ("symforce", "dask")


def report(generated_dir: Path, params: Path, scenario: Path, say: Callable[[str], None]) -> dict:
    """The report of `tririse bench`, as bench.json holds it: every measurement of run(), and the
    regeneration, simulation and Monte Carlo timings of ``scenario``.  Without the extra, an InputError
    naming what is missing, before anything is measured."""
    missing = [m for m in EXTRAS if importlib.util.find_spec(m) is None]
    if missing:
        raise InputError(f"bench: {' and '.join(missing)} not installed; install the bench extra:  pip install "
                         "'tririse[bench]'  (in a checkout:  .venv/bin/pip install -e '.[bench]', or  make bench)")
    say("benchmark (medians; ratios measured side by side in this run) ...")
    result = run(generated_dir, load_vehicle(params), say)
    say("  regeneration, cold and unchanged (new processes) ...")
    result["regeneration"] = regeneration_seconds(params)
    say("  closed-loop simulation speed ...")
    result["simulation"] = simulation_speed(generated_dir, scenario)
    say("  Monte Carlo: 1000 runs serially, then on a local cluster of 2 processes ...")
    result["montecarlo"] = montecarlo_scaling(generated_dir, scenario)
    return result
