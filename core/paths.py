"""Where tririse's data is.  The parameter files, scenarios and C harnesses ship inside the package
and are found through importlib.resources, so every command works from an installed wheel, in any
directory.  Nothing is written into the installation: output folders default to the current
directory, and the cache lives in the user's cache directory (codegen.cache)."""
from importlib import resources
from pathlib import Path

import tririse


def _data(package: str, name: str) -> Path:
    return Path(str(resources.files(package) / name))


DEFAULT_PARAMS = _data("tririse.airframes.tricopter", "paper.toml")  # the paper's vehicle
PAPER_SCENARIO = _data("tririse.scenarios", "paper.toml")
SCENARIOS = PAPER_SCENARIO.parent  # scenarios/, with the suite in scenarios/suite/
GENERATED = Path("generated")  # relative to the current directory
RESULTS = Path("results")


def _checkout() -> Path | None:
    root = Path(tririse.__file__).resolve().parents[1]  # cli/ is the package tririse in a checkout
    return root if (root / "pyproject.toml").is_file() and (root / "cli" / "__init__.py").is_file() else None


#: The source checkout tririse runs from (an editable install), or None when installed from a wheel.
#: Only the tests and `tririse fuzz --merge` (which adds to the committed corpus) use it.
REPO = _checkout()
