"""The layers are a checked contract: import-linter's layers contract of pyproject.toml
([tool.importlinter]) over the package as installed, so that every folder's imports are seen."""
import os
import shutil
import subprocess
import sys

from conftest import installed_layout
from tririse.core.paths import REPO


def _lint(site):
    lint = shutil.which("lint-imports", path=os.path.dirname(sys.executable))
    assert lint, "import-linter is not installed (the test extra: pip install -e '.[test]')"
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run([lint, "--config", str(REPO / "pyproject.toml"), "--no-cache"], cwd=site, env=env,
                          capture_output=True, text=True)


def test_imports_run_downward_only(tmp_path):
    installed_layout(tmp_path / "site")
    proc = _lint(tmp_path / "site")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 kept, 0 broken" in proc.stdout


def test_an_upward_import_breaks_the_contract(tmp_path):
    pkg = installed_layout(tmp_path / "site")
    model = pkg / "derive" / "model.py"
    model.write_text(model.read_text() + "\nfrom tririse.sim import scenario  # noqa: E402,F401\n")
    proc = _lint(tmp_path / "site")
    assert proc.returncode == 1 and "tririse.derive.model -> tririse.sim.scenario" in proc.stdout, proc.stdout
