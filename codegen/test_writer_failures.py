"""A write that fails or is killed at any point leaves the old or the new output whole (codegen/writer.py):
SIGKILL at every rename, fsync and write, a full disk, a read-only folder, a file size limit; and three
concurrent runs each leave one complete output."""
import errno
import json
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

import pytest

from tririse.codegen import writer
from tririse.codegen.writer_manifest import LOCK, MANIFEST, STAGING, OutputError


def test_failure_while_staging_leaves_previous_files_intact(tmp_path, monkeypatch, old_files, new_files, owned):
    # was: builtins.open raising a bare OSError; the writer now writes by descriptor and names the cause
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    real_write, calls = os.write, []

    def failing_write(fd, data):
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    monkeypatch.setattr(os, "write", failing_write)
    with pytest.raises(OutputError, match=r"\.tririse-staging/b?\.?.*No space left on device; the previous "
                                                 r"output is intact"):
        writer.write_tree(new_files, out)
    monkeypatch.undo()
    assert owned(out) == old_files and not (out / STAGING).exists() and not (out / LOCK).exists()


def _kill_points(killed_write, tmp_path, point):
    """Write NEW over OLD in a child process that SIGKILLs itself at its k-th call of os.<point> (conftest's
    killed_write), for every k until a run completes; yield each killed folder."""
    for k in range(1, 40):
        out = tmp_path / f"{point}-{k}"
        proc = killed_write(out, k, point)
        if proc.returncode == 0:
            assert k > 3, "the write must have been killed at several points"
            return
        assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
        yield out
    raise AssertionError("the write never completed")


@pytest.mark.parametrize("point", ["replace", "fsync", "write"])
def test_sigkill_at_any_rename_fsync_or_write_leaves_the_old_or_the_new_output(tmp_path, point, old_files, new_files,
                                                                               owned, killed_write):
    seen = set()
    for k, out in enumerate(_kill_points(killed_write, tmp_path, point), 1):
        if point == "write" and k == 1:  # killed between creating the lock and writing its marker
            with pytest.raises(OutputError, match=r"\.tririse\.lock: is empty or holds only part of "
                                                         r"tririse's marker.*remove it by hand"):
                writer.recover(out)
            assert (out / LOCK).read_bytes() == b""
            (out / LOCK).unlink()  # as the message says
            assert owned(out) == old_files
        writer.recover(out)  # what the next run (or a reader) does first
        state = owned(out)
        assert state in (old_files, new_files), state
        assert sorted(json.loads((out / MANIFEST).read_text())["files"]) == sorted(state)
        assert not (out / STAGING).exists() and not (out / LOCK).exists()
        seen.add("new" if state == new_files else "old")
        writer.write_tree(new_files, out)  # and the next run then completes
        assert owned(out) == new_files
    # no rename happens before the commit point, so a kill at one is always rolled forward; every write
    # (lock marker, plan, files, manifest) comes before it
    assert seen == {"replace": {"new"}, "fsync": {"old", "new"}, "write": {"old"}}[point]


_WRITER = textwrap.dedent("""
    import sys
    from tririse.codegen import writer
    target, tag = sys.argv[1], sys.argv[2]
    for i in range(15):
        files = {f"f{j}.c": f"{tag} {i}" for j in range(8)}
        files["CMakeLists.txt"] = f"{tag} {i}"
        writer.write_tree(files, target)
""")


def test_concurrent_runs_each_leave_one_complete_output(tmp_path, owned):
    out = tmp_path / "generated"
    procs = [subprocess.Popen([sys.executable, "-c", _WRITER, str(out), tag], stderr=subprocess.PIPE)
             for tag in ("x", "y", "z")]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read().decode()
    state = owned(out)
    assert sorted(state) == ["CMakeLists.txt", *(f"f{j}.c" for j in range(8))]
    assert len(set(state.values())) == 1  # every file from the same run
    assert sorted(os.listdir(out)) == sorted([*state, MANIFEST])


