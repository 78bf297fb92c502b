"""core.angles: the exact wrap to [-pi, pi]."""
import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from tririse.core.angles import wrap_angle

angles = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


@given(angles)
def test_the_wrap_lies_in_minus_pi_to_pi_and_differs_by_whole_turns(a):
    w = wrap_angle(a)
    assert isinstance(w, float) and -math.pi <= w <= math.pi
    turns = (a - w) / (2 * math.pi)
    assert abs(turns - round(turns)) <= 1e-9 * max(1.0, abs(turns))


@given(st.floats(min_value=-math.pi, max_value=math.pi))
def test_an_angle_already_within_is_returned_to_the_bit(a):
    assert wrap_angle(a) == a


def test_an_array_wraps_entry_by_entry_like_the_scalar():
    a = np.array([[3.5, -3.5], [2 * math.pi, 7.0]])
    w = wrap_angle(a)
    assert w.shape == a.shape and w.dtype == float
    assert all(w[i, j] == wrap_angle(float(a[i, j])) for i in range(2) for j in range(2))
