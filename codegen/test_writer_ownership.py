"""The writer's promise (codegen/writer.py): a run replaces exactly the files tririse wrote there; anything
else in the output folder is the user's (their files, copies with a generated banner, FIFOs, hard links,
symlinked folders, odd names) and is refused or kept, never replaced, deleted or written through; preflight
refuses what a run would."""
import json
import os
import shutil
import stat

import pytest

from tririse.codegen import writer
from tririse.codegen.writer_manifest import MANIFEST, STAGING, OutputError


def test_replaces_exactly_the_files_it_wrote(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    writer.write_tree(new_files, out)
    assert owned(out) == new_files
    manifest = json.loads((out / MANIFEST).read_text())
    assert sorted(manifest["files"]) == sorted(new_files)
    assert not (out / "sub" / "b.c").exists() and not (out / STAGING).exists()


def test_a_folder_holding_user_files_is_refused_and_left_as_it_was(tmp_path, new_files, tree):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    (out / "board.h").write_text("mine too")
    with pytest.raises(OutputError, match=r"holds files tririse did not write \(NOTES.md, board.h\).*"
                                                 r"--keep-other-files"):
        writer.write_tree(new_files, out)
    assert tree(out) == {"NOTES.md": "mine", "board.h": "mine too"}


def test_out_dot_inside_a_project_deletes_nothing(tmp_path, monkeypatch, new_files, tree):
    project = tmp_path / "project"
    (project / ".git").mkdir(parents=True)
    (project / ".git" / "HEAD").write_text("ref: refs/heads/main\n")
    (project / "main.c").write_text("int main(void) { return 0; }\n")
    monkeypatch.chdir(project)
    with pytest.raises(OutputError, match=r"\.git/, main\.c"):
        writer.write_tree(new_files, ".")
    assert tree(project) == {".git/HEAD": "ref: refs/heads/main\n", "main.c": "int main(void) { return 0; }\n"}


def test_keep_other_files_writes_beside_them_and_never_over_them(tmp_path, old_files, new_files, owned):
    out = tmp_path / "firmware"
    out.mkdir()
    (out / "NOTES.md").write_text("mine")
    writer.write_tree(old_files, out, keep_other_files=True)
    writer.write_tree(new_files, out, keep_other_files=True)
    assert owned(out) == {**new_files, "NOTES.md": "mine"}
    with pytest.raises(OutputError, match="would replace NOTES.md, which tririse did not write"):
        writer.write_tree({"NOTES.md": "generated"}, out, keep_other_files=True)
    assert (out / "NOTES.md").read_text() == "mine"


def test_a_user_file_added_to_an_output_folder_is_kept(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / "sub" / "local.h").write_text("mine")
    with pytest.raises(OutputError, match=r"sub/local\.h"):
        writer.write_tree(new_files, out)
    writer.write_tree({"a.c": "x"}, out, keep_other_files=True)
    assert owned(out) == {"a.c": "x", "sub/local.h": "mine"}


def test_a_banner_copy_without_a_manifest_is_the_users(tmp_path, owned):
    # was: a folder of an older tririse is recognised by its banner; now nothing without a manifest is tririse's
    out = tmp_path / "generated"
    out.mkdir()
    banner = "/*\n * tricopter.c: generated — do not edit.\n * Generator: tririse 0.1.0\n */\n"
    (out / "my_backup.c").write_text(banner)
    with pytest.raises(OutputError, match=r"did not write \(my_backup\.c\)"):
        writer.write_tree({"tricopter.h": "new"}, out)
    writer.write_tree({"tricopter.h": "new"}, out, keep_other_files=True)
    assert owned(out) == {"tricopter.h": "new", "my_backup.c": banner}


@pytest.mark.parametrize("name", ["../x", "/etc/x", "a/../../x", "", "a//b", ".", MANIFEST, "a\\b"])
def test_names_outside_the_folder_are_refused(tmp_path, name):
    with pytest.raises(OutputError, match="not a plain relative path"):
        writer.write_tree({name: "x"}, tmp_path / "out")
    assert not (tmp_path / "out").exists() and not (tmp_path / "x").exists()


def test_a_file_in_place_of_the_folder_is_refused(tmp_path, new_files):
    (tmp_path / "out").write_text("mine")
    with pytest.raises(OutputError, match="is not a folder"):
        writer.write_tree(new_files, tmp_path / "out")
    assert (tmp_path / "out").read_text() == "mine"


def test_an_owned_subfolder_replaced_by_a_symlink_is_never_written_through(tmp_path, snapshot):
    out, mine = tmp_path / "c", tmp_path / "mine"
    writer.write_tree({"rise/metrics.json": "old", "rise/a.csv": "old", "top.txt": "old"}, out)
    mine.mkdir()
    (mine / "metrics.json").write_text("the user's")
    shutil.rmtree(out / "rise")
    (out / "rise").symlink_to(mine, target_is_directory=True)
    before = snapshot(tmp_path)
    for keep in (False, True):
        with pytest.raises(OutputError, match=r"would replace rise/a\.csv \(and 1 more\), which tririse did "
                                                     r"not write"):
            writer.write_tree({"rise/metrics.json": "new", "rise/a.csv": "new", "top.txt": "new"}, out,
                              keep_other_files=keep)
        assert snapshot(tmp_path) == before
    # an output without rise/ writes beside the link, and deletes nothing through it
    writer.write_tree({"top.txt": "new"}, out, keep_other_files=True)
    assert (mine / "metrics.json").read_text() == "the user's" and (out / "rise").is_symlink()
    assert (out / "top.txt").read_text() == "new"


def test_preflight_refuses_what_write_tree_refuses_and_creates_nothing(tmp_path, old_files, new_files, snapshot):
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputError, match="is not a folder"):
        writer.preflight(tmp_path / "file")
    writer.preflight(tmp_path / "new" / "deeper")
    assert not (tmp_path / "new").exists()
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    writer.preflight(out)
    (out / "NOTES.md").write_text("mine")
    before = snapshot(tmp_path)
    with pytest.raises(OutputError) as pre:
        writer.preflight(out)
    with pytest.raises(OutputError) as run:
        writer.write_tree(new_files, out)
    assert str(pre.value) == str(run.value) and "NOTES.md" in str(pre.value)
    writer.preflight(out, keep_other_files=True)
    assert snapshot(tmp_path) == before


