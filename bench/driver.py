"""The benchmark's driver (templates/bench.in.c): rendered with every implementation, built at -O2, and
run for agreement, timing and callgrind's instruction counts; and the numpy reference timed by timeit."""
from __future__ import annotations

import re
import statistics
import timeit
from collections.abc import Callable
from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.vehicle import Vehicle, load_vehicle
from tririse.codegen.outputs import render
from tririse.core.paths import DEFAULT_PARAMS
from tririse.derive.symbols import PARAMS
from tririse.toolchain.tools import CompilerMissing, run_tool
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import Controller

from .alternatives import SympyC, symforce_sources
from .cases import ALLOCATE_CASES, STEP_CASES

REPEATS, CALLS = 15, 20_000
CALLGRIND_CALLS = 2_000


def _c_array(name: str, values) -> str:
    return f"static double {name}[{len(values)}] = {{{', '.join(repr(float(v)) for v in values)}}};"



TEMPLATE = Path(__file__).parent / "templates" / "bench.in.c"


def _driver(specs, inputs, sympy_c: str, symforce_names=(), step=None) -> str:
    """bench.c (templates/bench.in.c): each function wrapped in a noinline bench_<impl>_<name>(n) running
    it n times, and tri_controller_step on the paper's state."""
    functions = []
    for spec in specs:
        ins = [f"in_{spec.name}_{a.name}" for a in spec.inputs]
        outs = [f"out_{spec.name}_{a.name}" for a in spec.outputs]
        c_args = ["&P"]
        for a, name in zip(spec.inputs, ins, strict=True):
            c_args.append(f"({a.struct} *){name}" if a.struct else (f"{name}[0]" if a.scalar else name))
        c_args += [f"&{name}_s" if a.struct else name for a, name in zip(spec.outputs, outs, strict=True)]
        functions.append({
            "name": spec.name, "outputs": spec.outputs, "first_out": outs[0],
            "input_arrays": [_c_array(name, val) for name, val in zip(ins, inputs[spec.name], strict=True)],
            "perturb": f"{ins[0]}[0] += 1e-12;" if ins else "", "c_args": ", ".join(c_args),
            "flat_args": ", ".join(ins + outs), "symforce": spec.name in symforce_names,
            "sf_params": ", ".join(["const double *p", *(f"const double *{a.name}" for a in spec.inputs),
                                    *(f"double *{a.name}" for a in spec.outputs)]),
            "dump": " ".join(f'for (i = 0; i < {a.size}; ++i) printf(" %.17g", out_{spec.name}_{a.name}[i]);'
                             for a in spec.outputs)})
    table = [f'{{"{impl}_{s.name}", bench_{impl}_{s.name}, dump_{s.name}}}' for s in specs
             for impl in ("c", "sympy", *(("symforce",) if s.name in symforce_names else ()))]
    table.append('{"c_controller_restore", bench_c_controller_restore, dump_controller_restore}')
    table += [f'{{"c_{c.name}", bench_c_{c.name}, dump_{c.name}}}' for c in (*STEP_CASES, *ALLOCATE_CASES)]
    arrays = [_c_array(f"step_{k}", step[key]) for k, key in (("p", "p"), ("g", "gains"), ("y", "y"), ("r", "r"))]
    arrays += [_c_array(f"step_y_{c.name}", c.measurement(step["y"])) for c in STEP_CASES]
    travel = load_vehicle(DEFAULT_PARAMS).delta_max  # tri_params_default's, the driver's P
    allocate = [{"name": c.name, "wrench": _c_array(f"alloc_w_{c.name}", c.wrench),
                 "lo": repr(c.window[0] if c.window else -travel),
                 "hi": repr(c.window[1] if c.window else travel)} for c in ALLOCATE_CASES]
    return render(TEMPLATE, sympy_c=sympy_c, functions=functions, p_vec=_c_array("p_vec", [0.0] * len(PARAMS)),
                  step_arrays=arrays, step_cases=STEP_CASES, allocate_cases=allocate, table=table)


EIGEN = Path("/usr/include/eigen3")


