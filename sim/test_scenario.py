"""Scenario files: validation names the field; the reference and disturbance signals are right."""
import math

import numpy as np
import pytest

from tririse.core.params import ConfigError
from tririse.core.paths import PAPER_SCENARIO, REPO
from tririse.sim.scenario import (disturbance, load_scenario, outer_loop_eigenvalues,
                                     place_position_poles, reference_signal)

SCENARIOS = sorted((REPO / "scenarios").glob("*.toml"))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_shipped_scenarios_load(path):
    s = load_scenario(path)
    assert s.n_steps == round(s.duration * s.controller_rate)
    assert np.all(outer_loop_eigenvalues(s.K_xi).real < 0)


def test_paper_scenario_is_the_papers_experiment():
    s = load_scenario(PAPER_SCENARIO)
    assert s.plant == s.controller and s.plant.m == 0.5 and s.plant.J == (2e-3, 8.3e-3, 8.2e-3)
    t = np.array([0.0, 25.0, 50.0])
    r = reference_signal(s.reference, t)
    assert np.allclose(r[:, 0], 2 * np.cos(np.pi * t / 100)) and np.allclose(r[:, 1], 2 * np.sin(np.pi * t / 100))
    assert np.all(r[:, 2] == 2.0) and np.all(r[:, 12] == 0.0) and s.controller_rate == 1000.0


def test_circle_derivatives_are_consistent():
    spec = {"kind": "circle", "radius_m": 1.5, "angular_rate_rad_s": 0.7, "center_m": np.array([0.3, -1.0]),
            "altitude_m": 2.0, "psi_deg": 10.0}
    t, h = np.linspace(0, 10, 7), 1e-5
    r, ahead, behind = (reference_signal(spec, t + d) for d in (0.0, h, -h))
    for n in range(3):  # d/dt of derivative n is derivative n + 1
        fd = (ahead[:, 3 * n:3 * n + 3] - behind[:, 3 * n:3 * n + 3]) / (2 * h)
        assert np.allclose(fd, r[:, 3 * n + 3:3 * n + 6], atol=1e-8)


def test_disturbance_is_a_sum_of_sines_and_steps():
    s = load_scenario(REPO / "scenarios" / "hover.toml")
    t = np.array([0.0, 1.0, 8.5, 13.0])
    d = disturbance(s.sines, s.steps, t)
    assert np.allclose(d[:, 0], 0.002 * np.sin(2 * math.pi * 0.3 * t))
    assert list(d[:, 1]) == [0, 0, 0.01, 0.01] and list(d[:, 2]) == [0, 0, 0, -0.005]
    assert s.disturbance_samples().shape == (2 * s.n_steps * s.plant_substeps + 1, 3)


def test_pole_placement_puts_the_poles_where_asked():
    K = place_position_poles([[-1.0, -3.0], [-2.0, -2.0], [-0.5, -4.0]])
    assert np.allclose(sorted(outer_loop_eigenvalues(K).real), sorted([-1, -3, -2, -2, -0.5, -4]))


def _write(tmp_path, old, new):
    path = tmp_path / "s.toml"
    text = PAPER_SCENARIO.read_text().replace('"../params/paper.toml"', f'"{REPO / "params" / "paper.toml"}"')
    assert old in text
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old, new, message", [
    ('law = "rise"', 'law = "lqr"', "[gains]: field 'law' must be one of rise, pd"),
    ("position_poles = [[-2.0, -2.0], [-2.0, -2.0], [-2.0, -2.0]]",
     "K_xi = [[-1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [0, 0, 1, 0, 0, 1]]", "not Hurwitz (Eq. 29)"),
    ("alpha = [5.0, 5.0, 5.0]", "alpha = [5.0, 0.0, 5.0]", "field 'alpha[1]' must be positive"),
    ('kind = "circle"', 'kind = "figure8"', "field 'kind' must be one of circle, hover, step"),
    ('axis = "roll"', 'axis = "x"', "[[disturbance.sine]] #1: field 'axis' must be one of roll, pitch, yaw"),
    ("duration_s = 100.0", "duration_s = -1.0", "[simulation]: field 'duration_s' must be positive"),
    ("eta_deg = [5.0, -5.0, 10.0]", "eta_deg = [5.0, 90.0, 10.0]", "pitch) must be inside +-89 deg"),
    ("[controller]\nfrom", "[controller]\nm = -1.0\nfrom", "[controller]: field 'm' must be positive"),
    ("radius_m = 2.0", "radius_m = 2.0\nradius = 3", "unknown field 'radius' for kind 'circle'"),
])
def test_bad_scenarios_name_the_field(tmp_path, old, new, message):
    with pytest.raises(ConfigError) as exc:  # ScenarioError, or ConfigError from a vehicle table
        load_scenario(_write(tmp_path, old, new))
    assert message in str(exc.value)


def test_controller_parameters_may_differ_from_the_plant(tmp_path):
    s = load_scenario(_write(tmp_path, "[controller]\nfrom", "[controller]\nm = 0.6\nfrom"))
    assert s.controller.m == 0.6 and s.plant.m == 0.5


def test_a_gain_h_below_eq44_gets_a_warning_not_an_error(tmp_path):
    from tririse.sim.scenario import gain_warnings

    assert gain_warnings(load_scenario(PAPER_SCENARIO)) == []
    weak = load_scenario(_write(tmp_path, "h = [25.0, 3.5, 2.5]", "h = [25.0, 1.0, 2.5]"))
    (line,) = gain_warnings(weak)
    assert "h[1] = 1" in line and "pitch bound 2.68" in line and "Eq. (44)" in line
    assert gain_warnings(weak.with_law(1)) == []  # the PD law has no h


def test_the_paper_scenario_flies_the_default_gains():
    """scenarios/paper.toml spells out the paper's gains and leaves the extensions at their defaults: its
    gains are tri_gains_default()'s (core.layout.GAIN_DEFAULTS, rendered into C), so the C examples
    and the fuzz harness, which start from tri_gains_default(), fly the paper's experiment."""
    from tririse.core.layout import GAIN_DEFAULTS, GAIN_FIELDS

    want = [x for f in GAIN_FIELDS for x in GAIN_DEFAULTS[f.name]]
    assert list(load_scenario(PAPER_SCENARIO).gains_vector()) == want
