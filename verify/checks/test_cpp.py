"""The C++ wrapper generated/tricopter.hpp: a program using it builds with g++ and clang++ for C++11, 17
and 20 under the strict warnings, without exceptions or RTTI, and its steps give the C API's commands bit
for bit on the same inputs (each value written through the wrapper's accessor and through the C member of
the same name); it cross-compiles and links for the Cortex-M4F in single precision, referencing no heap,
exception or RTTI support; and there, the same program (its inputs compiled in, on the PIL program's
start-up and semihosting output) run on QEMU's mps2-an386 gives the C API's commands bit for bit too, from
a hover, a tilt and a saturating setpoint, for every law and standard, catching a bug planted in the
wrapper."""
import math
import shutil
import subprocess

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.tables import COMMAND_FIELDS, LAW, REFERENCE_FIELDS, SATURATION_BITS, STATUS
from tririse.core.layout import STATE_FIELDS
from tririse.core.paths import REPO
from tririse.toolchain.build import STRICT_FLAGS
from tririse.toolchain.tools import find_tool, run_tool
from tririse.verify.checks import embedded_build, embedded_measure

CXX_FLAGS = ("-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow",
             "-fno-exceptions", "-fno-rtti")
STANDARDS = ("-std=c++11", "-std=c++17", "-std=c++20")
PRECISIONS = {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)}
#: The Cortex-M4F's C++ build: single precision, no float silently widened or narrowed.
CROSS_CXX_FLAGS = (*embedded_build.CPU_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", "-Wfloat-conversion", *CXX_FLAGS)
EXAMPLE = REPO / "examples" / "cmake_consumer" / "main.cpp"
#: The inputs of one step, in the order the program reads them.
INPUTS = [("y", f) for f in STATE_FIELDS] + [("r", f) for f in REFERENCE_FIELDS]


#: The program's input and output of reals over ``next`` (the next input word) and ``text`` (write a string),
#: which the host's and the target's programs define: ``read`` sets a wrapper value and the C member beside
#: it from one word (each field through both APIs), ``put`` prints a real's bytes in hex (bit for bit, not
#: rounded through decimal) or an int in decimal, each followed by a space.
_IO = """
static bool read(tri::real& x, tri::real& c) {
  if (!next(x)) return false;
  c = x;
  return true;
}
template <std::size_t N>
static bool read(tri::field<N>& x, tri::real (&c)[N]) {
  for (std::size_t i = 0; i < N; ++i) if (!read(x[i], c[i])) return false;
  return true;
}
static void put(tri::real x) {
  static const char digits[] = "0123456789abcdef";
  unsigned char b[sizeof x];
  char hex[2 * sizeof x + 2] = {};
  std::memcpy(b, &x, sizeof x);
  for (std::size_t i = 0; i < sizeof x; ++i) {
    hex[2 * i] = digits[b[i] >> 4];
    hex[2 * i + 1] = digits[b[i] & 0xF];
  }
  hex[2 * sizeof x] = ' ';
  text(hex);
}
template <std::size_t N>
static void put(const tri::field<N>& x) {
  for (tri::real v : tri::to_array(x)) put(v);
}
static void put(int n) {
  char digits[16] = {};
  std::size_t i = sizeof digits - 2;
  digits[i] = ' ';
  const bool negative = n < 0;
  unsigned u = negative ? 0u - static_cast<unsigned>(n) : static_cast<unsigned>(n);
  do digits[--i] = static_cast<char>('0' + u % 10); while ((u /= 10) != 0);
  if (negative) digits[--i] = '-';
  text(digits + i);
}
"""
#: The host's words: hex floats on stdin; its output: stdout.
_HOST_IO = """#include <cstdio>
#include <cstdlib>
static void text(const char* s) { std::fputs(s, stdout); }
static bool next(tri::real& x) {
  char buf[64];
  if (std::scanf("%63s", buf) != 1) return false;
  x = static_cast<tri::real>(std::strtod(buf, nullptr));
  return true;
}
"""


def _print_commands() -> tuple[str, str]:
    """The statements that print the wrapper's command ``cmd`` and the C API's ``ccmd``, each its saturation
    bits by name, then every command field's bits."""
    bits = "\n".join(f"    put(static_cast<int>(cmd.saturated(tri::Saturation::{b.name.removeprefix('SAT_')})));"
                     for b in SATURATION_BITS)
    c_bits = "\n".join(f"    put(static_cast<int>((ccmd.saturation & TRI_{b.name}) != 0));" for b in SATURATION_BITS)
    wrapped = "\n".join(f"    put(cmd.{f.name}());" for f in COMMAND_FIELDS)
    plain = "\n".join(f"    put(ccmd.{f.name});" for f in COMMAND_FIELDS)
    return f"{bits}\n{wrapped}", f"{c_bits}\n{plain}"


def _program(io: str, main: str) -> str:
    """``run(law)`` reads steps (per step the measurement and reference fields and dt, one word each) until
    the words end, steps a tri::Controller and a tri_controller with them, and prints both inits' statuses
    then both commands' bits; ``io`` defines its ``text`` and ``next``, ``main`` calls it."""
    reads = " &&\n         ".join(f"read({v}.{f.name}(), c{v}.{f.name})" for v, f in INPUTS)
    wrapped, plain = _print_commands()
    return '#include <cstring>\n#include "tricopter.hpp"\n' + io + _IO + f"""
static int run(int law) {{
  const tri::Params p;
  const tri::Gains g;
  tri::Controller ctl(p, g, static_cast<tri::Law>(law));
  tri_controller c;
  tri_params cp;
  tri_gains cg;
  tri_params_default(&cp);
  tri_gains_default(&cg);
  const int init = tri_controller_init(&c, &cp, &cg, law);
  text("init ");
  put(static_cast<int>(ctl.status()));
  put(init);
  text("\\n");
  tri::Measurement y;
  tri::Reference r;
  tri_measurement cy;
  tri_reference cr;
  tri::real dt, cdt;
  while ({reads} &&
         read(dt, cdt)) {{
    tri::Command cmd;
    tri_command ccmd;
    const tri::Status s = ctl.step(y, r, dt, cmd);
    const int cs = tri_controller_step(&c, &cy, &cr, cdt, &ccmd);
    text("wrapper ");
    put(static_cast<int>(s));
    put(static_cast<int>(cmd.status()));
{wrapped}
    text("\\nC ");
    put(cs);
    put(ccmd.status);
{plain}
    text("\\n");
  }}
  return 0;
}}
{main}"""


#: The host's main: a law code, then the steps' words.
_HOST_MAIN = """
int main() {
  int law = 0;
  if (std::scanf("%d", &law) != 1) return 2;
  return run(law);
}
"""


@pytest.fixture(scope="module")
def c_objects(generated_dir, tmp_path_factory):
    """tricopter.c compiled as C (gcc, the strict flags) in each precision."""
    out = tmp_path_factory.mktemp("c")
    objects = {}
    for label, flags in PRECISIONS.items():
        objects[label] = out / f"tricopter-{label}.o"
        subprocess.run([find_tool("gcc"), *STRICT_FLAGS, *flags, "-c", str(generated_dir / "tricopter.c"),
                        "-o", str(objects[label])], check=True)
    return objects


def _build(cxx, std, precision, generated_dir, c_objects, build, source) -> str:
    exe = build / f"{cxx}{std}-{precision}"
    proc = subprocess.run([find_tool(cxx), std, *CXX_FLAGS, *PRECISIONS[precision], f"-I{generated_dir}",
                           str(source), str(c_objects[precision]), "-lm", "-o", str(exe)],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return str(exe)


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    src = tmp_path_factory.mktemp("cpp") / "steps.cpp"
    src.write_text(_program(_HOST_IO, _HOST_MAIN))
    return src


def _steps(n: int):
    """n steps of a hover 10 cm below the setpoint, drifting, then a NaN measurement (refused)."""
    steps = []
    for k in range(n):
        y = {"xi": [0.01 * k, -0.02 * k, 1.9 + 0.001 * k], "xi_dot": [0.1, 0.0, 0.05],
             "eta": [0.01, -0.02, 3.1 + 0.01 * k], "omega_body": [0.1, -0.1, 0.05]}
        r = {"xi_d": [0.0, 0.0, 2.0], "xi_d_dot": [0.0] * 3, "xi_d_ddot": [0.0] * 3, "xi_d_dddot": [0.0] * 3,
             "psi_d": -3.1, "psi_d_dot": 0.2}
        steps.append((y, r, 0.001 * (1 + k % 5)))
    bad = dict(steps[0][0], xi=[math.nan, 0.0, 1.9])
    return steps + [(bad, steps[0][1], 0.001)]


def _words(steps) -> list[float]:
    """The steps' input words in the order the program reads them: per step every input field, then dt."""
    words = []
    for y, r, dt in steps:
        for v, f in INPUTS:
            value = (y if v == "y" else r)[f.name]
            words += [float(x) for x in (value if f.size > 1 else [value])]
        words.append(float(dt))
    return words


def _pairs(lines: list[str], n: int) -> list[tuple[str, str]]:
    """(wrapper line, C line) per step of one run's n steps, after checking both inits agree."""
    init = lines[0].split()
    assert init[0] == "init" and init[1] == init[2], lines[0]
    pairs = list(zip(lines[1::2], lines[2::2], strict=True))
    assert len(pairs) == n
    return [(w.removeprefix("wrapper "), c.removeprefix("C ")) for w, c in pairs]


def _run(exe: str, law: int, steps) -> list[tuple[str, str]]:
    words = [str(law), *(x.hex() for x in _words(steps))]
    proc = subprocess.run([exe], input=" ".join(words), capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return _pairs(proc.stdout.splitlines(), len(steps))


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("std", STANDARDS)
@pytest.mark.parametrize("cxx", ["g++", "clang++"])
def test_a_wrapper_step_is_the_c_apis_bit_for_bit(cxx, std, precision, generated_dir, c_objects, program, tmp_path):
    exe = _build(cxx, std, precision, generated_dir, c_objects, tmp_path, program)
    steps = _steps(12)
    for law in sorted(LAW.values()):
        pairs = _run(exe, law, steps)
        for wrapped, plain in pairs:
            assert wrapped == plain
        statuses = [w.split()[0] for w, _ in pairs]
        assert statuses == ["0"] * 12 + [str(STATUS["ERR_MEASUREMENT"])]
        # the commands are real ones: each step's differs (after the statuses and saturation bits)
        assert len({w.split(maxsplit=2 + len(SATURATION_BITS))[-1] for w, _ in pairs[:12]}) == 12


_finite = st.floats(-1e3, 1e3, allow_nan=False)
_any = st.one_of(_finite, st.floats(allow_nan=True, allow_infinity=True, width=32))
_step = st.tuples(
    st.fixed_dictionaries({f.name: st.lists(_any, min_size=f.size, max_size=f.size) if f.size > 1 else _any
                           for f in STATE_FIELDS}),
    st.fixed_dictionaries({f.name: st.lists(_any, min_size=f.size, max_size=f.size) if f.size > 1 else _any
                           for f in REFERENCE_FIELDS}),
    st.one_of(st.floats(1e-4, 0.1), st.floats(allow_nan=True, allow_infinity=True)))


@pytest.fixture(scope="module")
def host_exe(generated_dir, c_objects, program, tmp_path_factory):
    return _build("g++", "-std=c++17", "double", generated_dir, c_objects, tmp_path_factory.mktemp("h"), program)


@settings(max_examples=60, deadline=None)
@given(law=st.sampled_from(sorted(LAW.values())), steps=st.lists(_step, min_size=1, max_size=8))
def test_any_inputs_give_the_c_apis_command_and_status(host_exe, law, steps):
    """Whatever the inputs (NaN, Inf, huge, a refused dt), wrapper and C API agree, status included."""
    for wrapped, plain in _run(host_exe, law, steps):
        assert wrapped == plain


#: What an object may reference besides the library: the struct copies' memset/memcpy.  Nothing of the
#: heap (operator new, malloc), exceptions (__cxa_*, the personality routine) or RTTI (typeinfo).
_ALLOWED = {"memcpy", "memset"}


@pytest.mark.parametrize("std", STANDARDS)
def test_the_example_cross_compiles_and_links_for_the_cortex_m4f(std, generated_dir, tmp_path):
    library = embedded_build.cross_compile(generated_dir, tmp_path / "lib")
    obj, elf = tmp_path / "main.o", tmp_path / "main.elf"
    cxx = find_tool("arm-none-eabi-g++")
    for cmd in ([cxx, std, *CROSS_CXX_FLAGS, f"-I{generated_dir}", "-c", str(EXAMPLE), "-o", str(obj)],
                [cxx, *embedded_build.CPU_FLAGS, "-specs=nosys.specs", str(obj), str(library), "-lm", "-o", str(elf)]):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, " ".join(cmd) + "\n" + proc.stderr
    undefined = embedded_measure.undefined_symbols(obj)
    assert {s for s in undefined if not s.startswith("tri_")} <= _ALLOWED, undefined
    assert {"tri_controller_init", "tri_controller_step"} <= undefined
    assert elf.stat().st_size > 0


def _target_io(segments: dict[str, list]) -> str:
    """The target's words, compiled in (it has no stdin) as float bits (C++11 has no hex float literals):
    every segment's, one after another, ``next`` reading from ``at`` up to ``end``; its output: semihosting."""
    words, ends = [], []
    for steps in segments.values():
        words += _words(steps)
        ends.append(len(words))
    bits = ", ".join(f"0x{b:08x}u" for b in np.asarray(words, np.float32).view(np.uint32))
    return f"""#include <cstdint>
extern "C" {{
#include "pil_io.h"
}}
static_assert(sizeof(tri::real) == sizeof(std::uint32_t), "the target runs in single precision");
static const std::uint32_t WORDS[] = {{{bits}}};
static const std::size_t ENDS[] = {{{", ".join(map(str, ends))}}};
static std::size_t at, end;
static void text(const char* s) {{ pil_write(s); }}
static bool next(tri::real& x) {{
  if (at == end) return false;
  std::memcpy(&x, &WORDS[at++], sizeof x);
  return true;
}}
"""


#: The target's main: for each law, each segment's steps from a fresh controller; "done" when all ran
#: (startup.c then exits QEMU with main's 0).
_TARGET_MAIN = f"""
int main() {{
  static const int LAWS[] = {{{", ".join(str(v) for v in sorted(LAW.values()))}}};
  for (int law : LAWS) {{
    std::size_t begin = 0;
    for (std::size_t e : ENDS) {{
      at = begin;
      end = e;
      run(law);
      begin = e;
    }}
  }}
  text("done\\n");
  return 0;
}}
"""


def _segments() -> dict[str, list]:
    """The target's steps, each segment from a fresh controller: _steps' hover (drifting, then a NaN
    measurement, refused), the same tilted 0.3 rad in roll and pitch and rolling at 1 rad/s, and the
    hover with its setpoint at (40, -40, 50) m, so far that the motors and the collective thrust saturate."""
    hover = _steps(3)
    tilted = [(dict(y, eta=[0.3, -0.3, 1.0], omega_body=[1.0, -0.5, 0.3]), r, dt) for y, r, dt in hover[:3]]
    saturated = [(y, dict(r, xi_d=[40.0, -40.0, 50.0]), dt) for y, r, dt in hover[:3]]
    return {"hover": hover, "tilted": tilted, "saturated": saturated}


def _on_target(std: str, generated_dir, build) -> dict[tuple[int, str], list[tuple[str, str]]]:
    """The segments' (wrapper line, C line) pairs per (law, segment), from the program cross-compiled
    for the Cortex-M4F (arm-none-eabi-g++ ``std``) on the PIL program's start-up and run on QEMU; that
    run exited 0 (run_qemu raises otherwise)."""
    segments = _segments()
    build.mkdir(parents=True, exist_ok=True)
    src, obj = build / "steps.cpp", build / "steps.o"
    src.write_text(_program(_target_io(segments), _TARGET_MAIN))
    run_tool(["arm-none-eabi-g++", std, *CROSS_CXX_FLAGS, f"-I{generated_dir}", f"-I{embedded_build.PIL_DIR}",
              "-c", src, "-o", obj])
    lines = embedded_measure.run_qemu(embedded_build.build_target(generated_dir, build, None, obj),
                                      timeout=60).splitlines()
    assert lines[-1] == "done", lines[-5:]
    starts = [i for i, line in enumerate(lines) if line.startswith("init ")] + [len(lines) - 1]
    runs = [(law, name) for law in sorted(LAW.values()) for name in segments]
    assert len(starts) == len(runs) + 1, lines
    return {run: _pairs(lines[a:b], len(segments[run[1]]))
            for run, a, b in zip(runs, starts[:-1], starts[1:], strict=True)}


def _saturated(line: str) -> set[str]:
    """The saturation bits a printed step sets, by name."""
    flags = line.split()[2:2 + len(SATURATION_BITS)]
    return {b.name for b, flag in zip(SATURATION_BITS, flags, strict=True) if flag == "1"}


@pytest.mark.parametrize("std", STANDARDS)
def test_on_the_cortex_m4f_a_wrapper_step_is_the_c_apis_bit_for_bit(std, generated_dir, tmp_path):
    for (law, name), pairs in _on_target(std, generated_dir, tmp_path).items():
        for wrapped, plain in pairs:
            assert wrapped == plain, (law, name)
        statuses = [w.split()[0] for w, _ in pairs]
        refused = [str(STATUS["ERR_MEASUREMENT"])] if name == "hover" else []
        assert statuses == [str(STATUS["OK"])] * 3 + refused, (law, name)
        if name == "saturated":  # the case is what it says: every step saturates, the motors and the thrust too
            flags = [_saturated(w) for w, _ in pairs]  # (later steps' side force narrows the tilt, not the motors)
            assert all(flags) and {"SAT_MOTOR", "SAT_THRUST"} <= set().union(*flags), (law, flags)


#: Bugs planted in a copy of tricopter.hpp, each (right text, wrong text): an input accessor that writes
#: another member, and a saturation query that loses the motor bit (seen where the motors saturate).
PLANTED = {"eta() writes omega_body": ("field<3>& eta() noexcept { return raw.eta; }",
                                       "field<3>& eta() noexcept { return raw.omega_body; }"),
           "saturated() loses SAT_MOTOR": ("static_cast<int>(bit)) != 0;", "static_cast<int>(bit)) > 1;")}


@pytest.mark.parametrize("bug", PLANTED)
def test_on_the_cortex_m4f_a_planted_wrapper_bug_is_caught(bug, generated_dir, tmp_path):
    broken = tmp_path / "generated"
    shutil.copytree(generated_dir, broken)
    right, wrong = PLANTED[bug]
    hpp = (broken / "tricopter.hpp").read_text()
    assert hpp.count(right) == 1
    (broken / "tricopter.hpp").write_text(hpp.replace(right, wrong))
    runs = _on_target("-std=c++11", broken, tmp_path / "build")
    assert any(wrapped != plain for pairs in runs.values() for wrapped, plain in pairs)
