"""Translate sympy expressions into CasADi SX graphs.

The translation walks each expression tree once, memoised on the sympy node, so subtrees that
sympy shares stay shared in the SX graph; ``casadi.cse`` then merges what is equal but was built
apart.  Integer powers become products (x**3 -> x*x*x in two multiplies, x**-1 -> 1/x) and half
powers square roots: CasADi would otherwise emit ``pow``, which is slower and less exact.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import casadi as ca
import sympy as sp

_UNARY = {
    sp.sin: ca.sin, sp.cos: ca.cos, sp.tan: ca.tan, sp.asin: ca.asin, sp.acos: ca.acos,
    sp.atan: ca.atan, sp.exp: ca.exp, sp.log: ca.log, sp.Abs: ca.fabs, sp.sign: ca.sign,
    sp.sinh: ca.sinh, sp.cosh: ca.cosh, sp.tanh: ca.tanh, sp.floor: ca.floor,
}
_RELATIONAL = {sp.StrictGreaterThan: lambda a, b: a > b, sp.GreaterThan: lambda a, b: a >= b,
               sp.StrictLessThan: lambda a, b: a < b, sp.LessThan: lambda a, b: a <= b}


class UnsupportedExpression(TypeError):
    """A sympy construct the bridge has no CasADi counterpart for."""


def _int_power(base: ca.SX, n: int) -> ca.SX:
    """base**n for integer n >= 1 by repeated squaring."""
    result, square = None, base
    while n:
        if n & 1:
            result = square if result is None else result * square
        n >>= 1
        if n:
            square = square * square
    return result


class Bridge:
    """Converts sympy expressions over the given symbols into SX, sharing one memo."""

    def __init__(self, symbol_map: Mapping[sp.Symbol, ca.SX]):
        self._memo: dict[sp.Basic, ca.SX] = dict(symbol_map)

    def __call__(self, expr: sp.Basic) -> ca.SX:
        hit = self._memo.get(expr)
        if hit is None:
            hit = self._convert(expr)
            self._memo[expr] = hit
        return hit

    def _convert(self, e: sp.Basic) -> ca.SX:
        if e.is_Number:
            if e.is_Rational:
                return ca.SX(float(e.p) / float(e.q)) if e.q != 1 else ca.SX(float(e.p))
            return ca.SX(float(e))
        if e is sp.pi:
            return ca.SX(float(sp.pi))
        if isinstance(e, sp.Symbol):
            raise UnsupportedExpression(f"free symbol {e} is not an input of the function")
        if e.is_Add:
            # a + (-c) b is built as a - c b: one subtraction instead of a negation or a multiply by -1
            plus, minus = [], []
            for a in e.args:
                coeff, rest = a.as_coeff_Mul()
                (minus if coeff.is_negative else plus).append(self(-a) if coeff.is_negative else self(a))
            out = plus[0] if plus else -minus.pop(0)
            for t in plus[1:]:
                out = out + t
            for t in minus:
                out = out - t
            return out
        if e.is_Mul:
            return self._mul(e)
        if e.is_Pow:
            return self._pow(e)
        if isinstance(e, sp.atan2):
            return ca.atan2(self(e.args[0]), self(e.args[1]))
        for fn, cafn in _UNARY.items():
            if isinstance(e, fn):
                return cafn(self(e.args[0]))
        if isinstance(e, sp.sec):
            return 1 / ca.cos(self(e.args[0]))
        if isinstance(e, sp.Piecewise):
            return self._piecewise(e.args)
        if isinstance(e, (sp.And, sp.Or)):
            return self._fold(ca.logic_and if isinstance(e, sp.And) else ca.logic_or, e.args)
        for rel, op in _RELATIONAL.items():
            if isinstance(e, rel):
                return op(self(e.lhs), self(e.rhs))
        if isinstance(e, (sp.Min, sp.Max)):
            return self._fold(ca.fmin if isinstance(e, sp.Min) else ca.fmax, e.args)
        raise UnsupportedExpression(f"no CasADi translation for {type(e).__name__}: {e}")

    def _fold(self, op, args) -> ca.SX:
        """op(op(a0, a1), a2) ... over the converted args (And, Or, Min, Max)."""
        out = self(args[0])
        for a in args[1:]:
            out = op(out, self(a))
        return out

    def _piecewise(self, pieces) -> ca.SX:
        """Nested if_else: CasADi selects one branch exactly (the other is multiplied by nothing)."""
        (value, cond), rest = pieces[0], pieces[1:]
        if cond is sp.true:
            return self(value)
        if not rest:
            raise UnsupportedExpression("Piecewise without a final (value, True) branch")
        return ca.if_else(self(cond), self(value), self._piecewise(rest))

    def _mul(self, e: sp.Mul) -> ca.SX:
        # Split into numerator and denominator factors so a*b/c is one division, not a*b*(1/c).
        num, den = [], []
        for a in e.args:
            if a.is_Pow and a.exp.is_Rational and a.exp < 0:
                den.append(self(sp.Pow(a.base, -a.exp)))
            elif a.is_Rational and a.p == 1 and a.q != 1:
                den.append(ca.SX(float(a.q)))
            else:
                num.append(self(a))
        out = num[0] if num else ca.SX(1.0)
        for n in num[1:]:
            out = out * n
        if den:
            d = den[0]
            for x in den[1:]:
                d = d * x
            out = out / d
        return out

    def _pow(self, e: sp.Pow) -> ca.SX:
        base, exp = e.args
        if exp.is_Integer:
            n = int(exp)
            if n == 0:
                return ca.SX(1.0)
            mag = _int_power(self(base), abs(n))
            return mag if n > 0 else 1 / mag
        if exp.is_Rational and exp.q == 2:
            root = ca.sqrt(self(base))
            n = int(exp.p)
            mag = root if abs(n) == 1 else root * _int_power(self(base), (abs(n) - 1) // 2)
            return mag if n > 0 else 1 / mag
        return ca.power(self(base), self(exp))


    def bind(self, symbol: sp.Symbol, value: ca.SX) -> None:
        """Let ``symbol`` stand for ``value`` in everything converted from now on."""
        if symbol in self._memo:
            raise ValueError(f"{symbol} is already an input or bound")
        self._memo[symbol] = value


def _simplified(exprs: Sequence[sp.Expr], prefix: str) -> tuple[list[tuple[sp.Symbol, sp.Expr]], list[sp.Expr]]:
    """Before CasADi's CSE: common factors pulled out of sums (sympy.factor_terms), then sympy.cse,
    which also finds the shared products and powers that CasADi's purely structural CSE misses."""
    return sp.cse([sp.factor_terms(e) for e in exprs], symbols=sp.numbered_symbols(prefix), order="none")


