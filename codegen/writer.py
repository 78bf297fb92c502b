"""The one module that writes files.  An output folder holds what tririse wrote and may hold more.

Ownership is by content: a file is tririse's only when the folder's manifest
(``.tririse-manifest.json``: name and sha256 of every file it wrote) names it *and* its bytes still
have that sha256.  Everything else is the user's and is never deleted or replaced: files the manifest
does not name (a copy that carries the generated banner, too: without a manifest nothing is
tririse's), a named file with other bytes (an edit), a named entry that is now a folder, a symlink,
a FIFO or a device.  A run that would replace or delete one is refused with OutputError naming it,
before anything changes; ``keep_other_files`` writes beside foreign files (never over them), and
``overwrite_edited`` replaces edited files the new output still contains (one it no longer has is
left in place as the user's and dropped from the manifest).  A named file that is missing is simply
not there any more: it is written again if the new output has it, and otherwise dropped.

Nothing below the output folder is reached through a symlink: every open, mkdir, rename and delete
is relative to a descriptor of the folder it is in, with ``O_NOFOLLOW``; a symlink below the output
folder is a foreign entry, never traversed (the output folder itself may be a symlink the user
named: it is resolved once, when it is opened).  Platforms without ``dir_fd`` (Windows) check each
entry with ``lstat`` before using it, which a concurrent change can race.

A write is a journal in the folder itself, and tririse removes only what it put there:
1. lock ``.tririse.lock`` (``flock``, or ``msvcrt.locking`` on Windows: a second run waits; a killed
   run's lock is released by the OS; where neither exists the lock file is created exclusively, and
   one left by a killed run must be removed by hand).  tririse creates the file holding a marker
   line (``LOCK_MARKER``); a killed run's lock has it and is taken over, anything else at that path
   is the user's and refused.  A lock cut short before its marker (a kill between the create and the
   one write of the marker) is refused too, with a message saying so;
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

Reports (``--json``) go through ``write_report``, which replaces only an earlier report (a JSON
object whose ``generator`` is ``"tririse"``), never a reserved name, a generated file or a user's.
Every OSError becomes an OutputError naming the path, the cause and the state it left.
"""
from __future__ import annotations

import errno
import hashlib
import json
import os
import stat
import time
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass, field
from itertools import zip_longest
from pathlib import Path, PurePosixPath

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None
try:
    import msvcrt
except ImportError:  # POSIX
    msvcrt = None

MANIFEST = ".tririse-manifest.json"
LOCK = ".tririse.lock"
STAGING = ".tririse-staging"
#: Inside the staging folder: the names a run will stage, written (and fsync'd) before any of them.
PLAN = ".tririse-plan"
_PLAN_HEAD = b"tririse staging plan\n"
_RESERVED = {MANIFEST, LOCK, STAGING}  # the output folder's entries that are tririse's own
LOCK_TIMEOUT_S = 600.0
#: What tririse writes into every lock file it creates: the lock of a killed run holds it, a user's file
#: of that name does not (and is never removed).
LOCK_MARKER = b"tririse lock: a tririse run writes this folder while it holds this file\n"
#: How long a lock holding only part of its marker is retried before it is refused: its creator
#: writes the marker right after creating it.
LOCK_GRACE_S = 0.5
#: A manifest lists ~150 bytes a file; anything larger than this was not written by tririse.
MANIFEST_MAX_BYTES = 16 << 20
#: Foreign entries named in a refusal (the rest are counted).
_SHOWN = 5

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_O_DIR = getattr(os, "O_DIRECTORY", 0)
_NONBLOCK = getattr(os, "O_NONBLOCK", 0)  # a FIFO must not block an open
_BINARY = getattr(os, "O_BINARY", 0)  # Windows would translate line ends
_DIR_FD = {os.open, os.stat, os.mkdir, os.unlink, os.rmdir, os.rename} <= os.supports_dir_fd \
    and os.scandir in os.supports_fd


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


def _kind(st: os.stat_result | None) -> str | None:
    if st is None:
        return None
    if stat.S_ISLNK(st.st_mode):
        return "symlink"
    return "folder" if stat.S_ISDIR(st.st_mode) else "file" if stat.S_ISREG(st.st_mode) else "special file"


