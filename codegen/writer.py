"""The one module that writes files.  An output folder holds what tririse wrote and may hold more.

``write_tree`` owns only the files listed in the folder's manifest (``.tririse-manifest.json``: name
and sha256 of every file it wrote).  It replaces exactly those and refuses a folder that holds
anything else, unless ``keep_other_files`` is set; then it writes beside them, but never over them.
It never deletes a file it did not write.

A write is a journal in the folder itself:
1. lock ``.tririse.lock`` (``flock``: a second run waits; a killed run's lock is released by the OS);
2. write every new file into ``.tririse-staging/``, fsync'd, and the new manifest last: its
   presence marks the staging complete;
3. commit: rename each staged file over its target, delete the owned files no longer generated,
   and rename the manifest into place last.
A run killed during 2 leaves an incomplete staging folder, which the next run removes (the old
output is untouched); one killed during 3 leaves a complete one, which the next run (or
``recover``) finishes.  Either way the folder ends up holding the old or the new output whole.
"""
from __future__ import annotations

import errno
import fcntl
import hashlib
import json
import os
import shutil
import time
from contextlib import contextmanager
from pathlib import Path, PurePosixPath

MANIFEST = ".tririse-manifest.json"
LOCK = ".tririse.lock"
STAGING = ".tririse-staging"
_RESERVED = {MANIFEST, LOCK, STAGING}
#: A generated file of a tririse version older than the manifest starts with this banner line.
_LEGACY_BANNER = ": generated — do not edit."
LOCK_TIMEOUT_S = 600.0


class OutputError(Exception):
    """The output folder cannot be written as asked; the message names the folder and the file."""


def check_name(name: str) -> str:
    """``name`` if it is a relative path inside an output folder, else OutputError."""
    p = PurePosixPath(name)
    if not name or "\\" in name or p.is_absolute() or any(part in ("", ".", "..") for part in name.split("/")) \
            or p.parts[0] in _RESERVED:
        raise OutputError(f"file name {name!r} is not a plain relative path inside the output folder")
    return name


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _encode(content: str | bytes) -> bytes:
    # text is written as UTF-8 with "\n" line ends on every platform
    return content if isinstance(content, bytes) else content.encode("utf-8")


def _write_synced(path: Path, data: bytes) -> None:
    with open(path, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())


