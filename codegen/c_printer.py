"""Print a CasADi SX function's algorithm as the body of a C function.

CasADi does the work that matters: the SX graph, common-subexpression elimination
(``casadi.cse``) and the register allocation of its algorithm.  CasADi 3.8's own
``CodeGenerator`` output cannot be used as it is: it fails ``-Wextra -Werror`` (unused ``iw``,
``w`` and ``mem`` parameters), calls double ``sin``/``sqrt`` and writes double literals even when
``casadi_real`` is float, and adds a dozen exported helper functions per function.  This printer
walks the same instruction list and writes each operation through a macro (``TRI_SIN``,
``TRI_C(1.5)``), so one text builds in double and in single precision.
"""
from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

import casadi as ca

from tririse.core import expr as ex

#: C99 <math.h> functions the printed code may call, as TRI_<NAME>: the double name, or the
#: name with suffix f in single precision (the template defines the macros from this list).
MATH_FUNCTIONS = ("sqrt", "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "exp", "expm1", "log", "pow",
                  "fabs", "fmin", "fmax", "floor", "ceil", "tanh")

# C expression of each CasADi operation; {0}, {1} are the operands.
_OPS = {
    ca.OP_ASSIGN: "{0}", ca.OP_ADD: "{0}+{1}", ca.OP_SUB: "{0}-{1}", ca.OP_MUL: "{0}*{1}",
    ca.OP_DIV: "{0}/{1}", ca.OP_NEG: "-{0}", ca.OP_TWICE: "{0}+{0}", ca.OP_SQ: "{0}*{0}",
    ca.OP_INV: "TRI_C(1.0)/{0}",
    ca.OP_SQRT: "TRI_SQRT({0})", ca.OP_SIN: "TRI_SIN({0})", ca.OP_COS: "TRI_COS({0})",
    ca.OP_TAN: "TRI_TAN({0})", ca.OP_ASIN: "TRI_ASIN({0})", ca.OP_ACOS: "TRI_ACOS({0})",
    ca.OP_ATAN: "TRI_ATAN({0})", ca.OP_ATAN2: "TRI_ATAN2({0},{1})", ca.OP_EXP: "TRI_EXP({0})",
    ca.OP_LOG: "TRI_LOG({0})", ca.OP_POW: "TRI_POW({0},{1})", ca.OP_CONSTPOW: "TRI_POW({0},{1})",
    ca.OP_FABS: "TRI_FABS({0})", ca.OP_FMIN: "TRI_FMIN({0},{1})", ca.OP_FMAX: "TRI_FMAX({0},{1})",
    ca.OP_FLOOR: "TRI_FLOOR({0})", ca.OP_CEIL: "TRI_CEIL({0})", ca.OP_TANH: "TRI_TANH({0})",
    ca.OP_SIGN: "({0}>TRI_C(0.0)?TRI_C(1.0):({0}<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)))",
    ca.OP_LT: "(tri_real)({0}<{1})", ca.OP_LE: "(tri_real)({0}<={1})",
    ca.OP_EQ: "(tri_real)({0}=={1})", ca.OP_NE: "(tri_real)({0}!={1})",
    ca.OP_NOT: "(tri_real)(!({0}!=TRI_C(0.0)))",
    ca.OP_AND: "(tri_real)(({0}!=TRI_C(0.0))&&({1}!=TRI_C(0.0)))",
    ca.OP_OR: "(tri_real)(({0}!=TRI_C(0.0))||({1}!=TRI_C(0.0)))",
    ca.OP_IF_ELSE_ZERO: "({0}!=TRI_C(0.0)?{1}:TRI_C(0.0))",
}
_OP_NAMES = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}


class UnsupportedOperation(ValueError):
    """The algorithm uses a CasADi operation this printer has no C form for."""


def c_literal(value: float) -> str:
    """A floating literal that round-trips the double exactly, precision-neutral via TRI_C."""
    if value != value or value in (float("inf"), float("-inf")):
        raise ValueError(f"non-finite constant {value} in a generated expression")
    text = repr(abs(float(value)))
    return f"(-TRI_C({text}))" if value < 0 else f"TRI_C({text})"


@dataclass(frozen=True)
class Port:
    """How the C body reads one input or writes one output: the C expression of each element."""

    access: Sequence[str]  # rvalue (input) or lvalue (output) of element i, e.g. "eta[1]", "*delta"


@dataclass(frozen=True)
class PrintedBody:
    lines: tuple[str, ...]
    n_instructions: int  # CasADi's n_instructions(), inputs and outputs included
    n_operations: int  # arithmetic instructions only
    inputs_read: frozenset[int]  # the input ports the body reads


_NOT_ARITHMETIC = (ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST)


