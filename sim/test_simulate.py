"""sim.simulate: the paper's scenario flown with each law, as docs/figures/paper commits it."""
from tririse.sim import simulate
from tririse.sim.closed_loop import Harness


def test_the_committed_paper_comparison_is_this_commits(generated_dir, paper, assert_committed):
    by_law, files = simulate.compare(paper, Harness(generated_dir), lambda msg: None)
    assert set(by_law) == set(simulate.LAWS) and "comparison.md" in files
    assert_committed("docs/figures/paper", files, "tririse compare scenarios/paper.toml")
