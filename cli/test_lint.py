"""The checkout passes ruff with the configuration of pyproject.toml ([tool.ruff]: the house line length,
pyflakes, pycodestyle, isort, bugbear, pyupgrade), at the version the [test] extra pins: another version
checks other rules, so it fails here rather than passing or failing for its own reasons.  A missing ruff
fails too (a skip would read as a pass in CI)."""
import re
import shutil
import subprocess
import sys
import tomllib
from importlib import util

from tririse.core.paths import REPO


def _pinned() -> str:
    """The version of ruff the [test] extra of pyproject.toml pins (``ruff==X.Y.Z``)."""
    extra = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]
    return next(r.removeprefix("ruff==") for r in extra["test"] if r.startswith("ruff=="))


def _ruff() -> list[str]:
    """The command that runs ruff: the one installed beside this interpreter's packages (the [test]
    extra's), else the one on PATH."""
    if util.find_spec("ruff") is not None:
        return [sys.executable, "-m", "ruff"]
    found = shutil.which("ruff")
    assert found, "ruff is not installed: pip install -e '.[test]'"
    return [found]


def _check(*args: str) -> subprocess.CompletedProcess:
    """``ruff check`` from the checkout (which finds pyproject.toml there), writing no cache into it."""
    return subprocess.run([*_ruff(), "check", "--no-cache", "--output-format", "concise", *args], cwd=REPO,
                          capture_output=True, text=True)


def test_ruff_is_the_pinned_version():
    version = subprocess.run([*_ruff(), "--version"], capture_output=True, text=True, check=True).stdout
    assert re.fullmatch(r"ruff (\S+)\s*", version).group(1) == _pinned(), version


def test_the_code_passes_ruff():
    proc = _check(".")
    assert proc.returncode == 0, f"ruff check found (fix them; do not run `ruff format`):\n{proc.stdout}{proc.stderr}"


def test_the_configuration_flags_a_long_line_and_a_zip_without_strict_but_not_the_arm_length_l(tmp_path):
    """The rules the checkout is held to are the configured ones: 120 columns, bugbear's zip(strict=),
    and E741 off for the paper's arm length l."""
    bad = tmp_path / "bad.py"
    bad.write_text(f"l = 1\nx = list(zip([l], [2]))\ny = {'1' * 120}\n")
    proc = _check("--config", str(REPO / "pyproject.toml"), str(bad))
    found = set(re.findall(r":\d+:\d+: ([A-Z]+\d+) ", proc.stdout))
    assert proc.returncode == 1 and found == {"B905", "E501"}, proc.stdout + proc.stderr
