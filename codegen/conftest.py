"""Fixtures of the writer's tests (the test_writer_*.py files of this folder): the two outputs they write one
over the other, the readers of a folder they compare before and after a run, and a run killed part-way."""
import json
import os
import subprocess
import sys
import textwrap

import pytest

from tririse.codegen import writer
from tririse.codegen.writer_manifest import MANIFEST

#: What a folder holds first, then what is written over it: one file changed at the top and one in a subfolder,
#: one dropped (b.c) and one added (d.txt).
OLD = {"a.c": "old a", "b.c": "old b", "sub/c.h": "old c"}
NEW = {"a.c": "new a", "sub/c.h": "new c", "d.txt": "new d"}

#: A child that writes the files of argv[4] (JSON) to argv[1] and SIGKILLs itself at its argv[2]-th call of
#: os.<argv[3]>: a kill, not an exception, so that no cleanup of the writer runs.
_KILLER = textwrap.dedent("""
    import json, os, signal, sys
    from tririse.codegen import writer
    target, k, point, files = sys.argv[1], int(sys.argv[2]), sys.argv[3], json.loads(sys.argv[4])
    real, count = getattr(os, point), [0]
    def dying(*args, **kwargs):
        count[0] += 1
        if count[0] == k:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*args, **kwargs)
    setattr(os, point, dying)
    writer.write_tree(files, target)
""")


def _tree(folder):
    """{relative path: text} of every file in ``folder`` (the manifest included)."""
    return {p.relative_to(folder).as_posix(): p.read_text() for p in folder.rglob("*") if p.is_file()}


def _owned(folder):
    """{relative path: text} of every file in ``folder`` but the manifest."""
    return {n: t for n, t in _tree(folder).items() if n != MANIFEST}


def _snapshot(top):
    """Every entry below ``top`` (symlinks not followed): {relative path: ('link', target) | ('dir',) |
    ('file', bytes) | ('other', mode)}."""
    snap = {}
    for root, dirs, names in os.walk(top):
        for n in dirs + names:
            p = os.path.join(root, n)
            st = os.lstat(p)
            rel = os.path.relpath(p, top)
            if os.path.islink(p):
                snap[rel] = ("link", os.readlink(p))
            elif os.path.isdir(p):
                snap[rel] = ("dir",)
            elif os.path.isfile(p):
                with open(p, "rb") as fh:
                    snap[rel] = ("file", fh.read())
            else:
                snap[rel] = ("other", st.st_mode)
        dirs[:] = [d for d in dirs if not os.path.islink(os.path.join(root, d))]
    return snap


@pytest.fixture
def old_files():
    """OLD, the output a folder holds first (a copy: a test may change it)."""
    return dict(OLD)


@pytest.fixture
def new_files():
    """NEW, the output written over OLD (a copy: a test may change it)."""
    return dict(NEW)


@pytest.fixture
def tree():
    """tree(folder): {relative path: text} of every file in ``folder``, the manifest included."""
    return _tree


@pytest.fixture
def owned():
    """owned(folder): {relative path: text} of every file in ``folder`` but the manifest."""
    return _owned


@pytest.fixture
def snapshot():
    """snapshot(top): every entry below ``top``, symlinks not followed, to compare before and after a run."""
    return _snapshot


@pytest.fixture
def killed_write():
    """killed_write(out, k, point): write OLD to ``out``, then NEW over it in a child process that SIGKILLs
    itself at its k-th call of os.<point>; the child's CompletedProcess (returncode -SIGKILL if it was killed,
    0 if the write completed first)."""
    def run(out, k, point):
        writer.write_tree(OLD, out)
        return subprocess.run([sys.executable, "-c", _KILLER, str(out), str(k), point, json.dumps(NEW)],
                              capture_output=True)
    return run
