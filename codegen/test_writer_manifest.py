"""Ownership by content (codegen/writer_manifest.py): a file is tririse's only when the manifest names it with
its sha256; an edit is refused with its first differing line unless --overwrite-edited, a missing or
non-regular entry is not tririse's, and a manifest that is huge, tampered with or cut short is refused."""
import json
import os

import pytest

from tririse.codegen import writer
from tririse.codegen.writer_manifest import MANIFEST, OutputError


def test_a_manifest_entry_with_another_sha256_is_the_users(tmp_path, owned):
    out = tmp_path / "generated"
    writer.write_tree({"board.h": "generated", "a.c": "old"}, out)
    (out / "board.h").write_text("the user's board")  # the manifest still names it
    with pytest.raises(OutputError, match=r"board\.h: tririse no longer generates it.*--overwrite-edited"):
        writer.write_tree({"a.c": "new"}, out)
    assert (out / "board.h").read_text() == "the user's board" and (out / "a.c").read_text() == "old"
    assert writer.owned_files(out) == {"a.c"}
    writer.write_tree({"a.c": "new"}, out, overwrite_edited=True)  # left in place, no longer tririse's
    assert owned(out) == {"a.c": "new", "board.h": "the user's board"}
    assert sorted(json.loads((out / MANIFEST).read_text())["files"]) == ["a.c"]
    with pytest.raises(OutputError, match=r"did not write \(board\.h\)"):
        writer.write_tree({"a.c": "new"}, out)


def test_an_edit_is_refused_with_its_first_differing_line_and_replaced_only_when_asked(tmp_path, owned):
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
    assert owned(out) == {"tricopter.c": "line 1\nf = TRI_SIN(y);\nline 3\n"}


def test_an_edit_that_already_holds_the_new_output_is_not_refused(tmp_path, owned):
    # the user hand-applied the change tririse now generates: nothing of theirs is lost, so no --overwrite-edited
    out = tmp_path / "generated"
    writer.write_tree({"a.c": "old\n"}, out)
    (out / "a.c").write_text("new\n")
    with pytest.raises(OutputError, match="its sha256 is not the one tririse recorded"):
        writer.preflight(out)  # the new output is not known yet
    writer.write_tree({"a.c": "new\n"}, out)
    assert owned(out) == {"a.c": "new\n"}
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


def test_a_missing_manifest_entry_is_written_again_or_dropped(tmp_path, old_files, new_files, owned):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / "a.c").unlink()
    (out / "b.c").unlink()
    writer.write_tree(new_files, out)  # a.c is written again, b.c (gone) is dropped
    assert owned(out) == new_files


@pytest.mark.parametrize("kind", ["folder", "symlink", "fifo"])
def test_a_manifest_entry_that_is_not_a_regular_file_is_the_users(tmp_path, kind, old_files, new_files, snapshot):
    out, target = tmp_path / "generated", tmp_path / "target.c"
    target.write_text("outside")
    writer.write_tree(old_files, out)
    (out / "a.c").unlink()
    {"folder": lambda p: (p.mkdir(), (p / "mine").write_text("mine")),
     "symlink": lambda p: p.symlink_to(target), "fifo": os.mkfifo}[kind](out / "a.c")
    before = snapshot(tmp_path)
    for keep in (False, True):
        with pytest.raises(OutputError, match=r"would replace a\.c, which tririse did not write"):
            writer.write_tree(new_files, out, keep_other_files=keep)  # never blocks on the FIFO
        assert snapshot(tmp_path) == before
    writer.write_tree({"x.c": "x"}, out, keep_other_files=True)
    assert snapshot(tmp_path)["generated/a.c"] == before["generated/a.c"] and target.read_text() == "outside"


def test_a_huge_manifest_is_refused_without_being_read(tmp_path, old_files, new_files):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    with open(out / MANIFEST, "r+b") as fh:
        fh.truncate(1 << 30)  # sparse: 1 GB that takes no disk
    before = (out / MANIFEST).stat()
    with pytest.raises(OutputError, match="larger than 16 MiB, so not a manifest tririse wrote"):
        writer.write_tree(new_files, out)
    assert (out / MANIFEST).stat().st_size == before.st_size and (out / "a.c").read_text() == "old a"


@pytest.mark.parametrize("text", ['{"generator": "tririse", "files": {"a.c": "00"}}', '{"generator": "trir',
                                  '[' * 100_000, '{"generator": "tririse", "files": {"../x": "' + "0" * 64 + '"}}'])
def test_a_tampered_or_truncated_manifest_is_refused(tmp_path, text, old_files, new_files, snapshot):
    out = tmp_path / "generated"
    writer.write_tree(old_files, out)
    (out / MANIFEST).write_text(text)
    before = snapshot(out)
    with pytest.raises(OutputError, match="not a manifest tririse can read"):
        writer.write_tree(new_files, out)
    assert snapshot(out) == before