def build(generated_dir: Path, build_dir: Path, specs, inputs, step) -> tuple[Path, dict[str, int]]:
    """The driver with the generated C, sympy's C and SymForce's C++, all at -O2."""
    if not (EIGEN / "Eigen" / "Core").exists():
        raise CompilerMissing("SymForce's C++ needs Eigen, which is not installed "
                              "(Debian: apt-get install libeigen3-dev)")
    sympy_c = "\n".join(SympyC().function(s) for s in specs)
    sf_cpp, sf_ops = symforce_sources(specs, build_dir)
    (build_dir / "bench.c").write_text(_driver(specs, inputs, sympy_c, tuple(sf_ops), step))
    (build_dir / "symforce.cc").write_text(sf_cpp)
    objs = []
    for src, compiler, std in (("bench.c", "gcc", "-std=c99"), ("symforce.cc", "g++", "-std=c++17")):
        obj = build_dir / f"{src}.o"
        run_tool([compiler, std, "-O2", "-w", f"-I{generated_dir}", f"-I{EIGEN}", f"-I{build_dir}", "-c",
                  build_dir / src, "-o", obj])
        objs.append(obj)
    gen = build_dir / "tricopter.o"
    run_tool(["gcc", "-std=c99", "-O2", "-c", Path(generated_dir) / "tricopter.c", "-o", gen])
    exe = build_dir / "bench"
    run_tool(["g++", *objs, gen, "-o", exe, "-lm"])
    return exe, sf_ops


def agreement(exe: Path) -> dict[str, float]:
    """Worst |alt - generated| / (1 + |generated|) of each alternative's outputs on the bench inputs
    (each call nudges its first input by 1e-12, so up to ~1e-11 is the nudge, not a disagreement)."""
    out = run_tool([exe, "0", "1"]).stdout
    values = {line.split()[0]: np.array([float(v) for v in line.split()[1:]]) for line in out.splitlines()}
    worst = {}
    for name, v in values.items():
        impl, fn = name.split("_", 1)
        if impl != "c" and f"c_{fn}" in values:
            ref_v = values[f"c_{fn}"]
            worst[name] = float(np.max(np.abs(v - ref_v) / (1 + np.abs(ref_v))))
    return worst


def time_c(exe: Path) -> dict[str, float]:
    out = run_tool([exe, CALLS, REPEATS]).stdout
    return {name: float(ns) for name, ns in (line.split() for line in out.splitlines())}


def callgrind(exe: Path, build_dir: Path, names) -> dict[str, float]:
    """Instructions per call (inclusive of libm) of each bench_<impl>_<name>, under callgrind."""
    out_file = build_dir / "callgrind.out"
    run_tool(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out_file}", exe, CALLGRIND_CALLS, "1"])
    report = run_tool(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out_file]).stdout
    per_call = {}
    for line in report.splitlines():
        m = re.match(r"\s*([\d,]+)\s.*:bench_(c|sympy|symforce)_(\w+)\s", line)
        if m:
            calls = CALLGRIND_CALLS * 2  # the warm-up and the one repeat
            per_call[f"{m.group(2)}_{m.group(3)}"] = int(m.group(1).replace(",", "")) / calls
    return {n: per_call.get(n) for n in names}


def time_numpy(vehicle: Vehicle, inputs) -> dict[str, float]:
    p = np.array(vehicle.vector())
    cases: dict[str, Callable[[], object]] = {
        "rotation": lambda: oracle.rotation(inputs["rotation"][0]),
        "mass_matrix": lambda: oracle.mass_matrix(p, inputs["mass_matrix"][0]),
        "coriolis": lambda: oracle.coriolis(p, *inputs["coriolis"]),
        "wrench": lambda: oracle.wrench(p, inputs["wrench"][0], inputs["wrench"][1][0]),
        "wrench_inverse": lambda: oracle.wrench_inverse(p, inputs["wrench_inverse"][0]),
        "dynamics": lambda: oracle.dynamics(p, inputs["dynamics"][0], inputs["dynamics"][1],
                                         inputs["dynamics"][2][0], inputs["dynamics"][3]),
    }
    gains, y, r = inputs["controller_update"][0:3]
    ctl = Controller(p, gains)
    cases["controller_update"] = lambda: ctl.step(y, r, 1e-3)
    out = {}
    for name, fn in cases.items():
        number = 200
        runs = timeit.repeat(fn, number=number, repeat=7)
        out[name] = statistics.median(runs) / number * 1e9
    return out
