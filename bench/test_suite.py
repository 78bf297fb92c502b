"""The scenario suite: it runs, judges against each case's bounds, and renders its table and figure."""

from tririse.bench import suite
from tririse.sim.closed_loop import Harness


def test_every_suite_case_is_a_shipped_scenario():
    from tririse.core import paths

    assert all((paths.SCENARIOS / case.file).is_file() for case in suite.SUITE)
    shipped = {p.name for p in (paths.SCENARIOS / "suite").glob("*.toml")}
    assert shipped == {case.file.split("/")[-1] for case in suite.SUITE if case.file.startswith("suite/")}


def test_a_bound_exceeded_is_a_miss_and_a_bound_kept_is_not():
    m = {"completed": True, "failed_steps": {}, "all_finite": True, "tilt_limit_deg": 40.0, "tilt_max_deg": 12.0,
         "servo_delta_max_deg": 5.0, "servo_angle_max_deg": 5.0, "servo_limit_deg": 30.0,
         "motor_thrust_limits_N": [0.0, 4.0], "motor_thrust_min_N": 0.5, "motor_thrust_max_N": 3.0,
         "true_attitude_error_max_deg_after_5s": 0.9, "true_attitude_error_max_deg": 3.5,
         "position_error_max_after_10s_m": 0.1, "motor_command_rate_rms_N_s": 2.0, "servo_command_rate_rms_deg_s": 40}
    assert suite.judge(suite.Case("x.toml", late_deg=1.0, position_m=0.25), m) == []
    assert suite.judge(suite.Case("x.toml", peak_deg=3.0), m) == ["attitude peak 3.5 > 3"]
    assert suite.judge(suite.Case("x.toml"), {**m, "tilt_max_deg": 41.0}) == ["tilt 41.00 deg > tilt_max 40 deg"]


def test_the_suite_runs_and_renders(generated_dir, monkeypatch):
    monkeypatch.setattr(suite, "SUITE", (suite.Case("suite/hover.toml", late_deg=1.0),
                                         suite.Case("suite/gust_2N.toml", peak_deg=0.25)))
    said = []
    result = suite.run(Harness(generated_dir), said.append)
    assert [row["case"] for row in result["cases"]] == ["hover", "gust_2N"]
    assert result["cases"][0]["misses"] == [] and result["cases"][1]["misses"][0].startswith("attitude peak")
    files = suite.outputs(result)
    assert files["suite.png"].startswith(b"\x89PNG") and "| hover | " in files["suite.md"]
    assert "**missed**: attitude peak" in files["suite.md"] and len(said) == 2


def test_the_committed_suite_and_the_readmes_tables_are_a_fresh_runs(generated_dir, assert_committed):
    """docs/figures/suite holds what `tririse suite` gives on this commit, and the README's two suite tables are
    its suite.md's."""
    from tririse.core.paths import REPO

    fresh = suite.outputs(suite.run(Harness(generated_dir), lambda msg: None))
    assert_committed("docs/figures/suite", fresh, "tririse suite")
    readme = (REPO / "README.md").read_text(encoding="utf-8").splitlines()
    rows = [line for line in fresh["suite.md"].splitlines() if line.startswith("| ") and "---" not in line]
    assert [line for line in rows if line not in readme] == [], "copy suite.md's tables into the README"
