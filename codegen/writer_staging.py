"""The staging folder of a write (see ``writer``): its plan, staging the new output up to the commit
point, surveying a staging left by an interrupted run, and clearing it."""
from __future__ import annotations

import errno
import json
from dataclasses import dataclass

from .writer_fs import _ancestors, _Dir, _entry_kind, _parent, _same_file
from .writer_manifest import (
    MANIFEST,
    MANIFEST_MAX_BYTES,
    PLAN,
    STAGING,
    OutputError,
    _check_kind,
    _is_sha,
    _listing,
    _manifest_text,
    _read_manifest,
    _sha256,
    _walk,
    check_name,
)

_PLAN_HEAD = b"tririse staging plan\n"


@dataclass(frozen=True)
class _Plan:
    """What a run puts in the staging folder: the staged files ``names`` and a manifest with the
    sha256 ``manifest`` (None: the plan is incomplete, the run killed as it wrote it, so nothing else
    was staged)."""
    names: frozenset[str]
    manifest: str | None


def _plan_text(names, manifest: bytes) -> bytes:
    lines = [f"manifest {_sha256(manifest)}", *(f"file {json.dumps(n)}" for n in sorted(names)), "end"]
    return _PLAN_HEAD + "".join(line + "\n" for line in lines).encode()


def _read_plan(staging: _Dir) -> _Plan | None:
    """The plan in the staging folder, None if it has none; OutputError if it is not one tririse wrote."""
    kind = staging.kind(PLAN)
    if kind is None:
        return None
    raw = staging.read(PLAN, MANIFEST_MAX_BYTES + 1) if kind == "file" else b"?"
    if _PLAN_HEAD.startswith(raw) or raw.startswith(_PLAN_HEAD) and not raw.endswith(b"\nend\n"):
        return _Plan(frozenset(), None)  # cut short by a kill: its run staged nothing yet
    try:
        head, *files, end = raw[len(_PLAN_HEAD):].decode("utf-8").split("\n")[:-1]
        names = [json.loads(f.removeprefix("file ")) for f in files if f.startswith("file ")]
        if len(raw) > MANIFEST_MAX_BYTES or not raw.startswith(_PLAN_HEAD) or end != "end" \
                or not _is_sha(head.removeprefix("manifest ")) or len(names) != len(files) \
                or not all(isinstance(n, str) for n in names):
            raise ValueError
        return _Plan(frozenset(map(check_name, names)), head.removeprefix("manifest "))
    except (ValueError, RecursionError, OutputError):
        raise OutputError(f"{staging.show(PLAN)}: is not a plan tririse wrote, so {STAGING} is not only "
                          "tririse's: move it away, then run again (nothing was changed)") from None


def _survey_staging(root: _Dir) -> tuple[_Plan | None, tuple[dict[str, str], dict[str, str]] | None] | None:
    """None if there is no staging folder; else (its plan, None if it has none; the staged manifest if
    the staging is complete, else None).  OutputError if it holds anything tririse did not put there:
    such a staging folder is neither removed nor finished, so nothing changes."""
    if _check_kind(root, STAGING, "folder") is None:
        return None
    with root.sub(STAGING) as staging:
        plan = _read_plan(staging)
        names = plan.names | {PLAN, MANIFEST} if plan else frozenset()
        foreign = []

        def visit(d: _Dir, name: str, rel: str, kind: str) -> None:
            if not (kind == "file" and rel in names):
                foreign.append(rel + "/" if kind == "folder" else rel)

        _walk(staging, {a for n in names for a in _ancestors(n)}, visit)
        if foreign:
            raise OutputError(f"{root.show(STAGING)}: holds entries tririse did not put there "
                              f"({_listing(foreign)}); move them out of it, then run again (tririse removes "
                              "only what it staged; nothing was changed)")
        complete = plan is not None and plan.manifest is not None and staging.sha256(MANIFEST) == plan.manifest
        return plan, _read_manifest(staging) if complete else None


def _stage(root: _Dir, data: dict[str, bytes], replaces: dict[str, str]) -> _Plan:
    """Write the plan, the new files and, last, their manifest into a new staging folder (the commit
    point); the plan.  The folders the new files go into are made first, so that the commit needs
    no new space."""
    manifest = _manifest_text(data, replaces)
    made = []
    try:
        for folder in sorted({a for n in data for a in _ancestors(n)}):
            if _entry_kind(root, folder) is None:
                with _parent(root, folder) as (d, leaf):
                    d.mkdir(leaf)
                made.append(folder)
        root.mkdir(STAGING)
        with root.sub(STAGING) as staging:
            try:
                staging.write_new(PLAN, _plan_text(data, manifest))
                staging.fsync()  # the plan is on disk before anything it names
                for name, content in sorted(data.items()):
                    with _parent(staging, name, create=True) as (d, leaf):
                        d.write_new(leaf, content)
                        d.fsync()
                staging.write_new(MANIFEST, manifest)
                staging.fsync()
            except BaseException:
                try:  # before the commit point: the old output stands
                    _clear_staging(root, staging, frozenset(data))
                except OSError:
                    pass  # an incomplete staging: the next run removes it
                raise
    except BaseException:
        try:
            for folder in reversed(made):
                with _parent(root, folder) as (d, leaf):
                    d.rmdir(leaf)
        except OSError:
            pass  # an empty folder
        raise
    return _Plan(frozenset(data), _sha256(manifest))


def _clear_staging(root: _Dir, staging: _Dir, names: frozenset[str]) -> None:
    """Delete what a run put in the staging folder and nothing else: the staged files ``names`` and
    the manifest still there, the folders they were in, then the plan (so that a kill before it
    leaves a staging still recognised as tririse's), then the folder itself if it is still the one
    ``staging`` holds.  A folder holding anything else is left, with the plan."""
    for name in [*sorted(names), MANIFEST]:
        try:
            with _parent(staging, name) as (d, leaf):
                if d.kind(leaf) == "file":
                    d.unlink(leaf)
        except OSError as exc:
            if exc.errno not in (errno.ENOENT, errno.ENOTDIR, errno.ELOOP):
                raise
    for folder in sorted({a for n in names for a in _ancestors(n)}, key=lambda a: -a.count("/")):
        try:
            with _parent(staging, folder) as (d, leaf):
                d.rmdir(leaf)
        except FileNotFoundError:
            pass
        except OSError as exc:
            if exc.errno in (errno.ENOTEMPTY, errno.EEXIST, errno.ENOTDIR, errno.ELOOP):
                return  # it holds something tririse did not put there
            raise
    staging.fsync()  # the entries are gone before the plan that names them
    if staging.kind(PLAN) == "file":
        staging.unlink(PLAN)
    if _same_file(root, STAGING, staging.identity()):  # never a symlink swapped into its place
        try:
            root.rmdir(STAGING)
        except OSError as exc:
            if exc.errno not in (errno.ENOTEMPTY, errno.EEXIST):
                raise
    root.fsync()
