"""Scenario files: validation names the field; the reference and disturbance signals are right."""
import math

import numpy as np
import pytest

from tririse.core.inputs import ConfigError
from tririse.core.paths import PAPER_SCENARIO, REPO
from tririse.sim.disturbances import disturbance
from tririse.sim.gains import outer_loop_eigenvalues, place_position_poles
from tririse.sim.references import reference_signal
from tririse.sim.scenario import load_scenario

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
    text = PAPER_SCENARIO.read_text().replace('"../airframes/tricopter/paper.toml"',
                                           f'"{REPO / "airframes" / "tricopter" / "paper.toml"}"')
    assert old in text
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old, new, message", [
    ('law = "rise"', 'law = "lqr"', "[gains]: field 'law' must be one of rise, pd"),
    ("position_poles = [[-2.0, -2.0], [-2.0, -2.0], [-2.0, -2.0]]",
     "K_xi = [[-1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [0, 0, 1, 0, 0, 1]]", "not Hurwitz (Eq. 29)"),
    ("alpha_eta = [5.0, 5.0, 5.0]", "alpha_eta = [5.0, 0.0, 5.0]", "field 'alpha_eta[1]' must be positive"),
    # the RISE gains' old keys are refused by name, not taken for unknown fields or silently ignored
    ("alpha_eta = [5.0, 5.0, 5.0]", "alpha = [5.0, 5.0, 5.0]", "[gains]: field 'alpha' is now called 'alpha_eta'"),
    ("beta_eta = [2.0, 2.0, 2.0]", "beta = [2.0, 2.0, 2.0]", "[gains]: field 'beta' is now called 'beta_eta'"),
    ("h_eta = [25.0, 3.5, 2.5]", "h = [25.0, 3.5, 2.5]", "[gains]: field 'h' is now called 'h_eta'"),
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


def test_a_gain_h_eta_below_eq44_gets_a_warning_not_an_error(tmp_path):
    from tririse.sim.scenario import gain_warnings

    assert gain_warnings(load_scenario(PAPER_SCENARIO)) == []
    weak = load_scenario(_write(tmp_path, "h_eta = [25.0, 3.5, 2.5]", "h_eta = [25.0, 1.0, 2.5]"))
    (line,) = gain_warnings(weak)
    assert "h_eta[1] = 1" in line and "pitch bound 2.68" in line and "Eq. (44)" in line
    assert gain_warnings(weak.with_law(1)) == []  # the PD law has no h


def test_the_paper_scenario_flies_the_default_gains():
    """scenarios/paper.toml spells out the paper's gains and leaves the extensions at their defaults: its
    gains are tri_gains_default()'s (airframes.tricopter.tables.GAIN_DEFAULTS, rendered into C), so the C examples
    and the fuzz harness, which start from tri_gains_default(), fly the paper's experiment."""
    from tririse.airframes.tricopter.tables import GAIN_DEFAULTS, GAIN_FIELDS

    want = [x for f in GAIN_FIELDS for x in GAIN_DEFAULTS[f.name]]
    assert list(load_scenario(PAPER_SCENARIO).gains_vector()) == want


SUITE_FILES = sorted((REPO / "scenarios" / "suite").glob("*.toml"))


@pytest.mark.parametrize("path", SUITE_FILES, ids=lambda p: p.stem)
def test_suite_scenarios_load(path):
    s = load_scenario(path)
    assert s.n_steps == round(s.duration * s.controller_rate) and s.duration == 20.0


def _finite_difference_check(spec, t, h=1e-5, atol=1e-6):
    """d/dt of each derivative of xi_d (and of psi_d) is the next one, by central differences."""
    r, ahead, behind = (reference_signal(spec, t + d) for d in (0.0, h, -h))
    for n in range(3):
        fd = (ahead[:, 3 * n:3 * n + 3] - behind[:, 3 * n:3 * n + 3]) / (2 * h)
        assert np.allclose(fd, r[:, 3 * n + 3:3 * n + 6], atol=atol * max(1.0, np.max(np.abs(r[:, 3 * n + 3:]))))
    assert np.allclose((ahead[:, 12] - behind[:, 12]) / (2 * h), r[:, 13], atol=atol)


def test_lemniscate_derivatives_are_consistent_and_its_peak_speed_is_as_asked():
    spec = {"kind": "lemniscate", "amplitude_m": 2.0, "speed_m_s": 3.0, "center_m": np.array([1.0, -0.5]),
            "altitude_m": 2.5, "psi_deg": 0.0}
    _finite_difference_check(spec, np.linspace(0.05, 20, 41))
    r = reference_signal(spec, np.linspace(0, 20, 20001))
    assert abs(np.max(np.linalg.norm(r[:, 3:6], axis=1)) - 3.0) < 1e-6
    assert np.allclose(r[0, 0:3], [1.0, -0.5, 2.5])  # it starts at the crossing


