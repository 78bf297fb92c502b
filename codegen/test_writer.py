import builtins

import pytest

from tririse.codegen import writer


def test_replaces_folder_contents_exactly(tmp_path):
    out = tmp_path / "generated"
    writer.write_tree({"a.c": "1", "sub/b.h": "2"}, out)
    writer.write_tree({"a.c": "3"}, out)
    assert sorted(p.name for p in out.rglob("*") if p.is_file()) == ["a.c"]
    assert (out / "a.c").read_text() == "3"


def test_failure_midway_leaves_previous_files_intact(tmp_path, monkeypatch):
    out = tmp_path / "generated"
    writer.write_tree({"a.c": "old a", "b.c": "old b"}, out)
    real_open, calls = builtins.open, []

    def failing_open(path, *args, **kwargs):
        calls.append(path)
        if len(calls) == 2:
            raise OSError("disk full")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", failing_open)
    with pytest.raises(OSError, match="disk full"):
        writer.write_tree({"a.c": "new a", "b.c": "new b"}, out)
    monkeypatch.undo()
    assert (out / "a.c").read_text() == "old a" and (out / "b.c").read_text() == "old b"
    assert not list(tmp_path.glob(".generated.new-*"))


def test_leftover_staging_folder_from_a_killed_run_is_removed(tmp_path):
    (tmp_path / ".generated.new-dead").mkdir()
    writer.write_tree({"a.c": "x"}, tmp_path / "generated")
    assert not (tmp_path / ".generated.new-dead").exists()
