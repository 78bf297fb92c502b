"""Every bad input a user can give ends in exit 2 with a message naming the field or argument, no
traceback, and nothing written: one row per case."""
import os
import subprocess
import sys

import pytest

from tririse.cli import main
from tririse.core.files import MAX_FILE_BYTES, MAX_FROM_CHAIN, MAX_TOML_NESTING
from tririse.core.paths import DEFAULT_PARAMS, PAPER_SCENARIO
from tririse.sim.disturbances import MAX_SINES

PARAMS = DEFAULT_PARAMS.read_text()
SCENARIO = PAPER_SCENARIO.read_text().replace('"../airframes/tricopter/paper.toml"', f'"{DEFAULT_PARAMS}"')


def _params(text):
    def make(d):
        (d / "v.toml").write_bytes(text if isinstance(text, bytes) else text.encode())
        return d / "v.toml"
    return make


def _user_files(d):
    (d / "o").mkdir()
    (d / "o" / "NOTES.md").write_text("mine")
    return d


def _scenario(old, new):
    def make(d):
        assert old in SCENARIO, old
        (d / "s.toml").write_text(SCENARIO.replace(old, new, 1))
        return d / "s.toml"
    return make


def _text(text):
    """A scenario file s.toml of exactly ``text``."""
    def make(d):
        (d / "s.toml").write_text(text)
        return d / "s.toml"
    return make


def _on_paper(text):
    """A scenario that builds on the paper's (top-level ``from``) with ``text`` on top."""
    return _text(f'from = "{PAPER_SCENARIO}"\n{text}')


def _sine_is_5(d):
    (d / "s.toml").write_text(SCENARIO[:SCENARIO.index("[[disturbance")] + "[disturbance]\nsine = 5\n")
    return d / "s.toml"


def _folder(d):
    (d / "folder.toml").mkdir()
    return d / "folder.toml"


def _vehicle_is_5(d):
    (d / "five.toml").write_text("vehicle = 5\n")
    return _scenario('from = "' + str(DEFAULT_PARAMS) + '"', f'from = "{d / "five.toml"}"')(d)


def _fifo(d):
    os.mkfifo(d / "fifo.toml")
    return d / "fifo.toml"


def _large(d):
    """A parameter file one byte over the cap, sparse (it costs no disk)."""
    with open(d / "big.toml", "wb") as fh:
        fh.truncate(MAX_FILE_BYTES + 1)
    return d / "big.toml"


def _from_fifo(d):
    _fifo(d)
    return _scenario('from = "' + str(DEFAULT_PARAMS) + '"', f'from = "{d / "fifo.toml"}"')(d)


def _chain(n):
    """A chain of n scenario files, each building on the next, the last the paper's."""
    def make(d):
        for i in range(n):
            (d / f"c{i}.toml").write_text(f'from = "c{i + 1}.toml"\n' if i < n - 1 else SCENARIO)
        return d / "c0.toml"
    return make


def _deep(opening, closing, inner="1"):
    return _params(f"[vehicle]\nm = {opening * 2000}{inner}{closing * 2000}\n")


def _sines(n):
    entry = '[[disturbance.sine]]\naxis = "roll"\namplitude_Nm = 0.001\nfrequency_hz = 0.1\n'
    return _text(SCENARIO[:SCENARIO.index("[[disturbance")] + entry * n)


def _from_folder(d):
    _folder(d)
    return _scenario('from = "' + str(DEFAULT_PARAMS) + '"', f'from = "{d / "folder.toml"}"')(d)