def _fsync_dir(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _manifest_text(files: dict[str, bytes]) -> bytes:
    body = {"generator": "tririse", "files": {n: _sha256(files[n]) for n in sorted(files)}}
    return (json.dumps(body, indent=1, sort_keys=True) + "\n").encode()


def _read_manifest(path: Path) -> dict[str, str] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        files = data["files"]
        if data.get("generator") != "tririse" or not isinstance(files, dict):
            raise ValueError
        return {check_name(n): str(h) for n, h in files.items()}
    except FileNotFoundError:
        return None
    except (OSError, ValueError, KeyError, TypeError, OutputError):
        raise OutputError(f"{path}: not a manifest tririse can read; remove it by hand if the folder is yours") \
            from None


def _legacy_owned(out: Path) -> set[str]:
    """Top-level files of a folder written before manifests existed, recognised by their banner."""
    owned = set()
    for p in out.iterdir():
        if p.is_file() and not p.is_symlink():
            with open(p, "rb") as fh:
                head = fh.read(400).decode("utf-8", "replace")
            if _LEGACY_BANNER in head and "Generator: tririse" in head:
                owned.add(p.name)
    return owned


def owned_files(out_dir: Path) -> set[str]:
    """The files of ``out_dir`` that tririse wrote (its manifest, or legacy banners)."""
    out = Path(out_dir)
    manifest = _read_manifest(out / MANIFEST)
    return set(manifest) if manifest is not None else _legacy_owned(out)


def _others(out: Path, owned: set[str]) -> list[str]:
    """Entries of ``out`` that tririse did not write (relative paths, folders end in '/')."""
    found = []
    for root, dirs, names in os.walk(out):
        rel = Path(root).relative_to(out)
        for d in list(dirs):
            r = (rel / d).as_posix()
            if r in _RESERVED or Path(root, d).is_symlink():
                dirs.remove(d)
                if r not in _RESERVED:
                    found.append(r)
            elif not any(o.startswith(r + "/") for o in owned):
                dirs.remove(d)
                found.append(r + "/")
        found += [r for n in names if (r := (rel / n).as_posix()) not in owned and r not in _RESERVED]
    return sorted(found)


@contextmanager
def _locked(out: Path):
    """Hold ``out/.tririse.lock``; the file is removed on release (re-checked by inode, so a waiter
    that opened the old file retries)."""
    lock = out / LOCK
    deadline = time.monotonic() + LOCK_TIMEOUT_S
    while True:
        fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
                raise
            if time.monotonic() > deadline:
                raise OutputError(f"{out}: another tririse run has held {LOCK} for {LOCK_TIMEOUT_S:g} s") from None
            time.sleep(0.05)
            continue
        try:
            same = os.fstat(fd).st_ino == os.stat(lock).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        yield
    finally:
        os.unlink(lock)
        os.close(fd)


def _recover(out: Path) -> None:
    """Finish a committed write that was interrupted, or drop one that never reached its commit
    point.  Call with the lock held."""
    staging = out / STAGING
    if not staging.is_dir():
        return
    staged_manifest = staging / MANIFEST
    if not staged_manifest.is_file():  # killed before the commit point: the old output is intact
        shutil.rmtree(staging)
        return
    new = _read_manifest(staged_manifest)
    old = _read_manifest(out / MANIFEST) or {}
    for name in sorted(new):
        src = staging / name
        if src.exists():
            (out / name).parent.mkdir(parents=True, exist_ok=True)
            os.replace(src, out / name)
    for name in sorted(set(old) - set(new)):
        _remove_owned(out, name)
    os.replace(staged_manifest, out / MANIFEST)
    shutil.rmtree(staging)
    _fsync_dir(out)


def _remove_owned(out: Path, name: str) -> None:
    """Delete a file tririse wrote, and the folders it leaves empty up to ``out``."""
    path = out / name
    try:
        path.unlink()
    except FileNotFoundError:
        pass
    parent = path.parent
    while parent != out:
        try:
            parent.rmdir()
        except OSError:
            break
        parent = parent.parent


def recover(out_dir: Path) -> None:
    """Bring a folder left by an interrupted write to its old or new output (readers call this)."""
    out = Path(out_dir)
    if (out / STAGING).is_dir() or (out / LOCK).exists():  # the lock file of a killed run, too
        with _locked(out):
            _recover(out)


def write_tree(files: dict[str, str | bytes], out_dir: Path, keep_other_files: bool = False) -> None:
    """Make the files tririse owns in ``out_dir`` exactly ``files`` ({relative path: text or bytes}).

    Raises OutputError, before anything is written, when ``out_dir`` is not a folder, when it holds
    entries tririse did not write (unless ``keep_other_files``), or when a new file would replace one
    of them."""
    data = {check_name(n): _encode(c) for n, c in files.items()}
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise OutputError(f"{out}: exists and is not a folder")
    created = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"{out}: cannot create the output folder: {exc.strerror}") from None
    try:
        with _locked(out):
            _recover(out)
            owned = owned_files(out)
            others = _others(out, owned)
            clash = sorted(n for n in data if n in others or any(n.startswith(o) for o in others if o.endswith("/")))
            if clash:
                raise OutputError(f"{out}: would replace {clash[0]}, which tririse did not write; "
                                  "choose another output folder or move that file")
            if others and not keep_other_files:
                shown = ", ".join(others[:5]) + (f" and {len(others) - 5} more" if len(others) > 5 else "")
                raise OutputError(f"{out}: holds files tririse did not write ({shown}); choose an empty or new "
                                  "folder, or pass --keep-other-files to write beside them")
            _stage_and_commit(out, data, owned)
    except BaseException:
        if created and not (out / STAGING).exists():
            try:
                out.rmdir()
            except OSError:
                pass
        raise


def _stage_and_commit(out: Path, data: dict[str, bytes], owned: set[str]) -> None:
    staging = out / STAGING
    staging.mkdir()
    try:
        for name, content in sorted(data.items()):
            path = staging / name
            path.parent.mkdir(parents=True, exist_ok=True)
            _write_synced(path, content)
        if not (out / MANIFEST).exists() and owned:  # a legacy folder: the journal needs the old list
            _write_synced(out / MANIFEST, _manifest_text({n: (out / n).read_bytes() for n in owned}))
        _write_synced(staging / MANIFEST, _manifest_text(data))
        _fsync_dir(staging)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)  # before the commit point: the old output stands
        raise
    _recover(out)  # the commit: the same code that finishes an interrupted one


def write_file(path: Path, content: str | bytes) -> None:
    """Replace one file the user named (a report) atomically: a sibling temporary, then a rename."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{path}: is a folder, not a file")
    tmp = path.with_name(f".{path.name}.tririse-tmp-{os.getpid()}")
    try:
        _write_synced(tmp, _encode(content))
        os.replace(tmp, path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OutputError(f"{path}: cannot write: {exc.strerror}") from None
