"""The embedded target: generated/ in single precision, cross-compiled for the Cortex-M4F, sized,
stack-measured, and run processor-in-the-loop on QEMU's mps2-an386 against the double reference.

- ``cross_compile``: arm-none-eabi-gcc with CROSS_FLAGS (-Werror, -Wdouble-promotion,
  -Wfloat-conversion), -fstack-usage and -fcallgraph-info=su.
- ``double_helpers``: the undefined symbols of the object that would mean double arithmetic.
- ``section_sizes`` (arm-none-eabi-size) and ``static_stack`` (each public function's frame plus its
  deepest callee within the library; calls into libm are listed, not sized).
- ``build_target`` / ``run_qemu`` and ``build_host`` / ``run_host``: verify/pil/pil_main.c with the
  inputs of ``Cases`` compiled in, run on QEMU (or on the host in float); it prints output bits and
  the stack depth of each public function measured by painting the stack, libm included; ``parse``
  compares them with the double reference.
- ``build_plugin`` / ``run_qemu(..., plugin)`` / ``parse_cost``: the same program run with the QEMU
  plugin verify/pil/insn_count.c, which counts the instructions of every public function's calls on
  the emulated Cortex-M4F and their cycles under the timing model of verify/pil/m4_timing.c (Cortex-M4
  TRM timings at zero wait states, a taken branch's refill M4_REFILL = 2 cycles); ``cost_table``.
- ``run``: all of it, and the float controller in the closed loop (``tririse embedded``).
"""
from __future__ import annotations

import re
import subprocess
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from tririse.codegen.c_printer import MATH_FUNCTIONS
from tririse.codegen.outputs import render
from tririse.core.params import Vehicle
from tririse.core.layout import COMMAND_FIELDS, GAIN_FIELDS, PARAM_FIELDS, REFERENCE_FIELDS, STATE_FIELDS

from tririse.verify.oracle import model as oracle
from tririse.verify.bindings.clib import STRICT_FLAGS, find_compiler
from tririse.verify.oracle.controller import Controller
from tririse.verify.checks.equivalence import Sampler, relative_error
from tririse.sim.scenario import Scenario

PIL_DIR = Path(__file__).parents[1] / "pil"  # verify/pil: C sources of the checks
CPU_FLAGS = ("-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard")
CROSS_FLAGS = (*STRICT_FLAGS, *CPU_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", "-Wdouble-promotion",
               "-Wfloat-conversion", "-Wconversion", "-ffunction-sections", "-fdata-sections")
#: Float <math.h> functions the library may call: those the printer may emit (codegen.c_printer).
FLOAT_MATH = {f"{n}f" for n in MATH_FUNCTIONS}
#: The float-against-double tolerance of the PIL comparison, |c - ref| / (1 + |ref|).
TOLERANCE = 1e-4
QEMU = ("qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
        "-semihosting-config", "enable=on,target=native")


@cache
def measured_functions() -> tuple[str, ...]:
    """The public functions the PIL program measures (its MEASURE("tri_...") calls), in its order."""
    return tuple(re.findall(r'MEASURE\("(tri_\w+)"', (PIL_DIR / "pil_main.c").read_text(encoding="utf-8")))


def _run(cmd, **kw) -> str:
    find_compiler(cmd[0])  # names the missing tool and its Debian package
    proc = subprocess.run(list(map(str, cmd)), capture_output=True, text=True, **kw)
    if proc.returncode:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc.stdout + proc.stderr


def cross_compile(generated_dir: Path, build: Path, source: Path | None = None) -> Path:
    """An object for the Cortex-M4F of ``source`` (default tricopter.c), with generated/ on the
    include path; its .su and .ci files land beside it."""
    build.mkdir(parents=True, exist_ok=True)
    source = Path(source or Path(generated_dir) / "tricopter.c").resolve()
    obj = (build / source.name).with_suffix(".o").resolve()
    _run(["arm-none-eabi-gcc", *CROSS_FLAGS, "-fstack-usage", "-fcallgraph-info=su",
          f"-I{Path(generated_dir).resolve()}", "-c", source, "-o", obj], cwd=build)
    return obj


def undefined_symbols(obj: Path) -> set[str]:
    """Undefined symbols of an object or archive (whose member headers end in ':')."""
    return {w for w in _run(["arm-none-eabi-nm", "-u", obj]).split() if w != "U" and not w.endswith(":")}


