"""Named ports of the generated functions (derive.model.FunctionSpec): each argument declared once, with
its C name and type, its fields, the sympy symbols (an input) or expressions (an output) bound to each
field BY NAME, and its units.

A struct port's fields are a layout table (core.layout, airframes.tricopter.tables); its entries are laid
out in that table's order from the names, never by zipping a flat matrix against the fields, so that a
field without a symbol, a symbol without a field or a wrong size stops generation with an error naming
the field (core.layout.LayoutError).
A struct field no generated expression reads (only the hand-written C of the template does) is declared
``unused`` and stands in the port as placeholder symbols.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import sympy as sp

from tririse.core.layout import Field, by_field, layout_size


@dataclass(frozen=True, eq=False)
class Port:
    """One argument of a generated C function after ``const tri_params *p``."""

    name: str  # the C argument's name
    unit: str
    doc: str
    fields: tuple[Field, ...]  # a struct's layout, or the one field of an array or scalar
    #: the symbols (input) or expressions (output) of every entry, in the order of ``fields``
    entries: sp.Matrix
    struct: str = ""  # the C struct type of a struct port (a pointer to it), else "" (tri_real array, scalar)
    scalar: bool = False  # passed by value (input) or through a pointer (output) in C
    unused: tuple[str, ...] = ()  # struct fields the generated body never reads

    @property
    def size(self) -> int:
        return layout_size(self.fields)


def _entries(name: str, ctype: str, fields, bound: Mapping[str, object], noun: str, unused=()) -> sp.Matrix:
    return sp.Matrix(by_field(fields, bound, f"{ctype} {name}", noun, unused,
                              fill=lambda f, i: sp.Symbol(f"{name}.{f.name}[{i}]", real=True)))


def struct_input(name: str, ctype: str, fields: tuple[Field, ...], doc: str, symbols: Mapping[str, object],
                 unused: tuple[str, ...] = ()) -> Port:
    """``const <ctype> *name``: ``symbols`` by field name (a symbol, or a matrix of the field's size)."""
    return Port(name, "SI", doc, fields, _entries(name, ctype, fields, symbols, "symbol", unused),
                struct=ctype, unused=tuple(unused))


def struct_output(name: str, ctype: str, fields: tuple[Field, ...], doc: str, exprs: Mapping[str, object]) -> Port:
    """``<ctype> *name``, every tri_real member written: ``exprs`` by field name."""
    return Port(name, "SI", doc, fields, _entries(name, ctype, fields, exprs, "expression"), struct=ctype)


def layout_array(name: str, fields: tuple[Field, ...], doc: str, exprs: Mapping[str, object]) -> Port:
    """``tri_real name[n]`` laid out by a layout table (each field at its offset, as the C's enum of it names
    them), every entry written: ``exprs`` by field name."""
    return Port(name, "SI", doc, fields, _entries(name, "tri_real", fields, exprs, "expression"))


def layout_input(name: str, fields: tuple[Field, ...], doc: str, symbols: Mapping[str, object]) -> Port:
    """``const tri_real name[n]`` laid out by a layout table: ``symbols`` by field name."""
    return Port(name, "SI", doc, fields, _entries(name, "tri_real", fields, symbols, "symbol"))


def array(name: str, unit: str, doc: str, values) -> Port:
    """``tri_real name[n]``: ``values`` a matrix (flattened row-major) of symbols or expressions."""
    entries = sp.Matrix(list(values))
    return Port(name, unit, doc, (Field(name, len(entries), unit, doc),), entries)


def scalar(name: str, unit: str, doc: str, value: sp.Expr) -> Port:
    """``tri_real name`` (an input) or ``tri_real *name`` (an output)."""
    return Port(name, unit, doc, (Field(name, 1, unit, doc),), sp.Matrix([value]), scalar=True)
