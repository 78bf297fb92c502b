"""The checkout passes ruff with the configuration of pyproject.toml ([tool.ruff]: the house line length,
pyflakes, pycodestyle, isort, bugbear, pyupgrade), at the version the [test] extra pins: another version
checks other rules, so it fails here rather than passing or failing for its own reasons.  A missing ruff
fails too (a skip would read as a pass in CI).

And no Python file of the checkout, tests included, is over 400 lines, nor any function over 60 (issue 24),
but the data tables named below: a long module or function has several roles, and is split by them.  A
function's length runs from its ``def`` line to its last line, docstring included, and a nested function
counts on its own as well as inside its parent."""
import ast
import re
import shutil
import subprocess
import sys
import tomllib
from importlib import util

from hypothesis import given
from hypothesis import strategies as st

from tririse.core.paths import REPO

MODULE_MAX_LINES = 400
FUNCTION_MAX_LINES = 60
#: (module, function): why it may be longer than FUNCTION_MAX_LINES.  Only a table of data, one entry a line,
#: which reads best whole; a function of code over the limit is split by its roles instead.
DATA_TABLES = {
    ("derive/errata.py", "rows"): "the errata table, one row per equation of the paper that is checked",
}


def _pinned() -> str:
    """The version of ruff the [test] extra of pyproject.toml pins (``ruff==X.Y.Z``)."""
    extra = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["project"]["optional-dependencies"]
    return next(r.removeprefix("ruff==") for r in extra["test"] if r.startswith("ruff=="))


def _ruff() -> list[str]:
    """The command that runs ruff: the one installed beside this interpreter's packages (the [test]
    extra's), else the one on PATH."""
    if util.find_spec("ruff") is not None:
        return [sys.executable, "-m", "ruff"]
    found = shutil.which("ruff")
    assert found, "ruff is not installed: pip install -e '.[test]'"
    return [found]


def _check(*args: str) -> subprocess.CompletedProcess:
    """``ruff check`` from the checkout (which finds pyproject.toml there), writing no cache into it."""
    return subprocess.run([*_ruff(), "check", "--no-cache", "--output-format", "concise", *args], cwd=REPO,
                          capture_output=True, text=True)


def test_ruff_is_the_pinned_version():
    version = subprocess.run([*_ruff(), "--version"], capture_output=True, text=True, check=True).stdout
    assert re.fullmatch(r"ruff (\S+)\s*", version).group(1) == _pinned(), version


def test_the_code_passes_ruff():
    proc = _check(".")
    assert proc.returncode == 0, f"ruff check found (fix them; do not run `ruff format`):\n{proc.stdout}{proc.stderr}"


def test_the_configuration_flags_a_long_line_and_a_zip_without_strict_but_not_the_arm_length_l(tmp_path):
    """The rules the checkout is held to are the configured ones: 120 columns, bugbear's zip(strict=),
    and E741 off for the paper's arm length l."""
    bad = tmp_path / "bad.py"
    bad.write_text(f"l = 1\nx = list(zip([l], [2]))\ny = {'1' * 120}\n")
    proc = _check("--config", str(REPO / "pyproject.toml"), str(bad))
    found = set(re.findall(r":\d+:\d+: ([A-Z]+\d+) ", proc.stdout))
    assert proc.returncode == 1 and found == {"B905", "E501"}, proc.stdout + proc.stderr


def _python_files() -> list[str]:
    """Every .py file of the checkout git knows or would add (tracked, or new and not ignored), tests and
    conftest.py included, as paths relative to it; generated/ left out, being the generator's output."""
    out = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard", "--", "*.py"],
                         cwd=REPO, capture_output=True, text=True, check=True).stdout
    return sorted(p for p in set(out.split("\0")) if p and not p.startswith("generated/") and (REPO / p).is_file())


