"""The ports of the generated functions bind symbols to struct fields by name: each mistake of a declaration
stops generation with an error naming the field or the symbol, and a reordered field table binds the same."""
import pytest
import sympy as sp

from tririse.airframes.tricopter import tables
from tririse.core import layout
from tririse.core.layout import Field, LayoutError, layout_slices
from tririse.derive import controller, envelope, ports
from tririse.derive import symbols as sym
from tririse.derive.model import PARAMS, FunctionSpec, SpecError


def test_the_gains_port_covers_every_field_of_tri_gains():
    port = controller.gains()
    assert port.size == layout.layout_size(tables.GAIN_FIELDS) == len(port.entries)
    at = layout_slices(tables.GAIN_FIELDS)
    for name, symbols in sym.GAIN_SYMBOLS.items():
        want = list(symbols) if isinstance(symbols, sp.MatrixBase) else [symbols]
        assert list(port.entries[at[name].start:at[name].stop]) == want, name
    assert set(sym.GAINS_UNUSED) | set(sym.GAIN_SYMBOLS) == {f.name for f in tables.GAIN_FIELDS}


def test_a_new_gain_field_without_a_symbol_names_the_field(monkeypatch):
    monkeypatch.setattr(tables, "GAIN_FIELDS", (*tables.GAIN_FIELDS, Field("yaw_trim", 1, "rad", "a new gain")))
    with pytest.raises(LayoutError,
                       match="^tri_gains gains: field 'yaw_trim' has no symbol and is not declared unused"):
        controller.gains()


def test_a_symbol_without_a_field_names_it(monkeypatch):
    monkeypatch.setattr(sym, "GAIN_SYMBOLS", {**sym.GAIN_SYMBOLS, "kappa": sp.Symbol("kappa")})
    with pytest.raises(LayoutError, match="^tri_gains gains: symbol bound to 'kappa', which is not a field"):
        controller.gains()


def test_a_symbol_matrix_of_the_wrong_size_names_the_field(monkeypatch):
    monkeypatch.setattr(sym, "GAIN_SYMBOLS", {**sym.GAIN_SYMBOLS, "alpha_eta": sym.alpha_eta[0:2, 0]})
    with pytest.raises(LayoutError, match="^tri_gains gains: field 'alpha_eta' has 3 entries, got 2 symbols"):
        controller.gains()


def test_a_transposed_gain_matrix_of_the_right_size_names_the_field(monkeypatch):
    """K_xi^T has K_xi's 18 entries: flattened, K[1, 0] would land on gains->K_xi[1] (the reviewer's find)."""
    monkeypatch.setattr(sym, "GAIN_SYMBOLS", {**sym.GAIN_SYMBOLS, "K_xi": sym.K_xi.T})
    with pytest.raises(LayoutError, match="^tri_gains gains: field 'K_xi' is 3x6, got a 6x3 matrix of symbols"):
        controller.gains()


def test_an_expression_reading_a_field_declared_unused_is_named():
    gains = controller.gains()
    lag = next(e for e in gains.entries if str(e).startswith("gains.servo_lag"))
    with pytest.raises(SpecError, match="^tri_f: reads gains.servo_lag, which is declared unused"):
        FunctionSpec("f", "Eq. (1)", "doc", (gains,), (ports.scalar("y", "-", "doc", 2 * lag),))


def test_a_field_declared_unused_and_bound_names_the_field(monkeypatch):
    monkeypatch.setattr(sym, "GAINS_UNUSED", (*sym.GAINS_UNUSED, "observer"))
    with pytest.raises(LayoutError, match="^tri_gains gains: field 'observer' is declared unused but has a symbol"):
        controller.gains()


def test_a_struct_output_missing_a_field_names_it():
    exprs = {f.name: sp.zeros(f.size, 1) for f in tables.UPDATE_FIELDS if f.name != "lift"}
    with pytest.raises(LayoutError, match="^tri_update next: field 'lift' has no expression"):
        ports.struct_output("next", "tri_update", tables.UPDATE_FIELDS, "", exprs)


def test_a_reordered_field_table_binds_each_symbol_to_its_field(monkeypatch):
    """Reversing tri_gains moves every symbol with its field: the entries at each field's new offset are
    that field's symbols (a zip against the field list would have bound K_xi's to servo_lag and onwards)."""
    reordered = tuple(reversed(tables.GAIN_FIELDS))
    monkeypatch.setattr(tables, "GAIN_FIELDS", reordered)
    port = controller.gains()
    at = layout_slices(reordered)
    assert list(port.entries[at["K_xi"].start:at["K_xi"].stop]) == list(sym.K_xi)
    assert port.entries[at["observer"].start] == sym.observer_bandwidth
    assert [str(s) for s in port.entries[at["servo_lag"].start:at["servo_lag"].stop]] == ["gains.servo_lag[0]"]


def _limits_spec(inputs, exprs=None):
    return FunctionSpec("envelope_limits", "Not in the paper: test", "test", inputs,
                        (ports.array("limits", "-", "", envelope.limits() if exprs is None else exprs),))


def test_a_symbol_bound_to_two_fields_is_named():
    twice = ports.array("tilt", "rad", "", sp.Matrix([sym.tilt_max]))
    with pytest.raises(SpecError, match=r"tri_envelope_limits: symbol \\theta_\\max is bound to gains.tilt_max and "
                                        r"to tilt.tilt"):
        _limits_spec((controller.gains(), twice))


def test_an_expression_of_a_symbol_no_port_binds_is_named():
    with pytest.raises(SpecError, match=r"tri_envelope_limits: symbols \['stray'\] are bound to no field"):
        _limits_spec((controller.gains(),), sp.Matrix([sym.tilt_max + sp.Symbol("stray"), 0, 0]))


def test_the_parameters_are_bound_by_name():
    at = layout_slices(tables.PARAM_FIELDS)
    assert list(PARAMS.entries[at["J"].start:at["J"].stop]) == [sym.Jxx, sym.Jyy, sym.Jzz]
    assert PARAMS.entries[at["delta_rate_max"].start] == sym.delta_rate_max
    assert tuple(PARAMS.entries) == sym.PARAMS
