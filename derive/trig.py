"""Exact zero test for trigonometric rational expressions.

``sympy.simplify`` is a heuristic: it may fail to find zero, and it is slow on 3x3 matrices of
products of sines.  The identities this project checks are rational functions of sin and cos of
the Euler angles, for which there is a decision procedure: write every sin(a) as s_a and cos(a)
as c_a, clear denominators, and reduce the numerator modulo s_a^2 + c_a^2 - 1 in s_a.  The
remainder A(c_a) + B(c_a) s_a vanishes on the unit circle exactly when A = B = 0 as polynomials
(replace s_a by -s_a to separate them), so the expression is identically zero exactly when the
fully reduced remainder is the zero polynomial.
"""
from __future__ import annotations

from collections.abc import Iterable

import sympy as sp

_TRIG = (sp.sin, sp.cos, sp.tan, sp.sec, sp.csc, sp.cot)


def _to_polynomial_form(expr: sp.Expr, angles: Iterable[sp.Symbol], expand: bool = True):
    """expr with sin(a), cos(a) (and tan, sec, csc, cot) of each angle a replaced by symbols s_a, c_a,
    after expand_trig (or, with expand=False, as given: the caller has expanded it), and the
    (a, s_a, c_a) triples."""
    subs, circle = {}, []
    for a in angles:
        s, c = sp.Dummy(f"s_{a}"), sp.Dummy(f"c_{a}")
        subs.update({sp.sin(a): s, sp.cos(a): c, sp.tan(a): s / c, sp.sec(a): 1 / c,
                     sp.csc(a): 1 / s, sp.cot(a): c / s})
        circle.append((a, s, c))
    if expand:
        return sp.expand_trig(sp.sympify(expr)).subs(subs), circle
    return sp.sympify(expr).xreplace(subs), circle


def _reduce_on_circle(poly: sp.Expr, circle) -> sp.Expr:
    out = sp.expand(poly)
    for _, s, c in circle:
        out = sp.expand(sp.rem(out, s**2 + c**2 - 1, s))
    return out


def trig_reduce(expr: sp.Expr, angles: Iterable[sp.Symbol]) -> sp.Expr:
    """A canonical form of a trigonometric rational expression: numerator and denominator
    reduced to degree < 2 in every sin(a), then factored.  Much faster than ``trigsimp``."""
    rational, circle = _to_polynomial_form(expr, tuple(angles))
    num, den = sp.fraction(sp.together(rational))
    num, den = _reduce_on_circle(num, circle), _reduce_on_circle(den, circle)
    back = {s: sp.sin(a) for a, s, _ in circle} | {c: sp.cos(a) for a, _, c in circle}
    return sp.factor_terms(sp.cancel(num / den)).subs(back)


def is_identically_zero(expr: sp.Expr, angles: Iterable[sp.Symbol]) -> bool:
    """True when ``expr`` is zero for every value of its symbols (where it is defined).

    ``angles`` are the symbols that appear inside sin, cos, tan or sec; every other symbol is
    treated as an independent variable.  The same decision procedure as ``trig_reduce``, in
    sympy's polynomial arithmetic: the numerator as a polynomial over QQ in every s_a, c_a and the
    other symbols, divided by s_a^2 + c_a^2 - 1 with s_a as the main variable, angle by angle
    (about 2.5 times faster than expanding expressions, which the canonical form needs).
    """
    angles = tuple(angles)
    expr = sp.sympify(expr)
    if any(not f.args[0].is_Symbol for f in expr.atoms(*_TRIG)):
        expr = sp.expand_trig(expr)  # sin(2a), sin(a + b): to functions of single angles first
    rational, circle = _to_polynomial_form(expr, angles, expand=False)
    numerator, _ = sp.fraction(sp.together(rational))
    # what is left of functions (cos(delta) of a symbol that is not an angle) is one more variable
    numerator = numerator.xreplace({f: sp.Dummy() for f in numerator.atoms(sp.Function)})
    if not numerator.free_symbols:
        return sp.expand(numerator) == 0
    others = sorted(numerator.free_symbols - {g for _, s, c in circle for g in (s, c)}, key=sp.default_sort_key)
    poly = None
    for _, s, c in circle:
        main = [s, c, *(g for _, s2, c2 in circle for g in (s2, c2) if s2 != s), *others]  # rem divides in main[0]
        poly = sp.Poly(numerator if poly is None else poly.as_expr(), *main).rem(sp.Poly(s**2 + c**2 - 1, *main))
    return (sp.Poly(numerator, *others) if poly is None else poly).is_zero


def matrix_is_identically_zero(mat: sp.Matrix, angles: Iterable[sp.Symbol]) -> bool:
    angles = tuple(angles)
    return all(is_identically_zero(e, angles) for e in mat)
