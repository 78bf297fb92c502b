"""A cache of generated/ keyed by everything the output is a function of, so that regenerating with
nothing changed costs a hash of the sources instead of a derivation.

The key is sha256 over the derivation and generator sources (derive/*.py, codegen/*.py, the
templates), the parameter vector, and the versions of tririse, casadi, sympy and jinja2 (read
from the installed metadata, without importing them).  An entry holds the files of one
generation; a hit returns them unchanged, so the output is byte-identical to a fresh run.
"""
from __future__ import annotations

import hashlib
import json
import os
from importlib import metadata
from pathlib import Path

from tririse.paths import REPO

SOURCES = (REPO / "derive", REPO / "codegen")
CACHE_DIR = Path(os.environ.get("TRIRISE_CACHE", REPO / ".cache" / "generated"))


def key(vehicle_vector) -> str:
    h = hashlib.sha256()
    for folder in SOURCES:
        for path in sorted(folder.rglob("*")):
            if path.is_file() and (path.suffix == ".py" or path.parent.name == "templates") \
                    and not path.name.startswith("test_"):
                h.update(str(path.relative_to(folder.parent)).encode())
                h.update(path.read_bytes())
    versions = {name: metadata.version(name) for name in ("tririse", "casadi", "sympy", "jinja2")}
    h.update(json.dumps({"vehicle": list(vehicle_vector), "versions": versions}, sort_keys=True).encode())
    return h.hexdigest()


def entry(digest: str) -> Path:
    """The folder of one cached generation (codegen.writer writes it, atomically)."""
    return CACHE_DIR / digest


def encode(files: dict[str, str], stats) -> dict[str, str]:
    return {ENTRY: json.dumps({"files": files, "stats": [list(s) for s in stats]}, sort_keys=True)}


def load(digest: str) -> tuple[dict[str, str], list[tuple]] | None:
    """The files and statistics of a cached generation, or None."""
    try:
        data = json.loads((entry(digest) / ENTRY).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data["files"], [tuple(s) for s in data["stats"]]


ENTRY = "generation.json"
