import errno
import json
import os
import re
import resource
import shutil
import signal
import stat
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import pytest

from tririse.codegen import writer, writer_fs, writer_lock
from tririse.codegen.writer_lock import LOCK_GRACE_S, LOCK_MARKER
from tririse.codegen.writer_manifest import LOCK, MANIFEST, PLAN, STAGING, OutputError
from tririse.codegen.writer_report import report_text, write_file, write_report

OLD = {"a.c": "old a", "b.c": "old b", "sub/c.h": "old c"}
NEW = {"a.c": "new a", "sub/c.h": "new c", "d.txt": "new d"}


def _tree(folder):
    """{relative path: text} of every file in ``folder`` (the manifest included)."""
    return {p.relative_to(folder).as_posix(): p.read_text() for p in folder.rglob("*") if p.is_file()}


def _owned(folder):
    return {n: t for n, t in _tree(folder).items() if n != MANIFEST}


def test_replaces_exactly_the_files_it_wrote(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    writer.write_tree(NEW, out)
    assert _owned(out) == NEW
    manifest = json.loads((out / MANIFEST).read_text())
    assert sorted(manifest["files"]) == sorted(NEW)
    assert not (out / "sub" / "b.c").exists() and not (out / STAGING).exists()


def test_a_folder_holding_user_files_is_refused_and_left_as_it_was(tmp_path):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    (out / "board.h").write_text("mine too")
    with pytest.raises(OutputError, match=r"holds files tririse did not write \(NOTES.md, board.h\).*"
                                                 r"--keep-other-files"):
        writer.write_tree(NEW, out)
    assert _tree(out) == {"NOTES.md": "mine", "board.h": "mine too"}


def test_out_dot_inside_a_project_deletes_nothing(tmp_path, monkeypatch):
    project = tmp_path / "project"
    (project / ".git").mkdir(parents=True)
    (project / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (project / "main.c").write_text("int main(void) { return 0; }\n")
    monkeypatch.chdir(project)
    with pytest.raises(OutputError, match=r"\.git/, main\.c"):
        writer.write_tree(NEW, ".")
    assert _tree(project) == {".git/HEAD": "ref: refs/heads/main\n", "main.c": "int main(void) { return 0; }\n"}


def test_keep_other_files_writes_beside_them_and_never_over_them(tmp_path):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    writer.write_tree(OLD, out, keep_other_files=True)
    writer.write_tree(NEW, out, keep_other_files=True)
    assert _owned(out) == {**NEW, "NOTES.md": "mine"}
    with pytest.raises(OutputError, match="would replace NOTES.md, which tririse did not write"):
        writer.write_tree({"NOTES.md": "generated"}, out, keep_other_files=True)
    assert (out / "NOTES.md").read_text() == "mine"


def test_a_user_file_added_to_an_output_folder_is_kept(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / "sub" / "local.h").write_text("mine")
    with pytest.raises(OutputError, match=r"sub/local\.h"):
        writer.write_tree(NEW, out)
    writer.write_tree({"a.c": "x"}, out, keep_other_files=True)
    assert _owned(out) == {"a.c": "x", "sub/local.h": "mine"}


def test_a_banner_copy_without_a_manifest_is_the_users(tmp_path):
    # was: a folder of an older tririse is recognised by its banner; now nothing without a manifest is tririse's
    out = tmp_path / "generated"
    out.mkdir()
    banner = "/*\n * tricopter.c: generated — do not edit.\n * Generator: tririse 0.1.0\n */\n"
    (out / "my_backup.c").write_text(banner)
    with pytest.raises(OutputError, match=r"did not write \(my_backup\.c\)"):
        writer.write_tree({"tricopter.h": "new"}, out)
    writer.write_tree({"tricopter.h": "new"}, out, keep_other_files=True)
    assert _owned(out) == {"tricopter.h": "new", "my_backup.c": banner}


@pytest.mark.parametrize("name", ["../x", "/etc/x", "a/../../x", "", "a//b", ".", MANIFEST, "a\\b"])
def test_names_outside_the_folder_are_refused(tmp_path, name):
    with pytest.raises(OutputError, match="not a plain relative path"):
        writer.write_tree({name: "x"}, tmp_path / "out")
    assert not (tmp_path / "out").exists() and not (tmp_path / "x").exists()


def test_a_file_in_place_of_the_folder_is_refused(tmp_path):
    (tmp_path / "out").write_text("mine")
    with pytest.raises(OutputError, match="is not a folder"):
        writer.write_tree(NEW, tmp_path / "out")
    assert (tmp_path / "out").read_text() == "mine"


def test_failure_while_staging_leaves_previous_files_intact(tmp_path, monkeypatch):
    # was: builtins.open raising a bare OSError; the writer now writes by descriptor and names the cause
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    real_write, calls = os.write, []

    def failing_write(fd, data):
        calls.append(fd)
        if len(calls) == 2:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    monkeypatch.setattr(os, "write", failing_write)
    with pytest.raises(OutputError, match=r"\.tririse-staging/b?\.?.*No space left on device; the previous "
                                                 r"output is intact"):
        writer.write_tree(NEW, out)
    monkeypatch.undo()
    assert _owned(out) == OLD and not (out / STAGING).exists() and not (out / LOCK).exists()


_KILLER = textwrap.dedent("""
    import os, signal, sys
    from tririse.codegen import writer
    target, k, point = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    real, count = getattr(os, point), [0]
    def dying(*args, **kwargs):
        count[0] += 1
        if count[0] == k:
            os.kill(os.getpid(), signal.SIGKILL)
        return real(*args, **kwargs)
    setattr(os, point, dying)
    writer.write_tree({"a.c": "new a", "sub/c.h": "new c", "d.txt": "new d"}, target)
""")


def _kill_points(tmp_path, point):
    """Run a write of NEW over OLD in a child process that SIGKILLs itself at its k-th call of
    os.<point>, for every k until a run completes; yield each killed folder."""
    for k in range(1, 40):
        out = tmp_path / f"{point}-{k}"
        writer.write_tree(OLD, out)
        proc = subprocess.run([sys.executable, "-c", _KILLER, str(out), str(k), point], capture_output=True)
        if proc.returncode == 0:
            assert k > 3, "the write must have been killed at several points"
            return
        assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
        yield out
    raise AssertionError("the write never completed")


@pytest.mark.parametrize("point", ["replace", "fsync", "write"])
def test_sigkill_at_any_rename_fsync_or_write_leaves_the_old_or_the_new_output(tmp_path, point):
    seen = set()
    for k, out in enumerate(_kill_points(tmp_path, point), 1):
        if point == "write" and k == 1:  # killed between creating the lock and writing its marker
            with pytest.raises(OutputError, match=r"\.tririse\.lock: is empty or holds only part of "
                                                         r"tririse's marker.*remove it by hand"):
                writer.recover(out)
            assert (out / LOCK).read_bytes() == b""
            (out / LOCK).unlink()  # as the message says
            assert _owned(out) == OLD
        writer.recover(out)  # what the next run (or a reader) does first
        state = _owned(out)
        assert state in (OLD, NEW), state
        assert sorted(json.loads((out / MANIFEST).read_text())["files"]) == sorted(state)
        assert not (out / STAGING).exists() and not (out / LOCK).exists()
        seen.add("new" if state == NEW else "old")
        writer.write_tree(NEW, out)  # and the next run then completes
        assert _owned(out) == NEW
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


def test_concurrent_runs_each_leave_one_complete_output(tmp_path):
    out = tmp_path / "generated"
    procs = [subprocess.Popen([sys.executable, "-c", _WRITER, str(out), tag], stderr=subprocess.PIPE)
             for tag in ("x", "y", "z")]
    for p in procs:
        assert p.wait(timeout=120) == 0, p.stderr.read().decode()
    state = _owned(out)
    assert sorted(state) == ["CMakeLists.txt", *(f"f{j}.c" for j in range(8))]
    assert len(set(state.values())) == 1  # every file from the same run
    assert sorted(os.listdir(out)) == sorted([*state, MANIFEST])


def test_write_file_replaces_a_file_atomically(tmp_path):
    entry = tmp_path / "entry.json"
    write_file(entry, "{}\n")
    write_file(entry, "[]\n")
    assert entry.read_text() == "[]\n" and [p.name for p in tmp_path.iterdir()] == ["entry.json"]
    with pytest.raises(OutputError, match="is a folder"):
        write_file(tmp_path, "x")


def test_write_report_writes_json_marked_as_tririses_and_replaces_only_an_earlier_report(tmp_path):
    report = tmp_path / "report.json"
    write_report(report, {"ok": True, "b": [1, 2]})
    assert report.read_text() == '{\n "b": [\n  1,\n  2\n ],\n "generator": "tririse",\n "ok": true\n}\n'
    write_report(report, {"ok": False})
    assert json.loads(report.read_text()) == {"ok": False, "generator": "tririse"}
    assert [p.name for p in tmp_path.iterdir()] == ["report.json"]


def _make_fifo(p):
    os.mkfifo(p)


@pytest.mark.parametrize("target,make,why", [
    (MANIFEST, None, "is a name tririse keeps for its own bookkeeping"),
    (LOCK, lambda p: p.write_bytes(LOCK_MARKER), "is a name tririse keeps"),
    (STAGING, lambda p: p.mkdir(), "is a name tririse keeps"),
    (f"{STAGING}/r.json", lambda p: (p.parent.mkdir(), p.write_text('{"generator": "tririse"}')),
     "is a name tririse keeps"),
    ("a.c", None, r"is a file tririse generated \(the manifest of .*/out names it\)"),
    ("sub/c.h", None, "is a file tririse generated"),
    ("b.c", lambda p: p.unlink(), "is a file tririse generated"),  # named, though deleted
    ("r.json", "generated report", "is a file tririse generated"),  # a generated file, though it looks like a report
    ("board.h", lambda p: p.write_text("#define LED 13\n"), "exists and is not a report tririse wrote"),
    ("other.json", lambda p: p.write_text('{"generator": "someone"}'), "exists and is not a report"),
    ("list.json", lambda p: p.write_text('["generator"]'), "exists and is not a report"),
    ("deep.json", lambda p: p.write_text("[" * 100_000), "exists and is not a report"),
    ("huge.json", lambda p: (p.write_text('{"generator": "tririse"}'), os.truncate(p, 1 << 30)),
     "exists and is not a report"),  # sparse: 1 GB that takes no disk, refused unread
    ("link.json", lambda p: p.symlink_to(p.parent.parent / "outside.json"), "is a symlink, not a regular file"),
    ("fifo.json", _make_fifo, r"is a FIFO \(named pipe\), not a regular file|is a special file"),
    ("folder.json", lambda p: p.mkdir(), "is a folder, not a regular file"),
])
def test_write_report_refuses_what_is_not_an_earlier_report_and_changes_nothing(tmp_path, target, make, why):
    out = tmp_path / "out"
    report_like = report_text({"ok": True})
    writer.write_tree({**OLD, "r.json": report_like}, out)
    (tmp_path / "outside.json").write_text(report_like)
    if callable(make):
        make(out / target)
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError) as err:
        write_report(out / target, {"ok": True})
    assert re.search(f"{re.escape(str(out / target))}: ({why}).*so the report is not written there; name a new "
                     "file", str(err.value)), str(err.value)
    assert _snapshot(tmp_path) == before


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


def test_an_owned_subfolder_replaced_by_a_symlink_is_never_written_through(tmp_path):
    out, mine = tmp_path / "c", tmp_path / "mine"
    writer.write_tree({"rise/metrics.json": "old", "rise/a.csv": "old", "top.txt": "old"}, out)
    mine.mkdir()
    (mine / "metrics.json").write_text("the user's")
    shutil.rmtree(out / "rise")
    (out / "rise").symlink_to(mine, target_is_directory=True)
    before = _snapshot(tmp_path)
    for keep in (False, True):
        with pytest.raises(OutputError, match=r"would replace rise/a\.csv \(and 1 more\), which tririse did "
                                                     r"not write"):
            writer.write_tree({"rise/metrics.json": "new", "rise/a.csv": "new", "top.txt": "new"}, out,
                              keep_other_files=keep)
        assert _snapshot(tmp_path) == before
    # an output without rise/ writes beside the link, and deletes nothing through it
    writer.write_tree({"top.txt": "new"}, out, keep_other_files=True)
    assert (mine / "metrics.json").read_text() == "the user's" and (out / "rise").is_symlink()
    assert (out / "top.txt").read_text() == "new"


def test_a_manifest_entry_with_another_sha256_is_the_users(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree({"board.h": "generated", "a.c": "old"}, out)
    (out / "board.h").write_text("the user's board")  # the manifest still names it
    with pytest.raises(OutputError, match=r"board\.h: tririse no longer generates it.*--overwrite-edited"):
        writer.write_tree({"a.c": "new"}, out)
    assert (out / "board.h").read_text() == "the user's board" and (out / "a.c").read_text() == "old"
    assert writer.owned_files(out) == {"a.c"}
    writer.write_tree({"a.c": "new"}, out, overwrite_edited=True)  # left in place, no longer tririse's
    assert _owned(out) == {"a.c": "new", "board.h": "the user's board"}
    assert sorted(json.loads((out / MANIFEST).read_text())["files"]) == ["a.c"]
    with pytest.raises(OutputError, match=r"did not write \(board\.h\)"):
        writer.write_tree({"a.c": "new"}, out)


def test_an_edit_is_refused_with_its_first_differing_line_and_replaced_only_when_asked(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree({"tricopter.c": "line 1\nf = TRI_SIN(x);\nline 3\n"}, out)
    (out / "tricopter.c").write_text("line 1\nf = TRI_COS(x);\nline 3\n")
    with pytest.raises(OutputError, match=r"tricopter\.c:2: yours 'f = TRI_COS\(x\);', tririse's "
                                                 r"'f = TRI_SIN\(y\);'.*--overwrite-edited"):
        writer.write_tree({"tricopter.c": "line 1\nf = TRI_SIN(y);\nline 3\n"}, out)
    with pytest.raises(OutputError, match=r"tricopter\.c: its sha256 is not the one tririse recorded"):
        writer.preflight(out)
    assert (out / "tricopter.c").read_text() == "line 1\nf = TRI_COS(x);\nline 3\n"
    writer.preflight(out, overwrite_edited=True)
    writer.write_tree({"tricopter.c": "line 1\nf = TRI_SIN(y);\nline 3\n"}, out, overwrite_edited=True)
    assert _owned(out) == {"tricopter.c": "line 1\nf = TRI_SIN(y);\nline 3\n"}


def test_an_edit_that_already_holds_the_new_output_is_not_refused(tmp_path):
    # the user hand-applied the change tririse now generates: nothing of theirs is lost, so no --overwrite-edited
    out = tmp_path / "generated"
    writer.write_tree({"a.c": "old\n"}, out)
    (out / "a.c").write_text("new\n")
    with pytest.raises(OutputError, match="its sha256 is not the one tririse recorded"):
        writer.preflight(out)  # the new output is not known yet
    writer.write_tree({"a.c": "new\n"}, out)
    assert _owned(out) == {"a.c": "new\n"}
    writer.preflight(out)


def test_an_edit_past_the_first_mib_is_named_as_such(tmp_path):
    out, head = tmp_path / "generated", "x\n" * (1 << 20)
    writer.write_tree({"big.c": head + "old\n"}, out)
    (out / "big.c").write_text(head + "mine\n")
    with pytest.raises(OutputError, match=r"big\.c: differs beyond the first MiB"):
        writer.write_tree({"big.c": head + "new\n"}, out)


def test_a_long_edited_line_is_shortened_in_the_message(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree({"a.c": "x" * 200}, out)
    (out / "a.c").write_text("y" * 200)
    with pytest.raises(OutputError) as err:
        writer.write_tree({"a.c": "z" * 200}, out)
    assert f"a.c:1: yours '{'y' * 40}…', tririse's '{'z' * 40}…'" in str(err.value) and "y" * 41 not in str(err.value)


def test_a_missing_manifest_entry_is_written_again_or_dropped(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / "a.c").unlink()
    (out / "b.c").unlink()
    writer.write_tree(NEW, out)  # a.c is written again, b.c (gone) is dropped
    assert _owned(out) == NEW


@pytest.mark.parametrize("kind", ["folder", "symlink", "fifo"])
def test_a_manifest_entry_that_is_not_a_regular_file_is_the_users(tmp_path, kind):
    out, target = tmp_path / "generated", tmp_path / "target.c"
    target.write_text("outside")
    writer.write_tree(OLD, out)
    (out / "a.c").unlink()
    {"folder": lambda p: (p.mkdir(), (p / "mine").write_text("mine")),
     "symlink": lambda p: p.symlink_to(target), "fifo": os.mkfifo}[kind](out / "a.c")
    before = _snapshot(tmp_path)
    for keep in (False, True):
        with pytest.raises(OutputError, match=r"would replace a\.c, which tririse did not write"):
            writer.write_tree(NEW, out, keep_other_files=keep)  # never blocks on the FIFO
        assert _snapshot(tmp_path) == before
    writer.write_tree({"x.c": "x"}, out, keep_other_files=True)
    assert _snapshot(tmp_path)["generated/a.c"] == before["generated/a.c"] and target.read_text() == "outside"


@pytest.mark.parametrize("name,make,message", [
    (STAGING, lambda p, t: p.symlink_to(t, target_is_directory=True),
     "is a symlink, not the folder tririse makes there"),
    (STAGING, lambda p, t: p.write_text("x"), "is a file, not the folder tririse makes there"),
    (LOCK, lambda p, t: p.symlink_to(t / "lockfile"), "is a symlink, not the file"),
    (LOCK, lambda p, t: p.mkdir(), "is a folder, not the file"),
    (MANIFEST, lambda p, t: p.symlink_to(t / "lockfile"), "is a symlink, not the manifest"),
])
def test_reserved_paths_of_the_wrong_kind_are_refused_and_the_output_kept(tmp_path, name, make, message):
    out, elsewhere = tmp_path / "generated", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "lockfile").write_text('{"generator": "tririse", "files": {}}')
    writer.write_tree(OLD, out)
    if name == MANIFEST:
        (out / name).unlink()
    make(out / name, elsewhere)
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError, match=f"{re.escape(name)}: {message}"):
        writer.preflight(out)
    with pytest.raises(OutputError, match=f"{re.escape(name)}: {message}"):
        writer.write_tree(NEW, out)
    if name != MANIFEST:
        with pytest.raises(OutputError, match=re.escape(name)):
            writer.recover(out)
    assert _snapshot(tmp_path) == before


def test_preflight_refuses_what_write_tree_refuses_and_creates_nothing(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="is not a folder"):
        writer.preflight(tmp_path / "file")
    writer.preflight(tmp_path / "new" / "deeper")
    assert not (tmp_path / "new").exists()
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    writer.preflight(out)
    (out / "NOTES.md").write_text("mine")
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError) as pre:
        writer.preflight(out)
    with pytest.raises(OutputError) as run:
        writer.write_tree(NEW, out)
    assert str(pre.value) == str(run.value) and "NOTES.md" in str(pre.value)
    writer.preflight(out, keep_other_files=True)
    assert _snapshot(tmp_path) == before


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


def test_a_read_only_folder_is_an_output_error_and_the_output_intact(tmp_path):
    base = Path(tempfile.mkdtemp(prefix="tririse-ro-"))  # reachable by an unprivileged user, unlike tmp_path
    try:
        out = base / "generated"
        writer.write_tree(OLD, out)
        uid = 65534 if os.geteuid() == 0 else None  # root ignores permissions: drop to nobody
        for p in [base, *base.rglob("*")]:
            if uid is not None:
                os.chown(p, uid, uid)
        os.chmod(base, 0o755)
        before = _snapshot(out)
        for p in [out, out / "sub"]:
            os.chmod(p, 0o555)
        msg = _in_child(lambda: writer.write_tree(NEW, out), uid=uid)
        assert msg.startswith("OutputError: ") and "Permission denied; the previous output is intact" in msg, msg
        assert str(out / LOCK) in msg
        assert _snapshot(out) == before
    finally:
        for p in [base, *base.rglob("*")]:
            if p.is_dir():
                os.chmod(p, 0o755)
        shutil.rmtree(base)


def test_a_file_size_limit_is_an_output_error_and_the_output_intact(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    before = _snapshot(out)
    msg = _in_child(lambda: writer.write_tree({"big.bin": b"x" * 100_000, **NEW}, out), fsize=50_000)
    assert msg.startswith("OutputError: ") and "big.bin: File too large; the previous output is intact" in msg, msg
    assert _snapshot(out) == before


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
def test_a_full_disk_at_any_write_leaves_the_output_intact(tmp_path, monkeypatch, call):
    """ENOSPC at the k-th os.write, or the k-th os.open that creates or os.mkdir that makes, for every k."""
    refused = 0
    new = {**NEW, "new/sub/e.c": "new e"}  # new folders, too, so that making one can fail
    for k in range(1, 60):
        out = tmp_path / f"out-{k}"
        writer.write_tree(OLD, out)
        before = _snapshot(out)
        full, count = _full_at(call, k)
        monkeypatch.setattr(os, call, full)
        try:
            writer.write_tree(new, out)
        except OutputError as exc:
            assert "No space left on device; the previous output is intact" in str(exc)
            assert _snapshot(out) == before
            refused += 1
            continue
        finally:
            monkeypatch.undo()
        assert _owned(out) == new
        if count[0] < k:  # no call failed: every one has been tried
            assert refused >= 2
            return
    raise AssertionError("the write never completed")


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


def test_the_msvcrt_lock_is_taken_and_refused_like_flock(tmp_path, monkeypatch):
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
    writer.write_tree(OLD, out)
    (out / LOCK).write_bytes(LOCK_MARKER)
    locked.add(os.stat(out / LOCK).st_ino)  # another run holds it
    with pytest.raises(OutputError, match="another tririse run has held"):
        writer.write_tree(NEW, out)
    assert {n: t for n, t in _owned(out).items() if n != LOCK} == OLD


def test_a_fifo_in_the_output_folder_is_foreign_and_never_opened(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    os.mkfifo(out / "pipe")
    with pytest.raises(OutputError, match=r"did not write \(pipe\)"):
        writer.write_tree(NEW, out)
    writer.write_tree(NEW, out, keep_other_files=True)
    assert _owned(out) == NEW and stat.S_ISFIFO(os.lstat(out / "pipe").st_mode)


def test_a_hard_link_to_a_generated_file_keeps_its_bytes(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    os.link(out / "a.c", tmp_path / "mine.c")
    os.link(out / "b.c", tmp_path / "mine_b.c")
    writer.write_tree(NEW, out)  # renames over, and unlinks, names: never writes into an inode
    assert _owned(out) == NEW
    assert (tmp_path / "mine.c").read_text() == "old a" and (tmp_path / "mine_b.c").read_text() == "old b"


def test_a_file_replaced_by_a_folder_of_the_same_name_and_back(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree({"x": "file"}, out)
    writer.write_tree({"x/y.c": "in a folder"}, out)  # the owned file x is deleted before x/ is made
    assert _owned(out) == {"x/y.c": "in a folder"}
    writer.write_tree({"x": "file again"}, out)
    assert _owned(out) == {"x": "file again"}
    with pytest.raises(OutputError, match="is both a file and a folder"):
        writer.write_tree({"x": "1", "x/y": "2"}, out)


def test_a_huge_manifest_is_refused_without_being_read(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    with open(out / MANIFEST, "r+b") as fh:
        fh.truncate(1 << 30)  # sparse: 1 GB that takes no disk
    before = (out / MANIFEST).stat()
    with pytest.raises(OutputError, match="larger than 16 MiB, so not a manifest tririse wrote"):
        writer.write_tree(NEW, out)
    assert (out / MANIFEST).stat().st_size == before.st_size and (out / "a.c").read_text() == "old a"


@pytest.mark.parametrize("text", ['{"generator": "tririse", "files": {"a.c": "00"}}', '{"generator": "trir',
                                  '[' * 100_000, '{"generator": "tririse", "files": {"../x": "' + "0" * 64 + '"}}'])
def test_a_tampered_or_truncated_manifest_is_refused(tmp_path, text):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / MANIFEST).write_text(text)
    before = _snapshot(out)
    with pytest.raises(OutputError, match="not a manifest tririse can read"):
        writer.write_tree(NEW, out)
    assert _snapshot(out) == before


def test_names_with_newlines_and_unicode(tmp_path):
    out = tmp_path / "generated"
    files = {"sub/ünï código.c": "u", "line\nbreak.c": "n"}
    writer.write_tree(files, out)
    assert _owned(out) == files and writer.owned_files(out) == set(files)
    (out / "evil\nname").write_text("mine")
    with pytest.raises(OutputError, match=r"did not write \('evil\\nname'\)"):
        writer.write_tree(files, out)


def test_a_users_file_named_like_the_lock_is_refused_and_kept(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / LOCK).write_text("my notes on locking\n")
    before = _snapshot(tmp_path)
    for call in (writer.preflight, writer.recover, lambda o: writer.write_tree(NEW, o)):
        with pytest.raises(OutputError, match=r"generated/\.tririse\.lock: is not a lock tririse made \(it "
                                                     r"lacks tririse's marker line\), so it is yours.*nothing was "
                                                     r"changed"):
            call(out)
        assert _snapshot(tmp_path) == before


def test_a_lock_holding_only_part_of_its_marker_is_refused_after_a_short_wait(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    for n in (0, 7, len(LOCK_MARKER) - 1):
        (out / LOCK).write_bytes(LOCK_MARKER[:n])
        before = _snapshot(tmp_path)
        writer.preflight(out)  # a run may be creating it: only the run itself, holding it, decides
        t0 = time.monotonic()
        with pytest.raises(OutputError, match=r"\.tririse\.lock: is empty or holds only part"):
            writer.write_tree(NEW, out)
        assert LOCK_GRACE_S <= time.monotonic() - t0 < LOCK_GRACE_S + 5
        assert _snapshot(tmp_path) == before


def test_a_killed_runs_lock_is_taken_over_and_removed(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / LOCK).write_bytes(LOCK_MARKER)
    writer.recover(out)
    assert not (out / LOCK).exists()
    (out / LOCK).write_bytes(LOCK_MARKER)
    writer.write_tree(NEW, out)
    assert _owned(out) == NEW and not (out / LOCK).exists()


def test_a_lock_replaced_during_a_run_is_not_removed_at_its_end(tmp_path, monkeypatch):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    real = writer._commit

    def swap(root, plan):
        real(root, plan)
        os.unlink(out / LOCK)
        (out / LOCK).write_text("the user's, made during the run")

    monkeypatch.setattr(writer, "_commit", swap)
    writer.write_tree(NEW, out)
    assert (out / LOCK).read_text() == "the user's, made during the run" and _owned(out) == {
        **NEW, LOCK: "the user's, made during the run"}


def _killed_staging(tmp_path, name, k):
    """A folder holding OLD and the staging of a write of NEW killed at its k-th os.fsync."""
    out = tmp_path / name
    writer.write_tree(OLD, out)
    proc = subprocess.run([sys.executable, "-c", _KILLER, str(out), str(k), "fsync"], capture_output=True)
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
    assert (out / STAGING / PLAN).exists()
    return out


@pytest.mark.parametrize("k", [1, 3, 10])  # at the plan's fsync; a staged file's; after the staged manifest
def test_user_files_in_the_staging_folder_are_refused_and_kept(tmp_path, k):
    out = _killed_staging(tmp_path, "generated", k)
    (out / STAGING / "mine.txt").write_text("mine")
    (out / STAGING / "sub").mkdir(exist_ok=True)
    (out / STAGING / "sub" / "link").symlink_to(tmp_path)
    before = _snapshot(tmp_path)
    before.pop(f"generated/{LOCK}")  # the killed run's lock: taken over and removed
    for call in (writer.preflight, writer.recover, lambda o: writer.write_tree(NEW, o)):
        with pytest.raises(OutputError, match=r"\.tririse-staging: holds entries tririse did not put there "
                                                     r"\(mine\.txt, sub/link\); move them out of it"):
            call(out)
        assert {p: v for p, v in _snapshot(tmp_path).items() if p != f"generated/{LOCK}"} == before
    (out / STAGING / "mine.txt").unlink()
    (out / STAGING / "sub" / "link").unlink()
    writer.recover(out)  # now only what tririse staged: removed (k < 10) or committed (k = 10)
    assert _owned(out) == (NEW if k == 10 else OLD) and not (out / STAGING).exists()


def test_a_staging_folder_without_a_plan_is_the_users_unless_empty(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / STAGING).mkdir()
    writer.write_tree(NEW, out)  # an empty one (a run killed right after making it) is removed
    assert _owned(out) == NEW and not (out / STAGING).exists()
    (out / STAGING).mkdir()
    (out / STAGING / "a.c").write_text("mine")
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError, match=r"holds entries tririse did not put there \(a\.c\)"):
        writer.write_tree(OLD, out)
    assert _snapshot(tmp_path) == before


def test_a_kill_while_the_plan_is_written_leaves_a_staging_that_is_removed(tmp_path):
    plan = (_killed_staging(tmp_path, "whole", 1) / STAGING / PLAN).read_bytes()
    assert plan.startswith(b"tririse staging plan\n") and plan.endswith(b"\nend\n")
    for n in sorted({0, 5, 21, 30, len(plan) // 2, len(plan) - 1, len(plan)}):
        out = _killed_staging(tmp_path, f"cut-{n}", 1)
        assert sorted(os.listdir(out / STAGING)) == [PLAN]  # nothing staged before the plan
        os.truncate(out / STAGING / PLAN, n)
        writer.recover(out)
        assert _owned(out) == OLD and not (out / STAGING).exists()


@pytest.mark.parametrize("text", [b"not a plan at all\n", b"tririse staging plan\nmanifest 00\nend\n",
                                  b"tririse staging plan\nmanifest " + b"0" * 64 + b'\nfile "../x"\nend\n'])
def test_a_plan_tririse_did_not_write_is_refused(tmp_path, text):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / STAGING).mkdir()
    (out / STAGING / PLAN).write_bytes(text)
    before = _snapshot(tmp_path)
    with pytest.raises(OutputError, match=r"\.tririse-plan: is not a plan tririse wrote"):
        writer.write_tree(NEW, out)
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("when", ["before the manifest is staged", "after the commit"])
def test_entries_swapped_into_the_staging_during_a_run_are_left(tmp_path, monkeypatch, when):
    """A user symlink put into the staging folder, or in its place, while a run writes: never unlinked."""
    out, elsewhere = tmp_path / "generated", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "keep.txt").write_text("mine")
    writer.write_tree(OLD, out)
    real_write_new, real_replace = writer_fs._Dir.write_new, os.replace

    def swap_in(self, name, data):  # a symlink beside the staged files
        if name == MANIFEST:
            (out / STAGING / "link").symlink_to(elsewhere)
        return real_write_new(self, name, data)

    def swap_folder(src, dst, **kw):  # the staging folder itself replaced by a symlink
        real_replace(src, dst, **kw)
        if dst == MANIFEST and kw.get("src_dir_fd") != kw.get("dst_dir_fd"):
            os.rename(out / STAGING, tmp_path / "moved")
            (out / STAGING).symlink_to(elsewhere, target_is_directory=True)

    if when == "after the commit":
        monkeypatch.setattr(os, "replace", swap_folder)
        writer.write_tree(NEW, out)
        assert os.listdir(tmp_path / "moved") == []  # cleared through the folder it opened, not the link
    else:
        monkeypatch.setattr(writer_fs._Dir, "write_new", swap_in)
        writer.write_tree(NEW, out)
        assert os.listdir(out / STAGING) == ["link"]  # the run committed; the user's entry is left
    monkeypatch.undo()
    assert os.path.islink(out / STAGING / "link") or os.path.islink(out / STAGING)
    assert (elsewhere / "keep.txt").read_text() == "mine" and os.listdir(elsewhere) == ["keep.txt"]
    assert {n: t for n, t in _owned(out).items() if not n.startswith(STAGING)} == NEW
