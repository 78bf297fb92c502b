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
    return float(np.float32(x)).hex() + "f"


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
    """Inputs of the PIL program, float-rounded, and what the double reference says of them."""

    model: dict[str, np.ndarray]
    params: np.ndarray
    gains: np.ndarray
    law: int
    y: np.ndarray
    r: np.ndarray
    dt: np.ndarray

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
                      dt=_array("CTRL_DT", self.dt, None), command_fields=COMMAND_FIELDS)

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


def make_cases(vehicle: Vehicle, scenario: Scenario, n_model: int = 200, n_steps: int = 300, seed: int = 0) -> Cases:
    """Model inputs as tririse verify draws them; a controller run of n_steps with the scenario's
    parameters and gains on measurements scattered around its start and its reference."""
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
                 _f32(y), _f32(refs), _f32(np.full(n_steps, scenario.dt)))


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


def run_qemu(elf: Path, timeout: float = 300.0) -> str:
    return _run([*QEMU, "-kernel", elf], timeout=timeout)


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
        cases = make_cases(vehicle, scenario)
        progress(f"processor in the loop on qemu-system-arm -M mps2-an386 ({cases.y.shape[0]} controller steps, "
                 f"{len(cases.model['p'])} cases per model function) ...")
        target = parse(run_qemu(build_target(generated_dir, tmp / "pil", cases)), cases)
        host = parse(run_host(build_host(generated_dir, tmp / "host", cases)), cases)
        undefined, helpers, sizes, stack = undefined_symbols(obj), double_helpers(obj), section_sizes(obj), \
            static_stack(obj)
    progress(f"float controller, double plant, closed loop of {scenario.name} ...")
    m = metrics.compute(scenario, Harness(generated_dir, controller="float").run(scenario))
    return EmbeddedReport(undefined, helpers, sizes, target, host, stack, m, metrics.passes_paper_claims(m))
