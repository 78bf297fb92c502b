"""Closed loop with the generated C: the paper's experiment, RISE against PD, convergence of the plant's integration."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.sim import metrics
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import LAWS, condition_44_bound


@pytest.fixture(scope="module")
def harness(generated_dir):
    return Harness(generated_dir)


def test_paper_scenario_holds_the_papers_claims(harness, paper):
    m = metrics.compute(paper, harness.run(paper))
    assert metrics.passes_paper_claims(m) == [], m
    assert m["attitude_settle_time_s"] <= 5.0
    assert np.all(paper.h_eta > condition_44_bound(paper))  # Eq. (44) for the scenario's disturbance


def test_rise_beats_the_pd_baseline_under_the_same_disturbance(harness, paper):
    rise = metrics.compute(paper, harness.run(paper))
    pd = metrics.compute(paper.with_law(LAWS["pd"]), harness.run(paper.with_law(LAWS["pd"])))
    assert pd["attitude_error_max_deg_after_5s"] > 1.0  # the PD loop leaves the paper's band
    assert rise["attitude_error_rms_deg_after_5s"] * 10 < pd["attitude_error_rms_deg_after_5s"]  # 18x (the side force)


def test_plant_integration_has_converged_at_the_shipped_step(harness, paper):
    """Halving the RK4 step of scenarios/paper.toml changes none of its metrics by more than 1e-9."""
    coarse = metrics.compute(paper, harness.run(paper))
    fine = metrics.compute(paper, harness.run(replace(paper, plant_substeps=2 * paper.plant_substeps)))
    for key in ("attitude_error_max_deg_after_5s", "attitude_error_rms_deg_after_5s", "position_error_rms_m",
                "position_error_max_after_10s_m", "servo_delta_max_deg", "motor_thrust_min_N", "motor_thrust_max_N"):
        assert abs(coarse[key] - fine[key]) < 1e-9, key
