"""What the embedded checks read from the target's builds: the object's undefined symbols (double
arithmetic would show there), section sizes (arm-none-eabi-size) and static stack (each public
function's frame plus its deepest callee within the library, from gcc's call graph; libm calls are
listed, not sized); cppcheck's findings; the PIL program's output on QEMU or the host, compared with the
double reference (``parse``), and the plugin's instruction and cycle counts of every call
(``parse_cost``, under the Cortex-M4 TRM timings of verify/pil/m4_timing.c at zero wait states, a taken
branch's refill M4_REFILL cycles).  A tool that fails raises toolchain.tools.ToolFailed."""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from tririse.codegen.c_printer import MATH_FUNCTIONS
from tririse.toolchain.tools import run_tool
from tririse.verify.checks.embedded_build import PIL_DIR
from tririse.verify.checks.equivalence import relative_error

if TYPE_CHECKING:
    from tririse.verify.checks.embedded_cases import Cases

#: Float <math.h> functions the library may call: those the printer may emit (codegen.c_printer).
FLOAT_MATH = {f"{n}f" for n in MATH_FUNCTIONS}
#: The float-against-double tolerance of the PIL comparison, |c - ref| / (1 + |ref|).
TOLERANCE = 1e-4
QEMU = ("qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
        "-semihosting-config", "enable=on,target=native")
_TIMING = (PIL_DIR / "m4_timing.h").read_text(encoding="utf-8")
#: Cycles of a taken branch's pipeline refill, which the plugin adds (m4_timing.h M4_REFILL).
REFILL_CYCLES = int(re.search(r"#define M4_REFILL (\d+)", _TIMING).group(1))
#: The instruction classes of the plugin's snapshots, in order (m4_timing.h enum m4_class).
CLASSES = tuple(n.lower() for n in re.findall(r"M4_(\w+),", re.search(r"enum m4_class \{(.*?)\};", _TIMING,
                                                                         re.DOTALL).group(1)))


@cache
def measured_functions() -> tuple[str, ...]:
    """The public functions the PIL program measures (its MEASURE("tri_...") calls), in its order."""
    return tuple(re.findall(r'MEASURE\("(tri_\w+)"', (PIL_DIR / "pil_main.c").read_text(encoding="utf-8")))


def undefined_symbols(obj: Path) -> set[str]:
    """Undefined symbols of an object or archive (whose member headers end in ':')."""
    return {w for w in run_tool(["arm-none-eabi-nm", "-u", obj]).stdout.split() if w != "U" and not w.endswith(":")}


#: What else the object may reference: struct assignment compiles to memcpy.
LIBC = {"memcpy", "memset"}


def double_helpers(obj: Path) -> set[str]:
    """Undefined symbols other than float maths and memcpy: __aeabi_d* (double soft-float),
    __aeabi_f2d, double sin/cos/..., or anything else unexpected."""
    return {s for s in undefined_symbols(obj) if s not in FLOAT_MATH | LIBC}


def section_sizes(obj: Path) -> dict[str, int]:
    """.text, .data, .bss [bytes] of the object (arm-none-eabi-size, Berkeley format)."""
    lines = run_tool(["arm-none-eabi-size", obj]).stdout.splitlines()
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
        run_tool([*CPPCHECK, config, Path(generated_dir) / "tricopter.c"], what=f"cppcheck ({config})")


@dataclass(frozen=True)
class PilResult:
    worst: dict[str, float]  # per function: worst |c - ref| / (1 + |ref|) over its cases
    stack: dict[str, int]  # measured stack depth [bytes] (target only)
    calls: int

    @property
    def ok(self) -> bool:
        return all(v <= TOLERANCE for v in self.worst.values())


def _output(cmd, timeout: float | None = None) -> str:
    proc = run_tool(cmd, timeout=timeout)
    return proc.stdout + proc.stderr


def run_host(exe: Path) -> str:
    """Output of the host build of the PIL program."""
    return _output([exe])


def run_qemu(elf: Path, timeout: float = 300.0, plugin: Path | None = None) -> str:
    """The PIL program's output on QEMU; with ``plugin`` (embedded_build.build_plugin), the plugin's
    snapshot lines follow it, after a line "plugin"."""
    if plugin is None:
        return _output([*QEMU, "-kernel", elf], timeout=timeout)
    marker = re.search(r"^([0-9a-f]+) \w pil_mark$", _output(["arm-none-eabi-nm", elf]), flags=re.MULTILINE)
    if not marker:
        raise RuntimeError(f"{elf} has no pil_mark for the instruction-counting plugin")
    log = Path(elf).with_suffix(".marks")
    out = _output([*QEMU, "-kernel", elf, "-plugin", f"{plugin},marker=0x{marker.group(1)}", "-d", "plugin", "-D",
                   log], timeout=timeout)
    return out + "plugin\n" + log.read_text()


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
    for (_, name, case, status, saturation), d in zip(lines[1:], diff[1:], strict=True):
        calls.append(Call(name, int(case), int(status), int(saturation), int(d[0]), int(d[1]),
                          dict(zip(CLASSES, (int(x) for x in d[3:]), strict=True))))
    return calls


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
