"""Single files the writer replaces (see ``writer``): a cache entry (``write_file``) and reports
(``--json``, ``write_report``), which replace only an earlier report (a JSON object whose ``generator``
is ``"tririse"``), never a reserved name, a generated file or a user's."""
from __future__ import annotations

import json
import os
from pathlib import Path

from .writer_fs import _Dir
from .writer_manifest import _RESERVED, MANIFEST_MAX_BYTES, STAGING, OutputError, _encode, _manifest


def _replace_file(parent: _Dir, name: str, data: bytes) -> None:
    """Put ``data`` at ``name`` in ``parent`` atomically: a sibling temporary, then a rename."""
    tmp = f".{name}.tririse-tmp-{os.getpid()}"
    try:
        parent.write_new(tmp, data)
        parent.replace(tmp, parent, name)
    except BaseException:
        try:
            parent.unlink(tmp)
        except OSError:
            pass
        raise


def write_file(path: Path, content: str | bytes) -> None:
    """Replace one file (a cache entry) atomically.  Only a regular file is replaced: a rename over a
    symlink, a device or a FIFO would put a file in its place (``/dev/full`` replaced the device)."""
    path = Path(path)
    try:
        with _Dir(str(path.parent), None) as parent:
            what = parent.kind(path.name)
            if what not in (None, "file"):
                raise OutputError(f"{path}: is a {what}, not a regular file; only a regular file is "
                                  "replaced")
            _replace_file(parent, path.name, _encode(content))
    except OSError as exc:
        raise OutputError(f"{exc.filename or path}: cannot write: {exc.strerror or exc}; "
                          "the previous file is intact") from None


def report_text(report: dict) -> str:
    """A report as tririse writes it: JSON with ``"generator": "tririse"``, which marks a file as
    a report that a later one may replace."""
    return json.dumps({**report, "generator": "tririse"}, indent=1, sort_keys=True) + "\n"


def _report_refusal(path: Path, parent: _Dir) -> str | None:
    """Why a report must not be written at ``path`` (None: it may)."""
    real = Path(os.path.realpath(path.parent)) / path.name  # the folders the user named, resolved
    if path.name in _RESERVED or STAGING in path.parts or STAGING in real.parts:
        return "is a name tririse keeps for its own bookkeeping in an output folder"
    for folder in real.parents:  # an output folder above it names it: a generated file
        try:
            with _Dir(str(folder), None) as d:
                named = _manifest(d)
        except (OSError, OutputError):
            continue  # no output folder tririse can read
        if real.relative_to(folder).as_posix() in named:
            return f"is a file tririse generated (the manifest of {folder} names it)"
    what = parent.kind(path.name)
    if what is None:
        return None
    if what != "file":
        return f"is a {what}, not a regular file"
    raw = parent.read(path.name, MANIFEST_MAX_BYTES + 1)
    try:
        if len(raw) <= MANIFEST_MAX_BYTES and json.loads(raw.decode("utf-8")).get("generator") == "tririse":
            return None
    except (ValueError, AttributeError, RecursionError):
        pass
    return "exists and is not a report tririse wrote"


def write_report(path: Path, report: dict) -> None:
    """Write ``report`` as JSON (``report_text``) to the file ``path``, atomically.  Only a new file
    or an earlier tririse report is replaced; OutputError, changing nothing, for a name tririse
    keeps (its manifest, lock, staging folder or anything in it), a file an output folder's manifest
    names, a symlink, device, FIFO or folder, or any other existing file."""
    path = Path(path)
    try:
        with _Dir(str(path.parent), None) as parent:
            why = _report_refusal(path, parent)
            if why is not None:
                raise OutputError(f"{path}: {why}, so the report is not written there; name a new file, or "
                                  "one an earlier report was written to ('-' for standard output)")
            _replace_file(parent, path.name, report_text(report).encode())
    except OSError as exc:
        raise OutputError(f"{exc.filename or path}: cannot write the report: {exc.strerror or exc}; "
                          "the previous file is intact") from None
