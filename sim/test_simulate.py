"""sim.simulate: the paper's scenario flown with each law, as docs/figures/paper commits it."""
from tririse.sim import simulate
from tririse.sim.closed_loop import Harness


def test_the_committed_paper_comparison_is_this_commits(generated_dir, paper, assert_committed):
    by_law, files = simulate.compare(paper, Harness(generated_dir), lambda msg: None)
    assert set(by_law) == set(simulate.LAWS) and "comparison.md" in files
    assert_committed("docs/figures/paper", files, "tririse compare scenarios/paper.toml")


def test_the_readmes_paper_tables_are_the_committed_comparisons():
    """The README's law table is comparison.md's (its RISE row labelled "RISE (default)", without "max any"), and
    its metric table gives the committed metrics.json's figures, the paper's law in brackets."""
    import json
    import re

    from tririse.core.paths import REPO

    paper = REPO / "docs" / "figures" / "paper"
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    for line in (paper / "comparison.md").read_text(encoding="utf-8").splitlines():
        if m := re.match(r"\| (RISE|PD|PAPER) \|(.*)\|[^|]*\|$", line):
            law = "RISE (default)" if m.group(1) == "RISE" else m.group(1)
            assert f"| {law} |{m.group(2)}|\n" in readme, line
    rise, law = (json.loads((paper / name / "metrics.json").read_text()) for name in ("rise", "paper"))
    rows = [f"| attitude error (the plant's), max after 5 s | {rise['true_attitude_error_max_deg_after_5s']:.3f}° "
            f"({law['true_attitude_error_max_deg_after_5s']:.3f}°) |",
            f"| rotor thrusts | {rise['motor_thrust_min_N']:.3f} – {rise['motor_thrust_max_N']:.3f} N "
            f"({law['motor_thrust_min_N']:.3f} – {law['motor_thrust_max_N']:.3f} N), all positive |",
            f"| position error, RMS / max after 10 s | {rise['position_error_rms_m']:.3f} m / "
            f"{rise['position_error_max_after_10s_m']:.3f} m ({law['position_error_rms_m']:.3f} m / "
            f"{law['position_error_max_after_10s_m']:.3f} m) |"]
    for row in rows:
        assert row in readme, row
