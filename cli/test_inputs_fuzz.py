"""Generated inputs: TOML documents for the parameter and scenario loaders (keys of the schema and
junk, values of every TOML type, nesting), and argument vectors for the parser.  A loader returns or
raises InputError; ``tririse`` exits 0 or 2; nothing else, ever (no other exception, no hang)."""
import json
import math
import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tririse.airframes.tricopter.vehicle import file_key, load_vehicle
from tririse.cli import main
from tririse.core.inputs import InputError
from tririse.core.paths import DEFAULT_PARAMS, PAPER_SCENARIO
from tririse.sim import effects, gains, references
from tririse.sim.scenario import load_scenario

FIXTURES = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


def toml_value(v) -> str:
    """v as a TOML value (floats as TOML spells inf and nan; tables inline)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)  # TOML has no surrogate-pair escapes
    if isinstance(v, list):
        return "[" + ", ".join(map(toml_value, v)) + "]"
    return "{" + ", ".join(f"{toml_value(k)} = {toml_value(x)}" for k, x in v.items()) + "}"


def document(tables: dict) -> str:
    """A TOML document: the top-level scalars first, then each table as [name]."""
    flat = {k: v for k, v in tables.items() if not isinstance(v, dict)}
    lines = [f"{toml_value(k)} = {toml_value(v)}" for k, v in flat.items()]
    for name, table in tables.items():
        if isinstance(table, dict):
            lines.append(f"[{toml_value(name)}]")
            lines += [f"{toml_value(k)} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


NUMBERS = st.one_of(st.integers(-2**70, 2**70), st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([0, 1, -1, 0.5, 2.0, 1e15, 1e16, 1e-15, 1e-16, 1e300, 5e-324, 2**63, 10**400]))
SCALARS = st.one_of(NUMBERS, st.booleans(), st.text(max_size=12),
                    st.sampled_from(["rise", "pd", "paper", "roll", "x", "circle", "waypoints", "gust", "sine"]))
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                      st.dictionaries(st.text(max_size=6), inner, max_size=3)),
                      max_leaves=12)

_VEHICLE_KEYS = ["m", "g", "J", "l", "l3", "alpha_deg", "k", "f_min", "f_max", "delta_max_deg", "delta_rate_max_deg_s"]
_GOOD_VEHICLE = {"m": 0.5, "g": 9.81, "J": [2e-3, 8.3e-3, 8.2e-3], "l": 0.3, "l3": 0.2, "alpha_deg": 30.0,
                 "k": 0.016, "f_min": 0.0, "f_max": 6.0, "delta_max_deg": 30.0, "delta_rate_max_deg_s": 500.0}
KEYS = st.one_of(st.sampled_from(_VEHICLE_KEYS), st.text(max_size=8))


def _changed(base: dict, keys, values):
    """base with a few of its keys changed, removed or added."""
    return st.dictionaries(keys, st.one_of(values, st.none()), max_size=4).map(
        lambda edits: {k: v for k, v in {**base, **edits}.items() if v is not None})


VEHICLES = st.one_of(_changed(_GOOD_VEHICLE, KEYS, VALUES), st.dictionaries(KEYS, VALUES, max_size=6))
PARAM_DOCS = st.one_of(
    VEHICLES.map(lambda v: document({"vehicle": v})),
    st.dictionaries(st.sampled_from(["vehicle", "plant", "x"]), st.one_of(VEHICLES, VALUES), max_size=2).map(document),
    st.text(max_size=200),
    st.integers(0, 3000).map(lambda n: "[vehicle]\nm = " + "[" * n + "]" * n + "\n"))

# The scenario schema's tables and fields, as the loader names them.
_FIELDS = {
    "simulation": ["duration_s", "controller_rate_hz", "plant_substeps", "log_rate_hz"],
    "plant": [*_VEHICLE_KEYS, "from"], "controller": [*_VEHICLE_KEYS, "from"],
    "gains": ["law", "position_poles", "K_xi", "alpha_eta", "beta_eta", "k_s", "h_eta",
              *map(file_key, gains.EXTENSION_GAINS)],
    "initial": ["xi_m", "xi_dot_m_s", "eta_deg", "omega_body_deg_s"],
    "reference": ["kind", "psi_deg", *{f for fields in references.REFERENCE_SCHEMA.values() for f in fields}],
    "actuators": ["motor_time_constant_s", "motor_time_constant_down_s", "servo_rate_deg_s", "servo_time_constant_s"],
    "aerodynamics": ["rotor_drag_N_s_m"], "sensors": list(effects.SENSOR_FIELDS),
}
_DISTURBANCE = ["axis", "kind", "amplitude_Nm", "amplitude_N", "frequency_hz", "phase_deg", "at_s", "duration_s"]


@st.composite
def scenario_docs(draw) -> str:
    """A scenario building on the paper's (mostly) with tables of schema fields and junk."""
    tables = {}
    if draw(st.booleans()) or draw(st.booleans()):
        tables["from"] = str(PAPER_SCENARIO)
    for name in draw(st.lists(st.sampled_from([*_FIELDS, "disturbance", "junk"]), max_size=4, unique=True)):
        if name == "disturbance":
            entry = st.dictionaries(st.sampled_from(_DISTURBANCE), VALUES, max_size=5)
            tables[name] = draw(st.dictionaries(st.sampled_from(["sine", "step", "force", "other"]),
                                                st.one_of(st.lists(entry, max_size=3), VALUES), max_size=2))
        else:
            schema = st.sampled_from(_FIELDS.get(name, ["x"]))
            keys = st.one_of(schema, schema, schema, st.text(max_size=6))  # mostly the schema's, to reach its checks
            tables[name] = draw(st.dictionaries(keys, VALUES, max_size=4))
    return document(tables)


