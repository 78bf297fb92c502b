"""Layout machinery shared by every layer, defined once: fields of a C struct or slices of a vector,
enum codes, ranges and relations, and the one layout every airframe shares, the rigid body's state.
Plain data (no sympy), so that loaders and bindings need no derivation.

An airframe's own tables (its parameter, gain, reference and command fields, codes, limits, ranges and
relations) are in its folder: airframes/tricopter/tables.py.  The state layout is the order of the
12-state vector x = [xi, xi_dot, eta, Omega] of the plant.  codegen renders the header from these
tables; verify's ctypes mirrors and the numpy oracle read them.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping
from dataclasses import dataclass

from tririse.core.expr import Expr, all_of, any_of, eq, evaluate


@dataclass(frozen=True)
class Field:
    """One field of a layout: a C-struct member or a slice of a state vector."""

    name: str
    size: int
    unit: str
    doc: str
    #: (rows, columns) of a matrix field, stored row-major; () for a vector or a scalar
    shape: tuple[int, ...] = ()

    def __post_init__(self):
        if self.shape and math.prod(self.shape) != self.size:
            raise LayoutError(f"field '{self.name}': shape {self.shape} does not hold its {self.size} entries")


# Plant state x = [xi, xi_dot, eta, Omega].
STATE_FIELDS: tuple[Field, ...] = (
    Field("xi", 3, "m", "position of the centre of mass in {I}"),
    Field("xi_dot", 3, "m/s", "velocity in {I}"),
    Field("eta", 3, "rad", "ZYX Euler angles (phi, theta, psi)"),
    Field("omega_body", 3, "rad/s", "angular velocity of {B} relative to {I}, in {B}"),
)


def layout_slices(fields: tuple[Field, ...]) -> dict[str, slice]:
    """Slice of each field in the flat vector of a layout."""
    out, start = {}, 0
    for f in fields:
        out[f.name] = slice(start, start + f.size)
        start += f.size
    return out


def layout_size(fields: tuple[Field, ...]) -> int:
    return sum(f.size for f in fields)


class LayoutError(ValueError):
    """Values given by field name that do not fit a layout; the message names the field."""


def by_field(fields: tuple[Field, ...], values: Mapping[str, object], what: str, noun: str = "value",
             unused: Collection[str] = (), fill: Callable[[Field, int], object] | None = None) -> list:
    """The entries of ``values`` (by field name: one entry for a field of size 1, else a sequence of its
    size) in the order of ``fields``: the one way a by-name table becomes a flat vector.  A field in
    ``unused`` has no value; its entries are ``fill(field, i)``.  ``what`` starts every error."""
    names = [f.name for f in fields]
    twice = sorted({n for n in names if names.count(n) > 1} | {n for n in unused if list(unused).count(n) > 1})
    if twice:
        raise LayoutError(f"{what}: '{twice[0]}' is named twice")
    for name in unused:
        if name not in names:
            raise LayoutError(f"{what}: '{name}' is declared unused but is not a field ({', '.join(names)})")
    for name in values:
        if name not in names:
            raise LayoutError(f"{what}: {noun} bound to '{name}', which is not a field ({', '.join(names)})")
    out = []
    for f in fields:
        if f.name in unused:
            if f.name in values:
                raise LayoutError(f"{what}: field '{f.name}' is declared unused but has a {noun}")
            out += [fill(f, i) for i in range(f.size)]
            continue
        if f.name not in values:
            raise LayoutError(f"{what}: field '{f.name}' has no {noun} and is not declared unused")
        out += _entries(f, values[f.name], what, noun)
    return out


def _entries(f: Field, value, what: str, noun: str) -> list:
    """The entries of one field's value: a sequence of its size (a matrix of its shape, row-major), or the one
    entry of a field of size 1."""
    if isinstance(value, (str, bytes, Mapping)):
        raise LayoutError(f"{what}: field '{f.name}' got a {type(value).__name__}, not a {noun} or a sequence")
    shape = getattr(value, "shape", None)
    if shape is not None and len(shape) == 2 and 1 not in shape and tuple(shape) != f.shape:
        # a matrix is laid out row-major: one of another shape (a transpose) would bind entries to the wrong places
        raise LayoutError(f"{what}: field '{f.name}' is {'x'.join(map(str, f.shape)) or 'a vector'}, got a "
                          f"{shape[0]}x{shape[1]} matrix of {noun}s")
    if shape is not None and len(shape) == 0 or not hasattr(value, "__len__"):
        entries = [value]  # one entry (a number, a symbol, a 0-d array)
    else:  # a tuple, list, sympy matrix (iterated row-major) or numpy array (raveled row-major)
        entries = list(value.ravel()) if hasattr(value, "ravel") else list(value)
    if len(entries) != f.size:
        raise LayoutError(f"{what}: field '{f.name}' has {f.size} entries, got {len(entries)} {noun}s")
    return entries


STATE = layout_slices(STATE_FIELDS)
N_STATE = layout_size(STATE_FIELDS)


@dataclass(frozen=True)
class Code:
    """One constant of a C enum, TRI_<name> = value, with its comment."""

    name: str
    value: int
    doc: str


@dataclass(frozen=True)
class Range:
    """The valid values of one parameter field (each entry of J alike), in the struct's units:
    0 < x (or 0 <= x with ``closed``), x < ``upper``, and a non-zero x has a magnitude within
    [MAGNITUDE_MIN, MAGNITUDE_MAX]."""

    closed: bool = False
    upper: float = math.inf

    def rule(self, x: Expr) -> Expr:
        """The range as a condition on the entry ``x``, false for NaN and +-Inf (every comparison is)."""
        upper = x < self.upper if math.isfinite(self.upper) else x <= MAGNITUDE_MAX
        inside = all_of(x >= MAGNITUDE_MIN, upper)  # the lower magnitude bound makes 0 < x strict
        return any_of(eq(x, 0.0), inside) if self.closed else inside


@dataclass(frozen=True)
class Relation:
    """A condition across the fields of a struct (core.expr): evaluated by the loaders, printed into
    tri_controller_init by codegen."""

    field: str  # the field an error names
    expr: Expr
    why: str


#: A non-zero parameter's magnitude lies in [MAGNITUDE_MIN, MAGNITUDE_MAX]: well inside the normal
#: range of float (1.2e-38 .. 3.4e38), so that both precisions of tri_params_default() compile, no
#: product of two parameters overflows a float, and no geometry underflows (l sin(alpha) = 0).
MAGNITUDE_MIN, MAGNITUDE_MAX = 1e-15, 1e15
#: The range of every parameter field a table does not name: positive.
POSITIVE = Range()


def relation_holds(rel: Relation, values: dict) -> bool:
    """Whether ``rel`` holds for the fields ``values`` (by name, in the struct's units)."""
    return bool(evaluate(rel.expr, values))
