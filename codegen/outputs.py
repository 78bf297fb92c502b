"""The files one generation makes: each template ``templates/<name>.in.<ext>`` renders ``<name>.<ext>``.
A module of its own, without casadi or sympy, so that the cache can check an entry without them."""
from __future__ import annotations

from importlib import resources
from pathlib import Path

TEMPLATE_DIR = Path(str(resources.files("tririse.codegen") / "templates"))


def outputs() -> dict[str, str]:
    """Output file -> its template, in name order."""
    return {t.name.replace(".in.", ".", 1): t.name for t in sorted(TEMPLATE_DIR.glob("*.in.*"))}
