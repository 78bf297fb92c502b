"""The layers are a checked contract: import-linter's layers contract of pyproject.toml
([tool.importlinter]), run over the package as a wheel installs it and as `lint-imports` sees it from the
checkout (through the editable install, strict by default: setup.py), so that every folder's imports are seen."""
import os
import subprocess
import sys

import pytest

from conftest import installed_layout
from tririse.core.paths import REPO

# lint-imports' entry point, through this interpreter: its script need not sit beside it (a venv whose
# packages come from another's site-packages has none)
LINT = [sys.executable, "-c", "import sys; from importlinter.cli import lint_imports_command as c; sys.exit(c())"]


def _lint(cwd, pythonpath=None):
    env = {**os.environ, "PYTHONPATH": str(pythonpath)} if pythonpath else None
    return subprocess.run([*LINT, "--config", str(REPO / "pyproject.toml"), "--no-cache"], cwd=cwd, env=env,
                          capture_output=True, text=True)


@pytest.mark.parametrize("where", ["installed", "checkout"])
def test_imports_run_downward_only(tmp_path, where):
    if where == "installed":
        installed_layout(tmp_path / "site")
        proc = _lint(tmp_path / "site", pythonpath=tmp_path / "site")
    else:
        proc = _lint(REPO)
    assert proc.returncode == 0, proc.stdout + proc.stderr + (
        "\n(from the checkout: is the editable install strict? pip install -e . again)" if where == "checkout" else "")
    assert "2 kept, 0 broken" in proc.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    pkg = installed_layout(tmp_path / "site")
    model = pkg / "derive" / "model.py"
    model.write_text(model.read_text() + "\nfrom tririse.sim import scenario  # noqa: E402,F401\n")
    proc = _lint(tmp_path / "site", pythonpath=tmp_path / "site")
    assert proc.returncode == 1 and "tririse.derive.model -> tririse.sim.scenario" in proc.stdout, proc.stdout


def test_sim_does_not_import_verify(tmp_path):
    """The simulator builds and loads its C through the toolchain layer, not through verify/."""
    pkg = installed_layout(tmp_path / "site")
    closed_loop = pkg / "sim" / "closed_loop.py"
    closed_loop.write_text(closed_loop.read_text() + "\nfrom tririse.verify.oracle import model  # noqa: E402,F401\n")
    proc = _lint(tmp_path / "site", pythonpath=tmp_path / "site")
    assert proc.returncode == 1 and "tririse.sim.closed_loop -> tririse.verify.oracle.model" in proc.stdout, proc.stdout
