"""C structs shared by a C harness and its ctypes caller, from one table.  The ctypes Structure is built
from the table and the C declaration rendered from that Structure, with a compile-time check that the
C compiler puts every member at the offset ctypes uses; so the caller fills members by name, never by
position, and a disagreement of the two layouts stops the build instead of corrupting a run."""
from __future__ import annotations

import ctypes
import dataclasses
from dataclasses import dataclass

#: The C name of each scalar ctypes type a table may use.
_C_NAMES = {ctypes.c_double: "double", ctypes.c_int: "int", ctypes.c_long: "long"}
#: The ctypes type of a dataclass field, by its annotation.
_FIELD_TYPES = {"float": ctypes.c_double, "int": ctypes.c_int}


@dataclass(frozen=True)
class Member:
    """One member: its name, ctypes type (a scalar of _C_NAMES, an array, a pointer or another table's
    Structure), what it holds (with its unit), and, for a pointer, whether the callee only reads it."""

    name: str
    ctype: type
    doc: str = ""
    const: bool = False


def structure(name: str, doc: str, members: tuple[Member, ...]) -> type[ctypes.Structure]:
    """The ctypes Structure of a table; it keeps the table (``members``) for ``declaration``."""
    return type(name, (ctypes.Structure,), {"_fields_": [(m.name, m.ctype) for m in members], "__doc__": doc,
                                            "members": members})


def from_dataclass(cls, name: str) -> type[ctypes.Structure]:
    """The Structure whose members are the fields of the dataclass ``cls`` (float: double, int: int), by name."""
    def ctype(f):
        key = f.type if isinstance(f.type, str) else f.type.__name__
        if key not in _FIELD_TYPES:
            raise TypeError(f"{cls.__name__}.{f.name}: a {key} has no C type here (float or int)")
        return _FIELD_TYPES[key]

    return structure(name, f"The fields of {cls.__module__}.{cls.__qualname__}, by name.",
                     tuple(Member(f.name, ctype(f)) for f in dataclasses.fields(cls)))


def _c_type(t: type) -> str:
    if t in _C_NAMES:
        return _C_NAMES[t]
    if isinstance(t, type) and issubclass(t, ctypes.Structure):
        return t.__name__
    if isinstance(t, type) and issubclass(t, ctypes._Pointer):
        return f"{_c_type(t._type_)} *"
    raise TypeError(f"{t} has no C type here")


def _member(m: Member) -> str:
    if issubclass(m.ctype, ctypes.Array):
        text = f"{_c_type(m.ctype._type_)} {m.name}[{m.ctype._length_}];"
    else:
        ctype = _c_type(m.ctype)
        if m.const and not ctype.endswith("*"):
            raise TypeError(f"{m.name}: only a pointer member is const (the callee reads what it points to)")
        text = f"{'const ' if m.const else ''}{ctype}{'' if ctype.endswith('*') else ' '}{m.name};"
    return f"  {text}" + (f" /* {m.doc} */" if m.doc else "")


def declaration(s: type[ctypes.Structure]) -> str:
    """``typedef struct <name> {...} <name>;`` of a table's Structure, and one typedef per member that
    does not compile unless the C compiler lays the member where ctypes does (C99 has no static_assert)."""
    checks = [f"typedef char {s.__name__}_size[sizeof({s.__name__}) == {ctypes.sizeof(s)} ? 1 : -1];"]
    checks += [f"typedef char {s.__name__}_at_{m.name}[offsetof({s.__name__}, {m.name}) == "
               f"{getattr(s, m.name).offset} ? 1 : -1];" for m in s.members]
    return "\n".join([f"/* {s.__doc__} */", f"typedef struct {s.__name__} {{", *map(_member, s.members),
                      f"}} {s.__name__};", *checks])


def header(name: str, writer: str, structs) -> str:
    """A header declaring ``structs`` in order (a struct before those that hold it), written by ``writer``."""
    guard = name.upper().replace(".", "_")
    return "\n\n".join([f"/* {name}: rendered by {writer} (toolchain.cstruct); do not edit. */\n"
                        f"#ifndef {guard}\n#define {guard}\n#include <stddef.h>",
                        *map(declaration, structs), f"#endif /* {guard} */\n"])
