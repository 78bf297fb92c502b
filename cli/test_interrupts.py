"""Ctrl-C and SIGTERM end a command with one line and exit 130 or 143, at once and with no output folder
left half written, even when a library swallowed the KeyboardInterrupt."""
import subprocess
import sys

from tririse.cli import main
from tririse.core.inputs import InputError
from tririse.core.paths import PAPER_SCENARIO


def test_ctrl_c_says_one_line_and_exits_130(tmp_path, capsys, monkeypatch):
    from tririse.sim import scenario

    def interrupted(path):
        raise KeyboardInterrupt

    monkeypatch.setattr(scenario, "load_scenario", interrupted)
    assert main(["simulate", str(PAPER_SCENARIO), "--out", str(tmp_path / "o"), "--law", "pd"]) == 130
    assert capsys.readouterr().err == "tririse: interrupted\n"
    assert not (tmp_path / "o").exists()


def test_ctrl_c_of_a_running_command_exits_130_at_once(tmp_path, generated_dir):
    """SIGINT to a real process while it compiles and flies: one line, exit 130, no output folder."""
    import signal
    import time

    proc = subprocess.Popen([sys.executable, "-m", "tririse", "simulate", str(PAPER_SCENARIO), "--out",
                             str(tmp_path / "o"), "--generated", str(generated_dir)],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True, cwd=tmp_path)
    time.sleep(1.5)
    proc.send_signal(signal.SIGINT)
    err = proc.communicate(timeout=20)[1]
    assert proc.returncode == 130 and err.strip().splitlines()[-1] == "tririse: interrupted", err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


def test_sigterm_of_a_running_command_exits_143_and_leaves_no_half_written_folder(tmp_path, generated_dir):
    """SIGTERM (what a CI runner or systemd sends) ends like Ctrl-C: one line, exit 143, no output folder;
    without a handler Python dies at once with the staging folder of an unfinished write left behind."""
    import signal
    import time

    proc = subprocess.Popen([sys.executable, "-m", "tririse", "simulate", str(PAPER_SCENARIO), "--out",
                             str(tmp_path / "o"), "--generated", str(generated_dir)], stderr=subprocess.PIPE,
                            stdout=subprocess.DEVNULL, text=True, cwd=tmp_path)
    time.sleep(1.5)
    proc.send_signal(signal.SIGTERM)
    err = proc.communicate(timeout=20)[1]
    assert proc.returncode == 143 and err.strip().splitlines()[-1] == "tririse: terminated", err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


def test_ctrl_c_swallowed_by_a_library_still_exits_130(tmp_path, capsys, monkeypatch):
    """casadi polls SIGINT inside its own calls and may clear the KeyboardInterrupt: the signal, once
    received, still decides the exit code."""
    import signal

    from tririse.codegen import cache

    def swallowed(*args, **kwargs):
        try:
            signal.raise_signal(signal.SIGINT)
        except KeyboardInterrupt:
            pass
        raise InputError("stop here")  # the command then ends on its own terms

    monkeypatch.setattr(cache, "generation", swallowed)
    assert main(["generate", "--out", str(tmp_path / "o")]) == 130
    assert capsys.readouterr().err.strip().splitlines()[-1] == "tririse: interrupted"
