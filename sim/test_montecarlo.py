"""tririse montecarlo: perturbations within the stated ranges, reproducible from (seed, index),
the campaign on a local Dask cluster, and its outputs."""
import json
from dataclasses import replace

import numpy as np
import pytest

from tririse import cli
from tririse.core.paths import REPO
from tririse.sim import montecarlo
from tririse.sim.scenario import load_scenario

STEP = REPO / "scenarios" / "step.toml"


@pytest.fixture(scope="module")
def short():
    return replace(load_scenario(STEP), duration=6.0)


def test_perturbations_stay_within_the_spread_and_leave_the_controller_alone(paper):
    for i in range(200):
        s = montecarlo.perturbed(paper, 3, i)
        ratios = np.array([s.plant.m / paper.plant.m, *np.divide(s.plant.J, paper.plant.J), s.plant.l / paper.plant.l,
                           s.plant.l3 / paper.plant.l3, s.plant.k / paper.plant.k])
        assert np.all((ratios >= 0.8) & (ratios <= 1.2))
        assert s.controller == paper.controller and s.plant.f_max == paper.plant.f_max
        assert all(0 <= d.amplitude <= 2 * b.amplitude for d, b in zip(s.sines, paper.sines))
        assert np.all(np.abs(s.x0[0:3] - paper.x0[0:3]) <= 0.5)


def test_a_run_is_reproducible_from_its_seed_and_index(paper):
    a, b, c = montecarlo.perturbed(paper, 7, 12), montecarlo.perturbed(paper, 7, 12), montecarlo.perturbed(paper, 7, 13)
    assert a.plant == b.plant and np.array_equal(a.x0, b.x0) and a.sines == b.sines
    assert a.plant != c.plant


def test_a_campaign_on_a_local_cluster_is_reproducible(generated_dir, short):
    first = montecarlo.campaign(generated_dir, short, 6, seed=5, workers=2)
    again = montecarlo.campaign(generated_dir, short, 6, seed=5, workers=1)
    assert [r["index"] for r in first] == list(range(6))
    assert first == again  # the same numbers, whichever worker ran which run
    for r in first:  # and each equals the run made on its own
        one = montecarlo.run_one({n: (generated_dir / n).read_text() for n in montecarlo.SOURCES}, short, 5,
                                 r["index"], montecarlo.Perturbation())
        assert one == r


def test_the_command_writes_the_summary_and_the_histogram(generated_dir, tmp_path, capsys):
    scenario = tmp_path / "short.toml"
    scenario.write_text(STEP.read_text().replace("duration_s = 12.0", "duration_s = 6.0")
                        .replace('"../params/', f'"{REPO}/params/'))
    out = tmp_path / "mc"
    assert cli.main(["montecarlo", str(scenario), "-n", "4", "--workers", "2", "--out", str(out),
                     "--generated", str(generated_dir)]) == 0
    summary = json.loads((out / "montecarlo.json").read_text())
    assert summary["runs"] == 4 and 0 <= summary["fraction_meeting_bound"] <= 1 and len(summary["results"]) == 4
    assert (out / "histogram.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "worst runs" in capsys.readouterr().out
