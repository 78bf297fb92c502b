import pytest

from tririse.airframes.tricopter.vehicle import load_vehicle
from tririse.core.inputs import ConfigError
from tririse.core.paths import DEFAULT_PARAMS

GOOD = DEFAULT_PARAMS.read_text()


def _write(tmp_path, text):
    p = tmp_path / "v.toml"
    p.write_text(text)
    return p


def _replace(line_start, new_line):
    lines = [new_line if l.startswith(line_start) else l for l in GOOD.splitlines()]
    return "\n".join(l for l in lines if l is not None)


def test_paper_file_loads():
    v = load_vehicle(DEFAULT_PARAMS)
    assert v.m == 0.5 and v.J == (2.0e-3, 8.3e-3, 8.2e-3)


@pytest.mark.parametrize("text, field", [
    ("\n".join(l for l in GOOD.splitlines() if not l.startswith("m ")), "missing field 'm'"),
    (_replace("m ", 'm = "heavy"'), "field 'm' must be a number"),
    (_replace("m ", "m = true"), "field 'm' must be a number"),
    (_replace("m ", "m = 0.0"), "field 'm' must be positive"),
    (_replace("m ", "m = -1.0"), "field 'm' must be positive"),
    (_replace("f_min ", "f_min = -0.5"), "field 'f_min' must not be negative"),
    (_replace("f_max ", "f_max = 0.0"), "field 'f_max' must exceed f_min"),
    (_replace("delta_max_deg ", "delta_max_deg = 90.0"), "field 'delta_max_deg' must lie in"),
    (_replace("delta_rate_max_deg_s ", "delta_rate_max_deg_s = 0"), "field 'delta_rate_max_deg_s' must be positive"),
    (_replace("delta_max_deg ", "delta_max_deg = 89.0"), "k tan.delta_max. must stay below l3"),
    ("\n".join(l for l in GOOD.splitlines() if not l.startswith("f_max ")), "missing field 'f_max'"),
    (_replace("J ", "J = [2.0e-3, 0.0, 8.2e-3]"), r"field 'J\[1\]' \(Jyy\) must be positive"),
    (_replace("J ", "J = [2.0e-3, 8.3e-3]"), "field 'J' must be a list of 3"),
    (_replace("J ", "J = [1.0, 8.3e-3, 8.2e-3]"), "triangle inequality"),
    # the full thrust's acceleration: 6e-20 m/s^2 left a float tilt 3e-6 rad beyond tilt_max (CI's fuzzer)
    (_replace("m ", "m = 1.0e14"), r"field 'f_max' must give the vehicle an acceleration 3 f_max / m within"),
    (_replace("m ", "m = 1.0e-14"), r"field 'f_max' must give the vehicle an acceleration 3 f_max / m within"),
    (_replace("alpha_deg ", "alpha_deg = 90.0"), "field 'alpha_deg' must lie in"),
    (_replace("alpha_deg ", "alpha_deg = 0.0"), "field 'alpha_deg' must lie in"),
    (_replace("l3 ", "l3 = inf"), "field 'l3' must be finite"),
    (GOOD + "\nmass = 3\n", "unknown field 'mass'"),
    ("[vehicel]\nm = 1\n", "unknown table or key 'vehicel'"),
    ("m = 1\n", "unknown table or key 'm'"),
    ("[other]\n", "unknown table or key 'other'"),
    ("", "missing table .vehicle."),
    ("m = = 1", "not valid TOML"),
])
def test_bad_file_names_the_field(tmp_path, text, field):
    with pytest.raises(ConfigError, match=field):
        load_vehicle(_write(tmp_path, text))


def test_missing_file_is_named(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_vehicle(tmp_path / "nope.toml")


def test_only_regular_files_of_bounded_size_are_read(tmp_path):
    import os
    import time

    from tririse.core.files import MAX_FILE_BYTES

    os.mkfifo(tmp_path / "fifo.toml")
    with open(tmp_path / "big.toml", "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)
    t0 = time.perf_counter()
    for path, message in ((tmp_path / "fifo.toml", "is a FIFO"), ("/dev/zero", "is a character device"),
                          (tmp_path, "is a folder"), (tmp_path / "big.toml", f"larger than {MAX_FILE_BYTES:,} bytes")):
        with pytest.raises(ConfigError, match=message):
            load_vehicle(path)
    assert time.perf_counter() - t0 < 2.0  # at once: nothing waits for a writer or reads the whole file


def test_the_nesting_scan_ignores_brackets_in_strings_and_comments():
    from tririse.core.files import toml_nesting

    assert toml_nesting('a = "[[[[" # {{{{\nb = \'[[\'\nc = """\n[[[\n"""\n[[t]]\nd = [[1], {e = [2]}]\n') == 3
    assert toml_nesting("a = " + "[" * 40 + "]" * 40) == 40


def test_a_file_nested_up_to_the_cap_is_read_and_one_deeper_is_refused(tmp_path):
    from tririse.core.files import MAX_TOML_NESTING
    from tririse.core.inputs import read_toml

    ok, deep = tmp_path / "ok.toml", tmp_path / "deep.toml"
    ok.write_text("a = " + "[" * MAX_TOML_NESTING + "]" * MAX_TOML_NESTING + "\n")
    deep.write_text("a = " + "[" * (MAX_TOML_NESTING + 1) + "]" * (MAX_TOML_NESTING + 1) + "\n")
    assert read_toml(ok)
    with pytest.raises(ConfigError, match=f"deeper than {MAX_TOML_NESTING} levels"):
        read_toml(deep)
