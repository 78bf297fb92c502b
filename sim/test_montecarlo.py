"""tririse montecarlo: perturbations within the stated ranges, reproducible from (seed, index),
the campaign on a local Dask cluster, and its outputs."""
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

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
        assert all(0 <= d.amplitude <= 2 * b.amplitude for d, b in zip(s.sines, paper.sines, strict=True))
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
                        .replace('"../airframes/', f'"{REPO}/airframes/'))
    out = tmp_path / "mc"
    assert cli.main(["montecarlo", str(scenario), "-n", "4", "--workers", "2", "--out", str(out),
                     "--generated", str(generated_dir)]) == 0
    summary = json.loads((out / "montecarlo.json").read_text())
    assert summary["runs"] == 4 and 0 <= summary["fraction_meeting_bound"] <= 1 and len(summary["results"]) == 4
    assert (out / "histogram.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "worst runs" in capsys.readouterr().out


def test_a_runs_record_is_what_metrics_json_would_say(generated_dir, paper):
    """The C loop's running summary (true attitude error after 5 s, RMS position error), which a
    campaign's records come from, against sim.metrics computed from the logs of the same run."""
    import math

    from tririse.sim import metrics
    from tririse.sim.closed_loop import Harness

    s = replace(montecarlo.perturbed(paper, 2, 9), duration=20.0)
    run = Harness(generated_dir).run(s, summary_from=metrics.ATTITUDE_FROM_S)
    m = metrics.compute(s, run)
    assert math.degrees(run.summary.attitude) == pytest.approx(m["true_attitude_error_max_deg_after_5s"], rel=1e-12)
    assert math.sqrt(run.summary.position / run.t.size) == pytest.approx(m["position_error_rms_m"], rel=1e-12)
    assert run.summary.finite == 1.0


def test_a_campaign_is_cut_into_batches_that_cover_every_run_once():
    for n, workers in ((1, 2), (7, 2), (1000, 2), (1000, 16), (5, 1)):
        parts = montecarlo.batches(n, workers)
        assert [i for b in parts for i in b] == list(range(n))
        assert len(parts) <= workers * montecarlo.TASKS_PER_WORKER


def test_a_campaign_runs_on_a_dask_cluster_of_separate_processes(generated_dir, tmp_path):
    """A real `dask scheduler` and two `dask worker` processes on localhost, and `tririse montecarlo
    --scheduler` against them: as on a cluster of machines (README), and the same numbers as a local run."""
    import shutil
    import subprocess
    import sys
    import time

    dask = shutil.which("dask", path=str(Path(sys.executable).parent)) or shutil.which("dask")
    assert dask, "the dask command of the montecarlo extra is missing"
    address_file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(address_file)], stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
    workers = []
    try:
        for _ in range(100):
            if address_file.exists() and address_file.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(address_file.read_text())["address"]
        workers = [subprocess.Popen([dask, "worker", address, "--nthreads", "1", "--no-dashboard"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for _ in range(2)]
        scenario = tmp_path / "short.toml"
        scenario.write_text(STEP.read_text().replace("duration_s = 12.0", "duration_s = 6.0")
                            .replace('"../airframes/', f'"{REPO}/airframes/'))
        out = tmp_path / "mc"
        from dask.distributed import Client

        with Client(address, timeout=30) as c:
            c.wait_for_workers(2, timeout=60)
        assert cli.main(["montecarlo", str(scenario), "-n", "6", "--seed", "5", "--scheduler", address,
                         "--out", str(out), "--generated", str(generated_dir)]) == 0
        remote = json.loads((out / "montecarlo.json").read_text())["results"]
        local = montecarlo.campaign(generated_dir, load_scenario(scenario), 6, seed=5, workers=1)
        assert remote == json.loads(json.dumps(local))
    finally:
        for p in [*workers, scheduler]:
            p.terminate()
        for p in [*workers, scheduler]:
            p.wait(timeout=30)


@given(st.integers(1, 5000), st.floats(0.5, 0.999))
def test_with_no_failure_the_bound_is_the_closed_form_and_the_runs_needed_are_the_least(runs, confidence):
    assert montecarlo.success_lower_bound(runs, 0, confidence) == pytest.approx((1 - confidence) ** (1 / runs))
    n = montecarlo.runs_needed(0.999, confidence)
    assert 0.999**n <= 1 - confidence < 0.999 ** (n - 1)


@given(st.integers(2, 600), st.data())
def test_the_bound_leaves_exactly_the_confidence_and_falls_with_each_failure(runs, data):
    failures = data.draw(st.integers(1, runs - 1))
    p = montecarlo.success_lower_bound(runs, failures)
    # P(at most `failures` failures | p) is 1 - confidence: summed directly, in another way than the bound's
    tail = math.fsum(math.comb(runs, f) * p ** (runs - f) * (1 - p) ** f for f in range(failures + 1))
    assert tail == pytest.approx(1 - montecarlo.CONFIDENCE, rel=1e-6)
    assert 0 < p < montecarlo.success_lower_bound(runs, failures - 1) < 1


def test_the_campaign_states_its_requirement_and_the_probability_it_holds_with():
    results = [{"meets_bound": i != 7} for i in range(1000)]
    c = montecarlo.certificate(results)
    assert (c["runs"], c["failures"]) == (1000, 1) and c["probability_at_least"] == pytest.approx(0.99526, abs=1e-5)
    assert "999 of 1000 runs" in c["statement"] and ">= 0.9952 at 95% confidence" in c["statement"]
    assert "2,995 runs without a failure show >= 0.999" in c["statement"]
    assert montecarlo.certificate([{"meets_bound": True}] * 2995)["probability_at_least"] >= 0.999


def test_the_readme_states_the_committed_campaigns_certificate():
    """docs/figures/montecarlo/summary.json's certificate is what its counts give, and the README states it (the
    runs themselves, montecarlo.json, are not committed)."""
    c = json.loads((REPO / "docs" / "figures" / "montecarlo" / "summary.json").read_text())["certificate"]
    assert c == montecarlo.certificate([{"meets_bound": i >= c["failures"]} for i in range(c["runs"])])
    text = (REPO / "README.md").read_text(encoding="utf-8")
    kept = c["runs"] - c["failures"]
    assert f"held in {kept:,} of {c['runs']:,} runs, so a run meets it with probability ≥ " \
           f"{math.floor(c['probability_at_least'] * 1e4) / 1e4:.4f} at 95 % confidence" in text
