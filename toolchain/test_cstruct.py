"""A struct rendered from one table is laid out alike by the C compiler and by ctypes: C code that
writes every member by name is read back by name, and a C declaration that strays from the table
does not compile."""
import ctypes

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tririse.toolchain.build import STRICT_FLAGS
from tririse.toolchain.cstruct import Member, declaration, header, structure
from tririse.toolchain.tools import ToolFailed, run_tool

SCALARS = (ctypes.c_double, ctypes.c_int, ctypes.c_long)
NAMES = st.lists(st.from_regex(r"[a-z][a-z0-9_]{0,8}", fullmatch=True), min_size=1, max_size=6, unique=True)


@st.composite
def tables(draw):
    inner = structure("inner_t", "a nested struct", (Member("a", ctypes.c_int), Member("b", ctypes.c_double)))
    kinds = st.one_of(st.sampled_from(SCALARS), st.integers(1, 4).map(lambda n: ctypes.c_double * n),
                      st.just(inner), st.just(ctypes.POINTER(ctypes.c_double)))
    members = []
    for name in draw(NAMES):
        kind = draw(kinds)
        members.append(Member(name, kind, "a member", const=issubclass(kind, ctypes._Pointer) and draw(st.booleans())))
    return inner, structure("table_t", "a drawn table", tuple(members))


def _fill(s) -> str:
    """C that sets member k (entry j) of table_t to 10 k + j, by name; a pointer to the address 8 k + 8."""
    lines = []
    for k, m in enumerate(s.members):
        if issubclass(m.ctype, ctypes.Array):
            lines += [f"  s->{m.name}[{j}] = {10 * k + j};" for j in range(m.ctype._length_)]
        elif issubclass(m.ctype, ctypes.Structure):
            lines += [f"  s->{m.name}.a = {10 * k};", f"  s->{m.name}.b = {10 * k + 1};"]
        elif issubclass(m.ctype, ctypes._Pointer):
            lines.append(f"  s->{m.name} = (double *)(size_t){8 * k + 8};")
        else:
            lines.append(f"  s->{m.name} = {10 * k};")
    return "void fill(table_t *s);\nvoid fill(table_t *s) {\n" + "\n".join(lines) + "\n}\n"


def _build(tmp_path, text: str):
    (tmp_path / "table.c").write_text(text)
    so = tmp_path / "table.so"
    run_tool(["gcc", *STRICT_FLAGS, "-shared", "-fPIC", tmp_path / "table.c", "-o", so])
    return ctypes.CDLL(str(so))


@settings(max_examples=25, deadline=None)
@given(table=tables())
def test_members_written_by_name_in_c_are_read_by_name_in_ctypes(tmp_path_factory, table):
    inner, s = table
    tmp = tmp_path_factory.mktemp("cstruct")
    lib = _build(tmp, header("table.h", "the test", (inner, s)) + _fill(s))
    value = s()
    lib.fill(ctypes.byref(value))
    for k, m in enumerate(s.members):
        got = getattr(value, m.name)
        if issubclass(m.ctype, ctypes.Array):
            assert list(got) == [10 * k + j for j in range(m.ctype._length_)]
        elif issubclass(m.ctype, ctypes.Structure):
            assert (got.a, got.b) == (10 * k, 10 * k + 1)
        elif issubclass(m.ctype, ctypes._Pointer):
            assert ctypes.cast(got, ctypes.c_void_p).value == 8 * k + 8
        else:
            assert got == 10 * k


def test_a_declaration_that_strays_from_the_table_does_not_compile(tmp_path):
    s = structure("pair_t", "two members", (Member("first", ctypes.c_int), Member("second", ctypes.c_double)))
    text = declaration(s)
    swapped = text.replace("  int first;\n  double second;", "  double second;\n  int first;")
    assert swapped != text
    with pytest.raises(ToolFailed, match="pair_t_at_first|pair_t_at_second"):
        _build(tmp_path, "#include <stddef.h>\n" + swapped + "\n")
