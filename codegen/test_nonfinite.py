"""codegen.nonfinite: which outputs a finiteness test reads."""
import casadi as ca
import numpy as np
import pytest

from tririse.codegen.generate import all_functions, casadi_function
from tririse.codegen.nonfinite import outputs_to_test

x = ca.SX.sym("x")
y = ca.SX.sym("y")


def _tested(*outputs) -> list[int]:
    fn = ca.Function("f", [x, y], list(outputs))
    return [i for i, _ in outputs_to_test(fn)]


def test_an_output_that_reaches_another_through_arithmetic_is_covered_by_it():
    a = x * y
    assert _tested(a, ca.sin(a) + y, ca.sqrt(ca.floor(a)) * 2) == [1, 2]


def test_operations_that_can_absorb_nan_or_inf_keep_their_operand_tested():
    for absorbing in (ca.atan(x), 1 / x, y / x, ca.fmax(x, 0), ca.sign(x), ca.atan2(x, y), ca.exp(x),
                      ca.if_else(y > 0, x, 0)):
        assert _tested(x, absorbing) == [0, 1], absorbing


def test_a_numerator_propagates_and_a_denominator_does_not():
    assert _tested(x, x / y) == [1]
    assert _tested(y, x / y) == [0, 1]


def test_one_value_written_to_two_outputs_is_tested_once():
    a = x + y
    assert _tested(a, a) == [0]


@pytest.mark.parametrize("spec", all_functions(), ids=lambda s: s.name)
def test_when_the_tested_outputs_are_finite_every_output_is(spec):
    """Random inputs with one to three entries NaN, +-Inf or huge (so that some results overflow):
    whenever the outputs outputs_to_test picks are finite, all are."""
    fn = casadi_function(spec)
    picks = outputs_to_test(fn)
    rng = np.random.default_rng(7)
    sizes = [fn.size1_in(i) for i in range(fn.n_in())]
    bad_values = (np.nan, np.inf, -np.inf, 1e300, -1e300, 1e160)
    nonfinite = 0
    for _ in range(400):
        args = [rng.uniform(0.1, 2.0, n) for n in sizes]
        for _ in range(rng.integers(1, 4)):
            i = rng.integers(len(args))
            args[i][rng.integers(sizes[i])] = bad_values[rng.integers(len(bad_values))]
        with np.errstate(all="ignore"):
            outs = [np.asarray(o).ravel() for o in fn.call(args)]
        if all(np.isfinite(outs[i][j]) for i, j in picks):
            assert all(np.all(np.isfinite(o)) for o in outs), args
        else:
            nonfinite += 1
    assert nonfinite > 0  # the inputs did reach the outputs
