import casadi as ca
import pytest

from tririse.codegen.c_printer import Port, UnsupportedOperation, c_literal, print_body


def test_literals_round_trip_the_double_exactly():
    for v in (0.1, 1 / 3, 9.81, 1e-300, 2.0**-1074, 123456789.123456789):
        text = c_literal(v)
        assert float(text.replace("TRI_C(", "").rstrip(")")) == v
    assert c_literal(-2.5) == "(-TRI_C(2.5))"


def test_non_finite_literal_is_an_error():
    with pytest.raises(ValueError, match="non-finite"):
        c_literal(float("nan"))


def test_body_declares_only_used_registers_and_writes_every_output():
    x = ca.SX.sym("x", 2)
    f = ca.Function("f", [x], [ca.vertcat(ca.sin(x[0]) * x[1], 0)])
    body = print_body(f, [Port(["in[0]", "in[1]"])], [Port(["out[0]", "out[1]"])])
    text = "\n".join(body.lines)
    assert "TRI_SIN(" in text and "out[0] = " in text and "out[1] = " in text
    assert "sin(" not in text.replace("TRI_SIN(", "")


def test_unsupported_operation_names_itself():
    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [ca.erf(x)])
    with pytest.raises(UnsupportedOperation, match="OP_ERF"):
        print_body(f, [Port(["in"])], [Port(["out"])])


def test_every_math_macro_the_printer_uses_is_defined_by_the_template():
    import re

    from tririse.codegen.c_printer import _OPS, MATH_FUNCTIONS

    used = {m.lower() for t in _OPS.values() for m in re.findall(r"TRI_([A-Z0-9]+)\(", t)} - {"c"}
    assert used <= set(MATH_FUNCTIONS), used - set(MATH_FUNCTIONS)


# --- core.expr conditions: the printed C and core.expr.evaluate decide alike -------------------------------
def _conditions():
    """Every condition airframes.tricopter.tables declares: (name, offset of its layout in a row, layout, expr).
    A row is a params vector, then a gains vector; a rule's Var(field) reads the field's first entry."""
    from tririse.airframes.tricopter import tables
    from tririse.core import layout

    gains = layout.layout_size(tables.PARAM_FIELDS)
    out = [(f"param_rule_{n}", 0, tables.PARAM_FIELDS, e) for n, e in tables.PARAM_RULES.items()]
    out += [(f"gain_rule_{n}", gains, tables.GAIN_FIELDS, e) for n, e in tables.GAIN_RULES.items()]
    out += [(f"param_relation_{r.field}", 0, tables.PARAM_FIELDS, r.expr) for r in tables.PARAM_RELATIONS]
    out += [(f"gain_relation_{r.field}", gains, tables.GAIN_FIELDS, r.expr) for r in tables.GAIN_RELATIONS]
    return out


def _row_size():
    from tririse.airframes.tricopter.tables import GAIN_FIELDS, PARAM_FIELDS
    from tririse.core.layout import layout_size

    return layout_size(PARAM_FIELDS) + layout_size(GAIN_FIELDS)


@pytest.fixture(scope="module")
def condition_program(tmp_path_factory):
    """A C program that reads rows of doubles from stdin and prints, per row, 0 or 1 for each condition of
    _conditions() as codegen.c_printer.c_condition prints it."""
    import shutil
    import subprocess

    from tririse.codegen.c_printer import c_condition
    from tririse.core.layout import layout_slices

    gcc = shutil.which("gcc")
    if gcc is None:
        pytest.skip("gcc is not installed")
    checks = []
    for name, start, fields, e in _conditions():
        at = layout_slices(fields)
        text = c_condition(e, lambda v, start=start, at=at: f"v[{start + at[v.name].start + (v.index or 0)}]")
        checks.append(f"    putchar(({text}) ? '1' : '0'); /* {name} */")
    src = "\n".join(["#include <math.h>", "#include <stdio.h>", "#define TRI_C(x) x", "#define TRI_SIN sin",
                     "#define TRI_COS cos", "int main(void) {", f"  double v[{_row_size()}];",
                     "  while (fread(v, sizeof v, 1, stdin) == 1) {", *checks, "    putchar('\\n');", "  }",
                     "  return 0;", "}", ""])
    folder = tmp_path_factory.mktemp("conditions")
    (folder / "conditions.c").write_text(src)
    exe = folder / "conditions"
    subprocess.run([gcc, "-std=c99", "-O0", "-Wall", "-Wextra", "-Werror", str(folder / "conditions.c"), "-lm",
                    "-o", str(exe)], check=True, capture_output=True, text=True)
    return exe


#: Entries on and around every bound the conditions use, and beyond them.
_EDGES = (0.0, -0.0, 1e-15, 1e-16, 1e15, 2e15, 0.001, 0.0009, 0.0001, 1.0, 1.0000000000000002, 1000.0, 10000.0,
          1.5707963267948966, 1.5707963267948968, 0.5, 2.0, 3.0, -1.0, float("nan"), float("inf"), float("-inf"))


def test_printed_conditions_decide_as_the_evaluator(condition_program):
    """For rows whose entries sit on and around the bounds, and random ones, the compiled C of each
    condition of airframes.tricopter.tables (through c_condition) and core.expr.evaluate give the same answer."""
    import struct
    import subprocess

    from hypothesis import given, settings
    from hypothesis import strategies as st

    from tririse.core.expr import evaluate
    from tririse.core.layout import layout_slices

    n = _row_size()
    entry = st.one_of(st.sampled_from(_EDGES), st.floats(0.0, 4.0), st.floats(allow_nan=True, allow_infinity=True))

    @settings(max_examples=40, deadline=None)
    @given(st.lists(st.lists(entry, min_size=n, max_size=n), min_size=1, max_size=50))
    def check(rows):
        out = subprocess.run([str(condition_program)], input=b"".join(struct.pack(f"<{n}d", *r) for r in rows),
                             capture_output=True, check=True).stdout.decode().split()
        for row, bits in zip(rows, out, strict=True):
            for (name, start, fields, e), bit in zip(_conditions(), bits, strict=True):
                at = layout_slices(fields)
                by_name = {f.name: row[start + at[f.name].start] if f.size == 1 or "_rule_" in name
                           else row[start + at[f.name].start:start + at[f.name].stop] for f in fields}
                assert bool(evaluate(e, by_name)) == (bit == "1"), (name, row)

    check()


def test_conditions_print_the_grouping_of_the_tree():
    from tririse.codegen.c_printer import c_condition
    from tririse.core.expr import Var, all_of, any_of, eq, isfinite, sin

    x, y, z = Var("x"), Var("y"), Var("z", 1)
    name = lambda v: v.name + ("" if v.index is None else f"[{v.index}]")  # noqa: E731
    assert c_condition(x - (y - z), name) == "x - (y - z[1])"
    assert c_condition(x - y - z, name) == "x - y - z[1]"
    assert c_condition(x / (y * 2.0), name) == "x / (y * TRI_C(2.0))"
    assert c_condition((x + y) * -1.5 <= sin(x), name) == "(x + y) * (-TRI_C(1.5)) <= TRI_SIN(x)"
    assert c_condition(any_of(eq(x, 0.0), all_of(x >= 1e-15, isfinite(y))), name) == \
        "x == TRI_C(0.0) || (x >= TRI_C(1e-15) && isfinite(y))"
    assert c_condition(all_of(any_of(x > 0.0, y > 0.0), z < 1.0), name) == \
        "(x > TRI_C(0.0) || y > TRI_C(0.0)) && z[1] < TRI_C(1.0)"
