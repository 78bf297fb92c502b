"""Every repository path the text names exists: in README.md, docs/, .ci/, .pre-commit-hooks.yaml, the Makefile,
the scenarios' comments, and the comments and docstrings of the code (Python, C, templates).  A path is
a top-level folder of the checkout followed by folders and a file (sim/scenario.py, .ci/run) or a
folder ending in '/' (verify/checks/); one inside a longer path or URL (../params/x.toml, https://…/docs/x)
is not the repository's.  And every gain field of airframes.tricopter.tables is in the README's list of tri_gains."""
import ast
import io
import re
import subprocess
import tokenize

from tririse.airframes.tricopter.tables import GAIN_FIELDS
from tririse.core.paths import REPO

#: Paths that are not in the checkout on purpose: the outputs tririse writes when it runs, and the
#: downstream repository's parameter file that the pre-commit hook and the README's example of it name.
NOT_IN_CHECKOUT = ("results/", "params/vehicle.toml")


def _files() -> list[str]:
    out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=REPO,
                         capture_output=True, text=True, check=True).stdout.split()
    return [f for f in out if (REPO / f).is_file()]


def _python_text(source: str) -> str:
    """The comments and docstrings of a Python module."""
    parts = [tok.string for tok in tokenize.generate_tokens(io.StringIO(source).readline)
             if tok.type == tokenize.COMMENT]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)):
            parts.append(ast.get_docstring(node, clean=False) or "")
    return "\n".join(parts)


def _texts() -> dict[str, str]:
    """The prose of each file that is checked, by its path."""
    out = {}
    for name in _files():
        text = (REPO / name).read_text(encoding="utf-8", errors="replace")
        if name.endswith(".py"):
            out[name] = _python_text(text)
        elif re.search(r"\.(c|h|in\.c|in\.h)$", name):
            out[name] = "\n".join(re.findall(r"/\*.*?\*/|//[^\n]*", text, re.S))
        elif name.endswith(".toml") and not name.startswith("generated/"):
            out[name] = "\n".join(re.findall(r"#[^\n]*", text))
        elif (name in ("README.md", "Makefile", ".pre-commit-hooks.yaml") or name.startswith(".ci/")
              or re.fullmatch(r"docs/[^/]+\.md", name)):
            out[name] = text
    return out


def _path_pattern(files: list[str]) -> re.Pattern:
    tops = sorted({f.split("/")[0] for f in files if "/" in f} | {"results"})
    return re.compile(rf"(?<![\w./-])((?:{'|'.join(map(re.escape, tops))})/(?:[\w.-]+/)*(?:[\w-]+(?:\.[\w-]+)*)?)")


def test_every_path_the_text_names_exists():
    pattern = _path_pattern(_files())
    missing = sorted({(name, path) for name, text in _texts().items() for path in pattern.findall(text)
                      if not (REPO / path).exists() and not path.startswith(NOT_IN_CHECKOUT)})
    assert not missing, "\n".join(f"{name}: {path}" for name, path in missing)


def test_the_pattern_catches_a_stale_path_and_leaves_relative_ones_and_urls():
    pattern = _path_pattern(["verify/x.py", "docs/a.md", ".ci/run"])
    text = ("(verify/test_drift.py), see docs/downstream.md#ci and .ci/run; ../verify/x.py, "
            "https://example.org/docs/b.md, verify/checks/")
    assert pattern.findall(text) == ["verify/test_drift.py", "docs/downstream.md", ".ci/run", "verify/checks/"]


def test_the_readme_lists_every_gain_field_with_its_size():
    text = (REPO / "README.md").read_text(encoding="utf-8")
    comment = re.search(r"tri_gains gains;\s*/\*(.*?)\*/", text, re.S).group(1)
    listed = {m.group(1): int(m.group(2) or 1) for m in re.finditer(r"(\w+)(?:\[(\d+)\])?", comment)}
    assert listed == {f.name: f.size for f in GAIN_FIELDS}


def test_the_extending_guides_new_gain_touches_at_most_five_files_that_exist():
    """docs/extending.md's dry run of a gain (attitude_trim) is a patch of the sources made on the commit the guide
    names: five files at most, each still in the checkout (a later gain edits the same lines, so it need not apply)."""
    patch = REPO / "docs" / "extending" / "attitude_trim.patch"
    touched = re.findall(r"^\+\+\+ b/(\S+)$", patch.read_text(encoding="utf-8"), flags=re.MULTILINE)
    assert 0 < len(touched) <= 5 and "README.md" in touched, touched
    assert all((REPO / name).is_file() for name in touched), touched
