"""Closed loop: the generated C in the loop against the numpy loop, and the paper's experiment."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.paths import REPO
from tririse.verify import metrics
from tririse.verify import controller_reference as cr
from tririse.verify.closed_loop import AGREEMENT, Harness, run_python
from tririse.verify.scenario import condition_44_bound, load_scenario



@pytest.fixture(scope="module")
def harness(generated_dir):
    return Harness(generated_dir)


def test_c_and_numpy_closed_loops_agree_over_a_whole_run(harness):
    """The step scenario with its model mismatch, shortened to 3 s with the step at 1 s."""
    s = load_scenario(REPO / "scenarios" / "step.toml")
    s = replace(s, duration=3.0, plant_substeps=2, reference={**s.reference, "at_s": 1.0})
    c, py = harness.run(s), run_python(s)
    assert c.status == 0 and c.largest_difference(py) < AGREEMENT, c.largest_difference(py)
    assert np.max(np.abs(c.x[-1, 0:3] - c.x[0, 0:3])) > 0.2  # it did fly the step


def test_pd_closed_loops_agree_too(harness):
    s = load_scenario(REPO / "scenarios" / "hover.toml").with_law(cr.PD)
    s = replace(s, duration=1.5)
    c, py = harness.run(s), run_python(s)
    assert c.largest_difference(py) < AGREEMENT, c.largest_difference(py)


def test_a_wrong_sign_in_the_controller_breaks_the_agreement(mutated_generated):
    # z - z_d becomes z + z_d
    broken = mutated_generated("tri_controller_update", r"= r->xi_d\[2\];\n\s+a\d+ = a\d+(-)a\d+;", "+")
    s = replace(load_scenario(REPO / "scenarios" / "hover.toml"), duration=0.5)
    assert Harness(broken).run(s).largest_difference(run_python(s)) > 1e-3


def test_paper_scenario_holds_the_papers_claims(harness, paper):
    m = metrics.compute(paper, harness.run(paper))
    assert metrics.passes_paper_claims(m) == [], m
    assert m["attitude_settle_time_s"] <= 5.0
    assert np.all(paper.h > condition_44_bound(paper))  # Eq. (44) for the scenario's disturbance


def test_rise_beats_the_pd_baseline_under_the_same_disturbance(harness, paper):
    rise = metrics.compute(paper, harness.run(paper))
    pd = metrics.compute(paper.with_law(cr.PD), harness.run(paper.with_law(cr.PD)))
    assert pd["attitude_error_max_deg_after_5s"] > 1.0  # the PD loop leaves the paper's band
    assert rise["attitude_error_rms_deg_after_5s"] * 20 < pd["attitude_error_rms_deg_after_5s"]


def test_acceleration_estimate_without_side_force_biases_the_roll_error(paper):
    """docs/scenarios.md: dropping the previous side force from the acceleration estimate leaves
    e_phi near b3 / (m g) * k_d / alpha; with it the error settles to ~0 (numpy loop, 4 s hover)."""
    s = replace(load_scenario(REPO / "scenarios" / "hover.toml"), duration=4.0, sines=(), steps=(),
                plant_substeps=1)

    class NoSideForce(cr.Controller):
        def step(self, y, r, dt):
            out = super().step(y, r, dt)
            self.side_force = 0.0
            return out

    import tririse.verify.closed_loop as cl

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cl, "Controller", NoSideForce)
        biased = run_python(s)
    good = run_python(s)
    e_biased, e_good = np.degrees(biased.field("e")[-1, 0]), np.degrees(good.field("e")[-1, 0])
    m, g = s.plant.m, s.plant.g
    b3 = good.field("f")[-1, 2] * np.sin(good.field("delta")[-1, 0])
    expected = np.degrees(b3 / (m * g) * -s.K_xi[1, 4] / s.alpha[0])
    assert abs(e_good) < 0.05 and abs(abs(e_biased) - abs(expected)) < 0.25 * abs(expected), (e_biased, expected)


def test_plant_integration_has_converged_at_the_shipped_step(harness, paper):
    """Halving the RK4 step of scenarios/paper.toml changes none of its metrics by more than 1e-9."""
    coarse = metrics.compute(paper, harness.run(paper))
    fine = metrics.compute(paper, harness.run(replace(paper, plant_substeps=2 * paper.plant_substeps)))
    for key in ("attitude_error_max_deg_after_5s", "attitude_error_rms_deg_after_5s", "position_error_rms_m",
                "position_error_max_after_10s_m", "servo_delta_max_deg", "motor_thrust_min_N", "motor_thrust_max_N"):
        assert abs(coarse[key] - fine[key]) < 1e-9, key
