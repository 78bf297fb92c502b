"""Packaging prints no warnings: building the wheel and `pip install -e .` (what `make` runs) say nothing
on stderr and no setuptools warning on stdout."""
import os
import re
import shutil
import subprocess
import sys

import pytest

from tririse.core.paths import REPO


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    """A copy of the checkout, so that setuptools' build/ and egg-info land outside it."""
    src = tmp_path_factory.mktemp("pkg") / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", ".venv", "build", "results", "*.egg-info",
                                                             "__pycache__", ".pytest_cache"))
    return src


def _quiet(proc):
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    said = proc.stdout + proc.stderr
    assert "Warning" not in said and "warning" not in said, said[-3000:]


def test_building_the_wheel_prints_no_warnings(source, tmp_path):
    _quiet(subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-w",
                           str(tmp_path), str(source)], capture_output=True, text=True, timeout=600))


def test_an_editable_install_prints_no_warnings(source, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    # the venv sees this one's packages (pip, setuptools, the dependencies) without installing them
    site = next((venv / "lib").glob("python3*/site-packages"))
    (site / "deps.pth").write_text("".join(f"{p}\n" for p in sys.path if p.endswith("site-packages")))
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    _quiet(subprocess.run([str(venv / "bin" / "python"), "-m", "pip", "install", "--no-deps", "--no-build-isolation",
                           "-e", str(source)], capture_output=True, text=True, timeout=600, cwd=tmp_path, env=env))


def test_makes_list_of_the_package_files_covers_every_package_folder_and_prints_nothing(tmp_path):
    """The Makefile's stamp of the package's files (the strict editable install is redone when it changes) reads
    its folders from pyproject.toml's package-dir: a folder moved or added there is listed, and make says nothing
    (a stale folder name made find print an error before every run)."""
    make = shutil.which("make")
    assert make, "make is not installed"
    venv = tmp_path / "venv"
    proc = subprocess.run([make, "-s", f"VENV={venv}", f"{venv}/.files"], cwd=REPO, capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout == proc.stderr == "", proc.stdout + proc.stderr
    listed = {line.split("/", 1)[0] for line in (venv / ".files").read_text().splitlines()}
    text = (REPO / "pyproject.toml").read_text(encoding="utf-8")
    folders = set(re.findall(r'^"tririse[a-z.]*" = "([a-z_]+)"$', text, flags=re.MULTILINE))
    assert folders and listed == folders, (listed, folders)