#: What else the object may reference: struct assignment compiles to memcpy.
LIBC = {"memcpy", "memset"}


def double_helpers(obj: Path) -> set[str]:
    """Undefined symbols other than float maths and memcpy: __aeabi_d* (double soft-float),
    __aeabi_f2d, double sin/cos/..., or anything else unexpected."""
    return {s for s in undefined_symbols(obj) if s not in FLOAT_MATH | LIBC}


def section_sizes(obj: Path) -> dict[str, int]:
    """.text, .data, .bss [bytes] of the object (arm-none-eabi-size, Berkeley format)."""
    lines = _run(["arm-none-eabi-size", obj]).splitlines()
    text, data, bss = (int(x) for x in lines[1].split()[:3])
    return {"text": text, "data": data, "bss": bss}


def static_stack(obj: Path) -> dict[str, dict]:
    """Per public function: its own frame, the worst over its callees inside the library, and the
    external functions (libm) it calls, from gcc's -fcallgraph-info=su output (.ci, VCG)."""
    ci = obj.with_suffix(".ci").read_text()
    frames, edges = {}, {}
    for title, label in re.findall(r'node: \{ title: "([^"]+)" label: "([^"]*)"', ci):
        size = re.search(r"(\d+) bytes", label)
        frames[title] = int(size.group(1)) if size else None
    for src, dst in re.findall(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"', ci):
        edges.setdefault(src, set()).add(dst)

    def worst(fn, seen=()):
        own = frames.get(fn)
        if own is None:
            return 0, {fn}
        deepest, external = 0, set()
        for callee in edges.get(fn, ()):
            if callee in seen:
                raise RuntimeError(f"recursion through {callee}: no static stack bound")
            d, ext = worst(callee, (*seen, fn))
            deepest, external = max(deepest, d), external | ext
        return own + deepest, external

    out = {}
    for fn in measured_functions():
        total, external = worst(fn)
        out[fn] = {"frame": frames[fn], "worst_in_library": total, "calls_external": sorted(external)}
    return out


CPPCHECK = ("cppcheck", "--enable=warning,style,performance,portability", "--std=c99", "--error-exitcode=1",
            "--inline-suppr", "-q")


def cppcheck(generated_dir: Path) -> None:
    """cppcheck on tricopter.c in double and in float; raises with its findings unless both are clean.

    One configuration per run: left to check both in one run, cppcheck 2.10's cross-function
    array check sizes a tri_real[3] argument as float and indexes it as double (a false
    ctuArrayIndex)."""
    for config in ("-UTRI_SINGLE_PRECISION", "-DTRI_SINGLE_PRECISION"):
        _run([*CPPCHECK, config, Path(generated_dir) / "tricopter.c"])


# --- processor in the loop ---------------------------------------------------------------------

def _f32(x) -> np.ndarray:
    """Rounded to float, back in double: the value the target actually sees."""
    return np.asarray(x, np.float32).astype(np.float64)


def _lit(x: float) -> str:
    x = float(np.float32(x))
    if not np.isfinite(x):
        return "NAN" if np.isnan(x) else ("INFINITY" if x > 0 else "-INFINITY")  # <math.h>, pil_cases.in.h
    return x.hex() + "f"


def _init(fields, vector) -> str:
    """C99 designated initializer of a layout struct."""
    parts, i = [], 0
    for f in fields:
        vals = [_lit(v) for v in vector[i:i + f.size]]
        parts.append(f".{f.name} = " + (vals[0] if f.size == 1 else "{" + ", ".join(vals) + "}"))
        i += f.size
    return "{" + ", ".join(parts) + "}"


def _array(name: str, rows, width: int | None) -> str:
    if width is None:
        return f"static const tri_real {name}[{len(rows)}] = {{{', '.join(_lit(v) for v in rows)}}};"
    body = ",\n  ".join("{" + ", ".join(_lit(v) for v in row) + "}" for row in rows)
    return f"static const tri_real {name}[{len(rows)}][{width}] = {{\n  {body}}};"


@dataclass
class Cases:
    """Inputs of the PIL program, float-rounded, and what the double reference says of them; and the
    inputs of its cost measurement (tri_allocate's demands and windows, the step's states)."""

    model: dict[str, np.ndarray]
    params: np.ndarray
    gains: np.ndarray
    law: int
    y: np.ndarray
    r: np.ndarray
    dt: np.ndarray
    cost: dict[str, np.ndarray]

    def header(self) -> str:
        """pil_cases.h, from verify/pil/pil_cases.in.h."""
        m = self.model
        return render(PIL_DIR / "pil_cases.in.h",
                      model_params=[_init(PARAM_FIELDS, p) for p in m["p"]],
                      model_arrays=[_array(f"MODEL_{key.upper()}", m[key], width) for key, width in (
                          ("eta", 3), ("eta_dot", 3), ("f", 3), ("delta", None), ("w", 4), ("x", 12), ("tau_d", 3))],
                      params=_init(PARAM_FIELDS, self.params), gains=_init(GAIN_FIELDS, self.gains), law=self.law,
                      measurements=[_init(STATE_FIELDS, y) for y in self.y],
                      references=[_init(REFERENCE_FIELDS, r) for r in self.r],
                      dt=_array("CTRL_DT", self.dt, None), command_fields=COMMAND_FIELDS,
                      alloc_w=self.cost["alloc_w"],
                      alloc_arrays="\n".join([_array("ALLOC_W", self.cost["alloc_w"], 4),
                                              _array("ALLOC_LO", self.cost["alloc_lo"], None),
                                              _array("ALLOC_HI", self.cost["alloc_hi"], None)]),
                      step_y=[_init(STATE_FIELDS, y) for y in self.cost["step_y"]],
                      step_r=[_init(REFERENCE_FIELDS, r) for r in self.cost["step_r"]],
                      step_dt=_array("STEP_DT", self.cost["step_dt"], None),
                      step_law=[str(int(x)) for x in self.cost["step_law"]], controllers=CONTROLLERS,
                      flight_y=[_init(STATE_FIELDS, y) for y in self.cost["flight_y"]],
                      flight_r=[_init(REFERENCE_FIELDS, r) for r in self.cost["flight_r"]])

    def reference(self) -> dict[str, list[np.ndarray]]:
        """The double reference's outputs, in the order the PIL program prints them."""
        m, out = self.model, {}
        for i in range(len(m["p"])):
            p = m["p"][i]
            rows = {
                "tri_rotation": oracle.rotation(m["eta"][i]).ravel(),
                "tri_mass_matrix": oracle.mass_matrix(p, m["eta"][i]).ravel(),
                "tri_coriolis": oracle.coriolis(p, m["eta"][i], m["eta_dot"][i]).ravel(),
                "tri_wrench": oracle.wrench(p, m["f"][i], m["delta"][i]),
                "tri_wrench_inverse": np.append(*oracle.wrench_inverse(p, m["w"][i])),
                "tri_dynamics": oracle.dynamics(p, m["x"][i], m["f"][i], m["delta"][i], m["tau_d"][i]),
                "tri_rotor_forces": np.concatenate(oracle.force_torque(p, m["f"][i], m["delta"][i])),
                "tri_rigid_body": oracle.rigid_body(p, m["x"][i], m["f"][i], m["tau_d"][i]),
            }
            for k, v in rows.items():
                out.setdefault(k, []).append(np.asarray(v, float))
        ctl = Controller(self.params, self.gains, self.law)
        for y, r, dt in zip(self.y, self.r, self.dt):
            cmd = ctl.step(y, r, dt)
            out.setdefault("tri_controller_step", []).append(
                np.concatenate([np.ravel(cmd[f.name]) for f in COMMAND_FIELDS]))
        return out


def make_cases(vehicle: Vehicle, scenario: Scenario, flight, n_model: int = 200, n_steps: int = 300,
               seed: int = 0) -> Cases:
    """Model inputs as tririse verify draws them; a controller run of n_steps with the scenario's
    parameters and gains on measurements scattered around its start and its reference; and the cost
    measurement's inputs (cost_inputs), with the first COST_FLIGHT steps of ``flight``, the scenario's
    closed loop (a sim.closed_loop.Run)."""
    s = Sampler(vehicle, seed)
    model = {"p": [], "eta": [], "eta_dot": [], "f": [], "delta": [], "w": [], "x": [], "tau_d": []}
    for _ in range(n_model):
        p, f, delta = s.params(), s.thrusts(), s.delta()
        model["p"].append(p)
        model["eta"].append(s.eta())
        model["eta_dot"].append(s.rates())
        model["f"].append(f)
        model["delta"].append(delta)
        model["w"].append(oracle.wrench(p, f, delta))
        model["x"].append(s.state())
        model["tau_d"].append(s.tau_d())
    model = {k: _f32(v) for k, v in model.items()}
    refs = scenario.reference_samples()[:n_steps]
    rng = np.random.default_rng(seed)
    y = scenario.x0 + rng.normal(0.0, 0.02, (n_steps, scenario.x0.size))
    return Cases(model, _f32(scenario.controller.vector()), _f32(scenario.gains_vector()), scenario.law,
                 _f32(y), _f32(refs), _f32(np.full(n_steps, scenario.dt)),
                 {k: _f32(v) if k != "step_law" else v for k, v in cost_inputs(scenario, s, rng, flight).items()})


#: The controller step's sampled states for the cost measurement: near the scenario's reference, far
#: from it (saturating), and tririse verify's random ones; besides them a case for each refusal.
COST_STEPS = 1200
#: Of the far states, how many the cost measurement flies again with servo_lag = 30 ms.
SERVO_AWARE_STEPS = 200
#: The steps of the scenario's closed loop the cost measurement replays in order (its typical steps).
COST_FLIGHT = 800
#: tri_allocate's demands for the cost measurement: verify/checks/allocation.py's infeasible ones and
#: feasible ones, half with a slew window.
COST_ALLOCATIONS = 300


def cost_inputs(scenario: Scenario, s: Sampler, rng: np.random.Generator, flight) -> dict[str, np.ndarray]:
    """Inputs of the cost measurement: demands and windows of tri_allocate; the step's sampled
    measurements, references, periods and controller (an index of CONTROLLERS); and the first
    COST_FLIGHT states and references of ``flight``, replayed in order."""
    from tririse.core.layout import DT_MAX, STATE
    from tririse.verify.checks import allocation

    p = np.array(scenario.controller.vector())
    f_max, delta_max = oracle.limits(p)[1:3]
    # the first batch of allocation.demands is the vehicle's own (scenario.controller, as CTRL_P)
    infeasible = allocation.demands(scenario.controller, COST_ALLOCATIONS // 2, 0)
    n_feasible = COST_ALLOCATIONS - len(infeasible)
    hover = oracle.wrench(p, np.full(3, 0.4 * f_max), 0.0)
    w = np.vstack([[case[1] for case in infeasible], hover + rng.normal(0.0, [0.5, 0.02, 0.02, 0.02], (n_feasible, 4))])
    lo = np.concatenate([[case[2] for case in infeasible], np.full(n_feasible, -delta_max)])
    hi = np.concatenate([[case[3] for case in infeasible], np.full(n_feasible, delta_max)])
    refs = scenario.reference_samples()
    ys, rs, dts = [], [], []
    eta, xi, xi_dot = STATE["eta"], STATE["xi"], STATE["xi_dot"]
    for i in range(COST_STEPS):
        kind = i % 3
        if kind == 2:
            y, r, dt = s.measurement(), s.reference(), rng.uniform(0.5e-3, 5e-3)
        else:
            r = refs[rng.integers(len(refs))]
            spread = (0.05, 0.05, np.radians(2.0), 0.1) if kind == 0 else (3.0, 3.0, np.radians(35.0), 3.0)
            y = np.concatenate([r[0:3], r[3:6], [0.0, 0.0, r[12]], np.zeros(3)])
            y += np.concatenate([rng.normal(0.0, spread[0], 3), rng.normal(0.0, spread[1], 3),
                                 rng.normal(0.0, spread[2], 3), rng.normal(0.0, spread[3], 3)])
            dt = scenario.dt
        ys.append(y), rs.append(r), dts.append(dt)
    at = CONTROLLERS.index
    laws = [at("scenario")] * len(ys)
    y0, r0 = ys[0], rs[0]
    overflow = np.where(np.arange(y0.size) == xi.start + 2, 3e38, np.where(np.arange(y0.size) == xi_dot.start + 2, -3e38, y0))
    for law in (at("scenario"), at("paper")):  # every failure status: each refusal's path through the step
        for y_bad, r_bad, dt in (
                (y0, r0, 0.0), (y0, r0, 2 * DT_MAX),                                        # TRI_ERR_DT
                (np.where(np.arange(y0.size) == eta.start, np.nan, y0), r0, scenario.dt),   # TRI_ERR_MEASUREMENT
                (y0, np.where(np.arange(r0.size) == 0, np.inf, r0), scenario.dt),           # TRI_ERR_REFERENCE
                (np.where(np.arange(y0.size) == eta.start + 1, 1.55, y0), r0, scenario.dt),  # TRI_ERR_ATTITUDE
                (np.where(np.arange(y0.size) == xi.start + 2, 1e30, y0), r0, scenario.dt),  # a huge height error
                (overflow, r0, scenario.dt),                                                # TRI_ERR_NUMERIC
                (y0, np.where(np.arange(r0.size) == 8, -30.0, r0), scenario.dt),            # a dive faster than g
                (np.where(np.arange(y0.size) == xi_dot.start + 2, 40.0, y0), r0, scenario.dt)):
            ys.append(y_bad), rs.append(r_bad), dts.append(dt), laws.append(law)
    for refused in ("params_refused", "gains_refused", "law_refused"):
        ys.append(y0), rs.append(r0), dts.append(scenario.dt), laws.append(at(refused))
    far = [k for k in range(COST_STEPS) if k % 3 == 1][:SERVO_AWARE_STEPS]
    for k in far:  # the far states again with the servo-aware allocation on
        ys.append(ys[k]), rs.append(rs[k]), dts.append(dts[k]), laws.append(at("servo_lag"))
    return {"alloc_w": w, "alloc_lo": lo, "alloc_hi": hi, "step_y": np.array(ys), "step_r": np.array(rs),
            "step_dt": np.array(dts), "step_law": np.array(laws), "flight_y": flight.x[:COST_FLIGHT],
            "flight_r": flight.reference[:COST_FLIGHT]}


@dataclass(frozen=True)
class PilResult:
    worst: dict[str, float]  # per function: worst |c - ref| / (1 + |ref|) over its cases
    stack: dict[str, int]  # measured stack depth [bytes] (target only)
    calls: int

    @property
    def ok(self) -> bool:
        return all(v <= TOLERANCE for v in self.worst.values())


def _build_sources(generated_dir: Path, build: Path, cases: Cases) -> list[Path]:
    build.mkdir(parents=True, exist_ok=True)
    (build / "pil_cases.h").write_text(cases.header())
    return [Path(generated_dir) / "tricopter.c", PIL_DIR / "pil_main.c"]


def build_target(generated_dir: Path, build: Path, cases: Cases) -> Path:
    """The PIL program as a bare-metal ELF for mps2-an386."""
    sources = _build_sources(generated_dir, build, cases)
    elf = build / "pil.elf"
    _run(["arm-none-eabi-gcc", *CROSS_FLAGS, f"-I{generated_dir}", f"-I{PIL_DIR}", f"-I{build}",
          "-nostartfiles", "--specs=nano.specs", f"-T{PIL_DIR / 'mps2_an386.ld'}", "-Wl,--gc-sections",
          *sources, PIL_DIR / "startup.c", "-o", elf, "-lm", "-lc", "-lnosys"])
    return elf


def build_host(generated_dir: Path, build: Path, cases: Cases) -> Path:
    """The same program for the host, in float."""
    sources = _build_sources(generated_dir, build, cases)
    exe = build / "pil-host"
    _run(["gcc", *STRICT_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", f"-I{generated_dir}", f"-I{PIL_DIR}",
          f"-I{build}", *sources, PIL_DIR / "host_io.c", "-o", exe, "-lm"])
    return exe


def run_host(exe: Path) -> str:
    """Output of the host build of the PIL program."""
    return _run([exe])


def run_qemu(elf: Path, timeout: float = 300.0, plugin: Path | None = None) -> str:
    """The PIL program's output on QEMU; with ``plugin`` (build_plugin), the plugin's snapshot lines
    follow it, after a line "plugin"."""
    if plugin is None:
        return _run([*QEMU, "-kernel", elf], timeout=timeout)
    marker = re.search(r"^([0-9a-f]+) \w pil_mark$", _run(["arm-none-eabi-nm", elf]), flags=re.MULTILINE)
    if not marker:
        raise RuntimeError(f"{elf} has no pil_mark for the instruction-counting plugin")
    log = Path(elf).with_suffix(".marks")
    out = _run([*QEMU, "-kernel", elf, "-plugin", f"{plugin},marker=0x{marker.group(1)}", "-d", "plugin", "-D", log],
               timeout=timeout)
    return out + "plugin\n" + log.read_text()


# --- cost on the target ------------------------------------------------------------------------

#: The plugin's sources (verify/pil): the QEMU plugin and its Cortex-M4F cycle model.
PLUGIN_SOURCES = ("insn_count.c", "m4_timing.c")
#: The clock the table's times are for (an STM32F4's 168 MHz).
CLOCK_MHZ = 168.0
_TIMING = (PIL_DIR / "m4_timing.h").read_text(encoding="utf-8")
#: Cycles of a taken branch's pipeline refill, which the plugin adds (m4_timing.h M4_REFILL).
REFILL_CYCLES = int(re.search(r"#define M4_REFILL (\d+)", _TIMING).group(1))
#: The instruction classes of the plugin's snapshots, in order (m4_timing.h enum m4_class).
CLASSES = tuple(n.lower() for n in re.findall(r"M4_(\w+),", re.search(r"enum m4_class \{(.*?)\};", _TIMING,
                                                                         re.DOTALL).group(1)))
#: The step's controllers in the cost measurement, in pil_main.c's order (rendered as COST_<NAME>):
#: the scenario's law and the paper's (the one law that can refuse a thrust), each having flown a few
#: steps; the scenario's with servo_lag = 30 ms; and three that init refused.
CONTROLLERS = ("scenario", "paper", "servo_lag", "params_refused", "gains_refused", "law_refused")


def build_plugin(build: Path) -> Path:
    """The instruction-counting QEMU plugin (a host shared object)."""
    build.mkdir(parents=True, exist_ok=True)
    out = build / "insn_count.so"
    _run([find_compiler("gcc"), *STRICT_FLAGS, "-O2", "-shared", "-fPIC", "-fvisibility=hidden", f"-I{PIL_DIR}",
          *(PIL_DIR / src for src in PLUGIN_SOURCES), "-o", out])
    return out


@dataclass(frozen=True)
class Call:
    """One measured call on the target: its inputs' case, the status and saturation it returned, and
    what it executed (the marker pair's own part subtracted)."""

    function: str
    case: int
    status: int
    saturation: int
    instructions: int
    cycles: int  # the model's, taken branches' refills included
    classes: dict[str, int]


def parse_cost(output: str) -> list[Call]:
    """The measured calls of a plugin run (run_qemu with a plugin): each "cost" line of the program
    paired with two consecutive snapshots, less the empty pair's difference."""
    program, _, log = output.partition("plugin\n")
    marks = [[int(x) for x in line.split()[1:]] for line in log.splitlines() if line.startswith("mark ")]
    lines = [line.split() for line in program.splitlines() if line.startswith("cost ")]
    if len(marks) != 2 * len(lines) or not lines or lines[0][1] != "empty":
        raise RuntimeError(f"the cost run printed {len(lines)} calls and {len(marks)} snapshots, not two per call "
                           "after an empty pair")
    diff = np.diff(np.array(marks, dtype=np.int64).reshape(len(lines), 2, -1), axis=1)[:, 0, :]
    diff -= diff[0]
    calls = []
    for (_, name, case, status, saturation), d in zip(lines[1:], diff[1:]):
        calls.append(Call(name, int(case), int(status), int(saturation), int(d[0]), int(d[1]),
                          dict(zip(CLASSES, (int(x) for x in d[3:])))))
    return calls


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
    from tririse.core.layout import STATUS_CODES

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


def parse(output: str, cases: Cases) -> PilResult:
    """Compare the printed bits with the double reference."""
    if "done" not in output.split():
        raise RuntimeError(f"the PIL program did not finish:\n{output[-2000:]}")
    expected = cases.reference()
    worst = {k: 0.0 for k in expected}
    stack, calls = {}, 0
    for line in output.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0] == "stack":
            stack[parts[1]] = int(parts[2])
        elif parts and parts[0] in expected:
            values = np.array([np.uint32(int(h, 16)) for h in parts[2:]], dtype=np.uint32).view(np.float32)
            want = expected[parts[0]][int(parts[1])]
            if values.size != want.size:
                raise RuntimeError(f"{parts[0]} case {parts[1]}: {values.size} values, expected {want.size}")
            worst[parts[0]] = max(worst[parts[0]], relative_error(values.astype(np.float64), want))
            calls += 1
    expected_calls = sum(len(v) for v in expected.values())
    if calls != expected_calls:
        raise RuntimeError(f"the PIL program printed {calls} results, expected {expected_calls}")
    return PilResult(worst, stack, calls)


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
