"""The lock of an output folder (see ``writer``), ``.tririse.lock``.

``flock``, or ``msvcrt.locking`` on Windows: a second run waits; a killed run's lock is released by the
OS; where neither exists the lock file is created exclusively, and one left by a killed run must be
removed by hand.  tririse creates the file holding a marker line (``LOCK_MARKER``); a killed run's lock
has it and is taken over, anything else at that path is the user's and refused.  A lock cut short before
its marker (a kill between the create and the one write of the marker) is refused too, with a message
saying so.
"""
from __future__ import annotations

import errno
import os
import stat
import time
from contextlib import contextmanager

from .writer_fs import _NONBLOCK, _Dir, _same_file
from .writer_manifest import LOCK, OutputError, _check_kind

try:
    import fcntl
except ImportError:  # Windows
    fcntl = None
try:
    import msvcrt
except ImportError:  # POSIX
    msvcrt = None

LOCK_TIMEOUT_S = 600.0
#: What tririse writes into every lock file it creates: the lock of a killed run holds it, a user's file
#: of that name does not (and is never removed).
LOCK_MARKER = b"tririse lock: a tririse run writes this folder while it holds this file\n"
#: How long a lock holding only part of its marker is retried before it is refused: its creator
#: writes the marker right after creating it.
LOCK_GRACE_S = 0.5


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
