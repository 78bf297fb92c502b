import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tririse.core.expr import Fields, Var, all_of, any_of, cos, eq, evaluate, isfinite, sin, variables
from tririse.core.layout import Field

a, b, c = Var("a"), Var("b"), Var("c")
finite = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e6, max_value=1e6)


@given(finite, finite, finite.filter(lambda x: x != 0.0))
def test_the_tree_keeps_the_grouping_as_written(x, y, z):
    """Floating point is not associative: each tree evaluates in the order it was built, as Python would."""
    v = {"a": x, "b": y, "c": z}
    assert evaluate(a - (b - c), v) == x - (y - z)
    assert evaluate(a - b - c, v) == x - y - z
    assert evaluate(a / c * b, v) == x / z * y
    assert evaluate(a * b / c, v) == x * y / z
    assert evaluate(2.0 * a + b * c, v) == 2.0 * x + y * z


def test_division_and_functions_follow_ieee_as_c_does():
    assert evaluate(a / b, {"a": 1.0, "b": 0.0}) == math.inf
    assert evaluate(a / b, {"a": -1.0, "b": 0.0}) == -math.inf
    assert evaluate(a / b, {"a": 1.0, "b": -0.0}) == -math.inf
    assert math.isnan(evaluate(a / b, {"a": 0.0, "b": 0.0}))
    assert math.isnan(evaluate(sin(a), {"a": math.inf})) and math.isnan(evaluate(cos(a), {"a": -math.inf}))
    assert evaluate(isfinite(a), {"a": 1.0}) and not evaluate(isfinite(a), {"a": math.nan})


def test_logic_stops_at_the_first_term_that_decides():
    nan = {"a": math.nan, "b": 1.0}
    assert not evaluate(all_of(a > 0.0, b > 0.0), nan)
    assert evaluate(any_of(b > 0.0, a > 0.0), nan)
    assert evaluate(any_of(eq(a, 0.0), b >= 1.0), {"a": 2.0, "b": 1.0})
    # nested conjunctions flatten; a disjunction inside stays a term
    assert all_of(all_of(a > 0.0, b > 0.0), c > 0.0) == all_of(a > 0.0, b > 0.0, c > 0.0)
    assert len(all_of(any_of(a > 0.0, b > 0.0), c > 0.0).terms) == 2


def test_an_expression_has_no_truth_value():
    """`0 < a < 1` and `x and y` would drop a term silently."""
    with pytest.raises(TypeError, match="no truth value"):
        bool(a < 1.0)
    with pytest.raises(TypeError, match="no truth value"):
        0.0 < a < 1.0  # noqa: B015
    with pytest.raises(TypeError, match="not a number"):
        a + "1"


def test_fields_name_the_layout_and_its_entries():
    p = Fields((Field("J", 3, "kg m^2", ""), Field("m", 1, "kg", "")))
    assert p.J[2] == Var("J", 2) and p.m == Var("m")
    assert variables(p.J[0] <= p.J[1] + p.m) == {"J", "m"}
    assert evaluate(p.J[0] <= p.J[1] + p.m, {"J": [3.0, 1.0, 0.0], "m": 2.0})
    with pytest.raises(AttributeError, match="no field 'mass'.*J, m"):
        p.mass  # noqa: B018
    with pytest.raises(IndexError, match="J has 3 entries, not an entry 3"):
        p.J[3]  # noqa: B018