class _Dir:
    """A folder reached without following a symlink: names are opened relative to its descriptor
    (``fd``), or, without ``dir_fd`` support, by path after an ``lstat``."""

    def __init__(self, path: str, fd: int | None):
        self.path, self.fd = path, fd

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None

    def show(self, name: str) -> str:
        return os.path.join(self.path, name)

    def _at(self, name: str) -> str:
        return name if self.fd is not None else self.show(name)

    def _named(self, name: str, exc: OSError) -> OSError:
        exc.filename = self.show(name)
        return exc

    def kind(self, name: str) -> str | None:
        """'file', 'folder', 'symlink', 'special file', or None when there is no such entry."""
        try:
            return _kind(os.stat(self._at(name), dir_fd=self.fd, follow_symlinks=False))
        except FileNotFoundError:
            return None
        except OSError as exc:
            raise self._named(name, exc) from None

    def open(self, name: str, flags: int, mode: int = 0o644) -> int:
        if self.fd is None and self.kind(name) == "symlink":
            raise OSError(errno.ELOOP, "is a symlink", self.show(name))
        try:
            return os.open(self._at(name), flags | _NOFOLLOW | _BINARY, mode, dir_fd=self.fd)
        except OSError as exc:
            raise self._named(name, exc) from None

    def sub(self, name: str, create: bool = False) -> _Dir:
        """The folder ``name`` in this one (made if ``create``); OSError if it is anything else."""
        try:
            if create:
                try:
                    os.mkdir(self._at(name), 0o755, dir_fd=self.fd)
                except FileExistsError:
                    pass
            if self.fd is None:
                if self.kind(name) != "folder":
                    raise OSError(errno.ENOTDIR, "is not a folder")
                return _Dir(self.show(name), None)
            return _Dir(self.show(name), os.open(name, os.O_RDONLY | _O_DIR | _NOFOLLOW | _NONBLOCK, dir_fd=self.fd))
        except OSError as exc:
            raise self._named(name, exc) from None

    def entries(self) -> list[tuple[str, str]]:
        """(name, kind) of every entry, symlinks not followed."""
        try:
            with os.scandir(self.fd if self.fd is not None else self.path) as it:
                return sorted((e.name, _kind(e.stat(follow_symlinks=False))) for e in it)
        except OSError as exc:
            exc.filename = self.path
            raise

    def replace(self, name: str, dst: _Dir, dst_name: str) -> None:
        try:
            os.replace(self._at(name), dst._at(dst_name), src_dir_fd=self.fd, dst_dir_fd=dst.fd)
        except OSError as exc:
            raise dst._named(dst_name, exc) from None

    def mkdir(self, name: str) -> None:
        """Make the folder ``name``; FileExistsError if anything is there."""
        try:
            os.mkdir(self._at(name), 0o755, dir_fd=self.fd)
        except OSError as exc:
            raise self._named(name, exc) from None

    def identity(self) -> os.stat_result:
        """The stat of this folder (by its descriptor where there is one)."""
        return os.fstat(self.fd) if self.fd is not None else os.stat(self.path, follow_symlinks=False)

    def unlink(self, name: str) -> None:
        try:
            os.unlink(self._at(name), dir_fd=self.fd)
        except OSError as exc:
            raise self._named(name, exc) from None

    def rmdir(self, name: str) -> None:
        try:
            os.rmdir(self._at(name), dir_fd=self.fd)
        except OSError as exc:
            raise self._named(name, exc) from None

    def fsync(self) -> None:
        if self.fd is not None:  # Windows cannot open a folder
            os.fsync(self.fd)

    def sha256(self, name: str) -> str | None:
        """The sha256 of the regular file ``name``, or None if it is not one."""
        if self.kind(name) != "file":
            return None
        fd = self.open(name, os.O_RDONLY | _NONBLOCK)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):  # replaced since the lstat
                return None
            h = hashlib.sha256()
            while chunk := os.read(fd, 1 << 20):
                h.update(chunk)
            return h.hexdigest()
        finally:
            os.close(fd)

    def read(self, name: str, cap: int) -> bytes:
        """The first ``cap`` bytes of the regular file ``name`` (OSError if it is not one)."""
        fd = self.open(name, os.O_RDONLY | _NONBLOCK)
        try:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise self._named(name, OSError(errno.EINVAL, "is not a regular file"))
            chunks, left = [], cap
            while left > 0 and (chunk := os.read(fd, min(left, 1 << 20))):
                chunks.append(chunk)
                left -= len(chunk)
            return b"".join(chunks)
        finally:
            os.close(fd)

    def write_new(self, name: str, data: bytes) -> None:
        """Create the file ``name`` (it must not exist) holding ``data``, fsync'd."""
        fd = self.open(name, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o644)
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            os.fsync(fd)
        except OSError as exc:
            raise self._named(name, exc) from None
        finally:
            os.close(fd)


