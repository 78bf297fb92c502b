import ctypes

import numpy as np
import pytest

from tririse.verify import equivalence, reference
from tririse.verify.clib import Library, from_struct, params_struct


@pytest.fixture(scope="module")
def lib(generated_dir):
    return Library(generated_dir)


def test_generated_c_matches_reference_on_10000_random_inputs(lib, paper_vehicle):
    results = equivalence.run(lib, paper_vehicle, n=10_000, seed=7)
    worst = {r.function: r.worst_error for r in results}
    assert len(results) == 9
    assert all(r.ok for r in results), worst


def test_a_wrong_sign_in_the_generated_c_is_caught(mutated_generated, paper_vehicle):
    # roll torque: l (f1 - f2) cos(alpha)
    broken = mutated_generated("tri_wrench", r"= a0(-)a1;", "+")
    results = {r.function: r for r in equivalence.run(Library(broken), paper_vehicle, n=50)}
    assert not results["tri_wrench"].ok and results["tri_mass_matrix"].ok


def test_params_default_is_the_parameter_file(lib, paper_vehicle):
    p = lib.params_default()
    got = np.concatenate(list(from_struct(p).values())).tolist()
    assert got == paper_vehicle.vector()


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