# (id, make the input file in folder d -> path, argv with {f} for it and {o} for the output, message)
GENERATE = ["generate", "--params", "{f}", "--out", "{o}"]
SIMULATE = ["simulate", "{f}", "--out", "{o}"]
ROWS = [
    ("params is a folder", _folder, GENERATE, r"folder.toml: is a folder, not a regular file"),
    ("params a FIFO", _fifo, GENERATE, r"fifo.toml: is a FIFO \(named pipe\), not a regular file"),
    ("params /dev/zero", lambda d: "/dev/zero", GENERATE, r"/dev/zero: is a character device, not a regular file"),
    ("params over the size cap", _large, GENERATE, rf"big.toml: larger than {MAX_FILE_BYTES:,} bytes"),
    ("params nested arrays", _deep("[", "]"), GENERATE, rf"v.toml: .*nest deeper than {MAX_TOML_NESTING} levels"),
    ("params nested inline tables", _deep("{a = ", "}"), GENERATE, rf"nest deeper than {MAX_TOML_NESTING} levels"),
    ("params nested dotted keys", _params("[vehicle]\nm" + ".a" * 2000 + " = 1\n"), GENERATE,
     rf"nest deeper than {MAX_TOML_NESTING} levels"),
    ("scenario a FIFO", _fifo, SIMULATE, r"fifo.toml: is a FIFO"),
    ("scenario from a FIFO", _from_fifo, SIMULATE, r"\[plant\]: field 'from': .*fifo.toml: is a FIFO"),
    ("scenario nested arrays", _text("x = " + "[" * 2000 + "]" * 2000 + "\n"), SIMULATE,
     rf"s.toml: .*nest deeper than {MAX_TOML_NESTING} levels"),
    ("scenario a chain of 1200 from", _chain(1200), SIMULATE,
     rf"c0.toml: field 'from': more than {MAX_FROM_CHAIN} scenario files build on each other"),
    ("scenario law a list", _scenario('law = "rise"', 'law = ["rise"]'), SIMULATE,
     r"field 'law' must be one of rise, pd, paper, got \['rise'\]"),
    ("scenario axis a list", _scenario('axis = "roll"', 'axis = ["roll"]'), SIMULATE,
     r"#1: field 'axis' must be one of roll, pitch, yaw, got \['roll'\]"),
    ("scenario axis a table", _scenario('axis = "roll"', 'axis = {a = 1}'), SIMULATE,
     r"#1: field 'axis' must be one of roll, pitch, yaw, got \{'a': 1\}"),
    ("scenario reference kind a list", _scenario('kind = "circle"', 'kind = ["circle"]'), SIMULATE,
     r"\[reference\]: field 'kind' must be one of circle"),
    ("scenario force kind a table", _scenario("[[disturbance.sine]]", '[[disturbance.force]]\naxis = "x"\n'
                                             'kind = {a = 1}\namplitude_N = 1.0\n[[disturbance.sine]]'),
     SIMULATE, r"\[\[disturbance.force\]\] #1: field 'kind' must be one of step, gust, sine"),
    (f"scenario {MAX_SINES + 1} sines", _sines(MAX_SINES + 1), SIMULATE,
     rf"{MAX_SINES + 1} \[\[disturbance.sine\]\] entries; the simulator holds at most {MAX_SINES}"),
    ("scenario delay of 10^12 samples", _on_paper("[sensors]\ndelay_samples = 1000000000000\n"), SIMULATE,
     r"field 'delay_samples' = 1000000000000 must be below the run's 100000 controller steps"),
    ("scenario delay of 2^63 samples", _on_paper(f"[sensors]\ndelay_samples = {2**63 - 1}\n"), SIMULATE,
     r"field 'delay_samples' must lie within \+-1e\+15, got 9223372036854775807"),
    ("scenario a 500-digit seed", _on_paper("[sensors]\nseed = " + "7" * 500 + "\n"), SIMULATE,
     r"\[sensors\]: field 'seed' must lie within \+-1e\+15, got 7777.*\(500 characters\)"),
    ("scenario a 500-digit duration", _scenario("duration_s = 100.0", "duration_s = " + "1" * 500), SIMULATE,
     r"field 'duration_s' must lie within \+-1e\+15, got 1111.*\(500 characters\)"),
    ("scenario a 500-digit vector entry", _on_paper("[initial]\nxi_dot_m_s = [" + "9" * 500 + ", 0.0, 0.0]\n"),
     SIMULATE, r"field 'xi_dot_m_s\[0\]' must lie within \+-1e\+15"),
    ("scenario a key of 30000 dotted parts", _on_paper("a" + ".a" * 30000 + " = 1\n"), SIMULATE,
     rf"nest deeper than {MAX_TOML_NESTING} levels"),
    ("scenario circle radius 1e200", _scenario("radius_m = 2.0", "radius_m = 1e200"), SIMULATE,
     r"\[reference\]: field 'radius_m' must lie within \+-1e\+15, got 1e\+200"),
    ("scenario circle rate 1e200", _scenario("angular_rate_rad_s = 0.031415926535897934", "angular_rate_rad_s = 1e200"),
     SIMULATE, r"field 'angular_rate_rad_s' must lie within"),
    ("scenario circle too fast", _scenario("angular_rate_rad_s = 0.031415926535897934", "angular_rate_rad_s = 1e4"),
     SIMULATE, r"\[reference\]: the reference's velocity reaches 2e\+04 m/s, beyond the 1000 m/s"),
    ("scenario duration 1e300 x rate 1e300", _scenario("duration_s = 100.0\ncontroller_rate_hz = 1000.0",
                                                       "duration_s = 1e300\ncontroller_rate_hz = 1e300"), SIMULATE,
     r"field 'duration_s' must lie within \+-1e\+15, got 1e\+300"),
    ("scenario controller rate 1e9", _scenario("controller_rate_hz = 1000.0", "controller_rate_hz = 1e9"), SIMULATE,
     r"field 'controller_rate_hz' = 1e\+09 must lie in \[1, 100000\] Hz"),
    ("scenario a 400-digit substeps", _scenario("plant_substeps = 1", "plant_substeps = " + "9" * 400), SIMULATE,
     r"field 'plant_substeps' = 9999.*makes 1e\+300 RK4 steps"),
    ("scenario waypoint jerk", _on_paper('[reference]\nkind = "waypoints"\nwaypoints_m = [[0.0, 0.0, 1.0], '
                                         "[1.0, 0.0, 1.0]]\nsegment_s = 1e-3\n"), SIMULATE,
     r"the reference's velocity reaches 2.19e\+03 m/s"),
    ("check a missing folder", lambda d: d / "nowhere", ["check", "--generated", "{f}"],
     r"--generated .*nowhere: no such folder"),
    ("compare over user files", _user_files, ["compare", str(PAPER_SCENARIO), "--out", "{o}"],
     r"holds files tririse did not write \(NOTES.md\)"),
    ("simulate over user files", _user_files, ["simulate", str(PAPER_SCENARIO), "--out", "{o}"],
     r"holds files tririse did not write \(NOTES.md\)"),
    ("montecarlo over user files", _user_files, ["montecarlo", str(PAPER_SCENARIO), "-n", "2", "--out", "{o}"],
     r"holds files tririse did not write \(NOTES.md\)"),
    ("params not UTF-8", _params(b"m = 0.5 # \xff\xfe\n"), GENERATE, r"not UTF-8 text \(byte 10\)"),
    ("params a 400-digit integer", _params(PARAMS.replace("m = 0.5 ", "m = " + "9" * 400 + " ")), GENERATE,
     r"field 'm' must be finite, got 9999.*\(400 characters\)"),
    ("params an unknown table", _params(PARAMS + "\n[vehicel]\nm = 1\n"), GENERATE, r"unknown table or key 'vehicel'"),
    ("params overflow float", _params(PARAMS.replace("m = 0.5 ", "m = 1e308 ")), GENERATE,
     r"field 'm' = 1e\+308 is outside the magnitudes \[1e-15, 1e\+15\] that float"),
    ("params underflow float", _params(PARAMS.replace("k = 0.016 ", "k = 1e-300 ")), GENERATE,
     r"field 'k' = 1e-300 is outside the magnitudes"),
    ("scenario sine = 5", _sine_is_5, SIMULATE,
     r"\[disturbance\]: 'sine' must be an array of tables"),
    ("scenario vehicle = 5", _vehicle_is_5, SIMULATE, r"\[plant\]: field 'from': .*'vehicle' must be the table"),
    ("scenario from a folder", _from_folder, SIMULATE, r"\[plant\]: field 'from': .*is a folder"),
    ("scenario from a number", _scenario('from = "' + str(DEFAULT_PARAMS) + '"', "from = 5"), SIMULATE,
     r"field 'from' must be the path of a parameter file, got 5"),
    ("scenario unbounded substeps", _scenario("plant_substeps = 1", "plant_substeps = 1000000000"), SIMULATE,
     r"field 'plant_substeps' = 1000000000 makes 1e\+14 RK4 steps"),
    ("scenario unbounded duration", _scenario("duration_s = 100.0", "duration_s = 1e9"), SIMULATE,
     r"make 1e\+12 controller steps"),
    ("scenario tilt_max of 90 deg", _scenario('law = "rise"', 'law = "rise"\ntilt_max_deg = 90.0'), SIMULATE,
     r"\[gains\]: field 'tilt_max_deg' must lie strictly between 0 and pi/2"),
    ("scenario thrust range without room to tilt", _scenario('law = "rise"', 'law = "rise"\nthrust_range = [0.8, 0.9]'),
     SIMULATE, r"field 'thrust_range' must satisfy 0.001 <= T_min < T_max cos\(tilt_max\)"),
    ("scenario envelope = 1", _scenario('law = "rise"', 'law = "rise"\nenvelope = 1'), SIMULATE,
     r"field 'envelope' must be true or false, got 1"),
    ("scenario observer too fast", _scenario('law = "rise"', 'law = "rise"\nobserver_rad_s = 5000.0'), SIMULATE,
     r"field 'observer_rad_s' must lie in \[0, 100\] rad/s"),
    ("scenario force of an unknown kind", _scenario("[[disturbance.sine]]", '[[disturbance.force]]\naxis = "x"\n'
                                                    'kind = "gale"\namplitude_N = 1.0\n[[disturbance.sine]]'),
     SIMULATE, r"\[\[disturbance.force\]\] #1: field 'kind' must be one of step, gust, sine, got 'gale'"),
    ("scenario force on a body axis", _scenario("[[disturbance.sine]]", '[[disturbance.force]]\naxis = "roll"\n'
                                                'kind = "step"\namplitude_N = 1.0\n[[disturbance.sine]]'),
     SIMULATE, r"#1: field 'axis' must be one of x, y, z, got 'roll'"),
    ("scenario gust without duration", _scenario("[[disturbance.sine]]", '[[disturbance.force]]\naxis = "x"\n'
                                                 'kind = "gust"\namplitude_N = 1.0\n[[disturbance.sine]]'),
     SIMULATE, r"#1: field 'duration_s' must be a number, got NoneType None"),
    ("scenario gust with a frequency", _scenario("[[disturbance.sine]]", '[[disturbance.force]]\naxis = "x"\n'
                                                 'kind = "gust"\namplitude_N = 1.0\nfrequency_hz = 2.0\n'
                                                 '[[disturbance.sine]]'),
     SIMULATE, r"#1: unknown field 'frequency_hz' for kind 'gust'"),
    ("scenario negative motor lag", _scenario("[initial]", "[actuators]\nmotor_time_constant_s = -0.02\n\n[initial]"),
     SIMULATE, r"\[actuators\]: field 'motor_time_constant_s' must not be negative, got -0.02"),
    ("scenario unknown actuator", _scenario("[initial]", "[actuators]\nservo_lag_s = 0.02\n\n[initial]"),
     SIMULATE, r"\[actuators\]: unknown field 'servo_lag_s'"),
    ("scenario filter cutoff negative", _on_paper("[gains]\nfilter_hz = [2.0, 2.0, -1.0, 15.0]\n"), SIMULATE,
     r"\[gains\]: field 'filter_hz' must each lie in \[0, 10000\] Hz"),
    ("scenario motor lead without its filter", _on_paper("[gains]\nmotor_lead_s = [0.03, 0.0]\n"), SIMULATE,
     r"field 'motor_lead_s' must be tau_m in \[0, 1\] s and tau_f in \[0.0001, 1\] s"),
    ("scenario servo lag of seconds", _on_paper("[gains]\nservo_lag_s = 2.0\n"), SIMULATE,
     r"\[gains\]: field 'servo_lag_s' must lie in \[0, 1\] s"),
    ("scenario the old gain key alpha", _on_paper("[gains]\nalpha = [5.0, 5.0, 5.0]\n"), SIMULATE,
     r"\[gains\]: field 'alpha' is now called 'alpha_eta'"),
    ("scenario delay of half a sample", _on_paper("[sensors]\ndelay_samples = 1.5\n"), SIMULATE,
     r"\[sensors\]: field 'delay_samples' must be a whole number >= 0, got 1.5"),
    ("scenario noise band above Nyquist", _on_paper("[sensors]\nangle_rad = 0.01\nbandwidth_hz = 600.0\n"), SIMULATE,
     r"field 'bandwidth_hz' \(600\) must be below half the controller rate \(500 Hz\)"),
    ("scenario noise quoted and band-limited", _on_paper("[sensors]\nangle_rad = 0.01\nbandwidth_hz = 50.0\n"
                                                         "quoted_at_hz = 1000.0\n"), SIMULATE,
     r"field 'quoted_at_hz' is for white noise"),
    ("scenario noise of two channels", _on_paper("[sensors]\ngyro_rad_s = [0.01, 0.01]\n"), SIMULATE,
     r"\[sensors\]: field 'gyro_rad_s' must be a list of 3 numbers"),
    ("scenario unknown sensor field", _on_paper("[sensors]\nbias = 0.1\n"), SIMULATE,
     r"\[sensors\]: unknown field 'bias'"),
    ("scenario negative rotor drag", _on_paper("[aerodynamics]\nrotor_drag_N_s_m = -0.1\n"), SIMULATE,
     r"\[aerodynamics\]: field 'rotor_drag_N_s_m' must not be negative"),
    ("scenario servo rate negative", _on_paper("[actuators]\nservo_rate_deg_s = -300.0\n"), SIMULATE,
     r"\[actuators\]: field 'servo_rate_deg_s' must not be negative"),
    ("scenario one waypoint", _on_paper('[reference]\nkind = "waypoints"\nwaypoints_m = [[0.0, 0.0, 1.0]]\n'
                                        "segment_s = 1.0\n"), SIMULATE,
     r"\[reference\]: field 'waypoints_m' must be a list of at least 2 points"),
    ("scenario waypoint segment of 0 s", _on_paper('[reference]\nkind = "waypoints"\nwaypoints_m = [[0.0, 0.0, 1.0], '
                                                   "[1.0, 0.0, 1.0]]\nsegment_s = 0.0\n"), SIMULATE,
     r"field 'segment_s' must be positive, got 0.0"),
    ("scenario lemniscate with a radius", _on_paper('[reference]\nkind = "lemniscate"\nradius_m = 2.0\n'), SIMULATE,
     r"unknown field 'radius_m' for kind 'lemniscate'"),
    ("scenario lemniscate standing still", _on_paper('[reference]\nkind = "lemniscate"\namplitude_m = 2.0\n'
                                                     "speed_m_s = 0.0\naltitude_m = 2.0\n"), SIMULATE,
     r"field 'speed_m_s' must be positive, got 0.0"),
    ("scenario builds on itself", _text('from = "s.toml"\n'), SIMULATE,
     r"field 'from' = 's.toml' builds on itself"),
    ("scenario builds on a number", _text("from = 5\n"), SIMULATE,
     r"field 'from' must be the path of the scenario it builds on, got 5"),
    ("scenario builds on a missing file", _text('from = "nowhere.toml"\n'), SIMULATE,
     r"field 'from': .*nowhere.toml: no such file"),
    ("montecarlo no address", _scenario("", ""), ["montecarlo", "{f}", "-n", "2", "--out", "{o}",
                                                  "--scheduler", "notanaddress"],
     r"--scheduler 'notanaddress': not a Dask scheduler address"),
    ("montecarlo negative masses", _scenario("", ""), ["montecarlo", "{f}", "-n", "2", "--out", "{o}", "--spread", "5"],
     r"--spread 5: the relative perturbation must lie in \[0, 1\)"),
    ("suite over user files", _user_files, ["suite", "--out", "{o}"], r"holds files tririse did not write"),
    ("servo over user files", _user_files, ["servo", "--out", "{o}"], r"holds files tririse did not write"),
    ("verify without generated C", _folder, ["verify", "--generated", "{f}"],
     r"no generated C \(tricopter.h, tricopter.c"),
    ("generate over user files", _user_files,
     ["generate", "--out", "{o}"], r"holds files tririse did not write \(NOTES.md\)"),
]