@contextmanager
def _parent(root: _Dir, name: str, create: bool = False):
    """(the folder holding ``name``, its last part), every folder on the way opened without
    following a symlink (and made if ``create``)."""
    parts = name.split("/")
    with ExitStack() as stack:
        d = root
        for part in parts[:-1]:
            d = stack.enter_context(d.sub(part, create))
        yield d, parts[-1]


def _entry_sha256(root: _Dir, name: str) -> str | None:
    """The sha256 of the regular file at ``name`` below ``root``, None if there is none (a folder on
    the way that is a symlink or a file counts as none)."""
    try:
        with _parent(root, name) as (d, leaf):
            return d.sha256(leaf)
    except (FileNotFoundError, NotADirectoryError):
        return None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return None
        raise


def _open_root(out: Path) -> _Dir:
    # the path the user named is resolved here, once; nothing below it is followed
    if not _DIR_FD:
        return _Dir(str(out), None)
    try:
        return _Dir(str(out), os.open(out, os.O_RDONLY | _O_DIR | _NONBLOCK))
    except OSError as exc:
        exc.filename = str(out)
        raise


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


def _ancestors(name: str) -> list[str]:
    parts = name.split("/")
    return ["/".join(parts[:i]) for i in range(1, len(parts))]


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
    return f"{_show(name)}: differs beyond the first MiB"


def _blocks(name: str, blocked: set[str]) -> bool:
    """Whether writing the file ``name`` would replace, or write into or over, an entry in ``blocked``."""
    return name in blocked or name + "/" in blocked or any(a in blocked or a + "/" in blocked for a in _ancestors(name)) \
        or any(b.startswith(name + "/") for b in blocked)


def _check_kind(root: _Dir, name: str, want: str) -> str | None:
    """The kind of the reserved entry ``name`` (None if absent); OutputError unless it is ``want``."""
    kind = root.kind(name)
    if kind not in (None, want):
        raise OutputError(f"{root.show(name)}: is a {kind}, not the {want} tririse makes there; remove it by "
                          "hand (the previous output is intact)")
    return kind


def _inspect(root: _Dir, data: dict[str, bytes] | None, keep_other_files: bool, overwrite_edited: bool,
             pending: dict[str, str]) -> _State:
    """The folder's state, or the OutputError write_tree refuses with (``data``: the new output, or
    None when it is not known yet, as for ``preflight``)."""
    _check_lock(root)
    _check_kind(root, STAGING, "folder")
    state = _survey(root, _manifest(root), pending)
    problems = []
    left_edited = {n for n in state.edited if data is not None and n not in data} if overwrite_edited else set()
    if data is not None:
        clash = sorted(n for n in data if _blocks(n, set(state.foreign) | left_edited))
        if clash:
            more = f" (and {len(clash) - 1} more)" if len(clash) > 1 else ""
            problems.append(f"would replace {_show(clash[0])}{more}, which tririse did not write; choose another "
                            "output folder or move that file")
    if state.edited and not overwrite_edited:
        lines = []
        for n in sorted(state.edited):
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
        problems.append(f"holds files tririse did not write ({_listing(state.foreign)}); choose an empty or new folder, or pass "
                        "--keep-other-files to write beside them")
    if problems:
        raise OutputError(f"{root.path}: " + ";\n  ".join(problems) + "\n  nothing was changed")
    return state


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


# -- the lock ---------------------------------------------------------------------------------------

def _flock(fd: int) -> bool:
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except OSError as exc:
        if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return False
        raise


def _msvcrt_lock(fd: int) -> bool:
    os.lseek(fd, 0, os.SEEK_SET)
    try:
        msvcrt.locking(fd, msvcrt.LK_NBLCK, 1)
        return True
    except OSError as exc:
        if exc.errno in (errno.EACCES, errno.EDEADLOCK):
            return False
        raise


#: Take an exclusive lock on an open file without waiting (False if another process holds it), or None
#: where the OS offers none.
_try_lock = _flock if fcntl is not None else _msvcrt_lock if msvcrt is not None else None


def _same_file(d: _Dir, name: str, st: os.stat_result) -> bool:
    """Whether the entry ``name`` in ``d`` is still the file ``st`` describes (not followed)."""
    try:
        now = os.stat(d._at(name), dir_fd=d.fd, follow_symlinks=False)
    except FileNotFoundError:
        return False
    return (now.st_dev, now.st_ino) == (st.st_dev, st.st_ino)


def _lock_content(fd: int) -> str:
    """'ours' if the open lock file holds the marker, 'partial' if it holds a beginning of it (a run
    that has just created it writes it next, or one was killed in between), else 'foreign'."""
    os.lseek(fd, 0, os.SEEK_SET)
    raw = os.read(fd, len(LOCK_MARKER) + 1)
    return "ours" if raw == LOCK_MARKER else "partial" if LOCK_MARKER.startswith(raw) else "foreign"


