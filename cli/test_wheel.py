"""tririse as users install it: the wheel, in a fresh venv, run from a directory outside the checkout.
Every command that users run works there, nothing is written into the installation, and the
documented downstream CI job (examples/downstream/ci.yml) and pre-commit hook (.pre-commit-hooks.yaml)
do what they say."""
import hashlib
import os
import shutil
import subprocess
import sys
import textwrap

import pytest
import yaml

from tririse.core.paths import REPO

SCENARIO = textwrap.dedent("""
    [simulation]
    duration_s = 3.0
    plant_substeps = 1
    [plant]
    from = "params/vehicle.toml"
    m = 0.55
    [controller]
    from = "params/vehicle.toml"
    [gains]
    position_poles = [[-2, -2], [-2, -2], [-2, -2]]
    alpha_eta = [5, 5, 5]
    beta_eta = [2, 2, 2]
    k_s = [19, 19, 19]
    h_eta = [25, 3.5, 2.5]
    [initial]
    xi_m = [0.2, 0, 1.8]
    [reference]
    kind = "hover"
    position_m = [0, 0, 2]
""")


def _run(cmd, cwd, env, ok=True):
    proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=900)
    if ok:
        assert proc.returncode == 0, f"{cmd}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


def _snapshot(folder):
    return {p.relative_to(folder).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(bin folder, site-packages/tririse, a clean environment) of the wheel in a fresh venv."""
    tmp = tmp_path_factory.mktemp("wheel")
    # built from a copy, so that setuptools' build/ folder neither lands in the checkout nor carries stale files
    src = tmp / "src"
    shutil.copytree(REPO, src, ignore=shutil.ignore_patterns(".git", ".venv", "build", "results", "*.egg-info",
                                                             "__pycache__", ".pytest_cache"))
    _run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation", "-w", str(tmp / "dist"),
          str(src)], cwd=tmp, env=os.environ)
    (wheel,) = (tmp / "dist").glob("tririse-*.whl")
    _run([sys.executable, "-m", "venv", str(tmp / "venv")], cwd=tmp, env=os.environ)
    venv_bin = tmp / "venv" / "bin"
    _run([str(venv_bin / "pip"), "install", "--quiet", str(wheel)], cwd=tmp, env=os.environ)
    site = next((tmp / "venv" / "lib").glob("python3*/site-packages"))
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV", "TRIRISE_"))}
    env.update(PATH=f"{venv_bin}{os.pathsep}{env['PATH']}", HOME=str(tmp / "home"), XDG_CACHE_HOME=str(tmp / "xdg"))
    return venv_bin, site / "tririse", env, tmp / "xdg" / "tririse"


@pytest.fixture
def downstream(tmp_path):
    """A firmware repository outside the checkout, with its own vehicle parameters and scenario."""
    root = tmp_path / "firmware-repo"
    (root / "params").mkdir(parents=True)
    (root / "params" / "vehicle.toml").write_text((REPO / "airframes" / "tricopter" / "paper.toml").read_text()
                                                  .replace("m = 0.5 ", "m = 0.6 "))
    (root / "hover.toml").write_text(SCENARIO)
    (root / "NOTES.md").write_text("the user's own notes")
    return root


def test_the_wheel_ships_data_and_no_tests(installed):
    _, pkg, _, _ = installed
    files = set(_snapshot(pkg))
    assert {"airframes/tricopter/paper.toml", "scenarios/paper.toml", "scenarios/suite/hover.toml",
            "scenarios/suite/combined.toml", "sim/sim_harness.c", "verify/pil/pil_main.c",
            "verify/fuzz/fuzz_controller_step.c", "codegen/templates/tricopter.in.c",
            "airframes/tricopter/templates/allocation.in.c"} <= files
    assert not [f for f in files if f.rsplit("/", 1)[-1].startswith("test_") or f.endswith("conftest.py")]
    assert (pkg.parent / "tririse-0.1.0.dist-info" / "licenses" / "LICENSE").is_file()


def test_every_command_works_from_the_wheel_outside_the_checkout(installed, downstream):
    venv_bin, pkg, env, cache = installed
    before = _snapshot(pkg)
    tririse = str(venv_bin / "tririse")
    run = lambda *args, **kw: _run([tririse, *args], cwd=downstream, env=env, **kw)  # noqa: E731
    assert run("--version").stdout.strip() == "tririse 0.1.0"
    version = _run([str(venv_bin / "python"), "-m", "tririse", "--version"], downstream, env).stdout
    assert version.strip() == "tririse 0.1.0"
    run("generate")  # the paper's vehicle, into ./generated
    run("check")
    run("generate", "--params", "params/vehicle.toml", "--out", "firmware/tricopter")
    assert "p->m = TRI_C(0.6);" in (downstream / "firmware" / "tricopter" / "tricopter.c").read_text()
    out = run("check", "--params", "params/vehicle.toml", "--generated", "firmware/tricopter").stdout
    assert "up to date" in out
    assert "all functions agree" in run("verify", "--generated", "firmware/tricopter", "-n", "20").stdout
    run("simulate", "hover.toml", "--out", "sim", "--generated", "firmware/tricopter")
    assert {"metrics.json", "timeseries.csv", "attitude_errors.png"} <= {p.name for p in (downstream / "sim").iterdir()}
    run("suite", "--out", "suite", "--generated", "generated")  # the shipped suite, found in the installation
    assert {"suite.json", "suite.md", "suite.png"} <= {p.name for p in (downstream / "suite").iterdir()}
    refused = run("generate", "--out", ".", ok=False)  # the repository itself: refused, nothing deleted
    assert refused.returncode == 2 and "NOTES.md" in refused.stderr
    assert (downstream / "NOTES.md").read_text() == "the user's own notes"
    assert _snapshot(pkg) == before  # nothing written into the installation
    # the two generations and the errata table they share, cached in the user's cache folder
    assert len(list(cache.glob("errata-*.json"))) == 1 and len(list(cache.glob("*.json"))) == 3


def test_the_documented_downstream_ci_job_passes_and_fails_when_it_should(installed, downstream):
    """Runs the tririse steps of examples/downstream/ci.yml in a downstream repository."""
    _, _, env, _ = installed
    job = yaml.safe_load((REPO / "examples" / "downstream" / "ci.yml").read_text())
    steps = [s["run"] for s in next(iter(job["jobs"].values()))["steps"]
             if "run" in s and s["run"].startswith("tririse")]
    assert len(steps) == 2
    shell = lambda cmd: subprocess.run(cmd, shell=True, cwd=downstream, env=env, capture_output=True, text=True)  # noqa
    assert shell("tririse generate --params params/vehicle.toml --out firmware/tricopter").returncode == 0
    for step in steps:
        proc = shell(step)
        assert proc.returncode == 0, step + proc.stdout + proc.stderr
    import json

    assert json.loads((downstream / "check.json").read_text())["up_to_date"] is True
    assert json.loads((downstream / "verify.json").read_text())["ok"] is True
    # an edit to the parameters without regeneration fails the first step
    vehicle = downstream / "params" / "vehicle.toml"
    vehicle.write_text(vehicle.read_text().replace("m = 0.6 ", "m = 0.7 "))
    proc = shell(steps[0])
    assert proc.returncode == 1 and "tririse generate --params params/vehicle.toml" in proc.stdout
    # every banner carries the input hash, which covers the parameters (the C++ wrapper's chains from the C's)
    assert json.loads((downstream / "check.json").read_text())["stale"] == [
        "CMakeLists.txt", "derivation.md", "tricopter.c", "tricopter.h", "tricopter.hpp"]


def test_the_pre_commit_hook_passes_a_fresh_generation_and_blocks_a_stale_one(installed, downstream):
    """pre-commit try-repo installs the hook from this checkout, as a user's .pre-commit-config.yaml would."""
    pre_commit = shutil.which("pre-commit", path=os.path.dirname(sys.executable))
    assert pre_commit, "pre-commit is not installed (the test extra: pip install -e '.[test]')"
    venv_bin, _, env, _ = installed
    env = {**env, "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@example.invalid", "GIT_COMMITTER_NAME": "t",
           "GIT_COMMITTER_EMAIL": "t@example.invalid", "PRE_COMMIT_HOME": str(downstream.parent / "pre-commit")}
    _run([str(venv_bin / "tririse"), "generate", "--params", "params/vehicle.toml", "--out", "generated"],
         downstream, env)
    _run(["git", "init", "-q"], downstream, env)
    _run(["git", "add", "-A"], downstream, env)
    hook = [pre_commit, "try-repo", str(REPO), "tririse-check", "--all-files"]
    assert "Passed" in _run(hook, downstream, env).stdout
    vehicle = downstream / "params" / "vehicle.toml"
    vehicle.write_text(vehicle.read_text().replace("m = 0.6 ", "m = 0.7 "))
    _run(["git", "add", "-A"], downstream, env)
    proc = _run(hook, downstream, env, ok=False)
    assert proc.returncode == 1 and "Failed" in proc.stdout and "out of date" in proc.stdout
