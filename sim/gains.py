"""A scenario's [gains]: the law, the outer loop's K_xi (given, or placed from its poles, Eq. (29)),
the RISE gains and the extensions' gains, checked as tri_controller_init checks them."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from tririse.airframes.tricopter.tables import (
    GAIN_DEFAULTS,
    GAIN_FIELDS,
    GAIN_SIZES,
    LAW_NAMES,
    PAPER_GAINS,
    SWITCH_GAINS,
    gain_violation,
)
from tririse.airframes.tricopter.vehicle import file_key, file_value
from tririse.core.inputs import short

from .fields import ScenarioError, get_table, number, vector

#: The tri_gains fields of the extensions beyond the paper (every field but PAPER_GAINS), each defaulting to
#: tri_gains_default()'s; their [gains] keys and units are airframes.tricopter.vehicle.FILE_UNITS'.
EXTENSION_GAINS = tuple(f.name for f in GAIN_FIELDS if f.name not in PAPER_GAINS)


def place_position_poles(poles) -> np.ndarray:
    """K_xi = [diag(kp), diag(kd)] giving each axis of (27) with (29), e_ddot = -kd e_dot - kp e,
    the closed-loop poles (p1, p2): kp = p1 p2, kd = -(p1 + p2)."""
    poles = np.asarray(poles, float)
    return np.hstack([np.diag(poles[:, 0] * poles[:, 1]), np.diag(-(poles[:, 0] + poles[:, 1]))])


def outer_loop_eigenvalues(K_xi: np.ndarray) -> np.ndarray:
    """Eigenvalues of A_xi = A1 - B1 K_xi, Eq. (29): Hurwitz when all real parts are negative."""
    A1 = np.zeros((6, 6))
    A1[0:3, 3:6] = np.eye(3)
    B1 = np.vstack([np.zeros((3, 3)), np.eye(3)])
    return np.linalg.eigvals(A1 - B1 @ K_xi)


def _extension_gains(where: str, gains: dict) -> dict:
    """The extensions' gains of a [gains] table, tri_gains_default()'s where absent, checked as
    tri_controller_init checks them (airframes.tricopter.tables.GAIN_RELATIONS)."""
    out = {}
    for name in EXTENSION_GAINS:
        n, key = GAIN_SIZES[name], file_key(name)
        if name in SWITCH_GAINS:
            value = gains.get(key, bool(GAIN_DEFAULTS[name][0]))
            if not isinstance(value, bool):
                raise ScenarioError(f"{where}: field '{key}' must be true or false, got {short(value)}")
            out[name] = np.array([float(value)])
        elif n == 1:
            out[name] = np.array([file_value(name, number(where, key, gains[key])) if key in gains
                                  else GAIN_DEFAULTS[name][0]])
        else:
            out[name] = file_value(name, vector(where, gains, key, n, default=GAIN_DEFAULTS[name]))
    broken = gain_violation({k: list(v) if v.size > 1 else float(v[0]) for k, v in out.items()})
    if broken is not None:
        raise ScenarioError(f"{where}: field '{file_key(broken.field)}' {broken.why}")
    return out


#: The RISE gains' keys before they were named for the paper's alpha_eta, beta_eta and h_eta (alpha is the
#: arm angle of tri_params): a file that still uses one is refused, naming the new key.
RENAMED_GAINS = {"alpha": "alpha_eta", "beta": "beta_eta", "h": "h_eta"}


def load_gains(path: Path, data: dict) -> dict:
    """The [gains] table as the Scenario's fields of the same names: law (its code), K_xi, alpha_eta, beta_eta,
    k_s, h_eta and the extensions'."""
    where = f"{path} [gains]"
    if isinstance(data.get("gains"), dict) and (old := sorted(set(data["gains"]) & set(RENAMED_GAINS))):
        raise ScenarioError(f"{where}: field '{old[0]}' is now called '{RENAMED_GAINS[old[0]]}' (the paper's "
                            f"{RENAMED_GAINS[old[0]]}; rename the key)")
    gains = get_table(str(path), data, "gains", ("law", "position_poles", "K_xi", "alpha_eta", "beta_eta", "k_s",
                                                 "h_eta", *map(file_key, EXTENSION_GAINS)))
    law = gains.get("law", "rise")
    if not isinstance(law, str) or law not in LAW_NAMES:
        raise ScenarioError(f"{where}: field 'law' must be one of {', '.join(LAW_NAMES)}, got {short(law)}")
    K_xi = _outer_loop_gain(where, gains)
    eig = outer_loop_eigenvalues(K_xi)
    if not np.all(eig.real < 0):
        raise ScenarioError(f"{where}: A1 - B1 K_xi is not Hurwitz (Eq. 29): eigenvalues {np.round(eig, 4)}")
    extensions = _extension_gains(where, gains)
    return {"law": LAW_NAMES[law], "K_xi": K_xi, "alpha_eta": vector(where, gains, "alpha_eta", 3, positive=True),
            "beta_eta": vector(where, gains, "beta_eta", 3, positive=True),
            "k_s": vector(where, gains, "k_s", 3, positive=True),
            "h_eta": vector(where, gains, "h_eta", 3, nonneg=True), "extensions": extensions}


def _outer_loop_gain(where: str, gains: dict) -> np.ndarray:
    """K_xi (3, 6), given as K_xi or placed from position_poles (exactly one of them)."""
    if ("K_xi" in gains) == ("position_poles" in gains):
        raise ScenarioError(f"{where}: give exactly one of 'K_xi' (3 rows of 6) or 'position_poles' (3 pairs)")
    if "K_xi" in gains:
        rows = gains["K_xi"]
        if not isinstance(rows, list) or len(rows) != 3:
            raise ScenarioError(f"{where}: field 'K_xi' must be 3 rows of 6 numbers")
        return np.array([vector(where, {f"K_xi[{i}]": r}, f"K_xi[{i}]", 6) for i, r in enumerate(rows)])
    pairs = gains["position_poles"]
    if not isinstance(pairs, list) or len(pairs) != 3:
        raise ScenarioError(f"{where}: field 'position_poles' must be 3 pairs [p1, p2] (x, y, z axes)")
    return place_position_poles([vector(where, {f"position_poles[{i}]": p}, f"position_poles[{i}]", 2)
                                 for i, p in enumerate(pairs)])