def test_waypoint_paths_are_c3_smooth_with_analytic_derivatives():
    """Septic segments between rests: central differences agree inside segments, and every
    derivative up to the jerk is continuous across their ends (where the path rests)."""
    spec = {"kind": "waypoints", "psi_deg": 0.0, "waypoints_m": np.array([[0, 0, 1.0], [3, 0, 1], [3, 2, 4]]),
            "yaw_deg": np.array([0.0, 90.0, -45.0]), "segment_s": np.array([2.0, 1.5]), "hold_s": 0.5, "start_s": 1.0}
    _finite_difference_check(spec, np.array([1.3, 2.0, 2.9, 3.6, 4.2, 4.9]))
    ends = np.array([1.0, 3.0, 3.5, 5.0])
    for side in (-1e-9, 1e-9):
        r = reference_signal(spec, ends + side)
        assert np.allclose(r[:, 3:12], 0.0, atol=1e-6) and np.allclose(r[:, 13], 0.0, atol=1e-6)
    r = reference_signal(spec, np.array([0.0, 3.2, 10.0]))
    assert np.allclose(r[:, 0:3], [[0, 0, 1], [3, 0, 1], [3, 2, 4]]) and np.allclose(np.degrees(r[:, 12]), [0, 90, -45])


def _file(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_scenario_builds_on_another_table_by_table(tmp_path):
    """``from`` at the top: the base's tables, each field overridden, [reference] whole, the base's
    vehicle files found relative to the base."""
    base = REPO / "scenarios" / "hover.toml"
    path = _file(tmp_path, "case.toml", f'from = "{base}"\n[plant]\nm = 0.6\n[simulation]\nduration_s = 3.0\n'
                  '[reference]\nkind = "hover"\nposition_m = [1.0, 2.0, 3.0]\n')
    s, b = load_scenario(path), load_scenario(base)
    assert s.plant.m == 0.6 and s.plant.J == b.plant.J and s.controller == b.controller
    assert s.duration == 3.0 and s.controller_rate == b.controller_rate and s.sines == b.sines
    assert list(s.reference["position_m"]) == [1.0, 2.0, 3.0]


def test_a_scenario_cannot_build_on_itself(tmp_path):
    a = _file(tmp_path, "a.toml", 'from = "b.toml"\n')
    _file(tmp_path, "b.toml", 'from = "a.toml"\n')
    with pytest.raises(ConfigError, match="builds on itself"):
        load_scenario(a)


def test_noise_is_seeded_white_or_band_limited_with_the_sigma_given():
    from tririse.sim.effects import Noise

    sigma = (0.02,) * 3 + (0.05,) * 3 + (0.002,) * 3 + (0.01,) * 3
    white = Noise(sigma, 0.0, 3).samples(200_000, 1e-3)
    assert np.array_equal(white, Noise(sigma, 0.0, 3).samples(200_000, 1e-3))
    assert np.allclose(white.std(axis=0), sigma, rtol=0.01)
    assert abs(np.corrcoef(white[1:, 0], white[:-1, 0])[0, 1]) < 0.01
    band = Noise(sigma, 5.0, 3).samples(200_000, 1e-3)
    assert np.allclose(band.std(axis=0), sigma, rtol=0.1)
    a = math.exp(-2 * math.pi * 5.0 * 1e-3)  # first-order: lag-1 correlation exp(-w dt)
    assert abs(np.corrcoef(band[1:, 0], band[:-1, 0])[0, 1] - a) < 0.01
    assert Noise().samples(10, 1e-3) is None


def test_white_noise_quoted_at_another_rate_keeps_its_density(tmp_path):
    base = REPO / "scenarios" / "hover.toml"
    path = _file(tmp_path, "n.toml", f'from = "{base}"\n[simulation]\ncontroller_rate_hz = 400.0\n'
                  '[sensors]\nvelocity_m_s = 0.05\nangle_rad = [0.001, 0.002, 0.003]\nquoted_at_hz = 1000.0\n'
                  'delay_samples = 2\n[actuators]\nservo_rate_deg_s = 300.0\nservo_time_constant_s = 0.02\n'
                  '[aerodynamics]\nrotor_drag_N_s_m = 0.1\n')
    s = load_scenario(path)
    assert np.allclose(s.noise.sigma[3:6], 0.05 * math.sqrt(0.4)) and np.allclose(
        s.noise.sigma[6:9], np.array([0.001, 0.002, 0.003]) * math.sqrt(0.4)) and s.noise.sigma[0] == 0.0
    assert s.effects.delay == 2 and s.effects.servo_rate == pytest.approx(math.radians(300.0))
    assert s.effects.servo_tau == 0.02 and s.effects.rotor_drag == 0.1 and s.effects.motor_tau_up == 0.0
