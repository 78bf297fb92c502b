"""The --json report is written on every exit, with the error; it is only ever a regular file (never a
device, a FIFO or a symlink replaced), and one that cannot be written is one more message."""
import os

import pytest

from tririse.cli import main


@pytest.mark.parametrize("kind", ["fifo", "symlink"])
def test_a_json_report_never_replaces_a_device_a_fifo_or_a_symlink(tmp_path, capsys, kind):
    """--json /dev/full once replaced the device by a file: a report is written only as a regular file."""
    target = tmp_path / "report.json"
    if kind == "fifo":
        os.mkfifo(target)
    else:
        (tmp_path / "mine.json").write_text("mine")
        target.symlink_to(tmp_path / "mine.json")
    assert main(["check", "--generated", str(tmp_path / "nowhere"), "--json", str(target)]) == 2
    err = capsys.readouterr().err
    assert "report.json: is a " in err and "not a regular file" in err, err
    assert (target.is_fifo() if kind == "fifo"
            else target.is_symlink() and (tmp_path / "mine.json").read_text() == "mine")


@pytest.mark.parametrize("argv, error", [
    (["check", "--generated", "{d}/nowhere"], "no such folder"),
    (["check", "--params", "{d}/nowhere.toml"], "nowhere.toml: no such file"),
    (["verify", "--generated", "{d}"], "no generated C"),
    (["embedded", "--generated", "{d}"], "no generated C"),
])
def test_the_json_report_is_written_on_exit_2_with_the_error(tmp_path, capsys, argv, error):
    import json

    report = tmp_path / "report.json"
    assert main([a.format(d=tmp_path) for a in argv] + ["--json", str(report)]) == 2
    data = json.loads(report.read_text())
    assert data["command"] == argv[0] and data["ok"] is False and error in data["error"]
    assert error in capsys.readouterr().err


def test_an_unwritable_json_report_is_one_message(tmp_path, capsys):
    assert main(["check", "--generated", str(tmp_path / "nowhere"), "--json", str(tmp_path / "no" / "r.json")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "no such folder" in err[0] and "r.json" in err[1] and "Traceback" not in "".join(err)
