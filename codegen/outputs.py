"""The files one generation makes: each template ``templates/<name>.in.<ext>`` renders ``<name>.<ext>``;
and the one jinja2 environment every C file tririse writes is rendered with (the generated sources,
the checks' and the bench's drivers).  Without casadi or sympy, so that the cache can check an entry
without them."""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import jinja2

TEMPLATE_DIR = Path(str(resources.files("tririse.codegen") / "templates"))


def outputs() -> dict[str, str]:
    """Output file -> its template, in name order."""
    return {t.name.replace(".in.", ".", 1): t.name for t in sorted(TEMPLATE_DIR.glob("*.in.*"))}


def environment(folder: Path) -> jinja2.Environment:
    """jinja2 over the templates of ``folder``: StrictUndefined (a missing variable is an error), blocks
    trimmed, the trailing newline kept."""
    return jinja2.Environment(loader=jinja2.FileSystemLoader(folder), undefined=jinja2.StrictUndefined,
                              keep_trailing_newline=True, trim_blocks=True, lstrip_blocks=True)


def render(template: Path, **context) -> str:
    """The text of the template file ``template`` (``<name>.in.<ext>``) with ``context``."""
    template = Path(template)
    return environment(template.parent).get_template(template.name).render(**context)
