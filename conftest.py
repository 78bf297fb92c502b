"""Fixtures shared by the test folders: one generation per session, the paper's vehicle, and the
package laid out as installed."""
import json
import math
import shutil
import tomllib

import pytest

from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.core.paths import DEFAULT_PARAMS


@pytest.fixture(scope="session")
def paper_vehicle():
    return load_vehicle(DEFAULT_PARAMS)


@pytest.fixture(scope="session")
def paper():
    """scenarios/paper.toml, loaded."""
    from tririse.core.paths import PAPER_SCENARIO
    from tririse.sim.scenario import load_scenario

    return load_scenario(PAPER_SCENARIO)


@pytest.fixture(scope="session")
def generated(paper_vehicle):
    from tririse.codegen.generate import generate

    return generate(paper_vehicle)


@pytest.fixture(scope="session")
def generated_dir(generated, tmp_path_factory):
    """A fresh generation written to a temporary folder."""
    from tririse.codegen.writer import write_tree

    out = tmp_path_factory.mktemp("gen") / "generated"
    write_tree(generated.files, out)
    return out


@pytest.fixture
def mutated_generated(generated_dir, tmp_path):
    """mutate(function, pattern, text): a copy of generated/ whose C has the first match of the
    regex ``pattern`` inside ``function``'s computation, ``<function>_body`` (its group 1),
    replaced by ``text``; returns the folder."""
    import re

    def mutate(function: str, pattern: str, text: str):
        broken = tmp_path / "broken"
        broken.mkdir()
        for f in generated_dir.iterdir():
            (broken / f.name).write_bytes(f.read_bytes())
        src = (broken / "tricopter.c").read_text()
        hit = re.compile(pattern).search(src, src.index(f"int {function}_body("))
        (broken / "tricopter.c").write_text(src[:hit.start(1)] + text + src[hit.end(1):])
        return broken

    return mutate


def installed_layout(root):
    """A copy of the tririse package as a wheel installs it (pyproject's package-dir map, tests left
    out) under ``root``, to put on PYTHONPATH ahead of the editable install; returns root / "tririse"."""
    from tririse.core.paths import REPO

    mapping = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["package-dir"]
    for package, folder in sorted(mapping.items()):  # parents first, so that children land inside them
        target = root.joinpath(*package.split("."))
        shutil.copytree(REPO / folder, target, dirs_exist_ok=True,
                        ignore=shutil.ignore_patterns("test_*", "conftest.py", "__pycache__", "corpus"))
    return root / "tririse"


def _close(a, b) -> bool:
    """JSON values equal, floats to 1e-9 relative (loop margins pass through a numerical root search)."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(_close, a, b))
    if isinstance(a, float) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b


@pytest.fixture(scope="session")
def assert_committed():
    """assert_committed(folder, fresh, command): the outputs ``fresh`` (name -> text or bytes) of a figure
    command are what ``folder`` of the checkout holds: Markdown to the character, JSON to 1e-9; PNGs are not
    compared (their bytes follow matplotlib's version).  The message says how to regenerate (make figures)."""
    from tririse.core.paths import REPO

    def check(folder: str, fresh: dict, command: str) -> None:
        how = f"{folder} is stale: make figures (or {command} --out {folder} --overwrite-edited)"
        for name, data in sorted(fresh.items()):
            committed = REPO / folder / name
            if name.endswith(".md"):
                assert data == committed.read_text(encoding="utf-8"), f"{name}: {how}"
            elif name.endswith(".json"):
                assert _close(json.loads(data), json.loads(committed.read_text(encoding="utf-8"))), f"{name}: {how}"

    return check
