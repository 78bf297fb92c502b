"""A cache of generations keyed by everything the output is a function of, so that regenerating
(or checking) with nothing changed costs a hash of the sources instead of a derivation.

The key is codegen.outputs.inputs_hash over the derivation and generator sources (the installed tririse.core,
tririse.airframes, tririse.derive and tririse.codegen: *.py and the templates), the parameter vector, and the
versions of tririse, casadi, sympy and jinja2 (from the installed metadata, without importing them).  It is not
the input hash of
the files' banners (codegen.generate.input_hash), though both hash what the output is a function of: that one
hashes the derived expressions, which cost the derivation the cache is there to skip, while this one hashes the
sources they are derived from, which change with every edit (a comment too) that leaves the output as it was; as
a banner's hash it would call the files stale after such an edit, as a key it only costs one derivation.  An entry
is one JSON file ``<key>.json`` in the user's cache directory (``$TRIRISE_CACHE``, else
``$XDG_CACHE_HOME/tririse``, else ``~/.cache/tririse``), never in the installation.

An entry cannot lie: it is used only when its schema, its key, its file names (exactly those
generation makes) and the sha256 of every file check out; anything else is reported, ignored and
replaced by a fresh generation.
"""
from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Callable
from importlib import metadata, resources
from pathlib import Path

from tririse.core.files import Unreadable, read_regular

from .outputs import FunctionStats, Generation, inputs_hash, outputs
from .writer_manifest import OutputError, check_name
from .writer_report import write_file

SCHEMA = 1