def to_casadi(exprs: Sequence[sp.Matrix], inputs: Sequence[sp.Matrix],
              sx_inputs: Sequence[ca.SX],
              bindings: Sequence[tuple[sp.Matrix, sp.Matrix]] = ()) -> list[ca.SX]:
    """Each sympy column ``exprs[i]`` as a dense SX column over the SX inputs.

    ``bindings`` are (symbols, expressions) pairs converted in order; each symbol then stands for
    its converted expression, so a stage used by several outputs is built once.  Every stage and
    the outputs go through ``_simplified`` first."""
    for mat, sx in zip(inputs, sx_inputs, strict=True):
        # each input matrix is a port's entries in its layout (derive.ports), as long as its SX vector
        if len(mat) != sx.numel():
            raise ValueError(f"an input of {len(mat)} symbols against an SX input of {sx.numel()} entries")
    symbol_map = {sym: sx[i] for mat, sx in zip(inputs, sx_inputs, strict=True) for i, sym in enumerate(mat)}
    bridge = Bridge(symbol_map)

    def convert(values: Sequence[sp.Expr], stage: int) -> list[ca.SX]:
        replacements, reduced = _simplified(values, f"_cse{stage}_")
        for sym, e in replacements:
            bridge.bind(sym, bridge(e))
        return [bridge(e) for e in reduced]

    for k, (symbols, values) in enumerate(bindings):
        for sym, value in zip(symbols, convert(list(values), k), strict=True):
            bridge.bind(sym, value)
    flat = convert([e for mat in exprs for e in mat], len(bindings))
    out, i = [], 0
    for mat in exprs:
        out.append(ca.densify(ca.vertcat(*flat[i:i + len(mat)])))
        i += len(mat)
    return out
