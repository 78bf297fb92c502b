"""Reading the files a user names (parameter files, scenarios, their ``from`` files) and the cache's
entries: regular files only, of bounded size, so that no input can hang a command (a FIFO, a
terminal) or exhaust its memory (``/dev/zero``, a huge file).  Every reader goes through
``read_regular``."""
from __future__ import annotations

import errno
import os
import re
import stat
from pathlib import Path

#: The largest file tririse reads [bytes]: a parameter file or a scenario is a few KB, a cache entry
#: about 150 KB.
MAX_FILE_BYTES = 1 << 20
#: The deepest nesting of arrays and inline tables a TOML input may have (a scenario needs 2: rows of
#: K_xi); tomllib parses recursively, and a deeper file would exhaust the interpreter's stack.
MAX_TOML_NESTING = 32
#: How many files a chain of ``from`` may hold, the first included (scenarios/suite/ uses 2).
MAX_FROM_CHAIN = 16

_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket"))


class Unreadable(ValueError):
    """A file that is not read; the message names it and says why.  ``missing``: it does not exist."""

    def __init__(self, message: str, missing: bool = False):
        super().__init__(message)
        self.missing = missing


def kind(mode: int) -> str:
    """What a file of this st_mode is, in words ("a FIFO (named pipe)"; "a regular file")."""
    return next((name for test, name in _KINDS if test(mode)), "a regular file" if stat.S_ISREG(mode) else "special")


def read_regular(path: Path | str, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them; anything else (missing, a
    folder, a FIFO, a device, larger than ``limit``, unreadable) raises Unreadable at once.  The file
    is opened non-blocking, so that opening a FIFO does not wait for a writer, and checked with fstat
    on the open descriptor, so that what is read is what was checked."""
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise Unreadable(f"{path}: no such file", missing=True) from None
    except PermissionError:
        raise Unreadable(f"{path}: not readable (permission denied)") from None
    except OSError as exc:
        raise Unreadable(f"{path}: cannot be read: {exc.strerror or exc}") from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise Unreadable(f"{path}: is {kind(mode)}, not a regular file (tririse reads only regular files)")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, limit + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
        if size > limit:
            raise Unreadable(f"{path}: larger than {limit:,} bytes, the most tririse reads of a file")
        return b"".join(chunks)
    except OSError as exc:
        if exc.errno == errno.EISDIR:
            raise Unreadable(f"{path}: is a folder, not a regular file") from None
        raise Unreadable(f"{path}: cannot be read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


# Strings and comments (skipped: brackets and dots inside them do not nest), the brackets, line ends, and the
# dots of dotted keys (a dot between two digits is a number's: 1.5, a time's fraction).
_TOKEN = re.compile(r'"""(?:[^\\]|\\.)*?"""|\'\'\'.*?\'\'\'|"(?:[^"\\\n]|\\.)*"|\'[^\'\n]*\'|#[^\n]*|[][{}\n]'
                    r'|(?<![0-9])\.|\.(?![0-9])', re.S)


def toml_nesting(text: str) -> int:
    """The deepest nesting in TOML text, outside strings and comments: of ``[``/``{`` (a table header
    ``[[a]]`` counts 2), and of a line's dotted key (``a.b.c = 1`` nests 3 tables; tomllib takes
    quadratic time over a key of many parts: 22 s for 30,000).  Cheap, and never less than what
    tomllib recurses through on valid TOML."""
    depth = deepest = dots = 0
    for m in _TOKEN.finditer(text):
        c = m.group()
        if c in "[{":
            depth += 1
            deepest = max(deepest, depth)
        elif c in "]}":
            depth = max(depth - 1, 0)
        elif c == "\n":
            dots = 0
        elif c == ".":
            dots += 1
            deepest = max(deepest, depth + dots + 1)
    return deepest


def tree_depth(value) -> int:
    """How deep lists and dicts nest below the parsed document ``value`` (its top-level values are at
    depth 1), without recursion: dotted keys (``a.b.c = 1``) nest tables without a bracket."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict | list):
            deepest = max(deepest, d)
            if d > MAX_TOML_NESTING:
                break
            stack.extend((x, d + 1) for x in (v.values() if isinstance(v, dict) else v))
    return deepest
