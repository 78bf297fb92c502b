"""The generated C in the closed loop against the numpy loop (oracle controller and plant)."""
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.paths import REPO
from tririse.sim.closed_loop import Harness
from tririse.sim.scenario import load_scenario
from tririse.verify.checks import closed_loop_check as cl
from tririse.verify.checks.closed_loop_check import AGREEMENT, run_python
from tririse.verify.oracle import controller as cr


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


def test_acceleration_estimate_without_side_force_biases_the_roll_error(paper):
    """docs/scenarios.md: dropping the previous side force from the acceleration estimate leaves
    e_phi near b3 / (m g) * k_d / alpha_eta; with it the error settles to ~0 (numpy loop, 4 s hover)."""
    s = replace(load_scenario(REPO / "scenarios" / "hover.toml").with_law(cr.PAPER), duration=4.0, sines=(),
                steps=(), plant_substeps=1)  # the observer would estimate the missing side force

    class NoSideForce(cr.Controller):
        def step(self, y, r, dt):
            out = super().step(y, r, dt)
            self.side_force = 0.0
            return out

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(cl, "Controller", NoSideForce)
        biased = run_python(s)
    good = run_python(s)
    e_biased, e_good = np.degrees(biased.field("e")[-1, 0]), np.degrees(good.field("e")[-1, 0])
    m, g = s.plant.m, s.plant.g
    b3 = good.field("f")[-1, 2] * np.sin(good.field("delta")[-1, 0])
    expected = np.degrees(b3 / (m * g) * -s.K_xi[1, 4] / s.alpha_eta[0])
    assert abs(e_good) < 0.05 and abs(abs(e_biased) - abs(expected)) < 0.25 * abs(expected), (e_biased, expected)




def test_the_loops_agree_with_force_disturbances_motor_lag_and_a_heavier_plant(generated_dir):
    """sim_harness.c's force disturbances (a 1 N step and a 2 N gust in {I}), first-order motors (35 ms up,
    20 ms down) and a 20 % heavier plant, against the numpy loop, for every law."""
    from tririse.sim.disturbances import FORCE_KINDS, Force
    from tririse.sim.effects import Effects

    s = load_scenario(REPO / "scenarios" / "hover.toml")
    s = replace(s, duration=1.0, plant=replace(s.plant, m=1.2 * s.plant.m), effects=Effects(0.035, 0.02),
                forces=(Force(0, FORCE_KINDS["step"], 1.0, 0.1), Force(1, FORCE_KINDS["gust"], 2.0, 0.2, duration=0.5),
                        Force(2, FORCE_KINDS["sine"], 0.5, 0.0, frequency=2.0, phase=0.3)))
    harness = Harness(generated_dir)
    for law in cr.RISE, cr.PD, cr.PAPER:
        v = s.with_law(law)
        assert harness.run(v).largest_difference(run_python(v)) < AGREEMENT, law


def test_the_loops_agree_with_servo_lag_and_rate_limit_drag_delay_and_noise(generated_dir):
    """The servo's lag (20 ms) and rate limit (300 deg/s), rotor drag, two samples of measurement
    delay and band-limited noise on every channel, in sim_harness.c against the numpy loop, for every
    law, on a waypoint path with a yaw turn (so the servo and the drag work)."""
    from tririse.sim.effects import Effects, Noise

    s = load_scenario(REPO / "scenarios" / "hover.toml")
    reference = {"kind": "waypoints", "psi_deg": 0.0, "waypoints_m": np.array([[0.0, 0.0, 1.5], [1.0, 0.5, 2.0]]),
                 "yaw_deg": np.array([0.0, 60.0]), "segment_s": np.array([0.6]), "hold_s": 0.0, "start_s": 0.1}
    s = replace(s, duration=1.0, reference=reference,
                effects=Effects(motor_tau_up=0.03, motor_tau_down=0.02, servo_rate=np.radians(300.0), servo_tau=0.02,
                                rotor_drag=0.3, delay=2),
                noise=Noise((0.01,) * 3 + (0.03,) * 3 + (0.002,) * 3 + (0.01,) * 3, 80.0, 7))
    harness = Harness(generated_dir)
    for law in cr.RISE, cr.PD, cr.PAPER:
        v = s.with_law(law)
        c, py = harness.run(v), run_python(v)
        assert c.completed and np.any(c.servo != c.field("delta")[:, 0]), law  # the servo model was on
        assert c.largest_difference(py) < AGREEMENT, law


def test_the_numpy_loop_models_every_effect_of_the_simulator():
    """A new member of Effects (sim/effects.py) must be modelled in run_python too, or the C loop's check against
    it would pass with the effect silently off in numpy."""
    from dataclasses import fields

    from tririse.sim.effects import Effects
    from tririse.verify.checks.closed_loop_check import MODELLED_EFFECTS

    assert sorted(MODELLED_EFFECTS) == sorted(f.name for f in fields(Effects))
