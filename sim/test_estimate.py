"""The outer loop flies on the observer's estimate (derive.observer): eta_d_dot is the time derivative of the eta_d
that is commanded, in the closed loop, for the default controller as for the paper's law; with the estimate's
rates left out of the chain rule it is not."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.paths import REPO
from tririse.sim.closed_loop import COMMAND, Harness
from tririse.sim.scenario import LAWS, load_scenario

#: The issue's bound: |central difference of eta_d - eta_d_dot| within 1 % of the peak of eta_d_dot.
BOUND = 0.01


@pytest.fixture(scope="module")
def harness(generated_dir):
    return Harness(generated_dir)


def rate_mismatch(run, dt: float) -> np.ndarray:
    """max_k |(eta_d[k+1] - eta_d[k-1]) / (2 dt) - eta_d_dot[k]| / max |eta_d_dot| for roll and pitch, over every
    step k >= 2 of the run: the difference at k = 1 spans the first step, whose acceleration model has no side
    force yet (none was commanded), so the velocity estimate of the second jumps by dt b3 / m (8.6 % there)."""
    eta_d, rates = run.command[:, COMMAND["eta_d"]], run.command[:, COMMAND["eta_d_dot"]]
    central = (eta_d[3:] - eta_d[1:-2]) / (2 * dt)
    return np.abs(central - rates[2:-1])[:, :2].max(axis=0) / np.abs(rates[:, :2]).max(axis=0)


@pytest.mark.parametrize("law", ["rise", "paper"])
def test_eta_d_dot_is_the_derivative_of_the_commanded_attitude(harness, law):
    """The paper circle from its tilted start, 3 s at 1 kHz (scenarios/paper.toml): within 1 % of the peak rate."""
    s = load_scenario(REPO / "scenarios" / "paper.toml").with_law(LAWS[law])
    s = replace(s, duration=3.0)
    run = harness.run(s)
    assert run.completed and not run.statuses.any()
    assert np.all(rate_mismatch(run, s.dt) <= BOUND), rate_mismatch(run, s.dt)


def test_a_filter_before_the_observer_keeps_the_rates_exact_but_one_with_it_off_does_not(harness):
    """filter_hz on xi, xi_dot feeds the observer's innovations, whose rates no eta_d_dot needs: still exact.  With
    the observer off the outer loop flies on the filtered measurement, and the filter's dynamics are in no chain
    rule: the mismatch is tens of percent (so the check above can fail)."""
    s = replace(load_scenario(REPO / "scenarios" / "paper.toml"), duration=3.0)
    filtered = {**s.extensions, "filter_hz": np.array([2.0, 2.0, 30.0, 15.0])}
    on = replace(s, extensions=filtered)
    off = replace(s, extensions={**filtered, "observer": np.array([0.0])})
    assert np.all(rate_mismatch(harness.run(on), s.dt) <= BOUND)
    assert np.any(rate_mismatch(harness.run(off), s.dt) > 10 * BOUND)
