"""A small expression tree for the conditions core.layout and the airframes' tables declare (parameter relations,
range rules): built with Python operators, evaluated here, printed as C by codegen.c_printer.c_condition.

Not sympy: core is imported by every command at start, and sympy would add 0.3 s to each (0.017 s for
core.layout with this tree; ``python -X importtime``).  The tree keeps the order of operations as written,
so that the evaluation here and the printed C round alike, operation by operation.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass


class Expr:
    """A node.  Arithmetic (+ - * /) and comparisons (< <= > >=) build new nodes; == is structural
    equality of trees, so an equation is ``eq(a, b)``, a conjunction ``all_of``, a disjunction ``any_of``."""

    __slots__ = ()

    def __add__(self, other): return Binary("+", self, _wrap(other))
    def __radd__(self, other): return Binary("+", _wrap(other), self)
    def __sub__(self, other): return Binary("-", self, _wrap(other))
    def __rsub__(self, other): return Binary("-", _wrap(other), self)
    def __mul__(self, other): return Binary("*", self, _wrap(other))
    def __rmul__(self, other): return Binary("*", _wrap(other), self)
    def __truediv__(self, other): return Binary("/", self, _wrap(other))
    def __rtruediv__(self, other): return Binary("/", _wrap(other), self)
    def __lt__(self, other): return Compare("<", self, _wrap(other))
    def __le__(self, other): return Compare("<=", self, _wrap(other))
    def __gt__(self, other): return Compare(">", self, _wrap(other))
    def __ge__(self, other): return Compare(">=", self, _wrap(other))

    def __bool__(self):
        # `a < b < c` and `x and y` would silently drop a term
        raise TypeError("an expression has no truth value: use all_of, any_of or evaluate")


def _wrap(x) -> Expr:
    if isinstance(x, Expr):
        return x
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"not a number or an expression: {x!r}")
    return Const(float(x))


@dataclass(frozen=True, eq=True)
class Const(Expr):
    value: float


@dataclass(frozen=True, eq=True)
class Var(Expr):
    """Field ``name`` of a struct, or its entry ``index``."""

    name: str
    index: int | None = None


@dataclass(frozen=True, eq=True)
class Call(Expr):
    """A function of FUNCTIONS applied to one argument."""

    fn: str
    arg: Expr


@dataclass(frozen=True, eq=True)
class Binary(Expr):
    op: str  # + - * /
    left: Expr
    right: Expr


@dataclass(frozen=True, eq=True)
class Compare(Expr):
    op: str  # < <= > >= ==
    left: Expr
    right: Expr


@dataclass(frozen=True, eq=True)
class Logic(Expr):
    """All (``op`` "and") or any (``op`` "or") of ``terms``, evaluated left to right, stopping at the
    first that decides (as C's && and || do)."""

    op: str
    terms: tuple[Expr, ...]


def _ieee_divide(a: float, b: float) -> float:
    """a / b as C computes it in IEEE 754 (Python raises on b = 0)."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _total(fn):
    """``fn`` returning NaN where math raises (sin(inf)), as C's libm does."""
    def call(x: float) -> float:
        try:
            return fn(x)
        except ValueError:
            return math.nan
    return call


#: The functions a condition may call, with their Python meaning.
FUNCTIONS = {"sin": _total(math.sin), "cos": _total(math.cos), "isfinite": math.isfinite}
_ARITHMETIC = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, "/": _ieee_divide}
_COMPARE = {"<": lambda a, b: a < b, "<=": lambda a, b: a <= b, ">": lambda a, b: a > b,
            ">=": lambda a, b: a >= b, "==": lambda a, b: a == b}


def sin(x) -> Call:
    return Call("sin", _wrap(x))


def cos(x) -> Call:
    return Call("cos", _wrap(x))


def isfinite(x) -> Call:
    return Call("isfinite", _wrap(x))


def eq(a, b) -> Compare:
    return Compare("==", _wrap(a), _wrap(b))


def _logic(op: str, terms) -> Logic:
    flat = []
    for t in map(_wrap, terms):
        flat += t.terms if isinstance(t, Logic) and t.op == op else [t]
    if not flat:
        raise ValueError(f"{op} of no terms")
    return Logic(op, tuple(flat))


def all_of(*terms) -> Logic:
    return _logic("and", terms)


def any_of(*terms) -> Logic:
    return _logic("or", terms)


class Fields:
    """The fields of a layout as variables: ``p.f_max``, ``p.J[0]`` (an entry of a field of size > 1)."""

    def __init__(self, fields):
        self._sizes = {f.name: f.size for f in fields}

    def __getattr__(self, name: str):
        sizes = self.__dict__["_sizes"]
        if name not in sizes:
            raise AttributeError(f"no field {name!r} (fields: {', '.join(sizes)})")
        return Var(name) if sizes[name] == 1 else _Entries(name, sizes[name])


@dataclass(frozen=True)
class _Entries:
    name: str
    size: int

    def __getitem__(self, i: int) -> Var:
        if not 0 <= i < self.size:
            raise IndexError(f"field {self.name} has {self.size} entries, not an entry {i}")
        return Var(self.name, i)


def variables(e: Expr) -> set[str]:
    """The names of the fields ``e`` reads."""
    if isinstance(e, Var):
        return {e.name}
    if isinstance(e, Call):
        return variables(e.arg)
    if isinstance(e, (Binary, Compare)):
        return variables(e.left) | variables(e.right)
    if isinstance(e, Logic):
        return set().union(*map(variables, e.terms))
    return set()


def evaluate(e: Expr, values: Mapping[str, object]):
    """The value of ``e`` with each field's value from ``values`` (by name; a sequence for a field read by
    entry), in double precision as the C computes it."""
    if isinstance(e, Const):
        return e.value
    if isinstance(e, Var):
        value = values[e.name]
        return value if e.index is None else value[e.index]
    if isinstance(e, Call):
        return FUNCTIONS[e.fn](evaluate(e.arg, values))
    if isinstance(e, Binary):
        return _ARITHMETIC[e.op](evaluate(e.left, values), evaluate(e.right, values))
    if isinstance(e, Compare):
        return _COMPARE[e.op](evaluate(e.left, values), evaluate(e.right, values))
    if isinstance(e, Logic):
        decide = any if e.op == "or" else all
        return decide(bool(evaluate(t, values)) for t in e.terms)
    raise TypeError(f"not an expression: {e!r}")
