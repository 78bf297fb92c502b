"""The rotor geometry the airframe declares (airframes/tricopter/geometry.py, from which derive builds Eq. (3))
is the one the oracle writes again on its own (verify/oracle/model.py), for the paper's vehicle."""
from dataclasses import asdict

import numpy as np

from tririse.airframes.tricopter.geometry import ROTORS
from tririse.core.expr import Expr, evaluate
from tririse.verify.oracle import model


def test_the_declared_geometry_is_the_oracles(paper_vehicle):
    values = asdict(paper_vehicle)
    positions = np.array([[evaluate(x, values) if isinstance(x, Expr) else x for x in r.position] for r in ROTORS])
    r, n = model.rotor_geometry(np.array(paper_vehicle.vector()), 0.3)
    np.testing.assert_allclose(positions, r, rtol=1e-15, atol=0.0)
    assert tuple(rotor.spin for rotor in ROTORS) == tuple(model.SPIN)
    # the rotor on the servo is the one whose axis the oracle tilts, about x_B (its x component stays 0)
    tilted = [i for i, axis in enumerate(n) if not np.allclose(axis, [0.0, 0.0, 1.0])]
    assert tilted == [i for i, rotor in enumerate(ROTORS) if rotor.servo_axis == 0] and n[tilted[0]][0] == 0.0
