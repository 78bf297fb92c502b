"""The outer loop flies on the observer's estimate (derive.observer): eta_d_dot is the time derivative of the eta_d
that is commanded, in the closed loop, for the default controller as for the paper's law; with the estimate's
rates left out of the chain rule it is not."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.paths import REPO
from tririse.sim.closed_loop import COMMAND, Harness
from tririse.sim.effects import Noise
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


class _Glitch(Noise):
    """No noise but one wild sample: ``value`` added to state channel ``channel`` at step ``at``."""

    def __init__(self, channel: int, value: float, at: int):
        super().__init__()
        object.__setattr__(self, "glitch", (channel, value, at))

    def samples(self, n: int, dt: float) -> np.ndarray:
        out = np.zeros((n, len(self.sigma)))
        channel, value, at = self.glitch
        out[at, channel] = value
        return out


@pytest.mark.parametrize("channel, value", [(0, 1e5), (0, 1e30), (4, 1e15), (3, -1e30)])
def test_one_wild_sample_of_position_or_velocity_moves_the_vehicle_little(harness, channel, value):
    """One motion-capture glitch (xi or xi_dot off by up to 1e30) at t = 1 s while hovering: every step flies, and the
    vehicle stays within 2 cm of the setpoint, because the observer clamps its innovations (innovation_limit);
    unclamped, one sample of 1e15 m/s threw it hundreds of metres away."""
    s = replace(load_scenario(REPO / "scenarios" / "suite" / "hover.toml"), duration=6.0)
    s = replace(s, noise=_Glitch(channel, value, 1000))
    run = harness.run(s)
    assert run.completed and not run.statuses.any()
    error = np.linalg.norm(run.x[:-1, 0:3] - run.reference[:, 0:3], axis=1)
    assert error[1000:].max() < 0.02, error[1000:].max()


def test_the_mismatch_that_remains_is_the_forward_euler_step_and_halves_with_dt(harness):
    """At a fast observer (50 rad/s) the central difference of eta_d and eta_d_dot differ by O(dt) (the estimate
    advances by forward Euler, its rate is that of the step's start): 2 kHz halves the 1 kHz mismatch."""
    s = replace(load_scenario(REPO / "scenarios" / "paper.toml"), duration=3.0)
    fast = {**s.extensions, "observer": np.array([50.0])}
    at = {rate: replace(s, extensions=fast, controller_rate=rate) for rate in (1000.0, 2000.0)}
    mismatch = {rate: rate_mismatch(harness.run(v), v.dt).max() for rate, v in at.items()}
    assert 0.4 < mismatch[2000.0] / mismatch[1000.0] < 0.6, mismatch
