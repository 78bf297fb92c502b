"""The simulator tells the truth: a run with failed steps says so, a run that stops says where, and no
figure is computed over steps that were not flown."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.airframes.tricopter.tables import LAW
from tririse.core.paths import REPO
from tririse.sim import metrics
from tririse.sim.closed_loop import Harness
from tririse.sim.disturbances import Step
from tririse.sim.scenario import load_scenario
from tririse.verify.checks.closed_loop_check import run_python


@pytest.fixture(scope="module")
def harness(generated_dir):
    return Harness(generated_dir)


@pytest.fixture(scope="module")
def hover():
    return replace(load_scenario(REPO / "scenarios" / "hover.toml"), duration=3.0, sines=(), steps=())


def test_refused_steps_are_counted_and_flown_through_with_the_held_command(harness, hover):
    """A 3 m step down demands g + v_z <= 0: the paper's law refuses those steps (TRI_ERR_THRUST) and holds
    its last command, as firmware would, and the flight goes on to the end."""
    s = replace(hover, reference={"kind": "step", "psi_deg": 0.0, "position_m": hover.reference["position_m"],
                                   "step_m": np.array([0.0, 0.0, -3.0]), "at_s": 1.0}, law=LAW["LAW_PAPER"])
    run = harness.run(s)
    m = metrics.compute(s, run)
    assert m["completed"] and m["steps_flown"] == m["steps_planned"] == 3000
    assert m["failed_steps"].get("TRI_ERR_THRUST", 0) > 0 and m["status"] == 9
    assert any("failed steps" in f and "TRI_ERR_THRUST" in f for f in metrics.passes_paper_claims(m))
    py = run_python(s)  # the numpy loop refuses the same steps
    assert np.array_equal(py.statuses, run.statuses) and run.largest_difference(py) < 1e-9


def test_the_default_controller_flies_the_step_down_within_its_envelope(harness, hover):
    """The same 3 m step down with the envelope on (the default): no step refused, the descent at the
    lowest thrust, tilt within tilt_max, and the vehicle ends on the new setpoint."""
    s = replace(hover, reference={"kind": "step", "psi_deg": 0.0, "position_m": hover.reference["position_m"],
                                   "step_m": np.array([0.0, 0.0, -3.0]), "at_s": 1.0}, duration=8.0)
    run = harness.run(s)
    assert run.completed and not np.any(run.statuses)
    # the motor lead off, so that the command's f3 sin(delta) is the side force the next step inverts
    s = replace(s, extensions={**s.extensions, "motor_lead": np.array([0.0, 0.005])})
    run = harness.run(s)
    T_min = 3 * s.controller.f_max * s.extensions["thrust_range"][0]
    eta_d = run.field("eta_d")
    # the rotors' vertical force, (0, -b3, T) at eta_d, b3 the side force inverted: m c_e, at its floor while falling;
    # b3 is the observer's, which follows the previous command's at omega_o by forward Euler from 0
    previous = np.concatenate([[0.0], (run.field("f")[:, 2] * np.sin(run.field("delta")[:, 0]))[:-1]])
    b3, w = np.zeros_like(previous), s.extensions["observer"][0]
    for k in range(1, len(b3)):
        b3[k] = b3[k - 1] + s.dt * w * (previous[k - 1] - b3[k - 1])
    vertical = np.cos(eta_d[:, 1]) * (run.field("T")[:, 0] * np.cos(eta_d[:, 0]) - b3 * np.sin(eta_d[:, 0]))
    assert abs(vertical.min() - T_min) < 1e-9 * T_min
    tilt = np.arccos(np.cos(run.x[:, 6]) * np.cos(run.x[:, 7]))
    assert tilt.max() < s.extensions["tilt_max"][0]
    error = run.x[-1, 0:3] - (hover.reference["position_m"] + [0, 0, -3])
    # the side force inverted (tail_side_force): no offset of b3 / (m k_p) = 0.09 m in y
    assert np.max(np.abs(error)) < 0.01, error


def test_a_run_that_leaves_the_reals_stops_and_its_figures_cover_only_what_was_flown(harness, hover):
    """A torque step of 1e300 N m at t = 2 s overflows the plant: the run stops there, and every figure
    comes from the 2 s before."""
    s = replace(hover, steps=(Step(0, 1e300, 2.0),))
    run = harness.run(s)
    m = metrics.compute(s, run)
    assert not run.completed and not m["completed"] and 1990 <= m["steps_flown"] < 2010
    assert m["stopped_at_s"] == pytest.approx(m["steps_flown"] * s.dt)
    assert run.x.shape == (m["steps_flown"] + 1, 12) and np.all(np.isfinite(run.x)) and m["all_finite"]
    assert m["attitude_error_max_deg_after_5s"] is None  # the run never reached 5 s
    assert m["servo_delta_max_deg"] == pytest.approx(np.degrees(np.max(np.abs(run.field("delta")))))
    assert any(f.startswith("the run stopped at t = ") for f in metrics.passes_paper_claims(m))
    full = harness.run(hover)  # the same scenario without the step flies all of it
    k = m["steps_flown"]  # row k already feels the step (its last RK4 stages lie at t >= 2 s): compare before
    assert full.completed and np.allclose(full.x[:k], run.x[:k], atol=1e-12, rtol=0)


def test_with_noise_the_true_error_and_the_one_the_controller_sees_differ(harness, hover):
    """Noise on the attitude: the controller's e is off the plant's true error by the noise the
    filter lets through, and the command rates rise; without noise or filter they are the same."""
    from tririse.sim.effects import Noise

    unfiltered = replace(hover, extensions={**hover.extensions, "filter_hz": np.zeros(4)})
    run = harness.run(unfiltered)
    assert np.allclose(metrics.true_attitude_error(run), run.field("e"), rtol=0, atol=1e-12)
    clean = metrics.compute(hover, harness.run(hover))
    noisy_s = replace(hover, noise=Noise((0.0,) * 6 + (0.01,) * 3 + (0.0,) * 3, 0.0, 2))
    noisy = metrics.compute(noisy_s, noisy_run := harness.run(noisy_s))
    seen, true = np.degrees(noisy_run.field("e")), np.degrees(metrics.true_attitude_error(noisy_run))
    assert np.max(np.abs(seen - true)) > 0.05
    assert noisy["motor_command_rate_rms_N_s"] > 2 * clean["motor_command_rate_rms_N_s"]
    assert noisy["servo_command_rate_rms_deg_s"] > 2 * clean["servo_command_rate_rms_deg_s"]


def test_tilt_rates_and_saturation_are_computed_from_what_was_flown(harness, hover):
    s = replace(hover, reference={"kind": "step", "psi_deg": 0.0, "position_m": hover.reference["position_m"],
                                   "step_m": np.array([6.0, 0.0, 0.0]), "at_s": 0.5})
    run = harness.run(s)
    m = metrics.compute(s, run)
    eta = run.x[1:, 6:9]
    assert m["tilt_max_deg"] == pytest.approx(np.degrees(np.max(np.arccos(np.cos(eta[:, 0]) * np.cos(eta[:, 1])))))
    assert m["tilt_limit_deg"] == pytest.approx(40.0) and 35.0 < m["tilt_max_deg"] <= 40.0
    f = run.field("f")
    assert m["motor_command_rate_rms_N_s"] == pytest.approx(np.sqrt(np.mean((np.diff(f, axis=0) / s.dt) ** 2)))
    assert m["saturated_fraction"] == pytest.approx(np.mean(run.saturation != 0)) and m["saturated_fraction"] > 0
    assert metrics.flight_limits(m) == []
    assert metrics.flight_limits({**m, "tilt_max_deg": 41.0}) == ["tilt 41.00 deg > tilt_max 40 deg"]
    assert metrics.flight_limits({**m, "motor_thrust_min_N": -0.1})[0].startswith("motor thrusts -0.100")
    paper = metrics.compute(s.with_law(LAW["LAW_PAPER"]), harness.run(s.with_law(LAW["LAW_PAPER"])))
    assert paper["tilt_limit_deg"] is None and paper["tilt_max_deg"] > 45.0  # no envelope: nothing to hold