@pytest.mark.parametrize("make, argv, message", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_bad_input_exits_2_naming_it_and_writes_nothing(tmp_path, capsys, make, argv, message):
    import re

    before = {p for p in tmp_path.rglob("*")}
    f = make(tmp_path)
    made = {p for p in tmp_path.rglob("*")}
    assert main([a.format(f=f, o=tmp_path / "o") for a in argv]) == 2
    err = capsys.readouterr().err
    assert re.search(message, err), err
    assert err.startswith("tririse: ") and "Traceback" not in err
    assert {p for p in tmp_path.rglob("*")} == made | before  # nothing written


def test_an_unreadable_parameter_file_is_named(tmp_path, capsys, monkeypatch):
    f = tmp_path / "v.toml"
    f.write_text(PARAMS)
    real = os.open
    monkeypatch.setattr(os, "open", lambda path, *a, **k: (_ for _ in ()).throw(PermissionError(13, "denied"))
                        if str(path) == str(f) else real(path, *a, **k))
    assert main(["generate", "--params", str(f), "--out", str(tmp_path / "o")]) == 2
    assert "v.toml: not readable (permission denied)" in capsys.readouterr().err


def test_a_scheduler_that_does_not_answer_is_named_quickly(tmp_path, capsys, monkeypatch):
    from tririse.sim import montecarlo

    monkeypatch.setattr(montecarlo, "CONNECT_TIMEOUT_S", 1.0)
    f = tmp_path / "s.toml"
    f.write_text(SCENARIO)
    assert main(["montecarlo", str(f), "-n", "2", "--out", str(tmp_path / "o"),
                 "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "--scheduler tcp://127.0.0.1:1: no Dask scheduler answered within 1 s" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv, message", [
    (["montecarlo", "s.toml", "--out", "o", "--run", "-1"], "argument --run: -1 is below 0"),
    (["verify", "-n", "0"], "argument -n: 0 is below 1"),
    (["fuzz", "--seconds", "-3"], "argument --seconds: -3 is not a positive number"),
    (["generate", "--frobnicate"], "unrecognized arguments: --frobnicate"),
    (["simulate", "s.toml", "--out", ""], "argument --out: an empty path"),
    (["check", "--generated", ""], "argument --generated: an empty path"),
])
def test_bad_arguments_exit_2_with_usage(argv, message):
    proc = subprocess.run([sys.executable, "-m", "tririse", *argv], capture_output=True, text=True)
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr, proc.stderr


def test_the_extreme_parameters_allowed_compile_in_float(generated_dir, tmp_path):
    """m = 1e15 and k = 1e-15 pass the loader; tri_params_default() then holds them as float literals."""
    from tririse.codegen.c_printer import c_literal
    from tririse.toolchain.build import compile_object

    src = (generated_dir / "tricopter.c").read_text()
    for member, value in (("m", 1e15), ("k", 1e-15), ("l3", 1e15)):
        line = next(l for l in src.splitlines() if l.startswith(f"  p->{member} = "))
        src = src.replace(line, f"  p->{member} = {c_literal(value)};")
    (tmp_path / "tricopter.c").write_text(src)
    (tmp_path / "tricopter.h").write_bytes((generated_dir / "tricopter.h").read_bytes())
    for extra in ((), ("-DTRI_SINGLE_PRECISION", "-Wdouble-promotion", "-Wfloat-conversion", "-Wconversion")):
        compile_object(tmp_path, tmp_path / "t.o", "gcc", extra)


@pytest.mark.parametrize("argv", [["simulate", str(PAPER_SCENARIO)], ["compare", str(PAPER_SCENARIO)],
                                  ["montecarlo", str(PAPER_SCENARIO), "-n", "2"], ["suite"], ["servo"]])
def test_a_folder_of_user_files_is_refused_before_the_work(tmp_path, capsys, monkeypatch, argv):
    """--out holding a user's file is refused before the harness is built or anything flies."""
    from tririse.sim import closed_loop

    monkeypatch.setattr(closed_loop, "Harness",
                        lambda *a, **k: pytest.fail("the work started before --out was checked"))
    _user_files(tmp_path)
    assert main([*argv, "--out", str(tmp_path / "o")]) == 2
    assert "holds files tririse did not write (NOTES.md)" in capsys.readouterr().err
