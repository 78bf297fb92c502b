"""The C++ wrapper generated/tricopter.hpp: a program using it builds with g++ and clang++ for C++11, 17
and 20 under the strict warnings, without exceptions or RTTI, and its steps give the C API's commands bit
for bit on the same inputs (each value written through the wrapper's accessor and through the C member of
the same name); and it cross-compiles and links for the Cortex-M4F in single precision, referencing no
heap, exception or RTTI support."""
import math
import subprocess

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.tables import COMMAND_FIELDS, LAW, REFERENCE_FIELDS, SATURATION_BITS, STATUS
from tririse.core.layout import STATE_FIELDS
from tririse.core.paths import REPO
from tririse.toolchain.build import STRICT_FLAGS
from tririse.toolchain.tools import find_tool
from tririse.verify.checks import embedded_build, embedded_measure

CXX_FLAGS = ("-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wdouble-promotion", "-Wshadow",
             "-fno-exceptions", "-fno-rtti")
STANDARDS = ("-std=c++11", "-std=c++17", "-std=c++20")
PRECISIONS = {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)}
EXAMPLE = REPO / "examples" / "cmake_consumer" / "main.cpp"
#: The inputs of one step, in the order the program reads them.
INPUTS = [("y", f) for f in STATE_FIELDS] + [("r", f) for f in REFERENCE_FIELDS]


#: The program's includes and its input and output of reals: ``read`` sets a wrapper value and the C member
#: beside it from one hex float of stdin (each field through both APIs), ``put`` prints a real's bytes in hex
#: (bit for bit, not rounded through decimal).
_IO = """#include <cstdio>
#include <cstdlib>
#include <cstring>
#include "tricopter.hpp"

static bool read(tri::real& x, tri::real& c) {
  char buf[64];
  if (std::scanf("%63s", buf) != 1) return false;
  x = c = static_cast<tri::real>(std::strtod(buf, nullptr));
  return true;
}
template <std::size_t N>
static bool read(tri::field<N>& x, tri::real (&c)[N]) {
  for (std::size_t i = 0; i < N; ++i) if (!read(x[i], c[i])) return false;
  return true;
}
static void put(tri::real x) {
  unsigned char b[sizeof x];
  std::memcpy(b, &x, sizeof x);
  for (unsigned char v : b) std::printf("%02x", v);
  std::printf(" ");
}
template <std::size_t N>
static void put(const tri::field<N>& x) {
  for (tri::real v : tri::to_array(x)) put(v);
}
"""


def _print_commands() -> tuple[str, str]:
    """The statements that print the wrapper's command ``cmd`` and the C API's ``ccmd``, each its saturation
    bits by name, then every command field's bits."""
    bits = "\n".join(f'    std::printf("%d ", static_cast<int>(cmd.saturated('
                     f'tri::Saturation::{b.name.removeprefix("SAT_")})));'
                     for b in SATURATION_BITS)
    c_bits = "\n".join(f'    std::printf("%d ", (ccmd.saturation & TRI_{b.name}) != 0);' for b in SATURATION_BITS)
    wrapped = "\n".join(f"    put(cmd.{f.name}());" for f in COMMAND_FIELDS)
    plain = "\n".join(f"    put(ccmd.{f.name});" for f in COMMAND_FIELDS)
    return f"{bits}\n{wrapped}", f"{c_bits}\n{plain}"


def _program() -> str:
    """Reads steps from stdin (a law code, then per step the measurement and reference fields and dt, as
    hex floats), steps a tri::Controller and a tri_controller with them, and prints both commands' bits."""
    reads = " &&\n         ".join(f"read({v}.{f.name}(), c{v}.{f.name})" for v, f in INPUTS)
    wrapped, plain = _print_commands()
    return _IO + f"""
int main() {{
  int law = 0;
  if (std::scanf("%d", &law) != 1) return 2;
  const tri::Params p;
  const tri::Gains g;
  tri::Controller ctl(p, g, static_cast<tri::Law>(law));
  tri_controller c;
  tri_params cp;
  tri_gains cg;
  tri_params_default(&cp);
  tri_gains_default(&cg);
  const int init = tri_controller_init(&c, &cp, &cg, law);
  std::printf("init %d %d\\n", static_cast<int>(ctl.status()), init);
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
    std::printf("wrapper %d %d ", static_cast<int>(s), static_cast<int>(cmd.status()));
{wrapped}
    std::printf("\\nC %d %d ", cs, ccmd.status);
{plain}
    std::printf("\\n");
  }}
  return 0;
}}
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
    src.write_text(_program())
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


def _run(exe: str, law: int, steps) -> list[tuple[str, str]]:
    """(wrapper line, C line) per step, after checking both inits agree."""
    words = [str(law)]
    for y, r, dt in steps:
        for v, f in INPUTS:
            value = (y if v == "y" else r)[f.name]
            words += [float(x).hex() for x in (value if f.size > 1 else [value])]
        words.append(float(dt).hex())
    proc = subprocess.run([exe], input=" ".join(words), capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    init = lines[0].split()
    assert init[1] == init[2], lines[0]
    pairs = list(zip(lines[1::2], lines[2::2], strict=True))
    assert len(pairs) == len(steps)
    return [(w.removeprefix("wrapper "), c.removeprefix("C ")) for w, c in pairs]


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
    flags = (*embedded_build.CPU_FLAGS, "-O2", "-DTRI_SINGLE_PRECISION", "-Wfloat-conversion", *CXX_FLAGS)
    for cmd in ([cxx, std, *flags, f"-I{generated_dir}", "-c", str(EXAMPLE), "-o", str(obj)],
                [cxx, *embedded_build.CPU_FLAGS, "-specs=nosys.specs", str(obj), str(library), "-lm", "-o", str(elf)]):
        proc = subprocess.run(cmd, capture_output=True, text=True)
        assert proc.returncode == 0, " ".join(cmd) + "\n" + proc.stderr
    undefined = embedded_measure.undefined_symbols(obj)
    assert {s for s in undefined if not s.startswith("tri_")} <= _ALLOWED, undefined
    assert {"tri_controller_init", "tri_controller_step"} <= undefined
    assert elf.stat().st_size > 0
