"""The tail's side force inverted in Eq. (24) (gain tail_side_force): hover under the paper's torque gusts holds its
position, which the printed (24) does not; the switch is one gain, and the numpy loop flies the same."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.paths import REPO
from tririse.sim import metrics
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import load_scenario
from tririse.verify.checks.closed_loop_check import run_python


@pytest.fixture(scope="module")
def harness(generated_dir):
    return Harness(generated_dir)


def _hover(side: float):
    s = load_scenario(REPO / "scenarios" / "hover.toml")
    return replace(s, duration=12.0, extensions={**s.extensions, "tail_side_force": np.array([side])})


def test_inverting_the_side_force_removes_the_hover_offset(harness):
    """hover.toml (the paper's gusts): 3 mm after 10 s with the side force inverted, 9.9 cm without (b3 / (m k_p));
    the thrust axis still tilts within tilt_max and every step flies."""
    on, off = (metrics.compute(s, harness.run(s)) for s in (_hover(1.0), _hover(0.0)))
    assert on["completed"] and on["failed_steps"] == {} and off["failed_steps"] == {}
    assert on["position_error_max_after_10s_m"] <= 0.01 < 0.09 <= off["position_error_max_after_10s_m"]
    assert on["tilt_max_deg"] <= on["tilt_limit_deg"]


def test_the_numpy_loop_flies_the_inverted_side_force_as_the_c_does(harness):
    s = replace(_hover(1.0), duration=2.0)
    run = harness.run(s)
    py = run_python(s)
    assert np.array_equal(py.statuses, run.statuses) and run.largest_difference(py) < 1e-9
