import pytest

from tririse.airframes.tricopter.tables import (
    GAIN_DEFAULTS,
    GAIN_FIELDS,
    PARAM_RELATIONS,
    first_violation,
    param_in_range,
)
from tririse.core.layout import Field, LayoutError, by_field, layout_size

FIELDS = (Field("K", 2, "1/s", ""), Field("t", 1, "s", ""), Field("spare", 1, "-", ""))


def test_by_field_orders_by_the_layout_not_by_the_mapping():
    assert by_field(FIELDS, {"t": 3.0, "K": (1.0, 2.0)}, "x", unused=("spare",), fill=lambda f, i: None) == \
        [1.0, 2.0, 3.0, None]
    assert len(by_field(GAIN_FIELDS, GAIN_DEFAULTS, "GAIN_DEFAULTS")) == layout_size(GAIN_FIELDS)


@pytest.mark.parametrize("values, unused, message", [
    ({"K": (1.0, 2.0), "t": 3.0}, (), "x: field 'spare' has no value and is not declared unused"),
    ({"K": (1.0, 2.0), "t": 3.0, "spare": 0.0, "T": 1.0}, (), "x: value bound to 'T', which is not a field"),
    ({"K": (1.0,), "t": 3.0, "spare": 0.0}, (), "x: field 'K' has 2 entries, got 1 values"),
    ({"K": (1.0, 2.0), "t": (3.0, 4.0), "spare": 0.0}, (), "x: field 't' has 1 entries, got 2 values"),
    ({"K": (1.0, 2.0), "t": 3.0, "spare": 0.0}, ("spare",), "x: field 'spare' is declared unused but has a value"),
    ({"K": (1.0, 2.0), "t": 3.0}, ("spare", "tau"), "x: 'tau' is declared unused but is not a field"),
    ({"K": (1.0, 2.0), "t": 3.0}, ("spare", "spare"), "x: 'spare' is named twice"),
    ({"K": "12", "t": 3.0}, ("spare",), "x: field 'K' got a str, not a value or a sequence"),
    ({"K": {"a": 1.0, "b": 2.0}, "t": 3.0}, ("spare",), "x: field 'K' got a dict, not a value or a sequence"),
])
def test_by_field_names_the_field_of_each_mistake(values, unused, message):
    with pytest.raises(LayoutError, match="^" + message.replace("(", r"\(").replace(")", r"\)")):
        by_field(FIELDS, values, "x", unused=unused, fill=lambda f, i: 0.0)


def test_param_ranges_and_relations_evaluate_as_declared(paper_vehicle):
    values = {f: getattr(paper_vehicle, f) for f in ("m", "g", "J", "l", "l3", "alpha", "k", "f_min", "f_max",
                                                      "delta_max", "delta_rate_max")}
    assert first_violation(values) is None
    assert param_in_range("f_min", 0.0) and not param_in_range("m", 0.0) and not param_in_range("m", float("nan"))
    assert not param_in_range("alpha", 1.5707963267948966) and param_in_range("alpha", 1.5707963267948963)
    assert first_violation({**values, "f_max": values["f_min"]}) is next(r for r in PARAM_RELATIONS
                                                                         if r.field == "f_max")
    assert first_violation({**values, "J": (1.0, 0.1, 0.1)}).field == "J"
    assert first_violation({**values, "m": -1.0}) == ("m", 0, -1.0)


def test_a_matrix_binds_row_major_only_in_its_own_shape_and_a_0d_array_is_one_entry():
    import numpy as np

    fields = (Field("M", 6, "-", "", shape=(2, 3)), Field("t", 1, "s", ""))
    m = np.arange(6.0).reshape(2, 3)
    assert by_field(fields, {"M": m, "t": np.array(7.0)}, "x") == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 7.0]
    with pytest.raises(LayoutError, match="^x: field 'M' is 2x3, got a 3x2 matrix of values"):
        by_field(fields, {"M": m.T, "t": 7.0}, "x")
    with pytest.raises(LayoutError, match="^x: 'M' is named twice"):
        by_field((*fields, fields[0]), {"M": m, "t": 7.0}, "x")
    with pytest.raises(LayoutError, match="shape"):
        Field("M", 5, "-", "", shape=(2, 3))
