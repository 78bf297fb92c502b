"""Fixtures shared by the test folders: one generation per session, the paper's vehicle."""
import pytest

from tririse.config import load_vehicle
from tririse.paths import DEFAULT_PARAMS


@pytest.fixture(scope="session")
def paper_vehicle():
    return load_vehicle(DEFAULT_PARAMS)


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
