"""The files one generation makes: each template ``templates/<name>.in.<ext>`` renders ``<name>.<ext>`` (including, by
their path under airframes/, an airframe's C fragments); and the one jinja2 environment every C file tririse writes is
rendered with (the generated sources, the checks' and the bench's drivers).  Without casadi or sympy, so that the
cache can check an entry without them."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import NamedTuple

import jinja2

TEMPLATE_DIR = Path(str(resources.files("tririse.codegen") / "templates"))
#: The airframes' folders: a template includes an airframe's C fragments by their path in it
#: ("tricopter/templates/allocation.in.c").
AIRFRAMES = Path(str(resources.files("tririse.airframes")))


class FunctionStats(NamedTuple):
    name: str
    n_instructions: int  # CasADi's instructions of the function
    n_operations: int


@dataclass(frozen=True)
class Generation:
    """One generation: every file of generated/ as {relative path: text}, what each function costs, the
    input hash in the files' banners, and whether it came from codegen.cache."""

    files: dict[str, str]
    stats: tuple[FunctionStats, ...]
    input_hash: str
    cached: bool


def inputs_hash(payload: dict) -> str:
    """sha256 over the JSON (sorted keys) of ``payload``, a description of what an output is a function of:
    the one hashing behind the banners' input hash (codegen.generate.input_hash, Backend.wrapped_hash) and
    the cache key (codegen.cache.key)."""
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def outputs() -> dict[str, str]:
    """Output file -> its template, in name order."""
    return {t.name.replace(".in.", ".", 1): t.name for t in sorted(TEMPLATE_DIR.glob("*.in.*"))}


def environment(*folders: Path) -> jinja2.Environment:
    """jinja2 over the templates of ``folders`` (the first holding a name wins): StrictUndefined (a missing
    variable is an error), blocks trimmed, the trailing newline kept."""
    return jinja2.Environment(loader=jinja2.FileSystemLoader(folders), undefined=jinja2.StrictUndefined,
                              keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)


def render(template: Path, **context) -> str:
    """The text of the template file ``template`` (``<name>.in.<ext>``) with ``context``."""
    template = Path(template)
    return environment(template.parent).get_template(template.name).render(**context)
