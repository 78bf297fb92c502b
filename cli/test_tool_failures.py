"""A missing tool or extra, C that does not compile, a failing check tool and a bug are each said as what
they are: exit 2 naming what is missing or the compiler's words, exit 1 for a failed check with the tool's
words, and an internal error with its traceback, exit 1, for a bug."""
import subprocess
import sys

import pytest

from tririse.cli import main
from tririse.core.paths import PAPER_SCENARIO


def test_a_missing_tool_exits_2_naming_it_and_its_package(tmp_path, capsys, monkeypatch, generated_dir):
    import shutil as sh

    real = sh.which
    monkeypatch.setattr(sh, "which", lambda name, *a, **k: None if name == "gcc" else real(name, *a, **k))
    assert main(["verify", "--generated", str(generated_dir), "-n", "1"]) == 2
    err = capsys.readouterr().err
    assert "'gcc' is not installed" in err and "apt-get install gcc" in err and "Traceback" not in err


@pytest.mark.parametrize("module", ["symforce", "dask"])
def test_bench_without_its_extra_names_what_is_missing(tmp_path, capsys, monkeypatch, module):
    """tririse bench needs the bench extra (SymForce, and Dask for the Monte Carlo timing): without one it
    stops before measuring anything, naming it, instead of failing minutes later with a traceback."""
    import importlib.util

    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == module else find_spec(name, *a))
    assert main(["bench", "--out", str(tmp_path / "b")]) == 2
    err = capsys.readouterr().err
    assert module in err and "tririse[bench]" in err and "Traceback" not in err
    assert not (tmp_path / "b").exists()


@pytest.mark.parametrize("how", ["truncated C", "a file size limit"])
def test_c_that_does_not_compile_exits_2_with_the_compilers_words(tmp_path, generated_dir, how):
    """A --generated folder whose C was cut short, or a compiler that cannot write its output (ulimit -f,
    a full TMPDIR), is said with the compiler's output and exit 2, not as a bug."""
    import resource
    import shutil

    gen = tmp_path / "gen"
    shutil.copytree(generated_dir, gen)
    prefix = []
    if how == "truncated C":
        src = gen / "tricopter.c"
        src.write_text(src.read_text()[:5000])
    else:
        def limit():
            resource.setrlimit(resource.RLIMIT_FSIZE, (20_000, 20_000))
        prefix = [limit]
    proc = subprocess.run([sys.executable, "-m", "tririse", "simulate", str(PAPER_SCENARIO),
                           "--out", str(tmp_path / "o"), "--generated", str(gen)],
                          capture_output=True, text=True, cwd=tmp_path, timeout=120,
                          preexec_fn=prefix[0] if prefix else None)
    assert proc.returncode == 2, proc.stderr
    assert "failed:" in proc.stderr and "does not compile as it stands" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()


def test_a_check_whose_tool_fails_exits_1_with_the_tools_words(tmp_path, generated_dir):
    """The embedded check's cross build refusing the C (a double literal in the float build, caught by
    -Wdouble-promotion) is a failed check: exit 1 with the compiler's output, not a bug's traceback."""
    import shutil

    gen = tmp_path / "gen"
    shutil.copytree(generated_dir, gen)
    header = gen / "tricopter.h"
    header.write_text(header.read_text().replace("#define TRI_C(x) x##f", "#define TRI_C(x) x", 1))
    proc = subprocess.run([sys.executable, "-m", "tririse", "embedded", "--generated", str(gen), "--json",
                           str(tmp_path / "r.json")], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert proc.returncode == 1, proc.stderr
    assert "arm-none-eabi-gcc" in proc.stderr and "failed:" in proc.stderr and "double-promotion" in proc.stderr
    assert "Traceback" not in proc.stderr and "internal error" not in proc.stderr
    assert '"ok": false' in (tmp_path / "r.json").read_text()


def test_a_bug_is_reported_as_an_internal_error_with_exit_1(tmp_path, capsys, monkeypatch):
    """The last-resort handler does not pass a bug off as bad input: exit 1, said as a bug, traceback kept."""
    from tririse.sim import scenario

    monkeypatch.setattr(scenario, "load_scenario", lambda path: {}["no such key"])
    assert main(["simulate", str(PAPER_SCENARIO), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("tririse: internal error (a bug in tririse, not in the input): KeyError")
    assert "Traceback" in err
