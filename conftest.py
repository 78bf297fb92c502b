"""Fixtures shared by the test folders: one generation per session, the paper's vehicle."""
import pytest

from tririse.config import load_vehicle
from tririse.paths import DEFAULT_PARAMS


@pytest.fixture(scope="session")
def paper_vehicle():
    return load_vehicle(DEFAULT_PARAMS)


@pytest.fixture(scope="session")
def paper():
    """scenarios/paper.toml, loaded."""
    from tririse.paths import PAPER_SCENARIO
    from tririse.verify.scenario import load_scenario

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
