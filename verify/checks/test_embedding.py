"""The generated library embeds as users embed it: every macro of the public header works in user C
and C++ code in both precisions, and a CMake project that links only `tricopter` builds and runs on
the host and links for the Cortex-M4F (examples/cmake_consumer, its C and its C++ program)."""
import re
import shutil
import subprocess

import pytest

from tririse.core.paths import REPO
from tririse.toolchain.tools import find_tool

CONSUMER = REPO / "examples" / "cmake_consumer"
WARNINGS = ("-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wdouble-promotion", "-Wfloat-conversion")
PRECISIONS = {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)}


def _macros(header):
    """(name, takes an argument) of every macro tricopter.h defines, the include guard excepted."""
    found = re.findall(r"^#define (TRI_\w+)(\()?", header.read_text(), flags=re.MULTILINE)
    return sorted({(name, bool(paren)) for name, paren in found if name != "TRICOPTER_H"})


def _user_code(macros):
    """A translation unit that uses each macro as user code would: as a tri_real value and in a
    comparison with a tri_real (where a double literal would promote a float, -Wdouble-promotion)."""
    uses = [f"{name}(0.25)" if takes_arg else name for name, takes_arg in macros]
    body = "\n".join(f"  v = {u};\n  n += x <= {u};" for u in uses)
    return ('#include "tricopter.h"\nint tri_user(tri_real x);\n'
            f"int tri_user(tri_real x) {{\n  tri_real v;\n  int n = 0;\n{body}\n  return n + (v > x);\n}}\n")


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("compiler, std", [("gcc", "-std=c99"), ("clang", "-std=c99"), ("g++", "-std=c++11")])
def test_every_header_macro_is_usable_from_user_code(generated_dir, tmp_path, compiler, std, precision):
    macros = _macros(generated_dir / "tricopter.h")
    assert {"TRI_C", "TRI_DT_MAX", "TRI_PITCH_LIMIT"} <= {name for name, _ in macros}
    src = tmp_path / ("user.cpp" if compiler == "g++" else "user.c")
    src.write_text(_user_code(macros))
    proc = subprocess.run([find_tool(compiler), std, *WARNINGS, *PRECISIONS[precision], f"-I{generated_dir}",
                           "-c", str(src), "-o", str(tmp_path / "user.o")], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr


def _cmake(*args, cwd=None):
    cmake = shutil.which("cmake")
    assert cmake, "cmake is not installed (Debian: apt-get install cmake)"
    proc = subprocess.run([cmake, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


@pytest.mark.parametrize("precision", ["OFF", "ON"])
def test_a_cmake_consumer_links_only_tricopter_and_runs_on_the_host(generated_dir, tmp_path, precision):
    build = tmp_path / "build"
    _cmake("-S", CONSUMER, "-B", build, f"-DTRI_GENERATED={generated_dir}", f"-DTRI_SINGLE_PRECISION={precision}")
    _cmake("--build", build)
    for program in ("hover_step", "hover_step_cpp"):  # main.c, and main.cpp through tricopter.hpp
        assert subprocess.run([str(build / program)]).returncode == 0, program


def test_a_cmake_consumer_links_for_the_cortex_m4f(generated_dir, tmp_path):
    find_tool("arm-none-eabi-gcc")
    build = tmp_path / "build-arm"
    _cmake("-S", CONSUMER, "-B", build, f"-DTRI_GENERATED={generated_dir}", "-DTRI_SINGLE_PRECISION=ON",
           f"-DCMAKE_TOOLCHAIN_FILE={CONSUMER / 'arm-none-eabi.cmake'}")
    _cmake("--build", build)
    for program in ("hover_step", "hover_step_cpp"):
        elf = build / program
        header = subprocess.run([find_tool("arm-none-eabi-readelf"), "-h", "-A", str(elf)],
                                capture_output=True, text=True, check=True).stdout
        assert "ARM" in header and "Tag_FP_arch: VFPv4-D16" in header and "Tag_ABI_VFP_args: VFP registers" in header
        symbols = subprocess.run([find_tool("arm-none-eabi-nm"), str(elf)], capture_output=True, text=True,
                                 check=True).stdout
        defined = {line.split()[-1] for line in symbols.splitlines() if len(line.split()) == 3}
        assert {"tri_controller_step", "cosf", "sinf", "atanf"} <= defined  # newlib's libm, linked by the target
        assert not {"cos", "sin", "atan"} & defined  # and no double maths