SCENARIO_DOCS = st.one_of(scenario_docs(), st.text(max_size=200))


def _loads_or_refuses(load, path, text: str) -> None:
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load(path)
    except InputError:
        pass


@FIXTURES
@given(text=PARAM_DOCS)
def test_the_parameter_loader_returns_or_raises_input_error(tmp_path, text):
    _loads_or_refuses(load_vehicle, tmp_path / "v.toml", text)


@FIXTURES
@given(text=SCENARIO_DOCS)
def test_the_scenario_loader_returns_or_raises_input_error(tmp_path, text):
    _loads_or_refuses(load_scenario, tmp_path / "s.toml", text)


class Stub(InputError):
    """Raised where a command would compile, derive or fly: the fuzz exercises the parsing and loading."""


_HEAVY = [("tririse.codegen.cache", "generation"), ("tririse.codegen.drift", "check"),
          ("tririse.toolchain.build", "strict_builds"), ("tririse.sim.closed_loop", "Harness"),
          ("tririse.sim.montecarlo", "campaign"), ("tririse.verify.checks.fuzzing", "run"),
          ("tririse.verify.checks.embedded", "run"), ("tririse.bench.bench", "run")]
COMMANDS = ["generate", "check", "verify", "simulate", "compare", "suite", "servo", "embedded", "montecarlo",
            "fuzz", "bench", "all", "frobnicate"]
FLAGS = ["--params", "--generated", "--out", "--json", "-n", "--seed", "--law", "--spread", "--run", "--workers",
         "--seconds", "--target", "--scheduler", "--results", "--keep-other-files", "--overwrite-edited", "--no-cache",
         "--strict", "--merge", "-h", "--version"]


@pytest.fixture
def stubbed(monkeypatch, tmp_path):
    import importlib

    def stop(*a, **k):
        raise Stub("stub: the work itself is not fuzzed")

    for module, name in _HEAVY:
        monkeypatch.setattr(importlib.import_module(module), name, stop)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "junk.toml").write_text("m = [1, {a = 2}]\n[vehicle]\nm = -1\n")
    (tmp_path / "vehicle.toml").write_text(DEFAULT_PARAMS.read_text())
    (tmp_path / "folder").mkdir()
    os.mkfifo(tmp_path / "fifo")
    return tmp_path


ARGS = st.one_of(st.sampled_from(FLAGS), st.text(max_size=10),
                 st.sampled_from(["junk.toml", "vehicle.toml", "folder", "fifo", "missing.toml", "/dev/zero", "-",
                                  str(PAPER_SCENARIO), "0", "-1", "1e12", "1000000000000", "nan", "inf", "rise",
                                  "tcp://127.0.0.1:1", "out", "controller_step"]))


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(argv=st.tuples(st.sampled_from(COMMANDS), st.lists(ARGS, max_size=6)).map(lambda t: [t[0], *t[1]]))
def test_any_argument_vector_exits_0_or_2(stubbed, capsys, argv):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse: --help, --version, a bad argument
        code = exc.code
    err = capsys.readouterr().err
    assert code in (0, 2), (argv, code, err)
    assert "Traceback" not in err, (argv, err)
