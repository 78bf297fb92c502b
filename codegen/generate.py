"""Render every file of generated/ as text, in memory.  ``codegen.writer`` writes them.

derive/ (sympy) -> codegen.sympy_casadi (SX graph, casadi.cse) -> codegen.c_printer (C body)
-> jinja2 templates (codegen/templates/<output>.in.<ext>) with StrictUndefined.
Output is a pure function of the derivation, the parameter defaults, the templates and the
pinned casadi/sympy versions: no timestamps, no paths, no hash-seed dependence.  The languages are
codegen.backend's values, passed in: the first prints the functions, the others wrap its output.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import partial

import casadi as ca
import sympy as sp

import tririse
from tririse.airframes.tricopter.allocation_entries import REDUCED_ROWS
from tririse.airframes.tricopter.tables import (
    ALLOCATION_CONSTANT_FIELDS,
    ALLOCATION_ROUNDING,
    COMMAND_FIELDS,
    DT_MAX,
    ESTIMATE_FIELDS,
    GAIN_DEFAULTS,
    GAIN_FIELDS,
    GAIN_RELATIONS,
    GAIN_RULES,
    GAIN_SIZES,
    LAW_CODES,
    PAPER_OFF,
    PARAM_FIELDS,
    PARAM_RELATIONS,
    PARAM_RULES,
    PITCH_LIMIT_DEG,
    REFERENCE_FIELDS,
    SATURATION_BITS,
    STATUS_CODES,
    UPDATE_FIELDS,
)
from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.core.layout import MAGNITUDE_MAX, MAGNITUDE_MIN, STATE_FIELDS, by_field, layout_size, layout_slices
from tririse.derive import allocation, errata, report
from tririse.derive.controller import controller_functions
from tririse.derive.model import PARAMS, FunctionSpec, model_functions

from .backend import BACKENDS, Backend, C
from .c_printer import MATH_FUNCTIONS, Port, c_condition
from .nonfinite import inputs_to_test, outputs_to_test
from .outputs import AIRFRAMES, TEMPLATE_DIR, FunctionStats, Generation, environment, inputs_hash, outputs
from .sympy_casadi import to_casadi


def _enum_lines(codes) -> list[str]:
    """``TRI_<name> = <value>,`` and its comment for each code, comments aligned one column past
    the widest entry (the last entry has no comma)."""
    entries = [f"TRI_{c.name} = {c.value}" + ("," if i < len(codes) - 1 else "") for i, c in enumerate(codes)]
    width = max(len(f"TRI_{c.name} = {c.value},") for c in codes) + 1
    return [f"{e:<{width}}/* {c.doc} */" for e, c in zip(entries, codes, strict=True)]


def _members(ptr: str, fields) -> list[str]:
    """``ptr->member`` (or ``ptr->member[i]``) of every tri_real of a struct layout, in layout order."""
    out = []
    for f in fields:
        member = f"{ptr}->{f.name}"
        out += [member] if f.size == 1 else [f"{member}[{i}]" for i in range(f.size)]
    return out


def _ports(args, output: bool) -> list[Port]:
    ports = []
    for a in args:
        if a.struct:
            ports.append(Port(_members(a.name, a.fields)))
        elif a.scalar:
            ports.append(Port([f"*{a.name}" if output else a.name]))
        else:
            ports.append(Port([f"{a.name}[{i}]" for i in range(a.size)]))
    return ports


def _c_params(spec: FunctionSpec) -> str:
    parts = ["const tri_params *p"]
    parts += [f"const {a.struct} *{a.name}" if a.struct else
              f"tri_real {a.name}" if a.scalar else f"const tri_real {a.name}[{a.size}]" for a in spec.inputs]
    parts += [f"{a.struct} *{a.name}" if a.struct else
              f"tri_real *{a.name}" if a.scalar else f"tri_real {a.name}[{a.size}]" for a in spec.outputs]
    return ", ".join(parts)


def _paper_off_doc() -> str:
    """airframes.tricopter.tables.PAPER_OFF in words: each field whole, or its entries."""
    entries: dict[str, list[int]] = {}
    for name, i in PAPER_OFF:
        entries.setdefault(name, []).append(i)
    return ", ".join(name if len(idx) == GAIN_SIZES[name] else ", ".join(f"{name}[{i}]" for i in idx)
                     for name, idx in entries.items())


def _filter_fields() -> list[dict]:
    """tri_filter's terms per measurement field (filter_hz[j] of field j): the input y->f[i], the
    state c->y_f.f[i], the output out->f[i], and whether it is the yaw, filtered through its wrapped
    difference."""
    return [{"index": j, "terms": [{"input": f"y->{f.name}[{i}]", "state": f"c->y_f.{f.name}[{i}]",
                                    "output": f"out->{f.name}[{i}]", "wrapped": f.name == "eta" and i == 2}
                                   for i in range(f.size)]}
            for j, f in enumerate(STATE_FIELDS)]


def _validity_checks(ptr: str, fields, rules, status: str, relations=()) -> list[str]:
    """C statements that return ``status`` when an entry of a field of ``ptr`` breaks its rule
    (airframes.tricopter.tables' PARAM_RULES, GAIN_RULES: a loop over the entries of a field of size > 1), or a
    relation fails."""
    def member(v, index: str = "") -> str:
        return f"{ptr}->{v.name}" + (index if v.index is None else f"[{v.index}]")

    out = []
    for f in fields:
        loop, index = ("", "") if f.size == 1 else (f"for (i = 0; i < {f.size}; ++i) ", "[i]")
        cond = c_condition(rules[f.name], partial(member, index=index))
        out.append(f"{loop}if (!({cond})) return {status};")
    return out + [f"if (!({c_condition(r.expr, member)})) return {status};" for r in relations]


def casadi_function(spec: FunctionSpec) -> ca.Function:
    """The SX function (params, *inputs) -> outputs of a spec, after casadi.cse over all outputs."""
    sx_p = ca.SX.sym("p", PARAMS.size)
    sx_in = [ca.SX.sym(a.name, a.size) for a in spec.inputs]
    outs = to_casadi(spec.output_exprs, (PARAMS.entries, *spec.input_symbols), (sx_p, *sx_in), spec.bindings)
    outs = ca.cse(outs)  # jointly, so that subexpressions stay shared across outputs
    return ca.Function(f"tri_{spec.name}", [sx_p, *sx_in], outs,
                       ["p", *(a.name for a in spec.inputs)], [a.name for a in spec.outputs])


def input_hash(specs, vehicle: Vehicle, backend: Backend = C) -> str:
    """sha256 over what the printing ``backend``'s output is a function of: the derived expressions, the
    parameter defaults, its templates and the generator's own version."""
    return inputs_hash({
        "generator": tririse.__version__,
        "functions": [[s.name, s.internal, [a.name for a in s.inputs], [a.name for a in s.outputs],
                       [sp.srepr(e) for e in s.output_exprs],
                       [[sp.srepr(k), sp.srepr(v)] for k, v in s.bindings]] for s in specs],
        "vehicle": vehicle.vector(),
        # the layout tables rendered into the files (core.layout, airframes.tricopter.tables: a changed default or code
        # is a new input)
        "layout": repr((PARAM_FIELDS, STATE_FIELDS, REFERENCE_FIELDS, GAIN_FIELDS, COMMAND_FIELDS, UPDATE_FIELDS,
                        GAIN_DEFAULTS, GAIN_RELATIONS, GAIN_RULES, PARAM_RULES, PARAM_RELATIONS, STATUS_CODES,
                        SATURATION_BITS, LAW_CODES, DT_MAX, PITCH_LIMIT_DEG, MAGNITUDE_MIN, MAGNITUDE_MAX,
                        ALLOCATION_ROUNDING, ALLOCATION_CONSTANT_FIELDS, REDUCED_ROWS)),
        "templates": backend.template_texts(),
    })


def all_functions() -> tuple[FunctionSpec, ...]:
    """Every exported function, in the order of the header: the model layer, then the controller."""
    return model_functions() + controller_functions()


def generate(vehicle: Vehicle, progress: Callable[[str], None] = lambda msg: None,
             errata_rows: Callable[[], list[dict]] | None = None,
             backends: Sequence[Backend] = BACKENDS) -> Generation:
    """Every file of generated/, as {relative path: text}; ``progress`` hears each stage.  ``errata_rows``:
    a function that returns derive.errata.table(), asked for when the files are rendered (codegen.cache's
    keeps the table across vehicles, or evaluates it beside the derivation); by default evaluated here.
    ``backends``: the first prints the functions, the others wrap its output; together they render every
    template of codegen/templates/, each once."""
    lang, *wrappers = backends
    if lang.printer is None or lang.literal is None:
        raise ValueError(f"backend {lang.name} prints no functions: the first backend must")
    owned, templates = sorted(t for b in backends for t in b.templates), sorted(outputs().values())
    if owned != templates:
        raise ValueError(f"the backends render {owned}, not each of the templates {templates} once")
    progress("deriving the model (sympy)")
    specs = all_functions()
    digest = input_hash(specs, vehicle, lang)
    params = _members(PARAMS.name, PARAMS.fields)
    functions, stats = _printed_functions(specs, params, lang, progress)
    if errata_rows is None:
        progress("checking the paper's equations (errata)")
        errata_rows = errata.table
    context = _context(vehicle, lang, params, functions, errata_rows)
    env = environment(TEMPLATE_DIR, AIRFRAMES)
    files = lang.render(env, context, digest)
    for b in wrappers:
        files.update(b.render(env, context, b.wrapped_hash(digest)))
    return Generation(dict(sorted(files.items())), tuple(stats), digest, cached=False)


def _printed_functions(specs: Sequence[FunctionSpec], params: list[str], lang: Backend,
                       progress: Callable[[str], None]) -> tuple[list[dict], list[FunctionStats]]:
    """Each function printed by ``lang``: its template entry and its counts."""
    functions, stats = [], []
    for spec in specs:
        progress(f"CasADi CSE and C for tri_{spec.name}")
        fn = casadi_function(spec)
        body = lang.printer(fn, [Port(params), *_ports(spec.inputs, False)], _ports(spec.outputs, True),
                            sum_into="probe", summed=outputs_to_test(fn) if spec.checked else (),
                            summed_inputs=inputs_to_test(fn) if spec.checked else ())
        pointers = ["p", *(a.name for a in spec.inputs if not a.scalar), *(a.name for a in spec.outputs)]
        inputs = ["p", *(a.name for a in spec.inputs)]
        functions.append({"name": f"tri_{spec.name}", "eq": spec.eq, "doc": spec.doc,
                          "c_params": _c_params(spec), "inputs": spec.inputs, "outputs": spec.outputs,
                          "null_check": " || ".join(f"!{n}" for n in pointers), "body": body.lines,
                          "arg_names": ", ".join([*inputs, *(a.name for a in spec.outputs)]),
                          "unused": [n for i, n in enumerate(inputs) if i not in body.inputs_read],
                          "n_instructions": body.n_instructions, "n_operations": body.n_operations,
                          "checked": spec.checked, "internal": spec.internal})
        stats.append(FunctionStats(f"tri_{spec.name}", body.n_instructions, body.n_operations))
    return functions, stats


def _context(vehicle: Vehicle, lang: Backend, params: list[str], functions: list[dict],
             errata_rows: Callable[[], list[dict]]) -> dict:
    """What the templates render: the printed ``functions``, the layout tables, the vehicle's defaults."""
    defaults = [(member, lang.literal(value)) for member, value in zip(params, vehicle.vector(), strict=True)]
    state, offset = [], 0
    for f in STATE_FIELDS:
        state.append({"name": f.name.upper(), "offset": offset, "size": f.size, "doc": f.doc, "unit": f.unit})
        offset += f.size
    context = {"functions": functions, "math_functions": MATH_FUNCTIONS,
               "param_fields": PARAM_FIELDS, "param_defaults": defaults,
               "state_fields": state, "n_state": offset, "vehicle": vehicle,
               "layout_sizes": [(name, layout_size(fields)) for name, fields in (
                   ("PARAMS", PARAM_FIELDS), ("GAINS", GAIN_FIELDS), ("REFERENCE", REFERENCE_FIELDS),
                   ("COMMAND", COMMAND_FIELDS))],
               "gain_fields": GAIN_FIELDS, "measurement_fields": STATE_FIELDS,
               "reference_fields": REFERENCE_FIELDS, "command_fields": COMMAND_FIELDS,
               "update_fields": UPDATE_FIELDS,
               "invalid_params": _validity_checks("p", PARAM_FIELDS, PARAM_RULES, "TRI_ERR_PARAMS", PARAM_RELATIONS),
               "allocation_rounding": f"{ALLOCATION_ROUNDING:.1f}",
               "allocation_constants": [{"name": f.name.upper(), "offset": sl.start, "unit": f.unit, "doc": f.doc}
                                        for f, sl in zip(ALLOCATION_CONSTANT_FIELDS,
                                                         layout_slices(ALLOCATION_CONSTANT_FIELDS).values(),
                                                         strict=True)],
               "n_allocation_constants": layout_size(ALLOCATION_CONSTANT_FIELDS),
               "n_estimate": layout_size(ESTIMATE_FIELDS),
               "allocation_entries": allocation.matrix_entries(),
               "magnitude_min": f"{MAGNITUDE_MIN:g}", "magnitude_max": f"{MAGNITUDE_MAX:g}",
               "invalid_gains": _validity_checks("g", GAIN_FIELDS, GAIN_RULES, "TRI_ERR_GAINS", GAIN_RELATIONS),
               "tilt_max_deg": math.degrees(GAIN_DEFAULTS["tilt_max"][0]),
               "thrust_range": "..".join(f"{x:g}" for x in GAIN_DEFAULTS["thrust_range"]),
               "observer": f"{GAIN_DEFAULTS['observer'][0]:g}",
               "filter_hz": ", ".join(f"{x:g}" for x in GAIN_DEFAULTS["filter_hz"]),
               "motor_lead": ", ".join(f"{x:g}" for x in GAIN_DEFAULTS["motor_lead"]),
               "servo_lag": f"{GAIN_DEFAULTS['servo_lag'][0]:g}",
               "gain_relations": GAIN_RELATIONS, "param_relations": PARAM_RELATIONS, "paper_off_doc": _paper_off_doc(),
               "paper_off": [f"c->gains.{name}" + (f"[{i}]" if GAIN_SIZES[name] > 1 else "") for name, i in PAPER_OFF],
               "filter_fields": _filter_fields(),
               "filter_terms": [t for f in _filter_fields() for t in f["terms"]],
               "gain_defaults": [(member, lang.literal(value)) for member, value in zip(
                   _members("g", GAIN_FIELDS), by_field(GAIN_FIELDS, GAIN_DEFAULTS, "GAIN_DEFAULTS"), strict=True)],
               "measurement_terms": _members("y", STATE_FIELDS),
               "reference_terms": _members("r", REFERENCE_FIELDS),
               "command_terms": _members("cmd", COMMAND_FIELDS),
               "pitch_limit": lang.literal(math.radians(PITCH_LIMIT_DEG)), "pitch_limit_deg": PITCH_LIMIT_DEG,
               "dt_max": lang.literal(DT_MAX), "status_enum": _enum_lines(STATUS_CODES),
               "saturation_enum": _enum_lines(SATURATION_BITS), "law_enum": _enum_lines(LAW_CODES),
               "report": report.sections(), "errata": errata_rows()}
    return context
