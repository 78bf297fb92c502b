"""The turbulence force ([disturbance.turbulence]): its RMS and correlation are the ones asked for, the C loop and
the numpy loop fly it alike, and a bad table is refused naming its field."""
import math
from dataclasses import replace

import numpy as np
import pytest

from tririse.core.paths import REPO
from tririse.sim.closed_loop import Harness
from tririse.sim.disturbances import Turbulence, load_turbulence
from tririse.sim.fields import ScenarioError
from tririse.sim.scenario import load_scenario
from tririse.verify.checks.closed_loop_check import AGREEMENT, run_python


def test_the_force_has_the_rms_and_the_correlation_of_two_lags():
    """1,000 s at 2 kHz (about 1,900 correlation times): the RMS per axis within 5 %, and the autocorrelation at
    one time constant tau = 1 / (2 pi f_c) that of two first-order lags, (1 + 1) e^-1 = 0.736, within 0.05."""
    h, cutoff = 5e-4, 0.3
    x = Turbulence((0.5, 0.5, 0.25), cutoff, 3).samples(2_000_000, h)
    assert np.allclose(x.std(axis=0), [0.5, 0.5, 0.25], rtol=0.05)
    lag = round(1.0 / (2.0 * math.pi * cutoff) / h)
    correlation = np.mean(x[:-lag] * x[lag:], axis=0) / x.var(axis=0)
    assert np.all(np.abs(correlation - 2.0 / math.e) < 0.05), correlation


def test_the_c_and_numpy_loops_fly_the_same_turbulence(generated_dir):
    s = replace(load_scenario(REPO / "scenarios" / "suite" / "turbulence.toml"), duration=1.0)
    run, py = Harness(generated_dir).run(s), run_python(s)
    assert run.completed and run.largest_difference(py) < AGREEMENT
    still = replace(s, turbulence=None)
    assert np.abs(Harness(generated_dir).run(still).x - run.x).max() > 1e-4  # it pushes


@pytest.mark.parametrize("table, field", [({"rms_N": [0.5, -0.1, 0.2], "cutoff_hz": 0.3}, "rms_N"),
                                          ({"rms_N": [0.5, 0.5, 0.2], "cutoff_hz": 0.0}, "cutoff_hz"),
                                          ({"rms_N": [0.5, 0.5], "cutoff_hz": 0.3}, "rms_N"),
                                          ({"rms_N": [0.5, 0.5, 0.2], "cutoff_hz": 0.3, "gain": 1}, "gain")])
def test_a_bad_turbulence_table_is_refused_naming_its_field(table, field):
    with pytest.raises(ScenarioError, match=field):
        load_turbulence("s.toml", {"disturbance": {"turbulence": table}})
