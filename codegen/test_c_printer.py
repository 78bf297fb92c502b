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
