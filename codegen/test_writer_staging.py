"""The staging folder and the other reserved names (codegen/writer_staging.py): of the wrong kind, holding a
user's entries, left by a run killed while it staged or wrote its plan, or given a plan tririse did not
write: refused or recovered, never a user's entry removed."""
import os
import re
import signal

import pytest

from tririse.codegen import writer, writer_fs
from tririse.codegen.writer_manifest import LOCK, MANIFEST, PLAN, STAGING, OutputError


@pytest.mark.parametrize("name,make,message", [
    (STAGING, lambda p, t: p.symlink_to(t, target_is_directory=True),
     "is a symlink, not the folder tririse makes there"),
    (STAGING, lambda p, t: p.write_text("x"), "is a file, not the folder tririse makes there"),
    (LOCK, lambda p, t: p.symlink_to(t / "lockfile"), "is a symlink, not the file"),
    (LOCK, lambda p, t: p.mkdir(), "is a folder, not the file"),
    (MANIFEST, lambda p, t: p.symlink_to(t / "lockfile"), "is a symlink, not the manifest"),
])
def test_reserved_paths_of_the_wrong_kind_are_refused_and_the_output_kept(tmp_path, name, make, message, old_files,
                                                                          new_files, snapshot):
    out, elsewhere = tmp_path / "generated", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "lockfile").write_text('{"generator": "tririse", "files": {}}')
    writer.write_tree(old_files, out)
    if name == MANIFEST:
        (out / name).unlink()
    make(out / name, elsewhere)
    before = snapshot(tmp_path)
    with pytest.raises(OutputError, match=f"{re.escape(name)}: {message}"):
        writer.preflight(out)
    with pytest.raises(OutputError, match=f"{re.escape(name)}: {message}"):
        writer.write_tree(new_files, out)
    if name != MANIFEST:
        with pytest.raises(OutputError, match=re.escape(name)):
            writer.recover(out)
    assert snapshot(tmp_path) == before


def _killed_staging(killed_write, tmp_path, name, k):
    """A folder holding OLD and the staging of a write of NEW killed at its k-th os.fsync."""
    out = tmp_path / name
    proc = killed_write(out, k, "fsync")
    assert proc.returncode == -signal.SIGKILL, proc.stderr.decode()
    assert (out / STAGING / PLAN).exists()
    return out


@pytest.mark.parametrize("k", [1, 3, 10])  # at the plan's fsync; a staged file's; after the staged manifest
def test_user_files_in_the_staging_folder_are_refused_and_kept(tmp_path, k, old_files, new_files, owned, snapshot,
                                                               killed_write):
    out = _killed_staging(killed_write, tmp_path, "generated", k)
    (out / STAGING / "mine.txt").write_text("mine")
    (out / STAGING / "sub").mkdir(exist_ok=True)
    (out / STAGING / "sub" / "link").symlink_to(tmp_path)
    before = snapshot(tmp_path)
    before.pop(f"generated/{LOCK}")  # the killed run's lock: taken over and removed
    for call in (writer.preflight, writer.recover, lambda o: writer.write_tree(new_files, o)):
        with pytest.raises(OutputError, match=r"\.tririse-staging: holds entries tririse did not put there "
                                                     r"\(mine\.txt, sub/link\); move them out of it"):
            call(out)
        assert {p: v for p, v in snapshot(tmp_path).items() if p != f"generated/{LOCK}"} == before
    (out / STAGING / "mine.txt").unlink()
    (out / STAGING / "sub" / "link").unlink()
    writer.recover(out)  # now only what tririse staged: removed (k < 10) or committed (k = 10)
    assert owned(out) == (new_files if k == 10 else old_files) and not (out / STAGING).exists()


def test_a_staging_folder_without_a_plan_is_the_users_unless_empty(tmp_path, old_files, new_files, owned, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / STAGING).mkdir()
    writer.write_tree(new_files, out)  # an empty one (a run killed right after making it) is removed
    assert owned(out) == new_files and not (out / STAGING).exists()
    (out / STAGING).mkdir()
    (out / STAGING / "a.c").write_text("mine")
    before = snapshot(tmp_path)
    with pytest.raises(OutputError, match=r"holds entries tririse did not put there \(a\.c\)"):
        writer.write_tree(old_files, out)
    assert snapshot(tmp_path) == before


def test_a_kill_while_the_plan_is_written_leaves_a_staging_that_is_removed(tmp_path, old_files, owned, killed_write):
    plan = (_killed_staging(killed_write, tmp_path, "whole", 1) / STAGING / PLAN).read_bytes()
    assert plan.startswith(b"tririse staging plan\n") and plan.endswith(b"\nend\n")
    for n in sorted({0, 5, 21, 30, len(plan) // 2, len(plan) - 1, len(plan)}):
        out = _killed_staging(killed_write, tmp_path, f"cut-{n}", 1)
        assert sorted(os.listdir(out / STAGING)) == [PLAN]  # nothing staged before the plan
        os.truncate(out / STAGING / PLAN, n)
        writer.recover(out)
        assert owned(out) == old_files and not (out / STAGING).exists()


@pytest.mark.parametrize("text", [b"not a plan at all\n", b"tririse staging plan\nmanifest 00\nend\n",
                                  b"tririse staging plan\nmanifest " + b"0" * 64 + b'\nfile "../x"\nend\n'])
def test_a_plan_tririse_did_not_write_is_refused(tmp_path, text, old_files, new_files, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / STAGING).mkdir()
    (out / STAGING / PLAN).write_bytes(text)
    before = snapshot(tmp_path)
    with pytest.raises(OutputError, match=r"\.tririse-plan: is not a plan tririse wrote"):
        writer.write_tree(new_files, out)
    assert snapshot(tmp_path) == before


@pytest.mark.parametrize("when", ["before the manifest is staged", "after the commit"])
def test_entries_swapped_into_the_staging_during_a_run_are_left(tmp_path, monkeypatch, when, old_files, new_files,
                                                                owned):
    """A user symlink put into the staging folder, or in its place, while a run writes: never unlinked."""
    out, elsewhere = tmp_path / "generated", tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "keep.txt").write_text("mine")
    writer.write_tree(old_files, out)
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
        writer.write_tree(new_files, out)
        assert os.listdir(tmp_path / "moved") == []  # cleared through the folder it opened, not the link
    else:
        monkeypatch.setattr(writer_fs._Dir, "write_new", swap_in)
        writer.write_tree(new_files, out)
        assert os.listdir(out / STAGING) == ["link"]  # the run committed; the user's entry is left
    monkeypatch.undo()
    assert os.path.islink(out / STAGING / "link") or os.path.islink(out / STAGING)
    assert (elsewhere / "keep.txt").read_text() == "mine" and os.listdir(elsewhere) == ["keep.txt"]
    assert {n: t for n, t in owned(out).items() if not n.startswith(STAGING)} == new_files
