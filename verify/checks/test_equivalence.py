import ctypes

import numpy as np
import pytest

from tririse.airframes.tricopter.tables import GAIN_BOUNDS, GAIN_FIELDS
from tririse.core.layout import Field, LayoutError
from tririse.toolchain.library import Library, from_struct, params_struct
from tririse.verify.checks import equivalence
from tririse.verify.oracle import model as reference


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_generated_c_matches_reference_on_10000_random_inputs(lib, paper_vehicle):
    results = equivalence.run(lib, paper_vehicle, n=10_000, seed=7)
    worst = {r.function: r.worst_error for r in results}
    assert len(results) == 10
    assert all(r.ok for r in results), worst


def test_the_allocation_constants_match_the_oracle_in_float(generated_dir, paper_vehicle):
    """tri_controller_init's allocation constants of a float build (TRI_SINGLE_PRECISION), on 5,000 random
    vehicles, within FLOAT_CONSTANTS_TOLERANCE of the oracle on the float-rounded parameters."""
    from tririse.airframes.tricopter.tables import GAIN_DEFAULTS, GAIN_FIELDS
    from tririse.core.layout import by_field
    from tririse.toolchain.library import FloatControllerInit

    init, gains = FloatControllerInit(generated_dir), by_field(GAIN_FIELDS, GAIN_DEFAULTS, "GAIN_DEFAULTS")
    s = equivalence.Sampler(paper_vehicle, 11)
    worst = max(equivalence.float_constants_error(init, s.params(), gains) for _ in range(5000))
    assert worst <= equivalence.FLOAT_CONSTANTS_TOLERANCE, worst


def test_a_wrong_allocation_constant_is_caught(mutated_generated, paper_vehicle):
    # yaw1, how the yaw torque moves along a line of fixed thrust and pitch, off by 1e-7 of itself
    from tririse.airframes.tricopter.tables import ALLOCATION_CONSTANT_FIELDS
    from tririse.core.layout import layout_slices

    yaw1 = layout_slices(ALLOCATION_CONSTANT_FIELDS)["yaw1"].start
    broken = mutated_generated("tri_allocation_constants", rf"consts\[{yaw1}\] = \w+(;)", "*TRI_C(1.0000001);")
    results = {r.function: r for r in equivalence.run(Library(broken), paper_vehicle, n=50)}
    assert not results["tri_allocation_constants"].ok and results["tri_wrench"].ok


def test_a_wrong_sign_in_the_generated_c_is_caught(mutated_generated, paper_vehicle):
    # roll torque: l (f1 - f2) cos(alpha)
    broken = mutated_generated("tri_wrench", r"= a0(-)a1;", "+")
    results = {r.function: r for r in equivalence.run(Library(broken), paper_vehicle, n=50)}
    assert not results["tri_wrench"].ok and results["tri_mass_matrix"].ok


def test_params_default_is_the_parameter_file(lib, paper_vehicle):
    p = lib.params_default()
    got = np.concatenate(list(from_struct(p).values())).tolist()
    assert got == paper_vehicle.vector()


def test_gains_default_is_the_default_registry(lib):
    """tri_gains_default() is airframes.tricopter.tables.GAIN_DEFAULTS, rendered."""
    from tririse.airframes.tricopter.tables import GAIN_DEFAULTS, GAIN_FIELDS

    got = np.concatenate([np.ravel(v) for v in from_struct(lib.gains_default()).values()]).tolist()
    assert got == [x for f in GAIN_FIELDS for x in GAIN_DEFAULTS[f.name]]


def test_null_pointer_returns_error_and_writes_nothing(lib, paper_vehicle):
    out = np.full(9, 7.0)
    status = lib.lib.tri_mass_matrix(ctypes.byref(params_struct(paper_vehicle.vector())), None,
                                     out.ctypes.data_as(ctypes.POINTER(ctypes.c_double)))
    assert status == 1 and np.all(out == 7.0)


