"""What every loader of an input file shares: the input errors (a command exits 2 with their message, which
names the file and the field), the one check of a number, and the reading of a TOML file.  An airframe's
own files (the tricopter's parameter files: airframes/tricopter/vehicle.py) are read through these.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

from tririse.core.files import MAX_TOML_NESTING, Unreadable, read_regular, toml_nesting, tree_depth
from tririse.core.layout import MAGNITUDE_MIN


class InputError(ValueError):
    """Input that tririse cannot use (a file, a field, an argument); the command exits 2 with the
    message, which names what is wrong."""


class ToolMissing(InputError):
    """A program or library a command needs is not installed; the message names it and its Debian package."""


class ConfigError(InputError):
    """An input file (a parameter file, a scenario) that cannot be used; the message names the field."""


@dataclass(frozen=True)
class FileUnit:
    """How a TOML file gives a struct field in a unit it names in the key: ``key`` [``unit``], ``factor`` times
    the file's value is the struct's."""

    key: str
    unit: str
    factor: float


def short(value) -> str:
    """repr(value), cut to about 40 characters for a message."""
    text = repr(value)
    return text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"


def number(where: str, key: str, value, error: type[ConfigError] = ConfigError, limit: float = math.inf,
           positive: bool = False, nonneg: bool = False) -> float:
    """A number field of a TOML file (a parameter file's, a scenario's: every loader's one check of a number):
    an int or float but not a bool, finite and within +-``limit``; with ``positive`` at least MAGNITUDE_MIN
    (so that dividing by it stays finite), with ``nonneg`` not negative.  ``error`` is the loader's error."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise error(f"{where}: field '{key}' must be a number, got {type(value).__name__} {short(value)}")
    try:
        x = float(value)
    except OverflowError:  # an integer too large for a float
        x = math.inf
    if not (math.isfinite(x) and abs(x) <= limit):
        bound = "be finite" if math.isinf(limit) else f"lie within +-{limit:g}"
        raise error(f"{where}: field '{key}' must {bound}, got {short(value)}")
    if positive and x <= 0:
        raise error(f"{where}: field '{key}' must be positive, got {value}")
    if positive and x < MAGNITUDE_MIN:
        raise error(f"{where}: field '{key}' must be at least {MAGNITUDE_MIN:g}, got {value}")
    if nonneg and x < 0:
        raise error(f"{where}: field '{key}' must not be negative, got {value}")
    return x


def read_toml(path: Path, error: type[ConfigError] = ConfigError) -> dict:
    """The parsed file; ``error`` names the file when it cannot be read (core.files.read_regular: a
    regular file of at most MAX_FILE_BYTES), is not UTF-8 TOML, or nests deeper than MAX_TOML_NESTING."""
    path = Path(path)
    try:
        raw = read_regular(path)
    except Unreadable as exc:
        raise error(str(exc)) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise error(f"{path}: not UTF-8 text (byte {exc.start}); TOML files are UTF-8") from None
    too_deep = error(f"{path}: arrays, tables or dotted keys nest deeper than {MAX_TOML_NESTING} levels, "
                     "the most tririse reads")
    if toml_nesting(text) > MAX_TOML_NESTING:
        raise too_deep
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML: {exc}") from None
    except RecursionError:  # what the scan above did not count, should tomllib recurse on it
        raise too_deep from None
    if tree_depth(data) > MAX_TOML_NESTING:
        raise too_deep
    return data