def _functions(tree: ast.AST, prefix: str = ""):
    """(qualified name, lines) of every function and method in ``tree``, nested ones included."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            yield prefix + node.name, node.end_lineno - node.lineno + 1
        named = isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef))
        yield from _functions(node, prefix + node.name + "." if named else prefix)


def oversized(module: str, source: str) -> list[str]:
    """'module: N lines' and 'module: function: N lines' for each limit ``source`` exceeds, the data
    tables excepted."""
    out = []
    n = len(source.splitlines())
    if n > MODULE_MAX_LINES:
        out.append(f"{module}: {n} lines (at most {MODULE_MAX_LINES})")
    for name, lines in _functions(ast.parse(source)):
        if lines > FUNCTION_MAX_LINES and (module, name) not in DATA_TABLES:
            out.append(f"{module}: {name}: {lines} lines (at most {FUNCTION_MAX_LINES})")
    return out


def test_no_module_is_over_400_lines_and_no_function_over_60_but_the_data_tables():
    found = [line for m in _python_files() for line in oversized(m, (REPO / m).read_text(encoding="utf-8"))]
    assert not found, "split these by role:\n" + "\n".join(found)


def test_each_data_table_exists_and_needs_its_exception():
    lengths = {(m, name): lines for m in _python_files()
               for name, lines in _functions(ast.parse((REPO / m).read_text(encoding="utf-8")))}
    stale = [f"{m}: {name}" for m, name in DATA_TABLES if lengths.get((m, name), 0) <= FUNCTION_MAX_LINES]
    assert not stale, "no longer over the limit (or gone): drop from DATA_TABLES:\n" + "\n".join(stale)


def test_the_size_walk_sees_every_folder_the_tests_and_the_conftests_but_not_generated():
    files = _python_files()
    folders = {f.split("/")[0] for f in files}
    assert {"cli", "core", "airframes", "derive", "codegen", "toolchain", "verify", "sim", "bench"} <= folders
    assert {"setup.py", "conftest.py", "codegen/conftest.py", "cli/test_lint.py"} <= set(files)
    assert not any(f.startswith("generated/") for f in files)


@given(body=st.integers(1, 2 * FUNCTION_MAX_LINES), depth=st.integers(0, 2), in_class=st.booleans(),
       padding=st.integers(0, 2 * MODULE_MAX_LINES))
def test_a_function_or_module_over_its_limit_is_named(body, depth, in_class, padding):
    """A function of ``body`` lines after its ``def``, nested ``depth`` deep (in a method if ``in_class``),
    in a module padded with ``padding`` lines: named exactly when it exceeds its limit."""
    lines, indent, names = [], "", []
    if in_class:
        lines.append("class Box:")
        indent, names = "    ", ["Box"]
    for level in range(depth + 1):
        lines.append(f"{indent}def f{level}():")
        indent += "    "
        names.append(f"f{level}")
    lines += [f"{indent}x = {i}" for i in range(body)]
    lines += ["y = 0"] * padding
    source = "\n".join(lines) + "\n"
    found = oversized("m.py", source)
    innermost = body + 1
    expect_function = innermost > FUNCTION_MAX_LINES
    assert any(f": {'.'.join(names)}: {innermost} lines" in line for line in found) == expect_function
    assert any(line.startswith("m.py: ") and line.count(":") == 1 for line in found) \
        == (len(lines) > MODULE_MAX_LINES)


def test_a_data_table_is_excepted_by_module_and_name_only():
    source = "def rows():\n" + "    x = 0\n" * (2 * FUNCTION_MAX_LINES)
    assert oversized("derive/errata.py", source) == []
    assert oversized("derive/other.py", source) == [f"derive/other.py: rows: {2 * FUNCTION_MAX_LINES + 1} lines "
                                                    f"(at most {FUNCTION_MAX_LINES})"]
    nested = "def table():\n    " + source.replace("\n", "\n    ").rstrip() + "\n"
    assert [line.split(": ")[1] for line in oversized("derive/errata.py", nested)] == ["table", "table.rows"]
