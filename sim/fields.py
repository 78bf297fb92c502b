"""The checks of a scenario's TOML values, shared by the loaders of its tables (sim/scenario.py and
the modules beside it): each error names the file, the table and the field."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from tririse.core import inputs
from tririse.core.inputs import ConfigError, short
from tririse.core.layout import MAGNITUDE_MAX


class ScenarioError(ConfigError):
    """A scenario file that cannot be run; the message names the table and field."""


def number(where, key, value, positive=False, nonneg=False) -> float:
    """core.inputs.number for a scenario: within +-MAGNITUDE_MAX, so that products of a few stay finite."""
    return inputs.number(where, key, value, ScenarioError, MAGNITUDE_MAX, positive=positive, nonneg=nonneg)


def vector(where, table, key, n, default=None, **kw) -> np.ndarray:
    if key not in table:
        if default is None:
            raise ScenarioError(f"{where}: missing field '{key}' (a list of {n} numbers)")
        return np.array(default, float)
    raw = table[key]
    if not isinstance(raw, list) or len(raw) != n:
        raise ScenarioError(f"{where}: field '{key}' must be a list of {n} numbers, got {short(raw)}")
    return np.array([number(where, f"{key}[{i}]", x, **kw) for i, x in enumerate(raw)])


def get_table(where, data, key, allowed) -> dict:
    table = data.get(key)
    if not isinstance(table, dict):
        raise ScenarioError(f"{where}: missing table [{key}]")
    unknown = sorted(set(table) - set(allowed)) if allowed is not None else []
    if unknown:
        raise ScenarioError(f"{where} [{key}]: unknown field '{unknown[0]}' (expected {', '.join(allowed)})")
    return table


def optional_table(path: Path, data: dict, key: str, allowed) -> tuple[str, dict]:
    """(where, table) of an optional table; an absent one is empty."""
    return f"{path} [{key}]", (get_table(str(path), data, key, allowed) if key in data else {})


def count(where: str, key: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ScenarioError(f"{where}: field '{key}' must be a whole number >= 0, got {short(value)}")
    if value > MAGNITUDE_MAX:
        raise ScenarioError(f"{where}: field '{key}' must lie within +-{MAGNITUDE_MAX:g}, got {short(value)}")
    return value


def choice(where: str, entry: dict, key: str, options: dict, allowed=(), what: str = "") -> int:
    """entry[key] as its code in ``options``, after checking that entry has only the fields ``allowed``."""
    unknown = sorted(set(entry) - set(allowed)) if allowed else []
    if unknown:
        raise ScenarioError(f"{where}: unknown field '{unknown[0]}'{what} (expected {', '.join(allowed)})")
    value = entry.get(key)
    if not isinstance(value, str) or value not in options:
        raise ScenarioError(f"{where}: field '{key}' must be one of {', '.join(options)}, got {short(value)}")
    return options[value]


def resolved(where: str, path: Path, name: str) -> Path:
    """The file ``name`` names, relative to the folder of ``path``."""
    try:
        return (path.parent / name).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # a symlink loop, a NUL byte
        raise ScenarioError(f"{where}: field 'from' = {short(name)} is not a usable path: {exc}") from None