def _lock_refusal(root: _Dir, content: str) -> OutputError:
    where = root.show(LOCK)
    if content == "foreign":
        return OutputError(f"{where}: is not a lock tririse made (it lacks tririse's marker line), so it is "
                           "yours: move it away or choose another output folder (nothing was changed)")
    return OutputError(f"{where}: is empty or holds only part of tririse's marker: a tririse run was killed as "
                       "it created it, or the file is yours; remove it by hand (nothing was changed)")


def _check_lock(root: _Dir) -> None:
    """OutputError if the lock path holds anything but a lock tririse made (one being made passes)."""
    if _check_kind(root, LOCK, "file") is None:
        return
    fd = root.open(LOCK, os.O_RDONLY | _NONBLOCK)
    try:
        content = _lock_content(fd)
    finally:
        os.close(fd)
    if content == "foreign":
        raise _lock_refusal(root, content)


def _create_lock(root: _Dir, flags: int) -> int | None:
    """Create the lock file holding its marker: its descriptor, or None if the path exists."""
    try:
        fd = root.open(LOCK, flags | os.O_CREAT | os.O_EXCL)
    except FileExistsError:
        return None
    try:
        if os.write(fd, LOCK_MARKER) != len(LOCK_MARKER):  # a few bytes: one write, unless the disk is full
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), root.show(LOCK))
    except BaseException:
        try:
            if _same_file(root, LOCK, os.fstat(fd)):
                root.unlink(LOCK)
        finally:
            os.close(fd)
        raise
    return fd


def _acquire(root: _Dir) -> int:
    """An open descriptor of ``root/.tririse.lock``, locked and holding tririse's marker (made if
    absent; a killed run's is taken over); OutputError if the path holds anything else."""
    flags = os.O_RDWR | _NONBLOCK
    _check_kind(root, LOCK, "file")
    if _try_lock is None:
        fd = _create_lock(root, flags)
        if fd is not None:
            return fd
        _check_lock(root)
        raise OutputError(f"{root.show(LOCK)}: exists, so another tririse run is writing or one was killed; "
                          "this platform has no file locks, so remove it by hand once no run is active "
                          "(the previous output is intact)")
    deadline = time.monotonic() + LOCK_TIMEOUT_S
    grace = None
    while True:
        fd = _create_lock(root, flags)
        if fd is None:
            try:
                fd = root.open(LOCK, flags)
            except FileNotFoundError:  # released between the two opens
                continue
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            os.close(fd)
            raise OutputError(f"{root.show(LOCK)}: is not a regular file; remove it by hand "
                              "(the previous output is intact)")
        try:
            got = _try_lock(fd)
            # the holder before us removes the file on release: a waiter that opened it retries
            content = _lock_content(fd) if got and _same_file(root, LOCK, os.fstat(fd)) else None
        except BaseException:
            os.close(fd)
            raise
        if content == "ours":
            return fd
        os.close(fd)
        if content == "foreign":
            raise _lock_refusal(root, content)
        if content == "partial":  # its creator writes the marker at once: wait a little for it
            grace = grace or time.monotonic() + LOCK_GRACE_S
            if time.monotonic() > grace:
                raise _lock_refusal(root, content)
        elif not got:
            if time.monotonic() > deadline:
                raise OutputError(f"{root.path}: another tririse run has held {LOCK} for {LOCK_TIMEOUT_S:g} s")
        time.sleep(0.01 if content == "partial" else 0.05 if not got else 0)


@contextmanager
def _locked(root: _Dir):
    """Hold ``.tririse.lock`` in ``root``; the file is removed on release (if it is still the one held)."""
    fd = _acquire(root)
    held = os.fstat(fd)
    try:
        yield
    finally:
        if msvcrt is not None and fcntl is None:  # Windows cannot remove an open file
            os.close(fd)
            try:
                if _same_file(root, LOCK, held):
                    root.unlink(LOCK)
            except OSError:
                pass  # another run has it open and now holds the lock
        else:
            try:
                if _same_file(root, LOCK, held):
                    root.unlink(LOCK)
            finally:
                os.close(fd)


# -- the journal -------------------------------------------------------------------------------------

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
        for d, part in zip(reversed(chain[:-1]), reversed(parts[:-1])):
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


def _entry_kind(root: _Dir, name: str) -> str | None:
    try:
        with _parent(root, name) as (d, leaf):
            return d.kind(leaf)
    except FileNotFoundError:
        return None
    except NotADirectoryError:
        return "file on its path"
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            return "symlink on its path"
        raise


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