def n_operations(fn: ca.Function) -> int:
    """Instructions of ``fn``'s algorithm that compute: not inputs, outputs or constants."""
    return sum(fn.instruction_id(k) not in _NOT_ARITHMETIC for k in range(fn.n_instructions()))


def print_body(fn: ca.Function, inputs: Sequence[Port], outputs: Sequence[Port],
               indent: str = "  ", sum_into: str = "", summed: Collection[tuple[int, int]] = (),
               summed_inputs: Collection[tuple[int, int]] = ()) -> PrintedBody:
    """The statements of ``fn``'s algorithm, reading and writing through the given ports.

    ``summed`` (output index, element) are also added up into the caller's variable ``sum_into``
    as they are written, while they are still in registers (for a finiteness test), and so are
    ``summed_inputs`` (input index, element) as they are read."""
    if fn.n_in() != len(inputs) or fn.n_out() != len(outputs):
        raise ValueError(f"{fn.name()}: ports do not match the function's inputs and outputs")
    if (summed or summed_inputs) and not sum_into:
        raise ValueError(f"{fn.name()}: summed outputs need a variable to sum into")
    statements, used, read, first_term = [], set(), set(), True
    pending = set(summed_inputs)

    def add(term: str) -> None:
        nonlocal first_term
        statements.append(f"{sum_into} {'=' if first_term else '+='} {term};")
        first_term = False

    for k in range(fn.n_instructions()):
        op = fn.instruction_id(k)
        args, res = fn.instruction_input(k), fn.instruction_output(k)
        if op == ca.OP_INPUT:
            statements.append(f"a{res[0]} = {inputs[args[0]].access[args[1]]};")
            used.add(res[0])
            read.add(args[0])
            if (args[0], args[1]) in pending:
                pending.discard((args[0], args[1]))
                add(f"a{res[0]}")
        elif op == ca.OP_OUTPUT:
            statements.append(f"{outputs[res[0]].access[res[1]]} = a{args[0]};")
            if (res[0], res[1]) in summed:
                add(f"a{args[0]}")
        elif op == ca.OP_CONST:
            statements.append(f"a{res[0]} = {c_literal(fn.instruction_constant(k))};")
            used.add(res[0])
        else:
            template = _OPS.get(op)
            if template is None:
                raise UnsupportedOperation(
                    f"{fn.name()}: no C form for CasADi operation {_OP_NAMES.get(op, op)}")
            statements.append(f"a{res[0]} = {template.format(*(f'a{a}' for a in args))};")
            used.add(res[0])
    if pending:
        raise ValueError(f"{fn.name()}: summed inputs {sorted(pending)} are never read")
    decl = [f"tri_real {', '.join(f'a{i}' for i in sorted(used))};"] if used else []
    return PrintedBody(tuple(indent + line for line in decl + statements),
                       fn.n_instructions(), n_operations(fn), frozenset(read))


# C precedence of the operators of core.expr (higher binds tighter).
_PRECEDENCE = {"or": 1, "and": 2, "==": 3, "<": 4, "<=": 4, ">": 4, ">=": 4, "+": 5, "-": 5, "*": 6, "/": 6}
_C_LOGIC = {"and": " && ", "or": " || "}


def _c_function(name: str) -> str:
    """isfinite is a C99 macro of either precision; the libm functions go through TRI_<NAME>."""
    if name == "isfinite":
        return "isfinite"
    if name not in MATH_FUNCTIONS:
        raise UnsupportedOperation(f"no C form for the function {name}")
    return f"TRI_{name.upper()}"


def c_condition(e: ex.Expr, access: Callable[[ex.Var], str]) -> str:
    """A core.expr tree as a C expression in tri_real, each field read as ``access(var)`` (e.g. p->J[0]).
    Parentheses where C's precedence needs them, and around && within || (gcc's -Wparentheses)."""

    def operand(child: ex.Expr, parent: int, right: bool = False) -> str:
        text = c_condition(child, access)
        own = _PRECEDENCE.get(getattr(child, "op", ""), 99)
        # the tree's grouping is kept as written: a - (b - c), a / (b * c); floating point is not associative
        return f"({text})" if own < parent or (right and own == parent) else text

    if isinstance(e, ex.Const):
        return c_literal(e.value)
    if isinstance(e, ex.Var):
        return access(e)
    if isinstance(e, ex.Call):
        return f"{_c_function(e.fn)}({c_condition(e.arg, access)})"
    if isinstance(e, (ex.Binary, ex.Compare)):
        level = _PRECEDENCE[e.op]
        return f"{operand(e.left, level)} {e.op} {operand(e.right, level, right=True)}"
    if isinstance(e, ex.Logic):
        level = _PRECEDENCE[e.op]
        return _C_LOGIC[e.op].join(
            f"({c_condition(t, access)})" if isinstance(t, ex.Logic) else operand(t, level) for t in e.terms)
    raise TypeError(f"not an expression: {e!r}")
