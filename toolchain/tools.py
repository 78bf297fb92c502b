"""Finding the programs tririse runs, and running one: ``run_tool`` is the one place that starts a
program and turns its failure into an exception that names the command and quotes its output."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

from tririse.core.inputs import ToolMissing

#: Debian packages of the tools whose package is not named like the tool.
PACKAGES = {"arm-none-eabi-gcc": "gcc-arm-none-eabi libnewlib-arm-none-eabi", "clang++": "clang",
            "arm-none-eabi-g++": "gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib",
            "arm-none-eabi-nm": "binutils-arm-none-eabi", "arm-none-eabi-size": "binutils-arm-none-eabi",
            "nm": "binutils", "qemu-system-arm": "qemu-system-arm", "callgrind_annotate": "valgrind",
            "g++": "g++"}
#: How much of a failed tool's output an error quotes (its end: where compilers and checkers say why).
QUOTED_CHARS = 4000


class CompilerMissing(ToolMissing, RuntimeError):
    """The C compiler (or another tool) a check needs is not installed; the CLI exits 2 with the message."""


class ToolFailed(RuntimeError):
    """A tool a check ran reported a failure (a compile error, a cppcheck finding, a non-zero exit, no
    end within its time); the message holds the command and its output, and the CLI exits 1 with it."""


def find_tool(name: str) -> str:
    """The path of a tool the checks need; CompilerMissing names it and its Debian package."""
    path = shutil.which(name)
    if path is None:
        raise CompilerMissing(f"'{name}' is not installed; the checks need it "
                              f"(Debian: apt-get install {PACKAGES.get(name, name)})")
    return path


def run_tool(cmd, *, check: bool = True, timeout: float | None = None, cwd: Path | None = None,
             env: dict | None = None, what: str | None = None) -> subprocess.CompletedProcess:
    """Run ``cmd`` (its first entry found with find_tool unless it is a path), its output captured as
    text.  With ``check`` a non-zero exit raises ToolFailed naming ``what`` (default: the command line)
    with the end of its output; so does a run that outlives ``timeout`` [s], whether or not ``check``."""
    cmd = [str(c) for c in cmd]
    if "/" not in cmd[0]:
        cmd[0] = find_tool(cmd[0])
    label = what or " ".join(cmd)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=cwd, env=env)
    except subprocess.TimeoutExpired:
        raise ToolFailed(f"{label}: did not finish within {timeout:g} s") from None
    if check and proc.returncode:
        output = (proc.stdout + proc.stderr).rstrip()
        raise ToolFailed(f"{label} failed:\n{output[-QUOTED_CHARS:]}\n(exit status {proc.returncode})")
    return proc
