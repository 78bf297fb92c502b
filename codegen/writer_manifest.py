"""The writer's names and ownership by content (see ``writer``): the reserved entries of an output folder,
OutputError, the manifest, and the survey that tells tririse's files from edited and foreign ones."""
from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from itertools import zip_longest
from pathlib import PurePosixPath

from .writer_fs import _ancestors, _Dir

MANIFEST = ".tririse-manifest.json"
LOCK = ".tririse.lock"
STAGING = ".tririse-staging"
#: Inside the staging folder: the names a run will stage, written (and fsync'd) before any of them.
PLAN = ".tririse-plan"
_RESERVED = {MANIFEST, LOCK, STAGING}  # the output folder's entries that are tririse's own
#: A manifest lists ~150 bytes a file; anything larger than this was not written by tririse.
MANIFEST_MAX_BYTES = 16 << 20
#: Foreign entries named in a refusal (the rest are counted).
_SHOWN = 5


class OutputError(Exception):
    """The output folder cannot be written as asked; the message names the folder and the file."""


def check_name(name: str) -> str:
    """``name`` if it is a relative path inside an output folder, else OutputError."""
    p = PurePosixPath(name)
    if not name or "\\" in name or "\0" in name or p.is_absolute() \
            or any(part in ("", ".", "..") for part in name.split("/")) or p.parts[0] in _RESERVED | {PLAN}:
        raise OutputError(f"file name {name!r} is not a plain relative path inside the output folder")
    return name


def _show(name: str) -> str:
    """A name as a message shows it: quoted when it holds a newline or another unprintable character."""
    return name if name.isprintable() else repr(name)


def _encode(content: str | bytes) -> bytes:
    # text is written as UTF-8 with "\n" line ends on every platform
    return content if isinstance(content, bytes) else content.encode("utf-8")


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _manifest_text(files: dict[str, bytes], replaces: dict[str, str] | None = None) -> bytes:
    body = {"generator": "tririse", "files": {n: _sha256(files[n]) for n in sorted(files)}}
    if replaces:  # the journal's record of the edits this run was told to overwrite
        body["replaces"] = replaces
    return (json.dumps(body, indent=1, sort_keys=True) + "\n").encode()


def _is_sha(h) -> bool:
    return isinstance(h, str) and len(h) == 64 and all(c in "0123456789abcdef" for c in h)


def _read_manifest(d: _Dir, name: str = MANIFEST) -> tuple[dict[str, str], dict[str, str]] | None:
    """({name: sha256}, {name: sha256 of an edit to overwrite}) of the manifest ``name`` in ``d``, or
    None if there is none; OutputError if it is anything but a manifest tririse wrote."""
    where = d.show(name)
    kind = d.kind(name)
    if kind is None:
        return None
    if kind != "file":
        raise OutputError(f"{where}: is a {kind}, not the manifest tririse writes; remove it by hand "
                          "if the folder is yours")
    raw = d.read(name, MANIFEST_MAX_BYTES + 1)
    if len(raw) > MANIFEST_MAX_BYTES:
        raise OutputError(f"{where}: larger than {MANIFEST_MAX_BYTES >> 20} MiB, so not a manifest tririse "
                          "wrote; remove it by hand if the folder is yours")
    try:
        data = json.loads(raw.decode("utf-8"))
        files, replaces = data["files"], data.get("replaces", {})
        if data.get("generator") != "tririse" or not isinstance(files, dict) or not isinstance(replaces, dict) \
                or not all(_is_sha(h) for h in [*files.values(), *replaces.values()]):
            raise ValueError
        return {check_name(n): h for n, h in files.items()}, {check_name(n): h for n, h in replaces.items()}
    except (ValueError, KeyError, TypeError, RecursionError, OutputError):
        raise OutputError(f"{where}: not a manifest tririse can read; remove it by hand if the folder is yours") \
            from None


def _manifest(d: _Dir) -> dict[str, str]:
    m = _read_manifest(d)
    return m[0] if m else {}


@dataclass
class _State:
    """What an output folder holds, by owner."""
    manifest: dict[str, str]
    owned: set[str] = field(default_factory=set)  # named by the manifest, with its bytes
    edited: set[str] = field(default_factory=set)  # named by the manifest, a regular file with other bytes
    foreign: list[str] = field(default_factory=list)  # everything else; folders end in '/'


def _walk(d: _Dir, folders: set[str], visit, prefix: str = "") -> None:
    """Call ``visit(d, name, rel, kind)`` for every entry below ``d`` (``rel``: its path from the
    top), descending only into the real folders named in ``folders``, never through a symlink."""
    for name, kind in d.entries():
        rel = prefix + name
        if kind == "folder" and rel in folders:
            with d.sub(name) as sub:
                _walk(sub, folders, visit, rel + "/")
        else:
            visit(d, name, rel, kind)


def _survey(root: _Dir, manifest: dict[str, str], pending: dict[str, str]) -> _State:
    """Classify every entry below ``root``, never following a symlink.  ``pending``: the manifest of
    a complete staging not yet committed, whose files are tririse's too."""
    state = _State(manifest)
    names = set(manifest) | set(pending)

    def visit(d: _Dir, name: str, rel: str, kind: str) -> None:
        if rel in _RESERVED:
            return
        if kind == "file" and rel in names:
            h = d.sha256(name)
            if h is not None and h in (manifest.get(rel), pending.get(rel)):
                state.owned.add(rel)
            elif rel in manifest:
                state.edited.add(rel)
            else:
                state.foreign.append(rel)
        else:
            state.foreign.append(rel + "/" if kind == "folder" else rel)

    _walk(root, {a for n in names for a in _ancestors(n)}, visit)
    return state


def _listing(names: list[str]) -> str:
    """The first few of ``names`` for a message, and how many more there are."""
    shown = ", ".join(map(_show, names[:_SHOWN]))
    return shown + (f" and {len(names) - _SHOWN} more" if len(names) > _SHOWN else "")


def _short(line: str | None) -> str:
    if line is None:
        return "(no such line)"
    return repr(line if len(line) <= 40 else line[:40] + "…")


def _first_difference(name: str, have: bytes, want: bytes) -> str:
    """'name:line: yours …, tririse's …' at the first line where ``have`` and ``want`` differ."""
    mine, new = have.decode("utf-8", "replace").split("\n"), want.decode("utf-8", "replace").split("\n")
    for i, (a, b) in enumerate(zip_longest(mine, new), 1):
        if a != b:
            return f"{_show(name)}:{i}: yours {_short(a)}, tririse's {_short(b)}"
    return f"{_show(name)}: differs beyond the first MiB" if max(len(have), len(want)) >= 1 << 20 \
        else f"{_show(name)}: differs"


def _blocks(name: str, blocked: set[str]) -> bool:
    """Whether writing the file ``name`` would replace, or write into or over, an entry in ``blocked``."""
    return name in blocked or name + "/" in blocked \
        or any(a in blocked or a + "/" in blocked for a in _ancestors(name)) \
        or any(b.startswith(name + "/") for b in blocked)


def _check_kind(root: _Dir, name: str, want: str) -> str | None:
    """The kind of the reserved entry ``name`` (None if absent); OutputError unless it is ``want``."""
    kind = root.kind(name)
    if kind not in (None, want):
        raise OutputError(f"{root.show(name)}: is a {kind}, not the {want} tririse makes there; remove it by "
                          "hand (the previous output is intact)")
    return kind
