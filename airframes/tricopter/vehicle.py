"""The tricopter's vehicle parameter files (TOML): its parameter model, loading and validation.

Schema (docs/conventions.md#parameter-file): one table ``[vehicle]`` with every field of
airframes.tricopter.tables.PARAM_FIELDS, in SI units, except the angles ``alpha_deg``, ``delta_max_deg`` and
``delta_rate_max_deg_s``, in degrees.  Every error names the file and the field.  The paper's vehicle is
paper.toml beside this module (core.paths.DEFAULT_PARAMS).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path

from tririse.core.inputs import ConfigError, FileUnit, number, read_toml, short
from tririse.core.layout import MAGNITUDE_MAX, MAGNITUDE_MIN, POSITIVE, Relation, by_field

from .tables import PARAM_FIELDS, PARAM_RANGES, first_violation


@dataclass(frozen=True)
class Vehicle:
    """Vehicle parameters in the order of tables.PARAM_FIELDS (alpha in radians)."""

    m: float
    g: float
    J: tuple[float, float, float]
    l: float
    l3: float
    alpha: float
    k: float
    f_min: float
    f_max: float
    delta_max: float
    delta_rate_max: float

    def vector(self) -> list[float]:
        """The flat run-time parameter vector (J expanded), in PARAM_FIELDS order."""
        return by_field(PARAM_FIELDS, asdict(self), "Vehicle")


_DEG = math.pi / 180.0
#: The one table of the files' units, by struct field (tri_params' in a parameter file, tri_gains' in a
#: scenario's [gains]; no field name is in both): the angles in degrees, and the keys that name their unit.
#: Any other field's key is its name, in the struct's unit.
FILE_UNITS: dict[str, FileUnit] = {
    "alpha": FileUnit("alpha_deg", "deg", _DEG), "delta_max": FileUnit("delta_max_deg", "deg", _DEG),
    "delta_rate_max": FileUnit("delta_rate_max_deg_s", "deg/s", _DEG),
    "tilt_max": FileUnit("tilt_max_deg", "deg", _DEG), "observer": FileUnit("observer_rad_s", "rad/s", 1.0),
    "motor_lead": FileUnit("motor_lead_s", "s", 1.0), "servo_lag": FileUnit("servo_lag_s", "s", 1.0),
}


def file_key(field: str) -> str:
    """The TOML key of struct field ``field`` (FILE_UNITS)."""
    return FILE_UNITS[field].key if field in FILE_UNITS else field


def file_value(field: str, x):
    """A value of struct field ``field`` as a TOML file gives it, in the struct's unit (FILE_UNITS)."""
    return x * FILE_UNITS[field].factor if field in FILE_UNITS else x


_TOML_KEY = {f.name: file_key(f.name) for f in PARAM_FIELDS}


_AXES = ("Jxx", "Jyy", "Jzz")


def _range_error(name: str, x: float) -> str:
    """Why x (in the struct's units) is outside the range of parameter field ``name``."""
    r = PARAM_RANGES.get(name, POSITIVE)
    inside = (x > 0.0 or (r.closed and x >= 0.0)) and x < r.upper
    if not inside and math.isfinite(r.upper):
        unit = FILE_UNITS.get(name)
        return f"must lie in (0, {r.upper / unit.factor:g}) {unit.unit}" if unit else f"must lie in (0, {r.upper:g})"
    if not inside:
        return "must not be negative" if r.closed else "must be positive"
    return (f"= {x:g} is outside the magnitudes [{MAGNITUDE_MIN:g}, {MAGNITUDE_MAX:g}] that float "
            "(TRI_SINGLE_PRECISION) can carry")


def vehicle_from_table(table: dict, where: str = "[vehicle]") -> Vehicle:
    """Validate one ``[vehicle]`` table; ``where`` prefixes every error message."""
    if not isinstance(table, dict):
        raise ConfigError(f"{where}: must be a table")
    unknown = sorted(set(table) - set(_TOML_KEY.values()))
    if unknown:
        raise ConfigError(f"{where}: unknown field '{unknown[0]}' (expected {', '.join(_TOML_KEY.values())})")
    values = {}
    for f in PARAM_FIELDS:
        key = _TOML_KEY[f.name]
        if key not in table:
            unit = FILE_UNITS[f.name].unit if f.name in FILE_UNITS else f.unit
            raise ConfigError(f"{where}: missing field '{key}' ({f.doc} [{unit}])")
        raw = table[key]
        if f.size == 1:
            values[f.name] = number(where, key, raw)
        else:
            if not isinstance(raw, list) or len(raw) != f.size:
                raise ConfigError(f"{where}: field '{key}' must be a list of {f.size} numbers, got {short(raw)}")
            values[f.name] = tuple(number(where, f"{key}[{i}]", x) for i, x in enumerate(raw))
    shown = dict(values)  # in the file's units, for the messages
    values = {name: file_value(name, x) for name, x in values.items()}
    # the tables' ranges and relations, which tri_controller_init checks too
    bad = first_violation(values)
    if isinstance(bad, Relation):
        raise ConfigError(f"{where}: field '{_TOML_KEY[bad.field]}' {bad.why}, got {shown[bad.field]}")
    if bad is not None:
        name, i, x = bad
        size = next(f.size for f in PARAM_FIELDS if f.name == name)
        label = f"'{_TOML_KEY[name]}'" if size == 1 else f"'{_TOML_KEY[name]}[{i}]' ({_AXES[i]})"
        raise ConfigError(f"{where}: field {label} {_range_error(name, x)}, got "
                          f"{(shown[name] if size == 1 else shown[name][i]):g}")
    return Vehicle(**values)


def load_vehicle(path: Path | str) -> Vehicle:
    """Read and validate the ``[vehicle]`` table of a TOML file."""
    path = Path(path)
    return vehicle_from_table(vehicle_table(path, read_toml(path)), where=f"{path} [vehicle]")


def vehicle_table(path: Path, data: dict, error: type[ConfigError] = ConfigError) -> dict:
    """The ``[vehicle]`` table of a parsed parameter file, which may hold no other table."""
    unknown = sorted(set(data) - {"vehicle"})
    if unknown:
        raise error(f"{path}: unknown table or key '{unknown[0]}' (a parameter file has one table, [vehicle])")
    if "vehicle" not in data:
        raise error(f"{path}: missing table [vehicle]")
    if not isinstance(data["vehicle"], dict):
        raise error(f"{path}: 'vehicle' must be the table [vehicle], got {short(data['vehicle'])}")
    return data["vehicle"]
