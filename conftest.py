"""Fixtures shared by the test folders: one generation per session, the paper's vehicle, and the
package laid out as installed."""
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
