"""The generated C builds cleanly with gcc and clang in both precisions, has no mutable globals,
no allocation or stdio, exports only tri_ symbols, and builds as a CMake static library."""
import shutil
import subprocess

import pytest

from tririse.toolchain.build import compile_object
from tririse.toolchain.tools import find_tool

PRECISIONS = {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)}
EXTRA_WARNINGS = ("-Wshadow", "-Wconversion", "-Wdouble-promotion", "-Wfloat-conversion", "-Wcast-qual",
                  "-Wstrict-prototypes", "-Wmissing-prototypes", "-O2")


def _nm(obj):
    out = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
    return [line.split() for line in out.splitlines() if line.strip()]


@pytest.mark.parametrize("compiler", ["gcc", "clang"])
@pytest.mark.parametrize("precision", PRECISIONS)
def test_compiles_with_strict_flags(generated_dir, tmp_path, compiler, precision):
    compile_object(generated_dir, tmp_path / "t.o", compiler, (*PRECISIONS[precision], *EXTRA_WARNINGS))


@pytest.mark.parametrize("precision", PRECISIONS)
def test_no_mutable_globals_and_only_tri_symbols(generated_dir, tmp_path, precision):
    obj = compile_object(generated_dir, tmp_path / "t.o", "gcc", (*PRECISIONS[precision], "-O2"))
    symbols = _nm(obj)
    defined = [s for s in symbols if len(s) == 3]
    assert not [s for s in defined if s[1] in "DdBbCGgSs"], "mutable globals"
    assert all(s[2].startswith("tri_") for s in defined if s[1] == "T"), defined
    undefined = {s[1] for s in symbols if s[0] == "U"}
    assert not undefined & {"malloc", "calloc", "realloc", "free", "printf", "fprintf", "puts", "abort"}
    if precision == "float":
        assert not undefined & {"sin", "cos", "tan", "sqrt", "atan2", "asin", "pow"}, undefined


@pytest.mark.parametrize("flags", ["-Wall -Wextra -Werror -pedantic", "-Ofast -Wall -Werror"])
def test_cmake_builds_the_static_library(generated_dir, tmp_path, flags):
    """Also under a project's -Ofast: the target adds -fno-finite-math-only after the project's flags, which
    tricopter.c needs (it stops a finite-math-only build with an #error)."""
    cmake = shutil.which("cmake")
    assert cmake, "cmake is not installed (Debian: apt-get install cmake)"
    build = tmp_path / "build"
    subprocess.run([cmake, "-S", str(generated_dir), "-B", str(build), f"-DCMAKE_C_FLAGS={flags}"],
                   check=True, capture_output=True)
    proc = subprocess.run([cmake, "--build", str(build), "--verbose"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "-fno-finite-math-only" in proc.stdout and (build / "libtricopter.a").exists()


def test_missing_compiler_is_reported_by_name():
    from tririse.toolchain.tools import CompilerMissing

    with pytest.raises(CompilerMissing, match="no-such-cc"):
        find_tool("no-such-cc")
