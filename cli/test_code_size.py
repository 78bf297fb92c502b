"""No module of the package is over 400 lines and no function over 60 (issue 24), except the data tables named
below: a long module or function has several roles, and is split by them.  The modules are every non-test .py
file of the folders pyproject.toml maps to the package; a function's length runs from its ``def`` line to its
last line, docstring included, and a nested function counts on its own as well as inside its parent."""
import ast
import tomllib

from hypothesis import given
from hypothesis import strategies as st

from tririse.core.paths import REPO

MODULE_MAX_LINES = 400
FUNCTION_MAX_LINES = 60
#: (module, function): why it may be longer.  A table of data, one entry a line, reads best whole.
DATA_TABLES = {
    ("derive/errata.py", "rows"): "the errata table, one row per equation of the paper that is checked",
}


def _modules() -> list[str]:
    """The non-test modules of the package, as paths relative to the checkout."""
    setup = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]
    folders = sorted(set(setup["package-dir"].values()))
    return sorted(p.relative_to(REPO).as_posix() for folder in folders for p in (REPO / folder).rglob("*.py")
                  if not p.name.startswith("test_"))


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


def test_no_module_or_function_of_the_package_is_over_its_limit():
    found = [line for m in _modules() for line in oversized(m, (REPO / m).read_text(encoding="utf-8"))]
    assert not found, "split these by role:\n" + "\n".join(found)


def test_each_data_table_exists_and_needs_its_exception():
    lengths = {(m, name): lines for m in _modules()
               for name, lines in _functions(ast.parse((REPO / m).read_text(encoding="utf-8")))}
    stale = [f"{m}: {name}" for m, name in DATA_TABLES if lengths.get((m, name), 0) <= FUNCTION_MAX_LINES]
    assert not stale, "no longer over the limit (or gone): drop from DATA_TABLES:\n" + "\n".join(stale)


def test_the_walk_sees_the_package_folders():
    folders = {m.split("/")[0] for m in _modules()}
    assert {"cli", "core", "derive", "codegen", "toolchain", "verify", "sim", "bench"} <= folders
    assert not any(m.rsplit("/", 1)[-1].startswith("test_") for m in _modules())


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
