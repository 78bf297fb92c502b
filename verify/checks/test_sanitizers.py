"""The host tests of the generated C, again with every C build under -fsanitize=address,undefined.

They run in a child pytest with TRIRISE_SANITIZE=1 (toolchain/build.py adds the flags) and the
sanitizer runtimes preloaded into Python, which ctypes needs; any report aborts the child.
"""
import os
import subprocess
import sys

from tririse.core.paths import REPO
from tririse.toolchain.build import compile_shared

TESTS = ("verify/checks/test_equivalence.py", "verify/checks/test_controller.py",
         "verify/checks/test_closed_loop_check.py::test_c_and_numpy_closed_loops_agree_over_a_whole_run",
         "sim/test_closed_loop.py::test_paper_scenario_holds_the_papers_claims")


def _runtime(name: str) -> str:
    path = subprocess.run(["gcc", f"-print-file-name={name}"], capture_output=True, text=True,
                          check=True).stdout.strip()
    assert os.path.isabs(path), f"gcc has no {name} (Debian: apt-get install gcc)"
    return path


def _env():
    return {**os.environ, "TRIRISE_SANITIZE": "1", "ASAN_OPTIONS": "detect_leaks=0:abort_on_error=1",
            "UBSAN_OPTIONS": "halt_on_error=1:print_stacktrace=1",
            "LD_PRELOAD": f"{_runtime('libasan.so')}:{_runtime('libubsan.so')}"}


def test_the_sanitized_build_is_instrumented(generated_dir, tmp_path, monkeypatch):
    """Compiled only: loading it needs the preloaded runtimes of the child process."""
    monkeypatch.setenv("TRIRISE_SANITIZE", "1")
    so = compile_shared(generated_dir, tmp_path / "lib.so")
    symbols = subprocess.run(["nm", "-D", str(so)], capture_output=True, text=True, check=True).stdout
    assert "__asan_report" in symbols and "__ubsan_handle" in symbols


def test_host_c_tests_pass_under_address_and_undefined_sanitizers():
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *TESTS],
                          cwd=REPO, env=_env(), capture_output=True, text=True)
    tail = (proc.stdout + proc.stderr)[-3000:]
    assert proc.returncode == 0, tail
    assert "passed" in tail and "ERROR: AddressSanitizer" not in tail and "runtime error" not in tail
