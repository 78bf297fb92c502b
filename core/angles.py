"""The Python side's one angle wrap (the attitude error of Eq. (18) in verify's oracle and sim's metrics).

derive/ and the generated C wrap with one floor, to [-pi, pi) (derive.attitude_loop.wrap_angle); this wrap is
the exact IEEE remainder, so that the oracle checks the C's wrap against one that does not round.
"""
from __future__ import annotations

import math

import numpy as np

_remainder = np.frompyfunc(math.remainder, 2, 1)


def wrap_angle(a):
    """a [rad] wrapped to [-pi, pi]: a - 2 pi k for the nearest whole k, the exact IEEE remainder (no rounding;
    pi itself stays pi).  A float for a scalar, a float array of a's shape for an array."""
    if np.ndim(a) == 0:
        return math.remainder(float(a), 2 * math.pi)
    return _remainder(np.asarray(a, dtype=float), 2 * math.pi).astype(float)
