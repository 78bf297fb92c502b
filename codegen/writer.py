"""The writer: with ``writer_manifest`` (names, ownership by content), ``writer_fs`` (file operations that
never follow a symlink), ``writer_lock``, ``writer_staging`` and ``writer_report`` (reports, cache
entries), the only modules that write files.  An output folder holds what tririse wrote and may hold more.

Ownership is by content: a file is tririse's only when the folder's manifest
(``.tririse-manifest.json``: name and sha256 of every file it wrote) names it *and* its bytes still
have that sha256.  Everything else is the user's and is never deleted or replaced: files the manifest
does not name (a copy that carries the generated banner, too: without a manifest nothing is
tririse's), a named file with other bytes (an edit), a named entry that is now a folder, a symlink,
a FIFO or a device.  A run that would replace or delete one is refused with OutputError naming it,
before anything changes; ``keep_other_files`` writes beside foreign files (never over them), and
``overwrite_edited`` replaces edited files the new output still contains (one it no longer has is
left in place as the user's and dropped from the manifest).  A named file that is missing is simply
not there any more: it is written again if the new output has it, and otherwise dropped.  Nothing
below the output folder is reached through a symlink (``writer_fs``).

A write is a journal in the folder itself, and tririse removes only what it put there:
1. lock ``.tririse.lock`` (``writer_lock``: a second run waits, a killed run's lock is taken over,
   a user's file at that path is refused);
2. make ``.tririse-staging/`` and write in it the plan (``.tririse-plan``: the names it will stage
   and the sha256 of the manifest it will stage), fsync'd, then every new file, fsync'd, and the new
   manifest last: the staging is complete when that manifest has the planned sha256 (the commit point);
3. commit: delete the owned files no longer generated, rename each staged file over its target,
   and rename the manifest into place last.  Each delete and rename first checks that the target is
   still tririse's (or the edit the run was told to overwrite).  Then the staging is cleared: the
   planned names left in it, their folders, the plan last, then the folder.
A staging folder holding anything but the plan, the planned names and the staged manifest (or that
is not a plain folder) is refused, naming the entries, and left as it is.  A run killed during 2
leaves an incomplete staging (a plan cut short, when killed as it wrote it, means nothing else was
staged), of which the next run removes the planned names only (the old output is untouched); one
killed during 3 leaves a complete one, which the next run (or ``recover``) finishes.  Either way the
folder ends up holding the old or the new output whole.

Every OSError becomes an OutputError naming the path, the cause and the state it left.
"""
from __future__ import annotations

import errno
import hashlib
import os
import stat
from contextlib import ExitStack
from pathlib import Path

from .writer_fs import _ancestors, _Dir, _entry_kind, _entry_sha256, _open_root, _parent
from .writer_lock import _check_lock, _locked
from .writer_manifest import (
    LOCK,
    MANIFEST,
    STAGING,
    OutputError,
    _blocks,
    _check_kind,
    _encode,
    _first_difference,
    _listing,
    _manifest,
    _read_manifest,
    _show,
    _State,
    _survey,
    check_name,
)
from .writer_staging import _clear_staging, _Plan, _stage, _survey_staging


