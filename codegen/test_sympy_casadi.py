import casadi as ca
import numpy as np
import pytest
import sympy as sp

from tririse.codegen.sympy_casadi import UnsupportedExpression, to_casadi

x, y, z = sp.symbols("x y z", real=True)


def _evaluate(exprs, values):
    sx = ca.SX.sym("v", 3)
    out = to_casadi([sp.Matrix(exprs)], [sp.Matrix([x, y, z])], [sx])[0]
    return np.array(ca.Function("f", [sx], [out])(values)).ravel()


@pytest.mark.parametrize("expr", [
    x**3 * y - x / (y * z), sp.sqrt(x**2 + y**2) ** 3, x ** sp.Rational(-1, 2), sp.atan2(y, -x),
    sp.sin(x) * sp.cos(y) ** 2 / sp.tan(z), sp.asin(x / 3) + sp.Rational(1, 3), sp.sec(y) - x**-2,
    sp.Abs(x - y) * sp.sign(z), sp.Min(x, y) + sp.Max(y, z), x**0.5 + sp.pi * y,
])
def test_bridge_matches_sympy_numerically(expr):
    vals = [0.7, -1.3, 2.1]
    got = _evaluate([expr], vals)[0]
    want = float(expr.subs(dict(zip((x, y, z), vals, strict=True))))
    assert got == pytest.approx(want, rel=1e-15, abs=1e-15)


def test_integer_powers_become_products_not_pow():
    sx = ca.SX.sym("v", 3)
    out = to_casadi([sp.Matrix([x**5])], [sp.Matrix([x, y, z])], [sx])[0]
    f = ca.Function("f", [sx], [out])
    ops = {f.instruction_id(k) for k in range(f.n_instructions())}
    assert ca.OP_POW not in ops and ca.OP_CONSTPOW not in ops


def test_free_symbol_is_an_error():
    with pytest.raises(UnsupportedExpression, match="free symbol"):
        _evaluate([x + sp.Symbol("w")], [1, 2, 3])


def test_unknown_function_is_an_error():
    with pytest.raises(UnsupportedExpression, match="no CasADi translation"):
        _evaluate([sp.gamma(x)], [1, 2, 3])
