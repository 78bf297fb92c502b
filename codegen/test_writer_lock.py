"""The lock of an output folder (codegen/writer_lock.py): with flock, msvcrt or neither; a user's file of
that name, a lock holding part of its marker, a killed run's lock and a lock replaced during a run."""
import errno
import os
import subprocess
import sys
import textwrap
import time

import pytest

from tririse.codegen import writer, writer_lock
from tririse.codegen.writer_lock import LOCK_GRACE_S, LOCK_MARKER
from tririse.codegen.writer_manifest import LOCK, OutputError

_NO_FCNTL = textwrap.dedent("""
    import sys
    sys.modules["fcntl"] = None  # as on Windows: `import fcntl` raises ImportError
    from tririse.codegen import writer, writer_lock, writer_manifest
    assert writer_lock.fcntl is None and writer_lock._try_lock is None
    writer.write_tree({"a.c": "1"}, sys.argv[1])
    writer.write_tree({"a.c": "2"}, sys.argv[1])
    for text in (writer_lock.LOCK_MARKER, b"the user's"):  # as a killed run leaves it; a user's file
        with open(sys.argv[1] + "/" + writer_manifest.LOCK, "wb") as fh:
            fh.write(text)
        try:
            writer.write_tree({"a.c": "3"}, sys.argv[1])
        except writer_manifest.OutputError as exc:
            print(exc)
""")


def test_without_fcntl_the_module_imports_and_an_exclusive_lock_file_guards_the_folder(tmp_path):
    out = tmp_path / "generated"
    proc = subprocess.run([sys.executable, "-c", _NO_FCNTL, str(out)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert "another tririse run is writing or one was killed; this platform has no file locks, so remove it by " \
           "hand" in proc.stdout
    assert ".tririse.lock: is not a lock tririse made (it lacks tririse's marker line)" in proc.stdout
    assert (out / "a.c").read_text() == "2" and (out / LOCK).read_bytes() == b"the user's"


def test_the_msvcrt_lock_is_taken_and_refused_like_flock(tmp_path, monkeypatch, old_files, new_files, owned):
    locked = set()

    class FakeMsvcrt:  # msvcrt.locking's contract: LK_NBLCK raises OSError(EACCES) if another holds it
        LK_NBLCK = 2

        @staticmethod
        def locking(fd, mode, n):
            ino = os.fstat(fd).st_ino
            if ino in locked:
                raise OSError(errno.EACCES, "locked")
            locked.add(ino)

    monkeypatch.setattr(writer_lock, "msvcrt", FakeMsvcrt)
    monkeypatch.setattr(writer_lock, "_try_lock", writer_lock._msvcrt_lock)
    monkeypatch.setattr(writer_lock, "LOCK_TIMEOUT_S", 0.1)
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / LOCK).write_bytes(LOCK_MARKER)
    locked.add(os.stat(out / LOCK).st_ino)  # another run holds it
    with pytest.raises(OutputError, match="another tririse run has held"):
        writer.write_tree(new_files, out)
    assert {n: t for n, t in owned(out).items() if n != LOCK} == old_files


def test_a_users_file_named_like_the_lock_is_refused_and_kept(tmp_path, old_files, new_files, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / LOCK).write_text("my notes on locking\n")
    before = snapshot(tmp_path)
    for call in (writer.preflight, writer.recover, lambda o: writer.write_tree(new_files, o)):
        with pytest.raises(OutputError, match=r"generated/\.tririse\.lock: is not a lock tririse made \(it "
                                                     r"lacks tririse's marker line\), so it is yours.*nothing was "
                                                     r"changed"):
            call(out)
        assert snapshot(tmp_path) == before


def test_a_lock_holding_only_part_of_its_marker_is_refused_after_a_short_wait(tmp_path, old_files, new_files, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    for n in (0, 7, len(LOCK_MARKER) - 1):
        (out / LOCK).write_bytes(LOCK_MARKER[:n])
        before = snapshot(tmp_path)
        writer.preflight(out)  # a run may be creating it: only the run itself, holding it, decides
        t0 = time.monotonic()
        with pytest.raises(OutputError, match=r"\.tririse\.lock: is empty or holds only part"):
            writer.write_tree(new_files, out)
        assert LOCK_GRACE_S <= time.monotonic() - t0 < LOCK_GRACE_S + 5
        assert snapshot(tmp_path) == before


def test_a_killed_runs_lock_is_taken_over_and_removed(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / LOCK).write_bytes(LOCK_MARKER)
    writer.recover(out)
    assert not (out / LOCK).exists()
    (out / LOCK).write_bytes(LOCK_MARKER)
    writer.write_tree(new_files, out)
    assert owned(out) == new_files and not (out / LOCK).exists()


def test_a_lock_replaced_during_a_run_is_not_removed_at_its_end(tmp_path, monkeypatch, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    real = writer._commit

    def swap(root, plan):
        real(root, plan)
        os.unlink(out / LOCK)
        (out / LOCK).write_text("the user's, made during the run")

    monkeypatch.setattr(writer, "_commit", swap)
    writer.write_tree(new_files, out)
    assert (out / LOCK).read_text() == "the user's, made during the run" and owned(out) == {
        **new_files, LOCK: "the user's, made during the run"}