def test_a_fifo_in_the_output_folder_is_foreign_and_never_opened(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    os.mkfifo(out / "pipe")
    with pytest.raises(OutputError, match=r"did not write \(pipe\)"):
        writer.write_tree(new_files, out)
    writer.write_tree(new_files, out, keep_other_files=True)
    assert owned(out) == new_files and stat.S_ISFIFO(os.lstat(out / "pipe").st_mode)


def test_a_hard_link_to_a_generated_file_keeps_its_bytes(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    os.link(out / "a.c", tmp_path / "mine.c")
    os.link(out / "b.c", tmp_path / "mine_b.c")
    writer.write_tree(new_files, out)  # renames over, and unlinks, names: never writes into an inode
    assert owned(out) == new_files
    assert (tmp_path / "mine.c").read_text() == "old a" and (tmp_path / "mine_b.c").read_text() == "old b"


def test_a_file_replaced_by_a_folder_of_the_same_name_and_back(tmp_path, owned):
    out = tmp_path / "generated"
    writer.write_tree({"x": "file"}, out)
    writer.write_tree({"x/y.c": "in a folder"}, out)  # the owned file x is deleted before x/ is made
    assert owned(out) == {"x/y.c": "in a folder"}
    writer.write_tree({"x": "file again"}, out)
    assert owned(out) == {"x": "file again"}
    with pytest.raises(OutputError, match="is both a file and a folder"):
        writer.write_tree({"x": "1", "x/y": "2"}, out)


def test_names_with_newlines_and_unicode(tmp_path, owned):
    out = tmp_path / "generated"
    files = {"sub/ünï código.c": "u", "line\nbreak.c": "n"}
    writer.write_tree(files, out)
    assert owned(out) == files and writer.owned_files(out) == set(files)
    (out / "evil\nname").write_text("mine")
    with pytest.raises(OutputError, match=r"did not write \('evil\\nname'\)"):
        writer.write_tree(files, out)
