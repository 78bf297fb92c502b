"""Single files the writer replaces (codegen/writer_report.py): a cache entry atomically, and a --json report
only over an earlier report, never over a reserved name, a generated file, a user's file, a symlink, a FIFO
or a folder."""
import json
import os
import re

import pytest

from tririse.codegen import writer
from tririse.codegen.writer_lock import LOCK_MARKER
from tririse.codegen.writer_manifest import LOCK, MANIFEST, STAGING, OutputError
from tririse.codegen.writer_report import report_text, write_file, write_report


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
def test_write_report_refuses_what_is_not_an_earlier_report_and_changes_nothing(tmp_path, target, make, why, old_files,
                                                                                snapshot):
    out = tmp_path / "out"
    report_like = report_text({"ok": True})
    writer.write_tree({**old_files, "r.json": report_like}, out)
    (tmp_path / "outside.json").write_text(report_like)
    if callable(make):
        make(out / target)
    before = snapshot(tmp_path)
    with pytest.raises(OutputError) as err:
        write_report(out / target, {"ok": True})
    assert re.search(f"{re.escape(str(out / target))}: ({why}).*so the report is not written there; name a new "
                     "file", str(err.value)), str(err.value)
    assert snapshot(tmp_path) == before
