"""The README's folder table matches the tree: every top-level folder of the checkout is in it, and every
folder it names exists."""
import re
import subprocess

from tririse.core.paths import REPO


def test_the_readme_folder_table_matches_the_tree():
    text = (REPO / "README.md").read_text()
    table = text[text.index("| folder | package | role |"):]
    table = table[:table.index("\n\n")]
    named = {f.rstrip("/") for row in table.splitlines()[2:] for f in re.findall(r"`([\w/.-]+/)`", row.split("|")[1])}
    tracked = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    top = {path.split("/")[0] for path in tracked if "/" in path and not path.startswith(".")}
    assert top <= {n.split("/")[0] for n in named}, sorted(top - {n.split("/")[0] for n in named})
    assert all((REPO / n).is_dir() for n in named), sorted(n for n in named if not (REPO / n).is_dir())