def _inspect(root: _Dir, data: dict[str, bytes] | None, keep_other_files: bool, overwrite_edited: bool,
             pending: dict[str, str]) -> _State:
    """The folder's state, or the OutputError write_tree refuses with (``data``: the new output, or
    None when it is not known yet, as for ``preflight``)."""
    _check_lock(root)
    _check_kind(root, STAGING, "folder")
    state = _survey(root, _manifest(root), pending)
    # an edit that already holds the new output loses nothing when replaced by it: not refused
    refused = {n for n in state.edited
               if data is None or n not in data or _entry_sha256(root, n) != hashlib.sha256(data[n]).hexdigest()}
    problems = []
    left_edited = {n for n in state.edited if data is not None and n not in data} if overwrite_edited else set()
    if data is not None:
        clash = sorted(n for n in data if _blocks(n, set(state.foreign) | left_edited))
        if clash:
            more = f" (and {len(clash) - 1} more)" if len(clash) > 1 else ""
            problems.append(f"would replace {_show(clash[0])}{more}, which tririse did not write; choose another "
                            "output folder or move that file")
    if refused and not overwrite_edited:
        lines = []
        for n in sorted(refused):
            if data is None:
                lines.append(f"{_show(n)}: its sha256 is not the one tririse recorded")
            elif n in data:
                with _parent(root, n) as (d, leaf):
                    lines.append(_first_difference(n, d.read(leaf, 1 << 20), data[n][:1 << 20]))
            else:
                lines.append(f"{_show(n)}: tririse no longer generates it")
        problems.append(f"holds generated files that were edited ({'; '.join(lines)}); move the edits away, or "
                        "pass --overwrite-edited to replace them (an edited file tririse no longer generates is "
                        "then left in place as yours)")
    if state.foreign and not keep_other_files:
        problems.append(f"holds files tririse did not write ({_listing(state.foreign)}); choose an empty or new "
                        "folder, or pass --keep-other-files to write beside them")
    if problems:
        raise OutputError(f"{root.path}: " + ";\n  ".join(problems) + "\n  nothing was changed")
    return state


def _out_exists(out: Path) -> bool:
    """Whether the output folder exists; OutputError if it is something else."""
    try:
        st = os.stat(out)  # follows a symlink: the user named this path
    except FileNotFoundError:
        return False
    except OSError as exc:
        raise OutputError(f"{out}: cannot use it as the output folder: {exc.strerror}") from None
    if not stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{out}: exists and is not a folder")
    return True


def preflight(out_dir: Path, keep_other_files: bool = False, overwrite_edited: bool = False) -> None:
    """Raise the OutputError write_tree would raise for ``out_dir`` whatever the new output (a
    non-folder, foreign or edited files, a lock or staging path of the wrong kind), before any work.
    Reads only: creates, locks and finishes nothing."""
    out = Path(out_dir)
    try:
        if not _out_exists(out):
            return
        with _open_root(out) as root:
            staging = _survey_staging(root)
            pending = staging[1][0] if staging and staging[1] else {}
            _inspect(root, None, keep_other_files, overwrite_edited, pending)
    except OSError as exc:
        raise OutputError(f"{exc.filename or out}: cannot read it: {exc.strerror or exc}") from None


def _remove_owned(root: _Dir, name: str, sha: str) -> None:
    """Delete ``name`` if its bytes still have ``sha`` (else it is the user's: left), and the folders
    it leaves empty."""
    parts = name.split("/")
    with ExitStack() as stack:
        chain = [root]
        try:
            for part in parts[:-1]:
                chain.append(stack.enter_context(chain[-1].sub(part)))
        except (FileNotFoundError, NotADirectoryError):
            return
        except OSError as exc:
            if exc.errno == errno.ELOOP:
                return
            raise
        if chain[-1].sha256(parts[-1]) != sha:
            return
        chain[-1].unlink(parts[-1])
        for d, part in zip(reversed(chain[:-1]), reversed(parts[:-1]), strict=True):
            try:
                d.rmdir(part)
            except OSError:  # not empty: it holds more
                break


