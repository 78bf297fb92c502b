"""The linearised attitude loop's margins: right where they can be computed by hand, and moving the
way motor lag, delay and the motor lead move them."""
import math
from dataclasses import replace

import numpy as np
import pytest

from tririse.airframes.tricopter.tables import LAW
from tririse.core.paths import REPO
from tririse.sim.effects import Effects
from tririse.sim.margins import open_loop, phase_margin
from tririse.sim.scenario import load_scenario


@pytest.fixture(scope="module")
def paper_law():
    return load_scenario(REPO / "scenarios" / "paper.toml").with_law(LAW["LAW_PAPER"])


def test_the_ideal_loop_margin_is_the_closed_form_one(paper_law):
    """Without lag, filters, lead and delay, L(s) = (k + 1)(s^2 + (a + b) s + a b) / s^3 (and half a
    sample of hold): its crossover is the root of |L(j w)| = 1, found here by numpy, and the margin
    180 deg + arg L there."""
    s = replace(paper_law, controller_rate=1e9)  # no hold delay to speak of
    k, a, b = s.k_s[0] + 1, s.alpha_eta[0], s.beta_eta[0]
    # |L|^2 = 1: k^2 ((a b - w^2)^2 + (a + b)^2 w^2) = w^6
    roots = np.roots([1, 0, -k * k, 0, -k * k * ((a + b) ** 2 - 2 * a * b), 0, -(k * a * b) ** 2])
    wc = max(r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0)
    L = k * ((1j * wc) ** 2 + (a + b) * 1j * wc + a * b) / (1j * wc) ** 3
    m = phase_margin(s, 0)
    assert m.crossover_rad_s == pytest.approx(wc, rel=1e-9)
    assert m.phase_margin_deg == pytest.approx(math.degrees(math.pi + np.angle(L)), abs=1e-6)
    assert abs(open_loop(s, 0, np.array([wc]))[0]) == pytest.approx(1.0, rel=1e-9)


def test_motor_lag_and_delay_cost_margin_and_the_lead_gives_it_back(paper_law):
    lagged = [phase_margin(replace(paper_law, effects=Effects(tau, tau)), 0).phase_margin_deg
              for tau in (0.0, 0.02, 0.035, 0.05)]
    assert lagged == sorted(lagged, reverse=True) and lagged[2] < 40  # the paper's law at 35 ms
    delayed = phase_margin(replace(paper_law, effects=Effects(delay=3)), 0).phase_margin_deg
    assert delayed < lagged[0]
    default = replace(paper_law, law=LAW["LAW_RISE"], effects=Effects(0.035, 0.035))
    assert phase_margin(default, 0).phase_margin_deg > lagged[2] + 10