def test_reference_is_consistent_with_itself(paper_vehicle):
    # The numpy reference's wrench inverse undoes its wrench: guards the reference, not the C.
    p = np.array(paper_vehicle.vector())
    f, delta = np.array([1.0, 2.0, 1.5]), 0.3
    f2, d2 = reference.wrench_inverse(p, reference.wrench(p, f, delta))
    assert np.allclose(f2, f, rtol=1e-14) and abs(d2 - delta) < 1e-14


def test_the_inverse_is_judged_by_its_conditioning(lib, paper_vehicle, mutated_generated):
    # a tail thrust of 1e-7 .. 1e-4 N: delta = atan2(b, a) amplifies the rounding of w by 1/f3 in both
    # implementations alike, so the raw error exceeds 1e-12; divided by the condition number it is rounding
    s = equivalence.Sampler(paper_vehicle, 3)
    errors = [equivalence.inverse_error(lib, s.params(), [*s.thrusts()[:2], 10 ** s.rng.uniform(-7, -4)], s.delta())
              for _ in range(2000)]
    raw, scaled = max(e[0] for e in errors), max(e[1] for e in errors)
    assert raw > 1e-12 and scaled < 1e-15, (raw, scaled)
    results = {r.function: r for r in equivalence.run(lib, paper_vehicle, n=1000, seed=0)}
    assert results["tri_wrench_inverse"].ok and results["tri_wrench_inverse"].tolerance == equivalence.INVERSE_TOLERANCE
    # ... while a relative error of 1e-7 in one coefficient is still caught
    broken = mutated_generated("tri_wrench_inverse", r"a5 = a3\*a3(;)", "*TRI_C(1.0000001);")
    results = {r.function: r for r in equivalence.run(Library(broken), paper_vehicle, n=50)}
    assert not results["tri_wrench_inverse"].ok and results["tri_wrench"].ok


def test_the_controller_is_judged_by_its_conditioning(lib):
    # a sample that demands a roll of 89.88 deg, where (24) and eta_d_dot are singular: the raw error of u
    # exceeds 1e-12 in both implementations alike; divided by the condition number it is rounding
    import json
    from pathlib import Path

    from tririse.airframes.tricopter.tables import GAIN_DEFAULTS, GAIN_FIELDS, PARAM_FIELDS
    from tririse.core.layout import by_field

    # the vehicle and the gains by field name: a gain field added since takes tri_gains_default()'s value
    case = json.loads((Path(__file__).parent / "ill_conditioned_step.json").read_text())
    steps = [(np.array(y), np.array(r), dt) for y, r, dt in case["steps"]]
    p = np.array(by_field(PARAM_FIELDS, case["p"], "ill_conditioned_step.json p"), dtype=float)
    gains = np.array(by_field(GAIN_FIELDS, {**GAIN_DEFAULTS, **case["gains"]}, "ill_conditioned_step.json gains"),
                     dtype=float)
    raw, scaled = equivalence.controller_error(lib, p, gains, case["law"], steps)
    assert raw > 1e-12 and scaled <= 1e-15, (raw, scaled)


def test_a_new_bounded_gain_is_sampled_within_its_bounds_without_a_rule_of_its_own(monkeypatch, paper_vehicle):
    new = Field("a_new_gain", 2, "rad", "a gain the sampler has never heard of")
    monkeypatch.setattr(equivalence, "GAIN_FIELDS", (*GAIN_FIELDS, new))
    monkeypatch.setattr(equivalence, "GAIN_BOUNDS", {**GAIN_BOUNDS, "a_new_gain": (-0.2, 0.2)})
    draws = np.array([equivalence.Sampler(paper_vehicle, seed).gains()[-2:] for seed in range(200)])
    assert draws.shape == (200, 2) and np.all(np.abs(draws) <= 0.2) and draws.std() > 0.05
    monkeypatch.setattr(equivalence, "GAIN_BOUNDS", GAIN_BOUNDS)
    with pytest.raises(LayoutError, match="a_new_gain"):
        equivalence.Sampler(paper_vehicle, 0).gains()