def _commit(root: _Dir, plan: _Plan) -> None:
    """Finish the write whose staging (of ``plan``) is complete: the same code for a run and for its
    recovery."""
    try:
        with root.sub(STAGING) as staging:
            new, replaces = _read_manifest(staging)
            old = _manifest(root)
            todo = [n for n in sorted(new) if _entry_kind(staging, n) is not None]  # the rest were renamed
            for name in todo:  # every check before the first change, so that a refusal changes nothing
                if _entry_sha256(staging, name) != new[name]:
                    raise OutputError(f"{staging.show(name)}: the staged file was changed; remove "
                                      f"{root.show(STAGING)} by hand and run again")
                # a file on the way, or a folder in the place, is fine if this commit deletes it
                gone = any(a in old and a not in new and _entry_sha256(root, a) == old[a] for a in _ancestors(name))
                if _entry_sha256(root, name) not in (None, old.get(name), replaces.get(name)) \
                        or _entry_kind(root, name) not in (None, "file", "file on its path" if gone else None,
                                                           "folder" if any(o.startswith(name + "/") and o not in new
                                                                           for o in old) else None):
                    raise OutputError(f"{root.show(name)}: changed since the interrupted write began; move it "
                                      f"away, then run again to finish that write")
            for name in sorted(set(old) - set(new)):
                _remove_owned(root, name, old[name])
            for name in todo:
                with _parent(staging, name) as (src, leaf):
                    with _parent(root, name, create=True) as (dst, dst_leaf):
                        src.replace(leaf, dst, dst_leaf)
                        dst.fsync()
            staging.replace(MANIFEST, root, MANIFEST)
            root.fsync()
            _clear_staging(root, staging, plan.names)
    except OSError as exc:
        raise OutputError(f"{exc.filename or root.path}: {exc.strerror or exc}; the write stopped while "
                          "committing, after its commit point: the next run (or `tririse check`) finishes it") \
            from None


def _recover(root: _Dir) -> None:
    """Finish a committed write that was interrupted, or drop one that never reached its commit
    point.  Call with the lock held."""
    survey = _survey_staging(root)
    if survey is None:
        return
    plan, staged = survey
    if staged is not None:
        _commit(root, plan)
    else:  # killed before the commit point (the old output is intact) or after it, while clearing up
        with root.sub(STAGING) as staging:
            _clear_staging(root, staging, plan.names if plan else frozenset())


def recover(out_dir: Path) -> None:
    """Bring a folder left by an interrupted write to its old or new output (readers call this)."""
    out = Path(out_dir)
    try:
        with _open_root(out) as root:
            if root.kind(STAGING) is not None or root.kind(LOCK) is not None:  # the lock of a killed run, too
                with _locked(root):
                    _recover(root)
    except OSError as exc:
        raise OutputError(f"{exc.filename or out}: {exc.strerror or exc}; could not finish an interrupted "
                          "write there") from None


def owned_files(out_dir: Path) -> set[str]:
    """The files of ``out_dir`` that are tririse's: named by its manifest, with the recorded bytes."""
    with _open_root(Path(out_dir)) as root:
        manifest = _manifest(root)
        return {n for n, h in manifest.items() if _entry_sha256(root, n) == h}


def write_tree(files: dict[str, str | bytes], out_dir: Path, keep_other_files: bool = False,
               overwrite_edited: bool = False) -> None:
    """Make the files tririse owns in ``out_dir`` exactly ``files`` ({relative path: text or bytes}).

    Raises OutputError, before anything is changed, when ``out_dir`` is not a folder, when it holds
    entries tririse did not write (unless ``keep_other_files``), when a new file would replace one
    of them, or when a generated file was edited (unless ``overwrite_edited``: an edited file the new
    output contains is replaced; one it no longer contains is left in place, its bytes the user's,
    and dropped from the manifest).  An OSError becomes an OutputError naming the path and the cause."""
    data = {check_name(n): _encode(c) for n, c in files.items()}
    clash = sorted(a for n in data for a in _ancestors(n) if a in data)
    if clash:
        raise OutputError(f"file name {clash[0]!r} is both a file and a folder of the output")
    out = Path(out_dir)
    created = not _out_exists(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out}: cannot create the output folder: {exc.strerror}; nothing was changed") from None
    try:
        with _open_root(out) as root, _locked(root):
            _recover(root)
            state = _inspect(root, data, keep_other_files, overwrite_edited, {})
            replaces = {n: h for n in sorted(state.edited & set(data)) if (h := _entry_sha256(root, n))}
            _commit(root, _stage(root, data, replaces))
    except BaseException as exc:
        if created:
            try:
                out.rmdir()  # only if the run left it empty
            except OSError:
                pass
        if isinstance(exc, OSError):
            raise OutputError(f"{exc.filename or out}: {exc.strerror or exc}; the previous output is intact") \
                from None
        raise
