"""Every non-finite entry of the measurement and the reference is refused, whatever the law, the
envelope and the controller's state: each of the 26 entries x {NaN, +Inf, -Inf} x law (RISE, PD, PAPER)
x envelope on/off x four states (first step, a later unsaturated step, a saturated step, after a refused
step) = 1,872 cases, in double and in float.  Each returns a non-TRI_OK status and holds the last good
command (f_min and 0 before the first), finite and within the limits."""
import math

import numpy as np
import pytest

from tririse.airframes.tricopter.tables import GAIN_DEFAULTS, GAIN_FIELDS, LAW_NAMES, REFERENCE_FIELDS
from tririse.core.layout import STATE_FIELDS, layout_size, layout_slices
from tririse.sim.closed_loop import COMMAND
from tririse.sim.closed_loop import FlatController as Target
from tririse.verify.oracle import model as oracle

KINDS = {"nan": math.nan, "+inf": math.inf, "-inf": -math.inf}
STATES = ("first", "later", "saturated", "after_refused")
ENTRIES = [("measurement", i) for i in range(layout_size(STATE_FIELDS))] + \
          [("reference", i) for i in range(layout_size(REFERENCE_FIELDS))]
ENVELOPE = layout_slices(GAIN_FIELDS)["envelope"].start
DT = 1e-3


def default_gains(envelope: float) -> np.ndarray:
    """tri_gains_default's vector (every extension on), with the envelope on or off."""
    g = np.array([x for f in GAIN_FIELDS for x in GAIN_DEFAULTS[f.name]], dtype=float)
    g[ENVELOPE] = envelope
    return g


@pytest.fixture(scope="module", params=["double", "float"])
def target(request, generated_dir):
    return request.param, Target(generated_dir, request.param)


def _inputs(paper, state):
    """The measurement and the reference of the state's steps: the scenario's start, with the reference
    40 m away (up, too) and a 3 rad yaw for a saturated one, whose envelope is on its limits."""
    y, r = paper.x0.copy(), paper.reference_samples()[0].copy()
    if state == "saturated":
        r[0:3] += 40.0
        r[12] = 3.0  # and a yaw demand of 3 rad
    return y, r


def _reach(t, paper, state):
    """Step the fresh controller into ``state``; the command a refused step must hold."""
    params = np.array(paper.controller.vector())
    f_min = oracle.limits(params)[0]
    held = np.array([f_min, f_min, f_min, 0.0])
    y, r = _inputs(paper, state)
    if state == "first":
        return held
    for k in range(50):  # three steps, and then until one saturates for the saturated state
        status, out, saturation = t.step_saturation(y, r, DT)
        assert status == 0
        if k >= 2 and (state != "saturated" or saturation):
            break
    assert (saturation != 0) == (state == "saturated"), (state, saturation)
    held = out[:4].copy()
    if state == "after_refused":
        status, out, _ = t.step_saturation(y, r, 0.0)
        assert status == t.status["ERR_DT"] and np.array_equal(out[:4], held)
    return held


@pytest.mark.parametrize("state", STATES)
@pytest.mark.parametrize("envelope", [1.0, 0.0], ids=["envelope", "no_envelope"])
@pytest.mark.parametrize("law", ["rise", "pd", "paper"])
def test_every_nonfinite_input_is_refused_and_the_last_command_held(target, paper, law, envelope, state):
    precision, t = target
    params = np.array(paper.controller.vector())
    f_min, f_max, delta_max, _ = oracle.limits(params)
    slack = 1e-6 if precision == "float" else 0.0  # the limits rounded to float
    gains = default_gains(envelope)
    slips = []
    for group, index in ENTRIES:
        for kind, value in KINDS.items():
            assert t.init(params, gains, LAW_NAMES[law]) == 0
            held = _reach(t, paper, state)
            y, r = _inputs(paper, state)
            (y if group == "measurement" else r)[index] = value
            status, out, _ = t.step_saturation(y, r, DT)
            f, delta = out[COMMAND["f"]], out[COMMAND["delta"]][0]
            if status == 0 or not np.array_equal(out[:4], held) or not np.all(np.isfinite(out)) or \
                    np.any(f < f_min - slack) or np.any(f > f_max * (1 + slack)) or \
                    abs(delta) > delta_max * (1 + slack):
                slips.append((group, index, kind, status, out[:4].tolist()))
    assert not slips, f"{len(slips)} of {3 * len(ENTRIES)} cases: {slips}"


def test_the_matrix_has_1872_cases():
    assert len(ENTRIES) * len(KINDS) * 3 * 2 * len(STATES) == 1872
