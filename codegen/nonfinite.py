"""Which outputs of a CasADi function a finiteness test must read so that, when they are all
finite, every output is.

A NaN or an infinity propagates through most IEEE-754 operations: when an operand of x + y,
x - y, x y, -x, x^2, sqrt, sin, cos, floor, ... or the numerator of x / y is NaN or infinite, so is
the result, whatever the other operand is (inf - inf and 0 inf are NaN).  Other operations can
absorb it: atan(inf) = pi/2, x / inf = 0, 1 / inf = 0, comparisons, sign, fmin.  An output whose
value reaches another output through propagating operations only is covered by that output's
test, so only the outputs that reach no other output this way are tested.  The analysis walks the
function's own algorithm, the one codegen.c_printer prints, so it holds for the generated C
(as long as it is compiled without -ffinite-math-only, which would also remove the test; the
template refuses such a build).  An input whose value reaches no output that way (a select or a
clamp drops it) is tested itself: inputs_to_test.
"""
from __future__ import annotations

import casadi as ca

#: Operand positions in which a NaN or an infinity always makes the result NaN or infinite.
PROPAGATES: dict[int, tuple[int, ...]] = {
    ca.OP_ASSIGN: (0,), ca.OP_NEG: (0,), ca.OP_TWICE: (0,), ca.OP_SQ: (0,), ca.OP_FABS: (0,),
    ca.OP_SQRT: (0,), ca.OP_SIN: (0,), ca.OP_COS: (0,), ca.OP_TAN: (0,), ca.OP_ASIN: (0,), ca.OP_ACOS: (0,),
    ca.OP_LOG: (0,), ca.OP_FLOOR: (0,), ca.OP_CEIL: (0,),
    ca.OP_ADD: (0, 1), ca.OP_SUB: (0, 1), ca.OP_MUL: (0, 1),
    ca.OP_DIV: (0,),  # x / inf = 0: only the numerator
}


def _reachability(fn: ca.Function):
    """(written, reaches_output, input_of): the outputs each value is written to, whether each
    instruction's value reaches an output through operations of PROPAGATES, and the instruction
    that reads each (input index, element)."""
    writer: dict[int, int] = {}  # work slot -> instruction that last wrote it (the value in it)
    successors: dict[int, list[int]] = {}
    written: dict[int, list[tuple[int, int]]] = {}  # value -> the outputs it is written to
    input_of: dict[tuple[int, int], int] = {}
    for k in range(fn.n_instructions()):
        op = fn.instruction_id(k)
        args, res = fn.instruction_input(k), fn.instruction_output(k)
        if op == ca.OP_OUTPUT:
            written.setdefault(writer[args[0]], []).append((res[0], res[1]))
            continue
        if op == ca.OP_INPUT:
            input_of[(args[0], args[1])] = k
        elif op != ca.OP_CONST:
            for position in PROPAGATES.get(op, ()):
                successors.setdefault(writer[args[position]], []).append(k)
        writer[res[0]] = k
    # Instructions come in dependency order, so one backward pass settles reachability.
    reaches_output: dict[int, bool] = {}
    for k in range(fn.n_instructions() - 1, -1, -1):
        reaches_output[k] = any(w in written or reaches_output.get(w, False) for w in successors.get(k, ()))
    return written, reaches_output, input_of


def inputs_to_test(fn: ca.Function) -> list[tuple[int, int]]:
    """(input index, element) of each input read whose NaN or infinity reaches no output through
    operations of PROPAGATES, in input order: dropped by a select, clamp or comparison (the
    envelope's clamped vertical demand drops the reference's vertical jerk).  An input not read
    cannot change a result."""
    written, reaches_output, input_of = _reachability(fn)
    out = []
    for i in range(fn.n_in()):
        for j in range(fn.nnz_in(i)):
            k = input_of.get((i, j))
            if k is not None and not (k in written or reaches_output[k]):
                out.append((i, j))
    return out


def outputs_to_test(fn: ca.Function) -> list[tuple[int, int]]:
    """(output index, element) of each output to test, in the order the algorithm first writes them.

    Every other output's value reaches one of these through operations of PROPAGATES, so if
    these are finite, all outputs are."""
    written, reaches_output, _ = _reachability(fn)
    return [outs[0] for value, outs in written.items() if not reaches_output.get(value, False)]
