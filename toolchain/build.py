"""Compiling the generated C (and the harnesses built with it) on the host, under the strict flags."""
from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from tririse.core.inputs import InputError

from .tools import ToolFailed, find_tool, run_tool

STRICT_FLAGS = ("-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic")
#: With TRIRISE_SANITIZE=1 every host build is instrumented; verify/checks/test_sanitizers.py runs the C
#: tests that way in a child process with the sanitizer runtimes preloaded into Python.
SANITIZE_FLAGS = ("-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-fno-omit-frame-pointer", "-g")


def _sanitize() -> tuple[str, ...]:
    return SANITIZE_FLAGS if os.environ.get("TRIRISE_SANITIZE") == "1" else ()


class CompileFailed(InputError, RuntimeError):
    """The compiler refused the C or could not write its output; the message holds its output, and the
    CLI exits 2 with it (a folder of C that does not compile is bad input, a full disk the machine's)."""


def compile_c(source_dir: Path, out: Path, flags, compiler: str = "gcc", libs=(), sources=None, include=()) -> Path:
    """Compile ``sources`` (default: generated tricopter.c) with generated/ and ``include`` on the include
    path and the strict flags; CompileFailed with the compiler's output."""
    sources = [Path(source_dir) / "tricopter.c"] if sources is None else sources
    cmd = [find_tool(compiler), *STRICT_FLAGS, *flags, *_sanitize(), f"-I{source_dir}",
           *(f"-I{d}" for d in include), *sources, "-o", out, *libs]
    try:
        run_tool(cmd)
    except ToolFailed as exc:
        raise CompileFailed(f"{exc}\n(the C in {source_dir} does not compile as it stands: edited or truncated, "
                            "or the compiler could not write its output: a full disk or TMPDIR, a file size limit)"
                            ) from None
    return Path(out)


def compile_object(source_dir: Path, out: Path, compiler: str = "gcc", extra=(), source: Path | None = None) -> Path:
    """An object file of ``source`` (default tricopter.c), with ``extra`` flags after the strict ones."""
    return compile_c(source_dir, out, (*extra, "-c"), compiler, sources=None if source is None else [source])


def compile_shared(source_dir: Path, out: Path, compiler: str = "gcc", opt: str = "-O2", sources=(), include=(),
                   extra=()) -> Path:
    """A shared library of tricopter.c and ``sources``, for ctypes."""
    return compile_c(source_dir, out, (opt, "-fPIC", "-shared", *extra), compiler, libs=("-lm",),
                     sources=[Path(source_dir) / "tricopter.c", *sources], include=include)


def strict_builds(source_dir: Path, progress=lambda msg: None) -> None:
    """tricopter.c compiled with gcc and clang (when installed) under STRICT_FLAGS, in double and float;
    CompileFailed with the compiler's output on the first warning."""
    with tempfile.TemporaryDirectory() as tmp:
        for cc in ("gcc", "clang"):
            if cc == "clang" and shutil.which(cc) is None:
                progress("clang is not installed: not compiled with clang here (the tests require it)")
                continue
            for label, extra in (("double", ()), ("float", ("-DTRI_SINGLE_PRECISION",))):
                compile_object(source_dir, Path(tmp) / f"{cc}-{label}.o", cc, extra)
                progress(f"compiled with {cc} {' '.join(STRICT_FLAGS)} ({label}): ok")