def cache_dir() -> Path:
    if os.environ.get("TRIRISE_CACHE"):
        return Path(os.environ["TRIRISE_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "tririse"


def _sources() -> list[Path]:
    # core and the airframes too: their layout tables (fields, relations, defaults, codes) and an airframe's C
    # fragments are rendered into the output
    return [Path(str(resources.files(pkg))) for pkg in ("tririse.core", "tririse.airframes", "tririse.derive",
                                                        "tririse.codegen")]


def key(vehicle_vector, sources=None) -> str:
    """The cache key of a generation for ``vehicle_vector`` (the module's docstring says why it is not the
    input hash): the sha256 of every source file by its path, the vector and the versions."""
    files = {}
    for folder in _sources() if sources is None else sources:
        for path in sorted(folder.rglob("*")):
            if path.is_file() and (path.suffix == ".py" or path.parent.name == "templates") \
                    and not path.name.startswith("test_"):
                files[path.relative_to(folder.parent).as_posix()] = hashlib.sha256(path.read_bytes()).hexdigest()
    versions = {name: metadata.version(name) for name in ("tririse", "casadi", "sympy", "jinja2")}
    return inputs_hash({"sources": files, "vehicle": list(vehicle_vector), "versions": versions})


def entry(digest: str) -> Path:
    return cache_dir() / f"{digest}.json"


def _sha256(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def _write_entry(path: Path, digest: str, body: dict) -> None:
    """A cache entry: ``body`` with the schema and the key it is stored under, replacing whatever is
    there: the cache folder is tririse's, so a FIFO, a device or a link at an entry's name is removed
    first (write_file replaces only a regular file), and so is an empty folder; a full one is left and
    the write fails."""
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        if path.is_dir() and not path.is_symlink():
            path.rmdir()
        elif path.is_symlink() or path.exists() and not path.is_file():
            path.unlink()
    except OSError:
        pass
    write_file(path, json.dumps({"schema": SCHEMA, "key": digest, **body}, sort_keys=True))


class BadEntry(ValueError):
    """A cache entry that fails its checks; the message says which."""


def _read_entry(path: Path, digest: str) -> dict:
    """A cache entry's data, if it has this schema and key (FileNotFoundError if there is none; a
    FIFO, device or folder in its place is a BadEntry, reported at once instead of read)."""
    try:
        raw = read_regular(path)
    except Unreadable as exc:
        if exc.missing:
            raise FileNotFoundError(str(path)) from None
        raise BadEntry(str(exc).removeprefix(f"{path}: ")) from None
    try:
        data = json.loads(raw.decode("utf-8"))
    except RecursionError:
        raise BadEntry("its JSON nests too deep") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        raise BadEntry("unknown schema")
    if data.get("key") != digest:
        raise BadEntry("stored under another key")
    return data


def store(digest: str, g: Generation) -> None:
    _write_entry(entry(digest), digest, {"input_hash": g.input_hash, "files": g.files,
                                         "sha256": {n: _sha256(t) for n, t in g.files.items()},
                                         "stats": [list(s) for s in g.stats]})


def _verified(data: dict) -> Generation:
    files, hashes, stats = data.get("files"), data.get("sha256"), data.get("stats")
    expected = sorted(outputs())
    if not isinstance(files, dict) or sorted(files) != expected:
        raise BadEntry(f"files {sorted(files) if isinstance(files, dict) else files!r} are not {expected}")
    if not isinstance(hashes, dict):
        raise BadEntry("no sha256 table")
    for name, text in files.items():
        check_name(name)
        if not isinstance(text, str) or _sha256(text) != hashes.get(name):
            raise BadEntry(f"{name} does not match its sha256")
    if not isinstance(stats, list) or not all(
            isinstance(s, list) and len(s) == 3 and isinstance(s[0], str) and all(type(x) is int for x in s[1:])
            for s in stats):
        raise BadEntry("malformed statistics")
    if not isinstance(data.get("input_hash"), str):
        raise BadEntry("no input hash")
    return Generation(files, tuple(FunctionStats(*s) for s in stats), data["input_hash"], cached=True)


def load(digest: str, warn: Callable[[str], None] = lambda msg: None) -> Generation | None:
    """The verified cached generation, or None (``warn`` hears why an existing entry was ignored)."""
    path = entry(digest)
    try:
        return _verified(_read_entry(path, digest))
    except FileNotFoundError:
        return None
    except (OSError, ValueError, OutputError) as exc:
        warn(f"ignoring the cache entry {path}: {exc}; generating afresh")
        return None


#: The key material of the errata table, which depends on the sources alone (not on the vehicle).
_ERRATA = ("errata table",)


def _errata_entry(digest: str) -> Path:
    return cache_dir() / f"errata-{digest}.json"


def _evaluated_beside(table: Callable[[], list[dict]]) -> Callable[[], list[dict]]:
    """``table`` evaluated in a forked process while the caller goes on deriving (Linux, two cores or
    more: the checks and the derivation then share the wall time), or here when it is asked for.  The
    returned function waits for the rows; if the process failed, it evaluates them here, so that a
    failing check raises in this process as it would have."""
    import multiprocessing

    if sys.platform != "linux" or (os.cpu_count() or 1) < 2:
        return table
    ctx = multiprocessing.get_context("fork")
    receive, send = ctx.Pipe(duplex=False)

    def work() -> None:
        try:
            send.send(table())
        except BaseException:  # noqa: BLE001 - reported by evaluating again in the parent
            send.send(None)
        finally:
            send.close()

    process = ctx.Process(target=work, daemon=True)
    process.start()
    send.close()

    def rows() -> list[dict]:
        try:
            out = receive.recv()
        except EOFError:
            out = None
        process.join()
        return out if out is not None else table()

    return rows


def errata_rows(use_cache: bool = True, warn: Callable[[str], None] = lambda msg: None) -> Callable[[], list[dict]]:
    """derive.errata.table(), as a function that returns it: from a verified cache entry keyed by the
    sources alone, or evaluated beside the derivation (and cached when asked for).  Every generation
    needs it and no parameter changes it: a new vehicle re-derives the model but does not re-check the
    paper (the table's symbolic checks are a third of a cold generation)."""
    from tririse.derive import errata

    digest = key(_ERRATA)
    path = _errata_entry(digest)
    if use_cache:
        try:
            data = _read_entry(path, digest)
            rows = data.get("rows")
            if not (isinstance(rows, list) and all(isinstance(r, dict) for r in rows)
                    and _sha256(json.dumps(rows, sort_keys=True)) == data.get("sha256")):
                raise BadEntry("its rows are malformed or do not match their sha256")
            return lambda: rows
        except FileNotFoundError:
            pass
        except (OSError, ValueError) as exc:
            warn(f"ignoring the cache entry {path}: {exc}; checking the paper afresh")
    pending = _evaluated_beside(errata.table)

    def stored() -> list[dict]:
        rows = pending()
        try:
            _write_entry(path, digest, {"rows": rows, "sha256": _sha256(json.dumps(rows, sort_keys=True))})
        except (OSError, OutputError) as exc:  # a read-only cache costs speed, not correctness
            warn(f"could not store the errata table in the cache: {exc}")
        return rows

    return stored


def generation(vehicle, use_cache: bool = True, progress: Callable[[str], None] = lambda msg: None,
               warn: Callable[[str], None] = lambda msg: None) -> Generation:
    """Every generated file for ``vehicle``: from a verified cache entry, or derived (and cached)."""
    digest = key(vehicle.vector())
    hit = load(digest, warn) if use_cache else None
    if hit:
        return hit
    from .generate import generate

    progress("checking the paper's equations (errata) beside the derivation, or reading them from the cache")
    g = generate(vehicle, progress=progress, errata_rows=errata_rows(use_cache, warn))
    try:
        store(digest, g)
    except (OSError, OutputError) as exc:  # a read-only cache costs speed, not correctness
        warn(f"could not store the generation in the cache: {exc}")
    return g
