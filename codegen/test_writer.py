import builtins
import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

from tririse.codegen import writer

OLD = {"a.c": "old a", "b.c": "old b", "sub/c.h": "old c"}
NEW = {"a.c": "new a", "sub/c.h": "new c", "d.txt": "new d"}


def _tree(folder):
    """{relative path: text} of every file in ``folder`` (the manifest included)."""
    return {p.relative_to(folder).as_posix(): p.read_text() for p in folder.rglob("*") if p.is_file()}


def _owned(folder):
    return {n: t for n, t in _tree(folder).items() if n != writer.MANIFEST}


def test_replaces_exactly_the_files_it_wrote(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    writer.write_tree(NEW, out)
    assert _owned(out) == NEW
    manifest = json.loads((out / writer.MANIFEST).read_text())
    assert sorted(manifest["files"]) == sorted(NEW)
    assert not (out / "sub" / "b.c").exists() and not (out / writer.STAGING).exists()


def test_a_folder_holding_user_files_is_refused_and_left_as_it_was(tmp_path):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    (out / "board.h").write_text("mine too")
    with pytest.raises(writer.OutputError, match=r"holds files tririse did not write \(NOTES.md, board.h\).*"
                                                 r"--keep-other-files"):
        writer.write_tree(NEW, out)
    assert _tree(out) == {"NOTES.md": "mine", "board.h": "mine too"}


def test_out_dot_inside_a_project_deletes_nothing(tmp_path, monkeypatch):
    project = tmp_path / "project"
    (project / ".git").mkdir(parents=True)
    (project / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (project / "main.c").write_text("int main(void) { return 0; }\n")
    monkeypatch.chdir(project)
    with pytest.raises(writer.OutputError, match=r"\.git/, main\.c"):
        writer.write_tree(NEW, ".")
    assert _tree(project) == {".git/HEAD": "ref: refs/heads/main\n", "main.c": "int main(void) { return 0; }\n"}


def test_keep_other_files_writes_beside_them_and_never_over_them(tmp_path):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    writer.write_tree(OLD, out, keep_other_files=True)
    writer.write_tree(NEW, out, keep_other_files=True)
    assert _owned(out) == {**NEW, "NOTES.md": "mine"}
    with pytest.raises(writer.OutputError, match="would replace NOTES.md, which tririse did not write"):
        writer.write_tree({"NOTES.md": "generated"}, out, keep_other_files=True)
    assert (out / "NOTES.md").read_text() == "mine"


def test_a_user_file_added_to_an_output_folder_is_kept(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    (out / "sub" / "local.h").write_text("mine")
    with pytest.raises(writer.OutputError, match=r"sub/local\.h"):
        writer.write_tree(NEW, out)
    writer.write_tree({"a.c": "x"}, out, keep_other_files=True)
    assert _owned(out) == {"a.c": "x", "sub/local.h": "mine"}


def test_a_folder_of_an_older_tririse_is_recognised_by_its_banner(tmp_path):
    out = tmp_path / "generated"
    out.mkdir()
    (out / "tricopter.c").write_text("/*\n * tricopter.c: generated — do not edit.\n * Generator: tririse 0.1.0\n */\n")
    writer.write_tree({"tricopter.h": "new"}, out)
    assert _owned(out) == {"tricopter.h": "new"}


@pytest.mark.parametrize("name", ["../x", "/etc/x", "a/../../x", "", "a//b", ".", writer.MANIFEST, "a\\b"])
def test_names_outside_the_folder_are_refused(tmp_path, name):
    with pytest.raises(writer.OutputError, match="not a plain relative path"):
        writer.write_tree({name: "x"}, tmp_path / "out")
    assert not (tmp_path / "out").exists() and not (tmp_path / "x").exists()


def test_a_file_in_place_of_the_folder_is_refused(tmp_path):
    (tmp_path / "out").write_text("mine")
    with pytest.raises(writer.OutputError, match="is not a folder"):
        writer.write_tree(NEW, tmp_path / "out")
    assert (tmp_path / "out").read_text() == "mine"


def test_failure_while_staging_leaves_previous_files_intact(tmp_path, monkeypatch):
    out = tmp_path / "generated"
    writer.write_tree(OLD, out)
    real_open, calls = builtins.open, []

    def failing_open(path, *args, **kwargs):
        calls.append(path)
        if len(calls) == 2:
            raise OSError("disk full")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", failing_open)
    with pytest.raises(OSError, match="disk full"):
        writer.write_tree(NEW, out)
    monkeypatch.undo()
    assert _owned(out) == OLD and not (out / writer.STAGING).exists() and not (out / writer.LOCK).exists()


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


@pytest.mark.parametrize("point", ["replace", "fsync"])
def test_sigkill_at_any_rename_or_fsync_leaves_the_old_or_the_new_output(tmp_path, point):
    seen = set()
    for out in _kill_points(tmp_path, point):
        writer.recover(out)  # what the next run (or a reader) does first
        state = _owned(out)
        assert state in (OLD, NEW), state
        assert sorted(json.loads((out / writer.MANIFEST).read_text())["files"]) == sorted(state)
        assert not (out / writer.STAGING).exists() and not (out / writer.LOCK).exists()
        seen.add("new" if state == NEW else "old")
        writer.write_tree(NEW, out)  # and the next run then completes
        assert _owned(out) == NEW
    # no rename happens before the commit point, so a kill at one is always rolled forward
    assert seen == ({"new"} if point == "replace" else {"old", "new"})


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
    assert sorted(os.listdir(out)) == sorted([*state, writer.MANIFEST])


def test_write_file_replaces_a_report_atomically(tmp_path):
    report = tmp_path / "report.json"
    writer.write_file(report, "{}\n")
    writer.write_file(report, "[]\n")
    assert report.read_text() == "[]\n" and [p.name for p in tmp_path.iterdir()] == ["report.json"]
    with pytest.raises(writer.OutputError, match="is a folder"):
        writer.write_file(tmp_path, "x")