def _in_child(fn, *, uid=None, fsize=None):
    """Run ``fn()`` in a forked child (as ``uid``, with RLIMIT_FSIZE ``fsize``); its exception's text,
    or '' if it returned."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover (the child)
        os.close(r)
        try:
            if fsize is not None:
                resource.setrlimit(resource.RLIMIT_FSIZE, (fsize, fsize))
            if uid is not None:
                os.setgid(uid)
                os.setuid(uid)
            fn()
            msg = ""
        except BaseException as exc:  # noqa: BLE001 (reported to the parent)
            msg = f"{type(exc).__name__}: {exc}" or "?"
        os.write(w, msg.encode())
        os._exit(0)
    os.close(w)
    with os.fdopen(r, "rb") as fh:
        msg = fh.read().decode()
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
    return msg


def test_a_read_only_folder_is_an_output_error_and_the_output_intact(tmp_path, old_files, new_files, snapshot):
    base = Path(tempfile.mkdtemp(prefix="tririse-ro-"))  # reachable by an unprivileged user, unlike tmp_path
    try:
        out = base / "generated"
        writer.write_tree(old_files, out)
        uid = 65534 if os.geteuid() == 0 else None  # root ignores permissions: drop to nobody
        for p in [base, *base.rglob("*")]:
            if uid is not None:
                os.chown(p, uid, uid)
        os.chmod(base, 0o755)
        before = snapshot(out)
        for p in [out, out / "sub"]:
            os.chmod(p, 0o555)
        msg = _in_child(lambda: writer.write_tree(new_files, out), uid=uid)
        assert msg.startswith("OutputError: ") and "Permission denied; the previous output is intact" in msg, msg
        assert str(out / LOCK) in msg
        assert snapshot(out) == before
    finally:
        for p in [base, *base.rglob("*")]:
            if p.is_dir():
                os.chmod(p, 0o755)
        shutil.rmtree(base)


def test_a_file_size_limit_is_an_output_error_and_the_output_intact(tmp_path, old_files, new_files, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    before = snapshot(out)
    msg = _in_child(lambda: writer.write_tree({"big.bin": b"x" * 100_000, **new_files}, out), fsize=50_000)
    assert msg.startswith("OutputError: ") and "big.bin: File too large; the previous output is intact" in msg, msg
    assert snapshot(out) == before


def _full_at(call: str, k: int):
    """os.<call> on a disk that fills at its k-th write, create or make, and the count of those so far ([n])."""
    real, count = getattr(os, call), [0]

    def full(*args, **kwargs):
        # a full disk still lets an existing file be opened and says EEXIST to an existing folder
        creates = args[1] & os.O_CREAT if call == "open" else \
            call == "write" or not os.path.lexists(args[0] if kwargs.get("dir_fd") is None
                                                   else f"/proc/self/fd/{kwargs['dir_fd']}/{args[0]}")
        count[0] += bool(creates)
        if creates and count[0] == k:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(*args, **kwargs)

    return full, count


@pytest.mark.parametrize("call", ["write", "open", "mkdir"])
def test_a_full_disk_at_any_write_leaves_the_output_intact(tmp_path, monkeypatch, call, old_files, new_files, owned,
                                                           snapshot):
    """ENOSPC at the k-th os.write, or the k-th os.open that creates or os.mkdir that makes, for every k."""
    refused = 0
    new = {**new_files, "new/sub/e.c": "new e"}  # new folders, too, so that making one can fail
    for k in range(1, 60):
        out = tmp_path / f"out-{k}"
        writer.write_tree(old_files, out)
        before = snapshot(out)
        full, count = _full_at(call, k)
        monkeypatch.setattr(os, call, full)
        try:
            writer.write_tree(new, out)
        except OutputError as exc:
            assert "No space left on device; the previous output is intact" in str(exc)
            assert snapshot(out) == before
            refused += 1
            continue
        finally:
            monkeypatch.undo()
        assert owned(out) == new
        if count[0] < k:  # no call failed: every one has been tried
            assert refused >= 2
            return
    raise AssertionError("the write never completed")
