"""The writer's file operations (see ``writer``): nothing below the output folder is reached through a symlink.

Every open, mkdir, rename and delete is relative to a descriptor of the folder it is in, with
``O_NOFOLLOW``; a symlink below the output folder is a foreign entry, never traversed (the output folder
itself may be a symlink the user named: it is resolved once, when it is opened).  Platforms without
``dir_fd`` (Windows) check each entry with ``lstat`` before using it, which a concurrent change can race.
A leading underscore marks a name private to the writer and its ``writer_*`` modules.
"""
from __future__ import annotations

import errno
import hashlib
import os
import stat
from contextlib import ExitStack, contextmanager
from pathlib import Path

_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)
_O_DIR = getattr(os, "O_DIRECTORY", 0)
_NONBLOCK = getattr(os, "O_NONBLOCK", 0)  # a FIFO must not block an open
_BINARY = getattr(os, "O_BINARY", 0)  # Windows would translate line ends
_DIR_FD = {os.open, os.stat, os.mkdir, os.unlink, os.rmdir, os.rename} <= os.supports_dir_fd \
    and os.scandir in os.supports_fd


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


def _open_root(out: Path) -> _Dir:
    # the path the user named is resolved here, once; nothing below it is followed
    if not _DIR_FD:
        return _Dir(str(out), None)
    try:
        return _Dir(str(out), os.open(out, os.O_RDONLY | _O_DIR | _NONBLOCK))
    except OSError as exc:
        exc.filename = str(out)
        raise


def _ancestors(name: str) -> list[str]:
    parts = name.split("/")
    return ["/".join(parts[:i]) for i in range(1, len(parts))]


def _same_file(d: _Dir, name: str, st: os.stat_result) -> bool:
    """Whether the entry ``name`` in ``d`` is still the file ``st`` describes (not followed)."""
    try:
        now = os.stat(d._at(name), dir_fd=d.fd, follow_symlinks=False)
    except FileNotFoundError:
        return False
    return (now.st_dev, now.st_ino) == (st.st_dev, st.st_ino)
