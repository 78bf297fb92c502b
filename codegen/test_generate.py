import os
import re
import subprocess
import sys

from tririse.codegen.outputs import outputs


def test_every_file_carries_the_banner(generated):
    from tririse.codegen.backend import CPP, C

    assert set(generated.files) == set(outputs())
    for name, text in generated.files.items():
        head = text[:600]
        assert "generated — do not edit" in head, name
        assert "casadi 3.8.2" in head and "sympy 1.14.0" in head, name
        assert "jinja2" not in head, name  # not a version the text depends on
        assert "SPDX-License-Identifier: MIT" in head, name
        # the wrapper's hash covers the C's and its own template
        digest = generated.input_hash if name in C.outputs() else CPP.wrapped_hash(generated.input_hash)
        assert f"sha256:{digest}" in head, name


def test_no_timestamps_or_machine_paths(generated):
    for name, text in generated.files.items():
        assert not re.search(r"\b20\d\d-\d\d-\d\d\b|\d\d:\d\d:\d\d", text), name
        assert "/work/" not in text and "/tmp/" not in text and "/home/" not in text, name


def test_output_is_identical_under_different_hash_seeds(tmp_path):
    script = ("import hashlib,sys;from tririse.airframes.tricopter.vehicle import load_vehicle;"
              "from tririse.core.paths import DEFAULT_PARAMS;"
              "from tririse.codegen.generate import generate;g=generate(load_vehicle(DEFAULT_PARAMS));"
              "print(hashlib.sha256(repr(sorted(g.files.items())).encode()).hexdigest())")
    digests = set()
    for seed in ("1", "12345"):
        env = {**os.environ, "PYTHONHASHSEED": seed}
        out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True,
                             check=True, cwd=tmp_path)
        digests.add(out.stdout.strip())
    assert len(digests) == 1


def test_public_header_declares_the_contract(generated):
    h = generated.files["tricopter.h"]
    for decl in (
        "void tri_params_default(tri_params *p);",
        "int tri_mass_matrix(const tri_params *p, const tri_real eta[3], tri_real M[9]);",
        "int tri_coriolis(const tri_params *p, const tri_real eta[3], const tri_real eta_dot[3], tri_real C[9]);",
        "int tri_wrench(const tri_params *p, const tri_real f[3], tri_real delta, tri_real wrench[4]);",
        "int tri_wrench_inverse(const tri_params *p, const tri_real wrench[4], tri_real f[3], tri_real *delta);",
        "int tri_dynamics(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, "
        "const tri_real tau_d[3], tri_real xdot[12]);",
    ):
        assert decl in h, decl
    for field in ("tri_real m;", "tri_real g;", "tri_real J[3];", "tri_real l;", "tri_real l3;",
                  "tri_real alpha;", "tri_real k;"):
        assert field in h
    for decl in (
        "int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law);",
        "int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,\n"
        "                        tri_real dt, tri_command *cmd);",
        "tri_real K_xi[18];", "tri_real psi_d_dot;", "tri_real omega_body[3];", "int status;",
        "TRI_LAW_RISE = 0", "TRI_LAW_PD = 1", "TRI_ERR_ARG = 2",
    ):
        assert decl in h, decl


def test_input_hash_follows_the_parameter_defaults(generated, paper_vehicle):
    from dataclasses import replace

    from tririse.codegen.generate import all_functions, input_hash

    specs = all_functions()
    assert input_hash(specs, paper_vehicle) == generated.input_hash
    assert input_hash(specs, replace(paper_vehicle, m=0.6)) != generated.input_hash


def test_the_license_is_stated_once_and_matches_the_banner():
    import tomllib

    from tririse.codegen.backend import LICENSE
    from tririse.core.paths import REPO

    assert tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["license"] == LICENSE
    assert (REPO / "LICENSE").read_text().startswith(f"{LICENSE} License")


def test_a_changed_default_or_code_of_the_layout_changes_the_input_hash(monkeypatch, paper_vehicle):
    """The cache is keyed on the input hash, so every rendered table must be in it: a new default gain
    once came back stale from the cache."""
    from tririse.codegen import generate as gen

    specs = gen.all_functions()
    before = gen.input_hash(specs, paper_vehicle)
    monkeypatch.setattr(gen, "GAIN_DEFAULTS", {**gen.GAIN_DEFAULTS, "observer": (5.0,)})
    assert gen.input_hash(specs, paper_vehicle) != before


def test_a_reordered_gain_table_reads_the_same_members(monkeypatch):
    """The symbols of tri_gains are bound by field name (derive.ports): reversing the field table leaves the
    body of tri_envelope_limits reading the same members (by position, it would read others)."""
    from tririse.airframes.tricopter import tables
    from tririse.codegen import generate as gen
    from tririse.codegen.c_printer import Port
    from tririse.derive import controller, envelope, ports
    from tririse.derive.model import PARAMS, FunctionSpec

    def body() -> str:
        spec = FunctionSpec("envelope_limits", "Not in the paper: test", "test", (controller.gains(),),
                            (ports.array("limits", "-", "", envelope.limits()),))
        return "\n".join(gen.C.printer(gen.casadi_function(spec), [Port(gen._members("p", PARAMS.fields)),
                                                                    *gen._ports(spec.inputs, False)],
                                        gen._ports(spec.outputs, True)).lines)

    before = body()
    assert "gains->tilt_max" in before and "gains->thrust_range[1]" in before
    monkeypatch.setattr(tables, "GAIN_FIELDS", tuple(reversed(tables.GAIN_FIELDS)))
    assert body() == before
