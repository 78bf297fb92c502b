"""The embedded target's builds: generated/ in single precision cross-compiled for the Cortex-M4F
(CROSS_FLAGS: -Werror, -Wdouble-promotion, -Wfloat-conversion, with -fstack-usage and
-fcallgraph-info=su), the processor-in-the-loop program verify/pil/pil_main.c with the inputs of a
``Cases`` compiled in (or another program on its start-up and output: test_cpp.py's C++ steps), for
QEMU's mps2-an386 or for the host in float, and the QEMU plugin verify/pil/insn_count.c that counts its
instructions and cycles.  A build that fails raises toolchain.tools.ToolFailed with the compiler's words."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from tririse.toolchain.build import STRICT_FLAGS
from tririse.toolchain.tools import run_tool

if TYPE_CHECKING:
    from tririse.verify.checks.embedded_cases import Cases

PIL_DIR = Path(__file__).parents[1] / "pil"  # verify/pil: C sources of the checks
PIL_MAIN = PIL_DIR / "pil_main.c"
CPU_FLAGS = ("-mcpu=cortex-m4", "-mthumb", "-mfpu=fpv4-sp-d16", "-mfloat-abi=hard")
CROSS_FLAGS = (*STRICT_FLAGS, *CPU_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", "-Wdouble-promotion",
               "-Wfloat-conversion", "-Wconversion", "-ffunction-sections", "-fdata-sections")
#: The plugin's sources (verify/pil): the QEMU plugin and its Cortex-M4F cycle model.
PLUGIN_SOURCES = ("insn_count.c", "m4_timing.c")


def cross_compile(generated_dir: Path, build: Path, source: Path | None = None) -> Path:
    """An object for the Cortex-M4F of ``source`` (default tricopter.c), with generated/ on the
    include path; its .su and .ci files land beside it."""
    build.mkdir(parents=True, exist_ok=True)
    source = Path(source or Path(generated_dir) / "tricopter.c").resolve()
    obj = (build / source.name).with_suffix(".o").resolve()
    run_tool(["arm-none-eabi-gcc", *CROSS_FLAGS, "-fstack-usage", "-fcallgraph-info=su",
              f"-I{Path(generated_dir).resolve()}", "-c", source, "-o", obj], cwd=build)
    return obj


def _build_sources(generated_dir: Path, build: Path, cases: Cases | None, main: Path = PIL_MAIN) -> list[Path]:
    build.mkdir(parents=True, exist_ok=True)
    if cases is not None:
        (build / "pil_cases.h").write_text(cases.header())
    return [Path(generated_dir) / "tricopter.c", main]


def build_target(generated_dir: Path, build: Path, cases: Cases | None, main: Path = PIL_MAIN) -> Path:
    """The PIL program as a bare-metal ELF for mps2-an386; or, with ``main`` (a C source or an object
    that defines main and writes through pil_io.h), that program instead, with ``cases`` None when it
    does not include pil_cases.h."""
    sources = _build_sources(generated_dir, build, cases, main)
    elf = build / "pil.elf"
    run_tool(["arm-none-eabi-gcc", *CROSS_FLAGS, f"-I{generated_dir}", f"-I{PIL_DIR}", f"-I{build}",
              "-nostartfiles", "--specs=nano.specs", f"-T{PIL_DIR / 'mps2_an386.ld'}", "-Wl,--gc-sections",
              *sources, PIL_DIR / "startup.c", "-o", elf, "-lm", "-lc", "-lnosys"])
    return elf


def build_host(generated_dir: Path, build: Path, cases: Cases) -> Path:
    """The same program for the host, in float."""
    sources = _build_sources(generated_dir, build, cases)
    exe = build / "pil-host"
    run_tool(["gcc", *STRICT_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", f"-I{generated_dir}", f"-I{PIL_DIR}",
              f"-I{build}", *sources, PIL_DIR / "host_io.c", "-o", exe, "-lm"])
    return exe


def build_plugin(build: Path) -> Path:
    """The instruction-counting QEMU plugin (a host shared object)."""
    build.mkdir(parents=True, exist_ok=True)
    out = build / "insn_count.so"
    run_tool(["gcc", *STRICT_FLAGS, "-O2", "-shared", "-fPIC", "-fvisibility=hidden", f"-I{PIL_DIR}",
              *(PIL_DIR / src for src in PLUGIN_SOURCES), "-o", out])
    return out
