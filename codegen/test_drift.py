import os
import subprocess
import sys

from conftest import installed_layout
from tririse.codegen.drift import check
from tririse.codegen.writer import write_tree
from tririse.core import paths


def test_committed_generated_folder_is_up_to_date(paper_vehicle):
    drift = check(paths.REPO / "generated", paper_vehicle, use_cache=False)  # derived, not from the cache
    assert drift.clean, f"generated/ is stale; run `tririse generate`.\n{drift.diff[:4000]}"


def test_edited_file_is_reported_with_a_diff(generated, tmp_path, paper_vehicle):
    copy = tmp_path / "generated"
    write_tree({**generated.files, "retired.c": "an output of an older generation"}, copy)
    (copy / "tricopter.c").write_text((copy / "tricopter.c").read_text().replace("TRI_SIN(", "TRI_COS(", 1))
    (copy / "board.h").write_text("the user's own file, beside the generated ones")
    drift = check(copy, paper_vehicle)
    assert drift.stale == ("tricopter.c",) and drift.extra == ("retired.c",) and not drift.missing
    assert "-" in drift.diff and "TRI_COS(" in drift.diff


def test_check_fails_after_an_edit_to_the_derivation(tmp_path):
    pkg = installed_layout(tmp_path / "site")
    geometry = pkg / "airframes" / "tricopter" / "geometry.py"  # every propeller spun the other way
    text = geometry.read_text()
    assert text.count("spin=1)") == 2 and text.count("spin=-1,") == 1
    flipped = text.replace("spin=1)", "spin=+1)").replace("spin=-1,", "spin=1,").replace("spin=+1)", "spin=-1)")
    geometry.write_text(flipped)
    env = {**os.environ, "PYTHONPATH": str(tmp_path / "site"), "TRIRISE_CACHE": str(tmp_path / "cache")}
    cmd = [sys.executable, "-c", "import sys; from tririse.cli import main; sys.exit(main(sys.argv[1:]))",
           "check", "--params", str(paths.DEFAULT_PARAMS), "--generated", str(paths.REPO / "generated")]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, cwd=tmp_path)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "out of date" in proc.stdout and "tririse generate" in proc.stdout
    assert "+++ regenerated/tricopter.c" in proc.stdout
