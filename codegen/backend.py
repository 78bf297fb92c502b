"""The backend seam: one output language of a generation as a value passed to ``codegen.generate.generate``
(in the spirit of SymForce's ``CodegenConfig``), never a module global read behind the caller's back.

A backend is its templates (``codegen/templates/<output>.in.<ext>``), the comment syntax of their banners,
and, for the backend that prints the derived functions, the body printer and the literal formatting.  The
first backend of a generation prints (``C``: tricopter.h, tricopter.c, their CMakeLists.txt and the
derivation record); each further one wraps its output (``CPP``: the header-only C++ wrapper tricopter.hpp),
rendered from the same context plus its own, so a new output language is one more value here and one
template, with no change to generate.py.
"""
from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import jinja2
import sympy as sp
from jinja2 import meta

import tririse
from tririse.airframes.tricopter.tables import LAW_CODES, SATURATION_BITS, STATUS_CODES

from .c_printer import PrintedBody, c_literal, print_body
from .outputs import AIRFRAMES, TEMPLATE_DIR, environment, inputs_hash, outputs

#: The license of tririse and of the code it generates (LICENSE).
LICENSE = "MIT"

_C_COMMENT = ("/*", " *", " */")


def banner(filename: str, input_hash: str, comment: tuple[str, str, str]) -> str:
    """The one banner of every generated file: what made it, from what, and not to edit it; ``comment``
    is the (first, middle, last) line prefix of the file's block comment, or ``#`` alone for line comments."""
    first, mid, last = comment
    lines = [
        f"{filename}: generated — do not edit.",
        # jinja2 is not stamped: its rendering of these templates does not change between releases
        # (the golden test codegen/test_drift.py would show it), and a stamp would make every patch
        # release report the files stale.
        f"Generator: tririse {tririse.__version__} (codegen/generate.py); "
        f"casadi {ca.__version__}, sympy {sp.__version__}.",
        f"Input hash: sha256:{input_hash}",
        "Regenerate with `tririse generate`; `tririse check` fails when this file is stale.",
        f"SPDX-License-Identifier: {LICENSE} (the generated code may be embedded in any firmware)",
    ]
    if first == "#":
        return "\n".join(f"# {line}" for line in lines)
    return "\n".join([first, *(f"{mid} {line}".rstrip() for line in lines), last])


def _no_context() -> dict:
    return {}


@dataclass(frozen=True)
class Backend:
    """One output language: what it renders and how it writes code."""

    name: str
    templates: tuple[str, ...]  # file names in codegen/templates/
    comments: Mapping[str, tuple[str, str, str]]  # banner comment syntax per output suffix
    # a CasADi function's algorithm as statements (codegen.c_printer.print_body's signature); None for a
    # backend that wraps the printing backend's output instead of printing the functions again
    printer: Callable[..., PrintedBody] | None = None
    literal: Callable[[float], str] | None = None  # a finite double as a literal of the language, exactly
    context: Callable[[], dict] = _no_context  # template variables of its own, beside the printing backend's

    def outputs(self) -> dict[str, str]:
        """Output file -> its template."""
        return {out: tpl for out, tpl in outputs().items() if tpl in self.templates}

    def template_texts(self) -> dict[str, str]:
        """Template name -> its text, for its templates and every template they include (an airframe's C
        fragments, by their path under airframes/): what the output is a function of besides the context."""
        env = environment(TEMPLATE_DIR, AIRFRAMES)
        texts: dict[str, str] = {}
        todo = list(self.templates)
        while todo:
            name = todo.pop()
            if name not in texts:
                texts[name] = env.loader.get_source(env, name)[0]
                todo += [n for n in meta.find_referenced_templates(env.parse(texts[name])) if n is not None]
        return dict(sorted(texts.items()))

    def wrapped_hash(self, input_hash: str) -> str:
        """The input hash of a wrapping backend's files: the printing backend's (``input_hash``), which covers
        everything that output is a function of, and this backend's templates."""
        return inputs_hash({"wraps": input_hash, "templates": self.template_texts()})

    def render(self, env: jinja2.Environment, context: Mapping, input_hash: str) -> dict[str, str]:
        """Every output of this backend, as {file: text}: ``context`` and its own variables, which may not
        shadow a shared one."""
        own = self.context()
        if clash := sorted(set(own) & set(context)):
            raise ValueError(f"backend {self.name}: its template variables {clash} shadow the shared context")
        return {out: env.get_template(tpl).render(banner=banner(out, input_hash, self.comments[Path(out).suffix]),
                                                  **context, **own)
                for out, tpl in self.outputs().items()}


C = Backend("C", templates=("CMakeLists.in.txt", "derivation.in.md", "tricopter.in.c", "tricopter.in.h"),
            comments={".h": _C_COMMENT, ".c": _C_COMMENT, ".txt": ("#", "#", "#"), ".md": ("<!--", "", "-->")},
            printer=print_body, literal=c_literal)


def _cpp_context() -> dict:
    """The C enums as C++ scoped enums (enum class <name>, each enumerator without the C prefix and valued
    by the C one); the struct accessors come from the shared context's layout tables."""
    return {"cpp_enums": [{"name": name, "c": c_name, "codes": [
        {"name": c.name.removeprefix(prefix), "c": f"TRI_{c.name}", "doc": c.doc} for c in codes]}
        for name, c_name, codes, prefix in (("Status", "tri_status", STATUS_CODES, ""),
                                            ("Law", "tri_law", LAW_CODES, "LAW_"),
                                            ("Saturation", "tri_saturation", SATURATION_BITS, "SAT_"))]}


CPP = Backend("C++", templates=("tricopter.in.hpp",), comments={".hpp": _C_COMMENT}, context=_cpp_context)

#: Every backend of a generation; the first prints the functions, the others wrap its output.
BACKENDS: tuple[Backend, ...] = (C, CPP)
